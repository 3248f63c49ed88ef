"""``taga-envs compile``: compile (or load from the cache) every numba entry point.

Run it once per machine, container image or cluster node, before anything that must
start fast (CI, Ray workers, a benchmark): every later process loads the machine code
from numba's cache in well under a second. Each stage runs the smallest real workload
that reaches its entry points with the argument types everyday use passes, so the
cache holds exactly the specializations a later run asks for.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np


def _kernel() -> None:
    from .model import NOMINAL, BipedBatch, Irregular

    batch = BipedBatch(NOMINAL, Irregular(seed=0), n=1, dt=2e-4)
    batch.step(1)
    batch.probe()
    batch.record(1, 1)
    batch.terrain_at(np.zeros((1, 3)))


def _single_env() -> None:
    from .envs.biped import TagaBipedEnv

    for mode in ("u0", "u0+gains", "u0+gains+hip"):
        env = TagaBipedEnv(action_mode=mode)
        env.reset(seed=0)
        env.step(np.zeros(env.action_space.shape, np.float32))
        env.close()


def _vector_env() -> None:
    from .envs.vector import TagaBipedVectorEnv

    envs = TagaBipedVectorEnv(2)
    envs.reset(seed=0)
    envs.step(np.zeros(envs.action_space.shape, np.float32))
    envs.close()


def _pair_env() -> None:
    from .envs.pair import TagaPairEnv

    env = TagaPairEnv()
    env.reset(seed=0)
    env.step({agent: np.zeros(env.action_space(agent).shape, np.float32) for agent in env.agents})
    env.close()


STAGES: tuple[tuple[str, Callable[[], None]], ...] = (
    ("physics kernel", _kernel),
    ("TagaBiped-v0", _single_env),
    ("vector env", _vector_env),
    ("pair env", _pair_env),
)


def compile_all(progress: bool = True) -> dict[str, float]:
    """Run every stage; return the seconds each took (compile or cache load)."""
    from tqdm import tqdm

    seconds: dict[str, float] = {}
    bar = tqdm(STAGES, desc="taga-envs compile", unit="stage", disable=not progress)
    for name, stage in bar:
        bar.set_postfix_str(name)
        start = time.perf_counter()
        stage()
        seconds[name] = time.perf_counter() - start
    bar.close()
    return seconds
