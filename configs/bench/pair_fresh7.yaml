# Pair-only suite made in stop 37 after gate_gain_rate was measured on the earlier suites,
# before any model was read on this one: the family of pair_fresh5 and pair_fresh6 drawn with
# numpy's default_rng(38) (u0 offset in +-0.35, leg x 0.95-1.06, mass x 0.90-1.12, and leg
# x 0.97-1.03 with mass x 0.95-1.05, in turn), from four other starts, anti-phase included.
# Run: taga-envs bench --config configs/bench/pair_fresh7.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_fresh7
pair:
  duration: 40.0
  mismatches:
  - {u0_offset: -0.01}
  - {leg_scale: 0.977}
  - {mass_scale: 1.058}
  - {leg_scale: 1.008, mass_scale: 1.043}
  - {u0_offset: -0.32}
  - {leg_scale: 1.042}
  - {mass_scale: 1.009}
  - {leg_scale: 0.996, mass_scale: 0.998}
  - {u0_offset: -0.26}
  - {leg_scale: 0.958}
  - {mass_scale: 1.062}
  - {leg_scale: 1.01, mass_scale: 0.99}
  - {u0_offset: 0.02}
  - {leg_scale: 0.993}
  phase_offsets: [0.5, -0.35, 0.2, -0.05]
  seeds: [90]
