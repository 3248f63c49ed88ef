# Pair-only suite of starts near anti-phase made in stop 39, after gate_distance_gain was
# screened on 88 runs of earlier suites and before any model was read on this one: the family
# of pair_fresh12 drawn with numpy's default_rng(50), from 0.5, -0.5 and two of +-0.43 to
# +-0.49 (default_rng(1050)).
# Run: taga-envs bench --config configs/bench/pair_anti3.yaml --pair-model models/pair_sync.zip
biped: null
name: pair_anti3
pair:
  duration: 40.0
  mismatches:
  - {u0_offset: 0.2}
  - {leg_scale: 1.042}
  - {mass_scale: 1.021}
  - {leg_scale: 1.028, mass_scale: 0.974}
  - {u0_offset: 0.1}
  - {leg_scale: 0.957}
  - {mass_scale: 1.022}
  - {leg_scale: 0.994, mass_scale: 0.977}
  - {u0_offset: 0.34}
  - {leg_scale: 0.994}
  - {mass_scale: 0.972}
  - {leg_scale: 0.978, mass_scale: 0.961}
  - {u0_offset: 0.34}
  - {leg_scale: 1.014}
  phase_offsets: [0.5, -0.5, -0.46, 0.49]
  seeds: [102]
