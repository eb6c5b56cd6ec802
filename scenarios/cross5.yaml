name: cross5
description: >-
  Five Cessna 172s converge on one area from five bearings 72 degrees apart, all at the same altitude,
  each bound for the point diametrically opposite its start: flown straight they would all meet at the
  centre at the same time, so the planner must deviate them. Goals are exit fixes: an aircraft that
  reaches its fix leaves the sector (and the problem).
seed: 7
origin: {lat_deg: 38.0, lon_deg: -98.0, alt_m: 0.0}
aircraft:
  - id: a1
    profile: c172p
    start: {x_m: 0.0, y_m: 3500.0}
    heading_deg: 180
    speed_mps: 50.0
    altitude_m: 1000.0
    goal: {x_m: -0.0, y_m: -3500.0}
  - id: a2
    profile: c172p
    start: {x_m: 3328.7, y_m: 1081.6}
    heading_deg: 252
    speed_mps: 50.0
    altitude_m: 1000.0
    goal: {x_m: -3328.7, y_m: -1081.6}
  - id: a3
    profile: c172p
    start: {x_m: 2057.2, y_m: -2831.6}
    heading_deg: 324
    speed_mps: 50.0
    altitude_m: 1000.0
    goal: {x_m: -2057.2, y_m: 2831.6}
  - id: a4
    profile: c172p
    start: {x_m: -2057.2, y_m: -2831.6}
    heading_deg: 36
    speed_mps: 50.0
    altitude_m: 1000.0
    goal: {x_m: 2057.2, y_m: 2831.6}
  - id: a5
    profile: c172p
    start: {x_m: -3328.7, y_m: 1081.6}
    heading_deg: 108
    speed_mps: 50.0
    altitude_m: 1000.0
    goal: {x_m: 3328.7, y_m: -1081.6}
planner:
  name: dmpc
  T_s: 5.0
  horizon: 30
  separation_L_m: 500.0
  goal_tolerance_m: 300.0
  order: scenario
  time_limit_s: 2.0
  mip_rel_gap: 0.05
  options:
    # Five aircraft converge on one point, each nearly straight at its goal: starting each initialising
    # solve in the goal-facing minimum-speed sectors quarters the initialisation's HiGHS work here.
    init_goal_sectors: true
simulation:
  duration_s: 300.0
  fdm_hz: 120.0
  autopilot_hz: 40.0
  truth_hz: 10.0
  wind: {north_mps: 0.0, east_mps: 3.0, down_mps: 0.0}
  turbulence: {severity: 2, windspeed_20ft_mps: 5.0}
  linear_disturbance: {mode: random, fraction: 1.0}
link:
  enabled: true
outputs:
  dir: runs
