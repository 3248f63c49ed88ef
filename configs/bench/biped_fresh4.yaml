# Biped-only suite made in stop 27 before the absolute-price trainings were read, to judge
# them against the headline (96 runs per contender): other slopes, hills, sinusoids,
# composites, irregular seeds, pushes of both signs at four phases.
# Run: taga-envs bench --config configs/bench/biped_fresh4.yaml --biped-model models/biped_terrain.zip
name: biped_fresh4
biped:
  duration: 20.0
  seeds: [81, 82]
  init_noise: 0.01
  slopes: [-0.21, -0.15, -0.09, -0.03, 0.05, 0.11, 0.15, 0.19]
  terrains: ["hill:0.09,-0.12@3", "hill:0.12,-0.05,4@2", "sine:3.5,0.05", "sine:8,0.13", "sine:13,0.17",
             "slope:0.06@3+sine:6,0.07", "slope:-0.1@2+irregular:97,0.035", "hill:0.07,-0.1@4+irregular:98,0.025"]
  irregular_seeds: [83, 84, 85, 86]
  irregular_roughness: 0.058
  pushes: {forces: [-345.0, -310.0, -280.0, -220.0, 230.0, 320.0, 400.0], phases: [0.1, 0.3, 0.55, 0.8], start: 7.0, duration: 0.2}
pair: null
