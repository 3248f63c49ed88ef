# Biped-only suite made in stop 32 before any model of the one-run recipe (biped_terrain.yaml
# with its replay stage) was read (126 runs per contender): other slopes, hills, sinusoids,
# composites, irregular seeds, pushes of both signs at five other phases.
# Run: taga-envs bench --config configs/bench/biped_fresh7.yaml --biped-model models/biped_terrain.zip
name: biped_fresh7
biped:
  duration: 20.0
  seeds: [141, 142]
  init_noise: 0.01
  slopes: [-0.19, -0.13, -0.06, 0.02, 0.09, 0.14, 0.19]
  terrains: ["hill:0.08,-0.09@4", "hill:0.04,-0.13,3@3", "sine:2.5,0.03", "sine:5,0.08", "sine:11,0.15",
             "sine:15,0.19", "slope:0.09@3+sine:4,0.04", "slope:-0.12@2+irregular:161,0.025",
             "hill:0.06,-0.1@4+irregular:162,0.03", "slope:0.17@3+irregular:163,0.015"]
  irregular_seeds: [151, 152, 153, 154, 155, 156]
  irregular_roughness: 0.05
  pushes: {forces: [-360.0, -320.0, -290.0, -250.0, 210.0, 300.0, 370.0, 430.0], phases: [0.05, 0.25, 0.45, 0.65, 0.85], start: 6.0, duration: 0.2}
pair: null
