# Slopes only, growing in 2.5 % steps to the seed paper's limits (+10 % up, -15 % down).
# Each level draws the grade uniformly from [previous, this level's grade] (so a level
# also revisits easier grades) and the slope start from 2-4 m of flat run-up.
description: "slopes up to +10 % / -15 %, grades drawn per episode"

window: 20
advance_threshold: 0.8
fallback_threshold: 0.3

levels:
  - name: flat
    terrain: flat
  - name: up to +2.5%
    terrain: {kind: slope, grade: [0.0, 0.025], start: [2.0, 4.0]}
  - name: down to -2.5%
    terrain: {kind: slope, grade: [-0.025, 0.0], start: [2.0, 4.0]}
  - name: up to +5%
    terrain: {kind: slope, grade: [0.025, 0.05], start: [2.0, 4.0]}
  - name: down to -5%
    terrain: {kind: slope, grade: [-0.05, -0.025], start: [2.0, 4.0]}
  - name: up to +7.5%
    terrain: {kind: slope, grade: [0.05, 0.075], start: [2.0, 4.0]}
  - name: down to -7.5%
    terrain: {kind: slope, grade: [-0.075, -0.05], start: [2.0, 4.0]}
  - name: up to +10%
    terrain: {kind: slope, grade: [0.075, 0.10], start: [2.0, 4.0]}
  - name: down to -10%
    terrain: {kind: slope, grade: [-0.10, -0.075], start: [2.0, 4.0]}
  - name: down to -12.5%
    terrain: {kind: slope, grade: [-0.125, -0.10], start: [2.0, 4.0]}
  - name: down to -15%
    terrain: {kind: slope, grade: [-0.15, -0.125], start: [2.0, 4.0]}
