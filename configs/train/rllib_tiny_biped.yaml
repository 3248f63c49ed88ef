# Test-size RLlib run of biped_terrain.yaml's settings: 2 iterations of 1,024 env steps.
base: tiny_biped.yaml
name: rllib_tiny_biped
backend: rllib
n_envs: 4
total_timesteps: 2048
rllib: {num_env_runners: 0, num_cpus: 2}
ppo: {n_steps: 256, batch_size: 256, n_epochs: 1, policy_kwargs: {net_arch: [32, 32]}}
