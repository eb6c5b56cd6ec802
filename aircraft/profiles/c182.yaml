name: c182
description: Cessna 182 Skylane (JSBSim c182), a heavier single with a constant-speed propeller.
jsbsim_model: c182
cruise_mps: 52.0
stall_mps: 27.0
v_min_mps: 46.0
v_max_mps: 56.0
f_lat_max_mps2: 4.57
f_along_max_mps2: 0.43
f_max_mps2: 0.4
f_max_rationale: TBD
f_w_mps2: 0.1
f_w_rationale: TBD
max_bank_deg: 25.0
max_pitch_deg: 15.0
stall_alpha_deg: 16.0
min_agl_m: 5.0
default_altitude_m: 1500.0
gains:
  roll_kp: 3.0
  roll_kd: 0.6
