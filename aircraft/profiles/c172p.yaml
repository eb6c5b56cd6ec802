name: c172p
description: Cessna 172P Skyhawk (JSBSim c172p), the default light single.
jsbsim_model: c172p
cruise_mps: 50.0
stall_mps: 25.0
v_min_mps: 44.0
v_max_mps: 56.0
f_lat_max_mps2: 4.57
f_along_max_mps2: 0.78
f_max_mps2: 0.78
f_max_rationale: "Along-track limits. tools/calibrate_airframe.py c172p --envelope (1000 m, altitude held): full throttle +1.10 m/s^2 at cruise and +0.90 at v_max 56 m/s, idle -0.95 at cruise and -0.78 at v_min 44 m/s; 25 deg bank gives 4.57 m/s^2 laterally. f_max = 0.78, the weakest along-track capability of the band (idle at v_min): with 0.5 the cross5 geometry had no feasible robust plan at all (measured: sequential and centralized initialisation both fail; 0.8 initialised in ~5 s with 0 infeasible sub-problems in the linear twin). The price: a plan at the force bound leaves the autopilot no throttle headroom, and a calibration with f_max 0.8 showed w up to 0.6 m/s^2 as the throttle saturated; the disturbance audit reports it."
f_w_mps2: 0.05
f_w_rationale: "tools/calibrate_airframe.py c172p --T 5 (replan mode: the plan restarts from the measured state every step, as the DMPC does; 114 steps of 90-deg turns, speed changes across the band, S-turns and random inputs at f_max). |w| per axis x/y: calm air p95 0.091/0.029, p99 0.132/0.046, max 0.150 m/s^2 (speed changes: the throttle path is slow, turns stay below 0.02); MIL-SPEC severity 1 (--turbulence 1 --windspeed 2.6) p95 0.090/0.043, max 0.201; severity 3 (--windspeed 7.7) p95 0.192/0.184, max 0.366; steady 9.4 m/s wind (--wind-north 5 --wind-east -8) p95 0.093/0.033, max 0.147 (airspeed down to 37.7 m/s: a constant ground-speed plan through heading changes asks the airspeed to change by up to twice the wind). Fixed-plan mode (--mode fixed) p95 0.161/0.287, max 0.386. The robust margins need 3 sqrt2 F_w < f_max (F_w < 0.118); 0.05 leaves 0.29 m/s^2 after tightening and is exceeded on 13 % of these deliberately aggressive calm-air steps (speed changes) and on most turbulent ones: the disturbance audit reports them."
max_bank_deg: 25.0
max_pitch_deg: 15.0
stall_alpha_deg: 16.0
min_agl_m: 5.0
default_altitude_m: 1000.0
gains: {}
