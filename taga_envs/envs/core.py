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
    OBS_ANKLE,
    OBS_CONTACT_L,
    OBS_CONTACT_R,
    P_A,
    P_U0,
    P_U0_HIP_L,
    P_U0_HIP_R,
    STATE_U,
    STATE_V,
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

    # --- actions ----------------------------------------------------------------------
    def apply_actions(self, actions: np.ndarray) -> None:
        """Map actions ``(N, n_actions)`` in [-1, 1] (clipped) to the drives."""
        a = np.asarray(actions, dtype=np.float64)
        if a.shape != (self.n, self.n_actions):
            raise ValueError(f"action must have shape {(self.n, self.n_actions)} for action_mode "
                             f"{self.action_mode!r}, got {np.shape(actions)}")
        if not np.all(np.isfinite(a)):
            raise ValueError("action must be finite (got NaN or inf)")
        a = np.clip(a, -1.0, 1.0)
        self.u0 = self.params.u0 + U0_RANGE * a[:, 0]
        if self.n_actions >= 9:
            self.gain_factors = np.exp2(GAIN_OCTAVES * a[:, 1:9])
        if self.n_actions == 11:
            self.hip_drive = HIP_RANGE * a[:, 9:11]
        self._write_drives()

    def _write_drives(self) -> None:
        # Finite by construction (clipped finite actions), so one direct write suffices.
        values = np.concatenate([self.u0[:, None], self.hip_drive,
                                 self.nominal_gains * self.gain_factors], axis=1)
        self.batch.put_rows(self.batch.params, DRIVE_ROWS, values)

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
        else:
            self.batch.step(self.substeps)
        self.steps += 1 if hold is None else (~hold).astype(np.int64)

    def observe(self) -> dict[str, np.ndarray]:
        """Observations ``(N, 62)`` float32 and the raw pieces the reward and info use."""
        state = self.batch.state_matrix()
        probe = self.batch.probe()
        hip_x = state[:, 0]
        ahead = hip_x[:, None] + PROFILE_OFFSETS
        ankle_x = probe[[OBS_ANKLE, OBS_ANKLE + 2]].T
        points = np.concatenate([hip_x[:, None], ankle_x, ahead], axis=1)
        ground, _ = self.batch.terrain_at(points)
        hip_ground = ground[:, 0]
        obs = np.empty((self.n, OBS_SIZE))
        obs[:, 0] = state[:, 1] - hip_ground
        obs[:, 1:3] = state[:, 6:8]
        obs[:, 3:7] = state[:, 2:6] - 0.5 * np.pi
        obs[:, 7:11] = state[:, 8:12]
        obs[:, 11] = state[:, 2] - state[:, 3]
        obs[:, 12] = state[:, 4] - state[:, 5]
        obs[:, 13] = probe[OBS_ANKLE + 1] - ground[:, 1]
        obs[:, 14] = probe[OBS_ANKLE + 3] - ground[:, 2]
        obs[:, 15] = probe[OBS_CONTACT_R]
        obs[:, 16] = probe[OBS_CONTACT_L]
        obs[:, 17:29] = np.maximum(state[:, STATE_U:STATE_U + 12], 0.0)
        obs[:, 29:41] = state[:, STATE_V:STATE_V + 12]
        obs[:, 41] = self.u0
        obs[:, 42:50] = self.gain_factors
        obs[:, 50:52] = self.hip_drive
        obs[:, 52:62] = ground[:, 3:] - hip_ground[:, None]
        return {"obs": np.clip(obs, -OBS_BOUND, OBS_BOUND).astype(np.float32), "state": state}

    def outcome(self, state: np.ndarray) -> dict[str, np.ndarray]:
        """Rewards, terminations, truncations and info pieces since the last call."""
        fell, diverged, work, td_right, td_left = self.batch.aux_rows(OUTCOME_ROWS).T
        x = state[:, 0]
        speed = (x - self._prev_x) / self.control_dt
        energy = work - self._prev_work
        fell = fell > 0
        diverged = diverged > 0
        terminated = fell | diverged
        w = self.reward
        progress = speed if w.target_speed is None else -np.abs(speed - w.target_speed)
        reward = w.forward * progress + w.alive * (~terminated) - w.energy * energy / self.control_dt
        reward = reward - w.fall * (terminated & ~self._ended)
        touchdowns = np.stack([td_right, td_left], axis=1)
        new_td = touchdowns - self._prev_td
        self._prev_x, self._prev_work, self._prev_td = x.copy(), work.copy(), touchdowns
        truncated = (self.steps >= self.max_episode_steps) & ~terminated
        self._ended = self._ended | terminated
        return {"reward": reward, "terminated": terminated, "truncated": truncated,
                "fell": fell, "diverged": diverged, "speed": speed, "energy": energy,
                "distance": x - self.start_x, "work": work.copy(),
                "touchdowns": new_td, "time": self.steps * self.control_dt}

    def success(self, i: int, outcome: dict[str, np.ndarray]) -> bool:
        """Whether biped ``i``'s finished episode walked (for curricula)."""
        duration = max(float(outcome["time"][i]), self.control_dt)
        return bool(outcome["truncated"][i] and not outcome["terminated"][i]
                    and outcome["distance"][i] / duration >= SUCCESS_SPEED)

    def frame_states(self) -> np.ndarray:
        """(N, 36) states for rendering."""
        return self.batch.state_matrix()

