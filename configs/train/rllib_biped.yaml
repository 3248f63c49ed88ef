# biped_terrain.yaml's env, curriculum, reward and PPO settings on RLlib: one remote env
# runner stepping a native vector env of 16 bipeds, the learner in the driver. The
# fixed-CPG shadow and follow-on stages are SB3's (agents/cpg_shadow.py, agents/ppo.py),
# so this is one stage without them, 30 minutes of wall-clock.
base: biped_terrain.yaml
name: rllib_biped
backend: rllib
rllib: {num_env_runners: 1}
total_timesteps: 20000000        # more than 30 minutes allow: the budget ends it
time_limit_minutes: 30
shadow_fall: 0.0
shadow_replay: 0.0
stages: []
