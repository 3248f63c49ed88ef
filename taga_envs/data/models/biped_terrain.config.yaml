# The run config the committed model was trained with: configs/train/biped_terrain.yaml's
# recipe, seed 0, within a 30-minute budget (time_limit_minutes), which ended the second
# stage after 782352 of its 2000000 steps (training.json: the steps of each stage).
name: biped_terrain
kind: biped
seed: 0
n_envs: 16
total_timesteps: 4500000
env:
  action_mode: u0+gains
  action_deadzone: 0.1
  max_episode_steps: 1000
  init_noise: 0.01
  target_speed: 1.3
  reward_weights:
    forward: 1.0
    alive: 2.0
    energy: 0.0
    fall: 10.0
    action: 1.0
    action_norm: absolute
curriculum: randomized
ppo:
  n_steps: 256
  batch_size: 512
  learning_rate: 0.0003
  gamma: 0.995
  gae_lambda: 0.95
  ent_coef: 0.0
  clip_range: 0.2
  n_epochs: 10
  policy: MlpPolicy
  policy_kwargs:
    net_arch:
    - 128
    - 128
    activation_fn: tanh
    log_std_init: -1.0
eval:
  seeds:
  - 1000
  - 1001
  - 1002
  - 1003
  terrains:
  - slope:0.20@3
  - slope:-0.20@3
  - irregular:101,0.04
  - sine:8,0.12
  env: {}
  eval_freq: 250000
  n_eval_episodes: 4
checkpoint_freq: 500000
progress_bar: false
device: cpu
time_limit_minutes: 30.0
backend: sb3
rllib: {}
normalize:
  norm_obs: true
  norm_reward: true
  clip_obs: 10.0
  clip_reward: 10.0
shadow_fall: 200.0
shadow_replay: 0.5
stages:
- name: biped_terrain_fine
  total_timesteps: 2000000
  ppo:
    learning_rate: 0.0001
