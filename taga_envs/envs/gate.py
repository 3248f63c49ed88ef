"""``PhaseGate``: when a pair's learned residual starts acting (``residual_gate="phase"``).

Equation (5) locks most pairs on its own; a residual that acts while it converges moves
the gait and, measured, locks a few ms to a stride later (docs/rationale/pair-coordinator.md). The
phase gate keeps each pair on equation (5) alone, bit for bit, until the pair's phase
difference says that equation (5) has done what it can:

* *in band*: the mean |dphi| over the last stride is at most ``GATE_BAND`` (the pair is
  locked, or passing through 0 on its way to a steady error), or
* *stalled*: from ``delay`` s after the interaction starts, one stride of equation (5)
  shrank that mean by less than ``GATE_PROGRESS`` of itself (it settles at an error,
  creeps towards 0, or drifts away), and the mean is at most ``GATE_STALL_MAX``. The
  delay and that bound let the slow start from anti-phase pass, where the pair leaves the
  unstable 0.5 slowly: no progress there is not equation (5) settling at an error.
* *settled*: the means of the last two strides are both within ``GATE_SETTLED`` (the
  benchmark's lock tolerance). From anti-phase, equation (5) creeps from 0.05 to 0.03
  over several strides, still shrinking by more than ``GATE_PROGRESS``; the pair is
  locked meanwhile, and what is left is its step lengths, which the residual settles.

The gate latches: once open, the residual acts until the episode ends.

``PhaseGate.slowing``: with the env's ``gate_slowing`` rate, an open gate also lowers both
hip drives together while the last stride's mean |dphi| is above ``GATE_BAND``, at up to
that rate (rate-action units, full from ``GATE_BAND + GATE_SETTLED`` on). A pair that
equation (5) leaves at a steady error (shorter legs past about x 0.965: 0.06-0.12 cycles)
locks when both bipeds walk slower, which a memoryless residual trained on fixed pairs does
not keep doing until the error is gone (docs/rationale/pair-coordinator.md, "gate_slowing").

``PhaseGate.adapt_gain``: with the env's ``gate_gain_rate``, an open gate also moves each
biped's sensory gain a2 (``GATE_GAIN``, the contralateral thigh's feedback onto the hip
oscillators) by a factor, against its phase lead: d(factor)/dt = -rate * dphi, dphi the
partner's lag behind the biped (cycles), the factor kept within 1 +- ``GATE_GAIN_LIMIT``.
A lower a2 lengthens a biped's free stride period and a higher one shortens it, at every
hip drive, so the leader slows its rhythm and the follower quickens its own until the
steady phase error is gone. The hip drives alone cannot do that: at equal speed, the free
periods of shorter legs than about x 0.958 stay further apart than the pulses pull
together (docs/rationale/pair-coordinator.md, "gate_gain_rate"). Every row is a pair; the arithmetic of
one row does not depend on the others, so one env (one row) and the batched adapter (K
rows) give the same bits. With the env's ``gate_gain_proportional`` the factor each biped
walks with is that integral minus the proportional part times dphi (within the same
bound): without it the integral winds up while the pulses close a large error behind an
early gate, and the phase overshoots to the other side (docs/rationale/pair-coordinator.md,
"gate_gain_proportional").

``PhaseGate.stiffened``: with the env's ``gate_distance_gain``, an open gate also adds that
many times equation (5)'s hip-distance term (c1 dx / tau0) to each biped's rate action.
Equation (5)'s own loop (c1 = 0.5) closes the hip distance an anti-phase start leaves
(0.2-0.3 m at a lock at 15-19 s) over some 15 s, the last centimetres still moving when the
benchmark reads the step lengths at 40 s; once the phase is the gate's, the stiffer loop
closes it in time (docs/rationale/pair-coordinator.md, "gate_distance_gain").
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..model.params import NOMINAL_STRIDE_PERIOD
from ..validation import show

RESIDUAL_GATES = ("time", "phase")
"""``residual_gate`` values: ``time`` (the residual acts from ``residual_delay`` s after the
interaction starts) and ``phase`` (``PhaseGate``)."""
GATE_BAND = 0.03
"""Stride-mean |dphi| (cycles) at or below which the gate opens: inside the benchmark's
lock tolerance (0.05), with margin."""
GATE_PROGRESS = 0.06
"""Smallest shrink of the stride-mean |dphi| per stride (a fraction of it) that still
counts as equation (5) converging. From anti-phase, equation (5) often creeps from about
0.2 to 0.05 cycles at 5-8 % a stride for 10 s or more (a lock at 18-29 s, the step lengths
still settling at 40 s); at 0.06 that creep is a stall, and the rules behind the open gate
close it, where 0.03 would count it as progress and leave the pair to equation (5)
(docs/rationale/pair-coordinator.md, "GATE_PROGRESS")."""
GATE_STALL_MAX = 0.4
"""Stride-mean |dphi| (cycles) above which no progress does not count as a stall: the pair
is still near anti-phase (0.5), which it leaves slowly."""
GATE_SETTLED = 0.05
"""Stride-mean |dphi| (cycles) that two strides in a row at or below open the gate: the
benchmark's lock tolerance."""
GATE_GAIN_PROPORTIONAL_MAX = 5.0
"""Largest ``gate_gain_proportional`` (per cycle): at 0.04 cycles it moves the factor by its
whole bound."""
GATE_DISTANCE_GAIN_MAX = 10.0
"""Largest ``gate_distance_gain``: equation (5)'s hip-distance term counts at most 11 times
behind the open gate."""
GATE_STIFF_FULL = 0.02
"""Stride-mean |dphi| (cycles) at or below which ``gate_distance_gain`` acts in full; it fades
to nothing at ``GATE_SETTLED``. A stiffer distance loop moves the drives apart, which a
pair only just inside the lock tolerance (shorter legs held by the slowing and the gain
rule) answers by leaving it again for a few strides. Measured on 107 runs (20 of them
picked for it), a stride or more later than without the gain: 29 with no fade, 8 fading
from 0.03 to 0.08 cycles, 3 from 0.02 to 0.05."""
GATE_GAIN = 1
"""The sensory gain ``PhaseGate.adapt_gain`` scales: a2 (index into a1..a8)."""
GATE_GAIN_LIMIT = 0.2
"""Largest departure of that gain's factor from 1. a2 x 0.85 already closes the period gap
of leg x 0.952 (``scripts/free_walk_curves.py --a2``); the bound keeps a pair that never
locks from walking on with an a2 far from its own (with a2 x 0.8 from the start, mass
x 1.12 and u0 + 0.35 walk no regular gait at any drive from -1.6 to 0, and mass x 1.12
none with x 1.2 either; it walks at every one of them with a2 as it is)."""


