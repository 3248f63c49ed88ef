"""Figures of the seed paper (Taga et al., Figs. 3, 4, 5, 7) and the walk-run sweep of
Taga (1991), recomputed with this simulator and written as PNGs.

``reproduce(figure, out_dir, params=..., quick=False)`` writes ``<out_dir>/<figure>.png``
for ``figure`` in ``FIGURES`` (or all of them for ``"all"``) and returns the paths:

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
  differences; ``fig7.json`` beside it: the pulse, and each equilibrium with its stability.
* ``fig7map`` (not part of ``"all"``: minutes): for ``NOMINAL`` and ``CORRECTED_1991``,
  which phase relations are stable over pulse amplitude x duration x target
  (``analysis.pulsemap``), where in-phase is the only one; ``fig7map.json`` beside it.
* ``walkrun``: u0 stepped up and back down: speed, gait (walk / run / fall) and flight
  time against u0 (the hysteresis loop), and the time course.

``quick=True`` uses coarse resolutions and short runs (seconds per figure), for tests.
All drawing uses explicit ``matplotlib.figure.Figure`` objects on the Agg canvas.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..analysis.prc import RIGHT_HIP_FLEXOR, PairMap, pair_map, pulse_phase_response
from ..analysis.ptc import PTCResult, phase_transition_curve, steady_reference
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
    Trajectory,
    simulate_batch,
)
from ..model.params import PRESETS
from .figures import (
    FALL_COLOR,
    GROUND_COLOR,
    LEFT_COLOR,
    PUSH_COLOR,
    RIGHT_COLOR,
    plot_neurons,
    stick_points_from_state,
    trace_indices,
)
from .files import atomic_path

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

FIGURES: tuple[str, ...] = ("fig3", "fig4", "fig5", "fig7", "fig8", "walkrun")
"""Figure names of ``reproduce("all")``."""
EXTRA_FIGURES: tuple[str, ...] = ("fig7map",)
"""Further figure names ``reproduce`` accepts (slow, so not in ``"all"``)."""

DPI = 100.0
FIGURE_SIZES: dict[str, tuple[float, float]] = {
    "fig3": (12.0, 10.0),
    "fig4": (16.0, 5.5),
    "fig5": (14.0, 20.0),
    "fig7": (14.0, 10.0),
    "fig7map": (16.0, 10.0),
    "fig8": (14.0, 11.0),
    "walkrun": (15.0, 5.0),
}
"""Figure sizes (in); the PNG of ``name`` is ``round(w * DPI) x round(h * DPI)`` px."""

FIG3_PUSH = (280.0, 0.2)
"""Force (N) and duration (s) of the Fig. 3 push."""
FIG3_PUSH_PHASE = 0.45
"""Old phase (cycles from right touchdown) at which the Fig. 3 push starts."""
FIG4_FORCES = (200.0, 280.0)
PULSE = (PULSE_AMPLITUDE, PULSE_DURATION)
"""Amplitude and duration (s) of the Fig. 7 pulse: the pair env's default, chosen from
``fig7map`` so that in-phase walking is the only stable relation."""
FIG7_STARTS = (0.1, 0.2, 0.3, 0.4, 0.45, 0.48, 0.5)
"""Start differences (cycles) of the pair runs of Fig. 7D (``analysis.pulsemap``)."""
FIG7MAP_AMPLITUDES = (-0.25, -0.5, -0.75, -1.0, -1.5, -2.0)
FIG7MAP_DURATIONS = (0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4)
PTC_GREY = "0.55"


def pixel_size(figure: str) -> tuple[int, int]:
    """``(width, height)`` in px of the PNG ``reproduce`` writes for ``figure``."""
    w, h = FIGURE_SIZES[figure]
    return int(round(w * DPI)), int(round(h * DPI))


def _colormap(name: str) -> Any:
    from matplotlib import colormaps

    return colormaps[name]


def _new_figure(name: str) -> Figure:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=FIGURE_SIZES[name], dpi=DPI)
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Figure, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as partial:  # Ctrl-C mid-write leaves no truncated PNG
        fig.savefig(partial, dpi=DPI, format="png")
    return path


def _label(ax: Axes, letter: str) -> None:
    ax.text(-0.04, 1.02, letter, transform=ax.transAxes, fontsize=13, fontweight="bold", ha="right",
            va="bottom")


# --------------------------------------------------------------------------- sticks

def _draw_sticks(ax: Axes, trajectory: Trajectory, t0: float, t1: float, every: float,
                 x_range: tuple[float, float] | None = None) -> None:
    """Stick figure every ``every`` s between ``t0`` and ``t1`` (s) on the terrain,
    right leg solid navy, left dashed orange, red during a push, the fall marked."""
    from matplotlib.collections import LineCollection

    idx = trace_indices(trajectory.time, every)
    t = trajectory.time[idx]
    idx = idx[(t >= t0 - 1e-9) & (t <= t1 + 1e-9)]
    t = trajectory.time[idx]
    body = trajectory.params.body
    sticks = stick_points_from_state(trajectory.state[idx], body.thigh_length, body.shank_length)
    pushed = np.zeros(len(idx), dtype=bool)
    for p in trajectory.pushes:
        pushed |= (t >= p.start - 1e-9) & (t <= p.start + p.duration + 1e-9)
    if x_range is None:
        x_range = (float(sticks[..., 0].min()) - 0.3, float(sticks[..., 0].max()) + 0.3)
    gx = np.linspace(x_range[0], x_range[1], 1200)
    gy = np.asarray(trajectory.terrain.height(gx), dtype=np.float64)
    y_lo = float(min(gy.min(), sticks[..., 1].min() if len(sticks) else gy.min())) - 0.08
    y_hi = float(max(gy.max(), sticks[..., 1].max() if len(sticks) else gy.max())) + 0.12
    ax.fill_between(gx, gy, y_lo - 1.0, color=GROUND_COLOR, alpha=0.18, lw=0, zorder=0)
    ax.plot(gx, gy, color=GROUND_COLOR, lw=1.0, zorder=1)
    right, left = sticks[:, 0:3], sticks[:, 2:5]
    for mask, rc, lc in ((~pushed, RIGHT_COLOR, LEFT_COLOR), (pushed, PUSH_COLOR, PUSH_COLOR)):
        if mask.any():
            ax.add_collection(LineCollection(left[mask], colors=lc, linewidths=0.7,
                                             linestyles=(0, (3, 1.5)), zorder=2))
            ax.add_collection(LineCollection(right[mask], colors=rc, linewidths=0.8, zorder=3))
    for p in trajectory.pushes:
        if t0 <= p.start <= t1:
            i = int(np.clip(np.searchsorted(trajectory.time, p.start), 0, len(trajectory.time) - 1))
            hx, hy = trajectory.state[i, 0], trajectory.state[i, 1]
            ax.annotate("", xy=(hx, hy + 0.1), xytext=(hx - 0.6, hy + 0.1), zorder=6,
                        arrowprops=dict(arrowstyle="-|>", color=PUSH_COLOR, lw=1.6))
            y_hi = max(y_hi, hy + 0.2)
    if trajectory.fell and trajectory.fall_time is not None and t0 <= trajectory.fall_time <= t1 + every:
        i = int(np.clip(np.searchsorted(trajectory.time, trajectory.fall_time), 0, len(trajectory.time) - 1))
        pts = stick_points_from_state(trajectory.state[i], body.thigh_length, body.shank_length)
        ax.plot(pts[:3, 0], pts[:3, 1], color=FALL_COLOR, lw=2.0, zorder=7)
        ax.plot(pts[2:, 0], pts[2:, 1], color=FALL_COLOR, lw=1.5, ls="--", zorder=7)
        ax.plot(pts[2, 0], pts[2, 1], "X", color=FALL_COLOR, ms=10, mec="white", zorder=8)
        ax.annotate(f"fell at {trajectory.fall_time:.1f} s", xy=(pts[2, 0], pts[2, 1]), xytext=(6, 6),
                    textcoords="offset points", color=FALL_COLOR, fontsize=8, fontweight="bold", zorder=8)
    ax.set_xlim(*x_range)
    ax.set_ylim(y_lo, y_hi)
    ax.set_aspect("equal", adjustable="box")
    ax.tick_params(labelsize=7)
    ax.set_xlabel("x (m)", fontsize=8, labelpad=1)
    ax.set_ylabel("y (m)", fontsize=8)


def _draw_strides(ax: Axes, trajectory: Trajectory, t_range: tuple[float, float] | None = None) -> None:
    """Stride length (m, left axis, navy) and stride duration (s, right axis, green)
    of the right leg against the time (s) of the touchdown that ends each stride."""
    ends, durations, lengths = trajectory.strides()
    ax2 = ax.twinx()
    for p in trajectory.pushes:
        ax.axvspan(p.start, p.start + p.duration, color=PUSH_COLOR, alpha=0.2, lw=0)
    if trajectory.fell and trajectory.fall_time is not None:
        ax.axvline(trajectory.fall_time, color=FALL_COLOR, lw=1.0, ls=":")
    keep = durations > 0.3  # chatter of a fallen biped is not a stride
    ax.plot(ends[keep], lengths[keep], "o-", color=RIGHT_COLOR, ms=3, lw=1.0, label="stride length")
    ax2.plot(ends[keep], durations[keep], "s--", color="#2c7f3f", ms=3, lw=1.0, label="stride duration")
    ax.set_ylabel("stride length (m)", fontsize=8, color=RIGHT_COLOR)
    ax2.set_ylabel("stride duration (s)", fontsize=8, color="#2c7f3f")
    for a, v in ((ax, lengths[keep]), (ax2, durations[keep])):
        if len(v):
            lo, hi = float(v.min()), float(v.max())
            pad = max(0.15 * (hi - lo), 0.05 * abs(hi), 0.02)
            a.set_ylim(lo - pad, hi + pad)
        a.tick_params(labelsize=7)
    ax.set_xlim(*(t_range if t_range is not None else (0.0, trajectory.duration)))
    ax.set_xlabel("time (s)", fontsize=8, labelpad=1)
    ax.grid(True, lw=0.3, alpha=0.5)


# --------------------------------------------------------------------------- fig3

def _fig3(params: BipedParams, path: Path, quick: bool) -> Path:
    settle = 6.0 if quick else 8.0
    ref = steady_reference(params, settle)
    force, duration = FIG3_PUSH
    t_push = ref.t0 + FIG3_PUSH_PHASE * ref.period
    end = t_push + (5.0 if quick else 10.0)
    run = simulate_batch([params], Flat(), duration=end, pushes=[[Push(force, duration, t_push)]])[0]
    window = (max(0.0, t_push - 2.0 * ref.period), min(end, t_push + 4.0 * ref.period))

    fig = _new_figure("fig3")
    gs = fig.add_gridspec(3, 1, height_ratios=[0.8, 2.2, 1.0], left=0.1, right=0.92, top=0.93, bottom=0.06,
                          hspace=0.25)
    ax_a, ax_b, ax_c = fig.add_subplot(gs[0]), fig.add_subplot(gs[1]), fig.add_subplot(gs[2])
    _draw_sticks(ax_a, run, *window, every=0.1)
    plot_neurons(run, ax_b)
    ax_b.set_xlim(*window)
    _draw_strides(ax_c, run)
    for ax, letter in ((ax_a, "A"), (ax_b, "B"), (ax_c, "C")):
        _label(ax, letter)
    status = f"fell at {run.fall_time:.2f} s" if run.fell else "recovered"
    write_numbers(path, {"figure": "fig3", "quick": quick, "reference_period": ref.period,
                         "push": {"force": force, "duration": duration, "start": t_push,
                                  "old_phase": FIG3_PUSH_PHASE}, "run": _run_numbers(run)})
    fig.suptitle(f"Fig. 3: {force:.0f} N forward push on the head for {duration:g} s at t = {t_push:.2f} s "
                 f"(old phase {FIG3_PUSH_PHASE:g}, T = {ref.period:.3f} s): {status}. "
                 "A stick figure every 0.1 s, B neuron inner states u_i, C strides", fontsize=10)
    return _save(fig, path)


# --------------------------------------------------------------------------- fig4

def _shade_double_support(ax: Axes, result: PTCResult) -> None:
    for k, (a, b) in enumerate(result.double_support):
        ax.axvspan(a, b, color="#9ecae1", alpha=0.35, lw=0, label="double support" if k == 0 else None)


def _ptc_numbers(result: PTCResult) -> dict[str, Any]:
    """A PTC's figures for ``fig4.json`` (NaN, a fallen run's shift, as null)."""
    return {"force": result.force, "duration": result.duration, "period": result.period,
            "t0": result.t0, "old_phase": result.old_phase.tolist(),
            "shift": [None if not np.isfinite(v) else float(v) for v in result.shift],
            "fell": result.fell.tolist(), "converged": result.converged.tolist()}


def write_numbers(path: Path, numbers: dict[str, Any]) -> Path:
    """``<figure>.json`` beside the PNG: the figure's numbers only (no timestamps or
    timings), so that two runs compare byte for byte; written whole or not at all."""
    return _write_json(path.with_suffix(".json"), numbers)


def _number(value: float | None) -> float | None:
    """A finite float, or None (JSON has no NaN)."""
    return None if value is None or not np.isfinite(value) else float(value)


def _run_numbers(run: Trajectory) -> dict[str, Any]:
    """One run's figures: end state, right touchdowns and the gait of its last half."""
    m = run.metrics()
    return {"fell": run.fell, "fall_time": _number(run.fall_time), "diverged": run.diverged,
            "distance": float(run.hip_x[-1] - run.hip_x[0]),
            "right_touchdown_times": run.right_touchdown_times.tolist(),
            "right_touchdown_x": run.right_touchdown_x.tolist(),
            "period": _number(m.period), "stride_length": _number(m.stride_length),
            "speed": _number(m.speed), "double_support": _number(m.double_support)}


