# PPO higher center for the Taga biped on randomized terrain of every family (the shipped
# curriculum `randomized`: slopes to +-24 %, hills, sinusoids 2-16 m x 2-20 cm, irregular
# ground, composites, forward and backward pushes of random size and phase; every episode
# draws one family uniformly). The recipe of the committed model `biped_terrain`
# (taga_envs/data/models/biped_terrain.zip, seed 0):
#   taga-envs train --config configs/train/biped_terrain.yaml
# Two stages: 4.5 M agent steps at lr 3e-4, then 782336 more at lr 1e-4, where the
# committed model's 30-minute budget ended its second stage. Step counts, not a
# wall-clock budget, so the machine's speed does not set the model; about 26 min on
# 2 cores with one torch thread (OMP_NUM_THREADS=1).
#
# The action is a residual on the nominal CPG (action 0 walks by itself) and costs
# action * mean(|a|) per step, so the policy leaves the CPG only where that pays (where
# the CPG alone would fall). Observations are normalized (VecNormalize, saved with the
# model).
#
# The fixed-CPG shadow (agents/cpg_shadow.py), in both stages: every training biped gets a
# second one from the same reset, stepped with action 0 (the fixed CPG); a fall while the
# shadow still walks costs shadow_fall more, and the start of that episode (terrain,
# pending pushes, initial noise) goes into a buffer that half of the later episodes
# restart from (shadow_replay). The policy so learns from the start which falls the CPG
# would not have taken. Measured (docs/rationale/biped-agent.md): seed 0 loses none of the
# 1294 runs of fourteen biped suites; seeds 1 and 2 lose 14 and 3 (backward pushes), so
# the recipe does not make every seed safe. The shadow in a second stage only (after
# 5.5 M steps without it) loses 0, 41 and 14 of five suites' 422 runs with seeds 0-2,
# the shadow from the first step (6.5 M steps in all) 1, 4 and 1.
name: biped_terrain
kind: biped
seed: 0
n_envs: 16
total_timesteps: 4500000         # the first stage
time_limit_minutes: null
curriculum: randomized
normalize: true
shadow_fall: 200.0
shadow_replay: 0.5
env:
  action_mode: u0+gains
  # Action components within +-0.1 act as 0: where the deterministic policy has nothing
  # to add it is the fixed CPG bit for bit, so it cannot fall where the CPG walks unless
  # it chose to act there.
  action_deadzone: 0.1
  max_episode_steps: 1000       # 20 s, as the benchmark's runs; pushes land at 3-16 s
  init_noise: 0.01
  # Reward for walking on, not for speed: track 1.3 m/s (about the nominal gait's 1.26)
  # with an alive bonus larger than the largest tracking penalty, so that standing up
  # beats falling. Measured with the env defaults instead: the default energy weight
  # (0.002 per W, ~1.7 per step at the nominal gait) traded robustness for a cheap gait,
  # and plain forward reward (energy 0.0005) drove the policy to ~2.5 m/s and frequent
  # falls, stuck at the +-10 % slopes level after 2M steps. No energy term: with 0.0005
  # (about 0.4 per step) three seeds walked a cheaper gait than the CPG's (cost of
  # transport 0.62 vs 0.90) that fell to pushes the CPG survives; the action price alone
  # keeps the policy near the CPG (not inside the dead band: measured on flat ground,
  # some component is outside it on every step). The price is on |a| (action_norm
  # absolute), not a**2: with the square a small correction costs almost nothing.
  # Measured without the shadow, seed 0, five biped suites (420 runs): |a| lost none,
  # a**2 (weight 0.5) 10, all backward pushes (docs/rationale/biped-agent.md).
  target_speed: 1.3
  reward_weights: {forward: 1.0, alive: 2.0, energy: 0.0, fall: 10.0, action: 1.0, action_norm: absolute}
ppo:
  n_steps: 256                  # x 16 envs = 4096 per rollout
  batch_size: 512
  learning_rate: 3.0e-4
  gamma: 0.995                  # a 4-s horizon: the falls it must avoid come 5-7 s after a push
  gae_lambda: 0.95
  ent_coef: 0.0
  clip_range: 0.2
  n_epochs: 10
  policy_kwargs:
    net_arch: [128, 128]
    activation_fn: tanh
    log_std_init: -1.0          # start close to action 0, the nominal CPG that walks
eval:
  # Held-out terrains (irregular seeds not in training: training draws fresh profiles).
  seeds: [1000, 1001, 1002, 1003]
  terrains: ["slope:0.20@3", "slope:-0.20@3", "irregular:101,0.04", "sine:8,0.12"]
  eval_freq: 250000
  n_eval_episodes: 4
checkpoint_freq: 500000
progress_bar: false
stages:
  - name: biped_terrain_fine    # goes on from the first stage's model and statistics
    total_timesteps: 782336
    ppo: {learning_rate: 1.0e-4}
