"""Gait tests on one ``Trajectory``: did it walk, is the gait steady, what phase is it in.

All times in s, speeds in m/s. The step cycle is counted from right touchdowns (the
seed paper's convention, docs/model.md): a stride is one right touchdown to the next.
"""

from __future__ import annotations

import numpy as np

from ..model import Trajectory

MIN_WALKING_SPEED = 0.6
"""Average forward speed (m/s) below which a biped that stays up counts as standing, not
walking: the success rule of the envs' curricula, the benchmark, the claims and limits."""


def _alive(trajectory: Trajectory) -> bool:
    return not (trajectory.fell or trajectory.diverged)


def walked(trajectory: Trajectory, *, min_speed: float = MIN_WALKING_SPEED, last: float = 5.0) -> bool:
    """True if the biped was still walking at the end of the run.

    Walking means: it never fell nor diverged, its hip moved forward faster than
    ``min_speed`` (m/s) over the last ``last`` seconds, and the right leg kept stepping
    there (at least 2 right touchdowns in that window). A biped that stops and stands
    has not walked, however long it stays up.
    """
    if not _alive(trajectory) or len(trajectory.time) < 2:
        return False
    end = trajectory.duration
    start = end - float(last)
    if start < 0.0:
        return False
    if trajectory.metrics(start, end).speed <= min_speed:
        return False
    td = trajectory.right_touchdown_times
    return int(np.count_nonzero((td >= start) & (td <= end))) >= 2


def last_strides(trajectory: Trajectory, n: int = 5, before: float | None = None) -> np.ndarray:
    """Durations (s) of the last ``n`` complete right strides ending at or before
    ``before`` (default: the end of the run); fewer if the run holds fewer."""
    td = trajectory.right_touchdown_times
    if before is not None:
        td = td[td <= before]
    return np.diff(td)[-n:] if n > 0 else np.zeros(0)


def stride_spread(trajectory: Trajectory, n: int = 5) -> float | None:
    """(max - min) / mean of the last ``n`` stride periods; ``None`` with fewer strides."""
    periods = last_strides(trajectory, n)
    if len(periods) < n or n < 1:
        return None
    return float(np.ptp(periods) / periods.mean())


def steady(trajectory: Trajectory, n: int = 5, tol: float = 0.01) -> bool:
    """True if the stride period varies by less than ``tol`` (fraction, (max - min) / mean)
    over the last ``n`` strides, and the biped is still striding at the end of the run
    (no fall, the last right touchdown at most two periods before the end)."""
    if not _alive(trajectory):
        return False
    spread = stride_spread(trajectory, n)
    if spread is None:
        return False
    period = float(last_strides(trajectory, n).mean())
    if trajectory.duration - trajectory.right_touchdown_times[-1] > 2.0 * period:
        return False
    return spread < tol


def steady_period(trajectory: Trajectory, n: int = 5, before: float | None = None) -> float:
    """Mean duration (s) of the last ``n`` right strides ending at or before ``before``.

    Raises ``ValueError`` if no complete stride ends by then."""
    periods = last_strides(trajectory, n, before)
    if len(periods) == 0:
        raise ValueError("no complete right stride before t = "
                         f"{trajectory.duration if before is None else before} s")
    return float(periods.mean())


def phase_at(trajectory: Trajectory, t: float, *, period: float | None = None, n: int = 5) -> float:
    """Phase of the step cycle at time ``t`` (s): ``phi = (t - t_td) / T mod 1``, with
    ``t_td`` the last right touchdown at or before ``t`` and ``T`` the steady period
    (``period`` if given, else the mean of the last ``n`` strides ending by ``t``).

    Raises ``ValueError`` if there is no right touchdown (or, without ``period``, no
    complete stride) by ``t``."""
    td = trajectory.right_touchdown_times
    td = td[td <= t]
    if len(td) == 0:
        raise ValueError(f"no right touchdown at or before t = {t} s")
    T = float(period) if period is not None else steady_period(trajectory, n, before=t)
    if not T > 0.0:
        raise ValueError(f"period must be > 0 s, got {T}")
    return float(((t - td[-1]) / T) % 1.0)
