# Biped-only suite made in stop 28 before the shadow trainings' candidate was compared with
# the headline (126 runs per contender): other slopes, hills, sinusoids, composites,
# irregular seeds, pushes of both signs at five other phases.
# Run: taga-envs bench --config configs/bench/biped_fresh5.yaml --biped-model models/biped_terrain.zip
name: biped_fresh5
biped:
  duration: 20.0
  seeds: [101, 102]
  init_noise: 0.01
  slopes: [-0.19, -0.13, -0.06, 0.02, 0.09, 0.14, 0.18]
  terrains: ["hill:0.1,-0.08@3", "hill:0.06,-0.13,3@3", "sine:2.2,0.025", "sine:5,0.08", "sine:10,0.15",
             "sine:15,0.19", "slope:-0.05@3+sine:4,0.04", "slope:0.1@2+irregular:111,0.03",
             "hill:0.08,-0.06@3+irregular:112,0.03", "slope:-0.14@3+irregular:113,0.02"]
  irregular_seeds: [114, 115, 116, 117, 118, 119]
  irregular_roughness: 0.052
  pushes: {forces: [-330.0, -290.0, -260.0, -200.0, 210.0, 300.0, 370.0, 430.0], phases: [0.05, 0.25, 0.45, 0.65, 0.9], start: 6.0, duration: 0.2}
pair: null
