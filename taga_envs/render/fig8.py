"""Drawing of the seed paper's Fig. 8: two bipeds walking without and with interaction.

A: no interaction (the mismatched bipeds drift apart); B: touchdown pulses plus the
equation (5) higher centers (they lock in phase, side by side). Each panel: stick
figures of both bipeds every 1.0 s, stride length and stride duration of both, and the
distance between their hips. The runs themselves are made by ``experiments.fig8``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .canvas import new_figure
from .figures import stick_points_from_state

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from ..model import BodyParams

COLORS = ("#1f3b73", "#d9730d")
"""Line colour of biped_0 and biped_1."""


@dataclass(frozen=True)
class PairWalk:
    """Two bipeds recorded every control step (``S`` steps).

    Attributes:
        time: ``(S,)`` episode time after each step (s).
        states: ``(S, 2, 36)`` both bipeds' state matrices (rows of ``model.layout``).
        right: per biped the ``(k, 2)`` right touchdowns: time (s), ankle x (m).
        bodies: per biped its body (link lengths for the stick figures).
    """

    time: np.ndarray
    states: np.ndarray
    right: tuple[np.ndarray, np.ndarray]
    bodies: tuple[BodyParams, BodyParams]

    def hip_gap(self) -> np.ndarray:
        """``(S,)`` hip x of biped_1 minus hip x of biped_0 (m)."""
        return self.states[:, 1, 0] - self.states[:, 0, 0]


def draw_fig8(panels: Sequence[tuple[str, PairWalk]], every: float = 1.0) -> Figure:
    """Fig. 8: one panel per ``(title, walk)``, stick figures every ``every`` s."""
    fig = new_figure("fig8")
    outer = fig.add_gridspec(len(panels), 1, hspace=0.35)
    for row, (label, walk) in enumerate(panels):
        grid = outer[row].subgridspec(4, 1, height_ratios=[1.4, 1, 1, 1], hspace=0.6)
        _panel(fig, grid, walk, label, every)
    fig.suptitle("Two bipeds with slightly different parameters (seed paper Fig. 8)", fontsize=11)
    return fig


def _panel(fig: Figure, grid: Any, walk: PairWalk, label: str, every: float) -> None:
    """Sticks of both bipeds (biped_0 drawn above), stride lengths, durations, hip gap."""
    ax = fig.add_subplot(grid[0])
    times, states = walk.time, walk.states
    picks = np.unique(np.searchsorted(times, np.arange(times[0], times[-1], every)))
    for k in (0, 1):
        body = walk.bodies[k]
        for i in picks:
            pts = stick_points_from_state(states[i, k], body.thigh_length, body.shank_length)
            ax.plot(pts[:, 0], pts[:, 1] + 1.3 * (1 - k), color=COLORS[k], lw=0.9)
    ax.set_aspect("equal")
    ax.set_yticks([])
    ax.set_title(f"{label}", loc="left", fontsize=10)
    ax.set_xlabel("x (m)")
    length_ax = fig.add_subplot(grid[1])
    period_ax = fig.add_subplot(grid[2], sharex=length_ax)
    gap_ax = fig.add_subplot(grid[3], sharex=length_ax)
    gap_ax.plot(times, walk.hip_gap(), color="0.2")
    gap_ax.set_ylabel("hip x1 - x0 (m)")
    gap_ax.grid(alpha=0.3)
    for k in (0, 1):
        td = walk.right[k]
        if len(td) > 1:
            length_ax.plot(td[1:, 0], np.diff(td[:, 1]), "o-", ms=3, color=COLORS[k], label=f"biped_{k}")
            period_ax.plot(td[1:, 0], np.diff(td[:, 0]), "o-", ms=3, color=COLORS[k])
    length_ax.set_ylabel("stride (m)")
    period_ax.set_ylabel("duration (s)")
    gap_ax.set_xlabel("time (s)")
    length_ax.legend(loc="lower right", fontsize=8)
    for ax_ in (length_ax, period_ax):
        ax_.grid(alpha=0.3)
