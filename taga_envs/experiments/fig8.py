"""The runs of the seed paper's Fig. 8: two slightly different bipeds in ``taga_pair_v0``,
A without interaction, B with touchdown pulses and the equation (5) higher centers
(``agents.analytic_coupler``), and the figure's numbers for ``fig8.json``."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from agents.analytic_coupler import make_contender

from .. import pair_v0
from ..analysis.sync import touchdown_phase_difference
from ..envs.core import CONTROL_DT
from ..envs.pair import AGENTS
from ..render.canvas import save_png
from ..render.fig8 import PairWalk, draw_fig8
from .numbers import params_record, write_json

PANELS = (("no_coupling", "A  no interaction"), ("pulse+eq5", "B  pulse + equation (5)"))
"""Contender (``agents.analytic_coupler.CONTENDERS``) and title of each panel."""
DURATION, QUICK_DURATION = 40.0, 12.0
"""Simulated time of each run (s): the figure, and ``--quick``."""


def record_walk(contender: str, duration: float, seed: int) -> PairWalk:
    """One episode of ``contender`` for ``duration`` s from ``reset(seed=seed)``, both
    bipeds' states every control step."""
    kwargs, policy = make_contender(contender)
    env = pair_v0.parallel_env(**kwargs, max_cycles=int(round(duration / CONTROL_DT)))
    obs, _ = env.reset(seed=seed)
    unwrapped = env.unwrapped
    states, times = [], []
    done = False
    while not done:
        obs, _, terms, truncs, infos = env.step(policy.act(obs))
        states.append(unwrapped.sim.batch.state_matrix()[:2].copy())
        times.append(infos[AGENTS[0]]["time"])
        done = any(terms.values()) or any(truncs.values())
    right = (unwrapped.touchdowns(AGENTS[0], "right"), unwrapped.touchdowns(AGENTS[1], "right"))
    bodies = (unwrapped.params[0].body, unwrapped.params[1].body)
    return PairWalk(time=np.asarray(times), states=np.asarray(states), right=right, bodies=bodies)


def walk_numbers(contender: str, label: str, walk: PairWalk) -> dict[str, Any]:
    """One panel's numbers: the right touchdowns of both bipeds, their phase difference
    per stride of biped_0 (cycles, > 0: biped_1 later) and the hip gap x_1 - x_0 (m)."""
    times, dphi = touchdown_phase_difference(walk.right[0][:, 0], walk.right[1][:, 0])
    gap = walk.hip_gap()
    kwargs, _ = make_contender(contender)
    return {"contender": contender, "label": label, "pulse": bool(kwargs.get("pulse", True)),
            "steps": int(len(walk.time)), "end_time": float(walk.time[-1]),
            "right_touchdowns": {agent: walk.right[k].tolist() for k, agent in enumerate(AGENTS)},
            "phase_difference": {"times": times.tolist(), "dphi": dphi.tolist()},
            "hip_gap": {"final": float(gap[-1]), "min": float(gap.min()), "max": float(gap.max())}}


def fig8(path: Path, *, quick: bool = False, seed: int = 0, every: float = 1.0) -> Path:
    """Run both panels, write ``path`` (PNG) and ``fig8.json`` beside it; return ``path``."""
    duration = QUICK_DURATION if quick else DURATION
    walks = [(contender, label, record_walk(contender, duration, seed)) for contender, label in PANELS]
    kwargs, _ = make_contender(PANELS[0][0])
    write_json(path.with_suffix(".json"), {
        "figure": "fig8", "quick": quick, "duration": duration, "seed": seed,
        "params": params_record(kwargs["params"]),
        "panels": [walk_numbers(contender, label, walk) for contender, label, walk in walks]})
    return save_png(draw_fig8([(label, walk) for _, label, walk in walks], every), path)
