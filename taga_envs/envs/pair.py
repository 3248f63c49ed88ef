"""``taga_pair_v0``: two Taga bipeds walking side by side, coupled through their higher centers.

The seed paper's section 4 (spec ``shared/spec/seed-paper.md``, claims 6 and 7 of
``taga-model.md``): each biped's higher center receives a pulse at the instant a foot of
the *other* biped touches the ground, and may integrate the position and speed
difference into its hip drive (equation (5)). Here the pulses are part of the
environment and the agents are the two higher centers: each agent sets the hip-only
tonic drive ``u0_hip`` of its own biped. ``agents.analytic_coupler.AnalyticCoupler``
is equation (5) written as such a policy.

``PairBatch`` is the simulator under the env: K pairs (2K bipeds, one ``BipedBatch``)
with the touchdown pulses routed inside each pair. The env uses K = 1; batched
experiments (pulse sweeps, coupler tuning) use larger K and the very same code.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from ..extras import require_pygame
from ..model import NOMINAL, BipedBatch, BipedParams, BodyParams, Flat, Terrain
from ..model.batch import INITIAL_HIP_HEIGHT, INITIAL_LEFT_ANGLE, INITIAL_RIGHT_ANGLE
from ..model.layout import (
    AUX_ACTIVE,
    AUX_DIVERGED,
    AUX_FELL,
    AUX_TD_COUNT_L,
    AUX_TD_COUNT_R,
    AUX_TD_TIME_L,
    AUX_TD_TIME_R,
    AUX_TD_X_L,
    AUX_TD_X_R,
    N_STATE,
    OBS_CONTACT_L,
    OBS_CONTACT_R,
    P_EXTRA,
    P_U0_HIP_L,
    P_U0_HIP_R,
    STATE_HIP_X,
    STATE_HIP_Y,
    STATE_SHANK_L,
    STATE_SHANK_R,
    STATE_THIGH_L,
    STATE_THIGH_R,
    STATE_VEL,
)
from ..validation import InputTypeError, action_array, choice, flag, integer, real, show
from .core import (
    ENV_DT,
    MAX_EPISODE_STEPS,
    OBS_BOUND,
    OBS_SIZE,
    BipedEnvCore,
    TerrainSource,
    check_config,
    check_render_mode,
    check_snapshot,
    resolve_terrain,
    rng_state,
    set_rng_state,
    terrain_spec,
)

AGENTS = ("biped_0", "biped_1")
NOMINAL_STRIDE_PERIOD = 1.1
"""Stride period T (s) used for ``phase_offset`` and as the stride period before a biped
has made two right touchdowns (the ``CORRECTED_1991`` gait has T = 1.098 s)."""
CHUNK_DT = 0.002
"""The kernel is stepped in chunks of 2 ms; touchdowns are detected and pulses switched
at chunk boundaries, so a pulse starts 0-2 ms after the touchdown that triggers it."""
SPECULATIVE_MAX_BIPEDS = 8
"""``PairBatch`` speculates (several chunks per kernel call) for at most this many bipeds."""
MAX_SPAN_CHUNKS = 50
"""Longest speculative span (chunks; 0.1 s, well under a step, so a foot touches down at
most once in it and a failed span wastes little)."""
PULSE_AMPLITUDE = -0.75
"""Default pulse (added to the hip flexor neuron's input; < 0 inhibitory). Chosen with
``PULSE_DURATION`` from the pulse map (``taga-envs reproduce fig7map``,
``analysis.pulsemap``): for ``NOMINAL`` (the env's default params) and ``CORRECTED_1991``
in-phase walking is the only stable relation of two identical bipeds, started 0.1-0.5
cycles apart, and every neighbouring cell of the map (-0.5 / -1.0, 0.35 s) is so too.
(The earlier -1.0 for 0.3 s leaves anti-phase stable for ``NOMINAL``.)"""
PULSE_DURATION = 0.4
"""Default pulse duration (s); rounded to whole 2 ms chunks."""
INTERACTION_START = 3.0
"""Pulses and the agents' actions take effect this long (s) after the later biped started
walking: both are past the start transient then (a pulse or a u0_hip change during the
first two strides can make a biped fall)."""
PULSE_NEURONS = (0, 2)
"""A right (left) touchdown pulses the other biped's right (left) hip flexor: neuron 1
(3) of spec section 4, index 0 (2) of ``extra``."""
RATE_SCALE = 0.5
"""``action_mode="rate"``: d(u0_hip)/dt = RATE_SCALE * a (1/s), a in [-1, 1]."""
LEVEL_SCALE = 1.0
"""``action_mode="level"``: u0_hip = LEVEL_SCALE * a, a in [-1, 1]."""
U0_HIP_LIMIT = 1.0
"""u0_hip is kept within +-U0_HIP_LIMIT (it adds to u0 on neurons 1-4; +-0.1 changes the
speed by about +-0.011 m/s, the stride length by about +-0.009 m)."""
DEFAULT_CHARACTER: dict[str, float] = {"u0_offset": 0.15, "leg_scale": 1.0, "mass_scale": 1.0}
"""biped_1's default difference from biped_0: u0 + 0.15 (``CORRECTED_1991``) walks 1.4 cm/s
faster with 0.6 % longer strides, so without interaction the two drift apart (0.34 m after
30 s, 0.73 m after 58 s) and out of phase (-0.03 -> -0.17 cycles)."""
CHARACTER_RANGES: dict[str, tuple[float, float]] = {
    "u0_offset": (-2.0, 2.0), "leg_scale": (0.8, 1.25), "mass_scale": (0.5, 2.0)}
EQ5_TAU0 = 1.0
"""Time constant of equation (5) (s); constants measured in ``docs/pair-coupling.md``."""
EQ5_C1 = 0.5
"""Position gain of equation (5) (1/m)."""
EQ5_C2 = 2.0
"""Speed gain of equation (5) (s/m)."""
ACTION_MODES = ("rate", "level", "residual")
REWARD_MODES = ("shared", "individual")
PAIR_OBS_SIZE = OBS_SIZE + 9
PHASE_ROWS = (AUX_TD_COUNT_R, AUX_TD_COUNT_L, AUX_TD_TIME_R, AUX_TD_TIME_L, AUX_TD_X_R, AUX_TD_X_L)
_HIP_ROWS = np.array([P_U0_HIP_R, P_U0_HIP_L])
_PULSE_ROWS = np.array([P_EXTRA + PULSE_NEURONS[0], P_EXTRA + PULSE_NEURONS[1]])


def equation5_action(dx: np.ndarray, dv: np.ndarray, tau0: float = EQ5_TAU0, c1: float = EQ5_C1,
                     c2: float = EQ5_C2, rate_scale: float = RATE_SCALE) -> np.ndarray:
    """Equation (5) as a ``rate`` action: ``(c1 dx + c2 dv) / tau0 / rate_scale`` clipped to
    [-1, 1] and rounded to float32 (an action's type), for hip distances ``dx`` (m) and
    speed differences ``dv`` (m/s) read from float32 observations."""
    rate = (c1 * np.asarray(dx, dtype=np.float64) + c2 * np.asarray(dv, dtype=np.float64)) / tau0
    return np.clip(rate / rate_scale, -1.0, 1.0).astype(np.float32).astype(np.float64)


def hip_drive_target(mode: str, u0_hip: np.ndarray, action: np.ndarray, obs_dx: np.ndarray,
                     obs_dv: np.ndarray, control_dt: float) -> np.ndarray:
    """u0_hip after one control step of ``action`` (clipped to [-1, 1]) in ``mode``:
    ``rate`` integrates ``RATE_SCALE * a``, ``level`` sets ``LEVEL_SCALE * a``, ``residual``
    integrates equation (5)'s rate action (from the last observation's dx, dv) plus ``a``,
    the sum clipped to [-1, 1] (the same rate bound as equation 5 alone)."""
    if mode == "level":
        return LEVEL_SCALE * action
    if mode == "residual":
        action = np.clip(equation5_action(obs_dx, obs_dv) + action, -1.0, 1.0)
    return u0_hip + RATE_SCALE * control_dt * action


def wrap_phase(x: np.ndarray | float) -> np.ndarray:
    """Wrap a phase (fraction of a cycle) to [-0.5, 0.5)."""
    return (np.asarray(x, dtype=np.float64) + 0.5) % 1.0 - 0.5


def _number(name: str, value: Any, low: float, high: float) -> float:
    return real(name, value, low, high)


def character_params(params: BipedParams, character: Mapping[str, float] | None) -> BipedParams:
    """``params`` changed by a character dict: ``u0_offset`` (added to u0), ``leg_scale``
    (multiplies thigh and shank length), ``mass_scale`` (multiplies all three masses).
    Missing keys take their neutral value (0, 1, 1); unknown keys raise ``ValueError``."""
    if character is None:
        return params
    if not isinstance(character, Mapping):
        raise InputTypeError(f"character must be a dict, got {show(character)}")
    unknown = [show(k) for k in character if not (isinstance(k, str) and k in CHARACTER_RANGES)]
    if unknown:
        raise ValueError(f"character has unknown key(s) {', '.join(unknown)}; "
                         f"allowed: {sorted(CHARACTER_RANGES)}")
    neutral = {"u0_offset": 0.0, "leg_scale": 1.0, "mass_scale": 1.0}
    c = {k: _number(f"character[{k!r}]", character.get(k, neutral[k]), *CHARACTER_RANGES[k])
         for k in CHARACTER_RANGES}
    b = params.body
    body = BodyParams(hip_mass=b.hip_mass * c["mass_scale"], thigh_mass=b.thigh_mass * c["mass_scale"],
                   shank_mass=b.shank_mass * c["mass_scale"], thigh_length=b.thigh_length * c["leg_scale"],
                   shank_length=b.shank_length * c["leg_scale"], gravity=b.gravity)
    return params.with_(body=body, u0=params.u0 + c["u0_offset"])


def initial_state(params: BipedParams, terrain: Terrain) -> np.ndarray:
    """The initial condition of spec section 5 ``(36,)``, with the hip height scaled by
    the leg length (so that longer legs do not start below the ground)."""
    s = np.zeros(N_STATE)
    legs = params.body.thigh_length + params.body.shank_length
    spec_legs = BodyParams().thigh_length + BodyParams().shank_length
    s[STATE_HIP_X] = 0.0
    s[STATE_HIP_Y] = INITIAL_HIP_HEIGHT * legs / spec_legs + float(terrain.height(0.0))
    s[STATE_THIGH_R] = s[STATE_SHANK_R] = INITIAL_RIGHT_ANGLE
    s[STATE_THIGH_L] = s[STATE_SHANK_L] = INITIAL_LEFT_ANGLE
    return s


class PairBatch:
    """K pairs of bipeds in one ``BipedBatch``: biped ``2k`` and ``2k + 1`` form pair k.

    Time advances in 2 ms chunks (``advance``). After each chunk new touchdowns are read
    from the kernel's counters (exact to the RK4 step); a right (left) touchdown of one
    biped switches on ``pulse_amplitude`` for ``pulse_duration`` on the partner's right
    (left) hip flexor neuron, from the next chunk on. ``hold`` chunks at the start keep a
    biped frozen at its initial condition (a phase offset); such a biped's own clock
    lags the pair's, and every time reported here is the pair's episode time in s (since
    ``reset``, or since the pair's own ``reset_pairs``: pairs of one batch may be
    restarted on their own, as the batched SB3 adapter does at episode ends).

    Args:
        params: 2K ``BipedParams``.
        terrains: one ``Terrain`` for all or 2K of them.
        dt: RK4 step (s); ``CHUNK_DT`` must be a whole number of steps.
        pulse_amplitude: pulse received by each biped: a scalar, ``(2K,)`` (both hip
            flexors alike) or ``(2K, 2)`` (right, left hip flexor; 0 = none on that side).
        pulse_duration: ``(2K,)`` (or scalar) pulse duration (s), rounded to chunks.
        pulse_start: ``(2K,)`` (or scalar) time (s) before which a biped's touchdowns
            send no pulse to its partner.
        speculative: step up to the next known edge in one kernel call and redo it chunk by
            chunk only around a touchdown that sends a pulse (same numbers, fewer kernel
            calls); default: on for at most ``SPECULATIVE_MAX_BIPEDS`` bipeds (with many
            pairs some touchdown sends a pulse in almost every span).

    ``get_state()`` / ``set_state(snapshot)`` save and restore the pairs bit for bit: the
    kernel arrays and every piece of the bookkeeping above (counts, pulse timers, holds,
    the chunk clock, touchdown events, last touchdowns and periods, u0_hip).
    """

    def __init__(self, params: Sequence[BipedParams], terrains: Terrain | Sequence[Terrain], *,
                 dt: float = ENV_DT, pulse_amplitude: np.ndarray | float = PULSE_AMPLITUDE,
                 pulse_duration: np.ndarray | float = PULSE_DURATION,
                 pulse_start: np.ndarray | float = 0.0, speculative: bool | None = None) -> None:
        params = list(params)
        if len(params) < 2 or len(params) % 2:
            raise ValueError(f"params must hold an even number (2K >= 2) of BipedParams, got {len(params)}")
        self.n = len(params)
        self.batch = BipedBatch(params, terrains if isinstance(terrains, Terrain) else list(terrains),
                                dt=dt, n=self.n)
        chunk = CHUNK_DT / self.batch.dt
        if abs(chunk - round(chunk)) > 1e-6:
            raise ValueError(f"dt = {dt!r} must divide the {CHUNK_DT} s chunk")
        self.chunk_steps = int(round(chunk))
        self.partner = np.arange(self.n) ^ 1
        amplitude = np.asarray(pulse_amplitude, np.float64)
        if amplitude.ndim == 1:
            amplitude = amplitude[:, None]
        self.pulse_amplitude = np.broadcast_to(amplitude, (self.n, 2)).copy()
        """``(2K, 2)`` pulse received on each biped's right, left hip flexor."""
        duration = np.broadcast_to(np.asarray(pulse_duration, np.float64), (self.n,))
        self.pulse_chunks = np.maximum(1, np.round(duration / CHUNK_DT)).astype(np.int64)
        self.pulse_start = np.broadcast_to(np.asarray(pulse_start, np.float64), (self.n,)).copy()
        self.speculative = self.n <= SPECULATIVE_MAX_BIPEDS if speculative is None else bool(speculative)
        """Step several chunks per kernel call where no pulse can switch (``advance``)."""
        self.u0_hip = np.zeros(self.n)
        self.reset()

    # --- state ------------------------------------------------------------------------
    def reset(self, states: np.ndarray | None = None, hold: np.ndarray | None = None) -> None:
        """Start all bipeds at ``states`` ``(2K, 36)`` (default: spec section 5, hip
        height scaled by leg length) and hold biped i frozen for ``hold[i]`` chunks; the
        pair clock (``chunk``) restarts at 0."""
        self.chunk = 0
        self._exact_until = 0  # chunk before which advance goes chunk by chunk (speculation failed)
        self.origin = np.zeros(self.n, np.int64)
        """``(2K,)`` chunk at which each biped's episode started (``reset_pairs``)."""
        self.hold = np.zeros(self.n, np.int64)  # chunk (absolute) until which a biped is frozen
        self.clock_offset = np.zeros(self.n)
        self._counts = np.zeros((self.n, 2))
        self.pulse_until = np.zeros((self.n, 2), np.int64)
        self._pulse_on = np.zeros((self.n, 2), bool)
        self.last_touchdown = np.zeros((self.n, 2))  # episode s; 0 = episode start
        self.last_period = np.full(self.n, NOMINAL_STRIDE_PERIOD)
        self._right_count = np.zeros(self.n, np.int64)
        self.events: list[list[list[tuple[float, float]]]] = [[[], []] for _ in range(self.n)]
        self.pulses_received = np.zeros((self.n, 2), np.int64)
        self.u0_hip = np.zeros(self.n)
        self.reset_pairs(np.arange(self.n // 2), states, hold)

    def reset_pairs(self, pairs: Sequence[int] | np.ndarray, states: np.ndarray | None = None,
                    hold: np.ndarray | None = None) -> None:
        """Start pairs ``pairs`` anew now (the others walk on): their bipeds at ``states``
        ``(2 len(pairs), 36)`` (default: spec section 5), biped i of them held frozen for
        ``hold[i]`` chunks; their episode clock (``episode_time``) restarts at 0."""
        idx = (2 * np.asarray(pairs, np.int64)[:, None] + np.arange(2)[None, :]).reshape(-1)
        if states is None:
            states = np.stack([initial_state(self.batch.params_list[i], self.batch.terrains[i]) for i in idx])
        self.batch.reset(idx, state=states)
        local_hold = np.zeros(len(idx), np.int64) if hold is None else np.asarray(hold, np.int64)
        self.origin[idx] = self.chunk
        self.hold[idx] = self.chunk + local_hold
        self.clock_offset[idx] = local_hold * CHUNK_DT
        self._counts[idx] = 0.0
        self.pulse_until[idx] = 0
        self._pulse_on[idx] = False
        self.last_touchdown[idx] = 0.0
        self.last_period[idx] = NOMINAL_STRIDE_PERIOD
        self._right_count[idx] = 0
        for i in idx:
            self.events[i] = [[], []]
        self.pulses_received[idx] = 0
        u0_hip = self.u0_hip.copy()
        u0_hip[idx] = 0.0
        self.set_u0_hip(u0_hip)
        self._write_pulses()

    def set_u0_hip(self, u0_hip: np.ndarray) -> None:
        """Hip-only tonic drive ``(2K,)`` (both hips, neurons 1-4), clipped to +-U0_HIP_LIMIT."""
        self.u0_hip = np.clip(np.asarray(u0_hip, np.float64), -U0_HIP_LIMIT, U0_HIP_LIMIT)
        self.batch.put_rows(self.batch.params, _HIP_ROWS, np.repeat(self.u0_hip[:, None], 2, axis=1))

    def _write_pulses(self) -> None:
        self.batch.put_rows(self.batch.params, _PULSE_ROWS, self.pulse_input())

    def pulse_input(self) -> np.ndarray:
        """``(2K, 2)`` pulse input now on each biped's right, left hip flexor."""
        return self._pulse_on * self.pulse_amplitude

    @property
    def time(self) -> float:
        """Pair (global) time (s) since ``reset``."""
        return self.chunk * CHUNK_DT

    def episode_time(self) -> np.ndarray:
        """``(2K,)`` time (s) since each biped's pair was last started (``reset_pairs``);
        equals ``time`` for all when no pair was restarted on its own."""
        return (self.chunk - self.origin) * CHUNK_DT

    # --- stepping -----------------------------------------------------------------------
    def advance(self, n_chunks: int) -> None:
        """Integrate ``n_chunks`` chunks of 2 ms, with holds and pulses.

        With ``speculative`` (few bipeds), the chunks up to the next known edge (a pulse
        ending, a hold ending, the end of the call) go into one kernel call; if a touchdown
        in them would have started a pulse (or a foot touched down twice), the state is put
        back and the span is redone chunk by chunk around it. Both ways give the same
        numbers bit for bit: the kernel is the same RK4 step sequence however it is split,
        and nothing but a pulse depends on the chunk a touchdown is detected in."""
        target = self.chunk + int(n_chunks)
        while self.chunk < target:
            span = self._quiet_span(target)
            if self.speculative and span > 1 and self._exact_until <= self.chunk:
                self._speculate(span)
            else:
                self._advance_chunks(1)

    def _quiet_span(self, target: int) -> int:
        """Chunks from now to the next edge known in advance (``target``, a pulse or a hold
        ending), at most ``MAX_SPAN_CHUNKS``: no pulse switches off and no hold ends inside."""
        edge = min(target, self.chunk + MAX_SPAN_CHUNKS)
        for ends in (self.pulse_until, self.hold):
            later = ends[ends > self.chunk]
            if later.size:
                edge = min(edge, int(later.min()))
        return edge - self.chunk

    def _step_kernel(self, n_chunks: int) -> None:
        """``n_chunks`` chunks of RK4 steps; bipeds still held stay frozen (inactive)."""
        batch = self.batch
        held = self.chunk < self.hold
        if held.any():
            active = batch.aux_row(AUX_ACTIVE)
            batch.set_aux_row(AUX_ACTIVE, np.where(held, 0.0, active))
            batch.step(n_chunks * self.chunk_steps)
            batch.set_aux_row(AUX_ACTIVE, np.where(held, active, batch.aux_row(AUX_ACTIVE)))
        else:
            batch.step(n_chunks * self.chunk_steps)

    def _advance_chunks(self, n_chunks: int) -> None:
        """``n_chunks`` chunks in one kernel call, then touchdowns and pulse switching (exact
        for one chunk; for more, only when nothing inside them switches a pulse)."""
        self._step_kernel(n_chunks)
        self.chunk += n_chunks
        rows = self.batch.aux_rows(PHASE_ROWS)
        counts = rows[:, 0:2]
        new = counts > self._counts
        if new.any():
            self._touchdowns(np.nonzero(new), rows)
            self._counts = counts
        on = self.pulse_until > self.chunk
        if (on != self._pulse_on).any():
            self._pulse_on = on
            self._write_pulses()

    def _speculate(self, span: int) -> None:
        """Try ``span`` chunks in one kernel call; keep them if no touchdown inside would
        have sent a pulse, else restore and integrate the chunks before that touchdown in
        one call and the chunks around it one by one (``_exact_until``)."""
        batch = self.batch
        saved_state, saved_aux = batch.state.copy(), batch.aux.copy()
        self._step_kernel(span)
        rows = batch.aux_rows(PHASE_ROWS)
        jump = rows[:, 0:2] - self._counts
        where = np.nonzero(jump > 0)
        times = rows[where[0], 2 + where[1]] + self.clock_offset[where[0]]
        sends = (self.pulse_amplitude[self.partner[where[0]], where[1]] != 0.0) \
            & (times >= self.pulse_start[where[0]])
        critical = sends | (jump[where] > 1)
        if not critical.any():
            self.chunk += span
            if where[0].size:
                self._touchdowns(where, rows)
                self._counts = rows[:, 0:2]
            on = self.pulse_until > self.chunk
            if (on != self._pulse_on).any():
                self._pulse_on = on
                self._write_pulses()
            return
        batch.state[...], batch.aux[...] = saved_state, saved_aux
        if (jump[where] > 1).any():  # a foot touched down twice: its first time is lost
            self._exact_until = self.chunk + span
            return
        # Touchdown time -> its chunk, with a chunk of margin either side for rounding.
        first = int((self.origin[where[0]] + np.floor(times / CHUNK_DT))[critical].min())
        quiet = first - 1 - self.chunk
        if quiet > 0:
            self._advance_chunks(quiet)
        self._exact_until = max(self.chunk, first) + 2

    def _touchdowns(self, where: tuple[np.ndarray, np.ndarray], rows: np.ndarray) -> None:
        for i, side in zip(*where, strict=True):
            t = rows[i, 2 + side] + self.clock_offset[i]
            if side == 0:
                if self._right_count[i] > 0:
                    self.last_period[i] = t - self.last_touchdown[i, 0]
                self._right_count[i] += 1
            self.last_touchdown[i, side] = t
            self.events[i][side].append((float(t), float(rows[i, 4 + side])))
            j = self.partner[i]
            if self.pulse_amplitude[j, side] != 0.0 and t >= self.pulse_start[i]:
                self.pulse_until[j, side] = self.chunk + self.pulse_chunks[j]
                self.pulses_received[j, side] += 1

    # --- reading ------------------------------------------------------------------------
    def ended(self) -> tuple[np.ndarray, np.ndarray]:
        """``(fell, diverged)`` booleans ``(2K,)``."""
        rows = self.batch.aux_rows((AUX_FELL, AUX_DIVERGED))
        return rows[:, 0] > 0, rows[:, 1] > 0

    def phase(self) -> np.ndarray:
        """Step phase ``(2K,)``: time since the last right touchdown / last stride period
        (fraction of a cycle; may exceed 1 briefly in a slow stride)."""
        return (self.episode_time() - self.last_touchdown[:, 0]) / self.last_period

    def phase_difference(self) -> np.ndarray:
        """``(2K,)`` partner's phase lag behind this biped, wrapped to [-0.5, 0.5)."""
        ph = self.phase()
        return wrap_phase(ph - ph[self.partner])

    def touchdowns(self, i: int, side: int = 0) -> np.ndarray:
        """``(k, 2)`` touchdowns of biped ``i`` (side 0 right, 1 left): global time (s),
        ankle x (m)."""
        return np.asarray(self.events[i][side], dtype=np.float64).reshape(-1, 2)

    # --- state save and restore -----------------------------------------------------------------
    _BOOKKEEPING = ("hold", "clock_offset", "_counts", "pulse_until", "_pulse_on", "last_touchdown",
                    "last_period", "_right_count", "pulses_received", "u0_hip", "pulse_amplitude",
                    "pulse_chunks", "pulse_start", "origin")
    """Every per-biped array of the Python-side bookkeeping (besides ``chunk``,
    ``_exact_until`` and ``events``)."""

    def get_state(self) -> dict[str, Any]:
        """A picklable snapshot: the batch's kernel arrays (``BipedBatch.get_state``), the
        chunk clock, and copies of every bookkeeping array and touchdown event list."""
        snapshot: dict[str, Any] = {"kind": "PairBatch", "batch": self.batch.get_state(), "chunk": self.chunk,
                                    "exact_until": self._exact_until,
                                    "events": [[self.touchdowns(i, side) for side in range(2)]
                                               for i in range(self.n)]}
        for name in self._BOOKKEEPING:
            snapshot[name.lstrip("_")] = getattr(self, name).copy()
        return snapshot

    def set_state(self, snapshot: Mapping[str, Any]) -> None:
        """Restore a ``get_state`` snapshot of a ``PairBatch`` of the same size and params
        (refused with ``ValueError`` otherwise, nothing changed); it then continues bit for bit."""
        check_snapshot(snapshot, "PairBatch")
        for name in self._BOOKKEEPING:
            mine, saved = getattr(self, name), snapshot[name.lstrip("_")]
            if not isinstance(saved, np.ndarray) or saved.shape != mine.shape or saved.dtype != mine.dtype:
                raise ValueError(f"snapshot[{name.lstrip('_')!r}] must be a {mine.dtype} array of shape "
                                 f"{mine.shape}")
        events = snapshot["events"]
        if len(events) != self.n or any(len(e) != 2 for e in events):
            raise ValueError(f"snapshot['events'] must hold 2 event arrays for each of {self.n} bipeds")
        self.batch.set_state(snapshot["batch"])
        for name in self._BOOKKEEPING:
            setattr(self, name, snapshot[name.lstrip("_")].copy())
        self.chunk = int(snapshot["chunk"])
        self._exact_until = int(snapshot["exact_until"])
        self.events = [[[(float(t), float(x)) for t, x in np.asarray(side).reshape(-1, 2)] for side in biped]
                       for biped in events]


@dataclass(frozen=True)
class PairRewardWeights:
    """Per-agent reward = ``phase * cos(2 pi dphi) - distance * |dx| - speed * |dv| + alive``
    ``- fall`` (once, when the episode ends by a fall or divergence); dphi the phase
    difference (cycles), dx the hip x difference (m), dv the hip speed difference (m/s);
    ``- action * a**2`` with a the agent's own clipped action (0 by default: a price for
    a residual's departure from equation 5)."""

    phase: float = 1.0
    distance: float = 0.5
    speed: float = 0.5
    alive: float = 0.5
    fall: float = 10.0
    action: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):  # stored as floats; numpy scalars accepted, bools refused
            object.__setattr__(self, f.name, real(f"reward weight {f.name}", getattr(self, f.name), 0.0))


class TagaPairEnv(ParallelEnv):
    """Two Taga bipeds side by side; each agent is one biped's higher center.

    ## Description

    Two bipeds (one ``BipedBatch`` of 2) walk on their own copies of the same terrain,
    by their own CPGs (spec ``shared/spec/taga-model.md``). biped_1 differs slightly
    (``character``), so without interaction they drift apart in phase and position.
    Two couplings implement the seed paper's section 4:

    * **pulses** (``pulse=True``, part of the env): when one biped's right (left) ankle
      touches down, ``pulse_amplitude`` is added for ``pulse_duration`` to the input of
      the *other* biped's right (left) hip flexor neuron (neuron 1 / 3). The kernel runs
      in 2 ms chunks; a pulse starts at the first chunk boundary after the touchdown.
      Defaults -0.75 for 0.4 s: with them two identical bipeds always end in phase
      (``taga-envs reproduce fig7map`` maps other pulses).
    * **the higher center** (the agents): each agent sets its biped's hip-only tonic
      drive ``u0_hip`` (added to u0 on neurons 1-4, both hips). In ``action_mode="rate"``
      the action is d(u0_hip)/dt, so equation (5), ``tau0 du0_hip/dt = c1 dx + c2 dv``,
      is a stateless policy of the observation (``agents.analytic_coupler``).

    ## Agents

    ``"biped_0"``, ``"biped_1"``. Both live and end together.

    ## Action space (per agent)

    ``Box(-1, 1, (1,), float32)``; clipped; non-finite, mis-shaped or unknown-agent
    actions raise ``ValueError``. Held for one control step (20 ms).

    | action_mode | meaning |
    |---|---|
    | ``"rate"`` (default) | d(u0_hip)/dt = 0.5 a (1/s), u0_hip kept in +-1 |
    | ``"level"`` | u0_hip = 1.0 a |
    | ``"residual"`` | d(u0_hip)/dt = 0.5 clip(e + a, -1, 1), e = equation (5)'s rate action (obs 62-63) |

    Actions are checked but ignored (u0_hip stays 0) with ``higher_center=False`` and
    until the interaction starts (obs 70).

    ## Observation space (per agent)

    ``Box(-1e4, 1e4, (71,), float32)``:

    | index | observation | unit |
    |---|---|---|
    | 0-61 | own biped: the 62 columns of ``TagaBiped-v0`` (41: u0, 42-49: gains, 1) | see there |
    | 62 | other's hip x - own hip x | m |
    | 63 | other's hip x velocity - own | m/s |
    | 64 | time since the other's last right touchdown | s |
    | 65 | time since the other's last left touchdown | s |
    | 66 | own step phase: time since own last right touchdown / own last stride period | cycles |
    | 67 | pulse input now on own right hip flexor (neuron 1) | - |
    | 68 | pulse input now on own left hip flexor (neuron 3) | - |
    | 69 | own u0_hip | - |
    | 70 | interaction on: pulses sent and actions applied (from ``interaction_start``) | 0/1 |

    Columns 50-51 (hip drives right, left) both hold u0_hip. Times before the first
    touchdown count from the episode start; the stride period
    before two right touchdowns is 1.1 s.

    ## Rewards

    ``PairRewardWeights`` (kwarg ``reward_weights``: the dataclass or a dict), per agent
    ``phase * cos(2 pi dphi) - distance * |dx| - speed * |dv| + alive - fall`` with dphi
    the difference of the two step phases (obs 66), dx, dv as obs 62-63; defaults 1.0,
    0.5 /m, 0.5 s/m, 0.5, 10 (fall: once, when either biped falls or diverges).
    ``reward_mode="shared"`` gives both agents the mean, ``"individual"`` each its own
    (they differ only in the alive and fall terms).

    ## Episode end

    Terminated for both agents when either biped falls (hip below 0.6 m above the
    terrain) or its simulation diverges; truncated after ``max_cycles`` steps (default
    1500 = 30 s). Ended agents leave ``env.agents``.

    ## Info (per agent)

    ``time`` (s), ``hip_x`` (m), ``hip_speed`` (m/s), ``hip_distance`` (other - own, m),
    ``phase_difference`` (other's lag, cycles in [-0.5, 0.5)), ``u0_hip``,
    ``touchdowns`` (right, left in the step), ``pulses_received`` (right, left so far),
    ``fell``, ``diverged``, ``terrain`` (the episode's terrain as its spec string). The
    same keys after ``reset`` and ``step``; numbers, bools, arrays and strings only.

    ## State save and restore

    ``snapshot = env.get_state()`` returns a small picklable dict: both bipeds' kernel
    arrays and all of ``PairBatch``'s bookkeeping (touchdown counts and events, pulse
    timers, holds, the chunk clock, last touchdowns and stride periods, u0_hip), the
    env's step count, live agents, RNG state and the action spaces' RNG states.
    ``env.set_state(snapshot)`` puts the env back there; it continues bit for bit
    (pulses and touchdowns included). A snapshot of another env kind or settings
    (params, character, pulses, action mode, dt, control_dt) is refused with a
    ``ValueError``. ``PairBatch.get_state`` / ``set_state`` do the same for K pairs.

    ## Arguments

    ``pair_v0.parallel_env(params=NOMINAL, character={"u0_offset": 0.15},
    pulse=True, pulse_amplitude=-0.75, pulse_duration=0.4, higher_center=True,
    action_mode="rate", phase_offset=0.0, interaction_start=3.0, max_cycles=1500,
    control_dt=0.02, dt=2e-4, reward_mode="shared", reward_weights=None, terrain=None,
    init_noise=0.0, render_mode=None)``. ``character`` (biped_1 relative to biped_0): ``u0_offset``
    (added to u0), ``leg_scale`` (thigh and shank length), ``mass_scale`` (all masses);
    ``{}`` makes the bipeds identical. ``phase_offset``: biped_1 starts this fraction of
    a stride (T = 1.1 s) later, held frozen at the initial condition meanwhile (rounded
    to 2 ms); negative: biped_0 starts later. ``interaction_start``: seconds after the
    later biped's start from which pulses are sent and actions act. ``terrain``: a
    ``Terrain``, a CLI spec or a callable ``rng -> Terrain`` drawn at every reset.
    ``init_noise``: std (rad) of noise on each biped's initial link angles.
    ``reset(seed=...)`` seeds the terrain, the noise and the action spaces: the same seed
    gives the same episode.

    ## Version history

    * v0: initial release.
    """

    metadata = {"name": "taga_pair_v0", "render_modes": ["human", "rgb_array"], "render_fps": 50,
                "is_parallelizable": True}

    def __init__(self, *, params: BipedParams = NOMINAL, character: Mapping[str, float] | None = None,
                 pulse: bool = True, pulse_amplitude: float = PULSE_AMPLITUDE,
                 pulse_duration: float = PULSE_DURATION, higher_center: bool = True,
                 action_mode: str = "rate", phase_offset: float = 0.0,
                 interaction_start: float = INTERACTION_START, max_cycles: int = 1500,
                 control_dt: float = 0.02, dt: float = ENV_DT, reward_mode: str = "shared",
                 reward_weights: PairRewardWeights | Mapping[str, float] | None = None,
                 terrain: TerrainSource = None, init_noise: float = 0.0,
                 render_mode: str | None = None) -> None:
        if not isinstance(params, BipedParams):
            raise InputTypeError(f"params must be a BipedParams, got {show(params)}")
        character = DEFAULT_CHARACTER if character is None else character
        self.params = (params, character_params(params, character))
        self.character = dict(character)
        self.pulse = flag("pulse", pulse)
        self.higher_center = flag("higher_center", higher_center)
        self.pulse_amplitude = _number("pulse_amplitude", pulse_amplitude, -10.0, 10.0)
        self.pulse_duration = _number("pulse_duration", pulse_duration, CHUNK_DT, 1.0)
        self.action_mode = choice("action_mode", action_mode, ACTION_MODES)
        self.phase_offset = _number("phase_offset", phase_offset, -1.0, 1.0)
        self.interaction_start = _number("interaction_start", interaction_start, 0.0, 600.0)
        self.max_cycles = integer("max_cycles", max_cycles, 1, MAX_EPISODE_STEPS)
        control_dt = _number("control_dt", control_dt, CHUNK_DT, 1.0)
        chunks = control_dt / CHUNK_DT
        if abs(chunks - round(chunks)) > 1e-6:
            raise ValueError(f"control_dt = {control_dt!r} must be a multiple of {CHUNK_DT} s")
        self.chunks_per_step = int(round(chunks))
        self.control_dt = self.chunks_per_step * CHUNK_DT
        self.reward_mode = choice("reward_mode", reward_mode, REWARD_MODES)
        if reward_weights is None:
            reward_weights = PairRewardWeights()
        elif isinstance(reward_weights, Mapping):
            names = {f.name for f in fields(PairRewardWeights)}
            unknown = [show(k) for k in reward_weights if not (isinstance(k, str) and k in names)]
            if unknown:
                raise ValueError(f"reward_weights has unknown key(s) {', '.join(unknown)}")
            reward_weights = PairRewardWeights(**reward_weights)
        elif not isinstance(reward_weights, PairRewardWeights):
            raise InputTypeError(f"reward_weights must be a PairRewardWeights, a dict or None, "
                                 f"got {show(reward_weights)}")
        self.reward_weights = reward_weights
        self.init_noise = _number("init_noise", init_noise, 0.0, 0.2)
        self.terrain_source = terrain
        if not callable(terrain) or isinstance(terrain, Terrain):
            resolve_terrain(terrain, np.random.default_rng(0))  # a bad terrain spec fails here
        self.render_mode = check_render_mode(render_mode, self.metadata["render_modes"])
        if render_mode is not None:
            require_pygame()  # fail here, naming the extra, not at the first frame

        self.possible_agents = list(AGENTS)
        self.agents: list[str] = []
        self.sim = PairBatch(self.params, Flat(), dt=dt,
                             pulse_amplitude=self.pulse_amplitude if self.pulse else 0.0,
                             pulse_duration=self.pulse_duration)
        # The observation columns of TagaBiped-v0 come from the shared core, pointed at
        # this pair's batch (it reads batch, u0, gain_factors and hip_drive only).
        self._core = BipedEnvCore(2, params=params, action_mode="u0", control_dt=control_dt, dt=dt)
        self._core.batch = self.sim.batch
        self._core.u0 = np.array([p.u0 for p in self.params])
        self._rng = np.random.default_rng()
        self._viewer: Any = None
        self.steps = 0
        self._prev_counts = np.zeros((2, 2))
        self._interaction_time = self.interaction_start
        self._terrain_spec = "flat"
        self._last_dx = np.zeros(2)  # the last observation's dx, dv (residual mode's equation 5)
        self._last_dv = np.zeros(2)
        self._last_action = np.zeros(2)
        # Built once per env, held by the env: a functools.lru_cache on the methods (the
        # PettingZoo habit) would hold every env ever made, and never free it.
        self.observation_spaces = {agent: spaces.Box(-OBS_BOUND, OBS_BOUND, (PAIR_OBS_SIZE,), np.float32)
                                   for agent in AGENTS}
        self.action_spaces = {agent: spaces.Box(-1.0, 1.0, (1,), np.float32) for agent in AGENTS}

    # --- spaces ---------------------------------------------------------------------------
    def observation_space(self, agent: str) -> spaces.Box:
        return self.observation_spaces[AGENTS[self._agent_index(agent, "agent")]]

    def action_space(self, agent: str) -> spaces.Box:
        return self.action_spaces[AGENTS[self._agent_index(agent, "agent")]]

    def _agent_index(self, agent: Any, what: str) -> int:
        for i, name in enumerate(AGENTS):
            if isinstance(agent, str) and agent == name:
                return i
        raise ValueError(f"{what} must be one of {AGENTS}, got {show(agent)}")

    # --- episode --------------------------------------------------------------------------
    def reset(self, seed: int | None = None, options: dict | None = None
              ) -> tuple[dict[str, np.ndarray], dict[str, dict]]:
        if seed is not None:
            seed = integer("seed", seed, 0)
            self._rng = np.random.default_rng(seed)
            for i, agent in enumerate(AGENTS):
                self.action_space(agent).seed(int(seed) + i)
        terrain = resolve_terrain(self.terrain_source, self._rng)
        self._terrain_spec = terrain_spec(terrain)
        for i in range(2):
            self.sim.batch.set_terrain(i, terrain)
        states = np.stack([initial_state(p, terrain) for p in self.params])
        if self.init_noise > 0:
            states[:, 2:6] += self._rng.normal(0.0, self.init_noise, (2, 4))
        hold_chunks = int(round(abs(self.phase_offset) * NOMINAL_STRIDE_PERIOD / CHUNK_DT))
        hold = np.array([0, hold_chunks] if self.phase_offset >= 0 else [hold_chunks, 0])
        self._interaction_time = self.interaction_start + hold_chunks * CHUNK_DT
        self.sim.pulse_start[:] = self._interaction_time
        self.sim.reset(states, hold)
        self._core.hip_drive = np.zeros((2, 2))
        self.agents = list(AGENTS)
        self.steps = 0
        self._prev_counts = np.zeros((2, 2))
        obs = self._observe()
        infos = self._infos(np.zeros((2, 2)), np.zeros(2, bool), np.zeros(2, bool))
        if self.render_mode == "human":
            self.render()
        return obs, infos

    def _actions(self, actions: Mapping[str, Any]) -> np.ndarray:
        if not isinstance(actions, Mapping):
            raise InputTypeError(f"actions must be a dict agent -> action, got {show(actions)}")
        for agent in actions:
            self._agent_index(agent, "actions key")
        a = np.zeros(2)
        for i, agent in enumerate(AGENTS):
            if agent not in actions:
                raise ValueError(f"actions has no entry for live agent {agent!r}")
            value = action_array(f"action for {agent}", actions[agent], (1,))
            if not np.isfinite(value).all():
                raise ValueError(f"action for {agent} must be finite, got {value}")
            a[i] = np.clip(value[0], -1.0, 1.0)
        return a

    def step(self, actions: Mapping[str, Any]):
        if not self.agents:
            raise RuntimeError("call reset() before step(), and again after the episode ended")
        a = self._actions(actions)
        self._last_action = a
        if self.higher_center and self._interaction_on():
            self.sim.set_u0_hip(hip_drive_target(self.action_mode, self.sim.u0_hip, a, self._last_dx,
                                                 self._last_dv, self.control_dt))
        self._core.hip_drive = np.repeat(self.sim.u0_hip[:, None], 2, axis=1)
        self.sim.advance(self.chunks_per_step)
        self.steps += 1
        fell, diverged = self.sim.ended()
        ended = bool((fell | diverged).any())
        obs = self._observe()
        rewards = self._rewards(obs, fell | diverged, ended)
        counts = np.array([[len(self.sim.events[i][s]) for s in range(2)] for i in range(2)], float)
        new_td, self._prev_counts = counts - self._prev_counts, counts
        infos = self._infos(new_td, fell, diverged)
        truncated = not ended and self.steps >= self.max_cycles
        terminations = dict.fromkeys(AGENTS, ended)
        truncations = dict.fromkeys(AGENTS, truncated)
        if ended or truncated:
            self.agents = []
        if self.render_mode == "human":
            self.render()
        return obs, rewards, terminations, truncations, infos

    # --- pieces ---------------------------------------------------------------------------
    def _interaction_on(self) -> bool:
        return self.sim.time >= self._interaction_time - 1e-9

    def _observe(self) -> dict[str, np.ndarray]:
        own = self._core.observe()["obs"].astype(np.float64)
        sim = self.sim
        state = sim.batch.state_matrix()
        x, v = state[:, STATE_HIP_X], state[:, STATE_VEL + STATE_HIP_X]
        other = sim.partner
        extra = np.empty((2, PAIR_OBS_SIZE - OBS_SIZE))
        extra[:, 0] = x[other] - x
        extra[:, 1] = v[other] - v
        extra[:, 2:4] = sim.time - sim.last_touchdown[other]
        extra[:, 4] = sim.phase()
        extra[:, 5:7] = sim.pulse_input()
        extra[:, 7] = sim.u0_hip
        extra[:, 8] = float(self._interaction_on())
        obs = np.clip(np.concatenate([own, extra], axis=1), -OBS_BOUND, OBS_BOUND).astype(np.float32)
        self._last_dx = obs[:, OBS_SIZE].astype(np.float64)  # what equation (5) reads, as a policy would
        self._last_dv = obs[:, OBS_SIZE + 1].astype(np.float64)
        return {agent: obs[i] for i, agent in enumerate(AGENTS)}

    def _rewards(self, obs: dict[str, np.ndarray], down: np.ndarray, ended: bool) -> dict[str, float]:
        w = self.reward_weights
        o = obs[AGENTS[0]].astype(np.float64)
        dphi = float(self.sim.phase_difference()[0])
        shared = w.phase * math.cos(2.0 * math.pi * dphi) - w.distance * abs(o[OBS_SIZE]) \
            - w.speed * abs(o[OBS_SIZE + 1])
        # ``ended`` happens once per episode (the agents leave), so the fall term is paid once.
        own = shared + (0.0 if ended else w.alive) - w.fall * down.astype(np.float64)
        if w.action > 0.0:
            own = own - w.action * np.square(self._last_action)
        if self.reward_mode == "shared":
            own[:] = own.mean()
        return {agent: float(own[i]) for i, agent in enumerate(AGENTS)}

    def _infos(self, new_td: np.ndarray, fell: np.ndarray, diverged: np.ndarray) -> dict[str, dict]:
        sim = self.sim
        state = sim.batch.state_matrix()
        x, v = state[:, STATE_HIP_X], state[:, STATE_VEL + STATE_HIP_X]
        dphi = sim.phase_difference()
        return {agent: {"time": sim.time, "hip_x": float(x[i]), "hip_speed": float(v[i]),
                        "hip_distance": float(x[1 - i] - x[i]), "phase_difference": float(dphi[i]),
                        "u0_hip": float(sim.u0_hip[i]), "touchdowns": new_td[i].copy(),
                        "pulses_received": sim.pulses_received[i].astype(np.float64),
                        "fell": bool(fell[i]), "diverged": bool(diverged[i]), "terrain": self._terrain_spec}
                for i, agent in enumerate(AGENTS)}

    # --- rendering ------------------------------------------------------------------------
    def render(self) -> np.ndarray | None:
        """``rgb_array``: an ``(H, W, 3)`` uint8 frame with both bipeds (biped_0 blue,
        biped_1 red; the camera follows their mean hip x). ``human``: shows it."""
        if self.render_mode is None:
            import gymnasium as gym

            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' or 'human'")
            return None
        from ..render.frames import PALETTE, render_frame

        sim = self.sim
        states = sim.batch.state_matrix()
        probe = sim.batch.probe()
        bodies = [p.body for p in self.params]
        dphi = float(sim.phase_difference()[0])
        frame = render_frame(states, sim.batch.terrains[0], [b.thigh_length for b in bodies],
                             [b.shank_length for b in bodies],
                             contacts=probe[[OBS_CONTACT_R, OBS_CONTACT_L]].T > 0.5,
                             colors=PALETTE[:2], camera_x=float(states[:, 0].mean()),
                             text=f"t = {sim.time:5.2f} s  dx = {states[1, 0] - states[0, 0]:+5.2f} m\n"
                                  f"phase diff = {dphi:+5.2f}")
        if self.render_mode == "rgb_array":
            return frame
        if self._viewer is None:
            from ..render.viewer import HumanViewer

            self._viewer = HumanViewer("Taga pair")
        self._viewer.show(frame, self.metadata["render_fps"])
        return None

    def close(self) -> None:
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None

    # --- analysis helpers -----------------------------------------------------------------
    def touchdowns(self, agent: str, side: str = "right") -> np.ndarray:
        """``(k, 2)`` this episode's touchdowns of ``agent``'s ``side`` ankle: time (s,
        episode time), ankle x (m)."""
        side = choice("side", side, ("right", "left"))
        return self.sim.touchdowns(self._agent_index(agent, "agent"), 0 if side == "right" else 1)

    # --- state save and restore -------------------------------------------------------------
    def _config(self) -> dict[str, Any]:
        """What a snapshot must match: it restores state, never these settings."""
        return {"params": self.params, "pulse": self.pulse, "pulse_amplitude": self.pulse_amplitude,
                "pulse_duration": self.pulse_duration, "higher_center": self.higher_center,
                "action_mode": self.action_mode, "dt": self.sim.batch.dt, "control_dt": self.control_dt}

    def get_state(self) -> dict[str, Any]:
        """A small picklable snapshot of the env (see "State save and restore" above)."""
        return {"kind": "TagaPairEnv", "config": self._config(), "sim": self.sim.get_state(),
                "rng": rng_state(self._rng),
                "action_space_rngs": [rng_state(self.action_spaces[a].np_random) for a in AGENTS],
                "steps": self.steps, "prev_counts": self._prev_counts.copy(),
                "interaction_time": self._interaction_time, "agents": list(self.agents),
                "hip_drive": self._core.hip_drive.copy(), "terrain_spec": self._terrain_spec,
                "last_dx": self._last_dx.copy(), "last_dv": self._last_dv.copy()}

    def set_state(self, snapshot: dict[str, Any]) -> None:
        """Restore a ``get_state`` snapshot; the env continues bit for bit from there.
        Refused (``ValueError``, the env unchanged) for a snapshot of another env kind or
        settings."""
        check_snapshot(snapshot, "TagaPairEnv")
        check_config(snapshot["config"], self._config())
        agents = list(snapshot["agents"])
        if agents not in ([], list(AGENTS)):
            raise ValueError(f"snapshot['agents'] must be [] or {list(AGENTS)}, got {show(agents)}")
        self.sim.set_state(snapshot["sim"])
        self._rng = np.random.Generator(type(self._rng.bit_generator)())
        set_rng_state(self._rng, snapshot["rng"])
        for agent, state in zip(AGENTS, snapshot["action_space_rngs"], strict=True):
            set_rng_state(self.action_spaces[agent].np_random, state)
        self.steps = int(snapshot["steps"])
        self._prev_counts = np.array(snapshot["prev_counts"], dtype=np.float64)
        self._interaction_time = float(snapshot["interaction_time"])
        self.agents = agents
        self._core.hip_drive = np.array(snapshot["hip_drive"], dtype=np.float64)
        self._terrain_spec = str(snapshot["terrain_spec"])
        self._last_dx = np.array(snapshot["last_dx"], dtype=np.float64).reshape(2)
        self._last_dv = np.array(snapshot["last_dv"], dtype=np.float64).reshape(2)
