"""``BipedBatch``: N bipeds in kernel layout, the one stepping API everything uses.

The single env, the vector env, the pair env and the batched analyses all hold a
``BipedBatch``; N = 1 is the same code. Arrays are ``(n_blocks, rows, LANES)``; the
accessors below return ``(N,)`` / ``(N, k)`` views or copies with named fields.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..validation import InputTypeError, integer, real, show
from . import kernel
from .dispatch import run_blocks
from .fields import AUX_FIELDS, DRIVE_FIELDS, N_FEEDBACK_GAINS, STATE_FIELDS
from .layout import (
    AUX_ACTIVE,
    AUX_CONTACT_L,
    AUX_CONTACT_R,
    AUX_DIVERGED,
    AUX_FELL,
    AUX_REST_X_L,
    AUX_REST_X_R,
    AUX_REST_Y_L,
    AUX_REST_Y_R,
    AUX_STEPS,
    AUX_TD_COUNT_L,
    AUX_TD_COUNT_R,
    AUX_TD_TIME_L,
    AUX_TD_TIME_R,
    AUX_TD_X_L,
    AUX_TD_X_R,
    AUX_WORK,
    LANES,
    N_AUX,
    N_NEURONS,
    N_OBS,
    N_PARAM,
    N_PUSH,
    N_RAMP,
    N_STATE,
    OBS_ANKLE,
    OBS_CONTACT_L,
    OBS_CONTACT_R,
    P_A,
    P_B1,
    P_B2,
    P_BETA,
    P_BG,
    P_BK,
    P_EXTRA,
    P_FALL_HEIGHT,
    P_FREEZE_ON_FALL,
    P_G,
    P_INV_TAU_DISTAL,
    P_INV_TAU_HIP,
    P_INV_TAUP_DISTAL,
    P_INV_TAUP_HIP,
    P_JA,
    P_JB,
    P_KA,
    P_KB,
    P_KC,
    P_KG,
    P_KK,
    P_L1,
    P_L2,
    P_M,
    P_M1,
    P_M2,
    P_MT,
    P_PAE,
    P_PAF,
    P_PHE,
    P_PHF,
    P_PKE,
    P_PKF,
    P_PUSH,
    P_RAMP_DS,
    P_RAMP_X,
    P_TABLE_INV_DX,
    P_TABLE_N,
    P_TABLE_OFFSET,
    P_TABLE_X0,
    P_TERRAIN_H0,
    P_TERRAIN_S0,
    P_U0,
    P_U0_HIP_L,
    P_U0_HIP_R,
    P_W_FE,
    P_W_HD,
    P_W_LR,
    STATE_HIP_X,
    STATE_HIP_Y,
    STATE_SHANK_L,
    STATE_SHANK_R,
    STATE_THIGH_L,
    STATE_THIGH_R,
    STATE_VEL,
)
from .params import DT_MAX_SEMI_IMPLICIT, DT_MIN, INTEGRATORS, BipedParams, validate_dt, validate_integrator
from .snapshot import Array, Context, Flag, Instance, OneOf, Path, Real, Record, Seq, Setting, refuse
from .terrain import Flat, Terrain

PARALLEL_MIN_BIPEDS = 4 * LANES
"""Batches at least this large are spread over threads (``NUMBA_NUM_THREADS``) ..."""
PARALLEL_MIN_WORK = 1024
"""... when a call integrates at least this many biped-steps (a 2 ms pulse chunk of 64
pairs is 128 x 10 and goes to the threads: measured 1.47x the pair steps/s of one thread
on a quiet two-core machine since the calling thread takes ranges too; a shorter call
spends more on the hand-off than it saves)."""
MAX_BIPEDS = 1 << 24
"""Most bipeds in one batch (16.7 million: about 19 GB of kernel arrays)."""
INTERRUPT_WORK = 200_000
"""Biped RK4 steps per kernel call in ``step_chunked`` / ``record_chunked`` (about 0.3 s
for one biped on one core): Python sees Ctrl-C only between kernel calls."""

INTEGRATOR_CODES = {"rk4": kernel.INTEGRATOR_RK4, "semi_implicit": kernel.INTEGRATOR_SEMI_IMPLICIT}
"""The kernel's code of each of ``params.INTEGRATORS``."""

_NO_OUTPUT = np.zeros((1, 1, 1))
"""The kernel's output arguments for an op that writes none (same type as real ones)."""

_LINK_ROWS = np.array([STATE_THIGH_R, STATE_SHANK_R, STATE_THIGH_L, STATE_SHANK_L])
_HIP_ROWS = np.array([P_U0_HIP_R, P_U0_HIP_L])
_TERRAIN_ROWS = (P_TERRAIN_H0, P_TERRAIN_S0, *(P_RAMP_X + k for k in range(N_RAMP)),
                 *(P_RAMP_DS + k for k in range(N_RAMP)), P_TABLE_OFFSET, P_TABLE_N, P_TABLE_X0,
                 P_TABLE_INV_DX)
"""The parameter rows a terrain writes (``_terrain_row`` gives their values)."""
_PUSH_ROWS = tuple(range(P_PUSH, P_PUSH + 4 * N_PUSH))
"""The parameter rows of the push windows (``_push_row`` gives their values)."""


def _terrain_row(spec: Any, offset: int) -> list[float]:
    """The values of ``_TERRAIN_ROWS`` for terrain ``spec`` (a ``TerrainSpec``) with its
    table at ``offset`` of the batch's tables."""
    ramps = [float(spec.ramp_x[k]) if k < len(spec.ramp_x) else 0.0 for k in range(N_RAMP)]
    ramps += [float(spec.ramp_ds[k]) if k < len(spec.ramp_ds) else 0.0 for k in range(N_RAMP)]
    if spec.table is None:
        table = [0.0, 2.0, 0.0, 1.0]
    else:
        table = [float(offset), float(len(spec.table)), float(spec.table_x0), 1.0 / spec.table_dx]
    return [float(spec.h0), float(spec.s0), *ramps, *table]


def _push_row(pushes: Sequence[Push]) -> list[float]:
    """The values of ``_PUSH_ROWS`` for up to ``N_PUSH`` pushes: (force_x, force_y, t_on,
    t_off) per window, an unused window never on."""
    row: list[float] = []
    for w in range(N_PUSH):
        if w < len(pushes):
            push = pushes[w]
            row += [push.force_x, push.force_y, push.start, push.start + push.duration]
        else:
            row += [0.0, 0.0, math.inf, math.inf]
    return row

INITIAL_HIP_HEIGHT = 1.09
"""Hip height (m) above the terrain at x = 0 at the start (docs/model.md)."""
INITIAL_RIGHT_ANGLE = 0.45 * math.pi
INITIAL_LEFT_ANGLE = 0.57 * math.pi


@dataclass(frozen=True)
class Push:
    """External force on the hip/head mass: ``force_x`` (N, + forward) and ``force_y``
    (N, + up) from ``start`` (s) for ``duration`` (s)."""

    force_x: float
    duration: float
    start: float
    force_y: float = 0.0

    def __post_init__(self) -> None:
        for name in ("force_x", "force_y", "duration", "start"):  # stored as floats, bools refused
            object.__setattr__(self, name, real(f"Push.{name}", getattr(self, name)))
        if self.duration <= 0.0:
            raise ValueError(f"Push.duration = {self.duration!r} must be > 0 s")
        if self.start < 0.0:
            raise ValueError(f"Push.start = {self.start!r} must be >= 0 s")

    @classmethod
    def parse(cls, text: str) -> Push:
        """``FX:DUR@T0`` of the CLI, e.g. ``280:0.2@8.3``."""
        if not isinstance(text, str):
            raise InputTypeError(f"push must be a string FX:DUR@T0, got {show(text)}")
        try:
            force, rest = text.split(":")
            duration, start = rest.split("@")
            return cls(float(force), float(duration), float(start))
        except ValueError as err:
            if "Push." in str(err):
                raise
            raise ValueError(f"push {text!r} must look like FX:DUR@T0, e.g. 280:0.2@8.3") from None


