"""Groups of bipeds coupled by touchdown pulses: the engine under the pair env.

``GroupBatch`` holds K groups of M bipeds in one ``BipedBatch`` (biped ``M k + j`` is
member j of group k) and a ``CouplingGraph``: when a member touches down with its right
(left) foot, every member it points to receives ``pulse_amplitude`` on its right (left)
hip flexor neuron for ``pulse_duration``. ``PairBatch`` is M = 2 with each biped pulsing
its partner (the seed paper's section 4, ``taga_pair_v0``); a walking group builds on
``GroupBatch`` with a ring or any other graph. ``CouplingGraph.targets`` is the one
routing rule, also used by ``analysis.prc.simulate_pair``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..validation import InputTypeError, real, show
from .batch import DRIVE_COLUMNS, INITIAL_HIP_HEIGHT, INITIAL_LEFT_ANGLE, INITIAL_RIGHT_ANGLE, BipedBatch
from .fields import N_FEEDBACK_GAINS
from .layout import (
    AUX_TD_COUNT_L,
    AUX_TD_COUNT_R,
    N_STATE,
    STATE_HIP_X,
    STATE_HIP_Y,
    STATE_SHANK_L,
    STATE_SHANK_R,
    STATE_THIGH_L,
    STATE_THIGH_R,
)
from .params import DT_MAX, NOMINAL_STRIDE_PERIOD, BipedParams, BodyParams
from .snapshot import (
    MAX_COUNT,
    Array,
    Context,
    Int,
    Part,
    Path,
    Record,
    Seq,
    Setting,
    refuse,
    refuse_where,
    shown,
)
from .terrain import Terrain

CHUNK_DT = 0.002
"""The kernel is stepped in chunks of 2 ms; touchdowns are detected and pulses switched
at chunk boundaries, so a pulse starts 0-2 ms after the touchdown that triggers it."""
SPECULATIVE_MAX_BIPEDS = 8
"""A group batch speculates (several chunks per kernel call) for at most this many bipeds."""
MAX_SPAN_CHUNKS = 50
"""Longest speculative span (chunks; 0.1 s, well under a step, so a foot touches down at
most once in it and a failed span wastes little)."""
PULSE_AMPLITUDE = -0.75
"""Default pulse added to a hip flexor neuron's input (< 0 inhibitory;
``docs/rationale/pair-coupling.md``)."""
PULSE_DURATION = 0.4
"""Default pulse duration (s); rounded to whole 2 ms chunks."""
HIP_FLEXOR_NEURONS = (0, 2)
"""A right (left) touchdown pulses the target's right (left) hip flexor: neuron 1 (3) of
docs/model.md, index 0 (2) of ``extra``."""
U0_HIP_LIMIT = 1.0
"""u0_hip is kept within +-U0_HIP_LIMIT by default (it adds to u0 on neurons 1-4);
``GroupBatch(u0_hip_limit=...)`` and the pair env's ``u0_hip_limit`` set another bound."""
INTERACTION_START = 3.0
"""Pulses (and the pair env's actions) take effect this long (s) after the later biped
started walking: both are past the start transient then (a pulse or a u0_hip change
during the first two strides can make a biped fall)."""
CHARACTER_RANGES: dict[str, tuple[float, float]] = {
    "u0_offset": (-2.0, 2.0), "leg_scale": (0.8, 1.25), "mass_scale": (0.65, 2.0)}
"""Allowed range of each ``character_params`` key. ``mass_scale`` starts at 0.65: below,
the envs' dt = 2e-4 s is too coarse for the lighter body (measured, 10 s on flat ground:
x 0.5 diverges at 8 ms, x 0.55 and 0.6 fall within 0.03 s, where dt = 1e-4 s walks them;
from 0.65 on both steps agree). Light bodies on short legs (leg x <= 0.9), which fall
at about 0.3 s at either step, fall sooner or are flagged diverged at 2e-4."""
# The batch fields read or written every chunk or step (``BipedBatch.flat_index`` names).
_TOUCHDOWN_FIELDS = ("td_count_right", "td_count_left", "td_time_right", "td_time_left", "td_x_right",
                     "td_x_left")