def _fig4(params: BipedParams, path: Path, quick: bool, tasks: TaskRunner = LOCAL) -> Path:
    n = 5 if quick else 20
    phases = np.arange(n) / n
    settle, after = (6.0, 5.0) if quick else (8.0, 10.0)
    results = [phase_transition_curve(params, force=f, duration=0.2, phases=phases, settle=settle,
                                      after=after, tasks=tasks) for f in FIG4_FORCES]
    write_numbers(path, {"figure": "fig4", "quick": quick, "curves": [_ptc_numbers(r) for r in results]})

    fig = _new_figure("fig4")
    gs = fig.add_gridspec(1, 3, width_ratios=[1.3, 1.0, 1.0], left=0.05, right=0.99, top=0.86, bottom=0.12,
                          wspace=0.25)
    ax_a, ax_b, ax_c = (fig.add_subplot(gs[i]) for i in range(3))

    # A: the method, on the strongest push at the recovered phase with the largest shift.
    res = results[-1]
    ok = np.flatnonzero(~res.fell)
    k = int(ok[np.argmax(np.abs(res.shift[ok]))]) if ok.size else 0
    T, t0 = res.period, res.t0
    t_push = t0 + res.old_phase[k] * T
    ref_td = res.reference_touchdowns
    pert_td = res.perturbed_touchdowns[k]
    lo, hi = t0 - 1.2 * T, t_push + 7.5 * T
    for y, td, color in ((1.0, ref_td, "k"), (0.0, pert_td, RIGHT_COLOR)):
        sel = (td >= lo) & (td <= hi)
        ax_a.vlines(td[sel], y - 0.3, y + 0.3, color=color, lw=2.0)
        ax_a.plot([lo, hi], [y, y], color=color, lw=0.6)
    ax_a.axvspan(t_push, t_push + res.duration, ymin=0.05, ymax=0.45, color=PUSH_COLOR, alpha=0.4, lw=0)
    ax_a.annotate(f"push at old phase {res.old_phase[k]:.2f}", xy=(t_push, -0.35), xytext=(t_push, -0.75),
                  color=PUSH_COLOR, fontsize=8, ha="center",
                  arrowprops=dict(arrowstyle="-|>", color=PUSH_COLOR))
    adv = res.advances[k]
    pert_after = pert_td[pert_td > t_push + res.duration]
    last_label = -np.inf
    for i, (tp, a) in enumerate(zip(pert_after, adv, strict=False)):
        if tp > hi:
            break
        if tp - last_label < 0.3 * T:  # a foot bouncing at touchdown: label the first contact only
            continue
        last_label = tp
        ax_a.text(tp, -0.38, f"$\\sigma_{{{i + 1}}}$={a:+.3f}", fontsize=7, ha="center", va="top",
                  color=RIGHT_COLOR, rotation=90)
    ax_a.set_yticks([0.0, 1.0], ["perturbed", "reference"], fontsize=8)
    ax_a.set_ylim(-1.1, 1.5)
    ax_a.set_xlim(lo, hi)
    ax_a.set_xlabel("time (s); bars: right touchdowns", fontsize=8)
    ax_a.set_title(f"A  method ({res.force:.0f} N): the advance $\\sigma_i$ of the i-th touchdown converges "
                   f"to $\\sigma$ = {res.shift[k]:+.3f};\nnew phase $\\phi' = \\phi + \\sigma$",
                   fontsize=9, loc="left")
    ax_a.tick_params(labelsize=7)

    # B: the PTCs.
    _shade_double_support(ax_b, results[0])
    ax_b.plot([0, 1], [0, 1], color="0.3", lw=0.8, ls=":", label="identity (no effect)")
    for r, color in zip(results, ("k", PTC_GREY), strict=True):
        live = ~r.fell
        ax_b.plot(r.old_phase[live], r.new_phase[live], "o-", color=color, ms=4, lw=1.4,
                  label=f"{r.force:.0f} N, {r.duration:g} s")
        if r.fell.any():
            ax_b.plot(r.old_phase[r.fell], r.old_phase[r.fell], "x", color=color, ms=8, mew=2.0,
                      label=f"{r.force:.0f} N: fell ({int(r.fell.sum())}/{len(r.fell)} phases)")
    ax_b.set_xlim(0.0, 1.0)
    ax_b.set_ylim(-0.1, 1.1)
    ax_b.set_aspect("equal", adjustable="box")
    ax_b.set_xlabel("old phase $\\phi$", fontsize=9)
    ax_b.set_ylabel("new phase $\\phi'$", fontsize=9)
    ax_b.legend(fontsize=7, loc="upper left", frameon=False)
    ax_b.set_title("B  phase transition curves, forward push on the head", fontsize=9, loc="left")

    # C: the same, as the shift sigma = phi' - phi (the PTC's distance from the identity).
    _shade_double_support(ax_c, results[0])
    ax_c.axhline(0.0, color="0.3", lw=0.8, ls=":")
    for r, color in zip(results, ("k", PTC_GREY), strict=True):
        live = ~r.fell
        ax_c.plot(r.old_phase[live], r.shift[live], "o-", color=color, ms=4, lw=1.4,
                  label=f"{r.force:.0f} N")
        if r.fell.any():
            ax_c.plot(r.old_phase[r.fell], np.zeros(int(r.fell.sum())), "x", color=color, ms=8, mew=2.0)
    ax_c.set_xlim(0.0, 1.0)
    ax_c.set_xlabel("old phase $\\phi$", fontsize=9)
    ax_c.set_ylabel("$\\sigma = \\phi' - \\phi$ (cycles; > 0 advance, < 0 delay)", fontsize=9)
    ax_c.set_title("C  phase shift (x: fell)", fontsize=9, loc="left")
    ax_c.legend(fontsize=7, loc="best", frameon=False)
    for ax in (ax_b, ax_c):
        ax.grid(True, lw=0.3, alpha=0.5)
        ax.tick_params(labelsize=7)
    summary = "; ".join(
        f"{r.force:.0f} N: shift {np.nanmin(r.shift):+.3f} to {np.nanmax(r.shift):+.3f}" if (~r.fell).any()
        else f"{r.force:.0f} N: fell at every phase" for r in results)
    fig.suptitle(f"Fig. 4: phase transition curves (T = {res.period:.3f} s, phase 0 = right touchdown). "
                 f"{summary}", fontsize=10)
    return _save(fig, path)


