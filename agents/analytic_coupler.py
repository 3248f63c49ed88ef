"""Equation (5) of the seed paper as a policy for ``taga_pair_v0``, and its baselines.

The seed paper (section 4.2) couples two bipeds of slightly different character through
their higher centers: each integrates the other's position and speed difference into
its hip drive,

    tau0 d(u0_hip_i)/dt = c1 (x_j - x_i) + c2 (x_j' - x_i'),        (5)

x the hip x (m), on top of the touchdown pulses of section 4.1. In ``taga_pair_v0`` with
``action_mode="rate"`` the action *is* d(u0_hip)/dt (times ``RATE_SCALE``), so equation
(5) is a stateless function of the observation (obs 62 = x_j - x_i, obs 63 = x_j' - x_i'),
acting through exactly the interface a learned policy uses.

Chosen constants (the papers give none; spec ``taga-model.md`` section 7) -- measured
with ``CLAIM_PARAMS = CORRECTED_1991``, flat ground, dt = 1e-4 s (the pair env's dt was
1e-4 then; it is 2e-4 s now, as ``TagaBiped-v0``, and ``tests/test_pair.py`` checks the
claims there):

* **Pulse: -0.75 for 0.4 s** (issue 14; before: -1.0 for 0.3 s) into the other biped's
  same-side hip flexor (``taga_envs.envs.pair.PULSE_AMPLITUDE``, ``PULSE_DURATION``),
  chosen from the pulse map ``taga-envs reproduce fig7map`` (``analysis.pulsemap``, the
  pair env's engine, dt 2e-4, starts 0.1-0.5 cycles apart, 40 s coupled): it is inside
  the region where in-phase is the only stable relation for both ``NOMINAL`` (the env's
  default params) and ``CORRECTED_1991``, whereas -1.0 for 0.3 s leaves anti-phase
  stable for ``NOMINAL`` (starts 0.48 and 0.5 stay there). The pulses are sent from 3 s
  after the later biped started (``INTERACTION_START``: pulses during the first two strides made
  the later biped fall for every pulse tried). Sweep, ``PairBatch`` of up to 36 pairs,
  identical bipeds: phase difference (cycles) 10 s / 30 s / 58 s after a start 0.3
  apart, and where starts 0.45-0.5 apart end:

  =====================  ========================  ===============================
  pulse                  from 0.3                  from 0.45 .. 0.5
  =====================  ========================  ===============================
  -1.5 for 0.1 s         0.115 / 0.089 / 0.067     (the spec's workshop: 0.11, creep)
  -2.0 for 0.1 s         0.112 / 0.082 / 0.060
  -2.5 for 0.1 s         a biped falls
  -1.0 .. -2.0, 0.15 s   0.10-0.11 / 0.05-0.07     locks at 0.44-0.46 (near anti-phase)
  -1.0 .. -2.0, 0.2 s    0.07-0.10 / 0.02-0.04     locks at 0.46-0.48
  -0.75 for 0.25 s       0.084 / 0.018 / 0.003     stays at 0.49-0.50
  -0.5 for 0.3 s         0.095 / 0.007 / 0.000     -> 0 (0.001 at 58 s)
  -0.75 for 0.3 s        0.062 / 0.002 / 0.000     -> 0
  **-1.0 for 0.3 s**     0.045 / 0.001 / 0.000     -> 0 (0.017 at 20 s from 0.5)
  -0.75 for 0.35 s       0.055 / 0.000 / 0.000     -> 0
  =====================  ========================  ===============================

  Short pulses reproduce the spec's workshop runs (a fast fall to ~0.11, then a slow
  creep) but leave a second stable relation near anti-phase; 0.3 s pulses make in-phase
  walking the only stable relation for ``CORRECTED_1991`` (claim 6, the seed's Fig. 7B)
  and lock within ~15 s from either side. Without pulses the difference stays where it
  started. (This table and the equation (5) checks below were measured with the earlier
  -1.0 for 0.3 s pulse.)

* **Equation (5): tau0 = 1.0 s, c1 = 0.5 /m, c2 = 2.0 s/m**, rate limited to
  |du0_hip/dt| <= 0.5 /s by the action bound, u0_hip within +-1. Linearised, with
  k = d(speed)/d(u0_hip) ~= 0.11 m/s (measured: u0_hip +-0.2 -> +-0.022 m/s), the hip
  distance d obeys d'' + (2 k c2 / tau0) d' + (2 k c1 / tau0) d = 0: a period of ~19 s,
  damping ratio ~0.7, no steady-state distance (the c1 term integrates it). Checked over
  6 characters x 2 start phases (0.3, -0.45) x (c1, c2) in {(0.3, 1), (0.5, 2)} x rate
  limits {0.25, 0.5} /s for 90 s: no falls. (With the coupler acting from t = 0,
  before the interaction waited for the start transient, u0 + 0.3 and c1 = 1, c2 = 0.5
  made a biped fall.) End of those runs, phase difference / stride-length difference /
  hip distance:

  ======================================  ==========================================
  biped_1 character                       result (pulse + equation (5), 90 s)
  ======================================  ==========================================
  u0 + 0.15 (the env default)             -0.004 / <= 0.01 % / < 0.01 m
  u0 + 0.3, u0 - 0.3                      -+0.009 / <= 0.01 % / < 0.01 m
  legs x 1.03, masses x 1.1, x 0.9        +-0.04 .. 0.06 / <= 0.01 % / 0.1-0.2 m, bounded
  ======================================  ==========================================

Through the env (``make_contender``, ``taga_envs.analysis.sync``, 60 s, seed 0), default
character (u0 + 0.15):

======================  ============================================================
contender               result
======================  ============================================================
no_coupling             phase -0.03 -> -0.17, distance 0.20 / 0.34 / 0.73 m at 20 / 30 /
                        58 s (linear, 1.4 cm/s), strides 0.62 % apart
pulse_only              phase locks at -0.013, strides still 0.78 % apart, distance
                        0.62 m at 58 s and growing
pulse+eq5, offset 0.3   |dphi| < 0.05 from 8.9 s, < 0.02 from 11.1 s; steady -0.0045;
                        strides 0.006 % apart; |distance| < 0.003 m after 30 s
pulse+eq5, offset -0.3  lock 10.0 s (0.05) / 12.2 s (0.02); steady -0.0044; 0.004 %
======================  ============================================================

Identical bipeds, pulse_only: from +0.3 -> 0.127 / 0.045 / 0.013 / 0.005 at 5 / 10 / 15 /
20 s, |dphi| < 0.05 from 10.0 s; from -0.3 the mirror image; from 0.5 -> 0.160 / 0.058 /
0.017 at 10 / 15 / 20 s. no_coupling: 0.300 -> 0.301 over 60 s.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from taga_envs.envs.pair import (
    AGENTS,
    DV_INDEX,
    DX_INDEX,
    PULSE_AMPLITUDE,
    PULSE_DURATION,
    RATE_SCALE,
    equation5_action,
)
from taga_envs.envs.pair import EQ5_C1 as C1
from taga_envs.envs.pair import EQ5_C2 as C2
from taga_envs.envs.pair import EQ5_TAU0 as TAU0
from taga_envs.model import CORRECTED_1991, BipedParams

CLAIM_PARAMS: BipedParams = CORRECTED_1991
"""Parameter set of the claim 6 / 7 experiments and tests (never changes, unlike NOMINAL)."""

Observations = Mapping[str, np.ndarray]
Actions = dict[str, np.ndarray]


class _ConstantPolicy:
    """Zero action for every agent present (u0_hip stays 0 in ``rate`` mode)."""

    env_kwargs: dict[str, Any] = {}

    def act(self, observations: Observations) -> Actions:
        """``{agent: zeros(1)}`` for every agent in ``observations``."""
        return {agent: np.zeros(1, np.float32) for agent in observations}

    __call__ = act


class NoCoupling(_ConstantPolicy):
    """Baseline: no interaction at all (use with ``pulse=False``, see ``env_kwargs``)."""

    env_kwargs = {"pulse": False}


class PulseOnly(_ConstantPolicy):
    """Baseline: touchdown pulses only, the higher center keeps u0_hip = 0."""

    env_kwargs = {"pulse": True}


class AnalyticCoupler:
    """Equation (5): ``tau0 du0_hip/dt = c1 (x_other - x_self) + c2 (v_other - v_self)``.

    Reads dx (m) and dv (m/s) from each agent's observation (indices 62, 63) and returns
    the ``action_mode="rate"`` action a = du0_hip/dt / ``rate_scale``, clipped to [-1, 1]
    (so |du0_hip/dt| <= rate_scale, 0.5 /s by default). Stateless: the env integrates.

    Args:
        tau0: time constant (s), > 0.
        c1: position gain (1/m).
        c2: speed gain (s/m).
        rate_scale: the env's ``RATE_SCALE`` (1/s).
    """

    env_kwargs = {"pulse": True, "higher_center": True, "action_mode": "rate"}

    def __init__(self, tau0: float = TAU0, c1: float = C1, c2: float = C2,
                 rate_scale: float = RATE_SCALE) -> None:
        for name, value in (("tau0", tau0), ("c1", c1), ("c2", c2), ("rate_scale", rate_scale)):
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"{name} must be a finite number, got {value!r}")
        if tau0 <= 0 or rate_scale <= 0:
            raise ValueError("tau0 and rate_scale must be > 0")
        self.tau0, self.c1, self.c2, self.rate_scale = float(tau0), float(c1), float(c2), float(rate_scale)

    def rate(self, dx: float, dv: float) -> float:
        """du0_hip/dt (1/s) of equation (5) for a distance ``dx`` (m), speed difference ``dv`` (m/s)."""
        return (self.c1 * dx + self.c2 * dv) / self.tau0

    def act(self, observations: Observations) -> Actions:
        """``{agent: action (1,) float32}`` for every agent in ``observations``."""
        out: Actions = {}
        for agent, obs in observations.items():
            o = np.asarray(obs, dtype=np.float64)
            a = equation5_action(o[DX_INDEX], o[DV_INDEX], self.tau0, self.c1, self.c2, self.rate_scale)
            out[agent] = np.array([a], np.float32)
        return out

    __call__ = act

    def __repr__(self) -> str:
        return f"AnalyticCoupler(tau0={self.tau0}, c1={self.c1}, c2={self.c2})"


CONTENDERS = ("no_coupling", "pulse_only", "eq5_only", "pulse+eq5")


def make_contender(name: str) -> tuple[dict[str, Any], Any]:
    """``(env_kwargs, policy)`` for one of ``CONTENDERS``.

    ``env_kwargs`` (for ``pair_v0.parallel_env(**env_kwargs, **yours)``) fix the claim
    parameter set (``CLAIM_PARAMS``), the chosen pulse and the rate action mode;
    ``policy.act(observations) -> actions`` drives both agents.

    * ``no_coupling``: no pulse, zero action (the bipeds walk independently).
    * ``pulse_only``: the touchdown pulses, zero action (claim 6).
    * ``eq5_only``: equation (5) without pulses.
    * ``pulse+eq5``: pulses and equation (5) (claim 7, the seed's Fig. 8B).
    """
    base: dict[str, Any] = {"params": CLAIM_PARAMS, "pulse_amplitude": PULSE_AMPLITUDE,
                            "pulse_duration": PULSE_DURATION, "action_mode": "rate",
                            "higher_center": True}
    if name == "no_coupling":
        policy: Any = NoCoupling()
    elif name == "pulse_only":
        policy = PulseOnly()
    elif name == "eq5_only":
        return {**base, "pulse": False}, AnalyticCoupler()
    elif name == "pulse+eq5":
        policy = AnalyticCoupler()
    else:
        raise ValueError(f"name must be one of {CONTENDERS}, got {name!r}")
    return {**base, **policy.env_kwargs}, policy


__all__ = ["AGENTS", "C1", "C2", "CLAIM_PARAMS", "CONTENDERS", "TAU0", "AnalyticCoupler", "NoCoupling",
           "PulseOnly", "make_contender"]
