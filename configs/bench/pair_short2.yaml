# Pair-only suite of shorter legs made in stop 37 after pair_short was read, before any
# model was read on this one: pair_short's family drawn with numpy's default_rng(41) (leg
# x 0.94-0.965 alone, with mass x 0.95-1.05, and with u0 offset in +-0.2, in turn), from
# four other starts, anti-phase included.
# Run: taga-envs bench --config configs/bench/pair_short2.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_short2
pair:
  duration: 40.0
  mismatches:
  - {leg_scale: 0.964}
  - {leg_scale: 0.959, mass_scale: 0.963}
  - {leg_scale: 0.961, u0_offset: 0.14}
  - {leg_scale: 0.949}
  - {leg_scale: 0.953, mass_scale: 1.01}
  - {leg_scale: 0.948, u0_offset: 0.05}
  - {leg_scale: 0.958}
  - {leg_scale: 0.962, mass_scale: 0.984}
  - {leg_scale: 0.951, u0_offset: 0.04}
  - {leg_scale: 0.964}
  phase_offsets: [0.5, -0.4, 0.25, -0.1]
  seeds: [93]
