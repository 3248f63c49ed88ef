"""PettingZoo entry points for ``taga_pair_v0`` (two coupled Taga bipeds).

Follows the PettingZoo module convention::

    from taga_envs import pair_v0

    env = pair_v0.parallel_env(render_mode="rgb_array")  # ParallelEnv
    aec = pair_v0.env()                                   # AEC, via parallel_to_aec

All keyword arguments go to ``TagaPairEnv`` (see its docstring for the table of
observations, actions, rewards and arguments).
"""

from __future__ import annotations

from typing import Any

from pettingzoo.utils import parallel_to_aec
from pettingzoo.utils.env import AECEnv

from .envs.pair import TagaPairEnv

__all__ = ["TagaPairEnv", "env", "parallel_env", "raw_env"]


def parallel_env(**kwargs: Any) -> TagaPairEnv:
    """The parallel env: ``TagaPairEnv(**kwargs)``."""
    return TagaPairEnv(**kwargs)


def raw_env(**kwargs: Any) -> AECEnv:
    """The AEC env without wrappers: ``parallel_to_aec(TagaPairEnv(**kwargs))``."""
    return parallel_to_aec(TagaPairEnv(**kwargs))


def env(**kwargs: Any) -> AECEnv:
    """The AEC env (agents act in turn; the pair steps once both have acted)."""
    return raw_env(**kwargs)