# --------------------------------------------------------------------------- fig5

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


def _fig5(params: BipedParams, path: Path, quick: bool) -> Path:
    duration = 8.0 if quick else 18.0
    runs = simulate_batch([params] * len(FIG5_TERRAINS), [t for _, _, t in FIG5_TERRAINS], duration=duration)
    x_end = max(float(np.max(r.hip_x)) for r in runs) + 0.8
    x_range = (-0.6, x_end)
    # Row heights from each terrain's relief (equal aspect, shared x range).
    reliefs = []
    for (_, _, terrain), _run in zip(FIG5_TERRAINS, runs, strict=True):
        gy = terrain.height(np.linspace(*x_range, 400))
        reliefs.append(float(np.ptp(gy)) + 1.35)
    ratios: list[float] = []
    for rel in reliefs:
        ratios += [rel / (x_range[1] - x_range[0]) * 14.0, 0.3, 0.9, 0.4]
    fig = _new_figure("fig5")
    gs = fig.add_gridspec(4 * len(runs), 1, height_ratios=ratios, left=0.07, right=0.93, top=0.965,
                          bottom=0.03, hspace=0.0)
    for k, ((letter, title, _), run) in enumerate(zip(FIG5_TERRAINS, runs, strict=True)):
        ax_s = fig.add_subplot(gs[4 * k])
        ax_t = fig.add_subplot(gs[4 * k + 2])
        _draw_sticks(ax_s, run, 0.0, duration, every=0.2, x_range=x_range)
        _draw_strides(ax_t, run, (0.0, duration))
        status = f"fell at {run.fall_time:.1f} s" if run.fell else f"walked {duration:g} s"
        ax_s.set_title(f"{letter}  {title}: {status}", fontsize=9, loc="left")
    write_numbers(path, {"figure": "fig5", "quick": quick, "duration": duration,
                         "terrains": [{"panel": letter, "title": title, "run": _run_numbers(run)}
                                      for (letter, title, _), run in zip(FIG5_TERRAINS, runs, strict=True)]})
    fig.suptitle(f"Fig. 5: walking over uneven terrain (stick figure every 0.2 s; terrain changes at "
                 f"x = {FIG5_START:g} m, after steady walking on flat ground; stride length and duration "
                 "of the right leg)", fontsize=10)
    return _save(fig, path)


