"""Model parameters: frozen, validated dataclasses and the named presets.

Every value is in SI units (kg, m, s, N, N m, rad). Constructing a dataclass with a
non-physical value raises ``ValueError`` naming the field and the allowed range, so a
bad parameter never reaches the kernel.

Presets (docs/model.md):

* ``PAPER_1991``: the published values (ankle gains p_af = 100, p_ae = 75), with the
  reference drive u0 = 5.74 of the papers. With the consistent physics it does not walk
  steadily (docs/model.md); it is kept for comparison.
* ``CORRECTED_1991``: published values with the ankle gains that walk under the
  consistent physics (p_af = 73.5, p_ae = 52.2) and u0 = 5.74. Never changes.
* ``NOMINAL``: the project default, calibrated (see ``configs/calibration/nominal.json``):
  p_af 60.8, p_ae 89.5, u0 5.48 and a1-a8 scaled by 0.79-1.36; it walks at 1.26 m/s
  with a 1.18 s stride and meets the paper's push, slope and terrain claims.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields, replace
from typing import Any

from ..config import Config, ConfigError, build, nested, number
from ..validation import choice, real

DT_MAX = 2.0e-4
"""Largest stable RK4 step with the knee stop of docs/model.md (s)."""
DT_MAX_SEMI_IMPLICIT = 2.0e-3
"""Largest step of the semi-implicit integrator (s): the largest at which its gait stays
within 1 % (docs/model.md's rule) of the RK4 reference (dt 5e-5 s; 20 s on flat ground,
NOMINAL):

==========  ==========  ==============
dt (s)      period      stride length
==========  ==========  ==============
5e-4        -0.09 %     +0.16 %
1e-3        -0.12 %     +0.28 %
2e-3        -0.41 %     +0.75 %
3e-3        -0.48 %     +0.90 %
==========  ==========  ==============

