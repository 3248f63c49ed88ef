# Pushes on flat ground at ten phases: backward 200-350 N, forward 300 and 420 N (60 runs
# per contender), made after biped_fresh.yaml showed the headline falling to backward
# 300 N pushes that the fixed CPG survives.
# Run: taga-envs bench --config configs/bench/biped_pushes.yaml --biped-model models/biped_terrain.zip
name: biped_pushes
biped:
  duration: 20.0
  seeds: [23]
  init_noise: 0.01
  slopes: []
  terrains: []
  irregular_seeds: []
  irregular_roughness: 0.05
  pushes: {forces: [-350.0, -300.0, -250.0, -200.0, 300.0, 420.0], phases: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9], start: 7.0, duration: 0.2}
pair: null
