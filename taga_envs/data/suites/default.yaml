# Full benchmark (a few minutes on 2 cores). Add biped.model / pair.model (a shipped model's
# name or a model.zip) for the learned contenders, or pass --biped-model / --pair-model:
#   taga-envs bench --suite default --biped-model biped_terrain --pair-model pair_sync
name: bench
biped:
  duration: 20.0
  seeds: [0, 1]
  init_noise: 0.01
  slopes: [-0.20, -0.15, -0.10, -0.05, 0.0, 0.05, 0.10, 0.15, 0.20]
  terrains: ["hill:0.09,-0.09@3", "sine:8,0.08", "sine:8,0.16"]
  irregular_seeds: [1, 2, 3, 4, 5, 6, 7, 8]
  irregular_roughness: 0.04
  pushes: {forces: [200.0, 280.0, 400.0], phases: [0.0, 0.25, 0.5, 0.75], start: 8.0, duration: 0.2}
pair:
  duration: 40.0
  seeds: [0]
  mismatches: [{u0_offset: 0.15}, {u0_offset: -0.3}, {leg_scale: 1.03}, {mass_scale: 1.1}]
  phase_offsets: [0.3, -0.3, 0.45]
