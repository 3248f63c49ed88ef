# Biped-only suite made after two fine-tunes had been read on biped_fresh, biped_pushes and
# biped_fresh2, to judge the better of them against the headline (84 runs per contender).
# Run: taga-envs bench --config configs/bench/biped_fresh3.yaml --biped-model models/biped_terrain.zip
name: biped_fresh3
biped:
  duration: 20.0
  seeds: [61, 62]
  init_noise: 0.01
  slopes: [-0.17, -0.11, -0.06, 0.02, 0.07, 0.13, 0.18]
  terrains: ["hill:0.08,-0.13@3", "sine:6,0.11", "sine:11,0.16", "slope:0.04@2+sine:7,0.08", "slope:-0.08@3+irregular:95,0.03",
             "hill:0.1,-0.07@4+irregular:96,0.03"]
  irregular_seeds: [71, 72, 73, 74]
  irregular_roughness: 0.055
  pushes: {forces: [-320.0, -290.0, -240.0, 260.0, 380.0], phases: [0.05, 0.25, 0.5, 0.65, 0.85], start: 7.5, duration: 0.2}
pair: null
