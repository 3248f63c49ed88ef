"""``TagaBiped-v0``: the Taga biped with the agent as its higher center."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ..extras import require_pygame
from ..model import MAX_PUSHES, NOMINAL, BipedParams, Push, Terrain
from ..model.batch import check_pushes
from ..model.snapshot import Context
from ..validation import action_array, integer
from .core import (
    CONTROL_DT,
    ENV_DT,
    OBS_BOUND,
    OBS_SIZE,
    BipedEnvCore,
    RenderModes,
    RewardWeights,
    TerrainSource,
    check_curriculum_conflicts,
    check_render_mode,
    check_reset_options,
    episode_succeeded,
    resolve_terrain,
    rng_state,
    set_rng_state,
    terrain_spec,
)
from .curriculum import load_curriculum  # noqa: F401 - its old home, kept importable
from .fastpath import OUT_REWARD, OUT_TERMINATED, OUT_TRUNCATED
from .observation import BIPED_OBSERVATION
from .snapshot import BIPED_SNAPSHOT

RENDER_MODES = ("human", "rgb_array")


def env_pushes(pushes: Any) -> list[Push]:
    """The ``pushes`` kwarg as a list of ``Push`` (at most ``MAX_PUSHES`` per episode)."""
    return check_pushes("pushes", pushes, MAX_PUSHES)


class TagaBipedEnv(gym.Env):
    """The Taga (1991) biped walking by its own CPG; the agent modulates the CPG.

    ## Description

    A 2-D walker whose six coupled neural oscillators drive hips, knees and ankles and
    entrain with the body and the ground (the model: ``docs/model.md``). The agent
    is the higher center: every control step (20 ms) it sets the tonic drive u0, the
    sensory feedback gains a1-a8 and optionally a hip-only drive per side. It never
    commands joint torques. With action 0 the biped walks by itself (``NOMINAL``).

    ## Action Space

    ``Box(-1, 1, (k,), float32)``; values outside are clipped, non-finite or mis-shaped
    actions raise ``ValueError``. Held for one control step.

    | index | meaning | mapping | modes |
    |---|---|---|---|
    | 0 | tonic drive u0 (all 12 neurons) | u0_nominal + 1.5 a | all |
    | 1-8 | sensory gains a1..a8 | nominal x 2**a (0.5x to 2x) | ``u0+gains``, ``u0+gains+hip`` |
    | 9, 10 | hip-only drive right, left (neurons 1-2, 3-4) | 1.0 a | ``u0+gains+hip`` |

    ## Observation Space

    ``Box(-1e4, 1e4, (62,), float32)`` (clipped to the bounds; ``envs.observation``):

    {observation_table}

    ## Rewards

    ``forward * dx/dt`` (or ``-forward * |dx/dt - target_speed|``) ``+ alive`` while up
    ``- energy * P`` with P = sum |torque x joint speed| (W, the metabolic cost)
    ``- fall`` once when it falls or diverges. Weights: ``RewardWeights`` (kwargs
    ``reward_weights`` or ``target_speed``); defaults 1.0, 0.5, 0.002, 10.

    ## Starting State

    The hip at x = 0, 1.09 m above the terrain there, at rest; the right thigh and shank
    at link angle 0.45 pi (ankle ahead of the hip), the left ones at 0.57 pi (pi/2 is
    straight down); every neuron's u and v at 0; nominal drives and gains. ``init_noise``
    adds Gaussian noise of that std (rad) to the four link angles. A callable terrain, or
    a curriculum level's terrain and pushes, is drawn at every reset from
    ``reset(seed=...)``'s generator: the same seed replays the same episode bit for bit.

    ## Episode End

    Terminated when the hip drops below 0.6 m above the terrain (a fall) or the
    simulation diverges (``info["diverged"]``). Truncated after ``max_episode_steps``
    (default 1000 = 20 s). ``gym.make`` registers that default
    (``env.spec.max_episode_steps == 1000``) and takes ``max_episode_steps=...`` for its
    ``TimeLimit`` wrapper, which then truncates (the env made by ``gym.make`` leaves it
    to the wrapper). With a curriculum every episode end is recorded once: a fall, the
    env's own truncation, and an episode cut by ``reset()`` (a ``TimeLimit``
    truncation), the last judged as a truncation.

    ## Info

    The same keys after ``reset`` (zeros) and ``step``, in the single and the vector env:
    ``distance`` (m since reset), ``speed`` (m/s over the step), ``energy`` (J in the
    step), ``work`` (J since reset), ``touchdowns`` (right, left in the step), ``time``
    (s), ``fell``, ``diverged``, and with a curriculum ``level``. Values are numbers,
    bools and arrays of one dtype and shape per key (TorchRL's spec readers need that).
    The episode's terrain as its ``parse_terrain`` spec string (``Terrain.spec_string()``)
    is ``env.unwrapped.terrain_spec`` (the vector env: ``terrain_specs``).

    ## State save and restore

    ``snapshot = env.get_state()`` returns a small picklable dict (numpy arrays of the
    body and neural state, the kernel's bookkeeping, drives and pending pushes; the
    terrain, the env's RNG state, the action space's RNG state, the curriculum's
    position); ``env.set_state(snapshot)`` puts the env back there, and it continues bit
    for bit (same observations, rewards, infos, and after the next ``reset`` the same
    episode draws). A snapshot of another env kind, action mode, ``dt``,
    ``control_dt``, ``params``, curriculum or format, or with any field malformed, is
    refused with a ``ValueError`` naming the field, the env unchanged (the declared
    format: ``envs.snapshot``). For model-predictive control, tree search and
    checkpoints of long runs.

    ## Arguments

    ``dt`` defaults to 2e-4 s, the stable RK4 bound, where NOMINAL's gait agrees with
    the reference step 1e-4 s to 0.1 % (``ENV_DT``); ``simulate`` keeps 1e-4. Bounds:
    ``dt`` in [1e-6, 2e-4] s, ``control_dt`` a whole number of ``dt`` up to 1 s,
    ``max_episode_steps`` in [1, 1e9], ``init_noise`` in [0, 0.2] rad, at most 4
    pushes. Every bad argument raises a ``ValueError`` naming it (an
    ``InputTypeError``, also a ``TypeError``, when its type is wrong).

    ``gym.make("TagaBiped-v0", terrain=..., action_mode="u0+gains", control_dt=0.02,
    dt=2e-4, params=NOMINAL, max_episode_steps=1000, reward_weights=None,
    target_speed=None, init_noise=0.0, pushes=(), curriculum=None, action_deadzone=0.0,
    render_mode=None)``. ``action_deadzone`` in [0, 0.5): every action component with
    |a| at most this acts as 0 (the nominal CPG), larger ones shifted and rescaled so that
    |a| = 1 still acts as 1 (``envs.core.deadband``; the action price uses the result).
    ``terrain``: a ``Terrain``, a CLI spec (``"slope:0.1@3"``), or a callable
    ``rng -> Terrain`` drawn at every reset (seeded by ``reset(seed=...)``).
    ``curriculum``: a ``Curriculum``, a curriculum YAML path or a shipped name (``"slopes"``): each
    episode's terrain and pushes come from its current level, and the episode's success
    (truncated, not fallen, average speed >= 0.6 m/s) moves it.

    Refused together, with a ``ValueError`` naming both (one would override the other
    without a word): ``terrain`` or ``pushes`` with ``curriculum`` (its levels draw every
    episode's terrain and pushes), and ``target_speed`` with a ``reward_weights`` that has
    a ``target_speed`` of its own.

    ## Version History

    * v0: initial release.
    """

    metadata = {"render_modes": RenderModes(["human", "rgb_array"]), "render_fps": 50}
    _spec: Any = None

    def __init__(self, terrain: TerrainSource = None, *, action_mode: str = "u0+gains",
                 control_dt: float = CONTROL_DT, dt: float = ENV_DT, params: BipedParams = NOMINAL,
                 max_episode_steps: int | None = 1000, reward_weights: RewardWeights | None = None,
                 target_speed: float | None = None, init_noise: float = 0.0,
                 pushes: tuple[Push, ...] | list[Push] = (), curriculum: Any = None,
                 action_deadzone: float = 0.0, render_mode: str | None = None) -> None:
        render_mode = check_render_mode(render_mode, RENDER_MODES)
        check_curriculum_conflicts(curriculum, terrain=terrain, pushes=pushes)
        if render_mode is not None:
            require_pygame()  # fail here, naming the extra, not at the first frame
        self.core = BipedEnvCore(1, params=params, action_mode=action_mode, control_dt=control_dt,
                                 dt=dt, max_episode_steps=max_episode_steps, reward=reward_weights,
                                 target_speed=target_speed,
                                 init_noise=init_noise, action_deadzone=action_deadzone)
        self.terrain_source = terrain
        if not callable(terrain) or isinstance(terrain, Terrain):  # a bad spec fails here, not at reset
            resolve_terrain(terrain, np.random.default_rng(0))
        self.pushes = env_pushes(pushes)
        self.curriculum = load_curriculum(curriculum)
        self.render_mode = render_mode
        self.metadata = dict(self.metadata, render_fps=int(round(1.0 / self.core.control_dt)))
        self.action_space = spaces.Box(-1.0, 1.0, (self.core.n_actions,), np.float32)
        self.observation_space = spaces.Box(-OBS_BOUND, OBS_BOUND, (OBS_SIZE,), np.float32)
        self._viewer = None
        self._episode_open = False
        self._terrain_spec = "flat"

    @property
    def spec(self) -> Any:
        """The ``EnvSpec`` ``gym.make`` made this env from (None when built directly)."""
        return self._spec

    @spec.setter
    def spec(self, value: Any) -> None:
        # gym.make sets the spec right after building the env and gives the episode length
        # (its max_episode_steps, or the registered 1000) to its own TimeLimit wrapper, never
        # to the env; with no explicit env kwarg the env leaves truncation to that wrapper, so
        # that the two never disagree (the curriculum sees the wrapper's cut at reset()).
        self._spec = value
        if value is not None and "max_episode_steps" not in (getattr(value, "kwargs", None) or {}):
            self.core.max_episode_steps = None

    @property
    def terrain_spec(self) -> str:
        """The episode's terrain as its ``parse_terrain`` spec string (``"slope:0.05@3.0"``);
        kept out of the info, which is numeric only (``env.unwrapped.terrain_spec``, or
        ``get_attr("terrain_spec")`` of a Gymnasium vector env)."""
        return self._terrain_spec

    @property
    def max_episode_steps(self) -> int | None:
        """The env's own truncation (env steps); None under ``gym.make`` (its TimeLimit truncates)."""
        return self.core.max_episode_steps

    def _episode_terrain(self) -> tuple[Any, list[Push]]:
        if self.curriculum is not None:
            return self.curriculum.sample(self.np_random)
        return resolve_terrain(self.terrain_source, self.np_random), self.pushes

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        check_reset_options(options)
        seed = None if seed is None else integer("seed", seed, 0)  # numpy ints too, bools refused
        if self._episode_open and self.curriculum is not None and self.core.steps[0] > 0:
            self.curriculum.record(self.core.cut_success(0))  # cut by a TimeLimit or an early reset
        super().reset(seed=seed)
        terrain, pushes = self._episode_terrain()
        self.core.reset_biped(0, self.np_random, terrain, pushes)
        self._episode_open = True
        self._terrain_spec = terrain_spec(terrain)
        observed = self.core.observe()
        info = self.core.info_row(self.core.reset_outcome()[0])
        if self.curriculum is not None:
            info["level"] = self.curriculum.level_index
        if self.render_mode == "human":
            self.render()
        return observed["obs"][0], info

    def step(self, action):
        if not self._episode_open:
            raise RuntimeError("call reset() before step(), and again after the episode ended")
        n_actions = self.core.n_actions
        a = action_array("action", action, (n_actions,), f" for action_mode {self.core.action_mode!r}")
        self.core.apply_actions(a[None])
        self.core.step()
        observed, out = self.core.observe()["obs"], self.core.outcome_matrix()
        self.core.contain(observed, out)  # nothing non-finite leaves a step
        obs, row = observed[0], out[0]
        reward = float(row[OUT_REWARD])
        terminated, truncated = bool(row[OUT_TERMINATED] > 0), bool(row[OUT_TRUNCATED] > 0)
        info = self.core.info_row(row)
        if self.curriculum is not None:
            if terminated or truncated:
                self.curriculum.record(episode_succeeded(truncated, terminated, info["distance"],
                                                         info["time"], self.core.control_dt))
            info["level"] = self.curriculum.level_index
        if terminated or truncated:
            self._episode_open = False
        if self.render_mode == "human":
            self.render()
        return obs, reward, terminated, truncated, info

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' or 'human'")
            return None
        from ..render.frames import render_frame

        state = self.core.frame_states()[0]
        body = self.core.params.body
        frame = render_frame(state, self.core.batch.terrains[0], body.thigh_length, body.shank_length,
                             contacts=self.core.batch.contacts()[0],
                             text=f"t = {self.core.steps[0] * self.core.control_dt:5.2f} s  "
                                  f"x = {self.core.batch.hip_x[0]:5.2f} m")
        if self.render_mode == "rgb_array":
            return frame
        if self._viewer is None:
            from ..render.viewer import HumanViewer

            self._viewer = HumanViewer()
        self._viewer.show(frame, self.metadata["render_fps"])
        return None

    def close(self) -> None:
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None

    # --- state save and restore -----------------------------------------------------------
    def get_state(self) -> dict[str, Any]:
        """A small picklable snapshot of the env (see "State save and restore" above) in
        the format ``envs.snapshot.BIPED_SNAPSHOT`` declares."""
        return BIPED_SNAPSHOT.write(
            self, core=self.core.get_state(np.arange(1)), rng=rng_state(self.np_random),
            action_space_rng=rng_state(self.action_space.np_random), episode_open=self._episode_open,
            terrain_spec=self._terrain_spec,
            curriculum=None if self.curriculum is None else self.curriculum.state_dict())

    def check_state(self, snapshot: Any) -> None:
        """Raise the ``SnapshotError`` (a ``ValueError`` naming the field) ``set_state``
        would raise for ``snapshot``; changes nothing."""
        lanes = np.arange(1)
        parts = {"BipedEnvCore": lambda value, path, ctx: self.core.check_state(value, lanes, path=path)}
        BIPED_SNAPSHOT.check(snapshot, (), Context(owner=self, parts=parts))

    def set_state(self, snapshot: dict[str, Any]) -> None:
        """Restore a ``get_state`` snapshot; the env continues bit for bit from there.
        Refused (``SnapshotError``, a ``ValueError`` naming the field; the env unchanged)
        for a snapshot of another env kind, configuration or format, or with any field
        malformed."""
        self.check_state(snapshot)  # every part before any is restored: a refused snapshot changes nothing
        self.core.set_state(snapshot["core"], np.arange(1), checked=True)
        set_rng_state(self.np_random, snapshot["rng"])
        set_rng_state(self.action_space.np_random, snapshot["action_space_rng"], "action_space_rng")
        if self.curriculum is not None:
            self.curriculum.load_state_dict(snapshot["curriculum"])
        self._episode_open = bool(snapshot["episode_open"])
        self._terrain_spec = snapshot["terrain_spec"]


TagaBipedEnv.__doc__ = TagaBipedEnv.__doc__.replace(
    "{observation_table}", BIPED_OBSERVATION.table().replace("\n", "\n    "))
