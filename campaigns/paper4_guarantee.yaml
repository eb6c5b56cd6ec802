name: paper4_guarantee
description: >-
  paper4 (four Cessna 172s, the DMPC paper's crossing at aircraft scale) in the JSBSim world with the
  shipped c172p profile and its bound F_w = 0.05, 20 seeds in calm air and at MIL-SPEC severity 1 (the
  scenario's own air) and 2, the 20-ft wind at the scenario's 3 m/s: the rate of runs held with every
  assumption holding. Seeds are common across severities.
base: ../scenarios/paper4.yaml
seed: 0
seeds: 20
axes:
  simulation.turbulence.severity: [0, 1, 2]
worlds: jsbsim
keep: report
