# Simultaneous arrival around a threat: the arrival4 case (seed 001 Table 2, headings converted as in
# arrival4.yaml) with a no-fly circle of 2 km radius on uav4's straight line to its target. uav4 plans
# the detour (visibility graph around the circle, corners rounded to its turn radius), its longer path
# raises its ETA, and the consensus moves the whole team's arrival time accordingly.
# Baseline: --set planner.options.coordination=false (uav4 still flies the detour, at its own speed).
name: arrival_threat
description: arrival4 with a threat circle across uav4's route; the detour is planned and the team still arrives together.
seed: 3
origin: {lat_deg: 36.2, lon_deg: -115.0, alt_m: 600.0}
aircraft:
  - {id: uav1, profile: f16, start: {x_m: 0.0, y_m: 0.0}, heading_deg: 45.0, speed_mps: 165.0, altitude_m: 3000.0, goal: {x_m: 11000.0, y_m: 11000.0}}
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
    threat_margin_m: 300.0    # keep 300 m outside the circle (the autopilot's cross-track error)
    threats:
      - {x_m: 9500.0, y_m: 4000.0, radius_m: 2000.0}
simulation:
  duration_s: 240.0
  fdm_hz: 120.0
  autopilot_hz: 40.0
  truth_hz: 10.0
