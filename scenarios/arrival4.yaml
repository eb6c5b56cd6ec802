# Simultaneous arrival, the seed-001 test case (Table 2): four vehicles, consensus on the arrival time.
#
# Headings: the seed's model (eq. 1) is x' = v cos(theta), y' = v sin(theta), so its heading angle theta
# is measured counter-clockwise from the x axis (east). Ours is clockwise from north:
#   heading_deg = 90 - degrees(theta):  pi/4 -> 45,  pi/6 -> 60,  3pi/8 -> 22.5,  pi/8 -> 67.5.
# Targets: the OCR lost them. They are placed north-east of the starts (where the initial headings point)
# so that the uncoordinated ETAs spread widely (~50 s at the Table 2 speeds) and one vehicle (uav2, the
# nearest and one of the fastest, as in the seed's narrative) cannot wait by slowing down alone: it must
# lengthen its path (an S-turn/dogleg; turns at 42.5 deg bank, the f16 profile allows 45).
# Speeds 150..250 m/s (Table 2) are planner options that narrow the f16 profile's band. Table 2's
# along-track limits of -8..8 m/s^2 are not what an f16 flies: at 3000 m, idle decelerates it by only
# 1.9 m/s^2 at 150 m/s and 3.2 at 200 m/s, and full afterburner gives +6.4 at 250 m/s (measured with
# tools/calibrate_airframe.py f16 --envelope, the profile's altitude set to 3000 m). A planner told -8
# slows too late for its turns and runs them wide (arrival_threat: 2.0 s spread in 6-DOF against 0.00
# in the linear twin); told -2..+5 it plans what the aircraft can do. Flying Table 2's values is one
# --set away: --set planner.options.accel_min_mps2=-8 --set planner.options.accel_max_mps2=8
# The baseline (no coordination) is the same file with
#   --set planner.options.coordination=false
name: arrival4
description: Seed 001 Table 2 - four f16 arrive at their targets at the same time by consensus on the ETA.
seed: 1
origin: {lat_deg: 36.2, lon_deg: -115.0, alt_m: 600.0}
aircraft:
  - {id: uav1, profile: f16, start: {x_m: 0.0, y_m: 0.0}, heading_deg: 45.0, speed_mps: 165.0, altitude_m: 3000.0, goal: {x_m: 11000.0, y_m: 11000.0}}
  - {id: uav2, profile: f16, start: {x_m: -1000.0, y_m: 2000.0}, heading_deg: 60.0, speed_mps: 212.0, altitude_m: 3300.0, goal: {x_m: 5000.0, y_m: 9800.0}}
  - {id: uav3, profile: f16, start: {x_m: 1000.0, y_m: 1000.0}, heading_deg: 22.5, speed_mps: 198.0, altitude_m: 3600.0, goal: {x_m: 12000.0, y_m: 12000.0}}
  - {id: uav4, profile: f16, start: {x_m: 1000.0, y_m: 0.0}, heading_deg: 67.5, speed_mps: 201.0, altitude_m: 3900.0, goal: {x_m: 13000.0, y_m: 7000.0}}
planner:
  name: arrival
  T_s: 1.0            # consensus and speed update every second (keep 1-2 s for this planner)
  horizon: 30         # 30 s of plan at 1 s spacing: enough for the autopilot between steps
  goal_tolerance_m: 150.0
  separation_L_m: 500.0
  options:
    replan_deviation_m: 300.0  # re-plan the path once 300 m off it: a 6-DOF f16 lags an S-turn by more than that
    topology: ring            # directed ring uav1 <- uav4 <- uav3 <- uav2 <- uav1 (each hears one)
    delay_s: 0.5              # communication delay on every edge
    gain: 1.0
    speed_min_mps: 150.0
    speed_max_mps: 250.0
    accel_min_mps2: -2.0     # the f16 at idle, not Table 2's -8 (see arrival4.yaml)
    accel_max_mps2: 5.0      # afterburner, with margin (+6.4 measured at v_max)
    lateral_accel_mps2: 9.0   # level turn at 42.5 deg bank (the f16 profile allows 45): R = 6.4 km at 240 m/s
simulation:
  duration_s: 200.0
  fdm_hz: 120.0
  autopilot_hz: 40.0
  truth_hz: 10.0
