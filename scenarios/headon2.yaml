name: headon2
description: >-
  Two Cessna 172s head-on on the same track at the same altitude, 8 km apart: the planner must move at
  least one of them off the line.
seed: 3
origin: {lat_deg: 38.0, lon_deg: -98.0, alt_m: 0.0}
aircraft:
  - id: west
    profile: c172p
    start: {x_m: -3500.0, y_m: 0.0}
    heading_deg: 90
    speed_mps: 50.0
    altitude_m: 1000.0
    goal: {x_m: 3500.0, y_m: 0.0}
  - id: east
    profile: c172p
    start: {x_m: 3500.0, y_m: 0.0}
    heading_deg: 270
    speed_mps: 50.0
    altitude_m: 1000.0
    goal: {x_m: -3500.0, y_m: 0.0}
planner:
  name: dmpc
  T_s: 5.0
  horizon: 30
  separation_L_m: 500.0
  goal_tolerance_m: 300.0
simulation:
  duration_s: 250.0
  turbulence: {severity: 2, windspeed_20ft_mps: 5.0}