def check_pushes(name: str, value: Any, max_count: int) -> list[Any]:
    """A list of ``Push`` from a list/tuple of ``Push`` or ``(force_x, duration, start[,
    force_y])`` tuples (N, s, s, N), at most ``max_count`` of them."""
    if isinstance(value, (str, bytes, Mapping)) or not isinstance(value, (list, tuple)):
        raise InputTypeError(f"{name} must be a list of Push or (force_x, duration, start[, force_y]) "
                             f"tuples, got {show(value)}")
    if len(value) > max_count:
        raise ValueError(f"{name}: at most {max_count} pushes per episode, got {len(value)}")
    out = []
    for i, item in enumerate(value):
        if isinstance(item, Push):
            out.append(item)
            continue
        if not isinstance(item, (list, tuple)) or not 3 <= len(item) <= 4:
            raise InputTypeError(f"{name}[{i}] must be a Push or a (force_x, duration, start[, force_y]) "
                                 f"tuple, got {show(item)}")
        try:
            out.append(Push(*item))
        except ValueError as err:
            raise type(err)(f"{name}[{i}]: {err}") from None
    return out


def _body_rows(p: BipedParams) -> dict[int, float]:
    b = p.body
    m1, m2, l1, l2 = b.thigh_mass, b.shank_mass, b.thigh_length, b.shank_length
    return {
        P_M: b.hip_mass, P_M1: m1, P_M2: m2, P_L1: l1, P_L2: l2, P_G: b.gravity,
        P_MT: b.total_mass,
        P_KA: l1 * (0.5 * m1 + m2), P_KB: 0.5 * m2 * l2,
        P_JA: m1 * l1 * l1 / 3.0 + m2 * l1 * l1, P_JB: m2 * l2 * l2 / 3.0,
        P_KC: 0.5 * m2 * l1 * l2,
        P_B1: p.joints.hip_damping, P_B2: p.joints.knee_damping,
        P_KK: p.joints.knee_stop_stiffness, P_BK: p.joints.knee_stop_damping,
        P_KG: p.ground.stiffness, P_BG: p.ground.damping,
        P_INV_TAU_HIP: 1.0 / p.neural.tau_hip, P_INV_TAUP_HIP: 1.0 / p.neural.tau_adapt_hip,
        P_INV_TAU_DISTAL: 1.0 / p.neural.tau_distal,
        P_INV_TAUP_DISTAL: 1.0 / p.neural.tau_adapt_distal,
        P_BETA: p.neural.beta, P_W_FE: p.neural.w_flexor_extensor,
        P_W_LR: p.neural.w_left_right, P_W_HD: p.neural.w_hip_to_distal,
        P_PHF: p.torque.hip_flexor, P_PHE: p.torque.hip_extensor,
        P_PKF: p.torque.knee_flexor, P_PKE: p.torque.knee_extensor,
        P_PAF: p.torque.ankle_flexor, P_PAE: p.torque.ankle_extensor,
        P_U0: p.u0, P_FALL_HEIGHT: p.fall_height,
        **{P_A + i: g for i, g in enumerate(p.feedback.as_tuple())},
    }


def _finite_array(name: str, value: np.ndarray | float, shape: tuple[int, ...]) -> np.ndarray:
    arr = np.asarray(value, dtype=np.float64)
    try:
        arr = np.broadcast_to(arr, shape)
    except ValueError:
        raise ValueError(f"{name} must broadcast to shape {shape}, got {arr.shape}") from None
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite")
    return arr


def _groups(items: Sequence[Any]) -> list[tuple[Any, np.ndarray]]:
    """``items`` grouped by identity: ``(item, positions)`` pairs, positions an int64 array.

    The batched writers do their per-object work (a terrain's spec and table, a push
    list's check, a body's rows) once per distinct object, not once per biped: the
    vector env hands the same terrain and push list to every env it resets."""
    if not len(items):
        return []
    if len(set(map(id, items))) == 1:  # the common case, in C: no Python work per item
        return [(items[0], np.arange(len(items)))]
    positions: dict[int, list[int]] = {}
    objects: dict[int, Any] = {}
    for j, item in enumerate(items):
        key = id(item)
        if key not in positions:
            positions[key], objects[key] = [], item
        positions[key].append(j)
    return [(objects[key], np.asarray(where, dtype=np.int64)) for key, where in positions.items()]


def _repeats(idx: np.ndarray) -> bool:
    """Whether the 1-D ``idx`` holds an index twice: one O(k) pass for increasing indices
    (what the envs pass), a sort otherwise (``np.unique`` hashes: 0.5 s at 262,144)."""
    if len(idx) < 2 or bool((idx[1:] > idx[:-1]).all()):
        return False
    ordered = np.sort(idx)
    return bool((ordered[1:] == ordered[:-1]).any())


def _map_math(function: Any, values: np.ndarray) -> np.ndarray:
    """``function`` (a scalar ``math`` function) of every entry of ``values (k,)``."""
    bits = np.ascontiguousarray(values, dtype=np.float64).view(np.int64)
    if len(bits) and bool((bits == bits[0]).all()):  # one value (the noiseless start), sign bit included
        return np.full(len(values), function(float(values[0])))
    return np.fromiter(map(function, values.tolist()), dtype=np.float64, count=len(values))


def _table_key(terrain: Terrain) -> Any:
    """What two terrains must share to share a terrain table: equality (the spec cache's
    key too), or identity for a terrain kind that is not hashable."""
    try:
        hash(terrain)
    except TypeError:
        return ("id", id(terrain))
    return terrain


