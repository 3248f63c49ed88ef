# Pair-only suite made at the start of stop 35, before any model was read on it: 14
# mismatches in none of the other suites or the training set (shorter legs past x 0.96
# among them, which the headline did not lock in pair_fresh2), from four starts,
# anti-phase included.
# Run: taga-envs bench --config configs/bench/pair_fresh3.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_fresh3
pair:
  duration: 40.0
  mismatches:
  - {u0_offset: 0.07}
  - {u0_offset: -0.14}
  - {u0_offset: 0.33}
  - {leg_scale: 0.948}
  - {leg_scale: 0.962}
  - {leg_scale: 0.985}
  - {leg_scale: 1.022}
  - {leg_scale: 1.048}
  - {mass_scale: 0.935}
  - {mass_scale: 1.06}
  - {mass_scale: 1.11}
  - {u0_offset: -0.1, leg_scale: 0.97}
  - {mass_scale: 0.97, leg_scale: 1.03}
  - {u0_offset: 0.2, mass_scale: 1.05}
  phase_offsets: [0.5, -0.4, 0.1, -0.2]
  seeds: [61]
