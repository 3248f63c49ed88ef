# The pair_sync.yaml training (same pairs, mismatches, start phases, residual action mode,
# reward and PPO settings) on RLlib: one remote env runner holding the 20 pairs in one
# multi-agent env (one batch), one policy per side of the pairs, 30 minutes of wall-clock.
base: pair_sync.yaml
name: rllib_pair
backend: rllib
rllib: {num_env_runners: 1, policies: separate}
