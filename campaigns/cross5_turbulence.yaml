name: cross5_turbulence
description: >-
  Does the DMPC separation guarantee survive 6-DOF flight in turbulence? cross5 (five Cessna 172s
  converging) in the JSBSim world, 40 seeds at each Dryden severity 0 (off) to 4, the 20 ft wind at
  5 m/s. Seeds are common across severities, so each severity flies the same 40 instances.
base: ../scenarios/cross5.yaml
seed: 0
seeds: 40
axes:
  simulation.turbulence.severity: [0, 1, 2, 3, 4]
set:
  simulation.turbulence.windspeed_20ft_mps: 5.0
worlds: jsbsim
keep: report
