"""Analyses of simulated gaits: walking / steadiness tests, step-cycle phase, and the
claim suite used to calibrate the model against the seed paper (docs/model.md).

* ``gait``: ``walked``, ``steady``, ``steady_period``, ``phase_at`` for one ``Trajectory``.
* ``claims``: the per-candidate test suite (flat gait, pushes, slopes, rough ground)
  evaluated in a few batched ``simulate_batch`` calls, and its penalty score.
"""

from .gait import last_strides, phase_at, steady, steady_period, stride_spread, walked

__all__ = ["last_strides", "phase_at", "steady", "steady_period", "stride_spread", "walked"]
