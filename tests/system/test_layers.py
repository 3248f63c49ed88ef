"""The import contracts of ``pyproject.toml``: layers that only look down, and the library
never importing ``agents`` (``lint-imports``; CI runs it too)."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_lint_imports_keeps_every_contract():
    pytest.importorskip("importlinter")
    code = ("import sys; from importlinter.cli import lint_imports; "
            "sys.exit(lint_imports(config_filename='pyproject.toml', no_cache=True, no_logo=True))")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}  # this checkout, not an installed copy
    done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]
    assert "0 broken" in done.stdout


def _imported_modules(path: Path) -> set[str]:
    """Absolute names of the modules a source file imports (relative imports resolved)."""
    package = ".".join(path.relative_to(ROOT).with_suffix("").parts[:-1])
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parent = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*parent, base]) if base else ".".join(parent)
            names.add(base)
            names.update(f"{base}.{alias.name}" for alias in node.names)
    return names


def test_render_draws_only():
    """``render`` takes data: it imports no env, agent, experiment or analysis, and never
    the kernel's runners (so it cannot run a simulation)."""
    for path in sorted((ROOT / "taga_envs" / "render").glob("*.py")):
        for name in _imported_modules(path):
            assert not name.startswith(("taga_envs.envs", "taga_envs.experiments", "taga_envs.analysis",
                                        "taga_envs.pair_v0", "agents")), (path.name, name)
            assert name not in {"taga_envs.model.simulate", "taga_envs.model.simulate_batch",
                                "taga_envs.model.BipedBatch", "taga_envs.model.batch"}, (path.name, name)
