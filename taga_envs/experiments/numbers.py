"""The numbers of a reproduced figure, as ``<figure>.json`` beside its PNG.

Numbers only (no timestamps or timings), so that two runs compare byte for byte; JSON
has no NaN, so a non-finite value is written as ``null``.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

import numpy as np

from ..analysis.ptc import PTCResult
from ..model import BipedParams, Trajectory
from ..model.params import PRESETS


def write_json(path: Path, data: dict[str, Any], indent: int | None = 1) -> Path:
    """``data`` as JSON at ``path``, written whole or not at all (a temporary file renamed)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(data, indent=indent, sort_keys=False) + "\n")
    tmp.replace(path)
    return path


def finite(value: float | None) -> float | None:
    """A finite float, or None."""
    return None if value is None or not np.isfinite(value) else float(value)


def rounded(value: float) -> float | None:
    """A finite value rounded to 4 digits, or None."""
    return None if not np.isfinite(value) else round(float(value), 4)


def run_numbers(run: Trajectory) -> dict[str, Any]:
    """One run's figures: end state, right touchdowns and the gait of its last half."""
    m = run.metrics()
    return {"fell": run.fell, "fall_time": finite(run.fall_time), "diverged": run.diverged,
            "distance": float(run.hip_x[-1] - run.hip_x[0]),
            "right_touchdown_times": run.right_touchdown_times.tolist(),
            "right_touchdown_x": run.right_touchdown_x.tolist(),
            "period": finite(m.period), "stride_length": finite(m.stride_length),
            "speed": finite(m.speed), "double_support": finite(m.double_support)}


def ptc_numbers(result: PTCResult) -> dict[str, Any]:
    """A PTC's figures (NaN, a fallen run's shift, as null)."""
    return {"force": result.force, "duration": result.duration, "period": result.period,
            "t0": result.t0, "old_phase": result.old_phase.tolist(),
            "shift": [None if not np.isfinite(v) else float(v) for v in result.shift],
            "fell": result.fell.tolist(), "converged": result.converged.tolist()}


def params_record(params: BipedParams) -> dict[str, Any]:
    """The params of a figure: the preset's name (or ``"custom"``) and every value."""
    name = next((k for k, v in PRESETS.items() if v == params), "custom")
    return {"preset": name, "values": dataclasses.asdict(params)}
