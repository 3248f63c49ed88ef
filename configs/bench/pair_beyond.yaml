# Pair-only suite beyond configs/bench/default.yaml and heldout.yaml: 18 other mismatches
# (u0, leg length, mass and combinations of two) from five start phases, anti-phase of
# both signs included. Made after the headline's deployment was chosen, to check it on
# conditions that did not inform it. Mass x 1.17 and more is left out: there every
# contender falls, equation (5) too.
# Run: taga-envs bench --config configs/bench/pair_beyond.yaml --pair-model models/pair_sync.zip
name: pair_beyond
biped: null
pair:
  duration: 40.0
  seeds: [11]
  mismatches: [{u0_offset: 0.08}, {u0_offset: 0.12}, {u0_offset: 0.18}, {u0_offset: 0.3},
               {u0_offset: -0.22}, {u0_offset: -0.27}, {leg_scale: 0.965}, {leg_scale: 0.99},
               {leg_scale: 1.01}, {leg_scale: 1.025}, {leg_scale: 1.045}, {mass_scale: 0.94},
               {mass_scale: 0.96}, {mass_scale: 1.07}, {u0_offset: 0.15, leg_scale: 0.98},
               {mass_scale: 1.1, u0_offset: -0.1}, {leg_scale: 1.02, mass_scale: 0.97},
               {u0_offset: -0.18, mass_scale: 1.04}]
  phase_offsets: [0.5, -0.5, 0.4, -0.3, 0.15]
