# Pair-only suite made in stop 39, while gate_distance_gain's fade was measured on twenty
# earlier suites and before any model was read on this one: the family of pair_fresh5 to
# pair_fresh12 drawn with numpy's default_rng(51), from anti-phase and three other starts.
# Run: taga-envs bench --config configs/bench/pair_fresh13.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_fresh13
pair:
  duration: 40.0
  mismatches:
  - {u0_offset: 0.31}
  - {leg_scale: 0.984}
  - {mass_scale: 0.956}
  - {leg_scale: 0.983, mass_scale: 1.029}
  - {u0_offset: -0.2}
  - {leg_scale: 1.039}
  - {mass_scale: 1.061}
  - {leg_scale: 0.995, mass_scale: 0.999}
  - {u0_offset: 0.29}
  - {leg_scale: 1.037}
  - {mass_scale: 0.934}
  - {leg_scale: 1.015, mass_scale: 0.99}
  - {u0_offset: 0.34}
  - {leg_scale: 0.973}
  phase_offsets: [0.5, -0.35, -0.15, 0.05]
  seeds: [103]
