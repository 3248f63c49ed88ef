"""The shared engine of the Gymnasium envs: N bipeds, actions in, observations out.

``BipedEnvCore`` owns one ``BipedBatch`` and turns higher-center actions into drives,
steps the kernel one control step, and computes observations, rewards, terminations
and info for all N bipeds at once. ``TagaBipedEnv`` is a core of one,
``TagaBipedVectorEnv`` a core of N; neither re-implements anything.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ..analysis.gait import MIN_WALKING_SPEED
from ..config import Config, number, optional
from ..config import choice as choice_field
from ..model import NOMINAL, BipedBatch, BipedParams, Flat, Push, Terrain, parse_terrain
from ..model.batch import INTERRUPT_WORK
from ..model.fields import PROBE_FIELDS, perturb_link_angles
from ..model.snapshot import Context, check_rng_state
from ..validation import InputTypeError, choice, integer, real, show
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
from .observation import BIPED_OBSERVATION, PROBE_INPUTS, STATE_INPUTS, fastpath_columns

ACTION_MODES = ("u0", "u0+gains", "u0+gains+hip")
ACTION_NORMS = ("squared", "absolute")  # RewardWeights.action_norm: the action price on a**2 or |a|
ENV_DT = 2e-4
"""RK4 step of the envs (s): the stable bound ``model.params.DT_MAX``
(why: ``docs/rationale/integration.md``)."""
CONTROL_DT = 0.02
"""Default control step of every env (s): one action per 20 ms, 100 RK4 steps of ``ENV_DT``."""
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
OBS_SIZE = BIPED_OBSERVATION.size
"""Length of the biped observation (62; ``observation.BIPED_OBSERVATION``)."""
OBS_BOUND = 1.0e4
"""Observations are clipped to +-OBS_BOUND (only a diverged biped could reach it)."""
DRIVE_INPUTS = ("u0", "u0_hip_right", "u0_hip_left", *(f"gain_{k + 1}" for k in range(8)))
"""The drive fields ``fastpath.write_drives`` writes, in its column order."""
OUTCOME_INPUTS = ("fell", "diverged", "work", "td_count_right", "td_count_left")
"""The bookkeeping fields ``fastpath.step_outcome`` reads, in its column order."""
REWARD_WEIGHT_MAX = 1.0e6
"""Largest reward weight (``RewardWeights``, ``pair.PairRewardWeights``). The kernel flags
a biped diverged before a position passes ``kernel.DIVERGENCE_BOUND`` or a speed
``kernel.VELOCITY_BOUND``, so every reward term stays far inside the float range at this
weight: no valid configuration gives a reward of inf (at 1e308 the first step did)."""
SUCCESS_SPEED = MIN_WALKING_SPEED
"""An episode succeeds (for curricula) if it is truncated, not ended, and the biped
averaged at least this speed (m/s): standing still is not walking."""
CONTROL_DT_MAX = 1.0
"""Longest control step (s): with ``dt >= DT_MIN`` one env step is at most 1e6 RK4 steps."""
MAX_EPISODE_STEPS = 10**9
"""Largest ``max_episode_steps`` (the kernel counts steps in int64 and float64)."""
NO_STEP_LIMIT = 2**62
"""The step limit handed to the kernel helpers when the env itself does not truncate
(``max_episode_steps=None``: a ``TimeLimit`` wrapper does)."""

_PROBE_ROWS = np.array([PROBE_FIELDS[name] for name in PROBE_INPUTS], dtype=np.int64)
_OBS_COLUMNS = np.array(fastpath_columns(), dtype=np.int64)

TerrainSource = Terrain | str | Callable[[np.random.Generator], Terrain] | None
INFO_KEYS = ("distance", "speed", "energy", "work", "touchdowns", "time", "fell", "diverged")
"""The info keys of every reset and step, single and vector env alike (plus ``level``
with a curriculum); values are numbers, bools and arrays of fixed dtype and shape, which
TorchRL's spec readers need (the terrain's spec string is the envs' ``terrain_spec``)."""


class RenderModes(list):
    """The render modes list of the env metadata. ``gym.make`` tests a requested mode
    against it and, for a mode not in it, calls string methods on the mode; a non-string
    (``render_mode=1``) then fails inside Gymnasium with an AttributeError. Reporting
    non-strings as contained lets the env's own check name the field instead."""

    def __contains__(self, mode: object) -> bool:
        return not isinstance(mode, str) or list.__contains__(self, mode)


