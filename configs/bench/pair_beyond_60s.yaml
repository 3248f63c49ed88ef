# The anti-phase starts (+-0.5) of pair_beyond.yaml in 60-s runs instead of 40 s: is what
# is left of them after a late lock settling time? (stop 35: every one of the 36 locked,
# within 0.1 %, no later than equation 5; docs/pair-env-notes.md, "gate_slowing").
# Run: taga-envs bench --config configs/bench/pair_beyond_60s.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_beyond_60s
pair:
  duration: 60.0
  seeds:
  - 11
  mismatches:
  - u0_offset: 0.08
  - u0_offset: 0.12
  - u0_offset: 0.18
  - u0_offset: 0.3
  - u0_offset: -0.22
  - u0_offset: -0.27
  - leg_scale: 0.965
  - leg_scale: 0.99
  - leg_scale: 1.01
  - leg_scale: 1.025
  - leg_scale: 1.045
  - mass_scale: 0.94
  - mass_scale: 0.96
  - mass_scale: 1.07
  - u0_offset: 0.15
    leg_scale: 0.98
  - mass_scale: 1.1
    u0_offset: -0.1
  - leg_scale: 1.02
    mass_scale: 0.97
  - u0_offset: -0.18
    mass_scale: 1.04
  phase_offsets:
  - 0.5
  - -0.5
