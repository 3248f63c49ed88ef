"""``TagaBipedVectorEnv``: N TagaBiped-v0 envs stepped by one kernel call.

``gym.make_vec("TagaBiped-v0", num_envs=N, vectorization_mode="vector_entry_point")``
returns this. Semantics are Gymnasium 1.x's ``AutoresetMode.NEXT_STEP``: an env that
ended on step t returns its reset observation on step t + 1 (reward 0, not ended, its
action ignored). Env i is bit-identical to a single ``TagaBipedEnv`` reset with
``seed + i`` and given the same actions.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ..extras import require_pygame
from ..model import NOMINAL, BipedParams, Push
from ..model.layout import OBS_CONTACT_L, OBS_CONTACT_R
from .biped import load_curriculum
from .core import ENV_DT, OBS_BOUND, OBS_SIZE, BipedEnvCore, RewardWeights, TerrainSource, resolve_terrain

INFO_KEYS = ("distance", "speed", "energy", "work", "touchdowns", "time", "fell", "diverged")


class TagaBipedVectorEnv(VectorEnv):
    """Native batch of ``num_envs`` TagaBiped-v0 envs (same kwargs as the single env).

    ``terrain`` may also be a list of ``num_envs`` terrain sources (per-env terrain),
    and ``curriculum`` is copied per env (each env advances on its own episodes).
    ``render_mode="rgb_array"`` returns one frame per env.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50, "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int = 1, terrain: TerrainSource | list[TerrainSource] = None, *,
                 action_mode: str = "u0+gains", control_dt: float = 0.02, dt: float = ENV_DT,
                 params: BipedParams = NOMINAL, max_episode_steps: int = 1000,
                 reward_weights: RewardWeights | None = None, target_speed: float | None = None,
                 init_noise: float = 0.0, pushes: tuple[Push, ...] | list[Push] = (),
                 curriculum: Any = None, render_mode: str | None = None) -> None:
        if not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise ValueError(f"num_envs must be an integer >= 1, got {num_envs!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None")
        if render_mode is not None:
            require_pygame()  # fail here, naming the extra, not at the first frame
        self.num_envs = int(num_envs)
        self.core = BipedEnvCore(self.num_envs, params=params, action_mode=action_mode,
                                 control_dt=control_dt, dt=dt, max_episode_steps=max_episode_steps,
                                 reward=reward_weights, target_speed=target_speed,
                                 init_noise=init_noise)
        sources = terrain if isinstance(terrain, list) else [terrain] * self.num_envs
        if len(sources) != self.num_envs:
            raise ValueError(f"terrain list must have num_envs = {self.num_envs} entries, got {len(sources)}")
        for source in sources:
            if not callable(source):
                resolve_terrain(source, np.random.default_rng(0))
        self.terrain_sources = sources
        self.pushes = [p if isinstance(p, Push) else Push(*p) for p in pushes]
        base = load_curriculum(curriculum)
        self.curricula = [base.copy() for _ in range(self.num_envs)] if base is not None else None
        self.render_mode = render_mode
        self.metadata = dict(self.metadata, render_fps=int(round(1.0 / self.core.control_dt)))
        self.single_action_space = spaces.Box(-1.0, 1.0, (self.core.n_actions,), np.float32)
        self.single_observation_space = spaces.Box(-OBS_BOUND, OBS_BOUND, (OBS_SIZE,), np.float32)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self._rngs = [seeding.np_random(None)[0] for _ in range(self.num_envs)]
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self._terrains: list[Any] = [None] * self.num_envs

    def _reset_env(self, i: int) -> None:
        rng = self._rngs[i]
        if self.curricula is not None:
            terrain, pushes = self.curricula[i].sample(rng)
        else:
            terrain, pushes = resolve_terrain(self.terrain_sources[i], rng), self.pushes
        self._terrains[i] = terrain
        self.core.reset_biped(i, rng, terrain, pushes)

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict | None = None):
        if seed is None:
            seeds: list[int | None] = [None] * self.num_envs
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed list must have num_envs = {self.num_envs} entries")
        for i, s in enumerate(seeds):
            if s is not None:
                self._rngs[i] = seeding.np_random(s)[0]
            self._reset_env(i)
        self._autoreset[:] = False
        observed = self.core.observe()
        info: dict[str, Any] = {}
        if self.curricula is not None:
            info["level"] = np.array([c.level_index for c in self.curricula])
            info["_level"] = np.ones(self.num_envs, dtype=bool)
        return observed["obs"], info

    def step(self, actions):
        a = np.asarray(actions, dtype=np.float64)
        n_act = self.core.n_actions
        if a.shape != (self.num_envs, n_act):
            raise ValueError(f"actions must have shape ({self.num_envs}, {n_act}) for action_mode "
                             f"{self.core.action_mode!r}, got {a.shape}")
        restart = self._autoreset.copy()
        # Ignored actions of restarting envs must not trip the finiteness check.
        a[restart] = 0.0
        for i in np.nonzero(restart)[0]:
            self._reset_env(int(i))
        self.core.apply_actions(a)
        self.core.step(hold=restart if restart.any() else None)
        observed = self.core.observe()
        out = self.core.outcome()
        reward = np.where(restart, 0.0, out["reward"])
        terminated = out["terminated"] & ~restart
        truncated = out["truncated"] & ~restart
        ended = terminated | truncated
        infos: dict[str, Any] = {}
        for key in INFO_KEYS:
            infos[key] = out[key].copy()
            infos[f"_{key}"] = np.ones(self.num_envs, dtype=bool)
        if self.curricula is not None:
            for i in np.nonzero(ended)[0]:
                self.curricula[i].record(self.core.success(int(i), out))
            infos["level"] = np.array([c.level_index for c in self.curricula])
            infos["_level"] = np.ones(self.num_envs, dtype=bool)
        self._autoreset = ended
        return observed["obs"], reward, terminated, truncated, infos

    def render(self):
        if self.render_mode is None:
            return None
        from ..render.frames import render_frame

        states = self.core.frame_states()
        probe = self.core.batch.probe()
        body = self.core.params.body
        return tuple(render_frame(states[i], self._terrains[i], body.thigh_length, body.shank_length,
                                  contacts=probe[[OBS_CONTACT_R, OBS_CONTACT_L], i] > 0.5)
                     for i in range(self.num_envs))

    def close_extras(self, **kwargs: Any) -> None:
        return None