def check_render_mode(render_mode: Any, modes: Sequence[str]) -> str | None:
    """``render_mode`` if it is None or one of ``modes``, else ``ValueError``."""
    if render_mode is None:
        return None
    return choice("render_mode", render_mode, tuple(modes))


def terrain_spec(terrain: Terrain) -> str:
    """A terrain as the string the infos carry (``Terrain.spec_string``)."""
    return terrain.spec_string()


@dataclass(frozen=True)
class RewardWeights(Config):
    """Reward = forward * (dx/dt, or -|dx/dt - target_speed|) + alive
    - energy * (sum |torque x joint speed|, W) - fall (once, on a fall or divergence)
    - action * mean(a**2) (the clipped action after the dead band: a price for leaving the
    nominal CPG, 0 by default), or action * mean(|a|) with ``action_norm`` "absolute": a price
    whose slope does not vanish at 0, so that a small correction costs as much per unit as a
    large one. Every weight is in [0, ``REWARD_WEIGHT_MAX``]."""

    forward: float = number(0.0, REWARD_WEIGHT_MAX, default=1.0, doc="per m/s of progress")
    alive: float = number(0.0, REWARD_WEIGHT_MAX, default=0.5, doc="per step while up")
    energy: float = number(0.0, REWARD_WEIGHT_MAX, default=0.002, doc="per W of joint power")
    fall: float = number(0.0, REWARD_WEIGHT_MAX, default=10.0, doc="once, on a fall or divergence")
    target_speed: float | None = optional(number(0.0, 5.0, low_open=True, high_open=True),
                                          doc="m/s; None: reward forward progress")
    action: float = number(0.0, REWARD_WEIGHT_MAX, default=0.0, doc="per unit of the action norm")
    action_norm: str = choice_field(*ACTION_NORMS, default="squared")


def deadband(action: np.ndarray, width: float) -> np.ndarray:
    """``action`` (clipped to [-1, 1]) with a dead band: ``sign(a) max(|a| - width, 0) /
    (1 - width)``, so that |a| <= ``width`` acts as 0 and |a| = 1 still as 1; ``width``
    = 0 returns ``action`` itself (NaN stays NaN, for the finiteness check after it)."""
    if width == 0.0:
        return action
    return np.sign(action) * np.maximum(np.abs(action) - width, 0.0) / (1.0 - width)


def acted_action(action: np.ndarray, width: float) -> np.ndarray:
    """``action`` as it takes effect and is priced: clipped to [-1, 1], then ``deadband``
    of ``width``."""
    return deadband(np.clip(action, -1.0, 1.0), width)


def check_deadzone(name: str, width: Any) -> float:
    """A dead band width in [0, 0.5) (``deadband``)."""
    return real(name, width, 0.0, 0.5, high_open=True)


def action_size(mode: str) -> int:
    """Action length of ``mode`` (one of ``ACTION_MODES``)."""
    return {"u0": 1, "u0+gains": 9, "u0+gains+hip": 11}[choice("action_mode", mode, ACTION_MODES)]


def check_control_dt(control_dt: float, dt: float) -> int:
    """RK4 steps per control step: ``control_dt`` (s, at most ``CONTROL_DT_MAX``) must be a
    whole number of ``dt`` (to a relative 1e-6, so that ``np.float32(0.02)`` passes)."""
    value = real("control_dt", control_dt, 0.0, CONTROL_DT_MAX, low_open=True)
    steps = value / dt
    if round(steps) < 1 or abs(steps - round(steps)) > 1e-6 * max(1.0, steps):
        raise ValueError(f"control_dt = {show(control_dt)} must be a positive multiple of dt = {dt}")
    return int(round(steps))


def check_reset_options(options: Any, *, any_mapping: bool = False) -> None:
    """Refuse (``ValueError`` naming ``options``) anything but None or an empty mapping as
    ``reset``'s ``options``: the envs take no reset options, and one ignored silently
    would look as if it had taken effect. ``any_mapping``: any mapping passes (the pair
    env: PettingZoo's own API tests reset with ``options={"options": 1}``)."""
    if options is None or (isinstance(options, Mapping) and (any_mapping or len(options) == 0)):
        return
    allowed = "None or a dict" if any_mapping else "None or an empty dict"
    raise ValueError(f"options must be {allowed} (the env takes no reset options), got {show(options)}")


