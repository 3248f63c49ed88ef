# Pair-only suite made in stop 37 after pair_fresh8 and pair_short2 were read, before any
# model was read on this one: the family of pair_fresh5 to pair_fresh8 drawn with numpy's
# default_rng(42) (u0 offset in +-0.35, leg x 0.95-1.06, mass x 0.90-1.12, and leg x
# 0.97-1.03 with mass x 0.95-1.05, in turn), from four other starts, anti-phase included.
# Run: taga-envs bench --config configs/bench/pair_fresh9.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_fresh9
pair:
  duration: 40.0
  mismatches:
  - {u0_offset: 0.19}
  - {leg_scale: 0.998}
  - {mass_scale: 1.089}
  - {leg_scale: 1.012, mass_scale: 0.959}
  - {u0_offset: 0.33}
  - {leg_scale: 1.034}
  - {mass_scale: 1.073}
  - {leg_scale: 0.978, mass_scale: 0.995}
  - {u0_offset: -0.09}
  - {leg_scale: 1.052}
  - {mass_scale: 1.042}
  - {leg_scale: 1.019, mass_scale: 0.994}
  - {u0_offset: -0.19}
  - {leg_scale: 1.011}
  phase_offsets: [0.5, -0.3, 0.4, -0.15]
  seeds: [94]
