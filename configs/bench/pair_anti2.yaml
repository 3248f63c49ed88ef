# Pair-only suite of starts near anti-phase made in stop 38, while gate_gain_proportional was
# measured on eighteen earlier suites and before any model was read on this one: the family
# of pair_fresh11 drawn with numpy's default_rng(48), from 0.5, -0.5 and two of +-0.43 to
# +-0.49 (default_rng(1048)).
# Run: taga-envs bench --config configs/bench/pair_anti2.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_anti2
pair:
  duration: 40.0
  mismatches:
  - {u0_offset: -0.08}
  - {leg_scale: 1.016}
  - {mass_scale: 1.013}
  - {leg_scale: 1.012, mass_scale: 1.015}
  - {u0_offset: 0.25}
  - {leg_scale: 1.015}
  - {mass_scale: 1.016}
  - {leg_scale: 1.016, mass_scale: 0.971}
  - {u0_offset: -0.28}
  - {leg_scale: 0.959}
  - {mass_scale: 1.005}
  - {leg_scale: 0.993, mass_scale: 0.968}
  - {u0_offset: -0.11}
  - {leg_scale: 1.024}
  phase_offsets: [0.5, -0.5, 0.46, -0.44]
  seeds: [100]
