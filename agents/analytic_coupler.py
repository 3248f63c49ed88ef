"""Equation (5) of the seed paper as a policy for ``taga_pair_v0``, and its baselines.

The seed paper (section 4.2) couples two bipeds of slightly different character through
their higher centers: each integrates the other's position and speed difference into
its hip drive,

    tau0 d(u0_hip_i)/dt = c1 (x_j - x_i) + c2 (x_j' - x_i'),        (5)

x the hip x (m), on top of the touchdown pulses of section 4.1. In ``taga_pair_v0`` with
``action_mode="rate"`` the action *is* d(u0_hip)/dt (times ``RATE_SCALE``), so equation
(5) is a stateless function of the observation (obs 62 = x_j - x_i, obs 63 = x_j' - x_i'),
acting through exactly the interface a learned policy uses.

Chosen constants (the papers give none): tau0 = 1.0 s, c1 = 0.5 /m, c2 = 2.0 s/m
(``TAU0``, ``C1``, ``C2``), rate limited to |du0_hip/dt| <= 0.5 /s (``RATE_SCALE``) by the
action bound; the touchdown pulse -0.75 for 0.4 s into the other biped's same-side hip
flexor (``PULSE_AMPLITUDE``, ``PULSE_DURATION``); the claim parameters ``CORRECTED_1991``.
How they were chosen, and what they give: ``docs/rationale/pair-coupling.md``.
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