class PhaseGate:
    """The latched gate of K pairs (see the module docstring).

    Args:
        pairs: K.
        window: control steps in one stride (``stride_window``).
        delay: s after the interaction starts before a stall may open the gate.
    """

    def __init__(self, pairs: int, window: int, delay: float) -> None:
        self.window = int(window)
        self.delay = float(delay)
        # (K, 2 window) |dphi| samples, oldest first; a row is summed along its own length,
        # so that a pair's sums do not depend on how many pairs there are.
        self.history = np.zeros((pairs, 2 * self.window))
        self.samples = np.zeros(pairs, np.int64)
        self.open = np.zeros(pairs, bool)
        self.gain = np.ones((pairs, 2))  # each biped's integral factor on a2 (partners in columns)
        self.factor = self.gain.copy()  # the factor each biped walks with: integral and proportional part

    def restart(self, pairs: np.ndarray | slice = slice(None)) -> None:
        """Close the gate of ``pairs`` (indices or a slice), forget their history and set
        their gain factors back to 1."""
        self.history[pairs] = 0.0
        self.samples[pairs] = 0
        self.open[pairs] = False
        self.gain[pairs] = 1.0
        self.factor[pairs] = 1.0

    def update(self, abs_dphi: np.ndarray, since_interaction: np.ndarray) -> np.ndarray:
        """Record each pair's ``abs_dphi`` (``(K,)`` cycles, after a control step) at
        ``since_interaction`` (``(K,)`` s; negative before the interaction, which records
        nothing); returns the ``(K,)`` gate, open from the next step on."""
        on = since_interaction >= -1e-9
        history = self.history
        history[:, :-1] = history[:, 1:]
        history[:, -1] = abs_dphi
        self.samples = np.where(on, self.samples + 1, 0)
        w = self.window
        now = self.last_stride_mean()
        before = history[:, :w].sum(axis=1) / w
        in_band = (self.samples >= w) & (now <= GATE_BAND)
        two = self.samples >= 2 * w
        stalled = (two & (since_interaction >= self.delay - 1e-9) & (now > (1.0 - GATE_PROGRESS) * before)
                   & (now <= GATE_STALL_MAX))
        settled = two & (now <= GATE_SETTLED) & (before <= GATE_SETTLED)
        self.open |= in_band | stalled | settled
        return self.open

    def last_stride_mean(self) -> np.ndarray:
        """``(K,)`` each pair's mean |dphi| over the last stride of samples (cycles)."""
        return self.history[:, self.window:].sum(axis=1) / self.window

    def slowing(self, rate: float) -> np.ndarray:
        """``(K,)`` the common rate action (<= 0) each pair's drives get on top of the residual
        at the next step: ``-rate * clip((now - GATE_BAND) / GATE_SETTLED, 0, 1)`` where the
        gate is open, ``now`` the ``last_stride_mean``; 0 elsewhere."""
        ramp = np.clip((self.last_stride_mean() - GATE_BAND) / GATE_SETTLED, 0.0, 1.0)
        return np.where(self.open, -float(rate) * ramp, 0.0)

    def slowed(self, action: np.ndarray, rate: float) -> np.ndarray:
        """The ``(2K,)`` ``action`` (partners in rows 2k, 2k + 1) with each pair's ``slowing``
        added to both partners; ``action`` itself for a ``rate`` of 0."""
        return action + np.repeat(self.slowing(rate), 2) if rate > 0.0 else action

    def stiffened(self, action: np.ndarray, gain: float, distance: np.ndarray) -> np.ndarray:
        """The ``(2K,)`` ``action`` plus ``gain * ramp * distance`` on the rows of pairs whose
        gate is open, ``distance`` ``(2K,)`` equation (5)'s hip-distance term as a rate action
        (``envs.pair.distance_action``) and ``ramp = clip((GATE_SETTLED - now) / (GATE_SETTLED
        - GATE_STIFF_FULL), 0, 1)``, ``now`` the ``last_stride_mean``: full at and below
        ``GATE_STIFF_FULL``, none from the lock tolerance on, so that a pair still closing its
        phase error keeps equation (5)'s own distance loop. ``action`` itself for a ``gain``
        of 0."""
        if gain <= 0.0:
            return action
        ramp = np.clip((GATE_SETTLED - self.last_stride_mean()) / (GATE_SETTLED - GATE_STIFF_FULL), 0.0, 1.0)
        return action + np.repeat(np.where(self.open, float(gain) * ramp, 0.0), 2) * distance

    def adapt_gain(self, rate: float, dphi: np.ndarray, control_dt: float,
                   proportional: float = 0.0) -> np.ndarray:
        """Move the integral gain factors of the pairs whose gate is open by one control
        step of ``control_dt`` s: ``gain - rate * dphi * control_dt``, clipped to 1 +-
        ``GATE_GAIN_LIMIT``; ``dphi`` ``(2K,)`` each partner's lag behind its biped (cycles,
        ``pair_phase_difference``). Returns the ``(2K,)`` factors to walk with: the
        integral, minus ``proportional * dphi`` where the gate is open (clipped the same
        way) if ``proportional`` is above 0."""
        lag = np.asarray(dphi, np.float64).reshape(-1, 2)
        low, high = 1.0 - GATE_GAIN_LIMIT, 1.0 + GATE_GAIN_LIMIT
        moved = np.clip(self.gain - float(rate) * lag * control_dt, low, high)
        self.gain = np.where(self.open[:, None], moved, self.gain)
        if proportional > 0.0:
            pushed = np.clip(self.gain - float(proportional) * lag, low, high)
            self.factor = np.where(self.open[:, None], pushed, self.gain)
        else:
            self.factor = self.gain.copy()
        return self.factor.reshape(-1)

    def get_state(self) -> dict[str, np.ndarray]:
        """Copies of the history, sample counts, gates, integral gain factors and walked factors."""
        return {"history": self.history.copy(), "samples": self.samples.copy(), "open": self.open.copy(),
                "gain": self.gain.copy(), "factor": self.factor.copy()}

    def set_state(self, state: dict[str, np.ndarray]) -> None:
        """Restore ``get_state``'s copies (checked first: a refused state changes nothing)."""
        self.history, self.samples, self.open, self.gain, self.factor = self.check_state(state)

    def check_state(self, state: Any) -> tuple[np.ndarray, ...]:
        """``get_state``'s history, samples, gates, gain factors and walked factors as fresh
        arrays, or a ``ValueError`` naming the bad entry (a finite float history,
        non-negative int samples, bool gates, factors within 1 +- ``GATE_GAIN_LIMIT``, each
        of this gate's shape)."""
        keys = {"history", "samples", "open", "gain", "factor"}
        if not isinstance(state, Mapping) or set(state) != keys:
            raise ValueError(f"gate state must be a dict of history, samples, open, gain and factor, "
                             f"got {show(state)}")
        out = []
        for key, mine, kinds in (("history", self.history, "f"), ("samples", self.samples, "iu"),
                                 ("open", self.open, "b"), ("gain", self.gain, "f"),
                                 ("factor", self.factor, "f")):
            value = state[key]
            ok = isinstance(value, np.ndarray) and value.dtype.kind in kinds and value.shape == mine.shape
            if not ok:
                raise ValueError(f"gate {key} must be a {mine.dtype} array of shape {mine.shape}, "
                                 f"got {show(value)}")
            out.append(value.astype(mine.dtype))  # a copy: the snapshot stays the caller's
        history, samples, gates, gain, factor = out
        if not np.isfinite(history).all() or (samples < 0).any():
            raise ValueError("gate history must be finite and gate samples >= 0")
        for name, value in (("gain", gain), ("factor", factor)):
            if not (np.abs(value - 1.0) <= GATE_GAIN_LIMIT + 1e-12).all():
                raise ValueError(f"gate {name} must lie within 1 +- {GATE_GAIN_LIMIT}, got {show(value)}")
        return history, samples, gates, gain, factor


def stride_window(control_dt: float) -> int:
    """Control steps of ``control_dt`` s in one nominal stride (``NOMINAL_STRIDE_PERIOD``)."""
    return max(1, int(round(NOMINAL_STRIDE_PERIOD / control_dt)))


__all__ = ["GATE_BAND", "GATE_DISTANCE_GAIN_MAX", "GATE_GAIN", "GATE_GAIN_LIMIT",
           "GATE_GAIN_PROPORTIONAL_MAX", "GATE_PROGRESS", "GATE_SETTLED", "GATE_STALL_MAX", "GATE_STIFF_FULL",
           "RESIDUAL_GATES", "PhaseGate", "stride_window"]
