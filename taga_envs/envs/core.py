"""The shared engine of the Gymnasium envs: N bipeds, actions in, observations out.

``BipedEnvCore`` owns one ``BipedBatch`` and turns higher-center actions into drives,
steps the kernel one control step, and computes observations, rewards, terminations
and info for all N bipeds at once. ``TagaBipedEnv`` is a core of one,
``TagaBipedVectorEnv`` a core of N; neither re-implements anything.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from ..model import NOMINAL, BipedBatch, BipedParams, Flat, Push, Terrain, parse_terrain
from ..model.layout import (
    AUX_ACTIVE,
    AUX_DIVERGED,
    AUX_FELL,
    AUX_TD_COUNT_L,
    AUX_TD_COUNT_R,
    AUX_WORK,
    N_OBS,
    N_STATE,
    OBS_ANKLE,
    OBS_CONTACT_L,
    OBS_CONTACT_R,
    P_A,
    P_U0,
    P_U0_HIP_L,
    P_U0_HIP_R,
)
from . import fastpath
from .fastpath import (
    N_OUT,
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

ACTION_MODES = ("u0", "u0+gains", "u0+gains+hip")
ENV_DT = 2e-4
"""RK4 step of the envs (s): the stable bound of spec section 5. NOMINAL's gait there
agrees with dt = 1e-4 to 0.1 % (period 1.1844 vs 1.1846 s, stride 1.4958 vs 1.4946 m)
at half the cost; pass ``dt=1e-4`` for the reference step. Measured: no divergence in
20 000 random-action steps (29 episodes); a test runs 5 000."""
U0_RANGE = 1.5
"""Action +-1 moves the tonic drive u0 by +-1.5 around the nominal value."""
GAIN_OCTAVES = 1.0
"""Action +-1 multiplies a sensory gain by 2**(+-1): 0.5x to 2x, log scale."""
HIP_RANGE = 1.0
"""Action +-1 sets a hip-only drive (u0_hip, neurons 1-2 or 3-4) to +-1.0."""
PROFILE_POINTS = 10
PROFILE_AHEAD = 3.0
"""The terrain profile samples 10 heights from 0.3 m to 3.0 m ahead of the hip."""
PROFILE_OFFSETS = np.linspace(PROFILE_AHEAD / PROFILE_POINTS, PROFILE_AHEAD, PROFILE_POINTS)
OBS_SIZE = 62
OBS_BOUND = 1.0e4
"""Observations are clipped to +-OBS_BOUND (only a diverged biped could reach it)."""
DRIVE_ROWS = np.array([P_U0, P_U0_HIP_R, P_U0_HIP_L, *range(P_A, P_A + 8)])
OUTCOME_ROWS = (AUX_FELL, AUX_DIVERGED, AUX_WORK, AUX_TD_COUNT_R, AUX_TD_COUNT_L)
SUCCESS_SPEED = 0.6
"""An episode succeeds (for curricula) if it is truncated, not ended, and the biped
averaged at least this speed (m/s): standing still is not walking."""

TerrainSource = Terrain | str | Callable[[np.random.Generator], Terrain] | None


@dataclass(frozen=True)
class RewardWeights:
    """Reward = forward * (dx/dt, or -|dx/dt - target_speed|) + alive
    - energy * (sum |torque x joint speed|, W) - fall (once, on a fall or divergence)."""

    forward: float = 1.0
    alive: float = 0.5
    energy: float = 0.002
    fall: float = 10.0
    target_speed: float | None = None

    def __post_init__(self) -> None:
        for name in ("forward", "alive", "energy", "fall"):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
                raise ValueError(f"reward weight {name} must be a finite number >= 0, got {value!r}")
        if self.target_speed is not None and not (0.0 < self.target_speed < 5.0):
            raise ValueError(f"target_speed must be in (0, 5) m/s, got {self.target_speed!r}")


def action_size(mode: str) -> int:
    if mode not in ACTION_MODES:
        raise ValueError(f"action_mode must be one of {ACTION_MODES}, got {mode!r}")
    return {"u0": 1, "u0+gains": 9, "u0+gains+hip": 11}[mode]


def resolve_terrain(source: TerrainSource, rng: np.random.Generator) -> Terrain:
    """A ``Terrain`` from a terrain kwarg: Terrain, CLI spec string, callable(rng) or None."""
    if source is None:
        return Flat()
    if isinstance(source, Terrain):
        return source
    if isinstance(source, str):
        return parse_terrain(source)
    if callable(source):
        terrain = source(rng)
        if not isinstance(terrain, Terrain):
            raise ValueError("a terrain callable must return a Terrain")
        return terrain
    raise ValueError(f"terrain must be a Terrain, a spec string or a callable, got {source!r}")


def episode_succeeded(truncated: bool, terminated: bool, distance: float, time: float,
                      control_dt: float) -> bool:
    """An episode walked if it was truncated, not ended, at >= ``SUCCESS_SPEED`` m/s
    average (``distance`` m over ``time`` s)."""
    return truncated and not terminated and distance / max(time, control_dt) >= SUCCESS_SPEED


class BipedEnvCore:
    """N bipeds under higher-center control; everything vectorized over N.

    Args:
        n: number of bipeds.
        params: the nominal ``BipedParams`` (action 0 means these).
        action_mode: ``"u0"``, ``"u0+gains"`` or ``"u0+gains+hip"``.
        control_dt: seconds per env step (a whole number of ``dt``), default 0.02.
        dt: RK4 step (s), default ``ENV_DT``.
        max_episode_steps: truncation (env steps).
        reward: ``RewardWeights``; ``target_speed`` (m/s) overrides its target.
        init_noise: std (rad) of noise on the initial link angles, drawn per reset.
    """

    def __init__(self, n: int, *, params: BipedParams = NOMINAL, action_mode: str = "u0+gains",
                 control_dt: float = 0.02, dt: float = ENV_DT, max_episode_steps: int = 1000,
                 reward: RewardWeights | None = None, target_speed: float | None = None,
                 init_noise: float = 0.0) -> None:
        if not isinstance(params, BipedParams):
            raise ValueError("params must be a BipedParams")
        self.n_actions = action_size(action_mode)
        self.action_mode = action_mode
        self.params = params
        self.batch = BipedBatch(params, Flat(), dt=dt, n=n)
        steps = control_dt / self.batch.dt
        if not (isinstance(control_dt, (int, float)) and math.isfinite(control_dt) and control_dt > 0
                and abs(steps - round(steps)) < 1e-6 and round(steps) >= 1):
            raise ValueError(f"control_dt = {control_dt!r} must be a positive multiple of dt = {dt}")
        self.substeps = int(round(steps))
        self.control_dt = self.substeps * self.batch.dt
        if not isinstance(max_episode_steps, (int, np.integer)) or max_episode_steps < 1:
            raise ValueError(f"max_episode_steps must be an integer >= 1, got {max_episode_steps!r}")
        self.max_episode_steps = int(max_episode_steps)
        reward = reward if reward is not None else RewardWeights()
        if not isinstance(reward, RewardWeights):
            raise ValueError("reward_weights must be a RewardWeights")
        self.reward = reward if target_speed is None else replace(reward, target_speed=target_speed)
        if not (isinstance(init_noise, (int, float)) and 0.0 <= init_noise <= 0.2):
            raise ValueError(f"init_noise must be in [0, 0.2] rad, got {init_noise!r}")
        self.init_noise = float(init_noise)
        self.n = n
        self.nominal_gains = np.asarray(params.feedback.as_tuple())
        self.u0 = np.full(n, params.u0)
        self.gain_factors = np.ones((n, 8))
        self.hip_drive = np.zeros((n, 2))
        self.steps = np.zeros(n, dtype=np.int64)
        self.start_x = np.zeros(n)
        self._prev_x = np.zeros(n)
        self._prev_work = np.zeros(n)
        self._prev_td = np.zeros((n, 2))
        self._ended = np.zeros(n, dtype=bool)
        self._bound: BipedBatch | None = None  # the batch the index arrays below belong to

    # --- flat indices of this core's batch (the pair env swaps the batch in) ------------
    def _bind(self) -> None:
        """Index arrays and buffers for the numba helpers, built once per batch."""
        batch = self.batch
        if self._bound is batch:
            return
        self._state_index = np.ascontiguousarray(batch._index(batch.state, np.arange(N_STATE)))
        self._hip_x_index = np.ascontiguousarray(self._state_index[:, 0])
        self._aux_index = np.ascontiguousarray(batch._index(batch.aux, np.asarray(OUTCOME_ROWS)))
        self._drive_index = np.ascontiguousarray(batch._index(batch.params, DRIVE_ROWS))
        self._probe = np.zeros((N_OBS, self.n))
        self._points = np.zeros((self.n, 3 + PROFILE_POINTS))
        self._ground = np.zeros_like(self._points)
        self._slope = np.zeros_like(self._points)
        self._bound = batch

    # --- actions ----------------------------------------------------------------------
    def apply_actions(self, actions: np.ndarray) -> None:
        """Map actions ``(N, n_actions)`` in [-1, 1] (clipped) to the drives:
        u0 = nominal + ``U0_RANGE`` a0, gain factors 2**(``GAIN_OCTAVES`` a1..a8),
        hip drives ``HIP_RANGE`` a9, a10."""
        a = np.ascontiguousarray(actions, dtype=np.float64)
        if a.shape != (self.n, self.n_actions):
            raise ValueError(f"action must have shape {(self.n, self.n_actions)} for action_mode "
                             f"{self.action_mode!r}, got {np.shape(actions)}")
        self._bind()
        # float() / int() at every call: numba compiles one specialization per argument
        # type, and an int or an np.float32 here would compile the helper again.
        if not fastpath.apply_actions(a, float(self.params.u0), U0_RANGE, GAIN_OCTAVES, HIP_RANGE,
                                      self.nominal_gains, self.u0, self.gain_factors, self.hip_drive,
                                      self.batch.params.reshape(-1), self._drive_index):
            raise ValueError("action must be finite (got NaN or inf)")

    def _write_drives(self) -> None:
        self._bind()
        fastpath.write_drives(self.u0, self.hip_drive, self.gain_factors, self.nominal_gains,
                              self.batch.params.reshape(-1), self._drive_index)

    # --- reset ------------------------------------------------------------------------
    def reset_biped(self, i: int, rng: np.random.Generator, terrain: Terrain,
                    pushes: Sequence[Push] = ()) -> None:
        """Start biped ``i`` anew on ``terrain`` with nominal drives."""
        self.batch.set_terrain(i, terrain)
        self.batch.reset([i])
        if self.init_noise > 0:
            state = self.batch.state_matrix()[i]
            state[2:6] += rng.normal(0.0, self.init_noise, 4)
            self.batch.reset([i], state=state[None, :])
        self.batch.set_pushes(i, pushes)
        self.u0[i] = self.params.u0
        self.gain_factors[i] = 1.0
        self.hip_drive[i] = 0.0
        self._write_drives()
        self.steps[i] = 0
        x = self.batch.state_matrix()[i, 0]
        self.start_x[i] = self._prev_x[i] = x
        self._prev_work[i] = 0.0
        self._prev_td[i] = 0.0
        self._ended[i] = False

    # --- stepping ---------------------------------------------------------------------
    def step(self, hold: np.ndarray | None = None) -> None:
        """One control step for every biped; ``hold`` marks bipeds not to integrate."""
        if hold is not None and hold.any():
            active = self.batch.aux_row(AUX_ACTIVE)
            self.batch.set_aux_row(AUX_ACTIVE, np.where(hold, 0.0, active))
            self.batch.step(self.substeps)
            after = self.batch.aux_row(AUX_ACTIVE)
            self.batch.set_aux_row(AUX_ACTIVE, np.where(hold, active, after))
            self.steps += (~hold).astype(np.int64)
        else:
            self.batch.step(self.substeps)
            self.steps += 1

    def observe(self) -> dict[str, np.ndarray]:
        """Observations ``(N, 62)`` float32 (table in ``TagaBipedEnv``), clipped to
        +-``OBS_BOUND``, with the terrain under the hip, under the ankles and
        ``PROFILE_OFFSETS`` ahead evaluated by the kernel's own terrain code."""
        self._bind()
        state = self.batch.state.reshape(-1)
        self.batch.probe(self._probe)
        fastpath.profile_points(state, self._hip_x_index, self._probe, OBS_ANKLE, PROFILE_OFFSETS,
                                self._points)
        self.batch.terrain_at(self._points, out=(self._ground, self._slope))
        obs = np.empty((self.n, OBS_SIZE), dtype=np.float32)
        fastpath.assemble_observation(state, self._state_index, self._probe, self._ground, self.u0,
                                      self.gain_factors, self.hip_drive, OBS_ANKLE, OBS_CONTACT_R,
                                      OBS_CONTACT_L, OBS_BOUND, obs)
        return {"obs": obs}

    def outcome_matrix(self) -> np.ndarray:
        """Rewards, ends and info figures since the last call, ``(N, N_OUT)`` with the
        columns ``fastpath.OUT_*``; cheaper than ``outcome`` for one biped."""
        self._bind()
        w = self.reward
        out = np.empty((self.n, N_OUT))
        fastpath.step_outcome(self.batch.state.reshape(-1), self._hip_x_index, self.batch.aux.reshape(-1),
                              self._aux_index, self.steps, int(self.max_episode_steps), self.start_x,
                              self._prev_x, self._prev_work, self._prev_td, self._ended,
                              float(self.control_dt), float(w.forward), float(w.alive), float(w.energy),
                              float(w.fall), math.nan if w.target_speed is None else float(w.target_speed),
                              out)
        return out

    def outcome(self) -> dict[str, np.ndarray]:
        """Rewards, terminations, truncations and info pieces since the last call."""
        out = self.outcome_matrix()
        return {"reward": out[:, OUT_REWARD], "terminated": out[:, OUT_TERMINATED] > 0,
                "truncated": out[:, OUT_TRUNCATED] > 0, "fell": out[:, OUT_FELL] > 0,
                "diverged": out[:, OUT_DIVERGED] > 0, "speed": out[:, OUT_SPEED],
                "energy": out[:, OUT_ENERGY], "distance": out[:, OUT_DISTANCE], "work": out[:, OUT_WORK],
                "touchdowns": out[:, OUT_TD_RIGHT:OUT_TD_LEFT + 1], "time": out[:, OUT_TIME]}

    def success(self, i: int, outcome: dict[str, np.ndarray]) -> bool:
        """Whether biped ``i``'s finished episode walked (for curricula)."""
        return episode_succeeded(bool(outcome["truncated"][i]), bool(outcome["terminated"][i]),
                                 float(outcome["distance"][i]), float(outcome["time"][i]), self.control_dt)

    def frame_states(self) -> np.ndarray:
        """(N, 36) states for rendering."""
        return self.batch.state_matrix()

