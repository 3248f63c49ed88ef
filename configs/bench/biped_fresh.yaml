# Biped-only suite made after models/biped_terrain.zip was committed and read on default
# and held out only: other slopes, hills, sinusoids, composites, irregular seeds and
# roughness, forward and backward pushes at other phases (86 runs per contender).
# Run: taga-envs bench --config configs/bench/biped_fresh.yaml --biped-model models/biped_terrain.zip
name: biped_fresh
biped:
  duration: 20.0
  seeds: [23, 24]
  init_noise: 0.01
  slopes: [-0.16, -0.09, -0.02, 0.06, 0.11, 0.14, 0.19]
  terrains: ["hill:0.1,-0.1@5", "hill:0.05,-0.14,3@2", "sine:3,0.04", "sine:7,0.12", "sine:10,0.18", "sine:16,0.2",
             "slope:-0.06@2+sine:9,0.07", "slope:0.1@4+irregular:91,0.03", "hill:0.11,-0.04@2+irregular:92,0.03",
             "slope:0.05@1+sine:4,0.03"]
  irregular_seeds: [31, 32, 33, 34, 35, 36]
  irregular_roughness: 0.06
  pushes: {forces: [120.0, 250.0, 360.0, -150.0, -300.0], phases: [0.05, 0.3, 0.55, 0.8], start: 7.0, duration: 0.2}
pair: null
