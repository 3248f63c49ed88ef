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
from .params import BipedParams, validate_dt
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

_NO_OUTPUT = np.zeros((1, 1, 1))
"""The kernel's output arguments for an op that writes none (same type as real ones)."""

_LINK_ROWS = np.array([STATE_THIGH_R, STATE_SHANK_R, STATE_THIGH_L, STATE_SHANK_L])
_HIP_ROWS = np.array([P_U0_HIP_R, P_U0_HIP_L])

INITIAL_HIP_HEIGHT = 1.09
"""Hip height (m) above the terrain at x = 0 at the start (spec section 5)."""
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


class BipedBatch:
    """N independent bipeds integrated together by the kernel.

    Args:
        params: one ``BipedParams`` per biped (or one for all with ``n``).
        terrains: one ``Terrain`` per biped (or one for all); default flat.
        dt: RK4 step (s), 0 < dt <= ``params.DT_MAX``.
        n: number of bipeds when ``params``/``terrains`` are single objects.
        freeze_on_fall: stop integrating a biped once it fell (it stays where it is).

    ``get_state(indices)`` / ``set_state(snapshot, indices)`` save and restore bipeds bit
    for bit (a small picklable dict; a biped's snapshot may be restored into another
    lane). ``step_chunked`` / ``record_chunked`` are ``step`` / ``record`` in kernel calls
    that Ctrl-C can interrupt.
    """

    def __init__(self, params: BipedParams | Sequence[BipedParams],
                 terrains: Terrain | Sequence[Terrain] | None = None, *, dt: float = 1e-4,
                 n: int | None = None, freeze_on_fall: bool = True) -> None:
        self.dt = validate_dt(dt)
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
        self._pushes: list[list[Push]] = [[] for _ in range(self.n)]
        for i, p in enumerate(params_list):
            self._set_rows(i, _body_rows(p))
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

    def _pad_lanes(self) -> None:
        """Padding lanes copy the last block's lane 0 so they stay numerically harmless."""
        last = self.n_blocks - 1
        used = self.n - last * LANES
        if used < LANES:
            self.params[last, :, used:] = self.params[last, :, :1]

    def _build_terrain_tables(self) -> None:
        # Offset 0 holds a zero table for terrains without one; each biped with a table
        # owns a slot (offset, capacity) that ``set_terrain`` reuses when it fits.
        self.tables = np.zeros(2)
        self._slots: list[tuple[int, int]] = [(0, 0)] * self.n
        shared: dict[int, tuple[int, int]] = {}
        pending: list[np.ndarray] = [self.tables]
        offset = 2
        for i, terrain in enumerate(self.terrains):
            spec = terrain.spec()
            if spec.table is not None and id(terrain) in shared:
                self._slots[i] = shared[id(terrain)]
            elif spec.table is not None:
                values = spec.table_array()
                pending.append(values)
                self._slots[i] = shared[id(terrain)] = (offset, len(values))
                offset += len(values)
        self.tables = np.concatenate(pending)
        for i, terrain in enumerate(self.terrains):
            self._write_terrain_rows(i, terrain.spec(), self._slots[i][0])

    def _write_terrain_rows(self, i: int, spec, offset: int) -> None:  # noqa: ANN001
        if len(spec.ramp_x) > N_RAMP:
            raise ValueError(f"terrain {i} has {len(spec.ramp_x)} slope changes; at most {N_RAMP}")
        rows = {P_TERRAIN_H0: spec.h0, P_TERRAIN_S0: spec.s0}
        for k in range(N_RAMP):
            rows[P_RAMP_X + k] = spec.ramp_x[k] if k < len(spec.ramp_x) else 0.0
            rows[P_RAMP_DS + k] = spec.ramp_ds[k] if k < len(spec.ramp_ds) else 0.0
        if spec.table is None:
            rows.update({P_TABLE_OFFSET: 0, P_TABLE_N: 2, P_TABLE_X0: 0.0, P_TABLE_INV_DX: 1.0})
        else:
            rows.update({P_TABLE_OFFSET: offset, P_TABLE_N: len(spec.table),
                         P_TABLE_X0: spec.table_x0, P_TABLE_INV_DX: 1.0 / spec.table_dx})
        self._set_rows(i, rows)
        self._pad_lanes()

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
        i = self._biped(i)
        if not isinstance(terrain, Terrain):
            raise ValueError(f"terrain must be a Terrain, got {type(terrain).__name__}")
        spec = terrain.spec()
        offset, capacity = self._slots[i]
        if spec.table is not None:
            values = spec.table_array()
            shared = sum(1 for slot in self._slots if slot[0] == offset) > 1
            if len(values) > capacity or shared or offset == 0:
                offset, capacity = len(self.tables), len(values)
                self.tables = np.concatenate([self.tables, values])
            else:
                self.tables[offset:offset + len(values)] = values
            self._slots[i] = (offset, capacity)
        self.terrains[i] = terrain
        self._write_terrain_rows(i, spec, offset)

    # --- state ----------------------------------------------------------------------
    def reset(self, indices: Sequence[int] | np.ndarray | None = None,
              state: np.ndarray | None = None) -> None:
        """Put bipeds ``indices`` (default all) at the initial condition of spec
        section 5 (or at ``state``, shape ``(len(indices), 36)``), time 0, counters 0."""
        idx = np.arange(self.n) if indices is None else np.asarray(indices, dtype=np.int64)
        if idx.size and (idx.min() < 0 or idx.max() >= self.n):
            raise ValueError(f"indices must be in [0, {self.n})")
        if state is not None:
            state = _finite_array("state", state, (len(idx), N_STATE))
        for j, i in enumerate(idx):
            b, lane = divmod(int(i), LANES)
            if state is None:
                s = np.zeros(N_STATE)
                hip_y = INITIAL_HIP_HEIGHT + float(self.terrains[i].height(0.0))
                s[STATE_HIP_X], s[STATE_HIP_Y] = 0.0, hip_y
                s[STATE_THIGH_R] = s[STATE_SHANK_R] = INITIAL_RIGHT_ANGLE
                s[STATE_THIGH_L] = s[STATE_SHANK_L] = INITIAL_LEFT_ANGLE
            else:
                s = state[j]
            self.state[b, :, lane] = s
            self.aux[b, :, lane] = 0.0
            self.aux[b, AUX_ACTIVE, lane] = 1.0
            p = self.params_list[i].body
            for side, (rx, ry, rc, th, sh) in enumerate((
                    (AUX_REST_X_R, AUX_REST_Y_R, AUX_CONTACT_R, STATE_THIGH_R, STATE_SHANK_R),
                    (AUX_REST_X_L, AUX_REST_Y_L, AUX_CONTACT_L, STATE_THIGH_L, STATE_SHANK_L))):
                del side
                ax = s[STATE_HIP_X] + p.thigh_length * math.cos(s[th]) + p.shank_length * math.cos(s[sh])
                ay = s[STATE_HIP_Y] - p.thigh_length * math.sin(s[th]) - p.shank_length * math.sin(s[sh])
                self.aux[b, rx, lane], self.aux[b, ry, lane] = ax, ay
                below = ay < float(self.terrains[i].height(ax))
                self.aux[b, rc, lane] = 1.0 if below else 0.0
        for i in idx:
            self.set_pushes(int(i), [])

    def _run(self, op: int, n_steps: int, n_records: int = 0, out_state: np.ndarray = _NO_OUTPUT,
             out_obs: np.ndarray = _NO_OUTPUT, out_aux: np.ndarray = _NO_OUTPUT) -> None:
        """One call of the kernel's entry point over every block, split between threads
        for large batches. Every argument is converted to the one type the kernel is
        compiled for (int64, float64, C-contiguous float64 arrays), so no caller can
        trigger a second compilation."""
        args = (self.state.reshape(-1), self.params.reshape(-1), self.aux.reshape(-1), self.tables,
                self.n, int(n_steps), int(n_records), float(self.dt), out_state, out_obs, out_aux)
        threaded = self.n >= PARALLEL_MIN_BIPEDS and self.n * max(int(n_steps), 1) >= PARALLEL_MIN_WORK
        run_blocks(op, self.n_blocks, args, threaded=threaded)

    def step(self, n_steps: int) -> None:
        """Advance every biped by ``n_steps`` (an int; none if <= 0) RK4 steps of ``dt``."""
        if integer("n_steps", n_steps) <= 0:  # checked: 1.5 would run int(1.5) steps, '3' a TypeError
            return
        self._run(kernel.OP_STEP, n_steps)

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

    def probe(self, out: np.ndarray | None = None) -> np.ndarray:
        """Observables ``(N_OBS, N)`` at the current state (see ``layout.OBS_*``), into
        ``out`` (a C-contiguous float64 ``(N_OBS, N)`` array, every entry overwritten) if
        given: the envs reuse one buffer per step."""
        if out is None:
            out = np.zeros((N_OBS, self.n))
        elif out.shape != (N_OBS, self.n) or out.dtype != np.float64 or not out.flags.c_contiguous:
            raise ValueError(f"out must be a C-contiguous float64 array of shape {(N_OBS, self.n)}")
        self._run(kernel.OP_PROBE, 0, out_obs=out.reshape(1, N_OBS, self.n))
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
        kernel.terrain_blocks(self.params.reshape(-1), self.tables, self.n, x, height, slope)
        return height, slope

    # --- drives and inputs -------------------------------------------------------------
    def set_pushes(self, i: int, pushes: Sequence[Push]) -> None:
        """Replace biped ``i``'s external-force windows (at most ``N_PUSH``: ``Push`` or
        ``(force_x, duration, start[, force_y])`` tuples)."""
        i = self._biped(i)
        pushes = check_pushes("pushes", pushes, N_PUSH)
        rows: dict[int, float] = {}
        for w in range(N_PUSH):
            base = P_PUSH + 4 * w
            if w < len(pushes):
                push = pushes[w]
                rows.update({base: push.force_x, base + 1: push.force_y,
                             base + 2: push.start, base + 3: push.start + push.duration})
            else:
                rows.update({base: 0.0, base + 1: 0.0, base + 2: math.inf, base + 3: math.inf})
        self._set_rows(i, rows)
        self._pushes[i] = pushes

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
        """``(N,)`` each biped's own time since its reset (s): RK4 steps integrated x dt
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
    def step_chunked(self, n_steps: int) -> None:
        """``step(n_steps)`` in kernel calls of at most ``INTERRUPT_WORK`` biped-steps, so
        that Ctrl-C (seen between calls only) stops it within about 0.3 s; bit-identical
        to one call (every lane's clock and counters live in the arrays)."""
        per_call = max(1, INTERRUPT_WORK // self.n)
        done = 0
        while done < n_steps:
            count = min(per_call, n_steps - done)
            self.step(count)
            done += count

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
        if len(np.unique(idx)) != len(idx):
            raise ValueError(f"{what} must not repeat a biped, got {show(indices)}")
        return idx

    def _columns(self, arr: np.ndarray, rows: int) -> np.ndarray:
        return self._index(arr, np.arange(rows))

    def get_state(self, indices: Sequence[int] | np.ndarray | None = None) -> dict[str, Any]:
        """A snapshot of bipeds ``indices`` (default all): a small picklable dict.

        Holds copies of the kernel arrays (``state (k, 36)``, kernel bookkeeping ``aux
        (k, 20)``: clock, contacts, touchdown counters, work, fall flags; ``params (k,
        87)``: drives, gains, push windows, terrain rows), the ``Terrain`` and ``Push``
        objects (frozen dataclasses) and the ``BipedParams``. ``set_state`` restores
        it; the bipeds then continue bit for bit as from the moment of the snapshot."""
        idx = self._lanes(indices)
        flat = self.state.reshape(-1), self.aux.reshape(-1), self.params.reshape(-1)
        return {
            "kind": "BipedBatch",
            "layout": SNAPSHOT_LAYOUT,
            "dt": self.dt,
            "n": self.n,
            "indices": idx.copy(),
            "state": flat[0][self._columns(self.state, N_STATE)[idx]],
            "aux": flat[1][self._columns(self.aux, N_AUX)[idx]],
            "params": flat[2][self._columns(self.params, N_PARAM)[idx]],
            "terrains": tuple(self.terrains[i] for i in idx),
            "pushes": tuple(tuple(self._pushes[i]) for i in idx),
            "biped_params": tuple(self.params_list[i] for i in idx),
        }

    def set_state(self, snapshot: Mapping[str, Any], indices: Sequence[int] | np.ndarray | None = None
                  ) -> None:
        """Restore a ``get_state`` snapshot into bipeds ``indices`` (default: the ones it
        was taken from). Refused (``ValueError``) if it comes from another kind of
        object, another kernel layout or ``dt``, or bipeds with other ``BipedParams``;
        nothing changes then. A biped's terrain table is rewritten only if its terrain
        changed since the snapshot."""
        target = self.check_state(snapshot, indices)
        terrains, pushes = snapshot["terrains"], snapshot["pushes"]
        for j, i in enumerate(target):
            current = self.terrains[i]
            if not (current is terrains[j] or current == terrains[j]):
                self.set_terrain(int(i), terrains[j])  # rewrites the table only when it changed
        params = snapshot["params"].copy()
        params[:, P_TABLE_OFFSET] = self._get(self.params, P_TABLE_OFFSET)[target]  # where the table is now
        self.state.reshape(-1)[self._columns(self.state, N_STATE)[target]] = snapshot["state"]
        self.aux.reshape(-1)[self._columns(self.aux, N_AUX)[target]] = snapshot["aux"]
        self.params.reshape(-1)[self._columns(self.params, N_PARAM)[target]] = params
        self._pad_lanes()
        for j, i in enumerate(target):
            self._pushes[i] = list(pushes[j])

    def check_state(self, snapshot: Mapping[str, Any], indices: Sequence[int] | np.ndarray | None = None
                    ) -> np.ndarray:
        """The lanes ``set_state(snapshot, indices)`` writes, or the ``ValueError`` it
        raises; changes nothing (owners check every part of their snapshot first)."""
        check_snapshot(snapshot, "BipedBatch")
        if snapshot["layout"] != SNAPSHOT_LAYOUT or snapshot["dt"] != self.dt:
            raise ValueError(f"snapshot: kernel layout {snapshot['layout']} / dt {snapshot['dt']} differ "
                             f"from this batch's {SNAPSHOT_LAYOUT} / {self.dt}")
        source = np.asarray(snapshot["indices"])
        k = len(source)
        if indices is None:
            if source.size and int(source.max()) >= self.n:
                raise ValueError(f"snapshot: it holds biped {int(source.max())}, this batch has {self.n}")
            target = self._lanes(source)
        else:
            target = self._lanes(indices)
            if len(target) != k:
                raise ValueError(f"indices: the snapshot holds {k} biped(s), got {len(target)} indices")
        for name, width in (("state", N_STATE), ("aux", N_AUX), ("params", N_PARAM)):
            arr = snapshot[name]
            if not isinstance(arr, np.ndarray) or arr.shape != (k, width) or arr.dtype != np.float64:
                raise ValueError(f"snapshot[{name!r}] must be a float64 array of shape {(k, width)}")
        # The kernel never leaves a non-finite state (it freezes a diverging lane at its last
        # good one), and one restored would crash the next step.
        if not np.isfinite(snapshot["state"]).all():
            raise ValueError("snapshot['state'] must be finite (got NaN or inf)")
        terrains, pushes, biped_params = snapshot["terrains"], snapshot["pushes"], snapshot["biped_params"]
        if not all(isinstance(v, (list, tuple)) and len(v) == k for v in (terrains, pushes, biped_params)):
            raise ValueError(f"snapshot: terrains, pushes and biped_params must hold {k} entries each")
        for j, i in enumerate(target):
            mine = self.params_list[i]
            if not (mine is biped_params[j] or mine == biped_params[j]):
                raise ValueError(f"snapshot: biped {int(source[j])} has other BipedParams than biped "
                                 f"{int(i)} of this batch (a snapshot restores state, not parameters)")
            if not isinstance(terrains[j], Terrain):
                raise ValueError(f"snapshot: terrains[{j}] is not a Terrain")
            if not isinstance(pushes[j], (list, tuple)) or not all(isinstance(p, Push) for p in pushes[j]):
                raise ValueError(f"snapshot: pushes[{j}] must be a tuple of Push")
        return target


SNAPSHOT_LAYOUT = (N_STATE, N_AUX, N_PARAM, N_PUSH, N_RAMP, LANES)
"""The kernel layout a snapshot's arrays are in; a snapshot of another layout is refused."""


def check_snapshot(snapshot: Any, kind: str) -> None:
    """Refuse (``ValueError``) anything but a snapshot dict of ``kind``."""
    if not isinstance(snapshot, Mapping) or "kind" not in snapshot:
        raise InputTypeError(f"snapshot must be a dict from get_state(), got {show(snapshot)}")
    if snapshot["kind"] != kind:
        raise ValueError(f"snapshot: it is a {snapshot['kind']!r} snapshot, this needs a {kind!r} one")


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
