# PPO higher center for the Taga biped on the default terrain curriculum.
# Full size: ~30 min on 2 idle cores (5M env steps at ~0.3 ms each incl. PPO updates; one kernel
# call steps all 16 bipeds). Under load it runs slower: lower total_timesteps.
name: biped_terrain
kind: biped
seed: 0
n_envs: 16
total_timesteps: 5000000
curriculum: configs/terrain/default.yaml
env:
  action_mode: u0+gains
  max_episode_steps: 750        # 15 s: past the push window (5-10 s) of the push levels
  init_noise: 0.01
ppo:
  n_steps: 256                  # x 16 envs = 4096 per rollout
  batch_size: 512
  learning_rate: 3.0e-4
  gamma: 0.99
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
  terrains: ["slope:0.08@3", "slope:-0.12@3", "irregular:101,0.04", "sine:8,0.12"]
  eval_freq: 250000
  n_eval_episodes: 4
checkpoint_freq: 500000
progress_bar: false