def refuse_together(first: str, second: str, why: str) -> None:
    """Raise the ``ValueError`` of two options given together where one would silently
    override the other (``first`` and ``second`` named, ``why`` says which wins)."""
    raise ValueError(f"{first} and {second} cannot be given together: {why}")


def check_curriculum_conflicts(curriculum: Any, **options: Any) -> None:
    """Refuse (``ValueError`` naming both) ``terrain`` or ``pushes`` beside a ``curriculum``:
    the curriculum's levels would replace them without a word. None, ``()`` and ``[]`` are
    not given."""
    if curriculum is None:
        return
    for name, value in options.items():
        if value is not None and not (isinstance(value, (list, tuple)) and len(value) == 0):
            refuse_together(name, "curriculum", f"the curriculum draws every episode's {name}; give one")


def check_max_episode_steps(value: int | None) -> int | None:
    """``max_episode_steps`` as an int in [1, ``MAX_EPISODE_STEPS``], or None (no limit of
    the env's own: a ``TimeLimit`` wrapper's)."""
    return None if value is None else integer("max_episode_steps", value, 1, MAX_EPISODE_STEPS)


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
            raise ValueError(f"terrain: the terrain callable must return a Terrain, got {show(terrain)}")
        return terrain
    raise InputTypeError(f"terrain must be a Terrain, a spec string or a callable, got {show(source)}")


def episode_succeeded(truncated: bool, terminated: bool, distance: float, time: float,
                      control_dt: float) -> bool:
    """An episode walked if it was truncated, not ended, at >= ``SUCCESS_SPEED`` m/s
    average (``distance`` m over ``time`` s)."""
    return truncated and not terminated and distance / max(time, control_dt) >= SUCCESS_SPEED


def rng_state(rng: np.random.Generator) -> dict[str, Any]:
    """A generator's state as plain data (a fresh dict; ``set_rng_state`` restores it)."""
    return rng.bit_generator.state


def set_rng_state(rng: np.random.Generator, state: Mapping[str, Any], name: str = "rng") -> None:
    """Put ``rng`` back at ``state`` (from ``rng_state``), in place; a bad state raises a
    ``SnapshotError`` naming ``name`` and leaves ``rng`` as it was."""
    check_rng_state(state, (name,), type(rng.bit_generator))
    rng.bit_generator.state = dict(state)


