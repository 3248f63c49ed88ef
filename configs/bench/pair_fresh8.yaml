# Pair-only suite made in stop 37 after pair_fresh7 and pair_short were read, before any
# model was read on this one: the family of pair_fresh5 to pair_fresh7 drawn with numpy's
# default_rng(40) (u0 offset in +-0.35, leg x 0.95-1.06, mass x 0.90-1.12, and leg x
# 0.97-1.03 with mass x 0.95-1.05, in turn), from four other starts, anti-phase included.
# Run: taga-envs bench --config configs/bench/pair_fresh8.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_fresh8
pair:
  duration: 40.0
  mismatches:
  - {u0_offset: 0.16}
  - {leg_scale: 1.026}
  - {mass_scale: 1.107}
  - {leg_scale: 0.974, mass_scale: 1.019}
  - {u0_offset: 0.3}
  - {leg_scale: 1.002}
  - {mass_scale: 0.974}
  - {leg_scale: 1.006, mass_scale: 1.023}
  - {u0_offset: -0.27}
  - {leg_scale: 0.962}
  - {mass_scale: 1.04}
  - {leg_scale: 0.973, mass_scale: 0.955}
  - {u0_offset: -0.13}
  - {leg_scale: 0.973}
  phase_offsets: [-0.5, 0.45, -0.25, 0.3]
  seeds: [92]
