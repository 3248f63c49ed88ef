# Pair-only suite made at the end of the session that added GATE_SETTLED, GATE_STALL_MAX
# and train --init-from, to judge models trained on behind the phase gate after they had
# been read on default and held out only: 12 mismatches in none of the other suites or
# the training set, from four starts (anti-phase included).
# Run: taga-envs bench --config configs/bench/pair_fresh2.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_fresh2
pair:
  duration: 40.0
  mismatches:
  - {u0_offset: 0.03}
  - {u0_offset: -0.05}
  - {u0_offset: 0.27}
  - {u0_offset: -0.38}
  - {leg_scale: 0.955}
  - {leg_scale: 1.005}
  - {leg_scale: 1.028}
  - {mass_scale: 0.985}
  - {mass_scale: 1.015}
  - {mass_scale: 1.045}
  - {u0_offset: -0.05, leg_scale: 0.99}
  - {mass_scale: 1.02, u0_offset: 0.12}
  phase_offsets: [-0.5, 0.45, 0.2, -0.25]
  seeds: [51]
