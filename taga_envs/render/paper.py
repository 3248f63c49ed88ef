"""Drawing of the seed paper's Figs. 3, 4 and 5 from runs already made.

Each ``draw_*`` takes the trajectories or phase curves ``experiments.reproduce``
computed and returns the finished ``Figure`` (sizes: ``canvas.FIGURE_SIZES``); nothing
here runs a simulation.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from .canvas import PTC_GREY, new_figure, panel_label, shade_double_support
from .figures import PUSH_COLOR, RIGHT_COLOR, plot_neurons
from .panels import draw_sticks, draw_strides
from .results import PushCurve

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..model import Trajectory


# --------------------------------------------------------------------------- fig3

def draw_fig3(run: Trajectory, window: tuple[float, float], *, push_start: float, force: float,
              duration: float, old_phase: float, period: float) -> Figure:
    """Fig. 3: (A) stick figure every 0.1 s over ``window`` (s), (B) the neuron inner
    states, (C) strides of ``run``, pushed ``force`` N for ``duration`` s at
    ``push_start`` s (old phase ``old_phase`` of a stride of ``period`` s)."""
    fig = new_figure("fig3")
    gs = fig.add_gridspec(3, 1, height_ratios=[0.8, 2.2, 1.0], left=0.1, right=0.92, top=0.93, bottom=0.06,
                          hspace=0.25)
    ax_a, ax_b, ax_c = fig.add_subplot(gs[0]), fig.add_subplot(gs[1]), fig.add_subplot(gs[2])
    draw_sticks(ax_a, run, *window, every=0.1)
    plot_neurons(run, ax_b)
    ax_b.set_xlim(*window)
    draw_strides(ax_c, run)
    for ax, letter in ((ax_a, "A"), (ax_b, "B"), (ax_c, "C")):
        panel_label(ax, letter)
    status = f"fell at {run.fall_time:.2f} s" if run.fell else "recovered"
    fig.suptitle(f"Fig. 3: {force:.0f} N forward push on the head for {duration:g} s "
                 f"at t = {push_start:.2f} s "
                 f"(old phase {old_phase:g}, T = {period:.3f} s): {status}. "
                 "A stick figure every 0.1 s, B neuron inner states u_i, C strides", fontsize=10)
    return fig


# --------------------------------------------------------------------------- fig4

def draw_fig4(curves: Sequence[PushCurve]) -> Figure:
    """Fig. 4: (A) the method on the last (strongest) push, (B) new phase against old
    phase of every curve, (C) the same as the shift sigma = new - old phase."""
    fig = new_figure("fig4")
    gs = fig.add_gridspec(1, 3, width_ratios=[1.3, 1.0, 1.0], left=0.05, right=0.99, top=0.86, bottom=0.12,
                          wspace=0.25)
    ax_a, ax_b, ax_c = (fig.add_subplot(gs[i]) for i in range(3))
    _fig4_method(ax_a, curves[-1])
    _fig4_transition_curves(ax_b, curves)
    _fig4_shifts(ax_c, curves)
    for ax in (ax_b, ax_c):
        ax.grid(True, lw=0.3, alpha=0.5)
        ax.tick_params(labelsize=7)
    summary = "; ".join(
        f"{r.force:.0f} N: shift {np.nanmin(r.shift):+.3f} to {np.nanmax(r.shift):+.3f}" if (~r.fell).any()
        else f"{r.force:.0f} N: fell at every phase" for r in curves)
    fig.suptitle(f"Fig. 4: phase transition curves (T = {curves[-1].period:.3f} s, phase 0 = right "
                 f"touchdown). {summary}", fontsize=10)
    return fig


def _fig4_method(ax: Axes, res: PushCurve) -> None:
    """Panel A: right touchdowns of the reference and of the perturbed run at the
    recovered phase with the largest shift, each touchdown's advance labelled."""
    ok = np.flatnonzero(~res.fell)
    k = int(ok[np.argmax(np.abs(res.shift[ok]))]) if ok.size else 0
    T, t0 = res.period, res.t0
    t_push = t0 + res.old_phase[k] * T
    pert_td = res.perturbed_touchdowns[k]
    lo, hi = t0 - 1.2 * T, t_push + 7.5 * T
    for y, td, color in ((1.0, res.reference_touchdowns, "k"), (0.0, pert_td, RIGHT_COLOR)):
        sel = (td >= lo) & (td <= hi)
        ax.vlines(td[sel], y - 0.3, y + 0.3, color=color, lw=2.0)
        ax.plot([lo, hi], [y, y], color=color, lw=0.6)
    ax.axvspan(t_push, t_push + res.duration, ymin=0.05, ymax=0.45, color=PUSH_COLOR, alpha=0.4, lw=0)
    ax.annotate(f"push at old phase {res.old_phase[k]:.2f}", xy=(t_push, -0.35), xytext=(t_push, -0.75),
                color=PUSH_COLOR, fontsize=8, ha="center",
                arrowprops=dict(arrowstyle="-|>", color=PUSH_COLOR))
    pert_after = pert_td[pert_td > t_push + res.duration]
    last_label = -np.inf
    for i, (tp, a) in enumerate(zip(pert_after, res.advances[k], strict=False)):
        if tp > hi:
            break
        if tp - last_label < 0.3 * T:  # a foot bouncing at touchdown: label the first contact only
            continue
        last_label = tp
        ax.text(tp, -0.38, f"$\\sigma_{{{i + 1}}}$={a:+.3f}", fontsize=7, ha="center", va="top",
                color=RIGHT_COLOR, rotation=90)
    ax.set_yticks([0.0, 1.0], ["perturbed", "reference"], fontsize=8)
    ax.set_ylim(-1.1, 1.5)
    ax.set_xlim(lo, hi)
    ax.set_xlabel("time (s); bars: right touchdowns", fontsize=8)
    ax.set_title(f"A  method ({res.force:.0f} N): the advance $\\sigma_i$ of the i-th touchdown converges "
                 f"to $\\sigma$ = {res.shift[k]:+.3f};\nnew phase $\\phi' = \\phi + \\sigma$",
                 fontsize=9, loc="left")
    ax.tick_params(labelsize=7)


