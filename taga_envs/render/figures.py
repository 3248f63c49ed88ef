"""Static figures of a simulated walk, laid out like the seed paper's Fig. 3.

``plot_walk`` writes a PNG: on top the stick figure traced every ``every`` seconds on
the terrain profile (Fig. 3A), below it stride length and stride duration against time
(Fig. 3C). ``plot_neurons`` draws the neuron inner states u_i on a given axes (Fig. 3B).

Everything is drawn on an explicit ``matplotlib.figure.Figure`` with the Agg canvas, so
no pyplot global state is touched and no display is needed. Units: x, y in m, time in
s, angles in rad, forces in N.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .files import atomic_path

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from taga_envs.model import Trajectory

RIGHT_COLOR = "#1b2a49"
"""Right leg: dark navy, solid."""
LEFT_COLOR = "#e07b24"
"""Left leg: orange, dashed."""
PUSH_COLOR = "#d62728"
FALL_COLOR = "#7a0000"
GROUND_COLOR = "#8c6d46"

NEURON_NAMES = (
    "hip F R", "hip E R", "hip F L", "hip E L",
    "knee F R", "knee E R", "knee F L", "knee E L",
    "ankle F R", "ankle E R", "ankle F L", "ankle E L",
)
"""Neurons 1..12 in the order of docs/model.md (F flexor, E extensor, R/L leg)."""


# --------------------------------------------------------------------------- kinematics

def stick_points_from_state(state_row: np.ndarray, l1: float, l2: float) -> np.ndarray:
    """Stick-figure joints from state rows (forward kinematics, pure function).

    Args:
        state_row: a state vector ``(36,)`` (or a stack ``(..., 36)``): cols 0, 1 the hip
            x, y (m); 2..5 the thigh right, shank right, thigh left, shank left angles
            (rad, the convention of docs/model.md: distal end at proximal + l (cos a, -sin a)).
        l1: thigh length (m).
        l2: shank length (m).

    Returns:
        ``(5, 2)`` (or ``(..., 5, 2)``) positions in m: right ankle, right knee, hip,
        left knee, left ankle.
    """
    s = np.asarray(state_row, dtype=np.float64)
    hip = s[..., 0:2]
    tr, sr, tl, sl = s[..., 2], s[..., 3], s[..., 4], s[..., 5]

    def link(angle: np.ndarray, length: float) -> np.ndarray:
        return length * np.stack([np.cos(angle), -np.sin(angle)], axis=-1)

    knee_r = hip + link(tr, l1)
    ankle_r = knee_r + link(sr, l2)
    knee_l = hip + link(tl, l1)
    ankle_l = knee_l + link(sl, l2)
    return np.stack([ankle_r, knee_r, hip, knee_l, ankle_l], axis=-2)


def stick_points(trajectory: Trajectory, index: int) -> np.ndarray:
    """Joints ``(5, 2)`` (m) of recorded sample ``index``: right ankle, right knee, hip,
    left knee, left ankle."""
    body = trajectory.params.body
    return stick_points_from_state(trajectory.state[index], body.thigh_length, body.shank_length)


def trace_indices(time: np.ndarray, every: float) -> np.ndarray:
    """Indices of the recorded samples nearest to 0, ``every``, 2 ``every``, ... (s),
    always including the last sample."""
    if not (isinstance(every, (int, float)) and math.isfinite(every) and every > 0):
        raise ValueError(f"every must be a positive number of seconds, got {every!r}")
    time = np.asarray(time, dtype=np.float64)
    if len(time) == 0:
        return np.zeros(0, dtype=np.int64)
    targets = np.arange(time[0], time[-1] + 1e-9, every)
    idx = np.clip(np.searchsorted(time, targets), 0, len(time) - 1)
    prev = np.clip(idx - 1, 0, len(time) - 1)
    closer = np.abs(time[prev] - targets) < np.abs(time[idx] - targets)
    idx = np.where(closer, prev, idx)
    return np.unique(np.append(idx, len(time) - 1))


# --------------------------------------------------------------------------- layout

def _new_figure(figsize: tuple[float, float], dpi: float):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


def _default_title(trajectory: Trajectory) -> str:
    terrain = repr(trajectory.terrain)
    terrain = terrain if len(terrain) <= 60 else terrain[:57] + "..."
    parts = [f"Taga biped, {trajectory.duration:.1f} s on {terrain}"]
    for p in trajectory.pushes:
        parts.append(f"push {p.force_x:+.0f} N for {p.duration:g} s at {p.start:g} s")
    m = trajectory.metrics()
    if trajectory.fell:
        parts.append(f"FELL at {trajectory.fall_time:.2f} s")
    elif m.period is not None:
        parts.append(f"period {m.period:.3f} s, stride {m.stride_length:.3f} m, speed {m.speed:.2f} m/s")
    return "  |  ".join(parts)


def _sample_at(trajectory: Trajectory, t: float) -> int:
    return int(np.clip(np.searchsorted(trajectory.time, t), 0, len(trajectory.time) - 1))


# --------------------------------------------------------------------------- panels

def _draw_walk_rows(axes: Sequence[Axes], trajectory: Trajectory, sticks: np.ndarray, stick_times: np.ndarray,
                    x_edges: np.ndarray, y_ranges: list[tuple[float, float]]) -> None:
    from matplotlib.collections import LineCollection

    pushes = trajectory.pushes
    in_push = np.zeros(len(stick_times), dtype=bool)
    for p in pushes:
        in_push |= (stick_times >= p.start - 1e-9) & (stick_times <= p.start + p.duration + 1e-9)

    right = sticks[:, 0:3]  # ankle R, knee R, hip
    left = sticks[:, 2:5]  # hip, knee L, ankle L
    hip = sticks[:, 2]
    for k, ax in enumerate(axes):
        x0, x1 = x_edges[k], x_edges[k + 1]
        y0, y1 = y_ranges[k]
        ground_x = np.linspace(x0, x1, 800)
        ground_y = np.asarray(trajectory.terrain.height(ground_x), dtype=np.float64)
        ax.fill_between(ground_x, ground_y, y0 - 1.0, color=GROUND_COLOR, alpha=0.18, lw=0, zorder=0)
        ax.plot(ground_x, ground_y, color=GROUND_COLOR, lw=1.2, zorder=1)

        # Only sticks that touch this strip (plus clipping at the edges).
        lo = sticks[:, :, 0].min(axis=1)
        hi = sticks[:, :, 0].max(axis=1)
        sel = (hi >= x0) & (lo <= x1)
        normal = sel & ~in_push
        pushed = sel & in_push
        ax.add_collection(LineCollection(left[normal], colors=LEFT_COLOR, linewidths=0.8,
                                         linestyles=(0, (3, 1.5)), alpha=0.9, zorder=2))
        ax.add_collection(LineCollection(right[normal], colors=RIGHT_COLOR, linewidths=0.9, zorder=3))
        if pushed.any():
            ax.add_collection(LineCollection(left[pushed], colors=PUSH_COLOR, linewidths=0.8,
                                             linestyles=(0, (3, 1.5)), zorder=4))
            ax.add_collection(LineCollection(right[pushed], colors=PUSH_COLOR, linewidths=1.0, zorder=4))
        ax.plot(hip[sel, 0], hip[sel, 1], ".", color=RIGHT_COLOR, ms=2.0, zorder=5)

        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal", adjustable="box")
        ax.tick_params(labelsize=8)
        ax.set_ylabel("y (m)", fontsize=8)

    # Push arrows: from behind the hip, pointing along the force, at the push start.
    for p in pushes:
        i = _sample_at(trajectory, p.start)
        hx, hy = trajectory.state[i, 0], trajectory.state[i, 1]
        direction = 1.0 if p.force_x >= 0 else -1.0
        k = int(np.clip(np.searchsorted(x_edges, hx) - 1, 0, len(axes) - 1))
        ax = axes[k]
        tip = (hx, hy + 0.13)
        tail = (hx - direction * 0.6, hy + 0.13)
        ax.annotate("", xy=tip, xytext=tail, zorder=6,
                    arrowprops=dict(arrowstyle="-|>", color=PUSH_COLOR, lw=1.8, mutation_scale=12))
        ax.text(tail[0] - direction * 0.05, tail[1], f"{p.force_x:+.0f} N, {p.duration:g} s @ {p.start:g} s",
                color=PUSH_COLOR, fontsize=8, ha="right" if direction > 0 else "left", va="center", zorder=6,
                bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8))

    if trajectory.fell:
        t_fall = trajectory.fall_time if trajectory.fall_time is not None else trajectory.duration
        i = _sample_at(trajectory, t_fall)
        pts = stick_points(trajectory, i)
        k = int(np.clip(np.searchsorted(x_edges, pts[2, 0]) - 1, 0, len(axes) - 1))
        ax = axes[k]
        ax.plot(pts[:3, 0], pts[:3, 1], color=FALL_COLOR, lw=2.2, zorder=7)
        ax.plot(pts[2:, 0], pts[2:, 1], color=FALL_COLOR, lw=1.6, ls="--", zorder=7)
        ax.plot(pts[2, 0], pts[2, 1], "X", color=FALL_COLOR, ms=11, mec="white", mew=0.8, zorder=8)
        ax.annotate(f"fell at {t_fall:.2f} s", xy=(pts[2, 0], pts[2, 1]), xytext=(-10, 6),
                    textcoords="offset points", ha="right", color=FALL_COLOR, fontsize=9,
                    fontweight="bold", zorder=8,
                    bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.85))

    axes[-1].set_xlabel("x (m)", fontsize=8, labelpad=1)


def _mark_events(ax: Axes, trajectory: Trajectory) -> None:
    for p in trajectory.pushes:
        ax.axvspan(p.start, p.start + p.duration, color=PUSH_COLOR, alpha=0.15, lw=0)
        ax.axvline(p.start, color=PUSH_COLOR, lw=1.2, ls="--")
    if trajectory.fell and trajectory.fall_time is not None:
        ax.axvline(trajectory.fall_time, color=FALL_COLOR, lw=1.2, ls=":")


def _draw_strides(ax_len: Axes, ax_dur: Axes, trajectory: Trajectory) -> None:
    ends, durations, lengths = trajectory.strides()
    for ax, values, label, color in ((ax_len, lengths, "stride\nlength (m)", RIGHT_COLOR),
                                     (ax_dur, durations, "stride\nduration (s)", "#2c7f3f")):
        _mark_events(ax, trajectory)
        if len(values):
            ax.plot(ends, values, "o-", color=color, ms=4, lw=1.2)
            lo, hi = float(np.min(values)), float(np.max(values))
            pad = max(0.1 * (hi - lo), 0.05 * max(abs(hi), 1e-3))
            ax.set_ylim(lo - pad, hi + pad)
        else:
            ax.text(0.5, 0.5, "no complete right stride", transform=ax.transAxes,
                    ha="center", va="center", fontsize=9, color="0.4")
        ax.set_ylabel(label, fontsize=8)
        ax.set_xlim(0.0, max(trajectory.duration, 1e-6))
        ax.grid(True, lw=0.4, alpha=0.5)
        ax.tick_params(labelsize=8)
    ax_len.tick_params(labelbottom=False)
    ax_dur.set_xlabel("time (s)  [right-leg strides, plotted at the touchdown that ends them]", fontsize=8)


def plot_neurons(trajectory: Trajectory, ax: Axes, *, spacing: float | None = None) -> Axes:
    """Draw the 12 neuron inner states u_i (dimensionless) against time (s), stacked
    top to bottom as neurons 1..12 (Fig. 3B style), push times and the fall marked.

    ``spacing`` is the vertical offset between traces (default: the largest trace
    range). Returns ``ax``.
    """
    u = np.asarray(trajectory.u, dtype=np.float64)
    t = trajectory.time
    if spacing is None:
        spacing = float(np.max(np.ptp(u, axis=0))) if len(u) else 1.0
        spacing = spacing if spacing > 0 else 1.0
    offsets = -spacing * np.arange(12)
    for i in range(12):
        color = RIGHT_COLOR if NEURON_NAMES[i].endswith("R") else LEFT_COLOR
        ax.plot(t, u[:, i] - np.mean(u[:, i]) + offsets[i], color=color, lw=0.7)
    ax.set_yticks(offsets, [f"u{i + 1} {n}" for i, n in enumerate(NEURON_NAMES)], fontsize=7)
    ax.set_xlim(0.0, max(trajectory.duration, 1e-6))
    ax.set_xlabel("time (s)", fontsize=8)
    _mark_events(ax, trajectory)
    return ax


# --------------------------------------------------------------------------- main figure

def _strip_ranges(trajectory: Trajectory, sticks: np.ndarray, x_min: float, x_max: float, n: int,
                  head_room: float) -> tuple[np.ndarray, list[tuple[float, float]], float]:
    """x edges of ``n`` equal strips, each strip's y range (m), and their common height."""
    edges = np.linspace(x_min, x_max, n + 1)
    lows, highs = [], []
    for k in range(n):
        gx = np.linspace(edges[k], edges[k + 1], 400)
        gy = np.asarray(trajectory.terrain.height(gx), dtype=np.float64)
        pts = sticks[(sticks[:, :, 0] >= edges[k]) & (sticks[:, :, 0] <= edges[k + 1])]
        ys = np.concatenate([gy, pts[:, 1]]) if len(pts) else gy
        lows.append(float(ys.min()) - 0.07)
        highs.append(float(ys.max()) + head_room)
    height = max(h - lo for lo, h in zip(lows, highs, strict=True))
    return edges, [(lo, lo + height) for lo in lows], height


