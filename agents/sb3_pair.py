"""``PairBatchSB3VecEnv``: K ``taga_pair_v0`` pairs stepped by one kernel call per chunk.

``agents.sb3_vec.PairSB3VecEnv`` steps K separate ``TagaPairEnv`` in a Python loop (K
small kernel calls per chunk). This adapter holds all K pairs in one ``PairBatch`` (2K
bipeds, one ``BipedBatch``) and does what K ``TagaPairEnv`` do -- actions, pulses,
observations, rewards, infos, episode ends and resets -- on arrays. It gives the same
numbers bit for bit as K separate envs with the same seeds and actions (tested), so the
two adapters are interchangeable; training uses this one.

Each pair k is configured by a ``TagaPairEnv`` built from the same kwargs (``character``
and ``phase_offset`` may be lists, pair k taking entry ``k % len``, as in
``PairSB3VecEnv``); those envs only validate and hold the settings, they are never
stepped. Env ``2k + j`` is agent ``AGENTS[j]`` of pair k. An ended pair is restarted at
once on its own (``PairBatch.reset_pairs``) while the others walk on.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnv
from stable_baselines3.common.vec_env.base_vec_env import VecEnvIndices, VecEnvObs, VecEnvStepReturn

from agents.sb3_vec import env_indices, float32_actions, pair_kwargs
from taga_envs.envs.core import BipedEnvCore, resolve_terrain, terrain_spec
from taga_envs.envs.gate import GATE_GAIN, PhaseGate, stride_window
from taga_envs.envs.pair import (
    AGENTS,
    CHUNK_DT,
    DV_INDEX,
    DX_INDEX,
    TagaPairEnv,
    contain_pairs,
    distance_action,
    hip_drive_target,
    pair_observation,
    pair_phase_difference,
    pair_rewards,
    phase_offset_hold,
    residual_acting,
    residual_action,
    set_biped_params,
)
from taga_envs.model import Flat
from taga_envs.model.fields import perturb_link_angles
from taga_envs.model.group import PairBatch, initial_state

__all__ = ["PairBatchSB3VecEnv"]

SHARED_SETTINGS = ("pulse", "pulse_amplitude", "pulse_duration", "higher_center", "action_mode",
                   "residual_deadzone", "residual_delay", "residual_gate", "gate_slowing", "gate_gain_rate",
                   "gate_gain_proportional", "gate_distance_gain", "u0_hip_limit",
                   "interaction_start", "max_cycles", "chunks_per_step", "control_dt", "reward_mode",
                   "reward_weights", "init_noise")
"""``TagaPairEnv`` settings that must be the same for all pairs of one batch."""


class PairBatchSB3VecEnv(VecEnv):
    """K pairs as 2K SB3 envs (one per agent, parameter sharing), one ``PairBatch``.

    Args:
        n_pairs: K.
        seeds: if given (K ints), every ``reset()`` without explicit seeds reseeds pair k
            with ``seeds[k]``.
        **env_kwargs: ``TagaPairEnv`` kwargs; ``character`` and ``phase_offset`` may be
            lists (pair k takes entry ``k % len``). ``render_mode`` is not supported (use
            ``PairSB3VecEnv`` for frames).
    """

    def __init__(self, n_pairs: int = 1, *, seeds: Sequence[int] | None = None, **env_kwargs: Any) -> None:
        if isinstance(n_pairs, bool) or not isinstance(n_pairs, (int, np.integer)) or n_pairs < 1:
            raise ValueError(f"n_pairs must be an integer >= 1, got {n_pairs!r}")
        if env_kwargs.get("render_mode") is not None:
            raise ValueError("PairBatchSB3VecEnv does not render; use agents.sb3_vec.PairSB3VecEnv")
        self.n_pairs = int(n_pairs)
        self.pairs = [TagaPairEnv(**pair_kwargs(env_kwargs, k)) for k in range(self.n_pairs)]
        if seeds is not None and len(seeds) != n_pairs:
            raise ValueError(f"seeds must have n_pairs = {n_pairs} entries, got {len(seeds)}")
        self.fixed_seeds = None if seeds is None else [int(s) for s in seeds]
        first = self.pairs[0]
        for name in SHARED_SETTINGS:
            if any(getattr(p, name) != getattr(first, name) for p in self.pairs):
                raise ValueError(f"{name} must be the same for every pair of one batch")
        self.settings = first
        params = [p for pair in self.pairs for p in pair.params]
        dt = first.sim.batch.dt
        self.sim = PairBatch(params, Flat(), dt=dt,
                             pulse_amplitude=first.pulse_amplitude if first.pulse else 0.0,
                             pulse_duration=first.pulse_duration, u0_hip_limit=first.u0_hip_limit)
        # The own-biped observation columns come from one core over all 2K bipeds, as
        # each TagaPairEnv's core reads its own batch.
        self.core = BipedEnvCore.over_batch(self.sim.batch, params=first.params[0], u0=[p.u0 for p in params],
                                            control_dt=first.control_dt)
        self.rngs = [np.random.default_rng() for _ in range(self.n_pairs)]
        self.steps = np.zeros(self.n_pairs, np.int64)
        self.interaction_time = np.full(self.n_pairs, first.interaction_start)
        self._prev_counts = np.zeros((2 * self.n_pairs, 2))
        self._last_dx = np.zeros(2 * self.n_pairs)
        self._last_dv = np.zeros(2 * self.n_pairs)
        self._last_action = np.zeros(2 * self.n_pairs)
        self._terrain_specs = ["flat"] * self.n_pairs  # each pair's terrain, for the infos
        self.gate = PhaseGate(self.n_pairs, stride_window(first.control_dt), first.residual_delay)
        self._gain_rule = first.gate_gain_rate > 0.0 or first.gate_gain_proportional > 0.0
        super().__init__(2 * self.n_pairs, first.observation_space(AGENTS[0]), first.action_space(AGENTS[0]))
        self._actions = np.zeros((self.num_envs, 1), np.float32)

    # --- seeding and reset ----------------------------------------------------------------
    def seed(self, seed: int | None = None) -> Sequence[None | int]:
        """Seed pair k with ``seed + k`` at the next ``reset()``."""
        if seed is None:
            return [None] * self.num_envs
        self._seeds = [int(seed) + k for k in range(self.n_pairs)] * 2
        return self._seeds

    def reset(self) -> VecEnvObs:
        """Reset every pair; returns ``(2K, 71)`` observations."""
        for k in range(self.n_pairs):
            seed = self._seeds[k]
            if seed is None and self.fixed_seeds is not None:
                seed = self.fixed_seeds[k]
            if seed is not None:
                self.rngs[k] = np.random.default_rng(seed)
        self.sim.reset()
        self.gate.restart()
        self._restart(np.arange(self.n_pairs))
        phase = self.sim.phase()
        obs = self._observe(phase)
        infos = self._infos(np.zeros((self.num_envs, 2)), np.zeros(self.num_envs, bool),
                            np.zeros(self.num_envs, bool), pair_phase_difference(self.sim, phase))
        self.reset_infos = infos
        self._reset_seeds()
        self._reset_options()
        self._remember(obs)
        return obs

    def _restart(self, pairs: np.ndarray) -> None:
        """Start ``pairs`` anew as ``TagaPairEnv.reset`` does, each from its own generator."""
        states, holds = [], []
        for k in pairs:
            pair, rng = self.pairs[k], self.rngs[k]
            if pair.draw_episode(rng):  # the settings env holds the episode's draw
                set_biped_params(self.sim, self.core, 2 * k + 1, pair.params[1])
            terrain = resolve_terrain(pair.terrain_source, rng)
            self._terrain_specs[k] = terrain_spec(terrain)
            for i in (2 * k, 2 * k + 1):
                self.sim.batch.set_terrain(int(i), terrain)
            s = np.stack([initial_state(p, terrain) for p in pair.params])
            if pair.init_noise > 0:
                perturb_link_angles(s, rng.normal(0.0, pair.init_noise, (2, 4)))
            hold = phase_offset_hold(pair.phase_offset)
            holds.append(hold)
            self.interaction_time[k] = pair.interaction_start + int(hold.max()) * CHUNK_DT
            self.sim.pulse_start[2 * k:2 * k + 2] = self.interaction_time[k]
            states.append(s)
        self.sim.reset_pairs(pairs, np.concatenate(states), np.concatenate(holds))
        self.gate.restart(pairs)
        if self._gain_rule:  # the restarted pairs' factors are 1 again
            self.sim.set_gain_factor(GATE_GAIN, self.gate.factor.reshape(-1))
        bipeds = (2 * pairs[:, None] + np.arange(2)[None, :]).reshape(-1)
        self.core.hip_drive[bipeds] = 0.0
        self.steps[pairs] = 0
        self._prev_counts[bipeds] = 0.0

    # --- stepping -------------------------------------------------------------------------
    def step_async(self, actions: np.ndarray) -> None:
        """Store the ``(2K, 1)`` actions."""
        self._actions = float32_actions(actions, self.num_envs, 1)

    def _interaction_on(self) -> np.ndarray:
        """``(K,)`` whether each pair's interaction has started."""
        return self.sim.episode_time()[0::2] >= self.interaction_time - 1e-9

    def step_wait(self) -> VecEnvStepReturn:
        """Step all pairs in one ``PairBatch``; ended pairs are restarted before returning."""
        a = np.asarray(self._actions, dtype=np.float64)[:, 0]
        if not np.isfinite(a).all():
            raise ValueError(f"actions must be finite, got {self._actions.ravel()}")
        s = self.settings
        sim = self.sim
        if s.residual_gate == "phase":
            acting: bool | np.ndarray = np.repeat(self.gate.open, 2)
        else:
            acting = residual_acting(s.residual_delay, sim.episode_time(),
                                     np.repeat(self.interaction_time, 2))
        a = residual_action(s.action_mode, np.clip(a, -1.0, 1.0), s.residual_deadzone, acting)
        self._last_action = a  # what the reward prices: the policy's own, not the slowing
        a = self.gate.slowed(a, s.gate_slowing)
        if s.gate_distance_gain > 0.0:
            a = self.gate.stiffened(a, s.gate_distance_gain, distance_action(self._last_dx))
        if s.higher_center:
            on = np.repeat(self._interaction_on(), 2)
            target = hip_drive_target(s.action_mode, sim.u0_hip, a, self._last_dx, self._last_dv,
                                      s.control_dt, s.u0_hip_limit)
            sim.set_u0_hip(np.where(on, target, sim.u0_hip))
        self.core.hip_drive = np.repeat(sim.u0_hip[:, None], 2, axis=1)
        if self._gain_rule:
            sim.set_gain_factor(GATE_GAIN, self.gate.adapt_gain(s.gate_gain_rate, pair_phase_difference(sim),
                                                                 s.control_dt, s.gate_gain_proportional))
        sim.advance(s.chunks_per_step)
        self.steps += 1
        fell, diverged = sim.ended()
        down = fell | diverged
        ended = down.reshape(-1, 2).any(axis=1)
        # The phase after the step, once: the observation, the rewards and the infos read it.
        phase = sim.phase()
        dphi = pair_phase_difference(sim, phase)
        if s.residual_gate == "phase":
            self.gate.update(np.abs(dphi[0::2]), sim.episode_time()[0::2] - self.interaction_time)
        obs = self._observe(phase)
        rewards = self._rewards(obs, dphi, down, ended)
        bad = contain_pairs(obs, rewards, s.reward_weights.fall)  # nothing non-finite leaves a step
        if bad is not None:
            diverged, ended = diverged | bad, ended | bad[0::2]
        counts = sim.event_counts.copy()
        new_td, self._prev_counts = counts - self._prev_counts, counts
        infos = self._infos(new_td, fell, diverged, dphi)
        truncated = ~ended & (self.steps >= s.max_cycles)
        dones = np.repeat(ended | truncated, 2)
        for i in range(self.num_envs):
            infos[i]["TimeLimit.truncated"] = bool(truncated[i // 2])
        done_pairs = np.nonzero(ended | truncated)[0]
        if done_pairs.size:
            for k in done_pairs:
                for i in (2 * k, 2 * k + 1):
                    infos[i]["terminal_observation"] = obs[i].copy()
                    infos[i]["is_success"] = bool(truncated[k])
            self._restart(done_pairs)
            fresh = self._observe(sim.phase())
            bipeds = (2 * done_pairs[:, None] + np.arange(2)[None, :]).reshape(-1)
            obs[bipeds] = fresh[bipeds]
        self._remember(obs)
        return obs, rewards, dones, infos

    def _remember(self, obs: np.ndarray) -> None:
        """Keep the dx, dv columns the agents see: ``residual`` mode's equation (5) reads them."""
        self._last_dx = obs[:, DX_INDEX].astype(np.float64)
        self._last_dv = obs[:, DV_INDEX].astype(np.float64)

    # --- pieces (the same arithmetic as TagaPairEnv, on 2K rows) ----------------------------
    def _observe(self, phase: np.ndarray) -> np.ndarray:
        """``(2K, 71)`` observations now (``phase``: ``sim.phase()``)."""
        return pair_observation(self.core, self.sim, np.repeat(self._interaction_on(), 2), phase)

    def _rewards(self, obs: np.ndarray, dphi: np.ndarray, down: np.ndarray, ended: np.ndarray) -> np.ndarray:
        s = self.settings
        return pair_rewards(s.reward_weights, obs, dphi, down, ended, self._last_action,
                            s.reward_mode).astype(np.float32)

    def _infos(self, new_td: np.ndarray, fell: np.ndarray, diverged: np.ndarray,
               dphi: np.ndarray) -> list[dict[str, Any]]:
        """Every agent's info; ``dphi`` is ``pair_phase_difference`` now."""
        sim = self.sim
        x, v = sim.batch.hip_x, sim.batch.hip_vx
        time = sim.episode_time()
        other = sim.partner
        a2 = self.gate.factor.reshape(-1)
        return [{"time": float(time[i]), "hip_x": float(x[i]), "hip_speed": float(v[i]),
                 "hip_distance": float(x[other[i]] - x[i]), "phase_difference": float(dphi[i]),
                 "u0_hip": float(sim.u0_hip[i]), "a2_factor": float(a2[i]), "touchdowns": new_td[i].copy(),
                 "pulses_received": sim.pulses_received[i].astype(np.float64),
                 "fell": bool(fell[i]), "diverged": bool(diverged[i]),
                 "terrain": self._terrain_specs[i // 2]} for i in range(self.num_envs)]

    # --- SB3 plumbing ---------------------------------------------------------------------
    def close(self) -> None:
        """Nothing to release (no viewer)."""

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """The setting of the pair behind each index (a ``TagaPairEnv`` attribute)."""
        return [getattr(self.pairs[i // 2], attr_name) for i in env_indices(indices, self.num_envs)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Settings are fixed at construction (the batch is built from them)."""
        raise AttributeError(f"PairBatchSB3VecEnv settings are fixed; cannot set {attr_name!r}")

    def env_method(self, method_name: str, *method_args: Any, indices: VecEnvIndices = None,
                   **method_kwargs: Any) -> list[Any]:
        """Methods of the per-pair settings envs (they are never stepped)."""
        return [getattr(self.pairs[i // 2], method_name)(*method_args, **method_kwargs)
                for i in env_indices(indices, self.num_envs)]

    def env_is_wrapped(self, wrapper_class: type, indices: VecEnvIndices = None) -> list[bool]:
        """No wrappers inside: always False."""
        return [False for _ in env_indices(indices, self.num_envs)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        """No frames (``PairSB3VecEnv`` renders)."""
        return [None] * self.num_envs
