name: cross5_light
description: >-
  cross5 designed for light turbulence: the bound the c172p calibration gives for MIL-SPEC severity 3 at
  a 20-ft wind of 7.7 m/s (0.085 measured, F_w = 0.09 designed with) instead of the profile's 0.05, flown in
  the JSBSim world from calm air to severity 3, 20 seeds each. The horizon is 40 steps (cross5 ships 30):
  with the larger bound the force left to plan with is F - 3 sqrt2 F_w = 0.40 m/s^2 and the speed band is
  1.3 m/s narrower at each end: each aircraft alone could reach its exit fix in 24-27 steps, but in cross5's
  3 m/s wind the deviations the crossing needs no longer fit in 30 and the start has no feasible plan. Planning the five converging aircraft one after another finds a start for
  most seeds within the default 20 passes of the initialisation and for the last three of these 20 seeds
  at passes 33, 42 and 57: the campaign allows 60. Seeds are common across severities.
base: ../scenarios/cross5.yaml
seed: 0
seeds: 20
axes:
  simulation.turbulence.severity: [0, 1, 2, 3]
set:
  planner.disturbance_bound_mps2: 0.09
  planner.horizon: 40
  planner.options.init_passes: 60
  simulation.turbulence.windspeed_20ft_mps: 7.7
worlds: jsbsim
keep: report
