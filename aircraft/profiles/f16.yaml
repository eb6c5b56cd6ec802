name: f16
description: General Dynamics F-16 (JSBSim f16, with its own fly-by-wire FCS)
jsbsim_model: f16
cruise_mps: 200.0
stall_mps: 60.0
v_min_mps: 150.0
v_max_mps: 250.0
f_lat_max_mps2: 9.8
f_along_max_mps2: 1.52
f_max_mps2: 1.4
f_max_rationale: "Along-track deceleration limits (no speed brake in the command set). tools/calibrate_airframe.py f16 --envelope (6000 m, altitude held): idle -2.43 m/s^2 at cruise 200 m/s and -1.52 at v_min 150 m/s; full throttle (afterburner) +6.4 at cruise, +5.6 at v_max 250 m/s; 45 deg bank gives 9.8 m/s^2 laterally. f_max = 1.4 (92 % of the idle deceleration at v_min). The band 150..250 m/s is the arrival case of seed 001."
f_w_mps2: 0.2
f_w_rationale: "harness calibrate f16 [--turbulence 3 --windspeed 7.7] (T = 5 s, replan mode, 427 steps of turns at F, speed changes, reversals and random plans at and inside the force bound in 158..250 m/s; f16.calibration.yaml): largest ||w||_inf calm 0.091 (p99 0.072), MIL-SPEC severity 3 0.125 (p99 0.089), the largest on random plans at the force bound and turns at v_max. F_w = 0.2 covers both and leaves F - 3 sqrt2 F_w = 0.55 m/s^2 (limit F_w < 0.33). At the arrival planner's T = 1 s (harness calibrate f16 --T 1) the same manoeuvres give up to 2.9 (p50 0.08, p90 1.2): a 1-s step leaves no time for a bank reversal, so no F_w below the margin limit covers T = 1 and the arrival scenarios' ratios say so; the gains are chosen for those scenarios' arrival spread instead (gains below)."
max_bank_deg: 45.0
max_pitch_deg: 15.0
stall_alpha_deg: 25.0
min_agl_m: 30.0
service_ceiling_m: 15240  # the type's service ceiling (m MSL)
default_altitude_m: 6000.0
gains:
  along_wn_radps: 0.5
  alt_kp: 0.6
  pitch_kp: 6.0
  pitch_kd: 1.5
  balance_kp: 2.0
  balance_ki: 0.6
  # Throttle on speed, elevator on height (speed_weight 0): the turbine answers the throttle fast enough
  # for the arrival planner, and flying speed with the elevator (0.7) traded 15 m of height and put the
  # arrival spread at 2.4 s (arrival4), 5.8 s (arrival_threat), 2.8 s (arrival_dropout); with 0 it is
  # 0.05, 0.04 and 0.03 s.
  speed_weight: 0.0
  # Its fly-by-wire roll channel lags more than a Cessna's ailerons: a longer preview (when the world
  # passes the plan's acceleration ahead) halved the T = 1 reversal w (harness calibrate f16 --T 1).
  preview_s: 0.6
  roll_kp: 1.2
  roll_kd: 0.25
  # The FCS holds the bank itself; an integral on top wound up in the arrival planner's 42.5-degree turns
  # and overshot the 45-degree limit by 3 degrees (arrival4).
  roll_ki: 0.0
  climb_max_mps: 10.0
  along_zeta: 1.2
  thr_kp: 0.3
  thr_ki: 0.1
  along_cmd_max_mps2: 6.0  # afterburner gives +6.4 m/s^2 at cruise: the default 1.2 (a light single's thrust) would cut the arrival planner's speed-ups
  acc_cmd_max_mps2: 10.0  # 45 deg bank gives 9.8 m/s^2: the default 8 cut the turns the arrival planner sizes for 7.2 plus corrections
  bank_rate_max_dps: 45.0  # 20 deg/s took 4.5 s to reverse a 45 deg bank; an S-turn then left the f16 300 m off its path
