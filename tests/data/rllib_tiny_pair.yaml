# Test-size RLlib run of pair_sync.yaml's settings (2 pairs in one multi-agent env, one
# shared policy), the env runner in the driver (num_env_runners: 0).
base: tiny_pair.yaml
name: rllib_tiny_pair
backend: rllib
rllib: {num_env_runners: 0, num_cpus: 2, policies: shared}
