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
f_max_rationale: "Along-track authority (harness calibrate c172p: throttle steps from a level trim at 1000 m, height held; c172p.calibration.yaml): full throttle +1.22 m/s^2 at v_min 44, +1.12 at cruise 50, +0.91 at v_max 56; idle -0.81 at 44, -0.96 at 50, -1.17 at 56; 25 deg bank gives 4.57 m/s^2 laterally. F = 0.78, the weakest along-track capability of the band (idle at v_min, 96 % of it): with 0.5 the cross5 geometry had no feasible robust plan at all. At 0.9 headroom the command recommends 48.5..56 m/s for this F; the band is kept at 44..56 because the autopilot's elevator trades height for the idle shortfall near v_min (flown at F across 44..56 in every calibration below: w stays as small at the band's ends as in its middle)."
f_w_mps2: 0.05
f_w_rationale: "harness calibrate c172p --v-band 44 56 [--turbulence S --windspeed W] --seed 0/1/2 (T = 5 s, re-planned from the measured state every step as the DMPC does; 251 steps of 90-degree turns at F at cruise and both band ends, speed changes across the band, reversals every step, random plans at and inside the force bound). Largest ||w||_inf over the three seeds (largest p99): calm 0.017 (0.015); MIL-SPEC severity 1, 3 m/s 0.023 (0.020); severity 2, 5 m/s with a 3 m/s steady wind (cross5's air) 0.038 (0.029); severity 3 ('light'), 7.7 m/s 0.085 (0.063); severity 4 ('moderate'), 15.4 m/s 0.28 (0.11); a 9.4 m/s steady wind in calm air 0.017. F_w = 0.05 covers calm air to severity 2 with a quarter to spare and leaves F - 3 sqrt2 F_w = 0.57 m/s^2 to plan with; severity 3 needs about 0.09 (0.40 left; designed with it and a 40-step horizon, paper4 and cross5 hold on 20 of 20 seeds in light turbulence, cross5 with up to 60 initialisation passes: campaigns/paper4_light.yaml, cross5_light.yaml), severity 4 more than the margin limit F / (3 sqrt2) = 0.184, so no robust plan can be promised there. The disturbance audit reports every step beyond it."
max_bank_deg: 25.0
max_pitch_deg: 15.0
stall_alpha_deg: 16.0
min_agl_m: 5.0
service_ceiling_m: 4100  # the type's service ceiling (m MSL)
default_altitude_m: 1000.0
gains: {}  # the autopilot defaults (aircraft/autopilot.py) are tuned on this airframe
