# Randomized terrain of every family, for training a higher center that must stay safe
# wherever the fixed CPG walks (configs/train/biped_terrain.yaml). Not a curriculum: every
# episode draws one of the levels uniformly (start at the last level, review = (n-1)/n, no
# fall-back, nothing to advance to) and then its ranges. The ranges run past the fixed
# CPG's limits (uphill > +18 %, downhill < -17 %, forward pushes of 400 N) so that the
# policy has something to learn, and cover what it must not lose: the slopes, hills,
# sinusoids of several wavelengths and amplitudes, irregular ground and pushes of random
# size and phase that the fixed CPG walks.
#
# Every level but flat also carries one push of random size (backward to forward, small
# ones included), time and duration: with pushes in 4 of the 14 levels only, about 3 % of
# the episodes held a forward push of 350 N or more, and the centers trained on that fell
# on most 400 N pushes and on some the fixed CPG survives. A push lasts at most 0.3 s of
# a 20 s episode, so the terrain itself is still most of the data.

description: "randomized: slopes, hills, sinusoids, irregular ground, composites, each with a push (uniform mixture)"

window: 20
advance_threshold: 1.0
fallback_threshold: 0.0
min_episodes: 20
start_level: 13
review: 0.9286          # 13/14: the other 13 levels uniformly, the last one 1/14

levels:
  - name: flat
    terrain: flat
  - name: slopes -22..+22%
    terrain: {kind: slope, grade: [-0.22, 0.22], start: [1.0, 8.0]}
    pushes:
      - {force: [-300.0, 450.0], duration: [0.1, 0.3], start: [3.0, 16.0]}
  - name: uphill +12..+24%
    terrain: {kind: slope, grade: [0.12, 0.24], start: [1.0, 8.0]}
    pushes:
      - {force: [-250.0, 350.0], duration: [0.1, 0.3], start: [3.0, 16.0]}
  - name: downhill -24..-12%
    terrain: {kind: slope, grade: [-0.24, -0.12], start: [1.0, 8.0]}
    pushes:
      - {force: [-250.0, 350.0], duration: [0.1, 0.3], start: [3.0, 16.0]}
  - name: hills
    terrain: {kind: hill, up: [0.03, 0.15], down: [-0.15, -0.03], start: [1.0, 6.0], up_length: [2.0, 10.0]}
    pushes:
      - {force: [-300.0, 450.0], duration: [0.1, 0.3], start: [3.0, 16.0]}
  - name: sinusoids 2-16 m x 2-20 cm
    terrain: {kind: sine, wavelength: [2.0, 16.0], amplitude: [0.02, 0.20], start: [0.0, 4.0]}
    pushes:
      - {force: [-300.0, 450.0], duration: [0.1, 0.3], start: [3.0, 16.0]}
  - name: irregular 2-8 cm
    terrain: {kind: irregular, roughness: [0.02, 0.08], correlation_length: [1.0, 4.0]}
    pushes:
      - {force: [-300.0, 450.0], duration: [0.1, 0.3], start: [3.0, 16.0]}
  - name: slope + sinusoid
    terrain:
      kind: composite
      parts:
        - {kind: slope, grade: [-0.12, 0.12], start: [1.0, 6.0]}
        - {kind: sine, wavelength: [3.0, 12.0], amplitude: [0.02, 0.12]}
    pushes:
      - {force: [-300.0, 450.0], duration: [0.1, 0.3], start: [3.0, 16.0]}
  - name: hill + irregular
    terrain:
      kind: composite
      parts:
        - {kind: hill, up: [0.03, 0.12], down: [-0.12, -0.03], start: [1.0, 6.0], up_length: [2.0, 8.0]}
        - {kind: irregular, roughness: [0.01, 0.05], correlation_length: [1.0, 3.0]}
    pushes:
      - {force: [-300.0, 450.0], duration: [0.1, 0.3], start: [3.0, 16.0]}
  - name: slope + irregular
    terrain:
      kind: composite
      parts:
        - {kind: slope, grade: [-0.15, 0.15], start: [1.0, 6.0]}
        - {kind: irregular, roughness: [0.01, 0.05], correlation_length: [1.0, 3.0]}
    pushes:
      - {force: [-300.0, 450.0], duration: [0.1, 0.3], start: [3.0, 16.0]}
  - name: forward pushes 150-500 N
    terrain: flat
    pushes:
      - {force: [150.0, 500.0], duration: [0.1, 0.3], start: [3.0, 14.0]}
  - name: backward pushes 100-350 N
    terrain: flat
    pushes:
      - {force: [-350.0, -100.0], duration: [0.1, 0.3], start: [3.0, 14.0]}
  - name: pushes on slopes
    terrain: {kind: slope, grade: [-0.12, 0.12], start: [1.0, 6.0]}
    pushes:
      - {force: [100.0, 400.0], duration: [0.1, 0.3], start: [3.0, 14.0]}
  - name: two pushes on irregular ground
    terrain: {kind: irregular, roughness: [0.01, 0.05], correlation_length: [1.0, 3.0]}
    pushes:
      - {force: [-250.0, 400.0], duration: [0.1, 0.3], start: [3.0, 8.0]}
      - {force: [-250.0, 400.0], duration: [0.1, 0.3], start: [10.0, 16.0]}
