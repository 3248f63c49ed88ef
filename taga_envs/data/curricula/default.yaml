# Default terrain curriculum for the Taga (1991) biped, easiest level first.
#
# Order: flat -> slopes growing to +-15 % -> the seed paper's hill
# (+9 % then -9 %, Fig. 5C) -> an 8 m sinusoid with amplitude growing to 16 cm ->
# irregular ground of growing roughness (a fresh random profile every episode) ->
# forward pushes on the head (200 N, then the paper's 280 N, 0.2 s, at a random time).
# The seed paper reports +10 % / -15 % as the limits of its controller, so the +15 %
# level is a stretch goal beyond the paper.
#
# Schema (taga_envs/envs/curriculum.py):
#   terrain: a CLI string (flat, slope:GRADE[@START], hill:UP,DOWN[@START],
#            sine:WAVELENGTH,AMPLITUDE[@START], irregular:SEED[,ROUGHNESS])
#            or a mapping {kind: flat|slope|hill|sine|irregular, <field>: value}.
#   A numeric field written [low, high] is drawn uniformly per episode.
#   pushes:  [{force: N, duration: s, start: s of episode time[, force_y: N]}]
# Grades are fractions (0.10 = +10 %, uphill in +x), lengths in m.

description: "flat, slopes to +-15 %, hill, 8 m sinusoid to 16 cm, irregular ground, pushes"

# Advance when >= 80 % of the last 20 episodes at the level succeeded; fall back
# when < 30 % did. No change before 20 episodes at a level.
window: 20
advance_threshold: 0.8
fallback_threshold: 0.3
min_episodes: 20

levels:
  - name: flat
    terrain: flat

  # Slopes begin after 3 m of flat run-up (slope:GRADE@START).
  - name: slope +3%
    terrain: slope:0.03@3
  - name: slope -3%
    terrain: slope:-0.03@3
  - name: slope +6%
    terrain: slope:0.06@3
  - name: slope -6%
    terrain: slope:-0.06@3
  - name: slope +10%
    terrain: slope:0.10@3
  - name: slope -10%
    terrain: slope:-0.10@3
  - name: slope +15%
    terrain: slope:0.15@3
  - name: slope -15%
    terrain: slope:-0.15@3

  # The paper's hill: +9 % for 6 m, then -9 % back down to the starting level.
  - name: hill +9%/-9%
    terrain: {kind: hill, up: 0.09, down: -0.09, start: 3.0, up_length: 6.0}

  # Sinusoid of 8 m wavelength; amplitude grows to the paper's 16 cm.
  - name: sine 8 m x 4 cm
    terrain: {kind: sine, wavelength: 8.0, amplitude: 0.04}
  - name: sine 8 m x 8 cm
    terrain: {kind: sine, wavelength: 8.0, amplitude: 0.08}
  - name: sine 8 m x 12 cm
    terrain: {kind: sine, wavelength: 8.0, amplitude: 0.12}
  - name: sine 8 m x 16 cm
    terrain: {kind: sine, wavelength: 8.0, amplitude: 0.16}

  # Irregular ground: no seed given, so every episode draws a new profile. Knots every
  # 2 m (slow compared with a ~0.85 m step), height std dev = roughness (m).
  - name: irregular 2 cm
    terrain: {kind: irregular, roughness: 0.02, correlation_length: 2.0}
  - name: irregular 4 cm
    terrain: {kind: irregular, roughness: 0.04, correlation_length: 2.0}
  - name: irregular 6 cm
    terrain: {kind: irregular, roughness: 0.06, correlation_length: 2.0}

  # Forward pushes on the head on flat ground, at a random time between 5 s and 10 s of
  # episode time (after the gait has settled; episodes must run longer than 10 s).
  - name: push 200 N
    terrain: flat
    pushes:
      - {force: 200.0, duration: 0.2, start: [5.0, 10.0]}
  - name: push 280 N
    terrain: flat
    pushes:
      - {force: 280.0, duration: 0.2, start: [5.0, 10.0]}
