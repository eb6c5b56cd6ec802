# Simultaneous arrival with a drop-out: the arrival4 case (seed 001 Table 2, headings converted as in
# arrival4.yaml: heading_deg = 90 - degrees(theta)), with uav1 (the latest, the one pulling the team's
# time up) leaving the problem at t = 6 s, while the team is still agreeing (single point failure).
# The directed ring loses a node; its out-neighbour (uav2) listens to uav1's own in-neighbour (uav4)
# instead (local repair, no central node) and the remaining three re-agree on an earlier time.
# Baseline: --set planner.options.coordination=false
name: arrival_dropout
description: arrival4 with uav1 dropping out at 6 s, mid-agreement; the other three re-agree and arrive together.
seed: 2
origin: {lat_deg: 36.2, lon_deg: -115.0, alt_m: 600.0}
aircraft:
  - {id: uav1, profile: f16, start: {x_m: 0.0, y_m: 0.0}, heading_deg: 45.0, speed_mps: 165.0, altitude_m: 3000.0, goal: {x_m: 11000.0, y_m: 11000.0}, drop_out_s: 6.0}
  - {id: uav2, profile: f16, start: {x_m: -1000.0, y_m: 2000.0}, heading_deg: 60.0, speed_mps: 212.0, altitude_m: 3300.0, goal: {x_m: 5000.0, y_m: 9800.0}}
  - {id: uav3, profile: f16, start: {x_m: 1000.0, y_m: 1000.0}, heading_deg: 22.5, speed_mps: 198.0, altitude_m: 3600.0, goal: {x_m: 12000.0, y_m: 12000.0}}
  - {id: uav4, profile: f16, start: {x_m: 1000.0, y_m: 0.0}, heading_deg: 67.5, speed_mps: 201.0, altitude_m: 3900.0, goal: {x_m: 13000.0, y_m: 7000.0}}
planner:
  name: arrival
  T_s: 1.0
  horizon: 30
  goal_tolerance_m: 150.0
  separation_L_m: 500.0
  options:
    replan_deviation_m: 300.0  # re-plan the path once 300 m off it: a 6-DOF f16 lags an S-turn by more than that
    topology: ring
    delay_s: 0.5
    gain: 1.0
    speed_min_mps: 150.0
    speed_max_mps: 250.0
    accel_min_mps2: -2.0     # the f16 at idle, not Table 2's -8 (see arrival4.yaml)
    accel_max_mps2: 5.0      # afterburner, with margin (+6.4 measured at v_max)
    lateral_accel_mps2: 9.0
simulation:
  duration_s: 200.0
  fdm_hz: 120.0
  autopilot_hz: 40.0
  truth_hz: 10.0
