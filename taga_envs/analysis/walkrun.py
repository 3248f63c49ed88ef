"""Walk-run transition and its hysteresis under a changing tonic drive u0 (Taga 1991).

``u0_sweep`` steps the higher center's tonic input u0 (all 12 neurons) through a list of
values, holding each for ``hold`` s, in one continuous run: up through the values from
the initial condition, then down again from the state reached at the highest value it
survived (so the down ramp starts in whatever gait the up ramp ended in). Each segment
is classified over its last ``measure`` fraction:

* ``fall``: it fell (or diverged) during the segment (the ramp stops there);
* ``run``: in most strides both ankles are off the ground for more than
  ``flight_min`` s at once (a flight phase; ankle contact = ankle below the terrain,
  sampled every ``sample_interval``; strides run from one right stance onset to the
  next, a contact shorter than ``min_stance`` s, a tap of the swinging foot, does not
  start one);
* ``stand``: it moves forward slower than ``min_speed`` m/s;
* ``walk``: otherwise.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..model import NOMINAL, BipedBatch, BipedParams, Flat, Recording, Terrain

GAITS = ("walk", "run", "stand", "fall")
"""Segment classes of ``u0_sweep``."""


@dataclass(frozen=True)
class Segment:
    """One hold of the sweep, measured over its last part.

    ``u0``; ``direction`` ``"up"`` or ``"down"``; ``gait`` one of ``GAITS``; ``speed``
    (m/s, hip x); ``period`` and ``stride_length`` (s, m, mean right stride; nan if
    none); ``flight`` (s, mean over strides of the longest time with both ankles off
    the ground); ``flight_fraction`` (strides with flight > ``flight_min``);
    ``double_support`` (fraction of time with both ankles down); ``t_start``,
    ``t_end`` (s, the segment in the run's time).
    """

    u0: float
    direction: str
    gait: str
    speed: float
    period: float
    stride_length: float
    flight: float
    flight_fraction: float
    double_support: float
    t_start: float
    t_end: float


@dataclass(frozen=True)
class SweepResult:
    """Result of ``u0_sweep``: the ``segments`` in run order (up, then down), and per
    direction the time series ``time`` (s), ``hip_x`` (m) and ``u0`` sampled every
    ``sample_interval`` s (dict keys ``"up"``, ``"down"``)."""

    segments: tuple[Segment, ...]
    time: dict[str, np.ndarray]
    hip_x: dict[str, np.ndarray]
    u0: dict[str, np.ndarray]
    hold: float
    flight_min: float

    def branch(self, direction: str) -> tuple[Segment, ...]:
        """The segments of one direction (``"up"`` or ``"down"``) in run order."""
        return tuple(s for s in self.segments if s.direction == direction)

    def transition(self, direction: str, to: str = "run") -> float | None:
        """u0 of the first segment of ``direction`` whose gait is ``to`` after one that
        was not (e.g. the walk-to-run u0 on the way up: ``transition("up", "run")``,
        run-to-walk on the way down: ``transition("down", "walk")``); None if none."""
        segs = self.branch(direction)
        for prev, seg in zip(segs[:-1], segs[1:], strict=True):
            if seg.gait == to and prev.gait != to and prev.gait != "fall":
                return seg.u0
        return None


def _longest_run(mask: np.ndarray) -> int:
    """Length (samples) of the longest run of True in ``mask``."""
    if not mask.any():
        return 0
    padded = np.concatenate([[False], mask, [False]])
    edges = np.flatnonzero(np.diff(padded.astype(np.int8)))
    return int(np.max(edges[1::2] - edges[::2]))


def _debounced(mask: np.ndarray, min_len: int) -> np.ndarray:
    """``mask`` with its True runs shorter than ``min_len`` samples removed."""
    padded = np.concatenate([[False], mask, [False]])
    edges = np.flatnonzero(np.diff(padded.astype(np.int8)))
    out = np.zeros_like(mask)
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        if b - a >= min_len:
            out[a:b] = True
    return out


def _classify(u0: float, direction: str, t: np.ndarray, hip: np.ndarray, ankle_x: np.ndarray,
              contacts: np.ndarray, fell: bool, t_start: float, measure: float, min_speed: float,
              flight_min: float, min_stance: float) -> Segment:
    t_end = float(t[-1])
    w = t >= t_end - measure * (t_end - t_start)
    tw = t[w]
    span = max(float(tw[-1] - tw[0]), 1e-9)
    dt_s = float(np.median(np.diff(tw))) if len(tw) > 1 else 1.0
    speed = float((hip[w][-1] - hip[w][0]) / span)
    raw = contacts[w]
    # Strides start at right stance onsets; contacts shorter than min_stance (taps of a
    # swinging foot) do not start a stance.
    stance_r = _debounced(raw[:, 0], max(1, int(round(min_stance / dt_s))))
    onsets = np.flatnonzero(np.diff(stance_r.astype(np.int8)) > 0) + 1
    tds, xs = tw[onsets], ankle_x[w][onsets]
    airborne = ~raw[:, 0] & ~raw[:, 1]
    flights = [_longest_run(airborne[a:b]) * dt_s for a, b in zip(onsets[:-1], onsets[1:], strict=True)]
    flights_arr = np.asarray(flights)
    frac = float(np.mean(flights_arr > flight_min)) if len(flights_arr) else 0.0
    period = float(np.mean(np.diff(tds))) if len(tds) > 1 else float("nan")
    stride = float(np.mean(np.diff(xs))) if len(xs) > 1 else float("nan")
    if fell:
        gait = "fall"
    elif speed < min_speed or len(tds) < 2:
        gait = "stand"
    elif frac > 0.5:
        gait = "run"
    else:
        gait = "walk"
    return Segment(float(u0), direction, gait, speed, period, stride,
                   float(flights_arr.mean()) if len(flights_arr) else 0.0, frac,
                   float((raw[:, 0] & raw[:, 1]).mean()), float(t_start), t_end)


def u0_sweep(params: BipedParams = NOMINAL, u0_values: Sequence[float] = (4.5, 5.0, 5.5, 6.0, 6.5, 7.0),
             hold: float = 10.0, *, terrain: Terrain | None = None, measure: float = 0.5,
             dt: float = 1e-4, sample_interval: float = 1e-3, min_speed: float = 0.3,
             flight_min: float = 0.02, min_stance: float = 0.03, down: bool = True) -> SweepResult:
    """Sweep the tonic drive u0 up through ``u0_values`` and back down (module docstring).

    Args:
        params: the biped (its own ``u0`` is replaced by the sweep values).
        u0_values: drives, in increasing order, held ``hold`` s each.
        hold: time (s) at each value.
        terrain: ground (default flat).
        measure: fraction of each hold (its end) that is measured.
        dt: integration step (s).
        sample_interval: spacing (s) of the contact samples used to find flight phases.
        min_speed: slower than this (m/s) counts as standing.
        flight_min: a flight longer than this (s) in a stride makes it a running stride.
        min_stance: a contact shorter than this (s) (a tap of the swinging foot) does not
            start a stride.
        down: also ramp back down.

    Returns a ``SweepResult``. The down ramp starts from the state at the end of the
    highest value the up ramp survived and visits the values below it, highest first.
    """
    values = [float(u) for u in u0_values]
    if not values or any(b <= a for a, b in zip(values[:-1], values[1:], strict=True)):
        raise ValueError("u0_values must be a non-empty increasing sequence")
    if not 0.0 < measure <= 1.0 or hold <= 0.0:
        raise ValueError("need hold > 0 s and 0 < measure <= 1")
    batch = BipedBatch(params.with_(u0=values[0]), terrain if terrain is not None else Flat(), dt=dt)
    spr = max(1, int(round(sample_interval / dt)))
    n_rec = max(2, int(round(hold / (spr * dt))))
    segments: list[Segment] = []
    series: dict[str, list[np.ndarray]] = {}
    snapshot: tuple[np.ndarray, np.ndarray] | None = None
    t_now = 0.0

    def run(u0: float, direction: str) -> Segment:
        nonlocal t_now
        batch.set_drive(u0=u0)
        rec = Recording(*batch.record_chunked(spr, n_rec, stop_when_done=False))
        t = t_now + np.arange(len(rec.state)) * spr * dt
        fell = bool(rec.fell[-1, 0] or rec.diverged[-1, 0])
        hip_x = rec.hip_x[:, 0]
        seg = _classify(u0, direction, t, hip_x, rec.ankle_x_right[:, 0], rec.contacts[:, :, 0], fell, t_now,
                        measure, min_speed, flight_min, min_stance)
        keep = slice(0, None, max(1, int(round(0.01 / (spr * dt)))))
        series.setdefault(direction, []).append(np.stack([t[keep], hip_x[keep],
                                                          np.full(len(t[keep]), u0)]))
        t_now = float(t[-1])
        return seg

    top = -1
    for k, u0 in enumerate(values):
        seg = run(u0, "up")
        segments.append(seg)
        if seg.gait == "fall":
            break
        snapshot, top = batch.dynamics(), k
    if down and snapshot is not None and top > 0:
        batch.set_dynamics(snapshot)
        t_now = segments[top].t_end
        for u0 in reversed(values[:top]):
            seg = run(u0, "down")
            segments.append(seg)
            if seg.gait == "fall":
                break
    stacked = {d: np.concatenate(v, axis=1) for d, v in series.items()}
    # Each hold's first sample repeats the previous hold's last one: keep one of them.
    stacked = {d: s[:, np.concatenate([[True], np.diff(s[0]) > 0])] for d, s in stacked.items()}
    return SweepResult(tuple(segments), {d: s[0] for d, s in stacked.items()},
                       {d: s[1] for d, s in stacked.items()}, {d: s[2] for d, s in stacked.items()},
                       float(hold), float(flight_min))
