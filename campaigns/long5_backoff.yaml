name: long5_backoff
description: long5 in the JSBSim world, 3 seeds in calm air and in light turbulence, the route MILP's back-off on and off.
base: ../scenarios/long5.yaml
seed: 0
seeds: 3
axes:
  simulation.turbulence.severity: [0, 3]
  planner.options.milp_backoff: [8, 0]
set:
  simulation.turbulence.windspeed_20ft_mps: 7.7
worlds: jsbsim
keep: report
