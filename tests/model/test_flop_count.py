"""``benchmarks/flop_count.py``: the operations of one biped-step, counted by running the
kernel as plain Python."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "flop_count.py"


def _module():
    spec = importlib.util.spec_from_file_location("flop_count", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_an_rk4_step_costs_four_evaluations_and_a_semi_implicit_step_one():
    counts = _module().count_flops()
    # One evaluation of the dynamics is several hundred operations; RK4 takes four and
    # its stage updates, the semi-implicit step one and its larger solve.
    assert 600 < counts["semi_implicit"] < 1500
    assert 3.0 < counts["rk4"] / counts["semi_implicit"] < 4.5


def test_counting_needs_the_plain_python_kernel():
    with pytest.raises(RuntimeError, match="NUMBA_DISABLE_JIT=1"):
        _module().counts()
