# Test-size override of pair_sync.yaml: 2,048 agent steps.
base: ../../configs/train/pair_sync.yaml
name: tiny_pair
n_envs: 2
total_timesteps: 2048
env: {max_cycles: 100}
ppo: {n_steps: 256, batch_size: 256, n_epochs: 1, policy_kwargs: {net_arch: [32, 32]}}
eval:
  seeds: [2000]
  eval_freq: 1024
  n_eval_episodes: 2
checkpoint_freq: 1024
