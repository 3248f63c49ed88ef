# Pair-only suite made in stop 39, after gate_distance_gain was screened on 88 runs of earlier
# suites and before any model was read on this one: the family of pair_fresh5 to pair_fresh11
# drawn with numpy's default_rng(49), from anti-phase and three other starts.
# Run: taga-envs bench --config configs/bench/pair_fresh12.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_fresh12
pair:
  duration: 40.0
  mismatches:
  - {u0_offset: -0.1}
  - {leg_scale: 1.015}
  - {mass_scale: 0.986}
  - {leg_scale: 1.007, mass_scale: 1.016}
  - {u0_offset: -0.34}
  - {leg_scale: 1.035}
  - {mass_scale: 1.119}
  - {leg_scale: 1.001, mass_scale: 0.961}
  - {u0_offset: 0.27}
  - {leg_scale: 1.019}
  - {mass_scale: 0.982}
  - {leg_scale: 1.013, mass_scale: 1.043}
  - {u0_offset: 0.05}
  - {leg_scale: 0.952}
  phase_offsets: [0.5, 0.2, -0.45, -0.1]
  seeds: [101]
