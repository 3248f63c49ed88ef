# Biped-only suite made in stop 31 before the hard-example replay fine-tune's candidate was
# compared with the headline on it (126 runs per contender): other slopes, hills, sinusoids,
# composites, irregular seeds, pushes of both signs at five other phases.
# Run: taga-envs bench --config configs/bench/biped_fresh6.yaml --biped-model models/biped_terrain.zip
name: biped_fresh6
biped:
  duration: 20.0
  seeds: [121, 122]
  init_noise: 0.01
  slopes: [-0.17, -0.11, -0.03, 0.04, 0.07, 0.12, 0.16]
  terrains: ["hill:0.07,-0.1@3", "hill:0.05,-0.15,2.5@3", "sine:3,0.04", "sine:6,0.1", "sine:9,0.14",
             "sine:13,0.17", "slope:0.06@3+sine:5,0.05", "slope:-0.08@2+irregular:141,0.03",
             "hill:0.09,-0.07@3+irregular:142,0.025", "slope:0.13@3+irregular:143,0.02"]
  irregular_seeds: [131, 132, 133, 134, 135, 136]
  irregular_roughness: 0.054
  pushes: {forces: [-340.0, -305.0, -275.0, -230.0, 190.0, 280.0, 350.0, 410.0], phases: [0.15, 0.35, 0.55, 0.75, 0.95], start: 5.0, duration: 0.2}
pair: null
