# Biped-only suite made before the fine-tunes of docs/biped-agent-notes.md were read (94 runs
# per contender): other slopes, hills, sinusoids, composites, irregular seeds, pushes.
# Run: taga-envs bench --config configs/bench/biped_fresh2.yaml --biped-model models/biped_terrain.zip
name: biped_fresh2
biped:
  duration: 20.0
  seeds: [41, 42]
  init_noise: 0.01
  slopes: [-0.19, -0.13, -0.04, 0.04, 0.09, 0.16, 0.21]
  terrains: ["hill:0.07,-0.11@4", "hill:0.13,-0.06,5@3", "sine:2.5,0.03", "sine:5,0.09", "sine:9,0.15", "sine:14,0.19",
             "slope:0.07@2+sine:5,0.06", "slope:-0.12@3+irregular:93,0.04", "hill:0.09,-0.09@3+irregular:94,0.02",
             "slope:-0.05@2+sine:11,0.1"]
  irregular_seeds: [51, 52, 53, 54, 55, 56]
  irregular_roughness: 0.05
  pushes: {forces: [-330.0, -270.0, -180.0, 200.0, 340.0, 410.0], phases: [0.15, 0.45, 0.7, 0.95], start: 6.5, duration: 0.2}
pair: null
