"""What the figure drawers read from an analysis result, as structural types.

``render`` and ``analysis`` are independent layers: the drawers take any object with
these attributes (``analysis.ptc.PTCResult``, ``analysis.prc.PRCResult``,
``analysis.prc.PairMap``, ``analysis.walkrun.SweepResult`` have them) and never import
the analyses.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np


class PhaseCurve(Protocol):
    """A phase response (PTC or PRC): one entry per old phase (cycles)."""

    old_phase: np.ndarray
    shift: np.ndarray
    """Phase shift sigma = new - old phase (cycles; NaN where the biped fell)."""
    fell: np.ndarray
    period: float
    """Stride period of the unperturbed reference (s)."""
    t0: float
    """Reference right touchdown that defines phase 0 (s)."""
    duration: float
    """Perturbation duration (s)."""
    double_support: tuple[tuple[float, float], ...]
    advances: tuple[np.ndarray, ...]
    reference_touchdowns: np.ndarray
    perturbed_touchdowns: tuple[np.ndarray, ...]

    @property
    def new_phase(self) -> np.ndarray: ...


class PushCurve(PhaseCurve, Protocol):
    """A phase transition curve of a push of ``force`` N."""

    force: float


class Equilibrium(Protocol):
    """A fixed point of the pair map."""

    phase_difference: float
    slope: float
    stable: bool
    neutral: bool


class PhaseMap(Protocol):
    """The map d -> next d of two mutually pulsing bipeds over phase differences d (cycles)."""

    d: np.ndarray
    p_d: np.ndarray
    p_1md: np.ndarray
    change: np.ndarray
    equilibria: Sequence[Equilibrium]
    tol: float
    sample_phase: np.ndarray
    sample_shift: np.ndarray


class GaitSegment(Protocol):
    """One held u0 of a walk-run sweep."""

    u0: float
    direction: str
    gait: str
    speed: float
    flight: float
    double_support: float


class WalkRunSweep(Protocol):
    """u0 stepped up, then back down: the gait of every held value and the time course."""

    segments: Sequence[GaitSegment]
    time: dict[str, np.ndarray]
    hip_x: dict[str, np.ndarray]
    u0: dict[str, np.ndarray]
    flight_min: float

    def branch(self, direction: str) -> Sequence[GaitSegment]: ...

    def transition(self, direction: str, to: str = "run") -> float | None: ...
