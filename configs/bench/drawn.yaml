# The default draw written out (agents.bench_draw.DEFAULT_DRAW; a test keeps them equal): the
# family of conditions the models are judged on after they were chosen. Every value is drawn
# from its range on a fixed grid (agents.bench_draw.STEPS) with numpy's default_rng([seed,
# stream]); 126 biped and 56 pair runs per contender.
#   taga-envs bench --draw configs/bench/drawn.yaml --seed S [--biped-model biped_terrain] [--pair-model pair_sync]
#   taga-envs bench --draw configs/bench/drawn.yaml --seed S --dry-run --out-dir DIR   # the suite only
name: drawn
draw:
  seed: null                 # null: a fresh seed, reported (--seed overrides)
  biped:
    duration: 20.0           # s per run
    seeds: 2                 # episode seeds, drawn from [0, 10000)
    init_noise: 0.01         # rad
    slopes: {count: 7, grade: [-0.21, 0.21], start: 3.0}           # grade: rise / run; start: m
    hills: {count: 2, up: [0.04, 0.13], down: [-0.15, -0.04], up_length: [2.5, 6.0], start: [2.0, 5.0]}
    sines: {count: 4, wavelength: [2.2, 16.0], amplitude: [0.025, 0.2], max_grade: 0.13}  # m; 2 pi A / L
    composites:              # slope+sine, slope+irregular, hill+irregular, hill+sine in turn
      count: 4
      grade: [0.04, 0.17]    # |grade| of the slope, sign drawn; the hills use hills' ranges
      start: [1.0, 5.0]
      wavelength: [4.0, 11.0]
      amplitude: [0.03, 0.1]
      max_grade: 0.08
      roughness: [0.015, 0.04]
    irregular: {count: 6, roughness: [0.05, 0.06]}                  # m
    pushes:                  # on flat ground; forces (N) x phases (of the NOMINAL stride)
      forward_count: 4
      forward: [190.0, 450.0]
      backward_count: 4
      backward: [-360.0, -150.0]
      phases: 5
      start: [5.0, 9.0]      # s
      duration: [0.2, 0.2]   # s
  pair:
    duration: 40.0
    seeds: 1
    tol: 0.05                # cycles
    mismatches: 14           # biped_1's character, the kinds in turn
    kinds:
    - {u0_offset: [-0.35, 0.35]}
    - {leg_scale: [0.95, 1.06]}
    - {mass_scale: [0.90, 1.12]}
    - {leg_scale: [0.97, 1.03], mass_scale: [0.95, 1.05]}
    phase_offsets: {fixed: [0.5], count: 3, magnitude: [0.05, 0.45], step: 0.05}  # cycles; 0.5: anti-phase