It never diverged (up to 2e-2 s), but from 7e-3 s bipeds fall that walk at the
reference step. Every value divides the pair engine's 2 ms chunk. The figures for every
terrain, the push threshold and both integrators: ``results/integrator_accuracy.json``."""
INTEGRATORS = ("rk4", "semi_implicit")
"""The kernel's integrators: ``rk4`` (classic RK4, the reference: every figure of
docs/model.md) and ``semi_implicit`` (semi-implicit Euler with the stiff dampers
implicit; ``results/integrator_accuracy.json`` holds its accuracy against RK4)."""
_DT_MAX = {"rk4": DT_MAX, "semi_implicit": DT_MAX_SEMI_IMPLICIT}
DT_MIN = 1.0e-6
"""Smallest RK4 step (s): 1/100 of the reference step 1e-4 s, already far below the
integration error that matters, and the bound that keeps one second of simulated time
at 1e6 kernel steps (about a second of wall time for one biped)."""


def _positive(default: float) -> Any:
    """A strictly positive finite float field."""
    return number(0.0, low_open=True, default=default)


def _nonnegative(default: float) -> Any:
    """A finite float field >= 0."""
    return number(0.0, default=default)


def _finite(default: float) -> Any:
    """Any finite float field."""
    return number(default=default)


@dataclass(frozen=True)
class BodyParams(Config):
    """Masses (kg), lengths (m) and gravity (m/s^2) of docs/model.md."""

    hip_mass: float = _positive(48.0)  # M
    thigh_mass: float = _positive(7.0)  # m1
    shank_mass: float = _positive(4.0)  # m2
    thigh_length: float = _positive(0.5)  # l1
    shank_length: float = _positive(0.6)  # l2
    gravity: float = _positive(9.8)  # g

    @property
    def total_mass(self) -> float:
        """Hip plus two thighs plus two shanks (kg), summed in this order (the float sum
        the energy terms, the kernel's pulse and the cost of transport all use)."""
        return self.hip_mass + 2 * self.thigh_mass + 2 * self.shank_mass


@dataclass(frozen=True)
class JointParams(Config):
    """Passive joint torques (docs/model.md): hip/knee friction and the knee stop."""

    hip_damping: float = _nonnegative(10.0)  # b1, N m s (times |x5 - pi/2|)
    knee_damping: float = _nonnegative(10.0)  # b2, N m s
    knee_stop_stiffness: float = _nonnegative(10000.0)  # kk, N m / rad
    knee_stop_damping: float = _nonnegative(1000.0)  # bk, N m s / rad


@dataclass(frozen=True)
class GroundParams(Config):
    """Ground spring-damper (docs/model.md)."""

    stiffness: float = _nonnegative(10000.0)  # kg, N/m
    damping: float = _nonnegative(1000.0)  # bg, N s/m


@dataclass(frozen=True)
class NeuralParams(Config):
    """Matsuoka oscillator constants (docs/model.md). Time constants in s."""

    tau_hip: float = _positive(0.05)  # tau, neurons 1-4
    tau_adapt_hip: float = _positive(0.6)  # tau', neurons 1-4
    tau_distal: float = _positive(0.025)  # tau, neurons 5-12
    tau_adapt_distal: float = _positive(0.3)  # tau', neurons 5-12
    beta: float = _nonnegative(2.5)
    w_flexor_extensor: float = _finite(-2.0)  # within every oscillator
    w_left_right: float = _finite(-1.0)  # right hip <-> left hip
    w_hip_to_distal: float = _finite(-1.0)  # hip neurons -> same-side knee/ankle extensors


@dataclass(frozen=True)
class TorqueGains(Config):
    """Torque per unit neuron output (N m): flexor / extensor of hip, knee, ankle."""

    hip_flexor: float = _nonnegative(15.0)  # p_hf
    hip_extensor: float = _nonnegative(85.0)  # p_he
    knee_flexor: float = _nonnegative(15.0)  # p_kf
    knee_extensor: float = _nonnegative(15.0)  # p_ke
    ankle_flexor: float = _nonnegative(100.0)  # p_af
    ankle_extensor: float = _nonnegative(75.0)  # p_ae


def _gain(default: float) -> Any:
    """A feedback gain field, in [-100, 100] per rad."""
    return number(-100.0, 100.0, default=default)


@dataclass(frozen=True)
class FeedbackGains(Config):
    """Sensory feedback gains a1..a8 (docs/model.md), dimensionless per rad."""

    a1: float = _gain(1.5)
    a2: float = _gain(1.0)
    a3: float = _gain(1.5)
    a4: float = _gain(1.5)
    a5: float = _gain(3.0)
    a6: float = _gain(1.5)
    a7: float = _gain(3.0)
    a8: float = _gain(1.5)

    def as_tuple(self) -> tuple[float, ...]:
        return tuple(getattr(self, f.name) for f in fields(self))

    def scaled(self, factors: Any) -> FeedbackGains:
        """Gains multiplied element-wise by 8 factors."""
        values = [g * float(f) for g, f in zip(self.as_tuple(), factors, strict=True)]
        return FeedbackGains(*values)


@dataclass(frozen=True)
class BipedParams(Config):
    """Everything that defines one biped, plus the tonic drive u0 of the higher center."""

    body: BodyParams = nested(BodyParams)
    joints: JointParams = nested(JointParams)
    ground: GroundParams = nested(GroundParams)
    neural: NeuralParams = nested(NeuralParams)
    torque: TorqueGains = nested(TorqueGains)
    feedback: FeedbackGains = nested(FeedbackGains)
    u0: float = number(-50.0, 50.0, default=5.74)
    fall_height: float = number(0.0, 10.0, default=0.6)  # hip height above terrain (m) below which it fell

    def with_(self, **changes: Any) -> BipedParams:
        """Copy with top-level fields replaced (``u0=5.0``, ``torque=...``)."""
        return replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> BipedParams:
        """Inverse of ``to_dict``; unknown keys raise ``ValueError`` naming them
        (``BipedParams.torque.ankle unknown key ...``)."""
        try:
            return build(cls, data)
        except ConfigError as err:
            raise err.for_argument("BipedParams") from None


def validate_integrator(integrator: str) -> str:
    """``integrator`` if it is one of ``INTEGRATORS``, else ``ValueError`` naming them."""
    return choice("integrator", integrator, INTEGRATORS)


def validate_dt(dt: float, integrator: str = "rk4") -> float:
    """Return ``dt`` (s) as float if ``DT_MIN <= dt <=`` the integrator's largest step
    (``DT_MAX`` for RK4, ``DT_MAX_SEMI_IMPLICIT``), else raise ``ValueError`` (an
    ``InputTypeError`` for non-numbers)."""
    integrator = validate_integrator(integrator)
    value = real("dt", dt)
    high = _DT_MAX[integrator]
    if not DT_MIN <= value <= high:
        why = ("RK4 with the knee stop is unstable above it" if integrator == "rk4"
               else "the semi-implicit step is unstable or inaccurate above it")
        raise ValueError(f"dt = {value!r} is outside the allowed range [{DT_MIN}, {high}] s for the "
                         f"{integrator} integrator ({why}; below it a run only takes longer)")
    return value


PAPER_1991 = BipedParams()
CORRECTED_1991 = BipedParams(torque=TorqueGains(ankle_flexor=73.5, ankle_extensor=52.2), u0=5.74)
NOMINAL = CORRECTED_1991.with_(
    torque=TorqueGains(ankle_flexor=60.81685703056284, ankle_extensor=89.46378960336494),
    feedback=FeedbackGains(a1=1.5249597379098399, a2=0.9996986482514051, a3=2.0452645901700923,
                           a4=1.995085110508583, a5=2.380752771508041, a6=1.4704283686927675,
                           a7=3.9954956898065235, a8=1.3388914310062747),
    u0=5.476647078734256,
)
"""The calibrated set (``scripts/calibrate.py``, CMA-ES, seed 1; record in
``configs/calibration/nominal.json``): ankle gains, u0 and a1-a8 moved from the published
values so that the corrected physics meets the seed paper's claims (docs/model.md)."""

NOMINAL_STRIDE_PERIOD = 1.185
"""Stride period (s) of ``NOMINAL`` on flat ground (measured 1.1844 s at dt = 2e-4 s): the
pair env's ``phase_offset`` and the benchmark's push phases count cycles of it, and a
biped's step phase assumes it until two right touchdowns give a measured one."""


PRESETS: dict[str, BipedParams] = {
    "nominal": NOMINAL,
    "corrected1991": CORRECTED_1991,
    "paper1991": PAPER_1991,
}


def preset(name: str) -> BipedParams:
    """Preset by CLI name: ``nominal``, ``corrected1991`` or ``paper1991``."""
    try:
        return PRESETS[name]
    except (KeyError, TypeError):  # TypeError: an unhashable name
        raise ValueError(f"params must be one of {sorted(PRESETS)}, got {name!r}") from None
