"""Run by tests in a fresh process: the first steps of TagaBiped-v0, then a JSON line
with the observation digest and numba's cache statistics of every taga_envs kernel."""

from __future__ import annotations

import hashlib
import json
import sys

import gymnasium as gym
import numpy as np
from numba.core.registry import CPUDispatcher

import taga_envs  # noqa: F401
from taga_envs.envs import fastpath
from taga_envs.model import kernel


def _dispatchers():
    for module in (kernel, fastpath):
        for name in dir(module):
            value = getattr(module, name)
            if isinstance(value, CPUDispatcher):
                yield f"{module.__name__}.{name}", value


def main() -> None:
    env = gym.make("TagaBiped-v0", terrain="irregular:1,0.02")
    obs, _ = env.reset(seed=0)
    digest = hashlib.sha256(obs.tobytes())
    for _ in range(3):
        obs, *_ = env.step(np.full(env.action_space.shape, 0.3, np.float32))
        digest.update(obs.tobytes())
    hits = {name: sum(d.stats.cache_hits.values()) for name, d in _dispatchers()}
    misses = {name: sum(d.stats.cache_misses.values()) for name, d in _dispatchers()}
    json.dump({"digest": digest.hexdigest(), "hits": hits, "misses": misses,
               "kernel_file": kernel.__file__}, sys.stdout)
    print()


if __name__ == "__main__":
    main()
