# The biped higher center in one training of two stages, the fixed-CPG shadow and the
# hard-example replay in both: 4.5 M agent steps of biped_terrain.yaml (lr 3e-4) with
# them, then 2.0 M more at lr 1e-4.
#   taga-envs train --config configs/train/biped_shadowrun.yaml
# The shadow (agents/cpg_shadow.py): every training biped gets a second one from the same
# reset, stepped with action 0 (the fixed CPG); a fall while the shadow still walks costs
# shadow_fall more, and the start of that episode (terrain, pending pushes, initial noise)
# goes into a buffer that half of the later episodes restart from. From the first step on,
# not only in a fine-tune (biped_onerun.yaml): the policy learns from the start which
# falls the CPG would not have taken. Measured (README, Results; docs/biped-agent-notes.md,
# stops 33-34): alone here (one torch thread) the first stage took 24.8 min and the budget
# stopped the second after 0.78 M steps: seed 0 so is models/biped_terrain.zip, which loses
# none of the 1202 runs of the thirteen biped suites (biped_headline.yaml: the same by step
# counts). On a quicker day seeds 1 and 2 took 23.1 and 20.6 min for the first stage, got
# 1.41 and 1.995 M steps of the second, and lose 11 and 2 of the 1202 (backward pushes).
# The full 6.5 M steps (three seeds, three at once, longer budget) lose 1, 4 and 1 of five
# suites' 422 runs (biped_onerun.yaml: 0, 41, 14).
base: biped_terrain.yaml
name: biped_shadowrun
total_timesteps: 4500000         # the first stage
time_limit_minutes: 30           # both stages together
shadow_fall: 200.0
shadow_replay: 0.5
stages:
  - name: biped_shadowrun_fine
    total_timesteps: 2000000
    ppo: {learning_rate: 1.0e-4}
