"""K ``taga_pair_v0`` pairs as one RLlib multi-agent env, all stepped in one ``PairBatch``.

RLlib's multi-agent env runner steps one env per runner; to batch, this env holds K pairs
(``n_pairs`` in the env config) as 2K agents ``"pair<k>_biped_<j>"`` and steps them with
``agents.sb3_pair.PairBatchSB3VecEnv`` (one kernel call per chunk for all of them, the same
numbers as K ``TagaPairEnv``). A pair that ends (a fall or its ``max_cycles``) leaves the
episode with its final observation; the RLlib episode ends when every pair has ended once
(the pairs' truncation is at the same step, so only a fall makes a pair wait), and the
next ``reset`` starts all pairs again.

Policies: ``"shared"`` (one policy is every higher center, as the SB3 coordinator) or
``"separate"`` (``biped_0`` and ``biped_1``: one policy per side of the pairs).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from ray.rllib.env.multi_agent_env import MultiAgentEnv

from agents.sb3_pair import PairBatchSB3VecEnv
from taga_envs.envs.pair import AGENTS

__all__ = ["POLICY_MODES", "PairMultiAgentEnv", "agent_id", "policy_ids", "policy_of"]

POLICY_MODES = ("shared", "separate")
SHARED_POLICY = "shared"


def agent_id(pair: int, side: int) -> str:
    """The RLlib agent id of biped ``side`` (0, 1) of pair ``pair``."""
    return f"pair{pair}_{AGENTS[side]}"


def policy_ids(mode: str) -> tuple[str, ...]:
    """The policy ids of a ``POLICY_MODES`` mode."""
    return (SHARED_POLICY,) if mode == "shared" else tuple(AGENTS)


def policy_of(agent: str, mode: str) -> str:
    """The policy an agent id maps to: ``shared``, or its side ``biped_0`` / ``biped_1``."""
    return SHARED_POLICY if mode == "shared" else agent.split("_", 1)[1]


class PairMultiAgentEnv(MultiAgentEnv):
    """RLlib ``MultiAgentEnv`` over K pairs in one batch.

    Args:
        config: ``n_pairs`` (K, default 1), optional ``seeds`` (K ints: fixed seeds of the
            pairs), and every ``TagaPairEnv`` kwarg (``character`` and ``phase_offset`` may
            be lists: pair k takes entry ``k % len``).
    """

    def __init__(self, config: Mapping[str, Any] | None = None) -> None:
        super().__init__()
        kwargs = dict(config or {})
        n_pairs = kwargs.pop("n_pairs", 1)
        seeds = kwargs.pop("seeds", None)
        self.pairs = PairBatchSB3VecEnv(n_pairs, seeds=seeds, **kwargs)
        self.n_pairs = self.pairs.n_pairs
        self.possible_agents = [agent_id(k, j) for k in range(self.n_pairs) for j in range(2)]
        self.agents = list(self.possible_agents)
        self.observation_spaces = dict.fromkeys(self.possible_agents, self.pairs.observation_space)
        self.action_spaces = dict.fromkeys(self.possible_agents, self.pairs.action_space)
        self._live = np.ones(2 * self.n_pairs, bool)

    def reset(self, *, seed: int | None = None, options: dict | None = None
              ) -> tuple[dict[str, np.ndarray], dict[str, dict]]:
        """All pairs anew (``seed``: pair k seeded ``seed + k``, as ``PairBatchSB3VecEnv``)."""
        if seed is not None:
            self.pairs.seed(int(seed))
        obs = self.pairs.reset()
        self._live[:] = True
        self.agents = list(self.possible_agents)
        infos = self.pairs.reset_infos
        return ({a: obs[i] for i, a in enumerate(self.possible_agents)},
                {a: infos[i] for i, a in enumerate(self.possible_agents)})

    def step(self, action_dict: Mapping[str, Any]):
        """Step every pair; agents of ended pairs are done (their pair's restart is ignored)."""
        actions = np.zeros((2 * self.n_pairs, 1), np.float32)
        for i, agent in enumerate(self.possible_agents):
            if self._live[i]:
                actions[i] = np.asarray(action_dict[agent], np.float32).reshape(1)
        obs, rewards, dones, infos = self.pairs.step(actions)
        out_obs, out_rew, out_info, terminated, truncated = {}, {}, {}, {}, {}
        for i, agent in enumerate(self.possible_agents):
            if not self._live[i]:
                continue
            info = dict(infos[i])
            cut = bool(info.pop("TimeLimit.truncated", False))
            final = info.pop("terminal_observation", None)
            info.pop("is_success", None)
            out_obs[agent] = final if dones[i] else obs[i]
            out_rew[agent] = float(rewards[i])
            out_info[agent] = info
            terminated[agent] = bool(dones[i]) and not cut
            truncated[agent] = bool(dones[i]) and cut
        self._live &= ~dones.astype(bool)
        self.agents = [a for i, a in enumerate(self.possible_agents) if self._live[i]]
        terminated["__all__"] = not self._live.any() and any(terminated.values())
        truncated["__all__"] = not self._live.any() and not terminated["__all__"]
        return out_obs, out_rew, terminated, truncated, out_info
