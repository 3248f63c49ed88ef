"""Panels shared by the paper's figures: a stick figure walking over its terrain, and
the stride length and duration of the right leg against time."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .figures import (
    FALL_COLOR,
    GROUND_COLOR,
    LEFT_COLOR,
    PUSH_COLOR,
    RIGHT_COLOR,
    stick_points_from_state,
    trace_indices,
)

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from ..model import Trajectory


def draw_sticks(ax: Axes, trajectory: Trajectory, t0: float, t1: float, every: float,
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


def draw_strides(ax: Axes, trajectory: Trajectory, t_range: tuple[float, float] | None = None) -> None:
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
