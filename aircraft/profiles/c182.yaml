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
f_w_rationale: "harness calibrate c182 --v-band 46 56 [--turbulence S --windspeed W] (T = 5 s, replan mode, 459 steps of turns at F, speed changes, reversals and random plans at and inside the force bound), largest ||w||_inf (p99): calm 0.016 (0.015); severity 1, 3 m/s 0.023 (0.017); severity 2, 5 m/s 0.035 (0.027); severity 3 ('light'), 7.7 m/s 0.075 (0.062). The robust margins need 3 sqrt2 F_w < F (F_w < 0.071); 0.04 covers calm air to severity 2 and leaves 0.13 m/s^2 to plan with; severity 3 is beyond what F = 0.3 can absorb. Steps beyond it are reported by the disturbance audit."
max_bank_deg: 25.0
max_pitch_deg: 15.0
stall_alpha_deg: 16.0
min_agl_m: 5.0
service_ceiling_m: 5500  # the type's service ceiling (m MSL)
default_altitude_m: 1500.0
gains:
  # a heavier roll response than the c172p's: faster roll and more damping halved the severity-3 w
  # (0.46 -> 0.075 m/s^2 with the defaults -> these, harness calibrate c182 --turbulence 3 --windspeed 7.7)
  roll_kp: 4.0
  roll_kd: 0.8
  along_zeta: 1.2
  thr_kp: 0.6
  thr_ki: 0.1
