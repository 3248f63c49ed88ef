# Held-out benchmark: conditions neither the default suite nor the training terrain draws
# exactly (other slopes, hills, sinusoids, composites, irregular seeds, push sizes and
# phases; other pair mismatches and start phases, anti-phase included).
# Run: taga-envs bench --suite heldout --biped-model biped_terrain --pair-model pair_sync
name: heldout
biped:
  duration: 20.0
  seeds: [7, 8]
  init_noise: 0.01
  slopes: [-0.18, -0.12, -0.07, 0.03, 0.08, 0.12, 0.17, 0.22]
  terrains: ["hill:0.06,-0.12@4", "hill:0.12,-0.05,4@2", "sine:4,0.06", "sine:6,0.1", "sine:12,0.14",
             "slope:0.08@3+sine:6,0.05", "slope:-0.1@2+irregular:77,0.03", "hill:0.08,-0.08@3+sine:5,0.04"]
  irregular_seeds: [11, 12, 13, 14, 15, 16]
  irregular_roughness: 0.05
  pushes: {forces: [150.0, 320.0, 450.0, -200.0], phases: [0.1, 0.4, 0.6, 0.9], start: 6.0, duration: 0.2}
pair:
  duration: 40.0
  seeds: [3]
  mismatches: [{u0_offset: 0.2}, {u0_offset: -0.15}, {leg_scale: 0.97}, {leg_scale: 1.05},
               {mass_scale: 0.92}, {mass_scale: 1.15}]
  phase_offsets: [0.5, -0.2, 0.35]
