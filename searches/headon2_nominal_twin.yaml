name: headon2_nominal_twin
description: >-
  The nominal MPC (the planner assumes no disturbance: no robust margins) flown in the linear twin of
  headon2 as shipped (its own seed) against an adversary that chooses the disturbance per planner step
  and axis within 0.15 m/s^2, three times the c172p's F_w. The search starts from mode worst_case's
  vertex sequence (all +1 in the frame 'nearest') and improves on it.
base: ../scenarios/headon2.yaml
set:
  planner.disturbance_bound_mps2: 0.0
world: linear
seed: 1
seed_pairing: scenario
adversary:
  kind: twin_disturbance
  bound_mps2: 0.15
  frame: nearest
  hold_steps: 2
requirement: {builtin: separation}
optimizer: {name: NGOpt, batch: 2}
budget: 8
