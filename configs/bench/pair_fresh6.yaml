# Pair-only suite made in stop 36 after pair_fresh5 was read, before any model was read on
# this one: the same family as pair_fresh5 drawn with numpy's default_rng(37) (u0 offset
# in +-0.35, leg x 0.95-1.06, mass x 0.90-1.12, and leg x 0.97-1.03 with mass x
# 0.95-1.05, in turn), from four other starts, anti-phase included.
# Run: taga-envs bench --config configs/bench/pair_fresh6.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_fresh6
pair:
  duration: 40.0
  mismatches:
  - {u0_offset: 0.14}
  - {leg_scale: 1.023}
  - {mass_scale: 0.915}
  - {leg_scale: 1.012, mass_scale: 0.982}
  - {u0_offset: -0.03}
  - {leg_scale: 1.058}
  - {mass_scale: 0.914}
  - {leg_scale: 0.981, mass_scale: 0.961}
  - {u0_offset: 0.24}
  - {leg_scale: 1.027}
  - {mass_scale: 0.954}
  - {leg_scale: 0.978, mass_scale: 1.021}
  - {u0_offset: -0.22}
  - {leg_scale: 0.981}
  phase_offsets: [-0.5, 0.45, -0.3, 0.15]
  seeds: [89]