_ENDED_FIELDS = ("fell", "diverged")
_HIP_MOTION_FIELDS = ("hip_x", "hip_vx")
_HIP_DRIVE_FIELDS = ("u0_hip_right", "u0_hip_left")
_PULSE_FIELDS = tuple(f"extra_{neuron + 1}" for neuron in HIP_FLEXOR_NEURONS)
_GAIN_FIELDS = tuple(f"gain_{k + 1}" for k in range(N_FEEDBACK_GAINS))


_PULSE_COLUMNS = [DRIVE_COLUMNS.index(name) for name in _PULSE_FIELDS]
_HIP_COLUMNS = [DRIVE_COLUMNS.index(name) for name in _HIP_DRIVE_FIELDS]
_TOUCHDOWN_COUNT_COLUMNS = [AUX_TD_COUNT_R, AUX_TD_COUNT_L]


def _group_clock(record: Mapping[str, Any], path: Path, ctx: Context) -> None:
    """origin <= chunk, hold >= origin, clock_offset = (hold - origin) x CHUNK_DT,
    pulse_until <= chunk + pulse_chunks, exact_until <= chunk + MAX_SPAN_CHUNKS + 2 (the
    clock and what the chunks since each biped's start give)."""
    chunk, origin, hold = int(record["chunk"]), record["origin"], record["hold"]
    refuse_where(origin > chunk, (*path, "origin"), lambda at: f"= {origin[at]} is after chunk = {chunk}")
    refuse_where(hold < origin, (*path, "hold"), lambda at: f"= {hold[at]} is before origin = {origin[at]}")
    offset, want = record["clock_offset"], (hold - origin) * CHUNK_DT
    refuse_where(offset != want, (*path, "clock_offset"),
                 lambda at: f"= {shown(offset[at])} differs from (hold - origin) x {CHUNK_DT} s = "
                            f"{shown(want[at])}")
    until, latest = record["pulse_until"], chunk + ctx.owner.pulse_chunks[:, None]
    refuse_where(until > latest, (*path, "pulse_until"),
                 lambda at: f"= {until[at]} is beyond chunk + pulse_chunks = {latest[at]}")
    exact = int(record["exact_until"])
    if exact > chunk + MAX_SPAN_CHUNKS + 2:
        raise refuse((*path, "exact_until"), f"= {exact} is beyond chunk + {MAX_SPAN_CHUNKS + 2} = "
                     f"{chunk + MAX_SPAN_CHUNKS + 2} (the longest span redone chunk by chunk)")


def _group_pulses(record: Mapping[str, Any], path: Path, ctx: Context) -> None:
    """pulse_on is pulse_until > chunk; the kernel's pulse and hip inputs (batch.drives
    extra_1, extra_3; u0_hip_right, u0_hip_left) are pulse_on x pulse_amplitude and u0_hip."""
    on, want = record["pulse_on"], record["pulse_until"] > int(record["chunk"])
    refuse_where(on != want, (*path, "pulse_on"),
                 lambda at: f"= {on[at]} but pulse_until > chunk is {want[at]}")
    drives = record["batch"]["drives"]
    given = np.zeros(drives.shape)
    given[:, _PULSE_COLUMNS] = on * ctx.owner.pulse_amplitude
    bad = np.zeros(drives.shape, bool)
    bad[:, _PULSE_COLUMNS] = drives[:, _PULSE_COLUMNS] != given[:, _PULSE_COLUMNS]
    refuse_where(bad, (*path, "batch", "drives"),
                 lambda at: f"= {shown(drives[at])} differs from pulse_on x pulse_amplitude = "
                            f"{shown(given[at])} (the pulse input)")
    hips, u0_hip = drives[:, _HIP_COLUMNS], record["u0_hip"]
    refuse_where((hips != u0_hip[:, None]).any(axis=1), (*path, "u0_hip"),
                 lambda at: f"= {shown(u0_hip[at])} differs from the kernel's hip drives "
                            f"{hips[at].tolist()} (batch.drives)")


