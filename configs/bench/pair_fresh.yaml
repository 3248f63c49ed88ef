# Pair-only suite made after the phase gate's GATE_SETTLED and GATE_STALL_MAX rules were
# committed, to check them on conditions that informed neither: 14 mismatches (u0, leg
# length, mass and three combinations of two), none of them in the training set, the
# benchmark, heldout.yaml or pair_beyond.yaml, from four starts (anti-phase included).
# Run: taga-envs bench --config configs/bench/pair_fresh.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_fresh
pair:
  duration: 40.0
  mismatches:
  - {u0_offset: 0.05}
  - {u0_offset: -0.08}
  - {u0_offset: 0.22}
  - {u0_offset: -0.32}
  - {leg_scale: 0.975}
  - {leg_scale: 1.015}
  - {leg_scale: 1.035}
  - {mass_scale: 0.95}
  - {mass_scale: 0.98}
  - {mass_scale: 1.03}
  - {mass_scale: 1.09}
  - {u0_offset: 0.1, leg_scale: 1.02}
  - {mass_scale: 0.95, leg_scale: 0.98}
  - {u0_offset: -0.12, mass_scale: 1.06}
  phase_offsets: [0.5, -0.45, 0.3, -0.1]
  seeds: [41]
