name: long5
description: 'Five Cessna 172s on a five-way crossing of 31-38 km routes (tools/gen_crossings.py
  --star --aircraft 5 --length-km 30-50 --spread-s 60 --seed 3): each goal lies far
  beyond the planner''s horizon (30 steps of 5 s reach about 8 km), and all five reach
  the central area within a minute of each other, so the plans end on their routes''
  lanes and the crossing is ordered and resolved on the way. Goals are exit fixes:
  an aircraft that reaches its fix leaves the sector.'
seed: 3
origin:
  lat_deg: 38.0
  lon_deg: -98.0
  alt_m: 0.0
aircraft:
- id: a1
  profile: c172p
  start:
    x_m: -12497.5
    y_m: -20193.8
  heading_deg: 25.569883
  speed_mps: 50.0
  altitude_m: 1000.0
  route:
  - x_m: 1263.4
    y_m: 8566.2
- id: a2
  profile: c172p
  start:
    x_m: -16444.4
    y_m: 4885.6
  heading_deg: 96.028415
  speed_mps: 50.0
  altitude_m: 1000.0
  route:
  - x_m: 21171.0
    y_m: 913.2
- id: a3
  profile: c172p
  start:
    x_m: 2901.8
    y_m: 19386.4
  heading_deg: 176.569585
  speed_mps: 50.0
  altitude_m: 1000.0
  route:
  - x_m: 5037.0
    y_m: -16233.7
- id: a4
  profile: c172p
  start:
    x_m: 19004.9
    y_m: 9683.8
  heading_deg: 242.688195
  speed_mps: 50.0
  altitude_m: 1000.0
  route:
  - x_m: -12953.5
    y_m: -6819.5
- id: a5
  profile: c172p
  start:
    x_m: 12972.1
    y_m: -18545.4
  heading_deg: 320.53689
  speed_mps: 50.0
  altitude_m: 1000.0
  route:
  - x_m: -6481.1
    y_m: 5084.2
planner:
  name: dmpc
  T_s: 5.0
  horizon: 30
  separation_L_m: 500.0
  goal_tolerance_m: 300.0
  order: scenario
  time_limit_s: 2.0
  mip_rel_gap: 0.05
simulation:
  duration_s: 1040.0
  linear_disturbance:
    mode: random
    fraction: 1.0
  fdm_hz: 120.0
  autopilot_hz: 40.0
  truth_hz: 10.0
  wind:
    north_mps: 0.0
    east_mps: 3.0
    down_mps: 0.0
  turbulence:
    severity: 2
    windspeed_20ft_mps: 5.0
link:
  enabled: true
outputs:
  dir: runs
