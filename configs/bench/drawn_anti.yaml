# Pair-only draw of starts near anti-phase: the default draw's 14 mismatches from 0.5, -0.5
# and two more starts of |offset| 0.42-0.49 (sign drawn), where locks come late (56 runs per
# contender).
#   taga-envs bench --draw configs/bench/drawn_anti.yaml --seed S --pair-model pair_sync
name: drawn_anti
draw:
  biped: null
  pair:
    phase_offsets: {fixed: [0.5, -0.5], count: 2, magnitude: [0.42, 0.49], step: 0.01}
