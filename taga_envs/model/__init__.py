"""The Taga biped simulator: parameters, terrain, the batched kernel, ``simulate``."""

from .batch import BipedBatch, Push, Recording
from .fields import MAX_PUSHES, MAX_SLOPE_CHANGES
from .jit import install_compile_notice
from .params import (
    CORRECTED_1991,
    DT_MAX,
    DT_MAX_SEMI_IMPLICIT,
    INTEGRATORS,
    NOMINAL,
    PAPER_1991,
    BipedParams,
    BodyParams,
    FeedbackGains,
    GroundParams,
    JointParams,
    NeuralParams,
    TorqueGains,
    preset,
    validate_dt,
    validate_integrator,
)
from .simulate import GaitMetrics, Trajectory, simulate, simulate_batch
from .terrain import Composite, Flat, Hill, Irregular, Sinusoid, Slope, Terrain, parse_terrain

__all__ = [
    "CORRECTED_1991", "DT_MAX", "DT_MAX_SEMI_IMPLICIT", "INTEGRATORS", "NOMINAL", "PAPER_1991",
    "BipedBatch", "BipedParams", "BodyParams",
    "Composite", "FeedbackGains", "Flat", "GaitMetrics", "GroundParams", "Hill", "Irregular",
    "JointParams", "MAX_PUSHES", "MAX_SLOPE_CHANGES", "NeuralParams", "Push", "Recording", "Sinusoid",
    "Slope", "Terrain", "TorqueGains",
    "Trajectory", "parse_terrain", "preset", "simulate", "simulate_batch", "validate_dt",
    "validate_integrator",
]

install_compile_notice()  # a first compile says so, once per process
