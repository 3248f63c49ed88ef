# Pair-only suite of starts near anti-phase made in stop 38, while gate_fade was measured on the
# fifteen earlier suites and before any model was read on this one: the family of pair_fresh10
# drawn with numpy's default_rng(46), from 0.5, -0.5 and two of +-0.42 to +-0.48
# (default_rng(1046)): the settling class, late locks from near anti-phase.
# Run: taga-envs bench --config configs/bench/pair_anti.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_anti
pair:
  duration: 40.0
  mismatches:
  - {u0_offset: 0.28}
  - {leg_scale: 0.958}
  - {mass_scale: 0.96}
  - {leg_scale: 1.007, mass_scale: 1.043}
  - {u0_offset: -0.29}
  - {leg_scale: 1.019}
  - {mass_scale: 1.071}
  - {leg_scale: 1.001, mass_scale: 1.025}
  - {u0_offset: 0.27}
  - {leg_scale: 1.005}
  - {mass_scale: 1.075}
  - {leg_scale: 0.973, mass_scale: 1.023}
  - {u0_offset: 0.19}
  - {leg_scale: 0.957}
  phase_offsets: [0.5, -0.5, -0.42, -0.48]
  seeds: [98]
