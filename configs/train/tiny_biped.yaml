# Test-size override of biped_terrain.yaml: one stage of 2,048 steps without the fixed-CPG
# shadow (tests that need the shadow or stages turn them on), seconds on a loaded machine.
base: biped_terrain.yaml
name: tiny_biped
n_envs: 4
total_timesteps: 2048
shadow_fall: 0.0
shadow_replay: 0.0
stages: []
env: {max_episode_steps: 100}
ppo: {n_steps: 256, batch_size: 256, n_epochs: 1, policy_kwargs: {net_arch: [32, 32]}}
eval:
  seeds: [1000, 1001]
  terrains: ["slope:0.08@3", "irregular:101,0.04"]
  eval_freq: 1024
  n_eval_episodes: 2
checkpoint_freq: 1024
