"""Record one episode of the pair env (``taga_pair_v0``) as a ``PairRecord``.

``rollout(env, policy, seed, steps)`` steps a ``TagaPairEnv`` with a policy and keeps
what ``analysis.sync`` measures: hip positions, speeds, hip drives and rewards every
control step, and every touchdown of both bipeds. It lives with the envs (it runs one),
below ``agents`` (the benchmark uses it) and ``experiments``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..analysis.sync import PairRecord
from .pair import AGENTS


def _act(policy: Any, obs: dict[str, np.ndarray], env: Any) -> dict[str, np.ndarray]:
    """The policy's actions for ``obs`` (zeros for ``policy=None``)."""
    if policy is None:
        return {agent: np.zeros(env.action_space(agent).shape, np.float32) for agent in env.agents}
    if hasattr(policy, "act"):
        return policy.act(obs)
    if callable(policy):
        return policy(obs)
    raise ValueError("policy must have .act(observations), be callable, or be None")


def rollout(env: Any, policy: Any = None, seed: int | None = 0, steps: int | None = None) -> PairRecord:
    """Run one episode of a ``TagaPairEnv`` and record it.

    Args:
        env: a ``TagaPairEnv`` (``pair_v0.parallel_env(...)``).
        policy: ``policy.act(observations) -> actions``, a callable doing the same, or
            ``None`` for zero actions.
        seed: passed to ``env.reset``.
        steps: at most this many control steps (default: ``env.max_cycles``).
    """
    steps = env.max_cycles if steps is None else int(steps)
    if steps < 1:
        raise ValueError(f"steps must be >= 1, got {steps!r}")
    obs, _ = env.reset(seed=seed)
    rows: list[tuple[float, float, float, float, float, float, float, float, float]] = []
    terminated = truncated = False
    fell = np.zeros(2, bool)
    for _ in range(steps):
        obs, rewards, terms, truncs, infos = env.step(_act(policy, obs, env))
        i0, i1 = infos[AGENTS[0]], infos[AGENTS[1]]
        rows.append((i0["time"], i0["hip_x"], i1["hip_x"], i0["hip_speed"], i1["hip_speed"],
                     i0["u0_hip"], i1["u0_hip"], rewards[AGENTS[0]], rewards[AGENTS[1]]))
        fell = np.array([i0["fell"] or i0["diverged"], i1["fell"] or i1["diverged"]])
        if any(terms.values()) or any(truncs.values()):
            terminated, truncated = any(terms.values()), any(truncs.values())
            break
    data = np.asarray(rows, dtype=np.float64).reshape(-1, 9)
    unwrapped = getattr(env, "unwrapped", env)
    return PairRecord(
        time=data[:, 0], hip_x=data[:, 1:3], hip_speed=data[:, 3:5], u0_hip=data[:, 5:7],
        rewards=data[:, 7:9],
        right=tuple(unwrapped.touchdowns(a, "right") for a in AGENTS),  # type: ignore[arg-type]
        left=tuple(unwrapped.touchdowns(a, "left") for a in AGENTS),  # type: ignore[arg-type]
        terminated=terminated, truncated=truncated, fell=fell, seed=seed,
        info={"phase_offset": unwrapped.phase_offset, "pulse": unwrapped.pulse,
              "character": dict(unwrapped.character)})


__all__ = ["PairRecord", "rollout"]
