"""Which phase relations of two identical, mutually pulsing bipeds are stable, over a grid
of pulses (the seed paper's Fig. 7 claim, "the in-phase relationship is the only stable
state", checked pulse by pulse).

The measurement runs the pair env's own engine (``PairBatch``: touchdown pulses switched
at 2 ms chunk boundaries, biped 1 held at the initial condition for ``start`` of the
steady stride period to start it ``start`` cycles behind, pulses from ``interaction_start`` s after the later
start, exactly as ``taga_pair_v0``). Every candidate pulse x every start difference is
one pair of one ``PairBatch``, so a whole map is one batched run.

From each pair's right touchdowns the phase difference per stride (cycles, biped 1's lag,
wrapped to [-0.5, 0.5); ``analysis.sync.phase_difference``) is measured; its mean over
the last ``FINAL_STRIDES`` strides is where the run ended, and it *settled* if that
mean moved less than ``SETTLE_TOL`` over the ``SETTLE_STRIDES`` strides before. The
equilibria of one pulse (``equilibria``):

* **stable**: the places settled runs end at (runs within ``CLUSTER_TOL`` of each other
  form one equilibrium; its ``basin`` lists the starts that end there);
* **unstable**: between two neighbouring starts that end at different stable places
  (reported at the midpoint of the two starts), and in-phase (0) / anti-phase (0.5),
  which are equilibria of two identical bipeds by symmetry, where no run ends there.

By the symmetry of identical bipeds a start -d behaves as the mirror of +d, so the
starts are taken in (0, 0.5].
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..model import BipedParams, Flat
from ..model.group import CHUNK_DT, INTERACTION_START, PairBatch
from .phase import wrap_phase
from .ptc import steady_reference

TARGETS = ("both", "right")
"""Where a touchdown's pulse goes. ``"both"``: a right (left) touchdown pulses the other
biped's right (left) hip flexor (the pair env, the same-side scheme of docs/model.md); ``"right"``:
only right touchdowns send a pulse, into the right hip flexor (the seed's Fig. 7A pulse)."""
FINAL_STRIDES = 3
SETTLE_STRIDES = 5
SETTLE_TOL = 0.01
"""cycles: a run whose final phase difference moved more than this over the last
``SETTLE_STRIDES`` strides has not settled (it is still drifting)."""
CLUSTER_TOL = 0.05
"""cycles: settled runs closer than this end at the same equilibrium."""
IN_PHASE_TOL = 0.05
"""cycles: an equilibrium within this of 0 is in-phase, within this of 0.5 anti-phase."""
DEFAULT_STARTS = (0.1, 0.2, 0.3, 0.4, 0.45, 0.48, 0.5)


@dataclass(frozen=True)
class PulseRuns:
    """Result of ``run_pulse_grid``: for P pulses x S starts, ``initial`` and ``final``
    phase difference (cycles, biped 1's lag), ``settled``, ``fell`` ``(P, S)``; the
    per-stride ``traces`` ``[p][s] -> (times (s), dphi (cycles))``."""

    amplitudes: np.ndarray
    durations: np.ndarray
    targets: tuple[str, ...]
    starts: np.ndarray
    initial: np.ndarray
    final: np.ndarray
    settled: np.ndarray
    fell: np.ndarray
    traces: list[list[tuple[np.ndarray, np.ndarray]]] = field(repr=False)


def _amplitude_sides(amplitude: float, target: str) -> tuple[float, float]:
    if target == "both":
        return amplitude, amplitude
    if target == "right":
        return amplitude, 0.0
    raise ValueError(f"target must be one of {TARGETS}, got {target!r}")


def stride_phase_difference(right0: np.ndarray, right1: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(times (s), dphi (cycles))``: at each right touchdown t0 of biped 0 followed by
    another, (t1 - t0) / period wrapped to [-0.5, 0.5), t1 biped 1's nearest right
    touchdown (the rule of ``analysis.sync.phase_difference``)."""
    if len(right0) < 2 or len(right1) < 1:
        return np.zeros(0), np.zeros(0)
    t0, periods = right0[:-1], np.diff(right0)
    nearest = right1[np.argmin(np.abs(right1[None, :] - t0[:, None]), axis=1)]
    return t0, wrap_phase((nearest - t0) / periods)


def run_pulse_grid(params: BipedParams, amplitudes: Sequence[float], durations: Sequence[float],
                   targets: Sequence[str], starts: Sequence[float] = DEFAULT_STARTS, *,
                   coupled: float = 40.0, dt: float = 2e-4,
                   interaction_start: float = INTERACTION_START) -> PulseRuns:
    """Run every pulse ``(amplitudes[p], durations[p], targets[p])`` from every start
    difference in one ``PairBatch`` of ``P * S`` identical pairs.

    Args:
        params: both bipeds.
        amplitudes, durations, targets: the P pulses (input added to the hip flexor; s;
            ``TARGETS``).
        starts: S start differences (cycles; biped 1 starts this much later).
        coupled: simulated time (s) with pulses on, after the interaction starts.
        dt: RK4 step (s).
        interaction_start: s after the later start before pulses are sent.
    """
    amps = np.asarray(amplitudes, np.float64)
    durs = np.asarray(durations, np.float64)
    targets = tuple(targets)
    starts_arr = np.asarray(starts, np.float64)
    n_p, n_s = len(amps), len(starts_arr)
    if not (len(durs) == len(targets) == n_p) or n_p == 0 or n_s == 0:
        raise ValueError("amplitudes, durations and targets need one entry per pulse, starts >= 1 entry")
    if np.any((starts_arr <= 0.0) | (starts_arr > 0.5)):
        raise ValueError("starts must lie in (0, 0.5] cycles")
    n_pairs = n_p * n_s
    sides = np.array([_amplitude_sides(a, t) for a, t in zip(amps, targets, strict=True)])
    pulse = np.repeat(np.repeat(sides, n_s, axis=0), 2, axis=0)  # (2 P S, 2)
    duration = np.repeat(np.repeat(durs, n_s), 2)
    # The hold is ``start`` of the biped's own steady stride period, so that the phase
    # difference the pulses meet is ``start`` (the env's phase_offset counts strides of
    # ``model.params.NOMINAL_STRIDE_PERIOD``).
    period = steady_reference(params, dt=dt).period
    hold_chunks = np.round(starts_arr * period / CHUNK_DT).astype(np.int64)
    hold = np.zeros(2 * n_pairs, np.int64)
    hold[1::2] = np.tile(hold_chunks, n_p)
    # As in the env: both partners' pulses wait for interaction_start after the later start.
    pulse_start = interaction_start + np.repeat(hold[1::2], 2) * CHUNK_DT
    sim = PairBatch([params] * (2 * n_pairs), Flat(), dt=dt, pulse_amplitude=pulse,
                    pulse_duration=duration, pulse_start=pulse_start)
    sim.reset(hold=hold)
    total = int(hold_chunks.max()) + int(round((interaction_start + coupled) / CHUNK_DT))
    sim.advance(total)
    fell, diverged = sim.ended()
    down = (fell | diverged).reshape(n_pairs, 2).any(axis=1)
    initial = np.full(n_pairs, np.nan)
    final = np.full(n_pairs, np.nan)
    settled = np.zeros(n_pairs, bool)
    traces: list[tuple[np.ndarray, np.ndarray]] = []
    for k in range(n_pairs):
        times, dphi = stride_phase_difference(sim.touchdowns(2 * k)[:, 0], sim.touchdowns(2 * k + 1)[:, 0])
        traces.append((times, dphi))
        begin = pulse_start[2 * k]
        before = dphi[times < begin]
        if before.size:
            initial[k] = before[-1]
        if len(dphi) >= FINAL_STRIDES + SETTLE_STRIDES and not down[k]:
            end = _circular_mean(dphi[-FINAL_STRIDES:])
            earlier = _circular_mean(dphi[-FINAL_STRIDES - SETTLE_STRIDES:-SETTLE_STRIDES])
            final[k] = end
            settled[k] = abs(float(wrap_phase(end - earlier))) < SETTLE_TOL
    shape = (n_p, n_s)
    return PulseRuns(amps, durs, targets, starts_arr, initial.reshape(shape), final.reshape(shape),
                     settled.reshape(shape), down.reshape(shape),
                     [traces[p * n_s:(p + 1) * n_s] for p in range(n_p)])


def _circular_mean(dphi: np.ndarray) -> float:
    """Mean phase (cycles, wrapped to [-0.5, 0.5)) of phases that may straddle +-0.5."""
    angle = 2.0 * np.pi * np.asarray(dphi, np.float64)
    return float(wrap_phase(np.arctan2(np.sin(angle).mean(), np.cos(angle).mean()) / (2.0 * np.pi)))


def _circle_distance(a: float, b: float) -> float:
    return abs(float(wrap_phase(a - b)))


def equilibria(starts: np.ndarray, final: np.ndarray, settled: np.ndarray, fell: np.ndarray
               ) -> list[dict[str, Any]]:
    """The equilibria of one pulse (module docstring) from its runs ``(S,)``: a list of
    ``{"phase_difference": cycles in [-0.5, 0.5), "stable": bool, "basin": [starts]}``
    sorted by |phase difference| (``basin`` empty for unstable ones)."""
    order = np.argsort(starts)
    stable: list[dict[str, Any]] = []
    label = np.full(len(starts), -1)
    for j in order:
        if not settled[j] or fell[j]:
            continue
        for k, eq in enumerate(stable):
            if _circle_distance(eq["_members"][0], final[j]) < CLUSTER_TOL:
                eq["_members"].append(float(final[j]))
                eq["basin"].append(float(starts[j]))
                label[j] = k
                break
        else:
            label[j] = len(stable)
            stable.append({"_members": [float(final[j])], "basin": [float(starts[j])]})
    out: list[dict[str, Any]] = []
    for eq in stable:
        out.append({"phase_difference": round(_circular_mean(np.array(eq["_members"])), 4), "stable": True,
                     "basin": eq["basin"]})
    for a, b in zip(order[:-1], order[1:], strict=True):
        if label[a] >= 0 and label[b] >= 0 and label[a] != label[b]:
            out.append({"phase_difference": round(0.5 * float(starts[a] + starts[b]), 4), "stable": False,
                        "basin": []})
    for symmetric in (0.0, -0.5):
        if not any(_circle_distance(e["phase_difference"], symmetric) < IN_PHASE_TOL for e in out):
            out.append({"phase_difference": symmetric, "stable": False, "basin": []})
    return sorted(out, key=lambda e: abs(e["phase_difference"]))


def classify(eqs: Sequence[dict[str, Any]], settled: np.ndarray, fell: np.ndarray) -> str:
    """One word for a pulse: ``"fall"`` (a run fell), ``"unsettled"`` (a run still
    drifts), ``"in-phase only"``, ``"in- and anti-phase"`` (both stable, nothing else),
    ``"other"`` (a stable relation that is neither, or in-phase not stable)."""
    if np.any(fell):
        return "fall"
    if not np.all(settled):
        return "unsettled"
    stable = [e["phase_difference"] for e in eqs if e["stable"]]
    near_zero = [d for d in stable if abs(d) < IN_PHASE_TOL]
    near_half = [d for d in stable if abs(d) > 0.5 - IN_PHASE_TOL]
    if near_zero and len(stable) == 1:
        return "in-phase only"
    if near_zero and near_half and len(stable) == 2:
        return "in- and anti-phase"
    return "other"


PULSE_CLASSES = ("in-phase only", "in- and anti-phase", "other", "unsettled", "fall")


def pulse_map(params: BipedParams, amplitudes: Sequence[float], durations: Sequence[float],
              targets: Sequence[str] = TARGETS, starts: Sequence[float] = DEFAULT_STARTS, *,
              coupled: float = 40.0, dt: float = 2e-4) -> dict[str, Any]:
    """The grid ``targets x amplitudes x durations`` of pulses, all in one batched run:
    a JSON-friendly dict with ``cells`` (one per pulse: ``target``, ``amplitude``,
    ``duration`` (s), ``class`` (``classify``), ``equilibria`` (``equilibria``), and per
    start its ``initial`` / ``final`` phase difference, ``settled`` and ``fell``)."""
    grid = [(t, float(a), float(d)) for t in targets for a in amplitudes for d in durations]
    runs = run_pulse_grid(params, [g[1] for g in grid], [g[2] for g in grid], [g[0] for g in grid],
                          starts, coupled=coupled, dt=dt)
    cells = []
    for p, (target, amp, dur) in enumerate(grid):
        eqs = equilibria(runs.starts, runs.final[p], runs.settled[p], runs.fell[p])
        cells.append({
            "target": target, "amplitude": amp, "duration": dur,
            "class": classify(eqs, runs.settled[p], runs.fell[p]), "equilibria": eqs,
            "runs": [{"start": float(s), "initial": _rounded(runs.initial[p, j]),
                      "final": _rounded(runs.final[p, j]), "settled": bool(runs.settled[p, j]),
                      "fell": bool(runs.fell[p, j])} for j, s in enumerate(runs.starts)]})
    return {"amplitudes": [float(a) for a in amplitudes], "durations": [float(d) for d in durations],
            "targets": list(targets), "starts": [float(s) for s in starts], "coupled_s": float(coupled),
            "dt": float(dt), "interaction_start_s": INTERACTION_START, "cells": cells}


def _rounded(value: float) -> float | None:
    return None if not np.isfinite(value) else round(float(value), 4)


__all__ = ["PULSE_CLASSES", "TARGETS", "PulseRuns", "classify", "equilibria", "pulse_map",
           "run_pulse_grid", "stride_phase_difference"]
