# The biped headline (models/biped_terrain.zip) by step counts instead of a wall-clock
# budget: biped_shadowrun.yaml, seed 0, with its second stage ended where the 30-minute
# budget ended it on the machine the headline was trained on (191 rollouts of 16 x 256
# steps; training.json of the model: 782352 steps, one vector step of the 192nd rollout
# before the budget stopped it). No time limit, so the machine's speed no longer sets the model:
#   taga-envs train --config configs/train/biped_headline.yaml
# Measured here (one torch thread, OMP_NUM_THREADS=1 as the headline was trained; 25.6 min
# beside benchmarks): the policy (policy.pth) is the committed one bit for bit; the
# VecNormalize statistics differ from the committed ones by that one vector step's 16
# observations, which the budget's stop counted in after the last update (relative
# difference at most 3.5e-6).
base: biped_shadowrun.yaml
name: biped_headline
time_limit_minutes: null
stages:
  - name: biped_shadowrun_fine
    total_timesteps: 782336
    ppo: {learning_rate: 1.0e-4}
