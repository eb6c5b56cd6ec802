name: paper_crossing
description: >-
  The robust-DMPC paper's protocol as a campaign: random crossing instances (aircraft evenly spaced on
  a start segment, goals uniform on the opposite one), team sizes 2 to 7, 20 instances each, in the
  linear twin, scaled to Cessna 172s (8 km box, L = 500 m).
base:
  generator: paper_crossing
  params: {profile: c172p, length_m: 8000.0, width_m: 8000.0}
seed: 0
seeds: 20
axes:
  generator.team_size: [2, 3, 4, 5, 6, 7]
worlds: linear
keep: report
