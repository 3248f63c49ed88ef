# The biped_terrain.yaml training (same env, curriculum, reward and PPO settings) on
# RLlib: one remote env runner stepping a native vector env of 16 bipeds, the learner
# in the driver. 30 minutes of wall-clock, like the SB3 run.
base: biped_terrain.yaml
name: rllib_biped
backend: rllib
rllib: {num_env_runners: 1}
