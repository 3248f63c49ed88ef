# Pair-only suite of shorter legs made in stop 37 after pair_short2 was read, before any
# model was read on this one: pair_short's family drawn with numpy's default_rng(43) (leg
# x 0.94-0.965 alone, with mass x 0.95-1.05, and with u0 offset in +-0.2, in turn), from
# four other starts, anti-phase included.
# Run: taga-envs bench --config configs/bench/pair_short3.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_short3
pair:
  duration: 40.0
  mismatches:
  - {leg_scale: 0.956}
  - {leg_scale: 0.941, mass_scale: 0.952}
  - {leg_scale: 0.961, u0_offset: 0.03}
  - {leg_scale: 0.946}
  - {leg_scale: 0.959, mass_scale: 0.976}
  - {leg_scale: 0.95, u0_offset: -0.02}
  - {leg_scale: 0.964}
  - {leg_scale: 0.962, mass_scale: 0.978}
  - {leg_scale: 0.947, u0_offset: -0.03}
  - {leg_scale: 0.94}
  phase_offsets: [-0.5, 0.35, -0.2, 0.05]
  seeds: [95]
