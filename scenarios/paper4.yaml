name: paper4
description: >-
  One instance of the DMPC paper's protocol scaled to real aircraft: four vehicles start evenly spaced on
  the segment (-5,5)-(-5,-5) heading +x, goals uniform on (5,5)-(5,-5) (seed 11); one paper unit = 600 m.
seed: 11
origin: {lat_deg: 38.0, lon_deg: -98.0, alt_m: 0.0}
aircraft:
  - id: v1
    profile: c172p
    start: {x_m: -3000.0, y_m: 3000.0}
    heading_deg: 90
    speed_mps: 50.0
    altitude_m: 1000.0
    goal: {x_m: 3000.0, y_m: -2228.6}
  - id: v2
    profile: c172p
    start: {x_m: -3000.0, y_m: 1000.0}
    heading_deg: 90
    speed_mps: 50.0
    altitude_m: 1000.0
    goal: {x_m: 3000.0, y_m: -4.4}
  - id: v3
    profile: c172p
    start: {x_m: -3000.0, y_m: -1000.0}
    heading_deg: 90
    speed_mps: 50.0
    altitude_m: 1000.0
    goal: {x_m: 3000.0, y_m: 609.0}
  - id: v4
    profile: c172p
    start: {x_m: -3000.0, y_m: -3000.0}
    heading_deg: 90
    speed_mps: 50.0
    altitude_m: 1000.0
    goal: {x_m: 3000.0, y_m: -2827.9}
planner:
  name: dmpc
  T_s: 5.0
  horizon: 32
  separation_L_m: 500.0
  goal_tolerance_m: 300.0
simulation:
  duration_s: 250.0
  turbulence: {severity: 1, windspeed_20ft_mps: 3.0}
