name: cross5_gusts
description: >-
  cross5 in JSBSim (Dryden severity 2 as shipped) with one discrete 1-cosine gust per aircraft on top,
  its onset, direction, amplitude (up to 8 m/s) and ramp (3-20 s) chosen by the search; requirement:
  the planner's assumption (1 - max ||w||/F_w). Random search at the same budget is the baseline.
base: ../scenarios/cross5.yaml
world: jsbsim
seed: 0
adversary:
  kind: gusts
  per_aircraft: 1
  amplitude_mps: [0.0, 8.0]
  length_s: [3.0, 20.0]
  onset_s: [0.0, 120.0]
requirement: {builtin: assumption}
optimizer: {name: NGOpt, batch: 2}
budget: 40
baseline: random
