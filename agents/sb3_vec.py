"""Stable-Baselines3 ``VecEnv`` adapters over the Taga envs (no per-env Python loop in the kernel).

* ``TagaSB3VecEnv``: one ``TagaBipedVectorEnv`` (one kernel call steps all N bipeds) with SB3
  semantics: an env that ends is reset inside ``step_wait``, its last observation goes to
  ``infos[i]["terminal_observation"]`` and ``infos[i]["TimeLimit.truncated"]`` tells a time
  limit from a fall. The Gymnasium vector env autoresets one step later (``NEXT_STEP``); the
  adapter resets the ended env at once (``reset_env``), which clears its pending autoreset, so
  the next kernel call integrates the fresh biped like every other.
* ``PairSB3VecEnv``: K ``taga_pair_v0`` envs, each agent one SB3 env (2K envs, env ``2k + j``
  = pair k, agent ``AGENTS[j]``), for one parameter-shared policy over both higher centers.

Both add ``infos[i]["is_success"]`` at episode end (``EvalCallback`` reports its rate); wrap
them in ``VecMonitor`` for episode returns.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnv
from stable_baselines3.common.vec_env.base_vec_env import VecEnvIndices, VecEnvObs, VecEnvStepReturn

from taga_envs.envs.core import episode_succeeded
from taga_envs.envs.pair import AGENTS, TagaPairEnv
from taga_envs.envs.vector import INFO_KEYS, TagaBipedVectorEnv
from taga_envs.validation import action_array

__all__ = ["PairSB3VecEnv", "TagaSB3VecEnv"]


_FLOAT32_MAX = float(np.finfo(np.float32).max)


def float32_actions(actions: Any, num_envs: int, n_actions: int) -> np.ndarray:
    """SB3's actions as a float32 ``(num_envs, n_actions)`` array.

    SB3 passes exactly that shape (its policies' ``predict`` and PPO's rollouts give
    ``(num_envs, *action_space.shape)``); ``(num_envs,)`` is taken too where
    ``n_actions`` is 1 (one action per env, unambiguous). Any other shape raises a
    ``ValueError`` (never reshaped: a transposed array would scramble the envs' actions);
    strings, bools, dicts and other non-numbers an ``InputTypeError`` naming ``actions``.
    Finite values beyond the float32 range become its largest value, not inf (the env
    clips every action to [-1, 1] anyway); NaN stays NaN for the env to refuse."""
    try:
        flat = n_actions == 1 and np.ndim(actions) == 1
    except ValueError:  # ragged nesting: action_array names it
        flat = False
    shape = (num_envs,) if flat else (num_envs, n_actions)
    arr = action_array("actions", actions, shape, " (num_envs, n_actions)")
    return np.clip(arr, -_FLOAT32_MAX, _FLOAT32_MAX).astype(np.float32).reshape(num_envs, n_actions)


def env_indices(indices: VecEnvIndices, n: int) -> list[int]:
    if indices is None:
        return list(range(n))
    if isinstance(indices, (int, np.integer)):
        return [int(indices)]
    return [int(i) for i in indices]


class TagaSB3VecEnv(VecEnv):
    """SB3 ``VecEnv`` over one ``TagaBipedVectorEnv`` of ``num_envs`` bipeds.

    Args:
        num_envs: number of bipeds.
        seeds: if given (``num_envs`` ints), every ``reset()`` without explicit seeds reseeds
            env i with ``seeds[i]`` (fixed held-out episodes for evaluation).
        **env_kwargs: ``TagaBipedVectorEnv`` kwargs (terrain, or a list of per-env terrains,
            action_mode, curriculum, max_episode_steps, init_noise, ...).
    """

    def __init__(self, num_envs: int = 1, *, seeds: Sequence[int] | None = None, **env_kwargs: Any) -> None:
        self.venv = TagaBipedVectorEnv(num_envs, **env_kwargs)
        if seeds is not None and len(seeds) != num_envs:
            raise ValueError(f"seeds must have num_envs = {num_envs} entries, got {len(seeds)}")
        self.fixed_seeds = None if seeds is None else [int(s) for s in seeds]
        super().__init__(num_envs, self.venv.single_observation_space, self.venv.single_action_space)
        self._actions = np.zeros((num_envs, self.venv.core.n_actions), np.float32)

    # --- reset / step ---------------------------------------------------------------------
    def reset(self) -> VecEnvObs:
        """Reset all bipeds (seeds from ``seed()`` once, else ``seeds``, else unseeded)."""
        seeds: list[int | None] = list(self._seeds)
        if all(s is None for s in seeds) and self.fixed_seeds is not None:
            seeds = list(self.fixed_seeds)
        obs, info = self.venv.reset(seed=None if all(s is None for s in seeds) else seeds)
        self.reset_infos = [
            {k: v[i] for k, v in info.items() if not k.startswith("_")} for i in range(self.num_envs)
        ]
        self._reset_seeds()
        self._reset_options()
        return obs.copy()

    def step_async(self, actions: np.ndarray) -> None:
        """Store the actions ``(num_envs, n_actions)`` for ``step_wait``."""
        self._actions = float32_actions(actions, self.num_envs, self.venv.core.n_actions)

    def step_wait(self) -> VecEnvStepReturn:
        """One kernel call for all bipeds; ended bipeds are reset before returning."""
        obs, reward, terminated, truncated, info = self.venv.step(self._actions)
        obs = obs.copy()
        dones = terminated | truncated
        # Columns of one value per env become Python scalars in one tolist() each (as
        # .item() would, row by row, at several times the cost: this runs every step).
        columns = [(k, info[k].tolist() if np.ndim(info[k]) == 1 else list(info[k]))
                   for k in (*INFO_KEYS, "level") if k in info]
        time_limited = (truncated & ~terminated).tolist()
        infos: list[dict[str, Any]] = []
        for i in range(self.num_envs):
            item = {k: (values[i].copy() if isinstance(values[i], np.ndarray) else values[i])
                    for k, values in columns}
            item["TimeLimit.truncated"] = time_limited[i]
            infos.append(item)
        ended = np.nonzero(dones)[0]
        if ended.size:
            for i in ended:
                i = int(i)
                infos[i]["terminal_observation"] = obs[i].copy()
                infos[i]["is_success"] = episode_succeeded(
                    bool(truncated[i]), bool(terminated[i]), float(info["distance"][i]),
                    float(info["time"][i]), self.venv.core.control_dt)
                self.venv.reset_env(i)  # SB3 needs the reset obs in this step
            fresh = self.venv.core.observe()["obs"]
            obs[ended] = fresh[ended]
        return obs, reward.astype(np.float32), dones, infos

    def close(self) -> None:
        """Close the vector env."""
        self.venv.close()

    # --- SB3 plumbing ---------------------------------------------------------------------
    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """The vector env's attribute, once per index (all envs share one object)."""
        return [getattr(self.venv, attr_name) for _ in env_indices(indices, self.num_envs)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Set an attribute on the shared vector env (all indices at once)."""
        setattr(self.venv, attr_name, value)

    def env_method(
        self, method_name: str, *method_args: Any, indices: VecEnvIndices = None, **method_kwargs: Any
    ) -> list[Any]:
        """Call a vector env method once; the result is repeated per index."""
        result = getattr(self.venv, method_name)(*method_args, **method_kwargs)
        return [result for _ in env_indices(indices, self.num_envs)]

    def env_is_wrapped(self, wrapper_class: type, indices: VecEnvIndices = None) -> list[bool]:
        """No Gymnasium wrappers inside: always False."""
        return [False for _ in env_indices(indices, self.num_envs)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        """One RGB frame per env (``render_mode="rgb_array"``)."""
        frames = self.venv.render()
        return list(frames) if frames is not None else [None] * self.num_envs


PER_PAIR_KEYS = ("character", "phase_offset")


def pair_kwargs(env_kwargs: Mapping[str, Any], k: int) -> dict[str, Any]:
    """Pair k's kwargs: list values of ``PER_PAIR_KEYS`` resolved to entry ``k % len``."""
    out = dict(env_kwargs)
    for key in PER_PAIR_KEYS:
        value = out.get(key)
        if isinstance(value, (list, tuple)):
            if not value:
                raise ValueError(f"{key}: an empty list (give one value or a list of them)")
            out[key] = value[k % len(value)]
    return out


class PairSB3VecEnv(VecEnv):
    """K ``TagaPairEnv`` pairs as 2K SB3 envs, one per agent (parameter sharing).

    Env ``2k + j`` is agent ``AGENTS[j]`` of pair k; both agents of a pair end together and
    their pair is reset in the same step.

    Args:
        n_pairs: K.
        seeds: if given (K ints), every ``reset()`` without explicit seeds reseeds pair k
            with ``seeds[k]``.
        **env_kwargs: ``TagaPairEnv`` kwargs (character, phase_offset, pulse, ...);
            ``character`` and ``phase_offset`` may be lists, pair k taking entry
            ``k % len`` (training over several mismatches and start phases at once).
    """

    def __init__(self, n_pairs: int = 1, *, seeds: Sequence[int] | None = None, **env_kwargs: Any) -> None:
        if not isinstance(n_pairs, (int, np.integer)) or n_pairs < 1:
            raise ValueError(f"n_pairs must be an integer >= 1, got {n_pairs!r}")
        self.pairs = [TagaPairEnv(**pair_kwargs(env_kwargs, k)) for k in range(int(n_pairs))]
        if seeds is not None and len(seeds) != n_pairs:
            raise ValueError(f"seeds must have n_pairs = {n_pairs} entries, got {len(seeds)}")
        self.fixed_seeds = None if seeds is None else [int(s) for s in seeds]
        first = self.pairs[0]
        super().__init__(
            2 * len(self.pairs), first.observation_space(AGENTS[0]), first.action_space(AGENTS[0])
        )
        self._actions = np.zeros((self.num_envs, 1), np.float32)

    def seed(self, seed: int | None = None) -> Sequence[None | int]:
        """Seed pair k with ``seed + k`` at the next ``reset()``."""
        if seed is None:
            return [None] * self.num_envs
        self._seeds = [int(seed) + k for k in range(len(self.pairs))] * 2
        return self._seeds

    @staticmethod
    def _stack(obs: Mapping[str, np.ndarray]) -> np.ndarray:
        return np.stack([obs[a] for a in AGENTS])

    def reset(self) -> VecEnvObs:
        """Reset every pair; returns ``(2K, 71)`` observations."""
        out = []
        for k, pair in enumerate(self.pairs):
            seed = self._seeds[k]
            if seed is None and self.fixed_seeds is not None:
                seed = self.fixed_seeds[k]
            obs, infos = pair.reset(seed=seed)
            out.append(self._stack(obs))
            self.reset_infos[2 * k : 2 * k + 2] = [dict(infos[a]) for a in AGENTS]
        self._reset_seeds()
        self._reset_options()
        return np.concatenate(out).astype(np.float32)

    def step_async(self, actions: np.ndarray) -> None:
        """Store the ``(2K, 1)`` actions."""
        self._actions = float32_actions(actions, self.num_envs, 1)

    def step_wait(self) -> VecEnvStepReturn:
        """Step every pair; ended pairs are reset before returning."""
        obs_out = np.empty((self.num_envs, *self.observation_space.shape), np.float32)
        rewards = np.empty(self.num_envs, np.float32)
        dones = np.zeros(self.num_envs, bool)
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        for k, pair in enumerate(self.pairs):
            acts = {a: self._actions[2 * k + j] for j, a in enumerate(AGENTS)}
            obs, rew, terms, truncs, info = pair.step(acts)
            term, trunc = any(terms.values()), any(truncs.values())
            for j, a in enumerate(AGENTS):
                i = 2 * k + j
                rewards[i] = rew[a]
                infos[i] = dict(info[a])
                infos[i]["TimeLimit.truncated"] = bool(trunc and not term)
                obs_out[i] = obs[a]
            if term or trunc:
                for j, a in enumerate(AGENTS):
                    infos[2 * k + j]["terminal_observation"] = obs[a].copy()
                    infos[2 * k + j]["is_success"] = bool(trunc and not term)
                    dones[2 * k + j] = True
                new_obs, _ = pair.reset()
                obs_out[2 * k : 2 * k + 2] = self._stack(new_obs)
        return obs_out, rewards, dones, infos

    def close(self) -> None:
        """Close every pair."""
        for pair in self.pairs:
            pair.close()

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """Attribute of the pair env behind each index."""
        return [getattr(self.pairs[i // 2], attr_name) for i in env_indices(indices, self.num_envs)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Set an attribute on the pair envs behind the indices."""
        for i in env_indices(indices, self.num_envs):
            setattr(self.pairs[i // 2], attr_name, value)

    def env_method(
        self, method_name: str, *method_args: Any, indices: VecEnvIndices = None, **method_kwargs: Any
    ) -> list[Any]:
        """Call a method of the pair env behind each index."""
        return [
            getattr(self.pairs[i // 2], method_name)(*method_args, **method_kwargs)
            for i in env_indices(indices, self.num_envs)
        ]

    def env_is_wrapped(self, wrapper_class: type, indices: VecEnvIndices = None) -> list[bool]:
        """No wrappers inside: always False."""
        return [False for _ in env_indices(indices, self.num_envs)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        """One frame per index (the pair's frame for both of its agents)."""
        return [self.pairs[i // 2].render() for i in range(self.num_envs)]
