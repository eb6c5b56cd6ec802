name: paper4_light
description: >-
  Light turbulence (MIL-SPEC severity 3, 20-ft wind 7.7 m/s, as the c172p calibration flew it) on paper4 in
  the JSBSim world, with the profile's bound F_w = 0.05 (calibrated for calm air to severity 2) against
  the bound its calibration gives for severity 3 (0.085 measured, 0.09 designed with): what the guarantee
  costs in rougher air. The horizon is 40 steps (paper4 ships 32): with the larger bound's tighter speed
  band and force, v3's goal is at the edge of a 32-step reach, and a seed whose trimmed start is a little
  slow has no feasible start at all (11/20 held with 32 steps, 17/20 with 36).
base: ../scenarios/paper4.yaml
seed: 0
seeds: 20
axes:
  planner.disturbance_bound_mps2: [0.05, 0.09]
set:
  planner.horizon: 40
  simulation.turbulence.severity: 3
  simulation.turbulence.windspeed_20ft_mps: 7.7
worlds: jsbsim
keep: report
