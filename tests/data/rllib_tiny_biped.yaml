# Test-size RLlib run of biped_terrain.yaml's settings: 2 iterations of 1,024 env steps,
# the env runner in the driver (num_env_runners: 0).
base: ../../configs/train/tiny_biped.yaml
name: rllib_tiny_biped
backend: rllib
rllib: {num_env_runners: 0, num_cpus: 2}