def _fig4_transition_curves(ax: Axes, curves: Sequence[PushCurve]) -> None:
    """Panel B: the PTCs against the identity line (x: phases where the biped fell)."""
    shade_double_support(ax, curves[0].double_support)
    ax.plot([0, 1], [0, 1], color="0.3", lw=0.8, ls=":", label="identity (no effect)")
    for r, color in zip(curves, ("k", PTC_GREY), strict=True):
        live = ~r.fell
        ax.plot(r.old_phase[live], r.new_phase[live], "o-", color=color, ms=4, lw=1.4,
                label=f"{r.force:.0f} N, {r.duration:g} s")
        if r.fell.any():
            ax.plot(r.old_phase[r.fell], r.old_phase[r.fell], "x", color=color, ms=8, mew=2.0,
                    label=f"{r.force:.0f} N: fell ({int(r.fell.sum())}/{len(r.fell)} phases)")
    ax.set_xlim(0.0, 1.0)
    ax.set_ylim(-0.1, 1.1)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("old phase $\\phi$", fontsize=9)
    ax.set_ylabel("new phase $\\phi'$", fontsize=9)
    ax.legend(fontsize=7, loc="upper left", frameon=False)
    ax.set_title("B  phase transition curves, forward push on the head", fontsize=9, loc="left")


def _fig4_shifts(ax: Axes, curves: Sequence[PushCurve]) -> None:
    """Panel C: the shift sigma = phi' - phi (the PTC's distance from the identity)."""
    shade_double_support(ax, curves[0].double_support)
    ax.axhline(0.0, color="0.3", lw=0.8, ls=":")
    for r, color in zip(curves, ("k", PTC_GREY), strict=True):
        live = ~r.fell
        ax.plot(r.old_phase[live], r.shift[live], "o-", color=color, ms=4, lw=1.4, label=f"{r.force:.0f} N")
        if r.fell.any():
            ax.plot(r.old_phase[r.fell], np.zeros(int(r.fell.sum())), "x", color=color, ms=8, mew=2.0)
    ax.set_xlim(0.0, 1.0)
    ax.set_xlabel("old phase $\\phi$", fontsize=9)
    ax.set_ylabel("$\\sigma = \\phi' - \\phi$ (cycles; > 0 advance, < 0 delay)", fontsize=9)
    ax.set_title("C  phase shift (x: fell)", fontsize=9, loc="left")
    ax.legend(fontsize=7, loc="best", frameon=False)


# --------------------------------------------------------------------------- fig5

def draw_fig5(runs: Sequence[Trajectory], panels: Sequence[tuple[str, str]], duration: float,
              terrain_start: float) -> Figure:
    """Fig. 5: per run (each on its own terrain) a stick figure every 0.2 s over a shared
    x range and its strides; ``panels`` gives each run's letter and title."""
    x_end = max(float(np.max(r.hip_x)) for r in runs) + 0.8
    x_range = (-0.6, x_end)
    ratios: list[float] = []
    for run in runs:  # row heights from each terrain's relief (equal aspect, shared x range)
        relief = float(np.ptp(run.terrain.height(np.linspace(*x_range, 400)))) + 1.35
        ratios += [relief / (x_range[1] - x_range[0]) * 14.0, 0.3, 0.9, 0.4]
    fig = new_figure("fig5")
    gs = fig.add_gridspec(4 * len(runs), 1, height_ratios=ratios, left=0.07, right=0.93, top=0.965,
                          bottom=0.03, hspace=0.0)
    for k, ((letter, title), run) in enumerate(zip(panels, runs, strict=True)):
        ax_s = fig.add_subplot(gs[4 * k])
        ax_t = fig.add_subplot(gs[4 * k + 2])
        draw_sticks(ax_s, run, 0.0, duration, every=0.2, x_range=x_range)
        draw_strides(ax_t, run, (0.0, duration))
        status = f"fell at {run.fall_time:.1f} s" if run.fell else f"walked {duration:g} s"
        ax_s.set_title(f"{letter}  {title}: {status}", fontsize=9, loc="left")
    fig.suptitle(f"Fig. 5: walking over uneven terrain (stick figure every 0.2 s; terrain changes at "
                 f"x = {terrain_start:g} m, after steady walking on flat ground; stride length and duration "
                 "of the right leg)", fontsize=10)
    return fig


__all__ = ["draw_fig3", "draw_fig4", "draw_fig5"]
