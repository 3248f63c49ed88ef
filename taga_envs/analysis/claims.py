"""The calibration claim suite: does a parameter set walk like a person AND meet the seed
paper's robustness claims (docs/model.md: the parameter sets and the paper's claims)?

A candidate is 11 numbers (``PARAM_NAMES``): the ankle gains p_af, p_ae (N m), the tonic
drive u0, and a multiplier on each feedback gain a1..a8 of ``CORRECTED_1991``; every
other value is ``CORRECTED_1991``'s. ``evaluate`` runs a whole population in three
batched ``simulate_batch`` calls:

1. every candidate on flat ground, +10 % uphill, -15 % downhill, the 8 m / 16 cm
   sinusoid, the 9 % hill and one irregular profile (``terrain_duration`` s each);
2. candidates that walked on flat ground only: a 280 N x 0.2 s forward push at
   ``n_phases`` old phases spread over one stride (push start = first right touchdown
   after ``push_time`` + k T / n, T the flat run's steady period; the push-free part of
   the run is identical to the flat run, so the old phase is exactly k / n);
3. the same candidates: an 840 N x 0.2 s push at ``n_big_phases`` phases.

Claims (each one pass / fail, with a soft penalty, see ``score``):

=================  ===========================================================================
flat_walk          walked (``gait.walked``) for the whole flat run
flat_gait          period, speed, double support over the last ``gait_window`` s inside bands
flat_steady        stride period spread < 1 % over the last 5 strides
push_280           walked ``post_push`` s after the push at every phase
push_840_falls     fell after the big push at least once
uphill_10, downhill_15, sinusoid, hill, irregular: walked for the whole run
=================  ===========================================================================

The score (lower is better, 0 = every claim passed) adds one penalty per claim: 0 when
it passes, otherwise 1 plus a soft margin in [0, 1] (push_280: 1 plus twice the mean
shortfall over phases, up to 3). Walking shortfall: a fall counts by how early it came
(0.5 .. 1), a biped that is up but too slow or not stepping by its speed deficit
(0.5 .. 1), so standing still is as bad as falling at once and is never rewarded.
Claims that were not run (pushes, after a failed flat walk) get their maximum penalty.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, replace
from functools import partial
from typing import Any

import numpy as np

from ..model import (
    CORRECTED_1991,
    BipedParams,
    Flat,
    Hill,
    Irregular,
    Push,
    Sinusoid,
    Slope,
    Terrain,
    Trajectory,
    simulate_batch,
)
from .gait import MIN_WALKING_SPEED, stride_spread, walked
from .tasks import LOCAL, TaskRunner

PARAM_NAMES: tuple[str, ...] = ("p_af", "p_ae", "u0", "a1", "a2", "a3", "a4", "a5", "a6", "a7", "a8")
"""Calibrated quantities: ankle flexor/extensor gains (N m), u0, multipliers on a1..a8."""
LOWER = np.array([20.0, 40.0, 4.8] + [0.6] * 8)
UPPER = np.array([150.0, 200.0, 6.5] + [1.6] * 8)
"""Search box of docs/model.md (physical units)."""

CLAIMS: tuple[str, ...] = ("flat_walk", "flat_gait", "flat_steady", "push_280", "push_840_falls",
                           "uphill_10", "downhill_15", "sinusoid", "hill", "irregular")
MAX_PENALTY = {name: 2.0 for name in CLAIMS} | {"push_280": 3.0}


@dataclass(frozen=True)
class Suite:
    """Settings of the claim suite (times in s, forces in N, speeds in m/s)."""

    terrain_duration: float = 20.0  # flat and terrain runs
    gait_window: float = 10.0  # gait figures over the last this many s of the flat run
    period_band: tuple[float, float] = (0.9, 1.3)  # s
    speed_band: tuple[float, float] = (1.0, 1.8)  # m/s
    double_support_band: tuple[float, float] = (0.05, 0.25)  # fraction of time
    steady_n: int = 5
    steady_tol: float = 0.01
    push_time: float = 8.0  # pushes start from the first right touchdown after this
    push_force: float = 280.0
    push_duration: float = 0.2
    post_push: float = 8.0  # must still walk this long after the push ends
    n_phases: int = 10
    big_push_force: float = 840.0
    big_post_push: float = 4.0  # run this long after the big push ends
    n_big_phases: int = 4
    walk_window: float = 5.0  # ``walked``'s window
    min_speed: float = MIN_WALKING_SPEED
    irregular_seed: int = 1
    uphill: float = 0.10
    downhill: float = -0.15
    dt: float = 1e-4
    record_interval: float = 0.05

    def terrains(self) -> dict[str, Terrain]:
        """The stage-1 terrains by claim name (``flat_walk`` is the flat run)."""
        return {"flat_walk": Flat(), "uphill_10": Slope(self.uphill), "downhill_15": Slope(self.downhill),
                "sinusoid": Sinusoid(8.0, 0.16), "hill": Hill(0.09, -0.09),
                "irregular": Irregular(seed=self.irregular_seed)}

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


SMOKE = Suite(terrain_duration=6.0, gait_window=3.0, steady_n=2, push_time=3.0, post_push=2.0,
              n_phases=3, big_post_push=1.5, n_big_phases=2, walk_window=2.0)
"""Tiny suite for tests (claims are not meaningful at these durations)."""


def to_physical(z: Sequence[float]) -> np.ndarray:
    """Normalized coordinates in [0, 1]^11 -> physical values (clipped to the box)."""
    z = np.clip(np.asarray(z, dtype=np.float64), 0.0, 1.0)
    return LOWER + z * (UPPER - LOWER)


def to_normalized(x: Sequence[float]) -> np.ndarray:
    """Physical values -> normalized coordinates in [0, 1]^11."""
    return (np.asarray(x, dtype=np.float64) - LOWER) / (UPPER - LOWER)


def params_from_vector(x: Sequence[float], base: BipedParams = CORRECTED_1991) -> BipedParams:
    """``BipedParams`` from physical values (p_af, p_ae, u0, 8 multipliers on ``base``'s a1..a8)."""
    x = [float(v) for v in x]
    if len(x) != len(PARAM_NAMES):
        raise ValueError(f"expected {len(PARAM_NAMES)} values {PARAM_NAMES}, got {len(x)}")
    torque = replace(base.torque, ankle_flexor=x[0], ankle_extensor=x[1])
    return base.with_(u0=x[2], torque=torque, feedback=base.feedback.scaled(x[3:]))


def vector_dict(x: Sequence[float]) -> dict[str, float]:
    """Physical values by name."""
    return {name: float(v) for name, v in zip(PARAM_NAMES, x, strict=True)}


# --- penalties --------------------------------------------------------------------------------
def walk_shortfall(tr: Trajectory, suite: Suite, since: float = 0.0, duration: float | None = None) -> float:
    """0 if ``tr`` walked, else in [0.5, 1]: a fall by how early it came between ``since``
    and ``duration`` (s, default the recorded end), an upright biped by its speed deficit
    over the walking window."""
    if walked(tr, min_speed=suite.min_speed, last=suite.walk_window):
        return 0.0
    span = max((tr.duration if duration is None else duration) - since, 1e-9)
    if tr.fell or tr.diverged:
        t_end = tr.fall_time if tr.fell else tr.diverge_time
        survived = min(max(((t_end or 0.0) - since) / span, 0.0), 1.0)
        return 0.5 + 0.5 * (1.0 - survived)
    end = tr.duration
    speed = tr.metrics(max(end - suite.walk_window, 0.0), end).speed
    return 0.5 + 0.5 * min(max(1.0 - speed / suite.min_speed, 0.0), 1.0)


def _band_excess(value: float | None, band: tuple[float, float]) -> float:
    """How far ``value`` lies outside ``band``, in band widths (0 inside, 1 if ``None``)."""
    if value is None or not math.isfinite(value):
        return 1.0
    lo, hi = band
    return max(lo - value, value - hi, 0.0) / (hi - lo)


def _claim(passed: bool, soft: float, **detail: Any) -> dict[str, Any]:
    return {"passed": bool(passed), "penalty": 0.0 if passed else 1.0 + float(soft), **detail}


def _not_run(name: str) -> dict[str, Any]:
    return {"passed": False, "penalty": MAX_PENALTY[name], "not_run": True}


def gait_figures(tr: Trajectory, suite: Suite) -> dict[str, float | int | None]:
    """Gait figures of a run over its last ``gait_window`` s (s, m, m/s, fraction)."""
    end = tr.duration
    m = tr.metrics(max(end - suite.gait_window, 0.0), end)
    return {"period": m.period, "stride_length": m.stride_length, "speed": m.speed,
            "double_support": m.double_support, "n_strides": m.n_strides,
            "period_spread_last5": stride_spread(tr, suite.steady_n)}


def push_starts(flat: Trajectory, suite: Suite, n: int) -> tuple[np.ndarray, float]:
    """Push start times (s) at old phases k / n (k = 0..n-1) and the steady period T (s):
    from the first right touchdown of the flat run at or after ``push_time``."""
    td = flat.right_touchdown_times
    periods = np.diff(td[td <= suite.push_time])[-suite.steady_n:]
    after = td[td >= suite.push_time]
    if len(periods) == 0 or len(after) == 0:
        raise ValueError("the flat run has no complete stride around push_time")
    T = float(periods.mean())
    return float(after[0]) + T * np.arange(n) / n, T


# --- evaluation ---------------------------------------------------------------------------------
@dataclass
class Evaluation:
    """Result for one candidate: score (lower is better), per-claim results, gait figures."""

    x: np.ndarray  # physical values, PARAM_NAMES order
    score: float
    claims: dict[str, dict[str, Any]]
    gait: dict[str, float | int | None]

    @property
    def passed_all(self) -> bool:
        return all(c["passed"] for c in self.claims.values())

    @property
    def n_passed(self) -> int:
        return sum(c["passed"] for c in self.claims.values())

    def to_dict(self) -> dict[str, Any]:
        return {"score": self.score, "passed_all": self.passed_all, "n_passed": self.n_passed,
                "vector": vector_dict(self.x), "params": params_from_vector(self.x).to_dict(),
                "claims": self.claims, "gait": self.gait}


def _flat_claims(flat: Trajectory, suite: Suite) -> tuple[dict[str, dict[str, Any]], dict[str, Any]]:
    gait = gait_figures(flat, suite)
    claims: dict[str, dict[str, Any]] = {}
    short = walk_shortfall(flat, suite, duration=suite.terrain_duration)
    claims["flat_walk"] = _claim(short == 0.0, short, fell=flat.fell, fall_time=flat.fall_time,
                                 speed_last=flat.metrics(max(flat.duration - suite.walk_window, 0.0),
                                                         flat.duration).speed)
    if short > 0.0:
        claims["flat_gait"] = _not_run("flat_gait") | {"gait": gait}
        claims["flat_steady"] = _not_run("flat_steady")
        return claims, gait
    excess = {"period": _band_excess(gait["period"], suite.period_band),
              "speed": _band_excess(gait["speed"], suite.speed_band),
              "double_support": _band_excess(gait["double_support"], suite.double_support_band)}
    total = sum(excess.values())
    claims["flat_gait"] = _claim(total == 0.0, min(total, 1.0), excess_in_band_widths=excess,
                                 bands={"period": suite.period_band, "speed": suite.speed_band,
                                        "double_support": suite.double_support_band})
    spread = gait["period_spread_last5"]
    ok = spread is not None and spread < suite.steady_tol
    claims["flat_steady"] = _claim(ok, 1.0 if spread is None else min(spread / (10 * suite.steady_tol), 1.0),
                                   spread=spread, tol=suite.steady_tol)
    return claims, gait


def evaluate(xs: Sequence[Sequence[float]],
             suite: Suite = Suite()) -> tuple[list[Evaluation], dict[str, float]]:
    """Evaluate candidates (physical values, ``PARAM_NAMES`` order) in three batched calls.

    Stage 1 walks every candidate on every terrain; stage 2 pushes the flat walkers
    ``push_force`` N at ``n_phases`` phases, stage 3 ``big_push_force`` N at
    ``n_big_phases`` (claims ``push_280``, ``push_840_falls``).

    Returns the evaluations and run statistics (``sim_s``: simulated biped-seconds,
    ``n_bipeds``)."""
    xs = [np.asarray(x, dtype=np.float64) for x in xs]
    params = [params_from_vector(x) for x in xs]
    run = _BatchRunner(suite)
    claims, gaits, flats = _terrain_stage(params, suite, run)
    starts = _push_start_times(claims, flats, suite)
    pushed = list(starts)
    if pushed:
        small = {i: starts[i][0] for i in pushed}
        big = {i: starts[i][1] for i in pushed}
        trs2, duration2 = _push_stage(run, params, small, suite.push_force, suite.post_push)
        trs3, _ = _push_stage(run, params, big, suite.big_push_force, suite.big_post_push)
        for i in pushed:
            claims[i]["push_280"] = _push_280_claim(trs2[i], small[i], starts[i][2], suite, duration2)
            claims[i]["push_840_falls"] = _push_840_claim(trs3[i], big[i])
    evals = []
    for i in range(len(xs)):
        for name in ("push_280", "push_840_falls"):
            claims[i].setdefault(name, _not_run(name))
        ordered = {name: claims[i][name] for name in CLAIMS}
        evals.append(Evaluation(xs[i], float(sum(c["penalty"] for c in ordered.values())), ordered, gaits[i]))
    return evals, run.stats


class _BatchRunner:
    """``simulate_batch`` with the suite's dt and recording, counting what it simulates."""

    def __init__(self, suite: Suite) -> None:
        self.suite = suite
        self.stats: dict[str, float] = {"sim_s": 0.0, "n_bipeds": 0}

    def __call__(self, plist: list[BipedParams], tlist: list[Terrain], duration: float,
                 pushes: list[list[Push]] | None = None) -> list[Trajectory]:
        self.stats["sim_s"] += len(plist) * duration
        self.stats["n_bipeds"] += len(plist)
        return simulate_batch(plist, tlist, duration=duration, dt=self.suite.dt, pushes=pushes,
                              record_interval=self.suite.record_interval, stop_when_all_done=True)


def _terrain_stage(params: list[BipedParams], suite: Suite, run: _BatchRunner
                   ) -> tuple[list[dict[str, dict[str, Any]]], list[dict[str, Any]], list[Trajectory]]:
    """Stage 1: every candidate on every terrain of the suite. Per candidate: its claims
    so far (flat gait and terrains), its gait figures and its flat run."""
    terrains = suite.terrains()
    names = list(terrains)
    stage1 = run([p for p in params for _ in names], [terrains[k] for _ in params for k in names],
                 suite.terrain_duration)
    claims: list[dict[str, dict[str, Any]]] = []
    gaits: list[dict[str, Any]] = []
    flats: list[Trajectory] = []
    for i in range(len(params)):
        trs = dict(zip(names, stage1[i * len(names):(i + 1) * len(names)], strict=True))
        c, g = _flat_claims(trs["flat_walk"], suite)
        for k in names[1:]:
            short = walk_shortfall(trs[k], suite, duration=suite.terrain_duration)
            end = trs[k].duration
            c[k] = _claim(short == 0.0, short, fell=trs[k].fell, fall_time=trs[k].fall_time,
                          speed_last=trs[k].metrics(max(end - suite.walk_window, 0.0), end).speed)
        claims.append(c)
        gaits.append(g)
        flats.append(trs["flat_walk"])
    return claims, gaits, flats


def _push_start_times(claims: list[dict[str, dict[str, Any]]], flats: list[Trajectory], suite: Suite
                      ) -> dict[int, tuple[np.ndarray, np.ndarray, float]]:
    """Push start times (s) of the small and the big pushes, and the period (s), of every
    candidate that walked on flat ground; one without a steady stride to time them
    from gets both push claims marked not run."""
    starts: dict[int, tuple[np.ndarray, np.ndarray, float]] = {}
    for i in (i for i in range(len(flats)) if claims[i]["flat_walk"]["passed"]):
        try:
            small, T = push_starts(flats[i], suite, suite.n_phases)
            big, _ = push_starts(flats[i], suite, suite.n_big_phases)
            starts[i] = (small, big, T)
        except ValueError:
            claims[i]["push_280"] = _not_run("push_280")
            claims[i]["push_840_falls"] = _not_run("push_840_falls")
    return starts


def _push_stage(run: _BatchRunner, params: list[BipedParams], starts: dict[int, np.ndarray], force: float,
                post: float) -> tuple[dict[int, list[Trajectory]], float]:
    """One batch on flat ground: candidate ``i`` pushed ``force`` N (for the suite's push
    duration) from each of ``starts[i]`` (s), in one run each, until ``post`` s after the
    latest push ends. Returns each candidate's runs (in ``starts[i]`` order) and the
    duration (s)."""
    suite = run.suite
    plist = [params[i] for i in starts for _ in starts[i]]
    pushes = [[Push(force, suite.push_duration, float(s))] for i in starts for s in starts[i]]
    duration = max(float(times[-1]) for times in starts.values()) + suite.push_duration + post
    trs = run(plist, [Flat() for _ in plist], duration, pushes)
    out: dict[int, list[Trajectory]] = {}
    k = 0
    for i, times in starts.items():
        out[i] = trs[k:k + len(times)]
        k += len(times)
    return out, duration


def _push_280_claim(trs: list[Trajectory], starts: np.ndarray, period: float, suite: Suite,
                    duration: float) -> dict[str, Any]:
    """Claim ``push_280``: the biped walks on after the push at every phase (penalty from
    the mean walking shortfall)."""
    shorts = [walk_shortfall(tr, suite, since=float(s), duration=duration) for tr, s in zip(trs, starts,
                                                                                             strict=True)]
    fall_after = [None if tr.fall_time is None else tr.fall_time - float(s) for tr, s in zip(trs, starts,
                                                                                              strict=True)]
    mean_short = float(np.mean(shorts))
    return {"passed": mean_short == 0.0, "penalty": 0.0 if mean_short == 0.0 else 1.0 + 2.0 * mean_short,
            "phases": [round(k / len(starts), 4) for k in range(len(starts))],
            "walked": [sh == 0.0 for sh in shorts], "n_walked": sum(sh == 0.0 for sh in shorts),
            "fall_after_push_s": fall_after, "period": period}


def _push_840_claim(trs: list[Trajectory], starts: np.ndarray) -> dict[str, Any]:
    """Claim ``push_840_falls``: the big push makes the biped fall at some phase (penalty:
    how far above its fall height the hip stayed, in units of 0.4 m)."""
    fell, margins = [], []
    for tr, s in zip(trs, starts, strict=True):
        fell.append(bool(tr.fell or tr.diverged))
        after = tr.time >= s
        hip_min = float(tr.hip_y[after].min()) if after.any() else float("inf")
        margins.append((hip_min - tr.params.fall_height) / 0.4)
    any_fell = any(fell)
    return _claim(any_fell, min(max(min(margins), 0.0), 1.0),
                  phases=[round(k / len(starts), 4) for k in range(len(starts))], fell=fell,
                  min_hip_height_margin=None if any_fell else min(margins) * 0.4)


def robustness(x: Sequence[float], suite: Suite = Suite(), *, n_fine: int = 40, n_big: int = 10,
               irregular_seeds: Sequence[int] = tuple(range(10)),
               grades: Sequence[float] = (0.05, 0.10, 0.11, 0.12, 0.14, -0.10, -0.15, -0.17, -0.20),
               small_force: float = 200.0) -> dict[str, Any]:
    """Checks beyond the suite for one candidate (physical values), in two batched calls:
    the 280 N push at ``n_fine`` phases, the 840 N push at ``n_big`` phases, a
    ``small_force`` push at ``n_fine`` phases, other irregular seeds, a range of grades
    (walked for ``terrain_duration`` s; speed over the last ``walk_window`` s in m/s)."""
    params = params_from_vector(x)
    flat = simulate_batch([params], [Flat()], duration=suite.terrain_duration, dt=suite.dt,
                          record_interval=suite.record_interval)[0]
    fine, T = push_starts(flat, suite, n_fine)
    big, _ = push_starts(flat, suite, n_big)
    pushes = ([[Push(suite.push_force, suite.push_duration, float(s))] for s in fine]
              + [[Push(suite.big_push_force, suite.push_duration, float(s))] for s in big]
              + [[Push(small_force, suite.push_duration, float(s))] for s in fine])
    duration = float(max(fine[-1], big[-1])) + suite.push_duration + suite.post_push
    pushed = simulate_batch([params] * len(pushes), [Flat()] * len(pushes), duration=duration, dt=suite.dt,
                            pushes=pushes, record_interval=suite.record_interval)
    terrains = [Irregular(seed=int(s)) for s in irregular_seeds] + [Slope(float(g)) for g in grades]
    ground = simulate_batch([params] * len(terrains), terrains, duration=suite.terrain_duration,
                            dt=suite.dt, record_interval=suite.record_interval)

    def ok(tr: Trajectory) -> bool:
        return walked(tr, min_speed=suite.min_speed, last=suite.walk_window)

    def speed(tr: Trajectory) -> float:
        return tr.metrics(max(tr.duration - suite.walk_window, 0.0), tr.duration).speed

    a, b = pushed[:n_fine], pushed[n_fine:n_fine + n_big]
    c = pushed[n_fine + n_big:]
    phases = [round(k / n_fine, 4) for k in range(n_fine)]
    irr = ground[:len(irregular_seeds)]
    slopes = ground[len(irregular_seeds):]
    return {
        "period": T,
        f"push_{suite.push_force:g}N_walked": f"{sum(map(ok, a))}/{n_fine}",
        f"push_{suite.push_force:g}N_failed_phases": [p for p, tr in zip(phases, a, strict=True)
                                                      if not ok(tr)],
        f"push_{suite.big_push_force:g}N_fell": f"{sum(tr.fell for tr in b)}/{n_big}",
        f"push_{small_force:g}N_walked": f"{sum(map(ok, c))}/{n_fine}",
        "irregular_walked": {int(s): ok(tr) for s, tr in zip(irregular_seeds, irr, strict=True)},
        "grades": {f"{g:+.2f}": {"walked": ok(tr), "speed_last": speed(tr), "fall_time": tr.fall_time}
                   for g, tr in zip(grades, slopes, strict=True)},
    }


def _evaluate_chunk(xs: Sequence[np.ndarray], suite: Suite) -> list[tuple[Evaluation, dict[str, float]]]:
    """``evaluate`` of one chunk of a population, each evaluation with a share of the
    chunk's statistics (all of it on the first, so the shares add up)."""
    evals, stats = evaluate(xs, suite)
    none = dict.fromkeys(stats, 0.0)
    return [(ev, stats if i == 0 else none) for i, ev in enumerate(evals)]


def evaluate_population(xs: Sequence[Sequence[float]], suite: Suite = Suite(),
                        tasks: TaskRunner = LOCAL) -> tuple[list[Evaluation], dict[str, float]]:
    """``evaluate`` for a population, its members spread over ``tasks`` (Ray tasks, each
    chunk evaluated in its own three batched calls; here: one ``evaluate``). A candidate's
    runs do not depend on the batch they share, so the evaluations are the same bits."""
    xs = [np.asarray(x, dtype=np.float64) for x in xs]
    if not tasks.distributed:
        return evaluate(xs, suite)
    parts = tasks.map(partial(_evaluate_chunk, suite=suite), xs)
    stats: dict[str, float] = {}
    for _, share in parts:
        for key, value in share.items():
            stats[key] = stats.get(key, 0) + value
    return [ev for ev, _ in parts], stats
