name: c182
description: Cessna 182 Skylane (JSBSim c182), a heavier single with a constant-speed propeller.
jsbsim_model: c182
cruise_mps: 52.0
stall_mps: 27.0
v_min_mps: 46.0
v_max_mps: 56.0
f_lat_max_mps2: 4.57
f_along_max_mps2: 0.36
f_max_mps2: 0.3
f_max_rationale: "Along-track limits. Measured at 1500 m (tools/calibrate_airframe.py style level flight, altitude held): full throttle gives +0.43 m/s^2 at v_max 56 m/s, idle -0.72 m/s^2 at v_min 46 m/s; 25 deg bank gives 4.57 m/s^2 laterally. f_max = 0.4 (93 % of the full-throttle gain at v_max; the planner force polygon is isotropic so the weakest direction sets it)."
f_w_mps2: 0.05
f_w_rationale: "tools/calibrate_airframe.py c182 --T 5 (replan mode, 134 steps of turns, speed changes, S-turns and random inputs at f_max): calm air |w| per axis x/y p95 0.053/0.080, p99 0.087/0.091, max 0.153 m/s^2; MIL-SPEC severity 1 (20-ft wind 2.6 m/s) p95 0.059/0.083, max 0.126; severity 3 (7.7 m/s) p95 0.33/0.26, max 0.64. The robust margins need 3 sqrt2 F_w < f_max (F_w < 0.094); 0.05 leaves the planner 0.19 m/s^2 after tightening. Steps beyond 0.05 are expected in aggressive manoeuvres even in calm air and on most steps in severity-3 turbulence: the disturbance audit reports them."
max_bank_deg: 25.0
max_pitch_deg: 15.0
stall_alpha_deg: 16.0
min_agl_m: 5.0
default_altitude_m: 1500.0
gains:
  roll_kp: 3.0
  roll_kd: 0.6
  along_zeta: 1.2
  thr_kp: 0.6
  thr_ki: 0.1