def _group_touchdowns(record: Mapping[str, Any], path: Path, ctx: Context) -> None:
    """counts are the kernel's touchdown counts (batch.aux); right_count, last_touchdown
    and last_period follow from events (count, last time, last right-to-right interval)."""
    counts, kernel_counts = record["counts"], record["batch"]["aux"][:, _TOUCHDOWN_COUNT_COLUMNS]
    refuse_where(counts != kernel_counts, (*path, "counts"),
                 lambda at: f"= {shown(counts[at])} differs from the kernel's count "
                            f"{shown(kernel_counts[at])} (batch.aux)")
    right_count, last, period = record["right_count"], record["last_touchdown"], record["last_period"]
    for i, (right, left) in enumerate(record["events"]):
        if right_count[i] != len(right):
            raise refuse((*path, "right_count", (i,)), f"= {right_count[i]} differs from the {len(right)} "
                         f"right touchdowns in events[{i}][0]")
        for side, times in enumerate((right, left)):
            want = float(times[-1, 0]) if len(times) else 0.0
            if last[i, side] != want:
                raise refuse((*path, "last_touchdown", (i, side)), f"= {shown(last[i, side])} differs from "
                             f"{want!r}, the last time in events[{i}][{side}] (0 before one)")
        want = float(right[-1, 0] - right[-2, 0]) if len(right) > 1 else NOMINAL_STRIDE_PERIOD
        if period[i] != want:
            raise refuse((*path, "last_period", (i,)), f"= {shown(period[i])} differs from {want!r}, the "
                         f"last interval of events[{i}][0] (NOMINAL_STRIDE_PERIOD before two)")


GROUP_SNAPSHOT = Record({
    "batch": Part("BipedBatch"),
    "chunk": Int(0, MAX_COUNT),
    "exact_until": Int(0, MAX_COUNT),
    "events": Seq(Seq(Array("float64", (None, 2), low=np.array([0.0, -np.inf])), 2), "n"),
    "hold": Array("int64", ("n",), low=0, high=MAX_COUNT),
    "clock_offset": Array("float64", ("n",), low=0.0),
    "counts": Array("float64", ("n", 2), low=0.0, whole=True),
    "pulse_until": Array("int64", ("n", 2), low=0, high=MAX_COUNT),
    "pulse_on": Array("bool", ("n", 2)),
    "last_touchdown": Array("float64", ("n", 2), low=0.0),
    "last_period": Array("float64", ("n",), low=0.0),
    "right_count": Array("int64", ("n",), low=0),
    "pulses_received": Array("int64", ("n", 2), low=0),
    "u0_hip": Array("float64", ("n",), low=lambda group: -group.u0_hip_limit,
                    high=lambda group: group.u0_hip_limit),
    "pulse_amplitude": Setting(lambda group: group.pulse_amplitude),
    "pulse_chunks": Setting(lambda group: group.pulse_chunks),
    "pulse_start": Array("float64", ("n",)),
    "origin": Array("int64", ("n",), low=0, high=MAX_COUNT),
}, kind="GroupBatch", rules=(_group_clock, _group_pulses, _group_touchdowns))
"""The ``GroupBatch`` snapshot of ``n`` bipeds: the whole batch (``BipedBatch`` snapshot
in lane order), the chunk clock, each biped's touchdown events ``(m, 2)`` (time >= 0 s,
ankle x m) and the bookkeeping arrays; ``pulse_amplitude`` and ``pulse_chunks`` are the
group's settings. ``rules`` tie the derived fields to what they derive from."""
PAIR_SNAPSHOT = GROUP_SNAPSHOT.with_kind("PairBatch")
"""The ``PairBatch`` snapshot: ``GROUP_SNAPSHOT`` of kind ``"PairBatch"``."""


