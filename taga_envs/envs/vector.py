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
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ..extras import require_pygame
from ..model import NOMINAL, BipedParams, Push, Terrain
from ..model.snapshot import Context
from ..validation import InputTypeError, action_array, integer, show
from .biped import env_pushes
from .core import (
    CONTROL_DT,
    ENV_DT,
    INFO_KEYS,
    OBS_BOUND,
    OBS_SIZE,
    BipedEnvCore,
    RewardWeights,
    TerrainSource,
    check_curriculum_conflicts,
    check_render_mode,
    check_reset_options,
    resolve_terrain,
    rng_state,
    set_rng_state,
    terrain_spec,
)
from .curriculum import load_curriculum
from .generators import EnvGenerators
from .snapshot import VECTOR_SNAPSHOT

__all__ = ["AUTORESET_MODES", "INFO_KEYS", "TagaBipedVectorEnv"]
MAX_NUM_ENVS = 1 << 20
"""Most envs in one vector env. Measured at 2**20 on two cores: the process peaks at about
4.8 GB (about 4.3 kB per env: kernel arrays, their index arrays, observation buffers and a
full reset's temporaries); make and a full reset take seconds, one step minutes."""
AUTORESET_MODES = (AutoresetMode.NEXT_STEP, AutoresetMode.DISABLED)
"""The autoreset modes the vector env runs: Gymnasium's default ``NEXT_STEP`` and
``DISABLED`` (the caller resets ended envs with ``options={"reset_mask": mask}``; what
TorchRL's ``GymWrapper`` asks for)."""
_OUTCOME_INFO = ("distance", "speed", "energy", "work", "touchdowns", "time", "fell", "diverged")


_NO_DRAWS = np.random.default_rng(0)
"""The generator handed to ``resolve_terrain`` for a fixed terrain source, which draws
nothing (only a callable source draws, from its env's own generator)."""


def check_autoreset_mode(value: Any) -> AutoresetMode:
    """``autoreset_mode`` as an ``AutoresetMode`` of ``AUTORESET_MODES`` (the enum or its
    value string, ``"NextStep"`` or ``"Disabled"``)."""
    for mode in AUTORESET_MODES:
        if value is mode or (isinstance(value, str) and value == mode.value):
            return mode
    error = ValueError if isinstance(value, (str, AutoresetMode)) else InputTypeError
    raise error("autoreset_mode must be AutoresetMode.NEXT_STEP or AutoresetMode.DISABLED "
                f"(or 'NextStep', 'Disabled'), got {show(value)}")


