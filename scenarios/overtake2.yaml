name: overtake2
description: >-
  Overtaking: a Cessna 182 starts 600 m behind a Cessna 172 on the same track and altitude and is bound
  for a fix beyond the 172's; it flies faster, so it must pass, and the planner must keep it out of the
  172's box while it does.
seed: 5
origin: {lat_deg: 38.0, lon_deg: -98.0, alt_m: 0.0}
aircraft:
  - id: slow
    profile: c172p
    start: {x_m: -2400.0, y_m: 0.0}
    heading_deg: 90
    speed_mps: 45.0
    altitude_m: 1000.0
    goal: {x_m: 3000.0, y_m: 0.0}
  - id: fast
    profile: c182
    start: {x_m: -3000.0, y_m: 0.0}
    heading_deg: 90
    speed_mps: 51.0
    altitude_m: 1000.0
    goal: {x_m: 4500.0, y_m: 0.0}
planner:
  name: dmpc
  T_s: 5.0
  horizon: 30
  separation_L_m: 500.0
  goal_tolerance_m: 300.0
simulation:
  duration_s: 250.0
  turbulence: {severity: 1, windspeed_20ft_mps: 3.0}
