"""Phase transition curves (PTC) for forward pushes on the head (seed paper Fig. 4).

Method (the seed's Fig. 4A): the biped walks from the initial condition to its steady
state; the step-cycle phase is ``phi = (t - t_td) / T mod 1`` with ``t_td`` a right
touchdown and ``T`` the steady stride period. A push starts at the *old phase* ``phi``
(time ``t_td + phi T``). After the transient, the right touchdowns of the perturbed run
keep a constant offset from those of an unperturbed reference run; that offset in units
of ``T`` is the converged phase advance

    sigma = wrap((t_ref - t_pert) / T),   wrap to (-0.5, 0.5]

(``t_ref`` the reference touchdown nearest to the perturbed one ``t_pert``; positive
sigma = the perturbed touchdowns come earlier = phase advanced), and the *new phase* is
``phi' = phi + sigma``. Every phase runs as one biped of a single batched kernel call,
with the reference run in the same batch.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..model import NOMINAL, BipedParams, Flat, Push, Trajectory, simulate, simulate_batch
from .gait import walked
from .phase import wrap_phase
from .tasks import LOCAL, TaskRunner

DEFAULT_PHASES: tuple[float, ...] = tuple(float(x) for x in np.linspace(0.0, 1.0, 20, endpoint=False))
"""20 old phases 0, 0.05, ..., 0.95 (cycles)."""
CONVERGED_TOL = 0.02
"""Largest spread (in cycles) of the last phase advances for a phase to count as converged."""


def circular_mean(x: np.ndarray) -> float:
    """Mean of phases (cycles) on the circle, wrapped to (-0.5, 0.5]; nan if empty."""
    x = np.asarray(x, dtype=np.float64)
    if x.size == 0:
        return float("nan")
    angle = np.angle(np.mean(np.exp(2j * np.pi * x)))
    # (-0.5, 0.5]: the PTC's convention since its first figures; kept bit for bit.
    return float(wrap_phase(angle / (2.0 * np.pi), include_upper=True))


@dataclass(frozen=True)
class SteadyReference:
    """An unperturbed steady walk used as the phase reference.

    ``t0``: a right touchdown (s) after the settle time, phase 0 of the perturbations;
    ``period``: the steady stride period T (s), the mean of the strides around ``t0``;
    ``double_support``: old-phase intervals ``(start, end)`` (cycles, from right
    touchdown) with both ankles on the ground, read from one cycle after ``t0``;
    ``trajectory``: the reference run.
    """

    t0: float
    period: float
    double_support: tuple[tuple[float, float], ...]
    trajectory: Trajectory


def double_support_phases(trajectory: Trajectory, t0: float,
                          period: float) -> tuple[tuple[float, float], ...]:
    """Phase intervals (cycles) of one cycle from ``t0`` (s) with both ankles in contact."""
    t = trajectory.time
    sel = (t >= t0) & (t < t0 + period)
    both = trajectory.contacts[sel, 0] & trajectory.contacts[sel, 1]
    phase = (t[sel] - t0) / period
    intervals: list[tuple[float, float]] = []
    start: float | None = None
    for ph, on in zip(phase, both, strict=True):
        if on and start is None:
            start = float(ph)
        elif not on and start is not None:
            intervals.append((start, float(ph)))
            start = None
    if start is not None:
        intervals.append((start, 1.0))
    return tuple(intervals)


def steady_reference(params: BipedParams = NOMINAL, settle: float = 8.0, *, dt: float = 1e-4,
                     n_period: int = 4) -> SteadyReference:
    """Walk ``settle`` s (plus about three cycles) on flat ground from the initial
    condition and return the first right touchdown after ``settle`` and the period
    (mean of the last ``n_period`` strides ending by then, s).

    Raises ``ValueError`` if the biped does not walk steadily by then."""
    traj = simulate(params, Flat(), duration=settle + 3.5, dt=dt, record_interval=0.005)
    td = traj.right_touchdown_times
    after = td[td >= settle]
    before = td[td <= (after[0] if len(after) else np.inf)]
    if traj.fell or traj.diverged or len(after) == 0 or len(before) < n_period + 1:
        raise ValueError(f"the biped does not walk steadily by t = {settle} s "
                         f"(fell={traj.fell}, {len(td)} right touchdowns)")
    t0 = float(after[0])
    period = float(np.diff(before[-(n_period + 1):]).mean())
    return SteadyReference(t0, period, double_support_phases(traj, t0, period), traj)


def phase_advances(reference_td: np.ndarray, perturbed_td: np.ndarray, period: float,
                   after: float) -> np.ndarray:
    """Phase advance (cycles, wrapped to (-0.5, 0.5]) of every perturbed right touchdown
    later than ``after`` (s) against the nearest reference touchdown (s)."""
    ref = np.asarray(reference_td, dtype=np.float64)
    pert = np.asarray(perturbed_td, dtype=np.float64)
    pert = pert[pert > after]
    if ref.size == 0 or pert.size == 0:
        return np.zeros(0)
    j = np.clip(np.searchsorted(ref, pert), 0, len(ref) - 1)
    before = np.clip(j - 1, 0, None)
    j = np.where(np.abs(ref[before] - pert) < np.abs(ref[j] - pert), before, j)
    return wrap_phase((ref[j] - pert) / period, include_upper=True)  # a half-cycle shift reads +0.5


@dataclass(frozen=True)
class PhaseResponse:
    """Shared result fields of a phase transition / response measurement.

    Arrays have one entry per old phase. ``old_phase`` (cycles, from right touchdown);
    ``shift``: converged phase advance sigma (cycles, (-0.5, 0.5], nan where it fell);
    ``new_phase = old_phase + shift`` (not wrapped, so it plots against the identity
    line); ``fell``: fell, diverged or stopped walking; ``converged``: the last
    advances agree within ``CONVERGED_TOL``; ``advances``: per phase the advance of
    every right touchdown after the perturbation (cycles), to show convergence;
    ``period``: steady period T (s); ``t0``: the reference touchdown (s) of phase 0;
    ``double_support``: old-phase intervals with both feet down.
    """

    old_phase: np.ndarray
    shift: np.ndarray
    fell: np.ndarray
    converged: np.ndarray
    period: float
    t0: float
    double_support: tuple[tuple[float, float], ...]
    advances: tuple[np.ndarray, ...] = field(repr=False)
    reference_touchdowns: np.ndarray = field(repr=False)
    perturbed_touchdowns: tuple[np.ndarray, ...] = field(repr=False)

    @property
    def new_phase(self) -> np.ndarray:
        return self.old_phase + self.shift


@dataclass(frozen=True)
class PTCResult(PhaseResponse):
    """Phase transition curve of a forward push: ``force`` (N) for ``duration`` (s) on
    the hip/head mass, started at each old phase (see ``PhaseResponse``)."""

    force: float = 0.0
    duration: float = 0.0


def converged_shift(advances: np.ndarray, n_average: int) -> tuple[float, bool]:
    """Circular mean of the last ``n_average`` advances (cycles) and whether they agree
    within ``CONVERGED_TOL``."""
    last = advances[-n_average:]
    if len(last) == 0:
        return float("nan"), False
    mean = circular_mean(last)
    spread = float(np.max(np.abs(wrap_phase(last - mean, include_upper=True))))
    return mean, bool(len(last) >= min(n_average, 2) and spread <= CONVERGED_TOL)


def check_phases(phases: Sequence[float] | np.ndarray) -> np.ndarray:
    phases = np.asarray(phases, dtype=np.float64).reshape(-1)
    if phases.size == 0 or not np.all(np.isfinite(phases)) or phases.min() < 0.0 or phases.max() >= 1.0:
        raise ValueError("phases must be a non-empty sequence of numbers in [0, 1)")
    return phases


def _pushed_runs(params: BipedParams, starts: Sequence[float], force: float, duration: float,
                 end: float, dt: float) -> list[Trajectory]:
    """The reference (unpushed) run and one run per push start, in one batch; the
    reference rides along in every batch so that a batch ends only when it would have
    ended with all pushes in it (it walks on)."""
    pushes: list[list[Push]] = [[]] + [[Push(float(force), float(duration), float(s))] for s in starts]
    return simulate_batch([params] * (len(starts) + 1), Flat(), duration=end, dt=dt, pushes=pushes,
                          record_interval=0.01)


def phase_transition_curve(params: BipedParams = NOMINAL, force: float = 280.0, duration: float = 0.2,
                           phases: Sequence[float] | np.ndarray = DEFAULT_PHASES,
                           settle: float = 8.0, after: float = 10.0, *, dt: float = 1e-4,
                           n_average: int = 3, tasks: TaskRunner = LOCAL) -> PTCResult:
    """Phase transition curve of a forward push on the head (seed paper Fig. 4B).

    Args:
        params: the biped.
        force: push force (N, + forward) on the hip/head mass.
        duration: push duration (s).
        phases: old phases (cycles in [0, 1), from right touchdown) at which pushes start.
        settle: walking time (s) from the initial condition before the pushes.
        after: time (s) after the push window (one cycle from phase 0) that the
            perturbed runs walk on to re-converge.
        dt: integration step (s).
        n_average: the converged advance is the mean of the last this many.
        tasks: where the pushed runs go: here in one batch (default), or spread over
            Ray tasks (``TaskRunner("local" | "auto" | address)``), with the same result.

    Returns a ``PTCResult``.
    """
    phases = check_phases(phases)
    ref = steady_reference(params, settle, dt=dt)
    T = ref.period
    starts = ref.t0 + phases * T
    end = ref.t0 + T + duration + after
    chunks = tasks.map(lambda part: [_pushed_runs(params, part, force, duration, end, dt)],
                       [float(s) for s in starts])
    runs = [chunks[0][0]] + [run for chunk in chunks for run in chunk[1:]]
    ref_td = runs[0].right_touchdown_times
    shifts, fell, conv, adv, pert = [], [], [], [], []
    for k, run in enumerate(runs[1:]):
        a = phase_advances(ref_td, run.right_touchdown_times, T, starts[k] + duration)
        down = not walked(run, last=min(5.0, 0.5 * after))
        s, ok = converged_shift(a, n_average)
        shifts.append(np.nan if down else s)
        fell.append(down)
        conv.append(ok and not down)
        adv.append(a)
        pert.append(run.right_touchdown_times)
    return PTCResult(old_phase=phases, shift=np.asarray(shifts), fell=np.asarray(fell),
                     converged=np.asarray(conv), period=T, t0=ref.t0, double_support=ref.double_support,
                     advances=tuple(adv), reference_touchdowns=ref_td, perturbed_touchdowns=tuple(pert),
                     force=float(force), duration=float(duration))
