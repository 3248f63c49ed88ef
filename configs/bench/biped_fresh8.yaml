# Biped-only suite made in stop 34 before any model was read on it (126 runs per
# contender): other slopes, hills, sinusoids, composites, irregular seeds, and pushes of
# both signs at five other phases, shorter (0.12 s) and later (9 s) than in the earlier suites.
# Run: taga-envs bench --config configs/bench/biped_fresh8.yaml --biped-model models/biped_terrain.zip
name: biped_fresh8
biped:
  duration: 20.0
  seeds: [161, 162]
  init_noise: 0.01
  slopes: [-0.2, -0.14, -0.08, -0.01, 0.03, 0.1, 0.2]
  terrains: ["hill:0.11,-0.08@2", "hill:0.05,-0.11,6@4", "sine:3.3,0.035", "sine:7.5,0.1", "sine:12,0.17",
             "sine:16,0.2", "slope:-0.09@4+sine:6.5,0.06", "slope:0.12@2+irregular:181,0.03",
             "hill:0.1,-0.06@3+irregular:182,0.02", "slope:-0.16@3+irregular:183,0.02"]
  irregular_seeds: [171, 172, 173, 174, 175, 176]
  irregular_roughness: 0.057
  pushes: {forces: [-560.0, -480.0, -400.0, -300.0, 330.0, 500.0, 620.0, 720.0], phases: [0.12, 0.32, 0.52, 0.72, 0.92], start: 9.0, duration: 0.12}
pair: null
