"""Drawing of the walk-run sweep of Taga (1991): u0 stepped up and back down."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .canvas import new_figure
from .figures import FALL_COLOR
from .results import WalkRunSweep

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

GAIT_MARKERS = {"walk": "o", "run": "^", "stand": "s", "fall": "X"}
"""Marker of each gait class."""
BRANCH_STYLES = {"up": ("#c0392b", "-", "u0 up"), "down": ("#2471a3", "--", "u0 down")}
"""Colour, line style and label of each sweep direction."""


def draw_walkrun(res: WalkRunSweep, hold: float) -> Figure:
    """(A) speed and gait against u0, (B) flight and double support against u0, (C) the
    time course; u0 was held ``hold`` s per value."""
    fig = new_figure("walkrun")
    gs = fig.add_gridspec(1, 3, width_ratios=[1.0, 1.0, 1.4], left=0.05, right=0.95, top=0.84, bottom=0.13,
                          wspace=0.32)
    ax_a, ax_b, ax_c = (fig.add_subplot(gs[i]) for i in range(3))
    _gait_against_u0(ax_a, ax_b, res)
    ax_u = _time_course(ax_c, res)
    for ax in (ax_a, ax_b, ax_c, ax_u):
        ax.tick_params(labelsize=7)
    for ax in (ax_a, ax_b, ax_c):
        ax.grid(True, lw=0.3, alpha=0.5)
    up, down = res.transition("up", "run"), res.transition("down", "walk")
    fmt = lambda v: "none" if v is None else f"{v:g}"  # noqa: E731
    fig.suptitle(f"Walk-run transition (Taga 1991): u0 held {hold:g} s per value, up then down. "
                 f"walk -> run going up at u0 = {fmt(up)}, run -> walk going down at u0 = {fmt(down)} "
                 f"(run: flight > {res.flight_min * 1000:.0f} ms in most strides)", fontsize=10)
    return fig


def _gait_against_u0(ax_a: Axes, ax_b: Axes, res: WalkRunSweep) -> None:
    """Panels A (speed, gait markers, falls) and B (flight, double support) against u0."""
    from matplotlib.lines import Line2D

    for direction, (color, ls, label) in BRANCH_STYLES.items():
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


def _time_course(ax: Axes, res: WalkRunSweep) -> Axes:
    """Panel C: the hip speed (2 s mean) and u0 (dotted, on a twin axis, returned)."""
    ax_u = ax.twinx()
    for direction, (color, _, label) in BRANCH_STYLES.items():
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
            ax.plot(t[win // 2:win // 2 + len(v)], v, color=color, lw=1.0, label=f"speed (2 s mean), {label}")
        ax_u.plot(t, res.u0[direction], color=color, lw=0.8, ls=":", alpha=0.8)
    ax.set_xlabel("time (s)", fontsize=9)
    ax.set_ylabel("speed (m/s)", fontsize=9)
    ax_u.set_ylabel("u0 (dotted)", fontsize=9)
    ax.set_title("C  time course of the sweep", fontsize=9, loc="left")
    ax.legend(fontsize=7, frameon=False, loc="lower right")
    return ax_u