# --------------------------------------------------------------------------- fig7

def _fig7(params: BipedParams, path: Path, quick: bool, tasks: TaskRunner = LOCAL) -> Path:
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

    fig = _new_figure("fig7")
    gs = fig.add_gridspec(2, 2, left=0.06, right=0.98, top=0.88, bottom=0.06, wspace=0.2, hspace=0.28)
    ax_a, ax_b, ax_c, ax_d = (fig.add_subplot(gs[i // 2, i % 2]) for i in range(4))

    _shade_double_support(ax_a, right)
    ax_a.axhline(0.0, color="0.3", lw=0.7, ls=":")
    for r, color, label in ((right, PTC_GREY, "right hip flexor at $\\phi$"),
                            (both, "k", "right at $\\phi$ + left at $\\phi$ + 1/2 (same side)")):
        ax_a.plot(r.old_phase, r.shift, "o-", color=color, ms=4, lw=1.3, label=label)
        if r.fell.any():
            ax_a.plot(r.old_phase[r.fell], np.zeros(int(r.fell.sum())), "x", color=FALL_COLOR, ms=8)
    ax_a.set_xlim(0, 1)
    ax_a.set_xlabel("old phase $\\phi$ (pulse onset)", fontsize=9)
    ax_a.set_ylabel("phase advance $\\sigma = \\phi' - \\phi$ (cycles)", fontsize=9)
    ax_a.set_title(f"A  response to a pulse {amp:+g} for {dur * 1000:.0f} ms into the hip flexor",
                   fontsize=9, loc="left")
    ax_a.legend(fontsize=7, frameon=False, loc="best")

    pm = maps.get("both", maps.get("right"))
    if pm is None:
        for ax in (ax_b, ax_c):
            ax.text(0.5, 0.5, "too few recovered phases for a PRC", transform=ax.transAxes, ha="center")
        pm = PairMap(np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0), (), 0.0,
                     np.zeros(0), np.zeros(0))
    ax_b.plot(pm.d, pm.p_d, color="k", lw=1.5, label="P(d): advance of biped 1")
    ax_b.plot(pm.d, pm.p_1md, color=PTC_GREY, lw=1.5, label="P(1 - d): advance of biped 2")
    ax_b.plot(pm.sample_phase, pm.sample_shift, "o", color="k", ms=3)
    for eq in pm.equilibria:
        y = float(np.interp(eq.phase_difference, pm.d, pm.p_d))
        face = "k" if eq.stable and not eq.neutral else ("0.7" if eq.neutral else "white")
        ax_b.plot(eq.phase_difference, y, "o", ms=9, mfc=face, mec="k", mew=1.3, zorder=5)
        ax_b.annotate(f"{eq.phase_difference:.2f}", (eq.phase_difference, y), xytext=(0, 8),
                      textcoords="offset points", ha="center", fontsize=7)
    ax_b.set_xlim(0, 1)
    ax_b.set_xlabel("phase difference d = $\\phi_1 - \\phi_2$ (cycles)", fontsize=9)
    ax_b.set_ylabel("phase advance per cycle (cycles)", fontsize=9)
    ax_b.set_title("B  graphic solution: equilibria where the curves cross", fontsize=9, loc="left")
    from matplotlib.lines import Line2D

    marks = [Line2D([], [], marker="o", ls="", mfc="k", mec="k", label="stable"),
             Line2D([], [], marker="o", ls="", mfc="0.7", mec="k", label="neutral (|F'| ~ 1)"),
             Line2D([], [], marker="o", ls="", mfc="white", mec="k", label="unstable")]
    ax_b.legend(handles=[*ax_b.get_legend_handles_labels()[0], *marks], fontsize=7, frameon=False, loc="best")

    for key, color, label in (("both", "k", "same-side pulses"), ("right", PTC_GREY, "right touchdown only")):
        m = maps.get(key)
        if m is None:
            continue
        ax_c.plot(m.d, m.change, color=color, lw=1.5, label=f"G(d) = P(d) - P(1 - d), {label}")
        for eq in m.equilibria:
            face = color if eq.stable and not eq.neutral else ("0.85" if eq.neutral else "white")
            ax_c.plot(eq.phase_difference, 0.0, "o", ms=8, mfc=face, mec=color, mew=1.3, zorder=5)
    ax_c.axhspan(-pm.tol, pm.tol, color="#fdd0a2", alpha=0.6, lw=0, label="noise floor")
    ax_c.axhline(0.0, color="0.3", lw=0.7)
    ax_c.set_xlim(0, 1)
    ax_c.set_xlabel("phase difference d (cycles)", fontsize=9)
    ax_c.set_ylabel("$d_{n+1} - d_n$ (cycles per cycle)", fontsize=9)
    ax_c.set_title("C  $d_{n+1} - d_n = G(d_n)$: stable where G falls through 0", fontsize=9, loc="left")
    ax_c.legend(fontsize=7, frameon=False, loc="best")
    # D: the pair engine of taga_pair_v0 (same-side pulses), from several start differences.
    starts, coupled = ((0.25, 0.5), 30.0) if quick else (FIG7_STARTS, 50.0)
    runs = run_pulse_grid(params, [amp], [dur], ["both"], starts, coupled=coupled)
    measured = equilibria(runs.starts, runs.final[0], runs.settled[0], runs.fell[0])
    cmap = _colormap("viridis")
    for k, (t, d) in enumerate(runs.traces[0]):
        color = cmap(k / max(1, len(starts) - 1))
        ax_d.plot(t, d, ".-", color=color, ms=3, lw=0.8, label=f"start {starts[k]:.2f}"
                  + (" (fell)" if runs.fell[0, k] else ""))
    for eq in measured:
        ax_d.axhline(eq["phase_difference"], color="k" if eq["stable"] else "0.6", lw=0.6, ls="--")
    ax_d.set_ylim(-0.5, 0.5)
    ax_d.set_xlabel("time (s)", fontsize=9)
    ax_d.set_ylabel("phase difference (cycles, biped 2 behind)", fontsize=9)
    ax_d.set_title("D  pair env engine, pulses from 3 s after the later start (dashed: measured "
                   "equilibria, black stable)", fontsize=9, loc="left")
    ax_d.legend(fontsize=7, frameon=False, loc="lower right", ncol=4)
    for ax in (ax_a, ax_b, ax_c, ax_d):
        ax.grid(True, lw=0.3, alpha=0.5)
        ax.tick_params(labelsize=7)

    def describe(m: PairMap | None) -> str:
        if m is None:
            return "n/a"
        kinds = ("neutral" if e.neutral else "stable" if e.stable else "unstable" for e in m.equilibria)
        return ", ".join(f"{e.phase_difference:.2f} {k}" for e, k in zip(m.equilibria, kinds, strict=True))

    stable = ", ".join(f"{e['phase_difference']:+.2f}" for e in measured if e["stable"]) or "none"
    fig.suptitle("Fig. 7: two identical bipeds, each pulsing the other's hip flexor at its own touchdown "
                 f"(pulse {amp:+g} for {dur * 1000:.0f} ms, T = {right.period:.3f} s).\n"
                 "Equilibria d* of the PRC map, same-side pulses (B, C black): "
                 f"{describe(maps.get('both'))}; "
                 f"right touchdown -> right hip flexor only (C grey): {describe(maps.get('right'))}\n"
                 f"Pair engine (D): stable relation(s) {stable}", fontsize=10)
    _write_json(path.with_suffix(".json"), {
        "params": _params_record(params),
        "pulse": {"amplitude": float(amp), "duration": float(dur), "target": "both"},
        "equilibria": measured,
        "class": classify(measured, runs.settled[0], runs.fell[0]),
        "runs": [{"start": float(st), "initial": _num(runs.initial[0, j]), "final": _num(runs.final[0, j]),
                  "settled": bool(runs.settled[0, j]), "fell": bool(runs.fell[0, j])}
                 for j, st in enumerate(runs.starts)],
        "coupled_s": float(coupled),
        "prc_equilibria": {key: [{"phase_difference": round(float(wrap_half(e.phase_difference)), 4),
                                  "stable": bool(e.stable), "neutral": bool(e.neutral),
                                  "slope": round(float(e.slope), 4)} for e in m.equilibria]
                           for key, m in maps.items()},
    })
    return _save(fig, path)


def wrap_half(d: float) -> float:
    """A phase difference (cycles) wrapped to [-0.5, 0.5)."""
    return (float(d) + 0.5) % 1.0 - 0.5


def _num(value: float) -> float | None:
    return None if not np.isfinite(value) else round(float(value), 4)


def _params_record(params: BipedParams) -> dict[str, Any]:
    """The params of a figure as JSON: the preset's name (or ``"custom"``) and every value."""
    import dataclasses

    name = next((k for k, v in PRESETS.items() if v == params), "custom")
    return {"preset": name, "values": dataclasses.asdict(params)}


def _write_json(path: Path, data: dict[str, Any], indent: int | None = 1) -> Path:
    """``data`` as JSON at ``path``, written whole or not at all (a temporary file renamed)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(data, indent=indent, sort_keys=False) + "\n")
    tmp.replace(path)
    return path


# --------------------------------------------------------------------------- fig7map

FIG7MAP_COLORS = {"in-phase only": "#1a9850", "in- and anti-phase": "#fee08b", "other": "#fc8d59",
                  "unsettled": "#bdbdbd", "fall": "#d73027"}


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
    fig = _new_figure("fig7map")
    gs = fig.add_gridspec(len(sets), len(targets), left=0.07, right=0.98, top=0.86, bottom=0.1,
                          wspace=0.15, hspace=0.35)
    classes = list(PULSE_CLASSES)
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch, Rectangle

    cmap = ListedColormap([FIG7MAP_COLORS[c] for c in classes])
    for row, (name, _) in enumerate(sets):
        cells = maps[name]["cells"]
        for col, target in enumerate(targets):
            ax = fig.add_subplot(gs[row, col])
            grid = np.zeros((len(amplitudes), len(durations)))
            for cell in cells:
                if cell["target"] != target:
                    continue
                i, j = amplitudes.index(cell["amplitude"]), durations.index(cell["duration"])
                grid[i, j] = classes.index(cell["class"])
                stable = [e["phase_difference"] for e in cell["equilibria"] if e["stable"]]
                text = " / ".join(f"{abs(d):.2f}" for d in stable) or "-"
                ax.text(j, i, text, ha="center", va="center", fontsize=6.5)
            ax.imshow(grid, cmap=cmap, vmin=-0.5, vmax=len(classes) - 0.5, aspect="auto", origin="upper")
            if PULSE_AMPLITUDE in amplitudes and PULSE_DURATION in durations and target == "both":
                corner = (durations.index(PULSE_DURATION) - 0.5, amplitudes.index(PULSE_AMPLITUDE) - 0.5)
                ax.add_patch(Rectangle(corner, 1, 1, fill=False, lw=2.5, ec="k"))
            ax.set_xticks(range(len(durations)), [f"{d * 1000:.0f}" for d in durations], fontsize=7)
            ax.set_yticks(range(len(amplitudes)), [f"{a:+g}" for a in amplitudes], fontsize=7)
            ax.set_xlabel("pulse duration (ms)", fontsize=9)
            ax.set_ylabel("pulse amplitude", fontsize=9)
            where = "right and left touchdowns -> same-side hip flexor" if target == "both" else \
                "right touchdowns -> right hip flexor only"
            ax.set_title(f"{name}: {where}", fontsize=9, loc="left")
    fig.legend(handles=[Patch(color=FIG7MAP_COLORS[c], label=c) for c in classes], loc="lower center",
               ncol=len(classes), fontsize=8, frameon=False)
    fig.suptitle("Fig. 7 map: stable phase relations of two identical bipeds pulsing each other (pair env "
                 f"engine, starts {', '.join(f'{s:g}' for s in starts)} cycles apart, "
                 f"{coupled:g} s coupled).\n"
                 "Cell text: the stable phase differences reached (cycles); black box: the pair env's "
                 f"default pulse ({PULSE_AMPLITUDE:+g} for {PULSE_DURATION * 1000:.0f} ms)", fontsize=10)
    _write_json(path.with_suffix(".json"), {
        "default_pulse": {"amplitude": PULSE_AMPLITUDE, "duration": PULSE_DURATION, "target": "both"},
        "maps": {name: {"params": _params_record(p), **maps[name]} for name, p in sets}},
        indent=None)  # 192 cells x 7 runs: one line
    return _save(fig, path)


# --------------------------------------------------------------------------- walk-run

GAIT_MARKERS = {"walk": "o", "run": "^", "stand": "s", "fall": "X"}


def _walkrun(params: BipedParams, path: Path, quick: bool) -> Path:
    if quick:
        values: Sequence[float] = (5.5, 6.5, 7.25, 7.75)
        hold = 3.0
    else:
        # Finer steps around the transition (u0 ~ 7 for the 1991 gains).
        grid = {*np.round(np.arange(4.0, 8.51, 0.25), 2), *np.round(np.arange(6.6, 7.41, 0.1), 2)}
        values = tuple(float(v) for v in sorted(grid))
        hold = 10.0
    res = u0_sweep(params, values, hold=hold)
    write_numbers(path, {"figure": "walkrun", "quick": quick, "hold": hold, "segments": [
        {"u0": seg.u0, "direction": seg.direction, "gait": seg.gait, "speed": _number(seg.speed),
         "period": _number(seg.period), "stride_length": _number(seg.stride_length)}
        for seg in res.segments]})

    fig = _new_figure("walkrun")
    gs = fig.add_gridspec(1, 3, width_ratios=[1.0, 1.0, 1.4], left=0.05, right=0.95, top=0.84, bottom=0.13,
                          wspace=0.32)
    ax_a, ax_b, ax_c = (fig.add_subplot(gs[i]) for i in range(3))
    styles = {"up": ("#c0392b", "-", "u0 up"), "down": ("#2471a3", "--", "u0 down")}
    for direction, (color, ls, label) in styles.items():
        segs = [s for s in res.branch(direction) if s.gait != "fall"]
        if not segs:
            continue
        u = [s.u0 for s in segs]
        ax_a.plot(u, [s.speed for s in segs], ls=ls, color=color, lw=1.3, label=label)
        ax_b.plot(u, [s.flight * 1000.0 for s in segs], ls=ls, color=color, lw=1.3, label=f"flight, {label}")
        ax_b.plot(u, [s.double_support * 100.0 for s in segs], ls=ls, color=color, lw=0.8, alpha=0.5)
        for s in segs:
            ax_a.plot(s.u0, s.speed, GAIT_MARKERS[s.gait], color=color, ms=6,
                      mfc=color if s.gait == "run" else "white")
            ax_b.plot(s.u0, s.flight * 1000.0, GAIT_MARKERS[s.gait], color=color, ms=5,
                      mfc=color if s.gait == "run" else "white")
    for s in res.segments:
        if s.gait == "fall":
            ax_a.plot(s.u0, 0.0, "X", color=FALL_COLOR, ms=9)
            ax_a.annotate(f"fell ({s.direction})", (s.u0, 0.0), xytext=(-4, 6), textcoords="offset points",
                          ha="right", fontsize=7, color=FALL_COLOR)
    from matplotlib.lines import Line2D

    gait_handles = [Line2D([], [], marker=m, ls="", color="0.3", mfc="0.3" if g == "run" else "white",
                           label=g) for g, m in GAIT_MARKERS.items()]
    ax_a.legend(handles=[*ax_a.get_legend_handles_labels()[0], *gait_handles], fontsize=7, frameon=False)
    ax_a.set_xlabel("tonic drive u0", fontsize=9)
    ax_a.set_ylabel("speed (m/s)", fontsize=9)
    ax_a.set_title("A  speed and gait against u0", fontsize=9, loc="left")
    ax_b.axhline(res.flight_min * 1000.0, color="0.4", lw=0.7, ls=":")
    ax_b.set_xlabel("tonic drive u0", fontsize=9)
    ax_b.set_ylabel("longest flight per stride, mean (ms)", fontsize=9)
    ax_b.set_title("B  flight (markers) and double support (faint, % of time)", fontsize=9, loc="left")
    ax_b.legend(fontsize=7, frameon=False)
    ax_u = ax_c.twinx()
    for direction, (color, _, label) in styles.items():
        if direction not in res.time:
            continue
        t, x = res.time[direction], res.hip_x[direction]
        step = max(float(np.median(np.diff(t))), 1e-6)
        win = max(3, int(round(2.0 / step)))
        if len(t) > win:
            # Hann-weighted mean of the hip speed over 2 s: the in-stride ripple averages out.
            kernel = np.hanning(win)
            kernel /= kernel.sum()
            v = np.convolve(np.gradient(x, t), kernel, mode="valid")
            ax_c.plot(t[win // 2:win // 2 + len(v)], v, color=color, lw=1.0,
                      label=f"speed (2 s mean), {label}")
        ax_u.plot(t, res.u0[direction], color=color, lw=0.8, ls=":", alpha=0.8)
    ax_c.set_xlabel("time (s)", fontsize=9)
    ax_c.set_ylabel("speed (m/s)", fontsize=9)
    ax_u.set_ylabel("u0 (dotted)", fontsize=9)
    ax_c.set_title("C  time course of the sweep", fontsize=9, loc="left")
    ax_c.legend(fontsize=7, frameon=False, loc="lower right")
    for ax in (ax_a, ax_b, ax_c, ax_u):
        ax.tick_params(labelsize=7)
    for ax in (ax_a, ax_b, ax_c):
        ax.grid(True, lw=0.3, alpha=0.5)
    up, down = res.transition("up", "run"), res.transition("down", "walk")
    fmt = lambda v: "none" if v is None else f"{v:g}"  # noqa: E731
    fig.suptitle(f"Walk-run transition (Taga 1991): u0 held {hold:g} s per value, up then down. "
                 f"walk -> run going up at u0 = {fmt(up)}, run -> walk going down at u0 = {fmt(down)} "
                 f"(run: flight > {res.flight_min * 1000:.0f} ms in most strides)", fontsize=10)
    return _save(fig, path)


def _fig8(params: BipedParams, path: Path, quick: bool) -> Path:
    # The pair uses the claim parameters its coupler was tuned for (agents.analytic_coupler).
    del params
    from .fig8 import plot_fig8

    path.parent.mkdir(parents=True, exist_ok=True)
    return plot_fig8(path, duration=12.0 if quick else 40.0)


_BUILDERS = {"fig3": _fig3, "fig4": _fig4, "fig5": _fig5, "fig7": _fig7, "fig8": _fig8,
             "walkrun": _walkrun, "fig7map": _fig7map}
_DISTRIBUTED = ("fig4", "fig7")
"""Figures whose builders take a ``TaskRunner`` (their batched runs can go to Ray)."""


def reproduce(figure: str, out_dir: str | Path, *, params: BipedParams = NOMINAL, quick: bool = False,
              progress: bool = True, tasks: TaskRunner = LOCAL) -> list[Path]:
    """Recompute a seed-paper figure and write it as ``<out_dir>/<figure>.png``.

    Args:
        figure: one of ``FIGURES`` (``fig3``, ``fig4``, ``fig5``, ``fig7``, ``fig8``,
            ``walkrun``) or ``"all"``. ``fig8`` (the pair) uses the coupler's parameters.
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