@dataclass(frozen=True)
class CouplingGraph:
    """Who pulses whom inside a group of ``size`` bipeds: ``edges`` (source, target) member
    pairs; a touchdown of the source's right (left) foot pulses the target's right (left)
    hip flexor."""

    size: int
    edges: tuple[tuple[int, int], ...]

    def __post_init__(self) -> None:
        if isinstance(self.size, bool) or not isinstance(self.size, int) or self.size < 1:
            raise ValueError(f"CouplingGraph.size must be an integer >= 1, got {show(self.size)}")
        for a, b in self.edges:
            if not (0 <= a < self.size and 0 <= b < self.size) or a == b:
                raise ValueError(f"CouplingGraph edge ({a}, {b}) must join two members in [0, {self.size})")
        if len(set(self.edges)) != len(self.edges):
            raise ValueError("CouplingGraph edges must not repeat")

    @classmethod
    def pair(cls) -> CouplingGraph:
        """Two bipeds, each pulsing the other (the pair env)."""
        return cls(2, ((0, 1), (1, 0)))

    @classmethod
    def ring(cls, size: int) -> CouplingGraph:
        """``size`` bipeds, member j pulsing member j + 1 (mod size)."""
        return cls(size, tuple((j, (j + 1) % size) for j in range(size)))

    def targets(self, n_groups: int) -> list[np.ndarray]:
        """For every biped ``size k + j`` of ``n_groups`` groups, the bipeds its touchdowns
        pulse (int64 arrays, in edge order)."""
        out = []
        for i in range(n_groups * self.size):
            k, j = divmod(i, self.size)
            out.append(np.array([k * self.size + b for a, b in self.edges if a == j], np.int64))
        return out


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
    """The initial condition of docs/model.md ``(36,)``, with the hip height scaled by
    the leg length (so that longer legs do not start below the ground)."""
    s = np.zeros(N_STATE)
    legs = params.body.thigh_length + params.body.shank_length
    spec_legs = BodyParams().thigh_length + BodyParams().shank_length
    s[STATE_HIP_X] = 0.0
    s[STATE_HIP_Y] = INITIAL_HIP_HEIGHT * legs / spec_legs + float(terrain.height(0.0))
    s[STATE_THIGH_R] = s[STATE_SHANK_R] = INITIAL_RIGHT_ANGLE
    s[STATE_THIGH_L] = s[STATE_SHANK_L] = INITIAL_LEFT_ANGLE
    return s


