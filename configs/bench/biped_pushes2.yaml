# Biped-only push suite made in stop 34 before any model was read on it (60 runs per
# contender): pushes of 0.3 s (the longest the training draws; the earlier suites push
# for 0.2 s) of both signs at ten phases, flat ground, from 10 s.
# Run: taga-envs bench --config configs/bench/biped_pushes2.yaml --biped-model models/biped_terrain.zip
name: biped_pushes2
biped:
  duration: 20.0
  seeds: [27]
  init_noise: 0.01
  slopes: []
  terrains: []
  irregular_seeds: []
  irregular_roughness: 0.05
  pushes: {forces: [-240.0, -200.0, -160.0, -120.0, 180.0, 250.0, 290.0], phases: [0.03, 0.13, 0.23, 0.33, 0.43, 0.53, 0.63, 0.73, 0.83, 0.93], start: 10.0, duration: 0.3}
pair: null
