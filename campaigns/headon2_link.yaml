name: headon2_link
description: >-
  headon2 over an impaired MAVLink link: packet loss x one-way latency, 5 seeds each, JSBSim world
  (the linear twin has no link). Shows where stale states and missed plan exchanges start to break
  the planner's assumptions.
base: ../scenarios/headon2.yaml
seed: 0
seeds: 5
axes:
  link.impairments.loss: [0.0, 0.1, 0.3, 0.5]
  link.impairments.latency_s: [0.0, 0.5, 1.0, 2.0]
set:
  link.enabled: true
worlds: jsbsim
keep: report
