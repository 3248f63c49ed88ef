# Pair-only suite of shorter legs made in stop 38, while gate_fade was measured on the fifteen
# earlier suites and before any model was read on this one: pair_short's family drawn with numpy's
# default_rng(45) (leg x 0.94-0.965 alone, with mass x 0.95-1.05, and with u0 offset in
# +-0.2, in turn), from anti-phase and three other starts.
# Run: taga-envs bench --config configs/bench/pair_short4.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_short4
pair:
  duration: 40.0
  mismatches:
  - {leg_scale: 0.954}
  - {leg_scale: 0.953, mass_scale: 1.026}
  - {leg_scale: 0.96, u0_offset: 0.0}
  - {leg_scale: 0.959}
  - {leg_scale: 0.96, mass_scale: 1.009}
  - {leg_scale: 0.95, u0_offset: 0.07}
  - {leg_scale: 0.956}
  - {leg_scale: 0.961, mass_scale: 1.022}
  - {leg_scale: 0.953, u0_offset: 0.19}
  - {leg_scale: 0.952}
  phase_offsets: [0.5, -0.2, 0.1, 0.15]
  seeds: [97]