class GroupBatch:
    """K groups of M bipeds in one ``BipedBatch``: biped ``M k + j`` is member j of group k.

    Time advances in 2 ms chunks (``advance``). After each chunk new touchdowns are read
    from the kernel's counters (exact to the integration step); a right (left) touchdown of
    one biped switches on ``pulse_amplitude`` for ``pulse_duration`` on the right (left) hip
    flexor neuron of each biped ``graph`` routes it to, from the next chunk on. ``hold``
    chunks at the start keep a biped frozen at its initial condition (a phase offset);
    such a biped's own clock lags the group's, and every time reported here is the group's
    episode time in s (since ``reset``, or since the group's own ``reset_groups``: groups
    of one batch may be restarted on their own, as the batched SB3 adapter does at episode
    ends).

    Args:
        params: M K ``BipedParams``.
        terrains: one ``Terrain`` for all or M K of them.
        graph: the ``CouplingGraph`` of every group (its ``size`` is M).
        dt: integration step (s); ``CHUNK_DT`` must be a whole number of steps.
        pulse_amplitude: pulse received by each biped: a scalar, ``(MK,)`` (both hip
            flexors alike) or ``(MK, 2)`` (right, left hip flexor; 0 = none on that side).
        pulse_duration: ``(MK,)`` (or scalar) pulse duration (s), rounded to chunks.
        pulse_start: ``(MK,)`` (or scalar) time (s) before which a biped's touchdowns
            send no pulse.
        speculative: step up to the next known edge in one kernel call and redo it chunk by
            chunk only around a touchdown that sends a pulse (same numbers, fewer kernel
            calls); default: on for at most ``SPECULATIVE_MAX_BIPEDS`` bipeds (with many
            groups some touchdown sends a pulse in almost every span).
        u0_hip_limit: ``set_u0_hip`` keeps every hip drive within +-this.
        integrator: ``"rk4"`` (the reference) or ``"semi_implicit"`` (``BipedBatch``).

    ``get_state()`` / ``set_state(snapshot)`` save and restore the groups bit for bit: the
    kernel arrays and every piece of the bookkeeping above (counts, pulse timers, holds,
    the chunk clock, touchdown events, last touchdowns and periods, u0_hip).
    """

    _KIND = "GroupBatch"

    def __init__(self, params: Sequence[BipedParams], terrains: Terrain | Sequence[Terrain], *,
                 graph: CouplingGraph, dt: float = DT_MAX,
                 pulse_amplitude: np.ndarray | float = PULSE_AMPLITUDE,
                 pulse_duration: np.ndarray | float = PULSE_DURATION,
                 pulse_start: np.ndarray | float = 0.0, speculative: bool | None = None,
                 u0_hip_limit: float = U0_HIP_LIMIT, integrator: str = "rk4") -> None:
        if not isinstance(graph, CouplingGraph):
            raise InputTypeError(f"graph must be a CouplingGraph, got {show(graph)}")
        params = list(params)
        m = graph.size
        if len(params) < m or len(params) % m:
            raise ValueError(f"params must hold a multiple (M K >= M) of M = {m} BipedParams, "
                             f"got {len(params)}")
        self.graph = graph
        self.group_size = m
        self.n = len(params)
        self.n_groups = self.n // m
        self.targets = graph.targets(self.n_groups)
        """For each biped, the bipeds its touchdowns pulse (``CouplingGraph.targets``)."""
        self._edge_src = np.concatenate([np.full(len(t), i, np.int64) for i, t in enumerate(self.targets)])
        self._edge_dst = np.concatenate([*self.targets, np.zeros(0, np.int64)])
        self.batch = BipedBatch(params, terrains if isinstance(terrains, Terrain) else list(terrains),
                                dt=dt, n=self.n, integrator=integrator)
        chunk = CHUNK_DT / self.batch.dt
        if abs(chunk - round(chunk)) > 1e-6:
            raise ValueError(f"dt = {dt!r} must divide the {CHUNK_DT} s chunk")
        self.chunk_steps = int(round(chunk))
        # Flat offsets of those fields, looked up once: a lookup per access cost more than
        # the gather itself.
        batch = self.batch
        self._touchdown_index = batch.flat_index("aux", _TOUCHDOWN_FIELDS)
        self._ended_index = batch.flat_index("aux", _ENDED_FIELDS)
        self._hip_motion_index = batch.flat_index("state", _HIP_MOTION_FIELDS)
        self._hip_drive_index = batch.flat_index("params", _HIP_DRIVE_FIELDS)
        self._pulse_index = batch.flat_index("params", _PULSE_FIELDS)
        self._gain_index = batch.flat_index("params", _GAIN_FIELDS)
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
        self.u0_hip_limit = real("u0_hip_limit", u0_hip_limit, 0.0)
        self.u0_hip = np.zeros(self.n)
        self.reset()

    # --- state ------------------------------------------------------------------------
    def reset(self, states: np.ndarray | None = None, hold: np.ndarray | None = None) -> None:
        """Start all bipeds at ``states`` ``(MK, 36)`` (default: docs/model.md, hip
        height scaled by leg length) and hold biped i frozen for ``hold[i]`` chunks; the
        group clock (``chunk``) restarts at 0."""
        self.chunk = 0
        self._exact_until = 0  # chunk before which advance goes chunk by chunk (speculation failed)
        self.origin = np.zeros(self.n, np.int64)
        """``(MK,)`` chunk at which each biped's episode started (``reset_groups``)."""
        self.hold = np.zeros(self.n, np.int64)  # chunk (absolute) until which a biped is frozen
        self.clock_offset = np.zeros(self.n)
        self._counts = np.zeros((self.n, 2))
        self.pulse_until = np.zeros((self.n, 2), np.int64)
        self._pulse_on = np.zeros((self.n, 2), bool)
        self.last_touchdown = np.zeros((self.n, 2))  # episode s; 0 = episode start
        self.last_period = np.full(self.n, NOMINAL_STRIDE_PERIOD)
        self._right_count = np.zeros(self.n, np.int64)
        self.events: list[list[list[tuple[float, float]]]] = [[[], []] for _ in range(self.n)]
        self.event_counts = np.zeros((self.n, 2))
        """``(MK, 2)`` float: ``len(events[i][side])``, kept with the events so that a step's
        new touchdowns are one subtraction (not a list length per biped and side)."""
        self.pulses_received = np.zeros((self.n, 2), np.int64)
        self.u0_hip = np.zeros(self.n)
        self.reset_groups(np.arange(self.n_groups), states, hold)

    def members(self, groups: Sequence[int] | np.ndarray) -> np.ndarray:
        """The biped indices of ``groups``, group by group."""
        m = self.group_size
        return (m * np.asarray(groups, np.int64)[:, None] + np.arange(m)[None, :]).reshape(-1)

    def reset_groups(self, groups: Sequence[int] | np.ndarray, states: np.ndarray | None = None,
                     hold: np.ndarray | None = None) -> None:
        """Start ``groups`` anew now (the others walk on): their bipeds at ``states``
        ``(M len(groups), 36)`` (default: docs/model.md), biped i of them held frozen for
        ``hold[i]`` chunks; their episode clock (``episode_time``) restarts at 0."""
        idx = self.members(groups)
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
        self.event_counts[idx] = 0.0
        self.pulses_received[idx] = 0
        u0_hip = self.u0_hip.copy()
        u0_hip[idx] = 0.0
        self.set_u0_hip(u0_hip)
        self._write_pulses()

    def set_u0_hip(self, u0_hip: np.ndarray) -> None:
        """Hip-only tonic drive ``(MK,)`` (both hips, neurons 1-4), clipped to +-``u0_hip_limit``."""
        self.u0_hip = np.clip(np.asarray(u0_hip, np.float64), -self.u0_hip_limit, self.u0_hip_limit)
        self.batch.params.reshape(-1)[self._hip_drive_index] = self.u0_hip[:, None]  # both hips

    def set_gain_factor(self, gain: int, factor: np.ndarray) -> None:
        """Sensory gain ``gain`` (index into a1..a8) of every biped: its own params' value
        times ``factor`` ``(MK,)``."""
        base = np.array([p.feedback.as_tuple()[gain] for p in self.batch.params_list])
        self.batch.params.reshape(-1)[self._gain_index[:, gain]] = base * np.asarray(factor, np.float64)

    def _write_pulses(self) -> None:
        self.batch.params.reshape(-1)[self._pulse_index] = self.pulse_input()

    def pulse_input(self) -> np.ndarray:
        """``(MK, 2)`` pulse input now on each biped's right, left hip flexor."""
        return self._pulse_on * self.pulse_amplitude

    @property
    def time(self) -> float:
        """Group (global) time (s) since ``reset``."""
        return self.chunk * CHUNK_DT

    def episode_time(self) -> np.ndarray:
        """``(MK,)`` time (s) since each biped's group was last started (``reset_groups``);
        equals ``time`` for all when no group was restarted on its own."""
        return (self.chunk - self.origin) * CHUNK_DT

    # --- stepping -----------------------------------------------------------------------
    def advance(self, n_chunks: int) -> None:
        """Integrate ``n_chunks`` chunks of 2 ms, with holds and pulses.

        With ``speculative`` (few bipeds), the chunks up to the next known edge (a pulse
        ending, a hold ending, the end of the call) go into one kernel call; if a touchdown
        in them would have started a pulse (or a foot touched down twice), the state is put
        back and the span is redone chunk by chunk around it. Both ways give the same
        numbers bit for bit: the kernel is the same step sequence however it is split,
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
        """``n_chunks`` chunks of steps; bipeds still held stay frozen (inactive)."""
        batch = self.batch
        held = self.chunk < self.hold
        if held.any():
            active = batch.active
            batch.active = active & ~held
            batch.step(n_chunks * self.chunk_steps)
            batch.active = np.where(held, active, batch.active)
        else:
            batch.step(n_chunks * self.chunk_steps)

    def _advance_chunks(self, n_chunks: int) -> None:
        """``n_chunks`` chunks in one kernel call, then touchdowns and pulse switching (exact
        for one chunk; for more, only when nothing inside them switches a pulse)."""
        self._step_kernel(n_chunks)
        self.chunk += n_chunks
        rows = self._touchdown_rows()
        counts = rows[:, 0:2]
        new = counts > self._counts
        if new.any():
            self._touchdowns(np.nonzero(new), rows)
            self._counts = counts
        self._switch_pulses()

    def _switch_pulses(self) -> None:
        """Switch pulses on and off for the chunk clock now (writes the kernel's inputs
        only when some pulse changed)."""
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
        rows = self._touchdown_rows()
        jump = rows[:, 0:2] - self._counts
        touched = jump > 0
        if not touched.any():  # the usual span: no touchdown, so nothing to route or redo
            self.chunk += span
            self._switch_pulses()
            return
        where = np.nonzero(touched)
        times = rows[where[0], 2 + where[1]] + self.clock_offset[where[0]]
        sends = self._reaches()[where] & (times >= self.pulse_start[where[0]])
        critical = sends | (jump[where] > 1)
        if not critical.any():
            self.chunk += span
            self._touchdowns(where, rows)
            self._counts = rows[:, 0:2]
            self._switch_pulses()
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

    def _touchdown_rows(self) -> np.ndarray:
        """``(MK, 6)`` the kernel's touchdown counts, last times and ankle x (right, left each)."""
        return self.batch.aux.reshape(-1)[self._touchdown_index]

    def _reaches(self) -> np.ndarray:
        """``(MK, 2)``: whether a right / left touchdown of a biped would pulse anyone
        (some target has a nonzero pulse on that side)."""
        reach = np.zeros((self.n, 2), bool)
        np.logical_or.at(reach, self._edge_src, self.pulse_amplitude[self._edge_dst] != 0.0)
        return reach

    def _touchdowns(self, where: tuple[np.ndarray, np.ndarray], rows: np.ndarray) -> None:
        for i, side in zip(*where, strict=True):
            t = rows[i, 2 + side] + self.clock_offset[i]
            if side == 0:
                if self._right_count[i] > 0:
                    self.last_period[i] = t - self.last_touchdown[i, 0]
                self._right_count[i] += 1
            self.last_touchdown[i, side] = t
            self.events[i][side].append((float(t), float(rows[i, 4 + side])))
            self.event_counts[i, side] += 1.0
            for j in self.targets[i]:
                if self.pulse_amplitude[j, side] != 0.0 and t >= self.pulse_start[i]:
                    self.pulse_until[j, side] = self.chunk + self.pulse_chunks[j]
                    self.pulses_received[j, side] += 1

    # --- reading ------------------------------------------------------------------------
    def ended(self) -> tuple[np.ndarray, np.ndarray]:
        """``(fell, diverged)`` booleans ``(MK,)``."""
        rows = self.batch.aux.reshape(-1)[self._ended_index]
        return rows[:, 0] > 0, rows[:, 1] > 0

    def hip_motion(self) -> np.ndarray:
        """``(MK, 2)`` hip x (m) and hip x velocity (m/s) of every biped, in one gather."""
        return self.batch.state.reshape(-1)[self._hip_motion_index]

    def phase(self, episode_time: np.ndarray | None = None) -> np.ndarray:
        """Step phase ``(MK,)``: time since the last right touchdown / last stride period
        (fraction of a cycle; may exceed 1 briefly in a slow stride). ``episode_time``:
        ``self.episode_time()`` if the caller has it already (the pair observation does)."""
        if episode_time is None:
            episode_time = self.episode_time()
        return (episode_time - self.last_touchdown[:, 0]) / self.last_period

    def touchdowns(self, i: int, side: int = 0) -> np.ndarray:
        """``(k, 2)`` touchdowns of biped ``i`` (side 0 right, 1 left): global time (s),
        ankle x (m)."""
        return np.asarray(self.events[i][side], dtype=np.float64).reshape(-1, 2)

    # --- state save and restore -----------------------------------------------------------------
    _BOOKKEEPING = ("hold", "clock_offset", "_counts", "pulse_until", "_pulse_on", "last_touchdown",
                    "last_period", "_right_count", "pulses_received", "u0_hip", "pulse_start", "origin")
    """Every per-biped array of the Python-side bookkeeping a snapshot restores (besides
    ``chunk``, ``_exact_until`` and ``events``; ``pulse_amplitude`` and ``pulse_chunks``
    are settings)."""
    _SNAPSHOT = GROUP_SNAPSHOT

    def get_state(self) -> dict[str, Any]:
        """A picklable snapshot in the format ``GROUP_SNAPSHOT`` declares: the batch's
        kernel arrays (``BipedBatch.get_state``), the chunk clock, and copies of every
        bookkeeping array and touchdown event list."""
        arrays = {name.lstrip("_"): getattr(self, name).copy() for name in self._BOOKKEEPING}
        events = [[self.touchdowns(i, side) for side in range(2)] for i in range(self.n)]
        return self._SNAPSHOT.write(self, batch=self.batch.get_state(), chunk=self.chunk,
                                    exact_until=self._exact_until, events=events, **arrays)

    def set_state(self, snapshot: Mapping[str, Any], *, checked: bool = False) -> None:
        """Restore a ``get_state`` snapshot of a batch of the same kind, size, params and
        pulses (refused with a ``SnapshotError``, a ``ValueError`` naming the field,
        otherwise; nothing changed); it then continues bit for bit. ``checked``: the
        caller's ``check_state`` passed this very snapshot (its owner checks all parts first)."""
        chunk, exact_until, events = self._restored(snapshot) if checked else self.check_state(snapshot)
        self.batch.set_state(snapshot["batch"], checked=True)
        for name in self._BOOKKEEPING:
            setattr(self, name, snapshot[name.lstrip("_")].copy())
        self.chunk, self._exact_until, self.events = chunk, exact_until, events
        self.event_counts = np.array([[len(side) for side in biped] for biped in self.events], np.float64)

    def check_state(self, snapshot: Any, *, path: Path = (),
                    params: Sequence[BipedParams] | None = None) -> tuple[int, int, list[Any]]:
        """The chunk clock, exact-until chunk and touchdown events ``set_state`` restores,
        or the ``SnapshotError`` it raises (naming the field, from ``path``: where the
        snapshot sits in its owner's); changes nothing. ``params``: the ``BipedParams``
        each biped will have (default: its own now)."""
        def batch_part(value: Any, where: Path, ctx: Context) -> np.ndarray:
            lanes = self.batch.check_state(value, path=where, dims={"k": self.n}, params=params)
            if not np.array_equal(lanes, np.arange(self.n)):
                raise refuse((*where, "indices"), f"= {value['indices'].tolist()} must be 0 .. {self.n - 1}: "
                             "a group snapshot holds its whole batch in lane order")
            return lanes

        self._SNAPSHOT.check(snapshot, path, Context(owner=self, noun="group", dims={"n": self.n},
                                                     parts={"BipedBatch": batch_part}))
        return self._restored(snapshot)

    @staticmethod
    def _restored(snapshot: Mapping[str, Any]) -> tuple[int, int, list[Any]]:
        """The chunk clock, exact-until chunk and event lists of a checked snapshot."""
        events = [[[(float(t), float(x)) for t, x in side.tolist()] for side in biped]
                  for biped in snapshot["events"]]
        return int(snapshot["chunk"]), int(snapshot["exact_until"]), events


