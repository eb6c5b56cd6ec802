name: paper4_robust_twin
description: >-
  The robust DMPC of paper4 in its linear twin against an adversary that chooses the disturbance per
  planner step and axis inside the bound the planner assumes (the c172p's F_w = 0.05 m/s^2). The
  theorem says no such sequence can bring two aircraft closer than L: the search should find none.
base: ../scenarios/paper4.yaml
world: linear
seed: 0
adversary:
  kind: twin_disturbance
  frame: nearest
requirement: {builtin: separation}
optimizer: {name: NGOpt, batch: 2}
budget: 60
baseline: random
