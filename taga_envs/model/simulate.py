"""``simulate(...) -> Trajectory``: run bipeds, record time series, measure the gait.

``simulate`` runs one biped; ``simulate_batch`` runs many in one kernel batch (the same
code: ``simulate`` is a batch of one). Recording happens every ``record_interval``
seconds; touchdown events are exact to the integration step (the kernel counts them).
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..validation import real, show
from .batch import BipedBatch, Push, check_pushes
from .layout import (
    AUX_DIVERGE_TIME,
    AUX_DIVERGED,
    AUX_DOUBLE_SUPPORT,
    AUX_FALL_TIME,
    AUX_FELL,
    AUX_TD_COUNT_L,
    AUX_TD_COUNT_R,
    AUX_TD_TIME_L,
    AUX_TD_TIME_R,
    AUX_TD_X_L,
    AUX_TD_X_R,
    AUX_WORK,
    N_AUX,
    N_OBS,
    N_PUSH,
    N_STATE,
    OBS_ANKLE,
    OBS_CONTACT_L,
    OBS_CONTACT_R,
    OBS_GROUND,
    OBS_TORQUE,
    STATE_U,
    STATE_V,
)
from .params import NOMINAL, BipedParams
from .terrain import Flat, Terrain

MAX_DURATION = 1.0e5
"""Longest simulated run (s)."""
MAX_RECORD_BYTES = 1 << 30
"""Most memory (bytes) the recorded samples of one ``simulate_batch`` call may take: 1 GiB
is 1.8 million samples of one biped (5 hours at the default 10 ms). A longer run needs a
longer ``record_interval``."""
RECORD_BYTES = 8 * (N_STATE + N_OBS + N_AUX)
"""Bytes one recorded sample of one biped takes (state, observables, bookkeeping)."""


@dataclass(frozen=True)
class GaitMetrics:
    """Gait figures over a time window (default: the last half of the run).

    period: mean right-touchdown to right-touchdown time (s); stride_length: mean
    distance between successive right touchdowns (m); speed: hip x advance / time
    (m/s); double_support: fraction of the window with both ankles on the ground.
    ``None`` where the window holds no complete stride.
    """

    period: float | None
    stride_length: float | None
    speed: float
    double_support: float
    distance: float
    n_strides: int
    period_spread: float | None  # (max - min) / mean of the window's stride periods

    def to_dict(self) -> dict[str, float | int | None]:
        return dict(self.__dict__)


@dataclass
class Trajectory:
    """Recorded time series of one biped (SI units; shapes ``(T,)`` or ``(T, k)``).

    Columns: ``angles`` = thigh right, shank right, thigh left, shank left (rad);
    ``ankles`` = x right, y right, x left, y left (m); ``contacts`` = right, left
    (ankle below the terrain); ``torques`` = hip R, hip L, knee R, knee L, ankle R,
    ankle L (N m); ``ground_forces`` = Fx R, Fy R, Fx L, Fy L (N); ``u``, ``v``, ``y``
    the 12 neurons (order of docs/model.md). ``work`` and ``double_support_time``
    are cumulative (J, s).
    """

    time: np.ndarray
    state: np.ndarray  # (T, 36), rows of ``layout``
    ankles: np.ndarray
    contacts: np.ndarray
    torques: np.ndarray
    ground_forces: np.ndarray
    double_support_time: np.ndarray
    work: np.ndarray
    right_touchdown_times: np.ndarray
    right_touchdown_x: np.ndarray
    left_touchdown_times: np.ndarray
    left_touchdown_x: np.ndarray
    fell: bool
    fall_time: float | None
    diverged: bool
    diverge_time: float | None
    params: BipedParams
    terrain: Terrain
    dt: float
    pushes: tuple[Push, ...] = ()
    wall_time: float = field(default=0.0)
    integrator: str = "rk4"

    @property
    def hip_x(self) -> np.ndarray:
        return self.state[:, 0]

    @property
    def hip_y(self) -> np.ndarray:
        return self.state[:, 1]

    @property
    def angles(self) -> np.ndarray:
        return self.state[:, 2:6]

    @property
    def u(self) -> np.ndarray:
        return self.state[:, STATE_U:STATE_U + 12]

    @property
    def v(self) -> np.ndarray:
        return self.state[:, STATE_V:STATE_V + 12]

    @property
    def y(self) -> np.ndarray:
        return np.maximum(self.u, 0.0)

    @property
    def duration(self) -> float:
        return float(self.time[-1]) if len(self.time) else 0.0

    def strides(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(end times, durations, lengths) of right strides (s, s, m)."""
        t = self.right_touchdown_times
        x = self.right_touchdown_x
        return t[1:], np.diff(t), np.diff(x)

    def metrics(self, start: float | None = None, end: float | None = None) -> GaitMetrics:
        """Gait figures over [start, end] (default: last half of the recorded run)."""
        t_end = self.duration if end is None else float(end)
        t_start = 0.5 * t_end if start is None else float(start)
        i0 = int(np.searchsorted(self.time, t_start))
        i1 = int(np.searchsorted(self.time, t_end, side="right")) - 1
        i0 = min(max(i0, 0), len(self.time) - 1)
        i1 = max(i1, i0)
        span = self.time[i1] - self.time[i0]
        distance = float(self.hip_x[i1] - self.hip_x[i0])
        speed = distance / span if span > 0 else 0.0
        ds = (self.double_support_time[i1] - self.double_support_time[i0]) / span if span > 0 else 0.0
        ends, durations, lengths = self.strides()
        mask = (ends >= t_start) & (ends <= t_end) & (ends - durations >= t_start)
        n = int(mask.sum())
        period = float(durations[mask].mean()) if n else None
        stride = float(lengths[mask].mean()) if n else None
        spread = float(np.ptp(durations[mask]) / durations[mask].mean()) if n else None
        return GaitMetrics(period, stride, float(speed), float(ds), distance, n, spread)


