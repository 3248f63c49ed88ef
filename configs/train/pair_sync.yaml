# PPO coordinator for taga_pair_v0: one parameter-shared policy is both higher centers
# (each agent one SB3 env). The pulses stay on; the policy sets d(u0_hip)/dt as equation (5) does.
# Full size: ~30 min on 2 idle cores (4M agent steps, ~0.4 ms each incl. PPO updates).
name: pair_sync
kind: pair
seed: 0
n_envs: 8                       # pairs -> 16 SB3 envs
total_timesteps: 4000000
env:
  params: claim                 # CORRECTED_1991, as the analytic coupler's experiments
  character: {u0_offset: 0.15}
  pulse: true
  action_mode: rate
  phase_offset: 0.3
  max_cycles: 1500              # 30 s
  reward_mode: shared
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
