name: c172p
description: Cessna 172P Skyhawk (JSBSim c172p), the default light single.
jsbsim_model: c172p
cruise_mps: 50.0
stall_mps: 25.0
v_min_mps: 44.0
v_max_mps: 56.0
f_lat_max_mps2: 4.57
f_along_max_mps2: 0.78
f_max_mps2: 0.5
f_max_rationale: "Along-track limits. tools/calibrate_airframe.py c172p --envelope (1000 m, altitude held): full throttle +1.10 m/s^2 at cruise and +0.90 at v_max 56 m/s, idle -0.95 at cruise and -0.78 at v_min 44 m/s; 25 deg bank gives 4.57 m/s^2 laterally. f_max = 0.5 (64 % of the weakest, idle at v_min): with 0.8 the calibration showed w up to 0.6 m/s^2 as the throttle saturated."
f_w_mps2: 0.05
f_w_rationale: "tools/calibrate_airframe.py c172p --T 5 (replan mode: the plan restarts from the measured state every step, as the DMPC does; 114 steps of 90-deg turns, speed changes across the band, S-turns and random inputs at f_max). |w| per axis x/y: calm air p95 0.039/0.020, p99 0.068/0.049, max 0.121 m/s^2 (worst: the first slow-down step); MIL-SPEC severity 1 (--turbulence 1 --windspeed 2.6) p95 0.141/0.053, max 0.183; severity 3 (--windspeed 7.7) p95 0.258/0.230, max 0.508; steady 9.4 m/s wind (--wind-north 5 --wind-east -8) p95 0.198/0.105, max 0.225 (a constant ground-speed plan through heading changes asks the airspeed to change by up to twice the wind). The robust margins need 3 sqrt2 F_w < f_max (F_w < 0.118); 0.05 (calm-air p95-p99) leaves 0.29 m/s^2 after tightening. Calm-air aggressive manoeuvres exceed it on a few steps, turbulence and wind on many: the disturbance audit reports them."
max_bank_deg: 25.0
max_pitch_deg: 15.0
stall_alpha_deg: 16.0
min_agl_m: 5.0
default_altitude_m: 1000.0
gains: {}
