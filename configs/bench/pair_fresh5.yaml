# Pair-only suite made at the start of stop 36's gate work, before any model was read on
# it: 14 mismatches drawn with numpy's default_rng(36) (u0 offset in +-0.35, leg x
# 0.95-1.06, mass x 0.90-1.12, and leg x 0.97-1.03 with mass x 0.95-1.05, in turn),
# from four starts, anti-phase included.
# Run: taga-envs bench --config configs/bench/pair_fresh5.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_fresh5
pair:
  duration: 40.0
  mismatches:
  - {u0_offset: -0.22}
  - {leg_scale: 0.994}
  - {mass_scale: 1.097}
  - {leg_scale: 0.994, mass_scale: 1.018}
  - {u0_offset: 0.01}
  - {leg_scale: 1.009}
  - {mass_scale: 1.093}
  - {leg_scale: 0.985, mass_scale: 0.964}
  - {u0_offset: -0.12}
  - {leg_scale: 0.995}
  - {mass_scale: 1.045}
  - {leg_scale: 1.026, mass_scale: 0.972}
  - {u0_offset: -0.15}
  - {leg_scale: 0.972}
  phase_offsets: [0.5, -0.45, 0.3, -0.1]
  seeds: [83]
