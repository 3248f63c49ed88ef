# PPO coordinator for taga_pair_v0: one parameter-shared policy is both higher centers
# (each agent one SB3 env). The pulses stay on; the policy sets the hip drive u0_hip
# directly (action_mode: level, |u0_hip| <= 1 as for equation 5, which integrates a rate):
# a hand-made phase controller measured that the level channel can pull the phases
# together within a few strides. Budget: 30 minutes of wall-clock (time_limit_minutes).
name: pair_sync
kind: pair
seed: 0
n_envs: 8                       # pairs -> 16 SB3 envs
total_timesteps: 4000000
time_limit_minutes: 30
env:
  params: claim                 # CORRECTED_1991, as the analytic coupler's experiments
  # One mismatch and start phase per pair (pair k takes entry k), none of them the
  # benchmark's (configs/bench/default.yaml), so the benchmark is held out.
  character: [{u0_offset: 0.1}, {u0_offset: -0.2}, {leg_scale: 1.02}, {mass_scale: 1.05},
              {u0_offset: 0.25}, {u0_offset: -0.1}, {leg_scale: 0.98}, {mass_scale: 0.93}]
  pulse: true
  action_mode: level
  phase_offset: [0.2, -0.25, 0.35, -0.4, 0.5, 0.25, -0.35, 0.4]
  max_cycles: 1500              # 30 s
  reward_mode: shared
  reward_weights: {phase: 2.0}  # phase locking first; distance and speed terms as default
ppo:
  n_steps: 256                  # x 16 envs = 4096 per rollout
  batch_size: 512
  learning_rate: 3.0e-4
  gamma: 0.995
  gae_lambda: 0.95
  ent_coef: 0.0
  clip_range: 0.2
  n_epochs: 10
  policy_kwargs:
    net_arch: [64, 64]
    activation_fn: tanh
    log_std_init: -1.0
eval:
  seeds: [2000, 2001]
  env: {phase_offset: -0.3, character: {u0_offset: -0.2}}   # held-out mismatch and start phase
  eval_freq: 250000
  n_eval_episodes: 4
checkpoint_freq: 500000
progress_bar: false