class BipedEnvCore:
    """N bipeds under higher-center control; everything vectorized over N.

    Args:
        n: number of bipeds.
        params: the nominal ``BipedParams`` (action 0 means these).
        action_mode: ``"u0"``, ``"u0+gains"`` or ``"u0+gains+hip"``.
        control_dt: seconds per env step (a whole number of ``dt``), default ``CONTROL_DT``.
        dt: RK4 step (s), default ``ENV_DT``; in [``DT_MIN``, ``DT_MAX``].
        max_episode_steps: truncation (env steps); None: never (a wrapper truncates).
        reward: ``RewardWeights``; ``target_speed`` (m/s) overrides its target.
        init_noise: std (rad) of noise on the initial link angles, drawn per reset.
        action_deadzone: dead band in [0, 0.5) on every action component (``deadband``):
            a policy whose output stays within it is the nominal CPG exactly.
    """

    def __init__(self, n: int, *, params: BipedParams = NOMINAL, action_mode: str = "u0+gains",
                 control_dt: float = CONTROL_DT, dt: float = ENV_DT, max_episode_steps: int | None = 1000,
                 reward: RewardWeights | None = None, target_speed: float | None = None,
                 init_noise: float = 0.0, action_deadzone: float = 0.0,
                 batch: BipedBatch | None = None) -> None:
        if not isinstance(params, BipedParams):
            raise InputTypeError(f"params must be a BipedParams, got {show(params)}")
        self.n_actions = action_size(action_mode)
        self.action_mode = action_mode
        self.params = params
        self.batch = BipedBatch(params, Flat(), dt=dt, n=n) if batch is None else batch
        self.substeps = check_control_dt(control_dt, self.batch.dt)
        self.control_dt = self.substeps * self.batch.dt
        self.max_episode_steps = check_max_episode_steps(max_episode_steps)
        reward = reward if reward is not None else RewardWeights()
        if not isinstance(reward, RewardWeights):
            raise InputTypeError(f"reward_weights must be a RewardWeights, got {show(reward)}")
        if target_speed is not None:  # checked here, so that its error names the argument
            target_speed = real("target_speed", target_speed, 0.0, 5.0, low_open=True, high_open=True)
        if target_speed is not None and reward.target_speed is not None:
            refuse_together("target_speed", "reward_weights.target_speed", "the argument would replace the "
                            "weights' target speed; give one")
        self.reward = reward if target_speed is None else replace(reward, target_speed=target_speed)
        self.init_noise = real("init_noise", init_noise, 0.0, 0.2)
        self.action_deadzone = check_deadzone("action_deadzone", action_deadzone)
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
        self._action_cost = np.zeros(n)  # mean squared clipped action of the last step
        self._bound: BipedBatch | None = None  # the batch the index arrays below belong to
        self._obs_finite = self._out_finite = True  # the last observe / outcome_matrix (``contain``)

    @classmethod
    def over_batch(cls, batch: BipedBatch, *, params: BipedParams = NOMINAL,
                   u0: np.ndarray | None = None, control_dt: float = CONTROL_DT) -> BipedEnvCore:
        """A core over an existing ``batch`` (the pair engine's), for its observation
        columns: ``params`` are the nominal ones (action 0), ``u0 (N,)`` the tonic drive
        each biped's observation reports (default ``params.u0``). Action mode ``"u0"``,
        no truncation of its own; the owner steps the batch and sets ``hip_drive``."""
        if not isinstance(batch, BipedBatch):
            raise InputTypeError(f"batch must be a BipedBatch, got {show(batch)}")
        core = cls(batch.n, params=params, action_mode="u0", control_dt=control_dt, dt=batch.dt,
                   batch=batch)
        if u0 is not None:
            core.u0 = np.array(u0, dtype=np.float64).reshape(batch.n)
        return core

    # --- flat indices of this core's batch ------------------------------------------------
    def _bind(self) -> None:
        """Index arrays and buffers for the numba helpers, built once per batch."""
        batch = self.batch
        if self._bound is batch:
            return
        self._state_index = batch.flat_index("state", STATE_INPUTS)
        self._hip_x_index = np.ascontiguousarray(batch.flat_index("state", ("hip_x",))[:, 0])
        self._aux_index = batch.flat_index("aux", OUTCOME_INPUTS)
        self._drive_index = batch.flat_index("params", DRIVE_INPUTS)
        self._probe = np.zeros((len(PROBE_FIELDS), self.n))
        self._points = np.zeros((self.n, 3 + PROFILE_POINTS))
        self._ground = np.zeros_like(self._points)
        self._slope = np.zeros_like(self._points)
        self._bound = batch

    # --- actions ----------------------------------------------------------------------
    def apply_actions(self, actions: np.ndarray) -> None:
        """Map actions ``(N, n_actions)`` in [-1, 1] (clipped, then ``action_deadzone``) to the drives:
        u0 = nominal + ``U0_RANGE`` a0, gain factors 2**(``GAIN_OCTAVES`` a1..a8),
        hip drives ``HIP_RANGE`` a9, a10."""
        a = np.ascontiguousarray(actions, dtype=np.float64)
        if a.shape != (self.n, self.n_actions):
            raise ValueError(f"action must have shape {(self.n, self.n_actions)} for action_mode "
                             f"{self.action_mode!r}, got {np.shape(actions)}")
        self._bind()
        if self.action_deadzone > 0.0:
            a = acted_action(a, self.action_deadzone)
        # float() / int() at every call: numba compiles one specialization per argument
        # type, and an int or an np.float32 here would compile the helper again.
        if not fastpath.apply_actions(a, float(self.params.u0), U0_RANGE, GAIN_OCTAVES, HIP_RANGE,
                                      self.nominal_gains, self.u0, self.gain_factors, self.hip_drive,
                                      self.batch.params.reshape(-1), self._drive_index):
            raise ValueError("action must be finite (got NaN or inf)")
        if self.reward.action > 0.0:
            clipped = np.clip(a, -1.0, 1.0)
            cost = np.abs(clipped) if self.reward.action_norm == "absolute" else np.square(clipped)
            np.mean(cost, axis=1, out=self._action_cost)

    def _write_drives(self, lanes: np.ndarray | None = None) -> None:
        """Write the drives of bipeds ``lanes`` (default all) into the kernel's parameters."""
        self._bind()
        if lanes is None:
            fastpath.write_drives(self.u0, self.hip_drive, self.gain_factors, self.nominal_gains,
                                  self.batch.params.reshape(-1), self._drive_index)
        else:
            fastpath.write_drives(self.u0[lanes], self.hip_drive[lanes], self.gain_factors[lanes],
                                  self.nominal_gains, self.batch.params.reshape(-1), self._drive_index[lanes])

    # --- reset ------------------------------------------------------------------------
    def reset_biped(self, i: int, rng: np.random.Generator, terrain: Terrain,
                    pushes: Sequence[Push] = ()) -> None:
        """Start biped ``i`` anew on ``terrain`` with nominal drives (``init_noise`` drawn
        from ``rng``)."""
        noise = rng.normal(0.0, self.init_noise, 4)[None, :] if self.init_noise > 0 else None
        self.reset_bipeds(np.array([i], dtype=np.int64), [terrain], [pushes], noise)

    def reset_bipeds(self, lanes: np.ndarray, terrains: Sequence[Terrain], pushes: Sequence[Sequence[Push]],
                     noise: np.ndarray | None = None) -> None:
        """Start bipeds ``lanes`` (an int64 array of distinct indices) anew with nominal
        drives: biped ``lanes[j]`` on ``terrains[j]`` with ``pushes[j]``, its link angles
        offset by ``noise[j]`` (rad, ``(k, 4)``; None: none). Batched writes that touch
        only these k bipeds: O(k), whatever N is (``reset_biped`` is the one-biped case)."""
        batch = self.batch
        batch.set_terrains(lanes, terrains)
        if noise is None:
            batch.reset(lanes)
        else:
            state = batch.initial_states(lanes)
            perturb_link_angles(state, noise)
            batch.reset(lanes, state=state)
        batch.set_pushes_many(lanes, pushes)
        self.u0[lanes] = self.params.u0
        self.gain_factors[lanes] = 1.0
        self.hip_drive[lanes] = 0.0
        self._write_drives(lanes)
        self.steps[lanes] = 0
        x = batch.state.reshape(-1)[self._hip_x_index[lanes]]
        self.start_x[lanes] = x
        self._prev_x[lanes] = x
        self._prev_work[lanes] = 0.0
        self._prev_td[lanes] = 0.0
        self._ended[lanes] = False
        self._action_cost[lanes] = 0.0

    def observe_lanes(self, lanes: np.ndarray) -> np.ndarray:
        """``observe()["obs"][lanes]`` bit for bit, ``(k, 62)`` float32, at O(k) whatever N
        is (the rows a partial reset changed; the kernel probes only these bipeds)."""
        self._bind()
        state = self.batch.state.reshape(-1)
        probe = self.batch.probe_lanes(lanes)
        points = np.empty((len(lanes), 3 + PROFILE_POINTS))
        fastpath.profile_points(state, self._hip_x_index[lanes], probe, _PROBE_ROWS, PROFILE_OFFSETS, points)
        ground, _ = self.batch.terrain_at_lanes(lanes, points)
        obs = np.empty((len(lanes), OBS_SIZE), dtype=np.float32)
        fastpath.assemble_observation(state, self._state_index[lanes], _OBS_COLUMNS, probe, _PROBE_ROWS,
                                      ground, self.u0[lanes], self.gain_factors[lanes], self.hip_drive[lanes],
                                      OBS_BOUND, obs)
        return obs

    # --- stepping ---------------------------------------------------------------------
    def _integrate(self) -> None:
        # Long control steps (small dt, large batches) go in chunks Ctrl-C can stop.
        if self.substeps * self.n > INTERRUPT_WORK:
            self.batch.step_chunked(self.substeps)
        else:
            self.batch.step(self.substeps)

    def step(self, hold: np.ndarray | None = None) -> None:
        """One control step for every biped; ``hold`` marks bipeds not to integrate."""
        if hold is not None and hold.any():
            active = self.batch.active
            self.batch.active = active & ~hold
            self._integrate()
            self.batch.active = np.where(hold, active, self.batch.active)
            self.steps += (~hold).astype(np.int64)
        else:
            self._integrate()
            self.steps += 1

    def observe(self) -> dict[str, np.ndarray]:
        """Observations ``(N, 62)`` float32 (table in ``TagaBipedEnv``), clipped to
        +-``OBS_BOUND``, with the terrain under the hip, under the ankles and
        ``PROFILE_OFFSETS`` ahead evaluated by the kernel's own terrain code."""
        self._bind()
        state = self.batch.state.reshape(-1)
        self.batch.probe(self._probe)
        fastpath.profile_points(state, self._hip_x_index, self._probe, _PROBE_ROWS, PROFILE_OFFSETS,
                                self._points)
        self.batch.terrain_at(self._points, out=(self._ground, self._slope))
        obs = np.empty((self.n, OBS_SIZE), dtype=np.float32)
        self._obs_finite = fastpath.assemble_observation(
            state, self._state_index, _OBS_COLUMNS, self._probe, _PROBE_ROWS, self._ground, self.u0,
            self.gain_factors, self.hip_drive, OBS_BOUND, obs)
        return {"obs": obs}

    def outcome_matrix(self) -> np.ndarray:
        """Rewards, ends and info figures since the last call, ``(N, N_OUT)`` with the
        columns ``fastpath.OUT_*``; cheaper than ``outcome`` for one biped."""
        self._bind()
        w = self.reward
        out = np.empty((self.n, N_OUT))
        limit = NO_STEP_LIMIT if self.max_episode_steps is None else int(self.max_episode_steps)
        self._out_finite = fastpath.step_outcome(
            self.batch.state.reshape(-1), self._hip_x_index, self.batch.aux.reshape(-1), self._aux_index,
            self.steps, limit, self.start_x, self._prev_x, self._prev_work, self._prev_td, self._ended,
            float(self.control_dt), float(w.forward), float(w.alive), float(w.energy), float(w.fall),
            math.nan if w.target_speed is None else float(w.target_speed), out)
        if self.reward.action > 0.0:  # only then, so that a zero weight leaves rewards bit for bit
            out[:, OUT_REWARD] -= self.reward.action * self._action_cost  # finite: a weight <= 1e6 times <= 1
        return out

    def contain(self, obs: np.ndarray, out: np.ndarray) -> None:
        """Make a step's observations ``(N, 62)`` and outcome matrix ``(N, N_OUT)`` (the last
        ``observe`` and ``outcome_matrix``) finite, in place: a biped with a non-finite value
        ends its episode as a diverging one does (``diverged`` and ``terminated`` set, reward
        ``-fall`` where it was not finite, the other values 0). Every step pays two flag tests:
        the numba helpers that wrote the arrays say whether all was finite."""
        if self._obs_finite and self._out_finite:
            return
        bad = ~(np.isfinite(out).all(axis=1) & np.isfinite(obs).all(axis=1))
        reward = out[:, OUT_REWARD]
        reward[bad & ~np.isfinite(reward)] = -self.reward.fall
        np.nan_to_num(out, copy=False, nan=0.0, posinf=0.0, neginf=0.0)
        np.nan_to_num(obs, copy=False, nan=0.0, posinf=0.0, neginf=0.0)
        out[bad, OUT_DIVERGED] = out[bad, OUT_TERMINATED] = 1.0
        out[bad, OUT_TRUNCATED] = 0.0
        self._ended |= bad

    def outcome(self) -> dict[str, np.ndarray]:
        """Rewards, terminations, truncations and info pieces since the last call."""
        return self.outcome_row_dict(self.outcome_matrix())

    @staticmethod
    def outcome_row_dict(out: np.ndarray) -> dict[str, np.ndarray]:
        """The outcome matrix ``(N, N_OUT)`` as named ``(N,)`` (touchdowns ``(N, 2)``) columns."""
        return {"reward": out[:, OUT_REWARD], "terminated": out[:, OUT_TERMINATED] > 0,
                "truncated": out[:, OUT_TRUNCATED] > 0, "fell": out[:, OUT_FELL] > 0,
                "diverged": out[:, OUT_DIVERGED] > 0, "speed": out[:, OUT_SPEED],
                "energy": out[:, OUT_ENERGY], "distance": out[:, OUT_DISTANCE], "work": out[:, OUT_WORK],
                "touchdowns": out[:, OUT_TD_RIGHT:OUT_TD_LEFT + 1], "time": out[:, OUT_TIME]}

    def info_row(self, out: np.ndarray) -> dict[str, Any]:
        """The info of one biped from its outcome row ``(N_OUT,)`` (plain floats, bools
        and a touchdowns array: keys ``INFO_KEYS``)."""
        o = out.tolist()
        return {"distance": o[OUT_DISTANCE], "speed": o[OUT_SPEED], "energy": o[OUT_ENERGY],
                "work": o[OUT_WORK], "touchdowns": np.array([o[OUT_TD_RIGHT], o[OUT_TD_LEFT]]),
                "time": o[OUT_TIME], "fell": o[OUT_FELL] > 0, "diverged": o[OUT_DIVERGED] > 0}

    def reset_outcome(self) -> np.ndarray:
        """The outcome matrix ``(N, N_OUT)`` of a fresh episode: all zeros (the infos of
        ``reset`` carry it, so reset and step infos have the same keys)."""
        return np.zeros((self.n, N_OUT))

    def cut_success(self, i: int) -> bool:
        """Success of biped ``i``'s episode cut short by a reset or a wrapper's time limit:
        judged as a truncation at its last step."""
        return episode_succeeded(True, False, float(self._prev_x[i] - self.start_x[i]),
                                 float(self.steps[i] * self.control_dt), self.control_dt)

    def success(self, i: int, outcome: dict[str, np.ndarray]) -> bool:
        """Whether biped ``i``'s finished episode walked (for curricula)."""
        return episode_succeeded(bool(outcome["truncated"][i]), bool(outcome["terminated"][i]),
                                 float(outcome["distance"][i]), float(outcome["time"][i]), self.control_dt)

    def frame_states(self) -> np.ndarray:
        """(N, 36) states for rendering."""
        return self.batch.state_matrix()


    # --- state save and restore -------------------------------------------------------
    _RUNNING = ("u0", "gain_factors", "hip_drive", "steps", "start_x", "_prev_x", "_prev_work", "_prev_td",
                "_ended")
    """The per-biped running values of the core (drives and the step bookkeeping)."""

    def get_state(self, indices: np.ndarray) -> dict[str, Any]:
        """Snapshot of bipeds ``indices`` (``envs.snapshot.CORE_SNAPSHOT``): the batch's
        and this core's running values."""
        from .snapshot import CORE_SNAPSHOT  # the snapshot module reads this module's ranges

        running = {name.lstrip("_"): getattr(self, name)[indices].copy() for name in self._RUNNING}
        return CORE_SNAPSHOT.write(self, batch=self.batch.get_state(indices), **running)

    def set_state(self, snapshot: Mapping[str, Any], indices: np.ndarray, *, checked: bool = False) -> None:
        """Restore a ``get_state`` snapshot into bipeds ``indices`` (checked first: a
        refused snapshot changes nothing; ``checked``: the caller's ``check_state``
        passed this very snapshot for these indices)."""
        if not checked:
            self.check_state(snapshot, indices)
        self.batch.set_state(snapshot["batch"], indices, checked=True)
        for name in self._RUNNING:
            getattr(self, name)[indices] = snapshot[name.lstrip("_")]

    def check_state(self, snapshot: Any, indices: np.ndarray, *, path: tuple[Any, ...] = ()) -> None:
        """Raise the ``SnapshotError`` ``set_state`` would (naming the field, from
        ``path``: where the snapshot sits in its env's), changing nothing (the envs check
        every part of their snapshot before restoring any)."""
        from .snapshot import CORE_SNAPSHOT

        k = {"k": len(indices)}
        parts = {"BipedBatch": lambda value, where, ctx: self.batch.check_state(value, indices, path=where,
                                                                                dims=k)}
        CORE_SNAPSHOT.check(snapshot, path, Context(owner=self, dims=dict(k), parts=parts))
