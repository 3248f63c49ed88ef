"""Phases as fractions of a cycle: the one wrap to half a cycle either side of zero."""

from __future__ import annotations

import numpy as np


def wrap_phase(x: np.ndarray | float, *, include_upper: bool = False) -> np.ndarray:
    """Wrap a phase or phase difference (cycles) to [-0.5, 0.5), or with
    ``include_upper`` to (-0.5, 0.5] (the push PTC's convention: a shift of exactly half
    a cycle reads +0.5). The two are mirror images, ``(-0.5, 0.5]`` = ``-wrap(-x)``."""
    x = np.asarray(x, dtype=np.float64)
    if include_upper:
        return 0.5 - np.mod(0.5 - x, 1.0)
    return (x + 0.5) % 1.0 - 0.5
