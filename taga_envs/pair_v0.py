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

from pettingzoo.utils.conversions import parallel_to_aec_wrapper
from pettingzoo.utils.env import AECEnv
from pettingzoo.utils.wrappers import OrderEnforcingWrapper

from .envs.pair import TagaPairEnv

__all__ = ["TagaPairEnv", "env", "parallel_env", "raw_env"]


def parallel_env(**kwargs: Any) -> TagaPairEnv:
    """The parallel env: ``TagaPairEnv(**kwargs)``."""
    return TagaPairEnv(**kwargs)


class _PairAEC(parallel_to_aec_wrapper):
    """PettingZoo's parallel-to-AEC conversion, checking each action at its own ``step``.

    The conversion buffers biped_0's action until biped_1 acts; a bad one buffered would
    make biped_1's valid step raise, and every later step, until a reset."""

    def step(self, action: Any) -> None:
        agent = self.agent_selection
        if not (self.terminations[agent] or self.truncations[agent]):  # a dead agent passes None
            self.env.check_action(agent, action)
        super().step(action)


def raw_env(**kwargs: Any) -> AECEnv:
    """The AEC env: ``parallel_to_aec(TagaPairEnv(**kwargs))``, each action checked at
    its own ``step`` (a refused one is not buffered)."""
    return OrderEnforcingWrapper(_PairAEC(TagaPairEnv(**kwargs)))


def env(**kwargs: Any) -> AECEnv:
    """The AEC env (agents act in turn; the pair steps once both have acted)."""
    return raw_env(**kwargs)