def _check_duration(duration: float, record_interval: float, dt: float, n: int = 1) -> tuple[int, int]:
    """Steps per sample and samples of a run of ``duration`` s recorded every
    ``record_interval`` s for ``n`` bipeds; bounded by ``MAX_DURATION`` and ``MAX_RECORD_BYTES``."""
    duration = real("duration", duration, 0.0, MAX_DURATION, low_open=True)
    record_interval = real("record_interval", record_interval, 0.0, MAX_DURATION, low_open=True)
    steps_per_record = max(1, int(round(record_interval / dt)))
    n_records = int(math.ceil(duration / (steps_per_record * dt) - 1e-9))
    size = (n_records + 1) * n * RECORD_BYTES
    if size > MAX_RECORD_BYTES:
        raise ValueError(f"duration = {duration!r} s recorded every {steps_per_record * dt:.4g} s "
                         f"(record_interval) is {n_records + 1} samples of {n} biped(s), "
                         f"{size / 2**30:.1f} GiB; at most {MAX_RECORD_BYTES / 2**30:.0f} GiB: "
                         "shorten the duration or lengthen record_interval")
    return steps_per_record, n_records


def _events(count: np.ndarray, value: np.ndarray) -> np.ndarray:
    """Values of the last event at each sample where the event count went up.

    Samples are much shorter than a step cycle, so each rise is one touchdown."""
    rises = np.nonzero(np.diff(count) > 0)[0] + 1
    return value[rises].copy()


