# Pair-only suite of shorter legs, made in stop 37 before any model was read on it: the
# class the hip drives alone leave unlocked (docs/pair-env-notes.md, "gate_gain_rate"),
# drawn with numpy's default_rng(39): leg x 0.94-0.965 alone, with mass x 0.95-1.05, and
# with u0 offset in +-0.2, in turn, from four starts, anti-phase included.
# Run: taga-envs bench --config configs/bench/pair_short.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_short
pair:
  duration: 40.0
  mismatches:
  - {leg_scale: 0.953}
  - {leg_scale: 0.953, mass_scale: 0.964}
  - {leg_scale: 0.948, u0_offset: 0.03}
  - {leg_scale: 0.96}
  - {leg_scale: 0.944, mass_scale: 0.973}
  - {leg_scale: 0.964, u0_offset: 0.07}
  - {leg_scale: 0.959}
  - {leg_scale: 0.956, mass_scale: 0.971}
  - {leg_scale: 0.946, u0_offset: -0.11}
  - {leg_scale: 0.952}
  phase_offsets: [-0.5, 0.4, 0.1, -0.25]
  seeds: [91]
