# Biped-only suite made in stop 34 before any model was read on it (68 runs per
# contender): episodes of 40 s, twice the training's and the other suites' 20 s, with
# the pushes late (24 s), to check that nothing in the learned center depends on the
# episode's length; other slopes, hills, sinusoids, composites, irregular seeds and a
# larger initial noise (0.02).
# Run: taga-envs bench --config configs/bench/biped_long.yaml --biped-model models/biped_terrain.zip
name: biped_long
biped:
  duration: 40.0
  seeds: [191, 192]
  init_noise: 0.02
  slopes: [-0.17, -0.05, 0.06, 0.16]
  terrains: ["hill:0.08,-0.11@3", "sine:4.5,0.05", "sine:9.5,0.13", "slope:0.05@5+sine:5.5,0.05",
             "hill:0.07,-0.08@6+irregular:193,0.025", "slope:-0.11@4+irregular:194,0.02"]
  irregular_seeds: [195, 196, 197, 198]
  irregular_roughness: 0.053
  pushes: {forces: [-340.0, -260.0, 240.0, 350.0, 410.0], phases: [0.08, 0.38, 0.58, 0.88], start: 24.0, duration: 0.2}
pair: null