class PairBatch(GroupBatch):
    """K pairs of bipeds (``GroupBatch`` with M = 2, ``CouplingGraph.pair()``): biped ``2k``
    and ``2k + 1`` form pair k and each pulses the other (``partner``). Arguments as
    ``GroupBatch`` less ``graph``; ``dt`` defaults to the envs' 2e-4 s."""

    _KIND = "PairBatch"
    _SNAPSHOT = PAIR_SNAPSHOT

    def __init__(self, params: Sequence[BipedParams], terrains: Terrain | Sequence[Terrain], *,
                 dt: float = DT_MAX, pulse_amplitude: np.ndarray | float = PULSE_AMPLITUDE,
                 pulse_duration: np.ndarray | float = PULSE_DURATION,
                 pulse_start: np.ndarray | float = 0.0, speculative: bool | None = None,
                 u0_hip_limit: float = U0_HIP_LIMIT, integrator: str = "rk4") -> None:
        params = list(params)
        if len(params) < 2 or len(params) % 2:
            raise ValueError(f"params must hold an even number (2K >= 2) of BipedParams, got {len(params)}")
        self.partner = np.arange(len(params)) ^ 1
        """``(2K,)`` each biped's partner."""
        super().__init__(params, terrains, graph=CouplingGraph.pair(), dt=dt, pulse_amplitude=pulse_amplitude,
                         pulse_duration=pulse_duration, pulse_start=pulse_start, speculative=speculative,
                         u0_hip_limit=u0_hip_limit, integrator=integrator)

    def reset_pairs(self, pairs: Sequence[int] | np.ndarray, states: np.ndarray | None = None,
                    hold: np.ndarray | None = None) -> None:
        """``reset_groups`` of pairs ``pairs``."""
        self.reset_groups(pairs, states, hold)