class TagaBipedVectorEnv(VectorEnv):
    """Native batch of ``num_envs`` TagaBiped-v0 envs (same kwargs as the single env).

    ## Description

    ``num_envs`` bipeds of ``TagaBipedEnv`` in one batch, all stepped by one kernel call.
    Env i is bit-identical to a single ``TagaBipedEnv`` reset with ``seed + i`` and given
    the same actions. ``gym.make_vec("TagaBiped-v0", num_envs=N,
    vectorization_mode="vector_entry_point")`` returns this env.

    ## Action Space

    ``Box(-1, 1, (num_envs, k), float32)``, each row as the single env's action
    (``single_action_space``). The caller's action array is never modified.

    ## Observation Space

    ``Box(-1e4, 1e4, (num_envs, 62), float32)``, each row as the single env's observation
    (``single_observation_space``).

    ## Rewards

    The single env's, per env: ``(num_envs,)`` float64.

    ## Starting State

    The single env's, per env; ``reset(seed=s)`` seeds env i with ``s + i`` (or give a list
    of ``num_envs`` seeds, None for a fresh one).

    ## Episode End

    The single env's, per env. ``max_episode_steps`` (default 1000; ``gym.make_vec``
    passes its kwarg or the registered 1000) truncates. Autoreset is Gymnasium 1.x's
    ``AutoresetMode.NEXT_STEP``: an env that ended on step t returns its reset observation
    on step t + 1 (reward 0, not ended, its action ignored). With
    ``autoreset_mode=AutoresetMode.DISABLED`` (TorchRL's ``GymWrapper`` asks for it) ended
    envs wait for ``reset(options={"reset_mask": mask})``; a step before raises. Resetting
    k envs (a masked reset, the autoresets of a step) costs O(k) whatever ``num_envs`` is:
    batched writes of those envs' rows alone, their observation rows computed alone.

    ## Info

    Infos after ``reset`` and ``step`` carry the single env's keys (``INFO_KEYS``, plus
    ``level`` with a curriculum) as numeric arrays of ``num_envs`` entries, each with its
    Gymnasium ``_key`` mask (after ``reset(options={"reset_mask": mask})``: ``mask``).
    ``terrain_specs`` holds every env's terrain as its spec string.

    ## State save and restore

    ``get_state()`` snapshots every env, ``get_state(index=i)`` env i alone (small
    picklable dicts of numpy arrays, RNG states, terrains, pending pushes, curriculum
    positions, pending autoresets). ``set_state(snapshot)`` restores an all-envs
    snapshot, or a one-env snapshot into the env it came from or, with ``index=j``,
    into env j; the envs then continue bit for bit. A snapshot of another env kind,
    ``num_envs``, action mode, ``dt``, ``control_dt``, ``params``, curriculum or format,
    or with any field malformed, is refused with a ``ValueError`` naming the field, the
    envs unchanged (the declared format: ``envs.snapshot``).

    ## Arguments

    ``num_envs``, then the single env's keyword arguments. ``terrain`` may also be a list
    of ``num_envs`` terrain sources (per-env terrain), and ``curriculum`` is copied per env
    (each env advances on its own episodes). ``render_mode="rgb_array"`` returns one frame
    per env. ``max_episode_steps`` must be an integer (there is no wrapper to defer to).
    ``autoreset_mode``: ``AutoresetMode.NEXT_STEP`` (default) or ``DISABLED`` (or their
    strings ``"NextStep"``, ``"Disabled"``); ``metadata["autoreset_mode"]`` and the
    ``autoreset_mode`` attribute say which. Refused together as in the single env:
    ``terrain`` or ``pushes`` with ``curriculum``, ``target_speed`` with a
    ``reward_weights`` that has a ``target_speed`` of its own.

    ## Version History

    * v0: initial release.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50, "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int = 1, terrain: TerrainSource | list[TerrainSource] = None, *,
                 action_mode: str = "u0+gains", control_dt: float = CONTROL_DT, dt: float = ENV_DT,
                 params: BipedParams = NOMINAL, max_episode_steps: int = 1000,
                 reward_weights: RewardWeights | None = None, target_speed: float | None = None,
                 init_noise: float = 0.0, pushes: tuple[Push, ...] | list[Push] = (),
                 curriculum: Any = None, action_deadzone: float = 0.0,
                 render_mode: str | None = None,
                 autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP) -> None:
        render_mode = check_render_mode(render_mode, self.metadata["render_modes"])
        self.autoreset_mode = check_autoreset_mode(autoreset_mode)
        check_curriculum_conflicts(curriculum, terrain=terrain, pushes=pushes)
        if render_mode is not None:
            require_pygame()  # fail here, naming the extra, not at the first frame
        self.num_envs = integer("num_envs", num_envs, 1, MAX_NUM_ENVS)
        if max_episode_steps is None:  # a native vector env has no TimeLimit wrapper to defer to
            raise InputTypeError("max_episode_steps must be an integer for the vector env, got None")
        self.core = BipedEnvCore(self.num_envs, params=params, action_mode=action_mode,
                                 control_dt=control_dt, dt=dt, max_episode_steps=max_episode_steps,
                                 reward=reward_weights, target_speed=target_speed,
                                 init_noise=init_noise, action_deadzone=action_deadzone)
        sources = terrain if isinstance(terrain, list) else [terrain] * self.num_envs
        if len(sources) != self.num_envs:
            raise ValueError(f"terrain list must have num_envs = {self.num_envs} entries, got {len(sources)}")
        for source in {id(source): source for source in sources}.values():  # each distinct one once
            if not callable(source) or isinstance(source, Terrain):
                resolve_terrain(source, _NO_DRAWS)
        self.terrain_sources = sources
        self.pushes = env_pushes(pushes)
        base = load_curriculum(curriculum)
        self.curricula = [base.copy() for _ in range(self.num_envs)] if base is not None else None
        self.render_mode = render_mode
        self.metadata = dict(self.metadata, render_fps=int(round(1.0 / self.core.control_dt)),
                             autoreset_mode=self.autoreset_mode)
        self.single_action_space = spaces.Box(-1.0, 1.0, (self.core.n_actions,), np.float32)
        self.single_observation_space = spaces.Box(-OBS_BOUND, OBS_BOUND, (OBS_SIZE,), np.float32)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self._rngs = EnvGenerators(self.num_envs)
        self._autoreset = np.zeros(self.num_envs, dtype=bool)  # ended, awaiting their restart
        self._episode_open = np.zeros(self.num_envs, dtype=bool)  # started, not yet ended
        self._obs: np.ndarray | None = None  # the observations last returned (own copy), None: unknown
        self._terrains: list[Any] = [None] * self.num_envs
        self._terrain_specs = ["flat"] * self.num_envs

    @property
    def terrain_specs(self) -> tuple[str, ...]:
        """Every env's current terrain as its ``parse_terrain`` spec string (``"flat"``,
        ``"slope:0.05@3.0"``): kept out of the infos, which are numeric only."""
        return tuple(self._terrain_specs)

    def _reset_envs(self, envs: np.ndarray) -> None:
        """Start the next episode of envs ``envs`` (distinct int64 indices), each from its
        own generator: terrain and pushes (its curriculum's, or the kwargs': a fixed source
        resolved once for all), then the init noise. Per env only these draws run in
        Python; every write is one batched call over the k envs (``core.reset_bipeds``)."""
        rngs, lanes = self._rngs, envs.tolist()
        if self.curricula is not None or self.core.init_noise > 0:
            rngs.make(lanes)  # the seeded ones at once
        if self.curricula is not None:
            drawn = [self.curricula[i].sample(rngs[i]) for i in lanes]
            terrains, pushes = [terrain for terrain, _ in drawn], [push for _, push in drawn]
        else:
            terrains, pushes = self._episode_terrains(lanes), [self.pushes] * len(lanes)
        noise = None
        if self.core.init_noise > 0:
            noise = np.empty((len(lanes), 4))
            for j, i in enumerate(lanes):
                noise[j] = rngs[i].normal(0.0, self.core.init_noise, 4)
        self.core.reset_bipeds(envs, terrains, pushes, noise)
        if len(set(map(id, terrains))) == 1:  # one terrain for all: its spec string once
            spec = terrain_spec(terrains[0])
            for i in lanes:
                self._terrains[i], self._terrain_specs[i] = terrains[0], spec
        else:
            specs: dict[int, str] = {}
            for i, terrain in zip(lanes, terrains, strict=True):
                if id(terrain) not in specs:
                    specs[id(terrain)] = terrain_spec(terrain)
                self._terrains[i], self._terrain_specs[i] = terrain, specs[id(terrain)]
        self._episode_open[envs] = True

    def _episode_terrains(self, lanes: list[int]) -> list[Terrain]:
        """The next episode's terrain of envs ``lanes`` from their terrain sources: a
        callable draws from its env's generator, a fixed source is resolved once per call
        (one object for all its envs, so the batch builds its spec and table once)."""
        sources = [self.terrain_sources[i] for i in lanes]
        if len(set(map(id, sources))) == 1 and (not callable(sources[0]) or isinstance(sources[0], Terrain)):
            return [resolve_terrain(sources[0], _NO_DRAWS)] * len(lanes)
        self._rngs.make(lanes)  # the seeded ones at once, for the callables
        fixed: dict[int, Terrain] = {}
        terrains = []
        for i, source in zip(lanes, sources, strict=True):
            if callable(source) and not isinstance(source, Terrain):
                terrains.append(resolve_terrain(source, self._rngs[i]))
                continue
            if id(source) not in fixed:
                fixed[id(source)] = resolve_terrain(source, _NO_DRAWS)
            terrains.append(fixed[id(source)])
        return terrains

    def reset_env(self, i: int) -> None:
        """Start env ``i``'s next episode now, from its own generator (terrain, pushes,
        noise), and drop its pending autoreset: its next ``step`` integrates it like any
        other env. For adapters that return the reset observation in the step an episode
        ended (SB3); read it with ``core.observe()``."""
        i = integer("i", i, 0, self.num_envs - 1)
        self._obs = None
        self._reset_envs(np.array([i], dtype=np.int64))
        self._autoreset[i] = False

    def _infos(self, out: dict[str, np.ndarray], mask: np.ndarray | None = None) -> dict[str, Any]:
        """The infos of all envs: ``INFO_KEYS`` (and ``level``) with their masks (all
        True, or ``mask``: the envs a masked reset restarted)."""
        infos: dict[str, Any] = {}
        for key in _OUTCOME_INFO:
            infos[key] = out[key].copy()
        if self.curricula is not None:
            infos["level"] = np.array([c.level_index for c in self.curricula])
        present = np.ones(self.num_envs, dtype=bool) if mask is None else mask
        for key in list(infos):
            infos[f"_{key}"] = present.copy()
        return infos

    def _seeds(self, seed: Any, envs: np.ndarray) -> list[int | None] | None:
        """The seeds of envs ``envs`` from ``reset``'s ``seed`` (None: no env is seeded)."""
        if seed is None:
            return None
        if isinstance(seed, (int, np.integer)) and not isinstance(seed, (bool, np.bool_)):
            # Checked here, before reset records the cut episodes in the curricula.
            first = integer("seed", seed, 0)
            return [first + i for i in envs.tolist()]
        if not isinstance(seed, (list, tuple, np.ndarray)):
            raise InputTypeError(f"seed must be an int, a list of num_envs ints or None, got {show(seed)}")
        seeds = list(seed)
        if len(seeds) != self.num_envs:
            raise ValueError(f"seed list must have num_envs = {self.num_envs} entries")
        checked = [None if s is None else integer(f"seed[{i}]", s, 0) for i, s in enumerate(seeds)]
        return [checked[i] for i in envs.tolist()]

    def _reset_mask(self, options: dict | None) -> np.ndarray | None:
        """``options["reset_mask"]`` checked (a bool array of ``num_envs`` with a True, as
        Gymnasium's own vector envs take it), or None; any other option is refused."""
        if not isinstance(options, dict) or "reset_mask" not in options:
            check_reset_options(options)
            return None
        if set(options) != {"reset_mask"}:
            raise ValueError(f"options may hold only 'reset_mask' (the vector env's one reset option), "
                             f"got keys {sorted(map(str, options))}")
        mask = options["reset_mask"]
        if not isinstance(mask, np.ndarray) or mask.dtype != np.bool_ or mask.shape != (self.num_envs,):
            raise InputTypeError(f"options['reset_mask'] must be a bool numpy array of shape "
                                 f"({self.num_envs},), got {show(mask)}")
        if not mask.any():
            raise ValueError("options['reset_mask'] must hold at least one True (the envs to reset)")
        return mask.copy()

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict | None = None):
        """Reset every env, or with ``options={"reset_mask": mask}`` only the envs where
        ``mask`` is True (the others keep their episodes; their observation rows are
        returned unchanged). ``seed``: an int seeds env i with ``seed + i``, or a list of
        ``num_envs`` seeds (None: the env's generator goes on)."""
        mask = self._reset_mask(options)
        envs = np.arange(self.num_envs) if mask is None else np.flatnonzero(mask)
        seeds = self._seeds(seed, envs)
        if self.curricula is not None:  # episodes cut by this reset count, judged as truncations
            for i in envs[(self._episode_open & (self.core.steps > 0))[envs]]:
                self.curricula[i].record(self.core.cut_success(int(i)))
        if seeds is not None:
            self._rngs.seed(envs.tolist(), seeds)
        kept, self._obs = self._obs, None  # unknown until this reset is through
        self._reset_envs(envs)
        self._autoreset[envs] = False
        if mask is not None and kept is not None and 2 * len(envs) <= self.num_envs:
            kept[envs] = self.core.observe_lanes(envs)  # the other rows are unchanged: O(k)
            self._obs = kept
        else:
            self._obs = self.core.observe()["obs"]
        return self._obs.copy(), self._infos(self.core.outcome_row_dict(self.core.reset_outcome()), mask)

    def step(self, actions):
        n_act = self.core.n_actions
        a = action_array("actions", actions, (self.num_envs, n_act),
                         f" (num_envs, n_actions) for action_mode {self.core.action_mode!r}")
        if self.autoreset_mode is AutoresetMode.DISABLED and self._autoreset.any():
            raise RuntimeError(f"envs {np.nonzero(self._autoreset)[0].tolist()} ended (autoreset_mode "
                               "DISABLED): reset them with reset(options={'reset_mask': mask}) first")
        restart = self._autoreset.copy()
        if restart.any():
            # Ignored actions of restarting envs must not trip the finiteness check; the
            # caller's array is never written (np.where makes a new one).
            a = np.where(restart[:, None], 0.0, a)
        # Checked before the autoresets: they draw from the envs' generators, so a step
        # refused after them would leave the envs reset and reset them again next step.
        if not np.isfinite(a).all():
            raise ValueError("action must be finite (got NaN or inf)")
        self._obs = None  # unknown until this step is through
        if restart.any():
            self._reset_envs(np.flatnonzero(restart))
        self.core.apply_actions(a)
        self.core.step(hold=restart if restart.any() else None)
        observed, matrix = self.core.observe(), self.core.outcome_matrix()
        self.core.contain(observed["obs"], matrix)  # nothing non-finite leaves a step
        out = self.core.outcome_row_dict(matrix)
        reward = np.where(restart, 0.0, out["reward"])
        terminated = out["terminated"] & ~restart
        truncated = out["truncated"] & ~restart
        ended = terminated | truncated
        if self.curricula is not None:
            for i in np.nonzero(ended)[0]:
                self.curricula[i].record(self.core.success(int(i), out))
        infos = self._infos(out)
        self._autoreset = ended
        self._episode_open &= ~ended
        self._obs = observed["obs"].copy()  # for the rows a partial reset keeps
        return observed["obs"], reward, terminated, truncated, infos

    def render(self):
        if self.render_mode is None:
            return None
        from ..render.frames import render_frame

        states = self.core.frame_states()
        contacts = self.core.batch.contacts()
        body = self.core.params.body
        return tuple(render_frame(states[i], self._terrains[i], body.thigh_length, body.shank_length,
                                  contacts=contacts[i])
                     for i in range(self.num_envs))

    def close_extras(self, **kwargs: Any) -> None:
        return None

    # --- state save and restore -----------------------------------------------------------
    def _env_index(self, index: Any) -> int:
        return integer("index", index, 0, self.num_envs - 1)

    def get_state(self, index: int | None = None) -> dict[str, Any]:
        """A snapshot of every env, or of env ``index`` alone (see the class docstring), in
        the format ``envs.snapshot.VECTOR_SNAPSHOT`` declares."""
        envs = np.arange(self.num_envs) if index is None else np.array([self._env_index(index)])
        lanes = envs.tolist()
        return VECTOR_SNAPSHOT.write(
            self, index=None if index is None else lanes[0], core=self.core.get_state(envs),
            rngs=[rng_state(self._rngs[i]) for i in lanes],
            action_space_rng=rng_state(self.action_space.np_random) if index is None else None,
            autoreset=self._autoreset[envs].copy(), episode_open=self._episode_open[envs].copy(),
            terrain_specs=[self._terrain_specs[i] for i in lanes],
            curricula=None if self.curricula is None else [self.curricula[i].state_dict() for i in lanes])

    def _snapshot_envs(self, saved: Any, index: Any) -> np.ndarray:
        """The envs a snapshot of env ``saved`` (None: all) restores into with ``index``."""
        if saved is None:
            if index is not None:
                raise ValueError("index: an all-envs snapshot restores all envs; take get_state(index=i) "
                                 "to move one env")
            return np.arange(self.num_envs)
        return np.array([self._env_index(saved if index is None else index)])

    def check_state(self, snapshot: Any, index: int | None = None) -> np.ndarray:
        """The envs ``set_state(snapshot, index)`` restores, or the ``SnapshotError`` (a
        ``ValueError`` naming the field) it raises; changes nothing."""
        def core_part(value: Any, path: tuple[Any, ...], ctx: Context) -> np.ndarray:
            envs = self._snapshot_envs(ctx.record["index"], index)
            ctx.dims["k"] = len(envs)
            self.core.check_state(value, envs, path=path)
            return envs

        ctx = Context(owner=self, parts={"BipedEnvCore": core_part})
        VECTOR_SNAPSHOT.check(snapshot, (), ctx)
        return ctx.results["BipedEnvCore"]

    def set_state(self, snapshot: dict[str, Any], index: int | None = None) -> None:
        """Restore a ``get_state`` snapshot: an all-envs one (``index`` None), or a one-env
        one into its own env or env ``index``. Refused (``SnapshotError``, a ``ValueError``
        naming the field; nothing changed) for a snapshot of another env kind,
        configuration or format, or with any field malformed."""
        envs = self.check_state(snapshot, index)  # every part before any is restored
        self.core.set_state(snapshot["core"], envs, checked=True)
        for j, i in enumerate(envs.tolist()):
            self._rngs[i] = np.random.Generator(np.random.PCG64())
            set_rng_state(self._rngs[i], snapshot["rngs"][j], "rngs")
            self._terrains[i] = self.core.batch.terrains[i]
            self._terrain_specs[i] = snapshot["terrain_specs"][j]
            if self.curricula is not None:
                self.curricula[i].load_state_dict(snapshot["curricula"][j])
        if snapshot["action_space_rng"] is not None:
            set_rng_state(self.action_space.np_random, snapshot["action_space_rng"], "action_space_rng")
        self._autoreset[envs] = snapshot["autoreset"]
        self._obs = None  # restored envs observe anew
        self._episode_open[envs] = snapshot["episode_open"]

    def restore_episode(self, snapshot: dict[str, Any], index: int) -> None:
        """Restore a one-env ``get_state`` snapshot into env ``index`` (body, CPG,
        terrain, pending pushes, time) but keep that env's own generator and curriculum,
        so that its later episodes are the draws they would have been (the training
        shadow's hard-example replay restarts old episodes this way). Refused as
        ``set_state`` refuses, changing nothing."""
        i = self._env_index(index)
        own_rng = rng_state(self._rngs[i])
        own_curriculum = None if self.curricula is None else self.curricula[i].state_dict()
        self.set_state(snapshot, index=index)
        set_rng_state(self._rngs[i], own_rng)
        if own_curriculum is not None:
            self.curricula[i].load_state_dict(own_curriculum)
