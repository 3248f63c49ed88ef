"""Phase response to a neural pulse, and the two-biped phase-locking map (seed Fig. 7).

``pulse_phase_response`` measures, like the push PTC of ``ptc``, the converged phase
advance ``sigma(phi)`` (cycles) after a rectangular pulse of ``amplitude`` added to the
input of a hip flexor neuron for ``duration`` s, started at old phase ``phi``.

``pair_stability`` turns one PRC into the phase-difference map of two identical bipeds
that each send the pulse to the other at their own right touchdown (seed Fig. 7B, after
Yamanishi, Kawato & Suzuki 1980). With ``d = phi_1 - phi_2 (mod 1)``, biped 1 ahead by
``d`` cycles: when biped 1 touches down (``phi_1 = 0``) biped 2 is at old phase
``1 - d`` and is advanced by ``P(1 - d)``; when biped 2 touches down, biped 1 is at old
phase ``d`` and is advanced by ``P(d)``. Per cycle (weak pulses, one of each)

    d_{n+1} = F(d_n) = d_n + G(d_n),    G(d) = P(d) - P(1 - d).

(Written for the lag ``e = 1 - d`` of biped 1 behind biped 2 the same map reads
``e_{n+1} = e_n + P(e_n) - P(1 - e_n)``: ``F`` is symmetric under d -> 1 - d. The form
``d + P(1 - d) - P(d)`` holds when ``P`` is a phase *delay*.) Equilibria are the zeros of
``G`` (``d = 0`` and ``d = 1/2`` always are, by symmetry); one is stable when
``|F'(d*)| = |1 + P'(d*) + P'(1 - d*)| < 1``. Graphically (Fig. 7B) the equilibria are
the crossings of the curves ``P(d)`` and ``P(1 - d)``.

The "same-side" scheme of the spec (a pulse into the right hip flexor at each right
touchdown and into the left hip flexor at each left touchdown) is ``neuron="both"``:
one pulse into neuron 0 at ``phi`` and one into neuron 2 at ``phi + 1/2``, whose summed
response is the PRC that enters ``G``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..model import NOMINAL, BipedBatch, BipedParams, Flat, Recording
from ..model.fields import NEURONS as N_NEURONS
from ..model.group import HIP_FLEXOR_NEURONS, CouplingGraph
from .gait import MIN_WALKING_SPEED
from .ptc import (
    DEFAULT_PHASES,
    PhaseResponse,
    check_phases,
    converged_shift,
    phase_advances,
    steady_reference,
)
from .tasks import LOCAL, TaskRunner

RIGHT_HIP_FLEXOR = HIP_FLEXOR_NEURONS[0]
"""Neuron index (0-based) of the right hip flexor (neuron 1 of docs/model.md)."""
LEFT_HIP_FLEXOR = HIP_FLEXOR_NEURONS[1]
"""Neuron index (0-based) of the left hip flexor (neuron 3)."""


@dataclass(frozen=True)
class Pulse:
    """Extra input ``amplitude`` (dimensionless, added to u_i's right-hand side) to
    neuron ``neuron`` (0-based) from ``start`` (s) for ``duration`` (s)."""

    neuron: int
    amplitude: float
    start: float
    duration: float

    def __post_init__(self) -> None:
        if not (isinstance(self.neuron, (int, np.integer)) and 0 <= self.neuron < N_NEURONS):
            raise ValueError(f"Pulse.neuron must be an integer in [0, {N_NEURONS}), got {self.neuron!r}")
        for name in ("amplitude", "start", "duration"):
            if not np.isfinite(getattr(self, name)):
                raise ValueError(f"Pulse.{name} must be finite")
        if self.duration <= 0.0 or self.start < 0.0:
            raise ValueError("Pulse.duration must be > 0 s and Pulse.start >= 0 s")


@dataclass(frozen=True)
class PulsedRuns:
    """Result of ``run_pulsed``: per biped the right touchdown times (s), whether it
    fell, and the hip x (m) at ``times`` (s, every ``sample_interval``)."""

    right_touchdowns: tuple[np.ndarray, ...]
    fell: np.ndarray
    times: np.ndarray
    hip_x: np.ndarray  # (len(times), N)


def run_pulsed(params: BipedParams | Sequence[BipedParams], pulses: Sequence[Sequence[Pulse]],
               duration: float, *, dt: float = 1e-4, sample_interval: float = 0.01,
               edge_pulses: Sequence[Sequence[Pulse]] | None = None) -> PulsedRuns:
    """Run one biped per entry of ``pulses`` (flat ground, from the initial condition)
    for ``duration`` s in one batch, switching each biped's pulses on and off exactly
    at their steps (the kernel is stepped from one pulse edge to the next).

    Args:
        params: one ``BipedParams`` for all, or one per biped.
        pulses: per biped, the pulses it receives.
        duration: simulated time (s).
        dt: integration step (s).
        sample_interval: spacing (s) of the recorded hip x; touchdowns are exact anyway.
        edge_pulses: the pulses whose edges cut the run into spans (default ``pulses``);
            a part of a larger run passes the whole run's pulses, so that its samples
            fall at the same times as in the whole run.
    """
    n = len(pulses)
    plist = [params] * n if isinstance(params, BipedParams) else list(params)
    if len(plist) != n or n == 0:
        raise ValueError("params must be one BipedParams or one per biped, and pulses non-empty")
    batch = BipedBatch(plist, Flat(), dt=dt)
    spr = max(1, int(round(sample_interval / dt)))
    total = int(round(duration / dt))
    # Pulse edges as step indices; the kernel runs whole record blocks between edges.
    windows = [(i, p.neuron, p.amplitude, int(round(p.start / dt)), int(round((p.start + p.duration) / dt)))
               for i, ps in enumerate(pulses) for p in ps]
    cuts = windows if edge_pulses is None else [
        (0, 0, 0.0, int(round(p.start / dt)), int(round((p.start + p.duration) / dt)))
        for ps in edge_pulses for p in ps]
    edges = sorted({0, total, *[e for w in cuts for e in w[3:] if e < total]})
    aux_chunks: list[np.ndarray] = []
    hip_chunks: list[np.ndarray] = []
    time_chunks: list[np.ndarray] = []
    step = 0
    for edge_from, edge_to in zip(edges[:-1], edges[1:], strict=True):
        extra = np.zeros((n, N_NEURONS))
        for i, neuron, amp, on, off in windows:
            if on <= edge_from < off:
                extra[i, neuron] += amp
        batch.set_drive(extra=extra)
        span = edge_to - edge_from
        n_rec, rest = divmod(span, spr)
        if n_rec:
            rec = Recording(*batch.record_chunked(spr, n_rec, stop_when_done=False))
            aux_chunks.append(np.stack([rec.aux_field("td_count_right"), rec.aux_field("td_time_right"),
                                        rec.aux_field("fell")], axis=1))
            hip_chunks.append(rec.hip_x)
            time_chunks.append((step + spr * np.arange(n_rec + 1)) * dt)
        batch.step_chunked(rest)
        step += span
    final = np.stack([batch.touchdown_counts[:, 0], batch.touchdown_times[:, 0],
                      batch.fell.astype(np.float64)])[None]
    aux = np.concatenate([*aux_chunks, final], axis=0)
    hip = np.concatenate([*hip_chunks, batch.hip_x[None, :]], axis=0)
    times = np.concatenate([*time_chunks, [step * dt]])
    tds = []
    for i in range(n):
        rises = np.nonzero(np.diff(aux[:, 0, i]) > 0)[0] + 1
        tds.append(aux[rises, 1, i].copy())
    return PulsedRuns(tuple(tds), aux[-1, 2, :] > 0.5, times, hip)


def _join_pulsed(parts: Sequence[PulsedRuns]) -> PulsedRuns:
    """One ``PulsedRuns`` from parts that each start with the same reference biped."""
    first = parts[0]
    if any(not np.array_equal(p.times, first.times) for p in parts):
        raise RuntimeError("the parts of a pulsed run were sampled at different times")
    return PulsedRuns(
        (first.right_touchdowns[0], *[td for p in parts for td in p.right_touchdowns[1:]]),
        np.concatenate([first.fell[:1], *[p.fell[1:] for p in parts]]),
        first.times,
        np.concatenate([first.hip_x[:, :1], *[p.hip_x[:, 1:] for p in parts]], axis=1))


@dataclass(frozen=True)
class PRCResult(PhaseResponse):
    """Phase response curve of a neural pulse (see ``PhaseResponse`` for the fields):
    ``neuron`` (0-based index, or ``"both"``), ``amplitude``, ``duration`` (s)."""

    neuron: int | str = RIGHT_HIP_FLEXOR
    amplitude: float = 0.0
    duration: float = 0.0


def _pulses_for(neuron: int | str, amplitude: float, start: float, duration: float,
                period: float) -> list[Pulse]:
    if neuron == "both":
        return [Pulse(RIGHT_HIP_FLEXOR, amplitude, start, duration),
                Pulse(LEFT_HIP_FLEXOR, amplitude, start + 0.5 * period, duration)]
    if isinstance(neuron, (int, np.integer)):
        return [Pulse(int(neuron), amplitude, start, duration)]
    raise ValueError(f"neuron must be a neuron index (0 = right hip flexor) or 'both', got {neuron!r}")


def pulse_phase_response(params: BipedParams = NOMINAL, neuron: int | str = RIGHT_HIP_FLEXOR,
                         amplitude: float = -1.5, duration: float = 0.05,
                         phases: Sequence[float] | np.ndarray = DEFAULT_PHASES,
                         settle: float = 8.0, after: float = 10.0, *, dt: float = 1e-4,
                         n_average: int = 3, tasks: TaskRunner = LOCAL) -> PRCResult:
    """Phase response curve of a rectangular pulse into a hip flexor (seed Fig. 7A).

    Args:
        params: the biped.
        neuron: 0-based neuron index (0 right hip flexor, 2 left hip flexor), or
            ``"both"``: right hip flexor at ``phi`` plus left hip flexor at ``phi + 1/2``
            (the response to one cycle of same-side pulses at both touchdowns).
        amplitude: pulse height added to the neuron's input (dimensionless; < 0 inhibits).
        duration: pulse length (s).
        phases: old phases (cycles in [0, 1) from right touchdown) of the pulse start.
        settle: walking time (s) before the pulses.
        after: walking time (s) after the last pulse for re-convergence.
        dt: integration step (s).
        n_average: the converged advance is the mean of the last this many.
        tasks: here in one batch (default), or the pulsed runs spread over Ray tasks
            (``TaskRunner``), each with the unpulsed reference and the whole run's pulse
            edges, so that every number is the same.

    Returns a ``PRCResult`` (``shift`` = phase advance, cycles).
    """
    phases = check_phases(phases)
    ref = steady_reference(params, settle, dt=dt)
    T = ref.period
    starts = ref.t0 + phases * T
    end = ref.t0 + 1.5 * T + duration + after
    pulses = [[]] + [_pulses_for(neuron, float(amplitude), float(s), float(duration), T) for s in starts]
    parts = tasks.map(lambda part: [run_pulsed(params, [[]] + list(part), end, dt=dt, edge_pulses=pulses)],
                      pulses[1:])
    runs = _join_pulsed(parts)
    ref_td = runs.right_touchdowns[0]
    last = runs.times >= runs.times[-1] - min(5.0, 0.5 * after)
    shifts, fell, conv, adv = [], [], [], []
    for k in range(len(phases)):
        td = runs.right_touchdowns[k + 1]
        last_end = max(p.start + p.duration for p in pulses[k + 1])
        a = phase_advances(ref_td, td, T, last_end)
        hip = runs.hip_x[last, k + 1]
        speed = (hip[-1] - hip[0]) / max(runs.times[last][-1] - runs.times[last][0], 1e-9)
        down = bool(runs.fell[k + 1]) or speed < MIN_WALKING_SPEED \
            or np.count_nonzero(td > runs.times[last][0]) < 2
        s, ok = converged_shift(a, n_average)
        shifts.append(np.nan if down else s)
        fell.append(down)
        conv.append(ok and not down)
        adv.append(a)
    return PRCResult(old_phase=phases, shift=np.asarray(shifts), fell=np.asarray(fell),
                     converged=np.asarray(conv), period=T, t0=ref.t0, double_support=ref.double_support,
                     advances=tuple(adv), reference_touchdowns=ref_td,
                     perturbed_touchdowns=runs.right_touchdowns[1:], neuron=neuron,
                     amplitude=float(amplitude), duration=float(duration))


# --------------------------------------------------------------------------- pair map

PhaseFunction = Callable[[np.ndarray | float], np.ndarray]
"""A function of phase (cycles), vectorised over numpy arrays."""


def periodic_interpolator(phases: np.ndarray, values: np.ndarray) -> tuple[PhaseFunction, PhaseFunction]:
    """Periodic piecewise-cubic (Catmull-Rom) interpolant of samples on [0, 1).

    Returns ``(f, df)``: callables of phase (cycles) giving the value and its slope
    (per cycle). nan samples are dropped (at least 3 finite samples needed)."""
    phases = np.asarray(phases, dtype=np.float64)
    values = np.asarray(values, dtype=np.float64)
    ok = np.isfinite(values)
    if ok.sum() < 3:
        raise ValueError("need at least 3 finite PRC samples")
    order = np.argsort(np.mod(phases[ok], 1.0))
    x = np.mod(phases[ok], 1.0)[order]
    y = values[ok][order]
    # Periodic extension by two samples on each side.
    xe = np.concatenate([x[-2:] - 1.0, x, x[:2] + 1.0])
    ye = np.concatenate([y[-2:], y, y[:2]])
    # Slopes at the knots: centred finite differences on the non-uniform grid.
    m = (ye[2:] - ye[:-2]) / (xe[2:] - xe[:-2])
    xk, yk = xe[1:-1], ye[1:-1]

    def _locate(p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        p = np.mod(np.asarray(p, dtype=np.float64), 1.0)
        j = np.clip(np.searchsorted(xk, p, side="right") - 1, 0, len(xk) - 2)
        h = xk[j + 1] - xk[j]
        return j, (p - xk[j]) / h, h

    def f(p: np.ndarray | float) -> np.ndarray:
        j, s, h = _locate(p)
        h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
        h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
        return h00 * yk[j] + h10 * h * m[j] + h01 * yk[j + 1] + h11 * h * m[j + 1]

    def df(p: np.ndarray | float) -> np.ndarray:
        j, s, h = _locate(p)
        d00, d10 = 6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1
        d01, d11 = -6 * s**2 + 6 * s, 3 * s**2 - 2 * s
        return (d00 * yk[j] + d01 * yk[j + 1]) / h + d10 * m[j] + d11 * m[j + 1]

    return f, df


@dataclass(frozen=True)
class Equilibrium:
    """A fixed point of the phase-difference map: ``phase_difference`` d* (cycles,
    [0, 1)); ``slope`` F'(d*) = 1 + G'(d*), G' taken as the secant of G across the
    bracket where G changes sign by more than the noise floor; ``stable`` if
    |F'| < 1; ``neutral`` if |F'| is within ``neutral_tol`` of 1 (the PRC is flat
    there: the phase difference drifts slowly, if at all)."""

    phase_difference: float
    slope: float
    stable: bool
    neutral: bool = False


@dataclass(frozen=True)
class PairMap:
    """Everything to draw the graphic solution (seed Fig. 7B), on a grid ``d`` (cycles):
    ``p_d`` = P(d) (biped 1's advance), ``p_1md`` = P(1 - d) (biped 2's advance),
    ``change`` = G(d) = P(d) - P(1 - d) (change of d per cycle), ``next_d`` = d + G(d)
    (unwrapped), the ``equilibria``, the noise floor ``tol`` (cycles) used to find
    them, and the measured PRC samples."""

    d: np.ndarray
    p_d: np.ndarray
    p_1md: np.ndarray
    change: np.ndarray
    next_d: np.ndarray
    equilibria: tuple[Equilibrium, ...]
    tol: float
    sample_phase: np.ndarray = field(repr=False)
    sample_shift: np.ndarray = field(repr=False)


def _root_in(f: PhaseFunction, lo: float, hi: float, n: int = 64) -> float:
    """Zero of ``f`` in [lo, hi] nearest the middle (bisection on a sign change)."""
    x = np.linspace(lo, hi, n + 1)
    y = np.asarray(f(x))
    flips = np.nonzero(np.sign(y[:-1]) * np.sign(y[1:]) <= 0)[0]
    if flips.size == 0:
        return 0.5 * (lo + hi)
    k = int(flips[np.argmin(np.abs(x[flips] - 0.5 * (lo + hi)))])
    a, b, ya = float(x[k]), float(x[k + 1]), float(y[k])
    for _ in range(40):
        mid = 0.5 * (a + b)
        ym = float(f(mid))
        if ym == 0.0:
            return mid
        if (ym < 0.0) == (ya < 0.0):
            a, ya = mid, ym
        else:
            b = mid
    return 0.5 * (a + b)


def pair_map(prc: PhaseResponse | tuple[np.ndarray, np.ndarray], n_grid: int = 1000, *,
             tol: float = 2e-3, neutral_tol: float = 0.02) -> PairMap:
    """The phase-difference map of two identical, mutually pulsing bipeds (module
    docstring) from a PRC (a result, or ``(phases, shifts)`` in cycles).

    Args:
        prc: the phase response P (cycles of advance against old phase in cycles).
        n_grid: grid points on [0, 1) for the curves and the root search.
        tol: noise floor (cycles) of G: a sign change of G counts only between points
            where |G| > ``tol`` (measured PRCs are noisy at the 1e-3 level), so a
            stretch where G stays within the floor yields one equilibrium, not many.
        neutral_tol: |F'| within this of 1 marks an equilibrium ``neutral``.
    """
    if isinstance(prc, PhaseResponse):
        phases, shifts = prc.old_phase, prc.shift
    else:
        phases, shifts = (np.asarray(a, dtype=np.float64) for a in prc)
    f, df = periodic_interpolator(phases, shifts)

    def g_of(x: np.ndarray | float) -> np.ndarray:
        return f(x) - f(1.0 - np.asarray(x))

    grid = np.arange(n_grid) / n_grid
    g = g_of(grid)
    definite = np.nonzero(np.abs(g) > tol)[0]
    roots: list[tuple[float, float]] = []  # (d*, F')
    if definite.size == 0:
        roots = [(0.0, float(1.0 + 2.0 * df(0.0))), (0.5, float(1.0 + 2.0 * df(0.5)))]
    for j, k1 in enumerate(definite):
        k2 = definite[(j + 1) % len(definite)]
        if np.sign(g[k1]) == np.sign(g[k2]):
            continue
        lo = grid[k1]
        hi = grid[k2] + (1.0 if k2 <= k1 else 0.0)
        slope = 1.0 + float(g[k2] - g[k1]) / (hi - lo)
        symmetric = [c for c in (0.0, 0.5, 1.0, 1.5) if lo <= c <= hi]
        if symmetric:
            mid = 0.5 * (lo + hi)
            root = min(symmetric, key=lambda c: abs(c - mid))
        else:
            root = _root_in(g_of, lo, hi)
        roots.append((float(np.mod(root, 1.0)), slope))
    eq = [Equilibrium(float(r), float(sl), bool(abs(sl) < 1.0), bool(abs(abs(sl) - 1.0) < neutral_tol))
          for r, sl in sorted(roots)]
    d = np.linspace(0.0, 1.0, n_grid + 1)
    p_d, p_1md = f(d), f(1.0 - d)
    return PairMap(d, p_d, p_1md, p_d - p_1md, d + p_d - p_1md, tuple(eq), float(tol), np.asarray(phases),
                   np.asarray(shifts))


def pair_stability(prc: PhaseResponse | tuple[np.ndarray, np.ndarray], *, tol: float = 2e-3
                   ) -> list[tuple[float, bool]]:
    """Equilibria ``(phase difference d* in cycles, stable)`` of the two-biped map
    ``d -> d + P(d) - P(1 - d)`` (module docstring), sorted by d*; ``tol`` is the noise
    floor of ``pair_map``."""
    return [(e.phase_difference, e.stable) for e in pair_map(prc, tol=tol).equilibria]


# --------------------------------------------------------------------------- pair runs

@dataclass(frozen=True)
class PairRun:
    """Result of ``simulate_pair``: per pair (one per initial difference) the times (s,
    from the start of the coupled run, at biped 2's right touchdowns) and the phase
    difference ``d = phi_1 - phi_2`` (cycles, [0, 1)) there, and whether either fell."""

    initial: np.ndarray
    times: tuple[np.ndarray, ...]
    difference: tuple[np.ndarray, ...]
    fell: np.ndarray

    def final(self) -> np.ndarray:
        """Last phase difference of every pair (cycles; nan if none was measured)."""
        return np.array([d[-1] if len(d) else np.nan for d in self.difference])


def simulate_pair(params: BipedParams = NOMINAL, initial: Sequence[float] = (0.3,), *,
                  neuron: int | str = "both", amplitude: float = -1.5, duration: float = 0.05,
                  total: float = 40.0, settle: float = 8.0, dt: float = 1e-4,
                  chunk: int = 10) -> PairRun:
    """Two identical bipeds on flat ground, each sending a pulse to the other at its own
    touchdown, started ``initial`` cycles apart (biped 1 ahead); all pairs in one batch.

    The pulse (``amplitude`` for ``duration`` s) goes into the partner's right hip flexor
    at each right touchdown; with ``neuron="both"`` also into its left hip flexor at each
    left touchdown (the same-side scheme of ``pulse_phase_response``). Both bipeds first
    walk ``settle`` s from the initial condition (biped 1 ``initial * T`` s longer);
    pulses switch on at the first ``chunk``-step boundary after a touchdown (1 ms with
    the defaults).

    Returns a ``PairRun``: the phase difference at each right touchdown of biped 2
    (biped 1's phase there, from its last right touchdown and last stride).
    """
    initial = np.mod(np.asarray(initial, dtype=np.float64).reshape(-1), 1.0)
    if neuron not in ("both", RIGHT_HIP_FLEXOR):
        raise ValueError("neuron must be 0 (right hip flexor) or 'both'")
    ref = steady_reference(params, settle, dt=dt)
    T = ref.period
    # One walker provides the steady states: at settle (biped 2) and settle + d T (biped 1).
    single = BipedBatch(params, Flat(), dt=dt)
    base = int(round(settle / dt))
    offsets = sorted({0, *(int(round(d * T / dt)) for d in initial)})
    snaps: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    done = 0
    for off in offsets:
        single.step_chunked(base + off - done)  # interruptible: settle runs tens of seconds
        done = base + off
        snaps[off] = single.dynamics([0])
    n = 2 * len(initial)
    batch = BipedBatch([params] * n, Flat(), dt=dt)
    for k, d in enumerate(initial):
        for i, off in ((2 * k, int(round(d * T / dt))), (2 * k + 1, 0)):
            batch.set_dynamics(snaps[off], [i])
    start_time = batch.clock  # each lane's own clock at the start
    targets = CouplingGraph.pair().targets(len(initial))  # the pair env's routing, one pulse each

    def touchdowns() -> np.ndarray:  # counts right, left, last times right, left
        return np.concatenate([batch.touchdown_counts, batch.touchdown_times], axis=1)

    last = touchdowns()
    pulses: list[tuple[int, int, float]] = []  # (target, neuron, on time in the common clock)
    tds: list[list[float]] = [[] for _ in range(n)]
    t = 0.0
    for _ in range(int(round(total / (chunk * dt)))):
        pulses = [p for p in pulses if p[2] + duration > t]
        extra = np.zeros((n, N_NEURONS))
        for target, nr, on in pulses:
            if on <= t:
                extra[target, nr] += amplitude
        batch.set_drive(extra=extra)
        batch.step(chunk)
        t += chunk * dt
        now = touchdowns()
        for i in np.flatnonzero(now[:, 0] > last[:, 0]):
            t_td = float(now[i, 2] - start_time[i])
            tds[i].append(t_td)
            pulses += [(int(j), RIGHT_HIP_FLEXOR, t_td) for j in targets[i]]
        if neuron == "both":
            for i in np.flatnonzero(now[:, 1] > last[:, 1]):
                pulses += [(int(j), LEFT_HIP_FLEXOR, float(now[i, 3] - start_time[i])) for j in targets[i]]
        last = now
    fell = batch.fell
    times, diffs = [], []
    for k in range(len(initial)):
        t1, t2 = np.asarray(tds[2 * k]), np.asarray(tds[2 * k + 1])
        ts, ds = [], []
        for tt in t2:
            j = int(np.searchsorted(t1, tt, side="right")) - 1
            if j >= 1:
                ts.append(tt)
                ds.append(((tt - t1[j]) / (t1[j] - t1[j - 1])) % 1.0)
        times.append(np.asarray(ts))
        diffs.append(np.asarray(ds))
    return PairRun(initial, tuple(times), tuple(diffs), fell[0::2] | fell[1::2])
