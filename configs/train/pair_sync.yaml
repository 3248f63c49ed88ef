# PPO coordinator for taga_pair_v0: one parameter-shared policy is both higher centers
# (each agent one SB3 env, all pairs in one PairBatch). The pulses stay on; the policy
# acts as a residual on equation (5) (action_mode: residual: d(u0_hip)/dt = 0.5 clip(e + a),
# e equation 5's rate action), so action 0 is the analytic coupler, which equalizes the
# step lengths, and the residual pays action * a**2 per step: it is used to lock faster
# and to close what equation (5) leaves (leg length x 1.03 settles at 0.05 cycles).
# The hip drives may go to +-1.6 (u0_hip_limit; the env's default is 1.0): a slower pair
# locks mismatches that equation (5) cannot, leg x 1.05 included (docs/rationale/pair-coordinator.md).
# Observations are normalized (VecNormalize). Budget: 30 minutes of wall-clock.
name: pair_sync
kind: pair
seed: 0
n_envs: 20                      # pairs -> 40 SB3 envs
total_timesteps: 4000000         # the committed model got 3.8 M within the budget; three
                                 # seeds run to 8.0 M were worse at the end than at 4.0 M
                                 # (their checkpoints, docs/rationale/pair-coordinator.md)
time_limit_minutes: 30
normalize: true
env:
  params: claim                 # CORRECTED_1991, as the analytic coupler's experiments
  # One mismatch and start phase per pair (pair k takes entry k), none of them the
  # benchmark's, so the benchmark is held out. Trained on 8 pairs of milder masses, the
  # coordinator fell once in the benchmark (the heavier biped, mass x 1.1, started near
  # anti-phase), so this set holds heavier and lighter bipeds and more starts near
  # anti-phase; the last four (leg x 1.06, x 0.94, mass x 0.87, x 1.18) need the wider
  # hip-drive bound (u0_hip_limit below), so that the policy meets mismatches that need
  # it. The last, mass x 1.18, falls at 2.76 s before the interaction (CORRECTED_1991
  # walks x 1.15, not x 1.16); x 1.14 in its place (three seeds) was worse. Drawing the
  # characters and starts per reset (env.character_ranges, env.phase_offset_range) was
  # worse too (docs/rationale/pair-coordinator.md).
  character: [{u0_offset: 0.1}, {u0_offset: -0.2}, {leg_scale: 1.02}, {mass_scale: 1.05},
              {u0_offset: 0.25}, {u0_offset: -0.1}, {leg_scale: 0.98}, {mass_scale: 0.93},
              {mass_scale: 1.08}, {mass_scale: 1.13}, {mass_scale: 0.9}, {leg_scale: 1.04},
              {leg_scale: 0.96}, {u0_offset: 0.35}, {u0_offset: -0.35}, {mass_scale: 1.12},
              {leg_scale: 1.06}, {leg_scale: 0.94}, {mass_scale: 0.87}, {mass_scale: 1.18}]
  pulse: true
  action_mode: residual
  # Residuals within +-0.1 act as 0: where the deterministic policy has nothing to add
  # it is equation (5) bit for bit. Without it three seeds locked a few ms after equation
  # (5) on most runs both lock (the same stride, a slightly shifted gait); with it still
  # later on 7-8 of 9 (the policy keeps acting, with a common bias that slows both bipeds:
  # docs/rationale/pair-coordinator.md), but 16/18 held-out runs locked for two of three seeds (12-16
  # without).
  residual_deadzone: 0.1
  # With +-1.0 (three seeds, 16 pairs) the mean drive ran into the bound and leg x 1.05
  # stayed unlocked; with 1.6 (three seeds, 20 pairs, 2.9 M steps, no delay) every seed
  # locked all 12 default runs, and two of them all 18 held-out ones, but 0.03-0.1 s
  # later than equation (5) where it locks early. Past about -2 the bipeds fall.
  u0_hip_limit: 1.6
  # Equation (5) alone for the first 8.5 s of interaction: it locks most pairs within
  # them, at its own time, bit for bit; the residual then locks the rest (slowing the
  # pair) and trims the step lengths. With 1.6 and this delay (three seeds, 3.8 M steps)
  # two seeds locked every default and held-out run, never later on 7 of 9 and 7 of 7,
  # within 0.033 % on the default benchmark (docs/rationale/pair-coordinator.md).
  residual_delay: 8.5
  phase_offset: [0.2, -0.25, 0.35, -0.4, 0.5, 0.25, -0.35, 0.4,
                 0.48, -0.42, 0.4, -0.48, 0.15, 0.38, -0.2, 0.5,
                 0.45, -0.3, 0.5, -0.45]
  max_cycles: 2000              # 40 s: the residual acts for about the last 28 s
  reward_mode: shared
  # phase first; distance, speed as default. lock: a bonus per step inside the benchmark's
  # lock tolerance (0.05 cycles, with margin), where cos(2 pi dphi) is nearly flat; it
  # made the coordinator lock strides earlier and close the step lengths (seed 0,
  # default benchmark: max step-length difference 0.21 % -> 0.04 %). Tried beside it, on
  # seed 0: drive 0.3 (a price on the mean of the two hip drives; see
  # docs/rationale/pair-coordinator.md) and distance 1.0 / speed 0.1, both no better held out; drive
  # 1.0 with lock 0.5 (two seeds) locked a stride later than equation 5 on most runs;
  # lock 2.0 (three seeds) and action_mode differential (three seeds) were worse; so was
  # env.residual_delay 17 and 9 with the +-1 bound (three seeds each: 0.2-0.7 %
  # step-length difference and fewer locks; docs/rationale/pair-coordinator.md), and lock_band 0.015
  # (three seeds behind the phase gate: 0.10-0.60 %).
  reward_weights: {phase: 2.0, action: 0.5, lock: 1.0, lock_band: 0.04}
