name: paper4_stl_twin
description: >-
  paper4's robust DMPC in its linear twin with v1's start heading within +-5 deg, the sub-problem order
  free and the disturbance chosen (held 3 steps) inside the planner's bound; an STL requirement: the
  truth samples' separation stays at L or more, and v1 stays in its speed band.
base: ../scenarios/paper4.yaml
world: linear
seed: 0
space:
  aircraft.0.heading_deg: {uniform: [85.0, 95.0]}
  planner.order: {choice: [scenario, random]}
adversary:
  kind: twin_disturbance
  hold_steps: 3
requirement:
  stl: "always ((sep >= L) and (speed_v1 <= vmax_v1))"
optimizer: {name: NGOpt, batch: 2}
budget: 20
