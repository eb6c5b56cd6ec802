name: cross5_guarantee
description: >-
  The rate of cross5 runs held with every assumption holding, per turbulence severity (calm to
  moderate), in both worlds: the linear twin shows what the planner guarantees, JSBSim what survives.
base: ../scenarios/cross5.yaml
seed: 0
seeds: 20
axes:
  simulation.turbulence.severity: [0, 1, 2, 3]
worlds: both
keep: report
