"""The seed paper's Fig. 8: two bipeds walking without and with interaction.

A: no interaction (the mismatched bipeds drift apart); B: touchdown pulses plus the
equation (5) higher centers (they lock in phase, side by side). Each panel: stick
figures of both bipeds every 1.0 s, stride length and stride duration of both, and the
distance between their hips.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .figures import stick_points_from_state

COLORS = ("#1f3b73", "#d9730d")


def _record(contender: str, duration: float, seed: int) -> dict[str, Any]:
    from agents.analytic_coupler import make_contender
    from taga_envs import pair_v0

    kwargs, policy = make_contender(contender)
    env = pair_v0.parallel_env(**kwargs, max_cycles=int(round(duration / 0.02)))
    obs, _ = env.reset(seed=seed)
    unwrapped = env.unwrapped
    states, times = [], []
    done = False
    while not done:
        obs, _, terms, truncs, infos = env.step(policy.act(obs))
        states.append(unwrapped.sim.batch.state_matrix()[:2].copy())
        times.append(infos["biped_0"]["time"])
        done = any(terms.values()) or any(truncs.values())
    right = [unwrapped.touchdowns(a, "right") for a in ("biped_0", "biped_1")]
    lengths = [unwrapped.sim.batch.params_list[i].body for i in range(2)]
    return {"states": np.asarray(states), "time": np.asarray(times), "right": right, "bodies": lengths}


def _hip_gap(record: dict[str, Any]) -> np.ndarray:
    return record["states"][:, 1, 0] - record["states"][:, 0, 0]


def _panel(fig: Figure, grid: Any, record: dict[str, Any], label: str, every: float) -> None:
    ax = fig.add_subplot(grid[0])
    times, states = record["time"], record["states"]
    picks = np.unique(np.searchsorted(times, np.arange(times[0], times[-1], every)))
    for k in (0, 1):
        body = record["bodies"][k]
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
    gap_ax.plot(times, _hip_gap(record), color="0.2")
    gap_ax.set_ylabel("hip x1 - x0 (m)")
    gap_ax.grid(alpha=0.3)
    for k in (0, 1):
        td = record["right"][k]
        if len(td) > 1:
            length_ax.plot(td[1:, 0], np.diff(td[:, 1]), "o-", ms=3, color=COLORS[k], label=f"biped_{k}")
            period_ax.plot(td[1:, 0], np.diff(td[:, 0]), "o-", ms=3, color=COLORS[k])
    length_ax.set_ylabel("stride (m)")
    period_ax.set_ylabel("duration (s)")
    gap_ax.set_xlabel("time (s)")
    length_ax.legend(loc="lower right", fontsize=8)
    for ax_ in (length_ax, period_ax):
        ax_.grid(alpha=0.3)


def plot_fig8(path: str | Path, *, duration: float = 40.0, seed: int = 0, every: float = 1.0) -> Path:
    """Write Fig. 8 (A: no interaction, B: pulse + equation (5)) to ``path`` (PNG)."""
    path = Path(path)
    fig = Figure(figsize=(14.0, 11.0), dpi=100)
    FigureCanvasAgg(fig)
    outer = fig.add_gridspec(2, 1, hspace=0.35)
    for row, (contender, label) in enumerate((("no_coupling", "A  no interaction"),
                                               ("pulse+eq5", "B  pulse + equation (5)"))):
        grid = outer[row].subgridspec(4, 1, height_ratios=[1.4, 1, 1, 1], hspace=0.6)
        _panel(fig, grid, _record(contender, duration, seed), label, every)
    fig.suptitle("Two bipeds with slightly different parameters (seed paper Fig. 8)", fontsize=11)
    fig.savefig(path)
    return path
