# Pair-only suite made in stop 38, while gate_fade was measured on the fifteen earlier suites and
# before any model was read on this one: the family of pair_fresh5 to pair_fresh9 drawn with
# numpy's default_rng(44) (u0 offset in +-0.35, leg x 0.95-1.06, mass x 0.90-1.12, and leg
# x 0.97-1.03 with mass x 0.95-1.05, in turn), from anti-phase and three other starts.
# Run: taga-envs bench --config configs/bench/pair_fresh10.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_fresh10
pair:
  duration: 40.0
  mismatches:
  - {u0_offset: -0.26}
  - {leg_scale: 0.978}
  - {mass_scale: 0.989}
  - {leg_scale: 1.028, mass_scale: 0.966}
  - {u0_offset: 0.25}
  - {leg_scale: 0.968}
  - {mass_scale: 0.974}
  - {leg_scale: 1.011, mass_scale: 1.012}
  - {u0_offset: 0.32}
  - {leg_scale: 0.995}
  - {mass_scale: 1.107}
  - {leg_scale: 1.026, mass_scale: 1.022}
  - {u0_offset: -0.34}
  - {leg_scale: 1.038}
  phase_offsets: [0.5, -0.25, 0.15, -0.05]
  seeds: [96]
