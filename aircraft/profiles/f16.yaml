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
f_w_rationale: "tools/calibrate_airframe.py f16 --T 5 (replan mode, 168 steps): |w| per axis x/y calm air p95 0.261/0.137, p99 0.263/0.206, max 0.263 m/s^2, the largest on speed changes (turbine spool-up/down lag), turns below 0.08; MIL-SPEC severity 3 (--turbulence 3) p95 0.260/0.133, max 0.264. The robust margins need 3 sqrt2 F_w < f_max (F_w < 0.33); 0.2 leaves 0.55 m/s^2 after tightening and is exceeded on speed-change steps (30/168 calm), which the disturbance audit reports."
max_bank_deg: 45.0
max_pitch_deg: 15.0
stall_alpha_deg: 25.0
min_agl_m: 30.0
default_altitude_m: 6000.0
gains:
  along_wn_radps: 0.5
  alt_kp: 0.6
  pitch_kp: 6.0
  pitch_kd: 1.5
  balance_kp: 2.0
  balance_ki: 0.6
  speed_weight: 0.7
  lat_acc_k: 0.5
  preview_s: 0.6
  roll_kp: 1.2
  roll_kd: 0.25
  roll_ki: 0.0
  climb_max_mps: 10.0
  along_zeta: 1.2
  thr_kp: 0.3
  thr_ki: 0.1
  along_cmd_max_mps2: 6.0  # afterburner gives +6.4 m/s^2 at cruise: the default 1.2 (a light single's thrust) would cut the arrival planner's speed-ups
  acc_cmd_max_mps2: 10.0  # 45 deg bank gives 9.8 m/s^2: the default 8 cut the turns the arrival planner sizes for 7.2 plus corrections
  bank_rate_max_dps: 45.0  # the default 20 deg/s (light aircraft) takes 4.5 s to reverse a 45 deg bank; an S-turn then leaves the f16 300 m off its path
