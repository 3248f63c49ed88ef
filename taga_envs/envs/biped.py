"""``TagaBiped-v0``: the Taga biped with the agent as its higher center."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ..extras import require_pygame
from ..model import NOMINAL, BipedParams, Push
from ..model.layout import OBS_CONTACT_L, OBS_CONTACT_R
from .core import (
    ENV_DT,
    OBS_BOUND,
    OBS_SIZE,
    BipedEnvCore,
    RewardWeights,
    TerrainSource,
    episode_succeeded,
    resolve_terrain,
)
from .fastpath import (
    OUT_DISTANCE,
    OUT_DIVERGED,
    OUT_ENERGY,
    OUT_FELL,
    OUT_REWARD,
    OUT_SPEED,
    OUT_TD_LEFT,
    OUT_TD_RIGHT,
    OUT_TERMINATED,
    OUT_TIME,
    OUT_TRUNCATED,
    OUT_WORK,
)


def load_curriculum(curriculum: Any) -> Any:
    """A ``Curriculum`` from a Curriculum, a YAML path, or None."""
    if curriculum is None:
        return None
    from .curriculum import Curriculum

    if isinstance(curriculum, Curriculum):
        return curriculum
    if isinstance(curriculum, (str, Path)):
        return Curriculum.from_yaml(curriculum)
    raise ValueError(f"curriculum must be a Curriculum or a YAML path, got {curriculum!r}")


class TagaBipedEnv(gym.Env):
    """The Taga (1991) biped walking by its own CPG; the agent modulates the CPG.

    ## Description

    A 2-D walker whose six coupled neural oscillators drive hips, knees and ankles and
    entrain with the body and the ground (spec ``shared/spec/taga-model.md``). The agent
    is the higher center: every control step (20 ms) it sets the tonic drive u0, the
    sensory feedback gains a1-a8 and optionally a hip-only drive per side. It never
    commands joint torques. With action 0 the biped walks by itself (``NOMINAL``).

    ## Action space

    ``Box(-1, 1, (k,), float32)``; values outside are clipped, non-finite or mis-shaped
    actions raise ``ValueError``. Held for one control step.

    | index | meaning | mapping | modes |
    |---|---|---|---|
    | 0 | tonic drive u0 (all 12 neurons) | u0_nominal + 1.5 a | all |
    | 1-8 | sensory gains a1..a8 | nominal x 2**a (0.5x to 2x) | ``u0+gains``, ``u0+gains+hip`` |
    | 9, 10 | hip-only drive right, left (neurons 1-2, 3-4) | 1.0 a | ``u0+gains+hip`` |

    ## Observation space

    ``Box(-1e4, 1e4, (62,), float32)`` (clipped to the bounds):

    | index | observation | unit |
    |---|---|---|
    | 0 | hip height above the terrain under it | m |
    | 1-2 | hip velocity x, y | m/s |
    | 3-6 | link angles - pi/2: thigh R, shank R, thigh L, shank L | rad |
    | 7-10 | their angular velocities | rad/s |
    | 11-12 | knee angle (thigh - shank) R, L; > 0 hyperextended | rad |
    | 13-14 | ankle height above the terrain R, L | m |
    | 15-16 | ankle contact R, L | 0/1 |
    | 17-28 | neuron outputs y_1..y_12 | - |
    | 29-40 | adaptation v_1..v_12 | - |
    | 41 | current u0 | - |
    | 42-49 | current gain factors on a1..a8 | - |
    | 50-51 | current hip drives R, L | - |
    | 52-61 | terrain height 0.3, 0.6, ..., 3.0 m ahead of the hip, relative to under it | m |

    ## Rewards

    ``forward * dx/dt`` (or ``-forward * |dx/dt - target_speed|``) ``+ alive`` while up
    ``- energy * P`` with P = sum |torque x joint speed| (W, the metabolic cost)
    ``- fall`` once when it falls or diverges. Weights: ``RewardWeights`` (kwargs
    ``reward_weights`` or ``target_speed``); defaults 1.0, 0.5, 0.002, 10.

    ## Episode end

    Terminated when the hip drops below 0.6 m above the terrain (a fall) or the
    simulation diverges (``info["diverged"]``). Truncated after ``max_episode_steps``
    (default 1000 = 20 s).

    ## Info

    ``distance`` (m since reset), ``speed`` (m/s over the step), ``energy`` (J in the
    step), ``work`` (J since reset), ``touchdowns`` (right, left in the step), ``time``
    (s), ``fell``, ``diverged``, and with a curriculum ``level``.

    ## Arguments

    ``dt`` defaults to 2e-4 s, the stable RK4 bound, where NOMINAL's gait agrees with
    the reference step 1e-4 s to 0.1 % (``ENV_DT``); ``simulate`` keeps 1e-4.

    ``gym.make("TagaBiped-v0", terrain=..., action_mode="u0+gains", control_dt=0.02,
    dt=2e-4, params=NOMINAL, max_episode_steps=1000, reward_weights=None,
    target_speed=None, init_noise=0.0, pushes=(), curriculum=None, render_mode=None)``.
    ``terrain``: a ``Terrain``, a CLI spec (``"slope:0.1@3"``), or a callable
    ``rng -> Terrain`` drawn at every reset (seeded by ``reset(seed=...)``).
    ``curriculum``: a ``Curriculum`` or a path to ``configs/terrain/*.yaml``: each
    episode's terrain and pushes come from its current level, and the episode's success
    (truncated, not fallen, average speed >= 0.6 m/s) moves it.

    ## Version history

    * v0: initial release.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 50}

    def __init__(self, terrain: TerrainSource = None, *, action_mode: str = "u0+gains",
                 control_dt: float = 0.02, dt: float = ENV_DT, params: BipedParams = NOMINAL,
                 max_episode_steps: int = 1000, reward_weights: RewardWeights | None = None,
                 target_speed: float | None = None, init_noise: float = 0.0,
                 pushes: tuple[Push, ...] | list[Push] = (), curriculum: Any = None,
                 render_mode: str | None = None) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None")
        if render_mode is not None:
            require_pygame()  # fail here, naming the extra, not at the first frame
        self.core = BipedEnvCore(1, params=params, action_mode=action_mode, control_dt=control_dt,
                                 dt=dt, max_episode_steps=max_episode_steps, reward=reward_weights,
                                 target_speed=target_speed,
                                 init_noise=init_noise)
        self.terrain_source = terrain
        if not callable(terrain):  # a bad terrain spec fails here, not at the first reset
            resolve_terrain(terrain, np.random.default_rng(0))
        self.pushes = [p if isinstance(p, Push) else Push(*p) for p in pushes]
        self.curriculum = load_curriculum(curriculum)
        self.render_mode = render_mode
        self.metadata = dict(self.metadata, render_fps=int(round(1.0 / self.core.control_dt)))
        self.action_space = spaces.Box(-1.0, 1.0, (self.core.n_actions,), np.float32)
        self.observation_space = spaces.Box(-OBS_BOUND, OBS_BOUND, (OBS_SIZE,), np.float32)
        self._viewer = None
        self._episode_open = False

    def _episode_terrain(self) -> tuple[Any, list[Push]]:
        if self.curriculum is not None:
            return self.curriculum.sample(self.np_random)
        return resolve_terrain(self.terrain_source, self.np_random), self.pushes

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        terrain, pushes = self._episode_terrain()
        self.core.reset_biped(0, self.np_random, terrain, pushes)
        self._episode_open = True
        observed = self.core.observe()
        info = {"terrain": terrain}
        if self.curriculum is not None:
            info["level"] = self.curriculum.level_index
        if self.render_mode == "human":
            self.render()
        return observed["obs"][0], info

    def step(self, action):
        if not self._episode_open:
            raise RuntimeError("call reset() before step(), and again after the episode ended")
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (self.core.n_actions,):
            raise ValueError(f"action must have shape ({self.core.n_actions},) for action_mode "
                             f"{self.core.action_mode!r}, got {a.shape}")
        self.core.apply_actions(a[None])
        self.core.step()
        obs = self.core.observe()["obs"][0]
        out = self.core.outcome_matrix()[0].tolist()
        reward, terminated, truncated = out[OUT_REWARD], out[OUT_TERMINATED] > 0, out[OUT_TRUNCATED] > 0
        info = {"distance": out[OUT_DISTANCE], "speed": out[OUT_SPEED], "energy": out[OUT_ENERGY],
                "work": out[OUT_WORK], "touchdowns": np.array([out[OUT_TD_RIGHT], out[OUT_TD_LEFT]]),
                "time": out[OUT_TIME], "fell": out[OUT_FELL] > 0, "diverged": out[OUT_DIVERGED] > 0}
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
        probe = self.core.batch.probe()
        frame = render_frame(state, self.core.batch.terrains[0], body.thigh_length, body.shank_length,
                             contacts=probe[[OBS_CONTACT_R, OBS_CONTACT_L], 0] > 0.5,
                             text=f"t = {self.core.steps[0] * self.core.control_dt:5.2f} s  "
                                  f"x = {state[0]:5.2f} m")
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
