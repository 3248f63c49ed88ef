"""Floating-point operations per biped-step of each integrator, counted by running the kernel.

Under ``NUMBA_DISABLE_JIT=1`` the kernel's functions are plain Python performing the same
IEEE operations as the compiled RK4 code (``kernel``'s docstring), so one step of one
biped on a workspace whose values count their own arithmetic gives the count: every
add, subtract, multiply and divide of a float is one operation (a fused multiply-add,
which the semi-implicit step may use, is two); negation, absolute value, comparisons,
selects and the table index arithmetic are not counted. The arithmetic does not branch
on the data, so one step's count is every step's, to within the odd operation on a
constant that a select produced (counted in compiled code, not here).

    NUMBA_DISABLE_JIT=1 python benchmarks/flop_count.py     # prints JSON
``bench_core.py`` runs it in a subprocess (``count_flops``).
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np


class Counted(float):
    """A float that counts the arithmetic it takes part in (class-wide tally)."""

    operations = 0

    def _result(self, value: float) -> Counted:
        Counted.operations += 1
        return Counted(value)

    def __add__(self, other: float) -> Counted:
        return self._result(float(self) + float(other))

    def __radd__(self, other: float) -> Counted:
        return self._result(float(other) + float(self))

    def __sub__(self, other: float) -> Counted:
        return self._result(float(self) - float(other))

    def __rsub__(self, other: float) -> Counted:
        return self._result(float(other) - float(self))

    def __mul__(self, other: float) -> Counted:
        return self._result(float(self) * float(other))

    def __rmul__(self, other: float) -> Counted:
        return self._result(float(other) * float(self))

    def __truediv__(self, other: float) -> Counted:
        return self._result(float(self) / float(other))

    def __rtruediv__(self, other: float) -> Counted:
        return self._result(float(other) / float(self))

    def __neg__(self) -> Counted:
        return Counted(-float(self))

    def __abs__(self) -> Counted:
        return Counted(abs(float(self)))

    def __floor__(self) -> Counted:  # numba's math.floor of a float is a float operation's input
        return Counted(math.floor(float(self)))


class CountingArray(np.ndarray):
    """An array whose elements read as ``Counted``."""

    def __getitem__(self, index: Any) -> Any:
        value = super().__getitem__(index)
        return Counted(value) if np.ndim(value) == 0 else value


def _count(integrator: str, dt: float) -> int:
    from taga_envs.model import NOMINAL, BipedBatch, Irregular, kernel

    batch = BipedBatch(NOMINAL, Irregular(seed=0), dt=dt, integrator=integrator)
    batch.step(int(round(0.5 / dt)))  # landed, a foot on the ground
    ws = np.zeros(kernel.WORKSPACE_SIZE)
    kernel._load_block(ws, batch.state.reshape(-1), batch.params.reshape(-1), batch.aux.reshape(-1), 0)
    ws = ws.view(CountingArray)
    tables = batch.tables.view(CountingArray)
    # A select whose result is a literal (max(0, x), the step function) yields a plain
    # float; make it count like the value compiled code keeps in a register.
    kernel._relu = lambda x: Counted(x if x > 0.0 else 0.0)
    kernel._step = lambda x: Counted(1.0 if x > 0.0 else 0.0)
    code = kernel.INTEGRATOR_RK4 if integrator == "rk4" else kernel.INTEGRATOR_SEMI_IMPLICIT
    Counted.operations = 0
    kernel._integrate(ws, 1, 1, Counted(dt), tables, code)
    return Counted.operations


def counts() -> dict[str, int]:
    """Operations per biped-step: ``{"rk4": ..., "semi_implicit": ...}`` (needs NUMBA_DISABLE_JIT=1)."""
    from numba import config

    if not config.DISABLE_JIT:
        raise RuntimeError("flop_count needs NUMBA_DISABLE_JIT=1 (the kernel as plain Python)")
    return {"rk4": _count("rk4", 1e-4), "semi_implicit": _count("semi_implicit", 1e-3)}


def count_flops() -> dict[str, int]:
    """``counts()`` from a subprocess with the JIT off (this process keeps its compiled kernel)."""
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    out = subprocess.run([sys.executable, str(Path(__file__).resolve())], env=env, capture_output=True,
                         text=True, check=True, timeout=600)
    return json.loads(out.stdout.strip().splitlines()[-1])


if __name__ == "__main__":
    print(json.dumps(counts()))
