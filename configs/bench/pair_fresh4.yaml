# Pair-only suite made in stop 35 after gate_slowing was committed, before any model was
# read on it, to judge that rule on mismatches that did not inform it: 14 mismatches in
# none of the other suites or the training set, from four starts, anti-phase included.
# u0 + 0.38 falls at 2.9-3.5 s for every contender, with no coupling too (biped_1 does not
# walk with it, before the interaction starts): those 4 runs count for no one.
# Run: taga-envs bench --config configs/bench/pair_fresh4.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_fresh4
pair:
  duration: 40.0
  mismatches:
  - {u0_offset: 0.16}
  - {u0_offset: -0.24}
  - {u0_offset: 0.38}
  - {leg_scale: 0.952}
  - {leg_scale: 0.958}
  - {leg_scale: 0.968}
  - {leg_scale: 0.995}
  - {leg_scale: 1.012}
  - {leg_scale: 1.038}
  - {leg_scale: 1.055}
  - {mass_scale: 0.945}
  - {mass_scale: 1.025}
  - {mass_scale: 1.075}
  - {leg_scale: 0.975, mass_scale: 1.05}
  phase_offsets: [0.48, -0.5, 0.25, -0.15]
  seeds: [71]
