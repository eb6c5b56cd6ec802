name: c182
description: Cessna 182 Skylane (JSBSim c182), a heavier single with a constant-speed propeller.
jsbsim_model: c182
cruise_mps: 52.0
stall_mps: 27.0
v_min_mps: 46.0
v_max_mps: 56.0
f_lat_max_mps2: 4.57
f_along_max_mps2: 0.39
f_max_mps2: 0.3
f_max_rationale: "Along-track limits. tools/calibrate_airframe.py c182 --envelope (1500 m, altitude held): full throttle +0.47 m/s^2 at cruise and +0.39 at v_max 56 m/s, idle -0.75 at cruise and -0.67 at v_min 46 m/s; 25 deg bank gives 4.57 m/s^2 laterally. f_max = 0.3 (77 % of the full-throttle gain at v_max, the weakest direction; the planner force polygon is isotropic)."
f_w_mps2: 0.04
f_w_rationale: "tools/calibrate_airframe.py c182 --T 5 (replan mode, 164 steps of turns, speed changes, S-turns and random inputs at f_max): |w| per axis x/y calm air p95 0.042/0.035, p99 0.060/0.047, max 0.085 m/s^2 (speed changes); MIL-SPEC severity 1 (--windspeed 2.6) p95 0.042/0.039, max 0.074; severity 3 (--windspeed 7.7) p95 0.28/0.24, max 0.65. The robust margins need 3 sqrt2 F_w < f_max (F_w < 0.071); 0.04 (calm p90-p95) leaves 0.13 m/s^2 after tightening; steps beyond it are reported by the disturbance audit."
max_bank_deg: 25.0
max_pitch_deg: 15.0
stall_alpha_deg: 16.0
min_agl_m: 5.0
default_altitude_m: 1500.0
gains:
  roll_kp: 4.0
  roll_kd: 0.8
  along_zeta: 1.2
  thr_kp: 0.6
  thr_ki: 0.1
