"""taga_envs: the Taga (1991) CPG-driven biped as fast, batched RL environments."""

from .model import CORRECTED_1991, NOMINAL, PAPER_1991, BipedParams, simulate, simulate_batch

__version__ = "0.1.0"
__all__ = ["CORRECTED_1991", "NOMINAL", "PAPER_1991", "BipedParams", "simulate", "simulate_batch"]
