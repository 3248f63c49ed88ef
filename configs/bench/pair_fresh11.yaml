# Pair-only suite made in stop 38, while gate_gain_proportional was measured on eighteen
# earlier suites and before any model was read on this one: the family of pair_fresh5 to
# pair_fresh10 drawn with numpy's default_rng(47), from anti-phase and three other starts.
# Run: taga-envs bench --config configs/bench/pair_fresh11.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_fresh11
pair:
  duration: 40.0
  mismatches:
  - {u0_offset: 0.17}
  - {leg_scale: 1.033}
  - {mass_scale: 1.002}
  - {leg_scale: 0.976, mass_scale: 1.047}
  - {u0_offset: -0.13}
  - {leg_scale: 0.972}
  - {mass_scale: 1.089}
  - {leg_scale: 1.001, mass_scale: 0.968}
  - {u0_offset: 0.18}
  - {leg_scale: 1.037}
  - {mass_scale: 1.022}
  - {leg_scale: 1.019, mass_scale: 1.011}
  - {u0_offset: -0.05}
  - {leg_scale: 0.984}
  phase_offsets: [0.5, 0.05, -0.2, 0.4]
  seeds: [99]
