# The run config the committed model was trained with: configs/train/pair_sync.yaml's env,
# reward and PPO settings, seed 0, total_timesteps 8000000 within a 30-minute budget
# (time_limit_minutes), which ended the training after 3799080 steps (training.json).
name: pair_sync
kind: pair
seed: 0
n_envs: 20
total_timesteps: 8000000
env:
  params: claim
  character:
  - u0_offset: 0.1
  - u0_offset: -0.2
  - leg_scale: 1.02
  - mass_scale: 1.05
  - u0_offset: 0.25
  - u0_offset: -0.1
  - leg_scale: 0.98
  - mass_scale: 0.93
  - mass_scale: 1.08
  - mass_scale: 1.13
  - mass_scale: 0.9
  - leg_scale: 1.04
  - leg_scale: 0.96
  - u0_offset: 0.35
  - u0_offset: -0.35
  - mass_scale: 1.12
  - leg_scale: 1.06
  - leg_scale: 0.94
  - mass_scale: 0.87
  - mass_scale: 1.18
  pulse: true
  action_mode: residual
  residual_deadzone: 0.1
  u0_hip_limit: 1.6
  residual_delay: 8.5
  phase_offset:
  - 0.2
  - -0.25
  - 0.35
  - -0.4
  - 0.5
  - 0.25
  - -0.35
  - 0.4
  - 0.48
  - -0.42
  - 0.4
  - -0.48
  - 0.15
  - 0.38
  - -0.2
  - 0.5
  - 0.45
  - -0.3
  - 0.5
  - -0.45
  max_cycles: 2000
  reward_mode: shared
  reward_weights:
    phase: 2.0
    action: 0.5
    lock: 1.0
    lock_band: 0.04
curriculum: null
ppo:
  n_steps: 256
  batch_size: 512
  learning_rate: 0.0001
  gamma: 0.995
  gae_lambda: 0.95
  ent_coef: 0.0
  clip_range: 0.2
  n_epochs: 10
  policy: MlpPolicy
  policy_kwargs:
    net_arch:
    - 64
    - 64
    activation_fn: tanh
    log_std_init: -1.0
eval:
  seeds:
  - 2000
  - 2001
  env:
    phase_offset: -0.3
    character:
      u0_offset: -0.2
    # Deployment settings (evaluate and bench read eval.env; training ran the time gate of
    # env.residual_delay 8.5). residual_gate phase: the residual waits for the phase gate,
    # equation (5) alone until the pair is within 0.03 cycles, or two strides within 0.05,
    # or, from 4 s of interaction on, stalls below 0.4 (docs/rationale/pair-coordinator.md, "residual_gate").
    residual_gate: phase
    residual_delay: 4.0
    # Behind the open gate both drives are lowered together while the pair is outside 0.03
    # cycles, at up to 0.3 (docs/rationale/pair-coordinator.md, "gate_slowing").
    gate_slowing: 0.3
    # Behind the open gate each biped's sensory gain a2 moves against its phase lead at 0.3
    # per s per cycle, within x 0.8-1.2, which locks the shorter legs the hip drives cannot
    # (docs/rationale/pair-coordinator.md, "gate_gain_rate"); with the gate's GATE_PROGRESS at 0.06,
    # equation (5)'s creep from anti-phase counts as a stall, which the rules close sooner
    # (docs/rationale/pair-coordinator.md, "GATE_PROGRESS").
    gate_gain_rate: 0.3
    # The a2 factor a biped walks with is the integral above minus 1.0 x dphi, which damps
    # the integral's overshoot behind an early gate (docs/rationale/pair-coordinator.md,
    # "gate_gain_proportional").
    gate_gain_proportional: 1.0
    # Behind the open gate equation (5)'s hip-distance term counts 1 + 3 times, which closes
    # the distance an anti-phase start leaves before the step lengths are read
    # (docs/rationale/pair-coordinator.md, "gate_distance_gain").
    gate_distance_gain: 3.0
  eval_freq: 250000
  n_eval_episodes: 4
checkpoint_freq: 500000
progress_bar: false
device: cpu
time_limit_minutes: 30.0
backend: sb3
rllib: {}
normalize:
  norm_obs: true
  norm_reward: true
  clip_obs: 10.0
  clip_reward: 10.0
