"""Steepest slopes the biped walks up and down (seed paper section 3.2: +10 % / -15 %).

Each test run starts from the initial condition on flat ground; the constant grade
begins at ``start`` (default x = 3 m, after two strides, when the gait from the initial
condition has converged to within a few ms of its steady period) and the biped must
still be walking after ``duration`` s (``gait.walked``: not fallen, faster than
``min_speed`` over the last 5 s, still stepping). The two limits are found by
bisection on the grade, both searches (and ``per_iteration`` grades of each) in one
batched kernel call per iteration.

Where the slope starts matters: from the initial condition the stride settles only
after about four strides (x ~ 7 m), and a slope that begins at x = 3 m meets the biped
in that transient. For ``CORRECTED_1991`` (measured with this module, 1/800 resolution)
the limits are +7.2 % / -17.8 % with ``start=3.0`` but +14.3 % / -18.1 % with
``start=8.0``; the 9 % uphill fall of docs/model.md is a start-at-3-m effect. Pass
``start=8.0`` to test the seed's claim ("in the steady state of walking on a flat
terrain, the terrain suddenly changes").
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from ..model import NOMINAL, BipedParams, Flat, Slope, Terrain, simulate_batch
from ..model.terrain import DEFAULT_START
from .gait import MIN_WALKING_SPEED, walked
from .tasks import LOCAL, TaskRunner


@dataclass(frozen=True)
class SlopeLimits:
    """Result of ``slope_limits``; unpacks as ``uphill, downhill = result``.

    ``uphill``: steepest grade walked up (fraction, 0.10 = +10 %), ``downhill``: the
    most negative grade walked down (both nan if even flat ground is not walked);
    ``uphill_failed`` / ``downhill_failed``: the gentlest grade found to fail on each
    side (the bracket's other end; nan if the search bound itself was walked, so the
    limit is at least the bound); ``flat_walked``; ``tested``: every (grade, walked)
    run, in order.
    """

    uphill: float
    downhill: float
    uphill_failed: float
    downhill_failed: float
    flat_walked: bool
    tested: tuple[tuple[float, bool], ...]

    def __iter__(self) -> Iterator[float]:
        return iter((self.uphill, self.downhill))


def _terrain(grade: float, start: float) -> Terrain:
    return Flat() if grade == 0.0 else Slope(float(grade), float(start))


def grades_walked(params: BipedParams, grades: list[float], *, duration: float = 20.0,
                  start: float = DEFAULT_START, dt: float = 1e-4, min_speed: float = MIN_WALKING_SPEED,
                  tasks: TaskRunner = LOCAL) -> list[bool]:
    """Whether the biped walks each grade (fraction) for ``duration`` s: one batch, or
    chunks of grades on Ray tasks (``tasks``; the same answers: a chunk ends early only
    when all of its bipeds fell, and a fallen biped has not walked either way)."""
    if not grades:
        return []

    def walk(part: list[float]) -> list[bool]:
        runs = simulate_batch([params] * len(part), [_terrain(g, start) for g in part], duration=duration,
                              dt=dt, record_interval=0.02)
        return [walked(r, min_speed=min_speed) for r in runs]

    return tasks.map(walk, list(grades))


def slope_limits(params: BipedParams = NOMINAL, lo: float = -0.30, hi: float = 0.20, iterations: int = 6,
                 *, per_iteration: int = 1, duration: float = 20.0, start: float = DEFAULT_START,
                 dt: float = 1e-4, min_speed: float = MIN_WALKING_SPEED, tasks: TaskRunner = LOCAL
                 ) -> SlopeLimits:
    """Steepest uphill and downhill grades walked, by bisection in [0, ``hi``] and [``lo``, 0].

    Args:
        params: the biped.
        lo: most negative grade searched (fraction, < 0).
        hi: steepest uphill grade searched (fraction, > 0).
        iterations: bisection rounds after the first batch (flat, ``lo``, ``hi``);
            each shrinks both brackets by a factor ``per_iteration + 1``.
        per_iteration: grades tested inside each bracket per round.
        duration: length of each run (s).
        start: x (m) where the slope begins.
        dt: integration step (s).
        min_speed: forward speed (m/s) over the last 5 s below which it did not walk.
        tasks: where each round's grades run (here, or Ray tasks; the same result).

    Assumes walking fails monotonically with steepness; where it does not, the result
    is a grade that walked next to one that failed (see ``tested`` for every run).
    """
    if not (lo < 0.0 < hi) or not (math.isfinite(lo) and math.isfinite(hi)):
        raise ValueError(f"need finite lo < 0 < hi, got lo={lo!r}, hi={hi!r}")
    if iterations < 0 or per_iteration < 1:
        raise ValueError("iterations must be >= 0 and per_iteration >= 1")
    kw = dict(duration=duration, start=start, dt=dt, min_speed=min_speed, tasks=tasks)
    flat, up_ok, down_ok = grades_walked(params, [0.0, hi, lo], **kw)
    tested = [(0.0, flat), (hi, up_ok), (lo, down_ok)]
    if not flat:
        nan = float("nan")
        return SlopeLimits(nan, nan, nan, nan, False, tuple(tested))
    # Brackets (walked, failed); None once the search bound itself walked.
    brackets: dict[str, tuple[float, float] | None] = {
        "up": None if up_ok else (0.0, hi), "down": None if down_ok else (0.0, lo)}
    for _ in range(iterations):
        plan: list[tuple[str, float]] = []
        for side, br in brackets.items():
            if br is not None:
                ok, bad = br
                step = (bad - ok) / (per_iteration + 1)
                plan += [(side, ok + step * j) for j in range(1, per_iteration + 1)]
        if not plan:
            break
        results = grades_walked(params, [g for _, g in plan], **kw)
        tested += [(g, r) for (_, g), r in zip(plan, results, strict=True)]
        for side, br in brackets.items():
            if br is None:
                continue
            ok, bad = br
            # Outward from the walked end: the first failure closes the bracket.
            for (s, g), r in zip(plan, results, strict=True):
                if s != side:
                    continue
                if r:
                    ok = g
                else:
                    bad = g
                    break
            brackets[side] = (ok, bad)
    up = brackets["up"]
    down = brackets["down"]
    return SlopeLimits(
        uphill=float(hi if up is None else up[0]), downhill=float(lo if down is None else down[0]),
        uphill_failed=float("nan") if up is None else float(up[1]),
        downhill_failed=float("nan") if down is None else float(down[1]),
        flat_walked=True, tested=tuple((float(g), bool(r)) for g, r in tested))


def grade_table(result: SlopeLimits) -> np.ndarray:
    """``(k, 2)`` array of the tested (grade, walked) pairs sorted by grade."""
    arr = np.asarray(result.tested, dtype=np.float64).reshape(-1, 2)
    return arr[np.argsort(arr[:, 0])]
