"""Synchronisation of two walking bipeds, from recorded ``taga_pair_v0`` rollouts.

A ``PairRecord`` holds one episode (hip positions and speeds every control step, and
every touchdown of both bipeds; ``taga_envs.envs.rollout.rollout`` records one). The
functions below measure, from it, what the seed paper's section 4 claims about two
coupled bipeds (``docs/reproduce.md``, Fig. 7 and Fig. 8):

* ``phase_difference``: at each right touchdown of biped_0, how much later (cycles)
  biped_1's nearest right touchdown comes, in units of biped_0's stride period, wrapped
  to [-0.5, 0.5) (> 0: biped_1 lags).
* ``time_to_lock``, ``steady_phase_error``: when it locks, and how close to in phase.
* ``stride_lengths``, ``step_length_difference``: stride length (right touchdown to
  right touchdown, m) and the relative difference between the bipeds.
* ``hip_distance``, ``stride_mean_hip_distance``: x_1 - x_0 (m) over time.

Times are episode times (s), as in the env.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .phase import wrap_phase


@dataclass
class PairRecord:
    """One recorded pair episode. ``S`` control steps, index 0 / 1 = biped_0 / biped_1.

    Attributes:
        time: ``(S,)`` episode time after each step (s).
        hip_x: ``(S, 2)`` hip x (m).
        hip_speed: ``(S, 2)`` hip x velocity (m/s).
        u0_hip: ``(S, 2)`` hip drive set by the higher centers.
        rewards: ``(S, 2)`` rewards.
        right, left: per biped a ``(k, 2)`` array of touchdowns: time (s), ankle x (m).
        terminated, truncated: how the episode ended (False, False: ``steps`` ran out).
        fell: ``(2,)`` whether each biped fell or diverged.
        seed: the reset seed.
    """

    time: np.ndarray
    hip_x: np.ndarray
    hip_speed: np.ndarray
    u0_hip: np.ndarray
    rewards: np.ndarray
    right: tuple[np.ndarray, np.ndarray]
    left: tuple[np.ndarray, np.ndarray]
    terminated: bool
    truncated: bool
    fell: np.ndarray
    seed: int | None
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def duration(self) -> float:
        """Episode time reached (s)."""
        return float(self.time[-1]) if len(self.time) else 0.0


def phase_difference(record: PairRecord, *, start: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Phase difference per stride of biped_0: ``(times (s), dphi (cycles))``.

    For each right touchdown t0 of biped_0 at or after ``start`` s that is followed by
    another (period T = next - t0), dphi = (t1 - t0) / T wrapped to [-0.5, 0.5), t1 the
    right touchdown of biped_1 nearest to t0. dphi > 0: biped_1 steps later.
    """
    return touchdown_phase_difference(record.right[0][:, 0], record.right[1][:, 0], start=start)


def touchdown_phase_difference(a: np.ndarray, b: np.ndarray, *, start: float = 0.0
                               ) -> tuple[np.ndarray, np.ndarray]:
    """``phase_difference`` from the right touchdown times (s) ``a`` of biped_0 and ``b``
    of biped_1."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    if len(a) < 2 or len(b) < 1:
        return np.zeros(0), np.zeros(0)
    t0, periods = a[:-1], np.diff(a)
    nearest = b[np.argmin(np.abs(b[None, :] - t0[:, None]), axis=1)]
    dphi = wrap_phase((nearest - t0) / periods)
    keep = t0 >= start
    return t0[keep], dphi[keep]


def time_to_lock(phase_diff: np.ndarray, times: np.ndarray, tol: float = 0.05,
                 strides: int = 5) -> float | None:
    """First time (s) from which ``|phase_diff| <= tol`` holds for every later stride,
    provided that is at least ``strides`` strides; ``None`` if it never locks so.

    ``phase_diff`` and ``times`` as returned by ``phase_difference``.
    """
    dphi = np.abs(np.asarray(phase_diff, dtype=np.float64))
    times = np.asarray(times, dtype=np.float64)
    if dphi.shape != times.shape:
        raise ValueError(f"phase_diff {dphi.shape} and times {times.shape} must have the same shape")
    outside = np.nonzero(dphi > tol)[0]
    first = int(outside[-1]) + 1 if outside.size else 0
    if len(dphi) - first < strides:
        return None
    return float(times[first])


def steady_phase_error(phase_diff: np.ndarray, strides: int = 10) -> float:
    """Mean phase difference (cycles, signed) over the last ``strides`` strides."""
    dphi = np.asarray(phase_diff, dtype=np.float64)
    if len(dphi) < 1:
        raise ValueError("no strides recorded")
    return float(dphi[-strides:].mean())


def stride_lengths(record: PairRecord, index: int) -> tuple[np.ndarray, np.ndarray]:
    """Biped ``index``'s strides: ``(end times (s), lengths (m))``, right touchdown to
    right touchdown."""
    td = record.right[index]
    return td[1:, 0], np.diff(td[:, 1])


def step_length_difference(record: PairRecord, strides: int = 10) -> float:
    """Relative stride-length difference ``(L1 - L0) / mean(L0, L1)`` of the mean stride
    lengths over each biped's last ``strides`` strides (the seed's Fig. 8 "step length")."""
    _, l0 = stride_lengths(record, 0)
    _, l1 = stride_lengths(record, 1)
    if len(l0) < 1 or len(l1) < 1:
        raise ValueError("fewer than two right touchdowns of a biped")
    m0, m1 = l0[-strides:].mean(), l1[-strides:].mean()
    return float((m1 - m0) / (0.5 * (m0 + m1)))


def hip_distance(record: PairRecord) -> tuple[np.ndarray, np.ndarray]:
    """``(times (s), x_1 - x_0 (m))`` every control step."""
    return record.time.copy(), record.hip_x[:, 1] - record.hip_x[:, 0]


def stride_mean_hip_distance(record: PairRecord) -> tuple[np.ndarray, np.ndarray]:
    """Hip distance x_1 - x_0 (m) averaged over each stride of biped_0 (removes the
    within-stride oscillation): ``(stride mid times (s), mean distance (m))``."""
    t, d = hip_distance(record)
    a = record.right[0][:, 0]
    mids, means = [], []
    for lo, hi in zip(a[:-1], a[1:], strict=True):
        sel = (t >= lo) & (t < hi)
        if sel.any():
            mids.append(0.5 * (lo + hi))
            means.append(d[sel].mean())
    return np.asarray(mids), np.asarray(means)


def summary(record: PairRecord, *, tol: float = 0.05, strides: int = 10) -> dict[str, Any]:
    """The headline figures of one rollout as a plain dict (JSON-friendly)."""
    times, dphi = phase_difference(record)
    _, dist = stride_mean_hip_distance(record)
    out: dict[str, Any] = {
        "duration": record.duration, "fell": bool(record.fell.any()),
        "time_to_lock": time_to_lock(dphi, times, tol, 5) if len(dphi) else None,
        "steady_phase_error": steady_phase_error(dphi, strides) if len(dphi) else None,
        "final_hip_distance": float(dist[-1]) if len(dist) else None,
    }
    try:
        out["step_length_difference"] = step_length_difference(record, strides)
    except ValueError:
        out["step_length_difference"] = None
    return out


__all__ = ["PairRecord", "hip_distance", "phase_difference", "steady_phase_error", "step_length_difference",
           "stride_lengths", "stride_mean_hip_distance", "summary", "time_to_lock",
           "touchdown_phase_difference"]