def plot_walk(trajectory: Trajectory, path: str | Path, *, every: float = 0.1, title: str | None = None,
              figsize: tuple[float, float] = (14.0, 7.0), dpi: float = 100.0,
              rows: int | None = None) -> Path:
    """Write a PNG of a walk laid out like the seed paper's Fig. 3A + 3C.

    Top: the stick figure traced every ``every`` s (right leg solid navy, left leg
    dashed orange, sticks during a push red) on the terrain profile, at equal aspect
    (x, y in m), cut into ``rows`` strips of equal length (default: as many as make the
    figure largest); a red arrow at each push start and a dark-red X where it fell.
    Below: stride length (m) and stride duration (s) of the right leg against time (s),
    push intervals shaded, the fall time dotted.

    Args:
        trajectory: a ``Trajectory`` from ``simulate``.
        path: output PNG path (parent folders are created).
        every: time between traced stick figures (s).
        title: figure title; ``None`` gives a summary line, ``""`` none.
        figsize: figure size (in); the PNG is ``round(figsize * dpi)`` pixels.
        dpi: dots per inch.
        rows: number of walk strips (``None``: automatic).

    Returns:
        The path written.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if rows is not None and not (isinstance(rows, int) and rows >= 1):
        raise ValueError(f"rows must be a positive integer, got {rows!r}")
    idx = trace_indices(trajectory.time, every)
    body = trajectory.params.body
    sticks = stick_points_from_state(trajectory.state[idx], body.thigh_length, body.shank_length)
    stick_times = trajectory.time[idx]

    x_min = float(sticks[:, :, 0].min()) - 0.3
    x_max = float(sticks[:, :, 0].max()) + 0.3
    head_room = 0.25 if trajectory.pushes else 0.1

    # Layout in inches, top to bottom.
    fig_w, fig_h = figsize
    left, right = 0.7, 0.2
    top = (0.32 if title != "" else 0.05) + 0.25  # title, legend
    strip_gap = 0.32  # x tick labels between strips
    walk_label = 0.45  # ticks and "x (m)" under the last strip
    panel_gap, bottom = 0.1, 0.5
    min_panel = 0.9
    width = fig_w - left - right
    avail = fig_h - top - walk_label - 2 * min_panel - panel_gap - bottom

    def scale_for(n: int) -> tuple[float, float]:
        _, _, span_y = _strip_ranges(trajectory, sticks, x_min, x_max, n, head_room)
        return min(width * n / (x_max - x_min), (avail - strip_gap * (n - 1)) / (n * span_y)), span_y

    if rows is None:
        rows, best = 1, scale_for(1)[0]
        for n in range(2, 7):
            scale = scale_for(n)[0]
            if scale > best * 1.03:  # fewer strips unless clearly larger
                rows, best = n, scale
    scale, _ = scale_for(rows)
    scale = max(scale, 1e-3)
    edges, ranges, span_y = _strip_ranges(trajectory, sticks, x_min, x_max, rows, head_room)
    strip_w = scale * (x_max - x_min) / rows
    strip_h = scale * span_y
    walk_h = rows * strip_h + (rows - 1) * strip_gap
    panel_h = (fig_h - top - walk_h - walk_label - panel_gap - bottom) / 2

    fig = _new_figure(figsize, dpi)

    def axes_at(x_in: float, y_top_in: float, w_in: float, h_in: float, **kw):
        return fig.add_axes((x_in / fig_w, 1 - (y_top_in + h_in) / fig_h, w_in / fig_w, h_in / fig_h), **kw)

    walk_axes = [axes_at(left, top + k * (strip_h + strip_gap), strip_w, strip_h) for k in range(rows)]
    y_panels = top + walk_h + walk_label
    ax_len = axes_at(left, y_panels, width, panel_h)
    ax_dur = axes_at(left, y_panels + panel_h + panel_gap, width, panel_h, sharex=ax_len)

    _draw_walk_rows(walk_axes, trajectory, sticks, stick_times, edges, ranges)
    _draw_strides(ax_len, ax_dur, trajectory)
    fig.align_ylabels([*walk_axes, ax_len, ax_dur])

    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=RIGHT_COLOR, lw=1.2, label="right leg"),
               Line2D([], [], color=LEFT_COLOR, lw=1.0, ls=(0, (3, 1.5)), label="left leg"),
               Line2D([], [], color=GROUND_COLOR, lw=1.2, label="terrain")]
    if trajectory.pushes:
        handles.append(Line2D([], [], color=PUSH_COLOR, lw=1.2, label="during push"))
    if trajectory.fell:
        handles.append(Line2D([], [], color=FALL_COLOR, marker="X", ls="", label="fall"))
    walk_axes[0].legend(handles=handles, loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=len(handles),
                        fontsize=8, frameon=False, borderaxespad=0.1, handlelength=2.2)
    walk_axes[0].text(1.0, 1.02, f"stick figure every {every:g} s", transform=walk_axes[0].transAxes,
                      ha="right", va="bottom", fontsize=8, color="0.3")

    if title is None:
        title = _default_title(trajectory)
    if title:
        fig.text(left / fig_w, 1 - 0.08 / fig_h, title, fontsize=10, ha="left", va="top")
    with atomic_path(path) as partial:  # Ctrl-C mid-write leaves no truncated PNG
        fig.savefig(partial, dpi=dpi, format="png")
    return path
