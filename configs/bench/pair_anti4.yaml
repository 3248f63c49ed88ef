# Pair-only suite of starts near anti-phase made in stop 39, while gate_distance_gain's fade
# was measured on twenty earlier suites and before any model was read on this one: the
# family of pair_fresh13 drawn with numpy's default_rng(52), from 0.5, -0.5 and two other
# starts of +-0.43 to +-0.49 (default_rng(1052), drawn again where equal).
# Run: taga-envs bench --config configs/bench/pair_anti4.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_anti4
pair:
  duration: 40.0
  mismatches:
  - {u0_offset: 0.08}
  - {leg_scale: 1.013}
  - {mass_scale: 1.014}
  - {leg_scale: 0.97, mass_scale: 1.005}
  - {u0_offset: 0.33}
  - {leg_scale: 0.994}
  - {mass_scale: 0.903}
  - {leg_scale: 0.985, mass_scale: 1.045}
  - {u0_offset: 0.28}
  - {leg_scale: 1.002}
  - {mass_scale: 0.926}
  - {leg_scale: 0.975, mass_scale: 1.048}
  - {u0_offset: -0.3}
  - {leg_scale: 1.004}
  phase_offsets: [0.5, -0.5, 0.45, -0.49]
  seeds: [104]
