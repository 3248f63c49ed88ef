# Pair-only draw of shorter legs for biped_1 (x 0.94-0.965): alone, with mass x 0.95-1.05 and
# with u0 offset in +-0.2, in turn; 10 mismatches from anti-phase and three drawn starts (40
# runs per contender).
#   taga-envs bench --draw configs/bench/drawn_short.yaml --seed S --pair-model pair_sync
name: drawn_short
draw:
  biped: null
  pair:
    mismatches: 10
    kinds:
    - {leg_scale: [0.94, 0.965]}
    - {leg_scale: [0.94, 0.965], mass_scale: [0.95, 1.05]}
    - {leg_scale: [0.94, 0.965], u0_offset: [-0.2, 0.2]}