class BipedBatch:
    """N independent bipeds integrated together by the kernel.

    Args:
        params: one ``BipedParams`` per biped (or one for all with ``n``).
        terrains: one ``Terrain`` per biped (or one for all); default flat.
        dt: integration step (s), ``params.DT_MIN`` <= dt <= the integrator's largest
            step (``params.DT_MAX`` for RK4, ``params.DT_MAX_SEMI_IMPLICIT``).
        n: number of bipeds when ``params``/``terrains`` are single objects.
        freeze_on_fall: stop integrating a biped once it fell (it stays where it is).
        integrator: ``"rk4"`` (classic RK4, the reference) or ``"semi_implicit"``
            (semi-implicit Euler, the stiff dampers implicit: larger steps).

    ``get_state(indices)`` / ``set_state(snapshot, indices)`` save and restore bipeds bit
    for bit (a small picklable dict; a biped's snapshot may be restored into another
    lane). ``step_chunked`` / ``record_chunked`` are ``step`` / ``record`` in kernel calls
    that Ctrl-C can interrupt.
    """

    def __init__(self, params: BipedParams | Sequence[BipedParams],
                 terrains: Terrain | Sequence[Terrain] | None = None, *, dt: float = 1e-4,
                 n: int | None = None, freeze_on_fall: bool = True, integrator: str = "rk4") -> None:
        self.integrator = validate_integrator(integrator)
        self._integrator_code = INTEGRATOR_CODES[self.integrator]
        self.dt = validate_dt(dt, self.integrator)
        if n is not None:
            n = integer("n", n, 1, MAX_BIPEDS)
        if n is None and isinstance(params, BipedParams) and terrains is not None \
                and not isinstance(terrains, Terrain):
            n = len(terrains)
        params_list = [params] * (n or 1) if isinstance(params, BipedParams) else list(params)
        if not params_list or not all(isinstance(p, BipedParams) for p in params_list):
            raise ValueError("params must be a BipedParams or a non-empty sequence of them")
        if n is not None and len(params_list) != n:
            raise ValueError(f"params: a sequence of {len(params_list)} BipedParams for n = {n} bipeds")
        self.n = len(params_list)
        if terrains is None:
            terrains = Flat()
        terrain_list = [terrains] * self.n if isinstance(terrains, Terrain) else list(terrains)
        if len(terrain_list) != self.n or not all(isinstance(t, Terrain) for t in terrain_list):
            raise ValueError(f"terrains must be a Terrain or a sequence of {self.n} Terrain")
        self.params_list = params_list
        self.terrains = terrain_list
        self.n_blocks = (self.n + LANES - 1) // LANES
        self._index_cache: dict[tuple, np.ndarray] = {}
        self.state = np.zeros((self.n_blocks, N_STATE, LANES))
        self.aux = np.zeros((self.n_blocks, N_AUX, LANES))
        self.params = np.zeros((self.n_blocks, N_PARAM, LANES))
        # Flat views of the kernel arrays and the kernel's workspaces (one per thread that
        # takes part in a call; ``dispatch`` adds more), made once: per call they cost
        # more than a short kernel call's arithmetic.
        self._flat = (self.state.reshape(-1), self.params.reshape(-1), self.aux.reshape(-1))
        self._workspaces = [np.zeros(kernel.WORKSPACE_SIZE)]
        self._probe_out: np.ndarray | None = None
        self._probe_view = _NO_OUTPUT
        self._pushes: list[list[Push]] = [[] for _ in range(self.n)]
        for p, lanes in _groups(params_list):  # one write per distinct BipedParams
            rows = _body_rows(p)
            self._write_params(lanes, list(rows), [list(rows.values())])
        self.params[:, P_FREEZE_ON_FALL, :] = 1.0 if freeze_on_fall else 0.0
        self._build_terrain_tables()
        self._state_index = self._index(self.state, np.arange(N_STATE))
        self.reset()

    # --- layout helpers ------------------------------------------------------------
    def _index(self, arr: np.ndarray, rows: np.ndarray | int) -> np.ndarray:
        """Flat indices of ``rows`` for every biped: (N,) for one row, (N, k) for k."""
        key = (arr.shape[1], rows if np.ndim(rows) == 0 else tuple(np.asarray(rows).tolist()))
        index = self._index_cache.get(key)
        if index is None:
            lanes = np.arange(self.n)
            base = (lanes // LANES) * (arr.shape[1] * LANES) + lanes % LANES
            index = base + int(rows) * LANES if np.ndim(rows) == 0 else \
                base[:, None] + np.asarray(rows)[None, :] * LANES
            self._index_cache[key] = index
        return index

    def _get(self, arr: np.ndarray, row: int) -> np.ndarray:
        return arr.reshape(-1)[self._index(arr, row)]

    def _put(self, arr: np.ndarray, row: int, values: np.ndarray) -> None:
        arr.reshape(-1)[self._index(arr, row)] = values

    def put_rows(self, arr: np.ndarray, rows: np.ndarray, values: np.ndarray) -> None:
        """Write ``values (N, len(rows))`` into several rows at once."""
        arr.reshape(-1)[self._index(arr, rows)] = values

    def _set_rows(self, i: int, rows: dict[int, float]) -> None:
        b, lane = divmod(i, LANES)
        for row, value in rows.items():
            self.params[b, row, lane] = value

    @staticmethod
    def _lane_index(arr: np.ndarray, lanes: np.ndarray, rows: Sequence[int] | np.ndarray) -> np.ndarray:
        """Flat indices ``(k, len(rows))`` of ``rows`` for bipeds ``lanes`` alone (built per
        call, O(k): the reset paths touch only the bipeds they reset)."""
        base = (lanes // LANES) * (arr.shape[1] * LANES) + lanes % LANES
        return base[:, None] + np.asarray(rows, dtype=np.int64)[None, :] * LANES

    def _write_params(self, lanes: np.ndarray, rows: Sequence[int], values: Any, *, pad: bool = True) -> None:
        """Write ``values`` (broadcast to ``(len(lanes), len(rows))``) into parameter
        ``rows`` of bipeds ``lanes`` in one scatter, then (``pad``) re-pad the last block."""
        self.params.reshape(-1)[self._lane_index(self.params, lanes, rows)] = values
        if pad:
            self._pad_lanes()

    def _pad_lanes(self) -> None:
        """Padding lanes copy the last block's lane 0 so they stay numerically harmless."""
        last = self.n_blocks - 1
        used = self.n - last * LANES
        if used < LANES:
            self.params[last, :, used:] = self.params[last, :, :1]

    def _build_terrain_tables(self) -> None:
        # Offset 0 holds a zero table for terrains without one. A tabled terrain's table
        # lives in a slot of ``tables`` that every biped on an equal terrain shares; a
        # slot no biped uses any more is reused before ``tables`` grows.
        self.tables = np.zeros(2)
        self._slots: list[int] = [0] * self.n  # each biped's table offset (0: none)
        self._slot_users: dict[int, int] = {}  # offset -> bipeds on it
        self._slot_capacity: dict[int, int] = {}  # offset -> table entries it holds
        self._slot_keys: dict[int, Any] = {}  # offset -> ``_table_key`` of its table
        self._table_slots: dict[Any, int] = {}  # ``_table_key`` -> offset of its slot
        self._free_slots: dict[int, list[int]] = {}  # capacity -> offsets no biped uses
        self.set_terrains(np.arange(self.n), self.terrains)

    def _release_slots(self, lanes: np.ndarray) -> None:
        """Take bipeds ``lanes`` off their table slots; a slot left without a biped is freed."""
        if not self._slot_users:  # no biped has a table
            return
        for lane in lanes.tolist():
            offset = self._slots[lane]
            if offset == 0:
                continue
            self._slots[lane] = 0
            users = self._slot_users[offset] - 1
            if users:
                self._slot_users[offset] = users
                continue
            del self._slot_users[offset]
            key = self._slot_keys.pop(offset)
            if self._table_slots.get(key) == offset:
                del self._table_slots[key]
            self._free_slots.setdefault(self._slot_capacity[offset], []).append(offset)

    def _table_slot(self, terrain: Terrain, values: np.ndarray, lanes: np.ndarray,
                    grown: list[np.ndarray]) -> int:
        """Put bipeds ``lanes`` on a slot holding ``terrain``'s table ``values`` and return
        its offset: the slot of an equal terrain if one is in use, else a free slot large
        enough (rewritten in place), else a new one (appended to ``grown``, which the
        caller concatenates to ``tables`` once)."""
        key = _table_key(terrain)
        offset = self._table_slots.get(key)
        if offset is not None:
            self._slot_users[offset] += len(lanes)  # before the release: it may hold these bipeds
            self._release_slots(lanes)
        else:
            self._release_slots(lanes)  # a biped's own slot can take its next table in place
            fits = [c for c, free in self._free_slots.items() if c >= len(values) and free]
            if fits:
                offset = self._free_slots[len(values) if len(values) in fits else min(fits)].pop()
                self.tables[offset:offset + len(values)] = values
            else:
                offset = len(self.tables) + sum(len(g) for g in grown)
                grown.append(values)
                self._slot_capacity[offset] = len(values)
            self._slot_users[offset] = len(lanes)
            self._slot_keys[offset] = key
            self._table_slots[key] = offset
        for lane in lanes.tolist():
            self._slots[lane] = offset
        return offset

    def _biped(self, i: Any) -> int:
        """``i`` as a biped index in ``[0, n)``: a negative or padding index would write
        the kernel rows of a padding lane, a float or string is no index."""
        return integer("i", i, 0, self.n - 1)

    def set_params(self, i: int, params: BipedParams) -> None:
        """Give biped ``i`` new parameters (its state is kept: call before ``reset``)."""
        i = self._biped(i)
        if not isinstance(params, BipedParams):
            raise ValueError(f"params must be a BipedParams, got {type(params).__name__}")
        self.params_list[i] = params
        self._set_rows(i, _body_rows(params))
        self._pad_lanes()

    def set_terrain(self, i: int, terrain: Terrain) -> None:
        """Give biped ``i`` a new terrain (takes effect at once; call before ``reset``)."""
        self.set_terrains([self._biped(i)], [terrain])

    def set_terrains(self, indices: Sequence[int] | np.ndarray, terrains: Terrain | Sequence[Terrain]
                     ) -> None:
        """Give bipeds ``indices`` new terrains: ``terrains`` one per index, or one
        ``Terrain`` for all (takes effect at once; call before ``reset``). Each distinct
        terrain object's spec and table are handled once and bipeds on equal tabled
        terrains share one table, so k bipeds cost O(k) and one table at most per terrain.
        Every terrain is checked first: a refused one changes nothing."""
        lanes = self._lanes(indices)
        items = [terrains] * len(lanes) if isinstance(terrains, Terrain) else list(terrains)
        if len(items) != len(lanes):
            raise ValueError(f"terrains: {len(items)} terrains for {len(lanes)} indices")
        groups = _groups(items)
        specs = []
        for terrain, where in groups:
            if not isinstance(terrain, Terrain):
                raise ValueError(f"terrain must be a Terrain, got {type(terrain).__name__}")
            spec = terrain.spec()
            if len(spec.ramp_x) > N_RAMP:
                raise ValueError(f"terrain {int(lanes[where[0]])} has {len(spec.ramp_x)} slope changes; "
                                 f"at most {N_RAMP}")
            specs.append(spec)
        values = np.empty((len(lanes), len(_TERRAIN_ROWS)))
        grown: list[np.ndarray] = []
        for (terrain, where), spec in zip(groups, specs, strict=True):
            group = lanes[where]
            if spec.table is None:
                self._release_slots(group)
                offset = 0
            else:
                offset = self._table_slot(terrain, spec.table_array(), group, grown)
            values[where] = _terrain_row(spec, offset)
            for lane in group.tolist():
                self.terrains[lane] = terrain
        if grown:
            self.tables = np.concatenate([self.tables, *grown])
        self._write_params(lanes, _TERRAIN_ROWS, values)

    # --- state ----------------------------------------------------------------------
    def reset(self, indices: Sequence[int] | np.ndarray | None = None,
              state: np.ndarray | None = None) -> None:
        """Put bipeds ``indices`` (default all) at the initial condition of spec
        section 5 (or at ``state``, shape ``(len(indices), 36)``), time 0, counters 0.
        One scatter per kernel array for all k bipeds: O(k), whatever N is."""
        idx = self._reset_lanes(indices)
        if state is None:
            state = self._initial_states(idx)
        else:
            state = _finite_array("state", state, (len(idx), N_STATE))
        if _repeats(idx):  # a repeated biped ends at its last row, as in order
            last = len(idx) - 1 - np.unique(idx[::-1], return_index=True)[1]
            idx, state = idx[last], state[last]
        aux = np.zeros((len(idx), N_AUX))
        aux[:, AUX_ACTIVE] = 1.0
        thigh, shank = np.empty(len(idx)), np.empty(len(idx))
        for params, where in _groups([self.params_list[i] for i in idx.tolist()]):
            thigh[where], shank[where] = params.body.thigh_length, params.body.shank_length
        ankles = []
        for rx, ry, th, sh in ((AUX_REST_X_R, AUX_REST_Y_R, STATE_THIGH_R, STATE_SHANK_R),
                               (AUX_REST_X_L, AUX_REST_Y_L, STATE_THIGH_L, STATE_SHANK_L)):
            # math's cos and sin, not numpy's: the ones the single biped always used (a
            # SIMD loop may round differently in the last bit).
            cos_th, cos_sh = _map_math(math.cos, state[:, th]), _map_math(math.cos, state[:, sh])
            sin_th, sin_sh = _map_math(math.sin, state[:, th]), _map_math(math.sin, state[:, sh])
            aux[:, rx] = state[:, STATE_HIP_X] + thigh * cos_th + shank * cos_sh
            aux[:, ry] = state[:, STATE_HIP_Y] - thigh * sin_th - shank * sin_sh
            ankles.append(aux[:, rx])
        ground = self._terrain_heights(idx, np.stack(ankles, axis=1))
        aux[:, AUX_CONTACT_R] = aux[:, AUX_REST_Y_R] < ground[:, 0]
        aux[:, AUX_CONTACT_L] = aux[:, AUX_REST_Y_L] < ground[:, 1]
        self.state.reshape(-1)[self._lane_index(self.state, idx, np.arange(N_STATE))] = state
        self.aux.reshape(-1)[self._lane_index(self.aux, idx, np.arange(N_AUX))] = aux
        self._write_pushes(idx, [()] * len(idx))

    def _reset_lanes(self, indices: Sequence[int] | np.ndarray | None) -> np.ndarray:
        idx = np.arange(self.n) if indices is None else np.asarray(indices, dtype=np.int64).reshape(-1)
        if idx.size and (idx.min() < 0 or idx.max() >= self.n):
            raise ValueError(f"indices must be in [0, {self.n})")
        return idx

    def initial_states(self, indices: Sequence[int] | np.ndarray | None = None) -> np.ndarray:
        """``(k, 36)`` the initial condition of docs/model.md of bipeds ``indices``
        (default all): at rest, the hip ``INITIAL_HIP_HEIGHT`` above each one's terrain at
        x = 0 (what ``reset`` without ``state`` starts from)."""
        return self._initial_states(self._reset_lanes(indices))

    def _initial_states(self, idx: np.ndarray) -> np.ndarray:
        s = np.zeros((len(idx), N_STATE))
        s[:, STATE_HIP_Y] = INITIAL_HIP_HEIGHT + self._terrain_heights(idx, np.zeros((len(idx), 1)))[:, 0]
        s[:, STATE_THIGH_R] = s[:, STATE_SHANK_R] = INITIAL_RIGHT_ANGLE
        s[:, STATE_THIGH_L] = s[:, STATE_SHANK_L] = INITIAL_LEFT_ANGLE
        return s

    def _compact(self, arr: np.ndarray, lanes: np.ndarray) -> np.ndarray:
        """Bipeds ``lanes`` of kernel array ``arr`` as a block array of their own (lane j
        holds biped ``lanes[j]``; the padding lanes copy lane 0 of their block)."""
        k = len(lanes)
        out = np.empty(((k + LANES - 1) // LANES, arr.shape[1], LANES))
        rows = np.arange(arr.shape[1])
        out.reshape(-1)[self._lane_index(out, np.arange(k), rows)] = \
            arr.reshape(-1)[self._lane_index(arr, lanes, rows)]
        out[-1, :, k - (len(out) - 1) * LANES:] = out[-1, :, :1]
        return out

    def probe_lanes(self, indices: Sequence[int] | np.ndarray) -> np.ndarray:
        """``probe()[:, indices]`` bit for bit, ``(N_OBS, k)``, at O(k) whatever N is: the
        kernel probes a compact copy of these bipeds' lanes (a lane's arithmetic does not
        depend on where it sits). For the rows a partial reset changed."""
        lanes = self._lanes(indices)
        out = np.zeros((1, N_OBS, len(lanes)))
        if len(lanes):
            state, params, aux = (self._compact(a, lanes) for a in (self.state, self.params, self.aux))
            args = (state.reshape(-1), params.reshape(-1), aux.reshape(-1), self.tables, len(lanes), 0, 0,
                    float(self.dt), self._integrator_code, _NO_OUTPUT, out, _NO_OUTPUT, self._workspaces)
            run_blocks(kernel.OP_PROBE, len(state), args, threaded=False)
        return out[0]

    def terrain_at_lanes(self, indices: Sequence[int] | np.ndarray, x: np.ndarray
                         ) -> tuple[np.ndarray, np.ndarray]:
        """``terrain_at`` for bipeds ``indices`` alone: height and slope at ``x (k, m)``
        (m; row j under biped ``indices[j]``), O(k) whatever N is."""
        lanes = self._lanes(indices)
        x = np.ascontiguousarray(x, dtype=np.float64)
        if x.ndim != 2 or x.shape[0] != len(lanes):
            raise ValueError(f"x must have shape ({len(lanes)}, m), got {x.shape}")
        if not np.isfinite(x).all():  # a NaN would index the terrain table anywhere
            raise ValueError("x must be finite")
        height, slope = np.empty_like(x), np.empty_like(x)
        if len(lanes):
            kernel.terrain_blocks(self._compact(self.params, lanes).reshape(-1), self.tables, len(lanes), x,
                                  height, slope, self._workspaces[0])
        return height, slope

    def _terrain_heights(self, lanes: np.ndarray, x: np.ndarray) -> np.ndarray:
        """``(k, m)`` terrain heights (m) of bipeds ``lanes`` at their ``x (k, m)`` (m): one
        ``Terrain.height`` call per distinct terrain (elementwise, so bit-identical to one
        call per point)."""
        out = np.empty_like(x)
        for terrain, where in _groups([self.terrains[i] for i in lanes.tolist()]):
            out[where] = terrain.height(x[where])
        return out

    def _run(self, op: int, n_steps: int, n_records: int = 0, out_state: np.ndarray = _NO_OUTPUT,
             out_obs: np.ndarray = _NO_OUTPUT, out_aux: np.ndarray = _NO_OUTPUT) -> None:
        """One call of the kernel's entry point over every block, split between threads
        for large batches. Every argument is converted to the one type the kernel is
        compiled for (int64, float64, C-contiguous float64 arrays), so no caller can
        trigger a second compilation."""
        state, params, aux = self._flat
        n_steps, n_records, dt = int(n_steps), int(n_records), float(self.dt)
        if self.n < PARALLEL_MIN_BIPEDS:  # never threaded: straight to the kernel (an env step)
            kernel.run_blocks(op, 0, self.n_blocks, state, params, aux, self.tables, self.n, n_steps,
                              n_records, dt, self._integrator_code, out_state, out_obs, out_aux,
                              self._workspaces[0])
            return
        args = (state, params, aux, self.tables, self.n, n_steps, n_records, dt, self._integrator_code,
                out_state, out_obs, out_aux, self._workspaces)
        threaded = self.n * max(n_steps, 1) >= PARALLEL_MIN_WORK
        run_blocks(op, self.n_blocks, args, threaded=threaded)

    def step(self, n_steps: int, *, probe: np.ndarray | None = None) -> None:
        """Advance every biped by ``n_steps`` (an int; none if <= 0) steps of ``dt``.

        ``probe``: a C-contiguous float64 ``(N_OBS, N)`` buffer that receives the
        observables after the steps (what ``probe()`` returns then), from the same kernel
        call: an env step is one call instead of two."""
        n_steps = integer("n_steps", n_steps)  # checked: 1.5 would run int(1.5) steps, '3' a TypeError
        if n_steps <= 0:
            if probe is not None:
                self.probe(probe)
            return
        if probe is None:
            self._run(kernel.OP_STEP, n_steps)
        else:
            self._run(kernel.OP_STEP_PROBE, n_steps, out_obs=self._probe_buffer(probe))

    def record(self, steps_per_record: int, n_records: int, *, stop_when_done: bool = True
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Step and sample ``n_records`` times in one kernel call.

        Returns ``state (R, N, 36)``, ``obs (R, N_OBS, N)``, ``aux (R, N_AUX, N)`` with
        sample 0 the state on entry. With ``stop_when_done`` the samples end at the
        first one where no biped is active any more (fallen or diverged).
        """
        shape = n_records + 1
        out_state = np.zeros((shape, self.n, N_STATE))
        out_obs = np.zeros((shape, N_OBS, self.n))
        out_aux = np.zeros((shape, N_AUX, self.n))
        self._run(kernel.OP_RECORD, steps_per_record, n_records, out_state, out_obs, out_aux)
        done = shape
        if stop_when_done:
            stopped = np.nonzero(~out_aux[:, AUX_ACTIVE, :].any(axis=1))[0]
            done = int(stopped[0]) + 1 if stopped.size else shape
        return out_state[:done], out_obs[:done], out_aux[:done]

    def _probe_buffer(self, out: np.ndarray) -> np.ndarray:
        """``out`` checked and viewed as the kernel's ``(1, N_OBS, N)``; the view of the
        last buffer is kept, since the envs pass the same one every step."""
        if out is self._probe_out:
            return self._probe_view
        if not isinstance(out, np.ndarray) or out.shape != (N_OBS, self.n) or out.dtype != np.float64 \
                or not out.flags.c_contiguous:
            raise ValueError(f"out must be a C-contiguous float64 array of shape {(N_OBS, self.n)}")
        self._probe_out, self._probe_view = out, out.reshape(1, N_OBS, self.n)
        return self._probe_view

    def probe(self, out: np.ndarray | None = None) -> np.ndarray:
        """Observables ``(N_OBS, N)`` at the current state (see ``layout.OBS_*``), into
        ``out`` (a C-contiguous float64 ``(N_OBS, N)`` array, every entry overwritten) if
        given: the envs reuse one buffer per step."""
        if out is None:
            out = np.zeros((N_OBS, self.n))
        self._run(kernel.OP_PROBE, 0, out_obs=self._probe_buffer(out))
        return out

    def terrain_at(self, x: np.ndarray, out: tuple[np.ndarray, np.ndarray] | None = None
                   ) -> tuple[np.ndarray, np.ndarray]:
        """Terrain height (m) and slope under each biped at ``x`` ``(N, k)`` (m),
        evaluated by the kernel's own terrain code; into ``out = (height, slope)``
        (C-contiguous float64 arrays shaped like ``x``) if given."""
        x = np.ascontiguousarray(x, dtype=np.float64)
        if x.ndim != 2 or x.shape[0] != self.n:
            raise ValueError(f"x must have shape ({self.n}, k), got {x.shape}")
        if not np.isfinite(x).all():  # a NaN would index the terrain table anywhere
            raise ValueError("x must be finite")
        if out is None:
            height, slope = np.empty_like(x), np.empty_like(x)
        else:
            height, slope = out
            for a in out:
                if a.shape != x.shape or a.dtype != np.float64 or not a.flags.c_contiguous:
                    raise ValueError(f"out must be two C-contiguous float64 arrays of shape {x.shape}")
        kernel.terrain_blocks(self._flat[1], self.tables, self.n, x, height, slope, self._workspaces[0])
        return height, slope

    # --- drives and inputs -------------------------------------------------------------
    def set_pushes(self, i: int, pushes: Sequence[Push]) -> None:
        """Replace biped ``i``'s external-force windows (at most ``N_PUSH``: ``Push`` or
        ``(force_x, duration, start[, force_y])`` tuples)."""
        self.set_pushes_many([self._biped(i)], [pushes])

    def set_pushes_many(self, indices: Sequence[int] | np.ndarray, pushes: Sequence[Sequence[Push]]) -> None:
        """Replace the external-force windows of bipeds ``indices``: ``pushes`` holds one
        push list per index (each as ``set_pushes`` takes it). Each distinct list object
        is checked once, all before any is written; one scatter writes them all."""
        lanes = self._lanes(indices)
        items = list(pushes)
        if len(items) != len(lanes):
            raise ValueError(f"pushes: {len(items)} push lists for {len(lanes)} indices")
        self._write_pushes(lanes, items)

    def _write_pushes(self, lanes: np.ndarray, items: Sequence[Sequence[Push]]) -> None:
        checked = [(check_pushes("pushes", value, N_PUSH), where) for value, where in _groups(items)]
        values = np.empty((len(lanes), len(_PUSH_ROWS)))
        for windows, where in checked:
            values[where] = _push_row(windows)
            for lane in lanes[where].tolist():
                self._pushes[lane] = windows
        # Not re-padded: the padding lanes keep the windows they had (they never act).
        self._write_params(lanes, _PUSH_ROWS, values, pad=False)

    def set_drive(self, *, u0: np.ndarray | float | None = None,
                  u0_hip_right: np.ndarray | float | None = None,
                  u0_hip_left: np.ndarray | float | None = None,
                  extra: np.ndarray | None = None,
                  feedback: np.ndarray | None = None) -> None:
        """Set the higher center's inputs for every biped (values broadcast to N):
        tonic drive ``u0`` (all 12 neurons), hip-only drives (neurons 1-2 right, 3-4
        left), ``extra`` input per neuron ``(N, 12)``, feedback gains ``(N, 8)``."""
        rows: list[int] = []
        columns: list[np.ndarray] = []
        for name, value, first in (("u0", u0, P_U0), ("u0_hip_right", u0_hip_right, P_U0_HIP_R),
                                   ("u0_hip_left", u0_hip_left, P_U0_HIP_L)):
            if value is not None:
                rows.append(first)
                columns.append(_finite_array(name, value, (self.n,))[:, None])
        for name, value, first, width in (("extra", extra, P_EXTRA, N_NEURONS),
                                          ("feedback", feedback, P_A, 8)):
            if value is not None:
                rows.extend(range(first, first + width))
                columns.append(_finite_array(name, value, (self.n, width)))
        if rows:  # validated everything first: a rejected input changes nothing
            self.put_rows(self.params, np.asarray(rows), np.concatenate(columns, axis=1))

    def param_row(self, row: int) -> np.ndarray:
        """(N,) copy of a parameter row (``layout.P_*``)."""
        return self._get(self.params, row)

    # --- reading ----------------------------------------------------------------------
    def state_matrix(self) -> np.ndarray:
        """(N, 36) copy of the state (rows of ``layout``)."""
        return self.state.reshape(-1)[self._state_index]

    def set_aux_row(self, row: int, values: np.ndarray) -> None:
        """Overwrite one auxiliary row (``layout.AUX_*``) for all bipeds."""
        self._put(self.aux, row, _finite_array("aux row", values, (self.n,)))

    def aux_rows(self, rows: Sequence[int]) -> np.ndarray:
        """(N, k) copy of several auxiliary rows."""
        return self.aux.reshape(-1)[self._index(self.aux, np.asarray(rows))]

    def aux_row(self, row: int) -> np.ndarray:
        return self._get(self.aux, row)

    def state_row(self, row: int) -> np.ndarray:
        return self._get(self.state, row)

    # --- named views (copies; the setters validate and write the kernel arrays) ------------
    def flat_index(self, array: str, fields: Sequence[str] | None = None) -> np.ndarray:
        """Flat offsets ``(N, k)`` of named fields of every biped into ``getattr(self,
        array).reshape(-1)``: ``array`` is ``"state"`` (``fields.STATE_FIELDS``, default all 36
        in row order), ``"aux"`` (``AUX_FIELDS``) or ``"params"`` (``DRIVE_FIELDS``). For numba
        helpers that gather and scatter many bipeds at once (``envs.fastpath``)."""
        tables = {"state": (self.state, STATE_FIELDS), "aux": (self.aux, AUX_FIELDS),
                  "params": (self.params, DRIVE_FIELDS)}
        if array not in tables:
            raise ValueError(f"array must be one of {sorted(tables)}, got {array!r}")
        arr, table = tables[array]
        names = tuple(table) if fields is None else tuple(fields)
        unknown = [name for name in names if name not in table]
        if unknown:
            raise ValueError(f"unknown {array} field(s) {unknown}; known: {list(table)}")
        return np.ascontiguousarray(self._index(arr, np.array([table[name] for name in names])))

    def _aux_pair(self, right: int, left: int) -> np.ndarray:
        return self.aux.reshape(-1)[self._index(self.aux, np.array([right, left]))]

    @property
    def hip_x(self) -> np.ndarray:
        """``(N,)`` hip x (m)."""
        return self._get(self.state, STATE_HIP_X)

    @property
    def hip_y(self) -> np.ndarray:
        """``(N,)`` hip height y (m, absolute, not above the terrain)."""
        return self._get(self.state, STATE_HIP_Y)

    @property
    def hip_velocity(self) -> np.ndarray:
        """``(N, 2)`` hip velocity x, y (m/s)."""
        return self.state.reshape(-1)[self._index(self.state, np.array([STATE_VEL + STATE_HIP_X,
                                                                        STATE_VEL + STATE_HIP_Y]))]

    @property
    def hip_vx(self) -> np.ndarray:
        """``(N,)`` hip x velocity (m/s)."""
        return self._get(self.state, STATE_VEL + STATE_HIP_X)

    @property
    def link_angles(self) -> np.ndarray:
        """``(N, 4)`` link angles (rad; ``fields.LINKS`` order: thigh R, shank R, thigh L,
        shank L; pi/2 = hanging down)."""
        return self.state.reshape(-1)[self._index(self.state, _LINK_ROWS)]

    @property
    def link_rates(self) -> np.ndarray:
        """``(N, 4)`` link angular velocities (rad/s), ``link_angles`` order."""
        return self.state.reshape(-1)[self._index(self.state, _LINK_ROWS + STATE_VEL)]

    @property
    def fell(self) -> np.ndarray:
        """``(N,)`` bool: the hip dropped below ``fall_height`` above the terrain."""
        return self._get(self.aux, AUX_FELL) > 0.5

    @property
    def diverged(self) -> np.ndarray:
        """``(N,)`` bool: the integration blew up (state beyond the kernel's bounds)."""
        return self._get(self.aux, AUX_DIVERGED) > 0.5

    @property
    def active(self) -> np.ndarray:
        """``(N,)`` bool: the biped integrates (not frozen after a fall, not diverged).
        Setting it freezes (False) or releases (True) bipeds for the next steps."""
        return self._get(self.aux, AUX_ACTIVE) > 0.5

    @active.setter
    def active(self, value: np.ndarray) -> None:
        flags = np.broadcast_to(np.asarray(value, dtype=bool), (self.n,))
        self._put(self.aux, AUX_ACTIVE, flags.astype(np.float64))

    @property
    def touchdown_counts(self) -> np.ndarray:
        """``(N, 2)`` touchdowns so far, right and left (float64 counts)."""
        return self._aux_pair(AUX_TD_COUNT_R, AUX_TD_COUNT_L)

    @property
    def touchdown_times(self) -> np.ndarray:
        """``(N, 2)`` time (s, the biped's own clock ``clock``) of the last touchdown, right
        and left (0 before the first)."""
        return self._aux_pair(AUX_TD_TIME_R, AUX_TD_TIME_L)

    @property
    def touchdown_x(self) -> np.ndarray:
        """``(N, 2)`` ankle x (m) at the last touchdown, right and left."""
        return self._aux_pair(AUX_TD_X_R, AUX_TD_X_L)

    @property
    def work(self) -> np.ndarray:
        """``(N,)`` work, the sum of ``|torque x joint speed| dt`` since reset (J)."""
        return self._get(self.aux, AUX_WORK)

    @property
    def clock(self) -> np.ndarray:
        """``(N,)`` each biped's own time since its reset (s): steps integrated x dt
        (a frozen biped's clock stands still)."""
        return self._get(self.aux, AUX_STEPS) * self.dt

    @property
    def u0(self) -> np.ndarray:
        """``(N,)`` tonic drive u0 of all 12 neurons; set with a scalar or ``(N,)``."""
        return self._get(self.params, P_U0)

    @u0.setter
    def u0(self, value: np.ndarray | float) -> None:
        self.set_drive(u0=value)

    @property
    def u0_hip(self) -> np.ndarray:
        """``(N, 2)`` hip-only drives right (neurons 1-2), left (3-4), added to u0; set
        with a scalar, ``(N,)`` (both sides alike) or ``(N, 2)``."""
        return self.params.reshape(-1)[self._index(self.params, _HIP_ROWS)]

    @u0_hip.setter
    def u0_hip(self, value: np.ndarray | float) -> None:
        arr = np.asarray(value, dtype=np.float64)
        if arr.ndim == 1:
            arr = arr[:, None]
        both = _finite_array("u0_hip", arr, (self.n, 2))
        self.set_drive(u0_hip_right=both[:, 0], u0_hip_left=both[:, 1])

    @property
    def feedback_gains(self) -> np.ndarray:
        """``(N, 8)`` sensory feedback gains a1..a8 now in force."""
        return self.params.reshape(-1)[self._index(self.params, np.arange(P_A, P_A + N_FEEDBACK_GAINS))]

    @feedback_gains.setter
    def feedback_gains(self, value: np.ndarray) -> None:
        self.set_drive(feedback=value)

    @property
    def extra_input(self) -> np.ndarray:
        """``(N, 12)`` extra input added to each neuron (pulses, the pair's coupling)."""
        return self.params.reshape(-1)[self._index(self.params, np.arange(P_EXTRA, P_EXTRA + N_NEURONS))]

    @extra_input.setter
    def extra_input(self, value: np.ndarray) -> None:
        self.set_drive(extra=value)

    def pushes(self, i: int) -> tuple[Push, ...]:
        """Biped ``i``'s external-force windows (``set_pushes``)."""
        return tuple(self._pushes[i])

    def contacts(self) -> np.ndarray:
        """``(N, 2)`` bool: ankle right, left below the terrain now (a ``probe``)."""
        return self.probe()[[OBS_CONTACT_R, OBS_CONTACT_L]].T > 0.5

    def dynamics(self, indices: Sequence[int] | np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Copies of what the kernel integrates for bipeds ``indices`` (default all): state
        ``(k, 36)`` and bookkeeping ``(k, 20)`` (clock, contacts, touchdowns, work, flags).
        ``set_dynamics`` puts them back (into the same or other bipeds of equal params);
        unlike ``get_state`` it leaves drives, pushes and terrain as they are."""
        idx = self._lanes(indices)
        return (self.state.reshape(-1)[self._columns(self.state, N_STATE)[idx]],
                self.aux.reshape(-1)[self._columns(self.aux, N_AUX)[idx]])

    def set_dynamics(self, dynamics: tuple[np.ndarray, np.ndarray],
                     indices: Sequence[int] | np.ndarray | None = None) -> None:
        """Write ``dynamics()`` output back into bipeds ``indices`` (default all)."""
        idx = self._lanes(indices)
        state, aux = dynamics
        if np.shape(state) != (len(idx), N_STATE) or np.shape(aux) != (len(idx), N_AUX):
            raise ValueError(f"dynamics must be arrays of shape {(len(idx), N_STATE)} and "
                             f"{(len(idx), N_AUX)}")
        self.state.reshape(-1)[self._columns(self.state, N_STATE)[idx]] = state
        self.aux.reshape(-1)[self._columns(self.aux, N_AUX)[idx]] = aux

    # --- long runs in interruptible chunks ------------------------------------------------
    def step_chunked(self, n_steps: int, *, probe: np.ndarray | None = None) -> None:
        """``step(n_steps, probe=probe)`` in kernel calls of at most ``INTERRUPT_WORK``
        biped-steps, so that Ctrl-C (seen between calls only) stops it within about 0.3 s;
        bit-identical to one call (every lane's clock and counters live in the arrays)."""
        per_call = max(1, INTERRUPT_WORK // self.n)
        done = 0
        while True:
            count = min(per_call, n_steps - done)
            last = done + count >= n_steps
            self.step(count, probe=probe if last else None)
            done += count
            if last:
                return

    def record_chunked(self, steps_per_record: int, n_records: int, *, stop_when_done: bool = True
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``record`` in interruptible kernel calls (see ``step_chunked``); the same
        samples, shapes and early stop as one ``record`` call."""
        per_call = max(1, INTERRUPT_WORK // (self.n * max(1, int(steps_per_record))))
        if n_records <= per_call:
            return self.record(steps_per_record, n_records, stop_when_done=stop_when_done)
        out_state = np.zeros((n_records + 1, self.n, N_STATE))
        out_obs = np.zeros((n_records + 1, N_OBS, self.n))
        out_aux = np.zeros((n_records + 1, N_AUX, self.n))
        done = 0
        while done < n_records:
            count = min(per_call, n_records - done)
            S, P, A = self.record(steps_per_record, count, stop_when_done=False)
            first = 0 if done == 0 else 1  # sample 0 of a later call repeats the last one
            out_state[done + first:done + count + 1] = S[first:]
            out_obs[done + first:done + count + 1] = P[first:]
            out_aux[done + first:done + count + 1] = A[first:]
            if stop_when_done:
                stopped = np.nonzero(~A[:, AUX_ACTIVE, :].any(axis=1))[0]
                if stopped.size:
                    end = done + int(stopped[0]) + 1
                    return out_state[:end], out_obs[:end], out_aux[:end]
            done += count
        return out_state, out_obs, out_aux

    # --- state save and restore -----------------------------------------------------------
    def _lanes(self, indices: Sequence[int] | np.ndarray | None, what: str = "indices") -> np.ndarray:
        """``indices`` as a unique int64 array in ``[0, n)`` (default: all bipeds)."""
        if indices is None:
            return np.arange(self.n)
        if isinstance(indices, (bool, np.bool_)) or not isinstance(indices, (list, tuple, np.ndarray)):
            raise InputTypeError(f"{what} must be a list or array of biped indices, got {show(indices)}")
        idx = np.asarray(indices)
        if idx.ndim != 1 or (idx.size and idx.dtype.kind not in "iu"):
            raise InputTypeError(f"{what} must be a 1-D list of integers, got {show(indices)}")
        idx = idx.astype(np.int64)
        if idx.size and (idx.min() < 0 or idx.max() >= self.n):
            raise ValueError(f"{what} must be in [0, {self.n}), got {show(indices)}")
        if _repeats(idx):
            raise ValueError(f"{what} must not repeat a biped, got {show(indices)}")
        return idx

    def _columns(self, arr: np.ndarray, rows: int) -> np.ndarray:
        return self._index(arr, np.arange(rows))

    @property
    def freeze_on_fall(self) -> bool:
        """Whether a biped that fell stops integrating (the constructor's setting)."""
        return bool(self.params[0, P_FREEZE_ON_FALL, 0] > 0.0)

    def get_state(self, indices: Sequence[int] | np.ndarray | None = None) -> dict[str, Any]:
        """A snapshot of bipeds ``indices`` (default all): a small picklable dict in the
        format ``BATCH_SNAPSHOT`` declares.

        Holds copies of the kernel arrays (``state (k, 36)``, kernel bookkeeping ``aux
        (k, 20)``: clock, contacts, touchdown counters, work, fall flags; ``drives (k,
        23)``: u0, hip drives, gains, extra inputs), the ``Terrain`` and ``Push`` objects
        (frozen dataclasses), the ``BipedParams`` (which give every other parameter row) and
        the settings ``dt``, ``integrator``, ``freeze_on_fall``. ``set_state`` restores it;
        the bipeds then continue bit for bit as from the moment of the snapshot."""
        idx = self._lanes(indices)
        flat = self.state.reshape(-1), self.aux.reshape(-1), self.params.reshape(-1)
        return BATCH_SNAPSHOT.write(
            self, indices=idx.copy(), state=flat[0][self._columns(self.state, N_STATE)[idx]],
            aux=flat[1][self._columns(self.aux, N_AUX)[idx]],
            drives=flat[2][self._index(self.params, _DRIVE_ROWS)[idx]],
            terrains=tuple(self.terrains[i] for i in idx), pushes=tuple(tuple(self._pushes[i]) for i in idx),
            biped_params=tuple(self.params_list[i] for i in idx))

    def set_state(self, snapshot: Mapping[str, Any], indices: Sequence[int] | np.ndarray | None = None, *,
                  checked: bool = False) -> None:
        """Restore a ``get_state`` snapshot into bipeds ``indices`` (default: the ones it
        was taken from). Refused (``SnapshotError``, a ``ValueError`` naming the field)
        if it comes from another kind of object, another kernel layout, ``dt`` or
        integrator, or bipeds with other ``BipedParams``, or any field is malformed;
        nothing changes then. ``checked``: the caller's ``check_state`` passed this very snapshot for
        these indices (an owner checks all its parts first). A biped's terrain table is
        rewritten only if its terrain changed since the snapshot."""
        if not checked:
            target = self.check_state(snapshot, indices)
        else:
            target = snapshot["indices"].astype(np.int64) if indices is None else self._lanes(indices)
        terrains = snapshot["terrains"]
        changed = [j for j, i in enumerate(target.tolist())
                   if not (self.terrains[i] is terrains[j] or self.terrains[i] == terrains[j])]
        if changed:  # a biped's terrain table is rewritten only when its terrain changed
            self.set_terrains(target[changed], [terrains[j] for j in changed])
        self.set_pushes_many(target, snapshot["pushes"])
        self.state.reshape(-1)[self._columns(self.state, N_STATE)[target]] = snapshot["state"]
        self.aux.reshape(-1)[self._columns(self.aux, N_AUX)[target]] = snapshot["aux"]
        self.params.reshape(-1)[self._index(self.params, _DRIVE_ROWS)[target]] = snapshot["drives"]
        self._pad_lanes()

    def check_state(self, snapshot: Any, indices: Sequence[int] | np.ndarray | None = None, *,
                    path: Path = (), dims: Mapping[str, int] | None = None,
                    params: Sequence[BipedParams] | None = None) -> np.ndarray:
        """The lanes ``set_state(snapshot, indices)`` writes, or the ``SnapshotError`` it
        raises; changes nothing (owners check every part of their snapshot first).
        ``path``: where the snapshot sits in its owner's (field paths start there);
        ``dims``: the owner's sizes (``{"k": bipeds}``); ``params``: the ``BipedParams``
        each target biped will have (default: its own now)."""
        BATCH_SNAPSHOT.check(snapshot, path, Context(owner=self, noun="batch", dims=dict(dims or {})))
        source = snapshot["indices"]
        if indices is None:
            beyond = source >= self.n
            if beyond.any():
                j = int(np.argmax(beyond))
                raise refuse((*path, "indices", (j,)), f"= {int(source[j])}: the snapshot holds biped "
                             f"{int(source[j])}, this batch has {self.n}")
            target = source.astype(np.int64)
        else:
            target = self._lanes(indices)
            if len(target) != len(source):
                raise ValueError(f"indices: the snapshot holds {len(source)} biped(s), got {len(target)} "
                                 "indices")
        saved = snapshot["biped_params"]
        for j, i in enumerate(target.tolist()):
            mine = self.params_list[i] if params is None else params[j]
            if not (mine is saved[j] or mine == saved[j]):
                raise refuse((*path, "biped_params", j), f"differs from the BipedParams biped {i} of this "
                             "batch walks with (a snapshot restores state, not parameters)")
        return target


SNAPSHOT_LAYOUT = (N_STATE, N_AUX, N_PARAM, N_PUSH, N_RAMP, LANES)
"""The kernel layout a snapshot's arrays are in; a snapshot of another layout is refused."""
DRIVE_COLUMNS = tuple(DRIVE_FIELDS)
"""The columns of a batch snapshot's ``drives`` (``fields.DRIVE_FIELDS`` order): ``u0``,
``u0_hip_right``, ``u0_hip_left``, ``gain_1`` .. ``gain_8``, ``extra_1`` .. ``extra_12``."""
_DRIVE_ROWS = np.array([DRIVE_FIELDS[name] for name in DRIVE_COLUMNS])
_STATE_BOUND = np.full(N_STATE, kernel.DIVERGENCE_BOUND)
_STATE_BOUND[STATE_VEL:STATE_VEL + kernel.N_Q] = kernel.VELOCITY_BOUND
"""The magnitude beyond which the kernel flags a state diverged (so never leaves one there)."""
_FLAG_ROWS = [AUX_CONTACT_R, AUX_CONTACT_L, AUX_FELL, AUX_DIVERGED, AUX_ACTIVE]
_COUNT_ROWS = [AUX_STEPS, AUX_TD_COUNT_R, AUX_TD_COUNT_L]
_AUX_LOW = np.zeros(N_AUX)
_AUX_LOW[[AUX_REST_X_R, AUX_REST_Y_R, AUX_REST_X_L, AUX_REST_Y_L, AUX_TD_X_R, AUX_TD_X_L]] = -math.inf
_AUX_HIGH = np.full(N_AUX, math.inf)
_AUX_HIGH[_FLAG_ROWS] = 1.0
_AUX_WHOLE = np.zeros(N_AUX, bool)
_AUX_WHOLE[_FLAG_ROWS + _COUNT_ROWS] = True
"""``aux`` columns: flags 0 or 1, step and touchdown counts whole numbers >= 0, times,
double support and work >= 0, the contact rest points and touchdown positions any finite x, y."""


def _distinct_indices(record: Mapping[str, Any], path: Path, ctx: Context) -> None:
    """indices: no biped twice."""
    source = record["indices"]
    _, first = np.unique(source, return_index=True)
    if len(first) != len(source):
        j = int(np.setdiff1d(np.arange(len(source)), first)[0])
        raise refuse((*path, "indices", (j,)), f"= {int(source[j])} repeats a biped")


def _terrains_fit(record: Mapping[str, Any], path: Path, ctx: Context) -> None:
    """terrains: at most ``N_RAMP`` slope changes each (the kernel's terrain rows)."""
    seen: set[int] = set()
    for j, terrain in enumerate(record["terrains"]):
        if id(terrain) in seen:
            continue
        seen.add(id(terrain))
        ramps = len(terrain.spec().ramp_x)
        if ramps > N_RAMP:
            raise refuse((*path, "terrains", j), f"has {ramps} slope changes; the kernel takes {N_RAMP}")


BATCH_SNAPSHOT = Record({
    "layout": Setting(lambda batch: SNAPSHOT_LAYOUT),
    "dt": Setting(lambda batch: batch.dt, Real(DT_MIN, DT_MAX_SEMI_IMPLICIT)),
    "integrator": Setting(lambda batch: batch.integrator, OneOf(INTEGRATORS)),
    "freeze_on_fall": Setting(lambda batch: batch.freeze_on_fall, Flag()),
    "indices": Array("int64", ("k",), low=0, high=MAX_BIPEDS - 1),
    "state": Array("float64", ("k", N_STATE), low=-_STATE_BOUND, high=_STATE_BOUND),
    "aux": Array("float64", ("k", N_AUX), low=_AUX_LOW, high=_AUX_HIGH, whole=_AUX_WHOLE),
    "drives": Array("float64", ("k", len(DRIVE_COLUMNS))),
    "terrains": Seq(Instance(Terrain), "k"),
    "pushes": Seq(Seq(Instance(Push), max_length=N_PUSH), "k"),
    "biped_params": Seq(Instance(BipedParams, revalidate=False), "k"),
}, kind="BipedBatch", rules=(_distinct_indices, _terrains_fit))
"""The ``BipedBatch`` snapshot: ``k`` bipeds (``indices``, their lanes in the batch it
came from) with ``state (k, 36)`` within the kernel's divergence bounds, ``aux (k, 20)``
(``_AUX_LOW`` .. ``_AUX_HIGH``), finite ``drives (k, 23)`` (``DRIVE_COLUMNS``), and per
biped its terrain, at most ``N_PUSH`` pushes and its ``BipedParams``; ``layout``,
``dt``, ``integrator`` and ``freeze_on_fall`` are the batch's settings. Every other parameter row
derives from ``biped_params``, ``terrains`` and ``pushes`` and is not stored."""


@dataclass(frozen=True)
class Recording:
    """What ``BipedBatch.record`` / ``record_chunked`` return, with named views.

    ``Recording(*batch.record(...))``; R samples of N bipeds. The raw arrays keep the
    kernel's layout: ``state (R, N, 36)`` (columns ``fields.STATE_FIELDS``), ``obs (R,
    N_OBS, N)`` (rows ``PROBE_FIELDS``), ``aux (R, 20, N)`` (rows ``AUX_FIELDS``)."""

    state: np.ndarray
    obs: np.ndarray
    aux: np.ndarray

    def state_field(self, name: str) -> np.ndarray:
        """``(R, N)`` one state field (``fields.STATE_FIELDS``)."""
        return self.state[:, :, STATE_FIELDS[name]]

    def aux_field(self, name: str) -> np.ndarray:
        """``(R, N)`` one bookkeeping field (``fields.AUX_FIELDS``)."""
        return self.aux[:, AUX_FIELDS[name], :]

    @property
    def hip_x(self) -> np.ndarray:
        """``(R, N)`` hip x (m)."""
        return self.state[:, :, STATE_HIP_X]

    @property
    def ankle_x_right(self) -> np.ndarray:
        """``(R, N)`` right ankle x (m)."""
        return self.obs[:, OBS_ANKLE, :]

    @property
    def contacts(self) -> np.ndarray:
        """``(R, 2, N)`` bool: right, left ankle in contact."""
        return self.obs[:, [OBS_CONTACT_R, OBS_CONTACT_L], :] > 0.5

    @property
    def fell(self) -> np.ndarray:
        """``(R, N)`` bool fell flags."""
        return self.aux[:, AUX_FELL, :] > 0.5

    @property
    def diverged(self) -> np.ndarray:
        """``(R, N)`` bool diverged flags."""
        return self.aux[:, AUX_DIVERGED, :] > 0.5
