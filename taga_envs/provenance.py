"""Where a result came from: the machine, the software versions and the input files.

Every result file the project writes (``taga-envs bench``, the speed benchmarks) carries
``provenance()``, so that a table generated from it (``taga-envs report``) can say on
what it was measured; ``file_digest`` names a model or config by its content.
"""

from __future__ import annotations

import hashlib
import os
import platform
import sys
from importlib import metadata
from pathlib import Path
from typing import Any

PACKAGES = ("taga_envs", "numpy", "numba", "gymnasium", "pettingzoo", "stable-baselines3", "torch", "ray")
"""Distributions whose versions a result records (absent ones are recorded as ``None``)."""


def cpu_info() -> dict[str, Any]:
    """CPU model and a few SIMD flags from ``/proc/cpuinfo`` (Linux), plus core counts."""
    model, flags = "", set()
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                key, _, value = line.partition(":")
                key = key.strip()
                if key == "model name" and not model:
                    model = value.strip()
                elif key == "flags" and not flags:
                    flags = set(value.split())
    except OSError:
        pass
    try:
        import llvmlite.binding as llvm

        llvm_cpu = llvm.get_host_cpu_name()
    except Exception:  # noqa: BLE001 - informational only
        llvm_cpu = "unknown"
    return {
        "model": model or platform.processor() or "unknown",
        "llvm_host_cpu": llvm_cpu,
        "avx2": "avx2" in flags,
        "avx512f": "avx512f" in flags,
        "logical_cpus": os.cpu_count(),
        "usable_cpus": len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
    }


def versions() -> dict[str, str | None]:
    """Python and the installed versions of ``PACKAGES``."""
    out: dict[str, str | None] = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out


def file_digest(path: str | Path) -> str:
    """The first 16 hex digits of a file's sha256 (what a model or suite file holds)."""
    with open(path, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()[:16]


def provenance() -> dict[str, Any]:
    """``{"machine": cpu_info(), "versions": versions(), "platform": ...}``: no user names,
    no host names, no paths, no clock time (a result file is committed and compared)."""
    return {
        "machine": cpu_info(),
        "versions": versions(),
        "platform": f"{platform.system()} {platform.machine()}",
        "implementation": sys.implementation.name,
    }
