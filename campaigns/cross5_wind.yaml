name: cross5_wind
description: >-
  cross5 in the JSBSim world under random steady winds (east and north components drawn uniformly
  within +-8 m/s) and a random turbulence severity: 60 sampled conditions, one seed each.
base: ../scenarios/cross5.yaml
seed: 1
seeds: 1
sample: 60
axes:
  simulation.wind.east_mps: {uniform: [-8.0, 8.0]}
  simulation.wind.north_mps: {uniform: [-8.0, 8.0]}
  simulation.turbulence.severity: [0, 1, 2, 3]
worlds: jsbsim
keep: report
