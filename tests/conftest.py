"""Test configuration: the hypothesis profiles of the fuzz suite, and the runs that
several test modules read, simulated once per session.

``HYPOTHESIS_PROFILE=ci`` (the default) is derandomized with a modest number of
examples, so CI runs the same inputs every time; ``HYPOTHESIS_PROFILE=long`` draws many
more, randomly, for local hunting. A deadline per example catches hangs.

``load_script(name)`` imports ``scripts/<name>.py`` (the scripts are not a package).

The shared runs are read-only (their arrays refuse writes): every later test sees the
same object, so a test that edits a trajectory edits a copy (``dataclasses.replace``,
``.copy()``).
"""

from __future__ import annotations

import dataclasses
import importlib.util
import os
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

from taga_envs.model import CORRECTED_1991, NOMINAL, Flat, Trajectory, simulate

settings.register_profile("ci", derandomize=True, max_examples=100, deadline=10000, print_blob=True,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("long", max_examples=1000, deadline=20000, print_blob=True,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Tests marked ``ray`` need the [ray] extra. pyproject's addopts deselect them, but a
    ``-m`` of one's own (``-m "not slow"``) replaces that one: where Ray is not installed
    they are skipped then, naming the extra, instead of failing."""
    if importlib.util.find_spec("ray") is not None:
        return
    skip = pytest.mark.skip(reason="needs the [ray] extra, in its own virtualenv (README: Scaling out)")
    for item in items:
        if item.get_closest_marker("ray") is not None:
            item.add_marker(skip)


def _read_only(trajectory: Trajectory) -> Trajectory:
    for field in dataclasses.fields(trajectory):
        value = getattr(trajectory, field.name)
        if isinstance(value, np.ndarray):
            value.flags.writeable = False
    return trajectory


@pytest.fixture(scope="session")
def nominal_flat_run() -> Trajectory:
    """``NOMINAL`` (the calibrated set) walking 20 s on flat ground from the initial
    condition of docs/model.md: RK4 step 1e-4 s, a sample every 0.01 s."""
    return _read_only(simulate(NOMINAL, Flat(), duration=20.0))


@pytest.fixture(scope="session")
def corrected_flat_run() -> Trajectory:
    """``CORRECTED_1991`` walking 20 s on flat ground (step 1e-4 s, a sample every 0.01 s):
    the reference gait of docs/model.md."""
    return _read_only(simulate(CORRECTED_1991, Flat(), duration=20.0))


@pytest.fixture(scope="session")
def load_script() -> Callable[[str], ModuleType]:
    """``load_script("seed_report")``: ``scripts/seed_report.py`` as a fresh module."""
    scripts = Path(__file__).resolve().parents[1] / "scripts"

    def load(name: str) -> ModuleType:
        spec = importlib.util.spec_from_file_location(f"{name}_script", scripts / f"{name}.py")
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module

    return load
