name: cross5_nominal_twin
description: >-
  cross5's planner without robust margins (planner.disturbance_bound_mps2 = 0: the nominal MPC) in its
  linear twin, against the same adversary as cross5_robust_twin: the air keeps the c172p's F_w.
base: ../scenarios/cross5.yaml
set:
  planner.disturbance_bound_mps2: 0.0
world: linear
seed: 0
adversary:
  kind: twin_disturbance
  frame: nearest
requirement: {builtin: separation}
optimizer: {name: NGOpt, batch: 2}
budget: 40
baseline: random
