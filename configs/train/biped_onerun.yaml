# The biped higher center in one training of two stages: 5.5 M agent steps of
# biped_terrain.yaml, then 2.0 M more with the fixed-CPG shadow and hard-example replay.
# The stop-31 headline (models/biped_replay.zip) is two trainings, 30 minutes of biped_terrain.yaml
# and 2.0 M steps of biped_replay.yaml (42 minutes); this is the same recipe cut to about 30
# minutes. Measured alone here (one torch thread): 21.3 min + 10.1 min (3310 steps/s with
# the shadow), 31.4 min; with a 30-minute budget the second stage stops at 1.73 M steps.
#   taga-envs train --config configs/train/biped_onerun.yaml
# The second stage: every training biped gets a shadow, the fixed CPG from the same reset
# (agents/cpg_shadow.py); a fall while the shadow still walks costs shadow_fall more, and the
# start of that episode (terrain, pending pushes, initial noise) goes into a buffer that half
# of the later episodes restart from. Its learning rate is 1e-4, not the headline's 3e-5:
# after the shorter first stage 3e-5 left backward pushes lost with all three seeds.
# Measured (docs/biped-agent-notes.md, stop 32): seed 0 loses 1 of the 938 runs of the ten
# biped suites (the headline none); seeds 1 and 2 lose backward pushes on the push suites.
base: biped_terrain.yaml
name: biped_onerun
total_timesteps: 5500000         # the first stage
time_limit_minutes: 35           # both stages together: room for the measured 31.4 min
stages:
  - name: biped_onerun_replay
    total_timesteps: 2000000
    shadow_fall: 200.0
    shadow_replay: 0.5
    ppo: {learning_rate: 1.0e-4}
