# Curriculum past the seed paper's limits, for training higher centers (configs/train/biped_terrain.yaml).
#
# The first levels cover the default curriculum's terrains with per-episode ranges; the
# last four go where the fixed CPG (action 0, NOMINAL) falls: uphill beyond about +18 %,
# downhill beyond about -17 %, and forward pushes of 400 N (measured: the fixed CPG falls
# on +20 %, -20 % and every 400 N x 0.2 s push; it walks +18 % and 280 N pushes), then
# rougher irregular ground than the default curriculum's.
# Half of the episodes replay a uniformly chosen earlier level (review), so a learner
# keeps the easy terrain while it works on the hard one. Schema: taga_envs/envs/curriculum.py.

description: "flat to the paper's terrains, then 450 N pushes, +-22 % slopes, 7 cm rough ground; review 0.5"

window: 20
advance_threshold: 0.8
fallback_threshold: 0.3
min_episodes: 20
review: 0.5

levels:
  - name: flat
    terrain: flat
  - name: slopes -6..+6%
    terrain: {kind: slope, grade: [-0.06, 0.06], start: 3.0}
  - name: slopes -10..+10%
    terrain: {kind: slope, grade: [-0.10, 0.10], start: 3.0}
  - name: uphill +8..+15%
    terrain: {kind: slope, grade: [0.08, 0.15], start: 3.0}
  - name: downhill -15..-8%
    terrain: {kind: slope, grade: [-0.15, -0.08], start: 3.0}
  - name: hill +9%/-9%
    terrain: {kind: hill, up: 0.09, down: -0.09, start: 3.0, up_length: 6.0}
  - name: sine 8 m x 4-16 cm
    terrain: {kind: sine, wavelength: 8.0, amplitude: [0.04, 0.16]}
  - name: irregular 2-6 cm
    terrain: {kind: irregular, roughness: [0.02, 0.06], correlation_length: 2.0}
  - name: push 200-300 N
    terrain: flat
    pushes:
      - {force: [200.0, 300.0], duration: 0.2, start: [5.0, 10.0]}
  - name: push 300-450 N
    terrain: flat
    pushes:
      - {force: [300.0, 450.0], duration: 0.2, start: [5.0, 10.0]}
  - name: uphill +15..+22%
    terrain: {kind: slope, grade: [0.15, 0.22], start: 3.0}
  - name: downhill -22..-15%
    terrain: {kind: slope, grade: [-0.22, -0.15], start: 3.0}
  # Last, so that it holds half of the late episodes: a first run with the pushes last
  # lost 3 of 8 irregular benchmark seeds that the fixed CPG walks.
  - name: irregular 3-7 cm
    terrain: {kind: irregular, roughness: [0.03, 0.07], correlation_length: 2.0}
