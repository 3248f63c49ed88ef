"""Figures of the seed paper (Taga et al., Figs. 3, 4, 5, 7, 8) and the walk-run sweep of
Taga (1991), recomputed with this simulator and written as PNGs with their numbers.

``reproduce(figure, out_dir, params=..., quick=False)`` writes ``<out_dir>/<figure>.png``
and ``<out_dir>/<figure>.json`` (the figure's numbers: no timestamps or timings, so two
runs compare byte for byte) for ``figure`` in ``FIGURES`` (or all of them for ``"all"``)
and returns the PNG paths:

* ``fig3``: a 280 N, 0.2 s forward push during steady walking: (A) stick figure every
  0.1 s, (B) neuron inner states u_i, (C) stride length and stride duration.
* ``fig4``: phase transition curves: (A) the method (right touchdowns of the reference
  and a perturbed run), (B) new phase against old phase for 200 N and 280 N pushes.
* ``fig5``: uneven terrain, stick figure every 0.2 s and stride length / duration:
  (A) uphill 9 %, (B) downhill -14 %, (C) hill +9 % / -9 %, (D) sinusoid 8 m / 16 cm,
  (E) irregular ground.
* ``fig7``: (A) phase response to the pair env's default pulse into the hip flexor(s),
  (B) the graphic solution for two mutually pulsing bipeds, equilibria marked, (C) the
  change of their phase difference per cycle, (D) the pair engine run from several start
  differences; ``fig7.json``: the pulse, and each equilibrium with its stability.
* ``fig7map`` (not part of ``"all"``: minutes): for ``NOMINAL`` and ``CORRECTED_1991``,
  which phase relations are stable over pulse amplitude x duration x target
  (``analysis.pulsemap``), where in-phase is the only one.
* ``fig8``: two slightly different bipeds without and with interaction (``experiments.fig8``).
* ``walkrun``: u0 stepped up and back down: speed, gait (walk / run / fall) and flight
  time against u0 (the hysteresis loop), and the time course.

``quick=True`` uses coarse resolutions and short runs (seconds per figure), for tests.
The runs are made here; the drawing is ``taga_envs.render`` (``paper``, ``fig7``,
``walkrun``, ``fig8``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..analysis.phase import wrap_phase
from ..analysis.prc import RIGHT_HIP_FLEXOR, Equilibrium, PairMap, PRCResult, pair_map, pulse_phase_response
from ..analysis.ptc import phase_transition_curve, steady_reference
from ..analysis.pulsemap import PULSE_CLASSES, classify, equilibria, pulse_map, run_pulse_grid
from ..analysis.tasks import LOCAL, TaskRunner
from ..analysis.walkrun import u0_sweep
from ..envs.pair import PULSE_AMPLITUDE, PULSE_DURATION
from ..model import (
    CORRECTED_1991,
    NOMINAL,
    BipedParams,
    Flat,
    Hill,
    Irregular,
    Push,
    Sinusoid,
    Slope,
    simulate_batch,
)
from ..render.canvas import FIGURE_SIZES, pixel_size, save_png
from ..render.fig7 import draw_fig7, draw_fig7map
from ..render.paper import draw_fig3, draw_fig4, draw_fig5
from ..render.walkrun import draw_walkrun
from .fig8 import fig8 as _fig8_runs
from .numbers import finite, params_record, ptc_numbers, rounded, run_numbers, write_json

FIGURES: tuple[str, ...] = ("fig3", "fig4", "fig5", "fig7", "fig8", "walkrun")
"""Figure names of ``reproduce("all")``."""
EXTRA_FIGURES: tuple[str, ...] = ("fig7map",)
"""Further figure names ``reproduce`` accepts (slow, so not in ``"all"``)."""

FIG3_PUSH = (280.0, 0.2)
"""Force (N) and duration (s) of the Fig. 3 push."""
FIG3_PUSH_PHASE = 0.45
"""Old phase (cycles from right touchdown) at which the Fig. 3 push starts."""
FIG4_FORCES = (200.0, 280.0)
"""Forces (N) of the Fig. 4 pushes (0.2 s each)."""
FIG5_START = 8.0
"""x (m) where the Fig. 5 terrains begin: the seed changes the terrain "in the steady state
of walking on a flat terrain", and from the initial condition the stride settles only
after about four strides (x ~ 7 m)."""
FIG5_TERRAINS = (
    ("A", "uphill 9 %", Slope(0.09, FIG5_START)),
    ("B", "downhill -14 %", Slope(-0.14, FIG5_START)),
    ("C", "hill: uphill 9 %, downhill -9 %", Hill(0.09, -0.09, FIG5_START)),
    ("D", "sinusoid, wavelength 8 m, amplitude 16 cm", Sinusoid(8.0, 0.16, FIG5_START)),
    ("E", "irregular terrain (seed 0, 5 cm, 2 m correlation)", Irregular(0, 0.05, 2.0, FIG5_START)),
)
PULSE = (PULSE_AMPLITUDE, PULSE_DURATION)
"""Amplitude and duration (s) of the Fig. 7 pulse: the pair env's default, chosen from
``fig7map`` so that in-phase walking is the only stable relation."""
FIG7_STARTS = (0.1, 0.2, 0.3, 0.4, 0.45, 0.48, 0.5)
"""Start differences (cycles) of the pair runs of Fig. 7D (``analysis.pulsemap``)."""
FIG7MAP_AMPLITUDES = (-0.25, -0.5, -0.75, -1.0, -1.5, -2.0)
FIG7MAP_DURATIONS = (0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4)


# --------------------------------------------------------------------------- fig3

def _fig3(params: BipedParams, path: Path, quick: bool) -> Path:
    """A push at old phase ``FIG3_PUSH_PHASE`` of steady walking, 5 s (quick) / 10 s after."""
    ref = steady_reference(params, 6.0 if quick else 8.0)
    force, duration = FIG3_PUSH
    t_push = ref.t0 + FIG3_PUSH_PHASE * ref.period
    end = t_push + (5.0 if quick else 10.0)
    run = simulate_batch([params], Flat(), duration=end, pushes=[[Push(force, duration, t_push)]])[0]
    window = (max(0.0, t_push - 2.0 * ref.period), min(end, t_push + 4.0 * ref.period))
    write_json(path.with_suffix(".json"), {
        "figure": "fig3", "quick": quick, "reference_period": ref.period,
        "push": {"force": force, "duration": duration, "start": t_push, "old_phase": FIG3_PUSH_PHASE},
        "run": run_numbers(run)})
    fig = draw_fig3(run, window, push_start=t_push, force=force, duration=duration,
                    old_phase=FIG3_PUSH_PHASE, period=ref.period)
    return save_png(fig, path)


# --------------------------------------------------------------------------- fig4

def _fig4(params: BipedParams, path: Path, quick: bool, tasks: TaskRunner = LOCAL) -> Path:
    """PTCs of 0.2 s pushes of ``FIG4_FORCES`` at 5 (quick) / 20 old phases."""
    n = 5 if quick else 20
    phases = np.arange(n) / n
    settle, after = (6.0, 5.0) if quick else (8.0, 10.0)
    results = [phase_transition_curve(params, force=f, duration=0.2, phases=phases, settle=settle,
                                      after=after, tasks=tasks) for f in FIG4_FORCES]
    write_json(path.with_suffix(".json"),
               {"figure": "fig4", "quick": quick, "curves": [ptc_numbers(r) for r in results]})
    return save_png(draw_fig4(results), path)


# --------------------------------------------------------------------------- fig5

def _fig5(params: BipedParams, path: Path, quick: bool) -> Path:
    """One run per ``FIG5_TERRAINS`` entry, 8 s (quick) / 18 s."""
    duration = 8.0 if quick else 18.0
    runs = simulate_batch([params] * len(FIG5_TERRAINS), [t for _, _, t in FIG5_TERRAINS], duration=duration)
    write_json(path.with_suffix(".json"), {
        "figure": "fig5", "quick": quick, "duration": duration,
        "terrains": [{"panel": letter, "title": title, "run": run_numbers(run)}
                     for (letter, title, _), run in zip(FIG5_TERRAINS, runs, strict=True)]})
    fig = draw_fig5(runs, [(letter, title) for letter, title, _ in FIG5_TERRAINS], duration, FIG5_START)
    return save_png(fig, path)


# --------------------------------------------------------------------------- fig7

def _fig7(params: BipedParams, path: Path, quick: bool, tasks: TaskRunner = LOCAL) -> Path:
    """PRCs of the default pulse, their pair maps, and pair-engine runs from several starts."""
    right, both, maps = _fig7_phase_responses(params, quick, tasks)
    starts, coupled = ((0.25, 0.5), 30.0) if quick else (FIG7_STARTS, 50.0)
    amp, dur = PULSE
    runs = run_pulse_grid(params, [amp], [dur], ["both"], starts, coupled=coupled)
    measured = equilibria(runs.starts, runs.final[0], runs.settled[0], runs.fell[0])
    write_json(path.with_suffix(".json"), {
        "params": params_record(params),
        "pulse": {"amplitude": float(amp), "duration": float(dur), "target": "both"},
        "equilibria": measured,
        "class": classify(measured, runs.settled[0], runs.fell[0]),
        "runs": [{"start": float(st), "initial": rounded(runs.initial[0, j]),
                  "final": rounded(runs.final[0, j]), "settled": bool(runs.settled[0, j]),
                  "fell": bool(runs.fell[0, j])}
                 for j, st in enumerate(runs.starts)],
        "coupled_s": float(coupled),
        "prc_equilibria": {key: [_equilibrium_numbers(e) for e in m.equilibria] for key, m in maps.items()},
    })
    fig = draw_fig7(right, both, maps, PULSE, runs.traces[0], starts, runs.fell[0].tolist(), measured)
    return save_png(fig, path)


def _fig7_phase_responses(params: BipedParams, quick: bool, tasks: TaskRunner
                          ) -> tuple[PRCResult, PRCResult, dict[str, PairMap]]:
    """The phase responses to ``PULSE`` into the right hip flexor and into both same-side
    flexors, and the pair map of each that recovered at >= 3 phases."""
    n = 6 if quick else 20
    phases = np.arange(n) / n
    settle, after = (6.0, 5.0) if quick else (8.0, 10.0)
    amp, dur = PULSE
    right = pulse_phase_response(params, RIGHT_HIP_FLEXOR, amp, dur, phases, settle, after, tasks=tasks)
    both = pulse_phase_response(params, "both", amp, dur, phases, settle, after, tasks=tasks)
    maps: dict[str, PairMap] = {}
    for key, r in (("both", both), ("right", right)):
        if np.count_nonzero(np.isfinite(r.shift)) >= 3:  # else too few recovered phases for a curve
            maps[key] = pair_map(r)
    return right, both, maps


def _equilibrium_numbers(e: Equilibrium) -> dict[str, Any]:
    """An equilibrium of a PRC pair map, its phase difference wrapped to [-0.5, 0.5)."""
    return {"phase_difference": round(float(wrap_phase(e.phase_difference)), 4), "stable": bool(e.stable),
            "neutral": bool(e.neutral), "slope": round(float(e.slope), 4)}


# --------------------------------------------------------------------------- fig7map

def _fig7map(params: BipedParams, path: Path, quick: bool) -> Path:
    """Both parameter sets (``params`` is not used: the map compares the two)."""
    del params
    if quick:
        # The default pulse and the seed's 50 ms one, from 0.3 and 0.5 cycles apart.
        amplitudes, durations, targets = (PULSE_AMPLITUDE,), (0.05, PULSE_DURATION), ("both",)
        starts, coupled = (0.3, 0.5), 25.0
    else:
        amplitudes, durations, targets = FIG7MAP_AMPLITUDES, FIG7MAP_DURATIONS, ("both", "right")
        starts, coupled = FIG7_STARTS, 40.0
    sets = (("NOMINAL", NOMINAL), ("CORRECTED_1991", CORRECTED_1991))
    maps = {name: pulse_map(p, amplitudes, durations, targets, starts, coupled=coupled) for name, p in sets}
    fig = draw_fig7map(maps, PULSE_CLASSES, amplitudes=amplitudes, durations=durations, targets=targets,
                       starts=starts, coupled=coupled, default_pulse=PULSE)
    write_json(path.with_suffix(".json"), {
        "default_pulse": {"amplitude": PULSE_AMPLITUDE, "duration": PULSE_DURATION, "target": "both"},
        "maps": {name: {"params": params_record(p), **maps[name]} for name, p in sets}},
        indent=None)  # 192 cells x 7 runs: one line
    return save_png(fig, path)


# --------------------------------------------------------------------------- walk-run

def _walkrun(params: BipedParams, path: Path, quick: bool) -> Path:
    """u0 stepped up and back down, held 3 s (quick) / 10 s per value."""
    if quick:
        values: Sequence[float] = (5.5, 6.5, 7.25, 7.75)
        hold = 3.0
    else:
        # Finer steps around the transition (u0 ~ 7 for the 1991 gains).
        grid = {*np.round(np.arange(4.0, 8.51, 0.25), 2), *np.round(np.arange(6.6, 7.41, 0.1), 2)}
        values = tuple(float(v) for v in sorted(grid))
        hold = 10.0
    res = u0_sweep(params, values, hold=hold)
    write_json(path.with_suffix(".json"), {"figure": "walkrun", "quick": quick, "hold": hold, "segments": [
        {"u0": seg.u0, "direction": seg.direction, "gait": seg.gait, "speed": finite(seg.speed),
         "period": finite(seg.period), "stride_length": finite(seg.stride_length)}
        for seg in res.segments]})
    return save_png(draw_walkrun(res, hold), path)


def _fig8(params: BipedParams, path: Path, quick: bool) -> Path:
    # The pair uses the claim parameters its coupler was tuned for (agents.analytic_coupler).
    del params
    return _fig8_runs(path, quick=quick)


_BUILDERS: dict[str, Callable[..., Path]] = {
    "fig3": _fig3, "fig4": _fig4, "fig5": _fig5, "fig7": _fig7, "fig8": _fig8, "walkrun": _walkrun,
    "fig7map": _fig7map}
_DISTRIBUTED = ("fig4", "fig7")
"""Figures whose builders take a ``TaskRunner`` (their batched runs can go to Ray)."""


def reproduce(figure: str, out_dir: str | Path, *, params: BipedParams = NOMINAL, quick: bool = False,
              progress: bool = True, tasks: TaskRunner = LOCAL) -> list[Path]:
    """Recompute a seed-paper figure and write it as ``<out_dir>/<figure>.png``.

    Args:
        figure: one of ``FIGURES`` (``fig3``, ``fig4``, ``fig5``, ``fig7``, ``fig8``,
            ``walkrun``), ``EXTRA_FIGURES`` or ``"all"``. ``fig8`` (the pair) uses the
            coupler's parameters.
        out_dir: folder for the PNGs (created).
        params: the biped.
        quick: coarse resolutions and short runs (for tests; seconds per figure).
        progress: show a tqdm progress bar for ``"all"``.
        tasks: where batched runs go (``TaskRunner``: here, or Ray tasks); the PTCs of
            ``fig4`` and the PRCs of ``fig7`` use it so far.

    Returns:
        The paths written, in ``FIGURES`` order. Sizes: ``pixel_size(figure)``.
    """
    if figure != "all" and figure not in _BUILDERS:
        raise ValueError(f"figure must be one of {', '.join(FIGURES + EXTRA_FIGURES)} or 'all', "
                         f"got {figure!r}")
    if not isinstance(params, BipedParams):
        raise ValueError("params must be a BipedParams")
    out = Path(out_dir)
    names = list(FIGURES) if figure == "all" else [figure]
    iterator: Any = names
    if figure == "all" and progress:
        from tqdm.auto import tqdm

        iterator = tqdm(names, desc="reproduce", unit="figure")
    paths = []
    for name in iterator:
        if hasattr(iterator, "set_postfix_str"):
            iterator.set_postfix_str(name)
        if name in _DISTRIBUTED:
            paths.append(_BUILDERS[name](params, out / f"{name}.png", quick, tasks))
        else:
            paths.append(_BUILDERS[name](params, out / f"{name}.png", quick))
    return paths


__all__ = ["EXTRA_FIGURES", "FIGURES", "FIGURE_SIZES", "pixel_size", "reproduce"]
