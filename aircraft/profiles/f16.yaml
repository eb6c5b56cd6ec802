name: f16
description: General Dynamics F-16 (JSBSim f16, with its own fly-by-wire FCS)
jsbsim_model: f16
cruise_mps: 200.0
stall_mps: 60.0
v_min_mps: 160.0
v_max_mps: 240.0
f_lat_max_mps2: 9.8
f_along_max_mps2: 1.7
f_max_mps2: 1.5
f_max_rationale: TBD
f_w_mps2: 0.3
f_w_rationale: TBD
max_bank_deg: 45.0
max_pitch_deg: 15.0
stall_alpha_deg: 25.0
min_agl_m: 30.0
default_altitude_m: 6000.0
gains:
  alt_kp: 0.6
  pitch_kp: 6.0
  pitch_kd: 1.5
  hdot_kp: 2.0
  hdot_ki: 0.6
  thr_kp: 0.3
  climb_max_mps: 10.0
