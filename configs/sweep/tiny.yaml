# Test-size sweep (about a minute on 2 cores): two trials of the tiny biped config, one
# CPU each, over the learning rate and the alive bonus, ASHA early stopping.
train: ../train/tiny_biped.yaml
name: tiny
metric: episode_return_mean
mode: max
num_samples: 2
cpus_per_trial: 1
seed: 1
scheduler: {type: asha, grace_period: 1, reduction_factor: 2}
search_space:
  ppo.learning_rate: {loguniform: [1.0e-4, 1.0e-3]}
  env.reward_weights.alive: {uniform: [1.0, 3.0]}
  eval.eval_freq: 100000
