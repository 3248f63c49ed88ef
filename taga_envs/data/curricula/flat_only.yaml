# One level: flat ground, no pushes. The curriculum never moves; use it to train or
# evaluate on flat ground through the same code path as the other curricula.
description: "flat ground only"

window: 20
advance_threshold: 0.8
fallback_threshold: 0.3

levels:
  - name: flat
    terrain: flat
