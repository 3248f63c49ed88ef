# The stop-31 biped headline's second training (its model: models/biped_replay.zip): the
# 30-minute biped_terrain.yaml model (kept as models/biped_terrain_base.zip) trained on
# for 2.0 M agent steps with the fixed-CPG shadow (agents/cpg_shadow.py) and hard-example
# replay:
#   taga-envs train --config configs/train/biped_replay.yaml --init-from models/biped_terrain_base.zip
# Every training biped has a shadow (the fixed CPG from the same reset); a fall while the
# shadow still walks costs shadow_fall more, and the start of that episode (terrain, pending
# pushes, initial noise) goes into a buffer that half of the later episodes restart from.
# Measured (docs/biped-agent-notes.md, stop 31): the same fine-tune without the replay
# walks the two held-out runs the base loses and loses backward pushes near phase 0.3
# that the base and the fixed CPG walk (4 on biped_fresh4, 2 on biped_pushes); with it
# none of the 812 runs of the nine biped suites is lost.
base: biped_terrain.yaml
name: biped_replay
total_timesteps: 2000000
time_limit_minutes: 30
shadow_fall: 200.0
shadow_replay: 0.5
ppo: {learning_rate: 3.0e-5}
checkpoint_freq: 500000