def simulate_batch(params: Sequence[BipedParams] | BipedParams = NOMINAL,
                   terrains: Sequence[Terrain] | Terrain | None = None, *,
                   duration: float = 20.0, dt: float = 1e-4,
                   pushes: Sequence[Sequence[Push]] | None = None,
                   record_interval: float = 0.01, n: int | None = None,
                   stop_when_all_done: bool = True, integrator: str = "rk4") -> list[Trajectory]:
    """Simulate N bipeds in one batch from the initial condition of docs/model.md.

    Args:
        params: one ``BipedParams`` per biped, or one for all (with ``n``).
        terrains: one ``Terrain`` per biped, or one for all; default flat.
        duration: simulated time (s).
        dt: integration step (s).
        pushes: per biped, a list of ``Push`` (external forces on the hip).
        record_interval: time between recorded samples (s), rounded to whole steps.
        stop_when_all_done: end early once every biped fell or diverged.
        integrator: ``"rk4"`` (the reference) or ``"semi_implicit"`` (``BipedBatch``).

    Returns one ``Trajectory`` per biped. A biped whose state stops being finite is
    frozen at its last finite state and flagged ``diverged`` (with a warning).
    """
    batch = BipedBatch(params, terrains if terrains is not None else Flat(), dt=dt, n=n,
                       integrator=integrator)
    if pushes is not None:
        if not isinstance(pushes, (list, tuple)) or len(pushes) != batch.n:
            raise ValueError(f"pushes must hold one list per biped ({batch.n}), got {show(pushes)}")
        for i, biped_pushes in enumerate(pushes):
            batch.set_pushes(i, biped_pushes)
    steps_per_record, n_records = _check_duration(duration, record_interval, batch.dt, batch.n)
    batch.record(steps_per_record, 0)  # loads the compiled kernel, so wall_time is the run alone
    wall = time.perf_counter()
    # In kernel calls of ~0.3 s (bit-identical to one call) so that Ctrl-C stops a long run.
    S, P, A = batch.record_chunked(steps_per_record, n_records, stop_when_done=stop_when_all_done)
    wall = time.perf_counter() - wall
    t_arr = np.arange(len(S)) * (steps_per_record * batch.dt)
    S = S.transpose(1, 0, 2)  # (N, T, 36)
    P = P.transpose(1, 2, 0)  # (N_OBS, N, T)
    last = A[-1]
    fell, fall_t = last[AUX_FELL], last[AUX_FALL_TIME]
    div, div_t = last[AUX_DIVERGED], last[AUX_DIVERGE_TIME]
    trajectories = []
    for i in range(batch.n):
        if div[i]:
            warnings.warn(f"biped {i} diverged at t = {div_t[i]:.4f} s (non-finite or unbounded state); "
                          "it was stopped there", RuntimeWarning, stacklevel=2)
        trajectories.append(Trajectory(
            time=t_arr, state=S[i],
            ankles=P[OBS_ANKLE:OBS_ANKLE + 4, i].T.copy(),
            contacts=P[[OBS_CONTACT_R, OBS_CONTACT_L], i].T > 0.5,
            torques=P[OBS_TORQUE:OBS_TORQUE + 6, i].T.copy(),
            ground_forces=P[OBS_GROUND:OBS_GROUND + 4, i].T.copy(),
            double_support_time=A[:, AUX_DOUBLE_SUPPORT, i].copy(), work=A[:, AUX_WORK, i].copy(),
            right_touchdown_times=_events(A[:, AUX_TD_COUNT_R, i], A[:, AUX_TD_TIME_R, i]),
            right_touchdown_x=_events(A[:, AUX_TD_COUNT_R, i], A[:, AUX_TD_X_R, i]),
            left_touchdown_times=_events(A[:, AUX_TD_COUNT_L, i], A[:, AUX_TD_TIME_L, i]),
            left_touchdown_x=_events(A[:, AUX_TD_COUNT_L, i], A[:, AUX_TD_X_L, i]),
            fell=bool(fell[i]), fall_time=float(fall_t[i]) if fell[i] else None,
            diverged=bool(div[i]), diverge_time=float(div_t[i]) if div[i] else None,
            params=batch.params_list[i], terrain=batch.terrains[i], dt=batch.dt,
            pushes=tuple(pushes[i]) if pushes is not None else (), wall_time=wall,
            integrator=batch.integrator))
    return trajectories


def simulate(params: BipedParams = NOMINAL, terrain: Terrain | None = None, *,
             duration: float = 20.0, dt: float = 1e-4, pushes: Sequence[Push] = (),
             record_interval: float = 0.01, integrator: str = "rk4") -> Trajectory:
    """Simulate one biped (a batch of one; see ``simulate_batch``)."""
    if not isinstance(params, BipedParams):
        raise ValueError("params must be a BipedParams (see taga_envs.model.params)")
    return simulate_batch([params], [terrain if terrain is not None else Flat()], duration=duration,
                          dt=dt, pushes=[check_pushes("pushes", pushes, N_PUSH)],
                          record_interval=record_interval, integrator=integrator)[0]
