# Biped-only suite made in stop 35 before any model was read on it: other slopes, hills,
# sinusoids, composites and irregular seeds, and 0.2-s pushes of both signs at five other
# phases, later (12 s) than in the earlier suites, with more initial noise.
# Run: taga-envs bench --config configs/bench/biped_fresh9.yaml --biped-model models/biped_terrain.zip
name: biped_fresh9
biped:
  duration: 22.0
  seeds: [191, 192]
  init_noise: 0.015
  slopes: [-0.18, -0.06, 0.07, 0.17]
  terrains: ["hill:0.07,-0.1@5", "sine:5,0.05", "sine:10,0.13", "slope:0.06@3+sine:9,0.07",
             "hill:0.08,-0.08@2+irregular:191,0.025", "slope:-0.12@2+sine:4,0.04"]
  irregular_seeds: [191, 192, 193, 194, 195, 196]
  irregular_roughness: 0.05
  pushes: {forces: [-380.0, -340.0, -320.0, 260.0, 450.0, 560.0], phases: [0.05, 0.2, 0.45, 0.6, 0.85], start: 12.0, duration: 0.2}
pair: null