ppo:
  n_steps: 256                  # x 40 envs = 10240 per rollout
  batch_size: 512
  learning_rate: 1.0e-4         # 3e-4 peaked at 2M steps, then fell apart
  gamma: 0.995
  gae_lambda: 0.95
  ent_coef: 0.0
  clip_range: 0.2
  n_epochs: 10
  policy_kwargs:
    net_arch: [64, 64]
    activation_fn: tanh
    log_std_init: -1.0
eval:
  seeds: [2000, 2001]
  # A held-out mismatch and start phase; and how the model is deployed (evaluate, bench,
  # the eval callback): the phase gate, equation (5) alone until the pair is within 0.03
  # cycles, or two strides within 0.05, or, from 4 s of interaction on, stalls below 0.4
  # (envs/gate.py). Training with the phase gate (three seeds, 8 M and 4 M steps)
  # learned much less; the committed model, trained with the time gate and run behind the
  # phase gate, is no later than equation (5) on every run both lock, in both suites (not
  # every seed is: docs/rationale/pair-coordinator.md). gate_slowing: behind the open gate, both drives are lowered
  # together while the pair is outside 0.03 cycles (envs/gate.py), which locks the steady
  # errors equation (5) leaves on shorter legs (docs/rationale/pair-coordinator.md, "gate_slowing").
  # gate_gain_rate: behind the open gate each biped's sensory gain a2 moves against its
  # phase lead, which locks legs shorter than about x 0.958 (docs/rationale/pair-coordinator.md,
  # "gate_gain_rate"; at 0.3, with the gate's GATE_PROGRESS at 0.06: "GATE_PROGRESS"),
  # and walks with that integral minus 1.0 x dphi ("gate_gain_proportional"). There
  # equation (5)'s hip-distance term also counts 1 + 3 times ("gate_distance_gain").
  env: {phase_offset: -0.3, character: {u0_offset: -0.2}, residual_gate: phase, residual_delay: 4.0,
        gate_slowing: 0.3, gate_gain_rate: 0.3, gate_gain_proportional: 1.0, gate_distance_gain: 3.0}
  eval_freq: 250000
  n_eval_episodes: 4
checkpoint_freq: 500000
progress_bar: false
