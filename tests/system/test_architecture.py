"""The layering the code promises, read from its source: above ``taga_envs.model`` nothing
imports the kernel's row constants (``model.layout``, ``model.kernel``) and no module uses
another module's private (``_name``) members."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FORBIDDEN = ("taga_envs.model.layout", "taga_envs.model.kernel")


def _modules() -> list[Path]:
    paths = [*(ROOT / "taga_envs").rglob("*.py"), *(ROOT / "agents").rglob("*.py")]
    return sorted(p for p in paths if (ROOT / "taga_envs" / "model") not in p.parents)


def _package(path: Path) -> list[str]:
    return list(path.relative_to(ROOT).with_suffix("").parts[:-1])


def _imported(path: Path, node: ast.ImportFrom | ast.Import) -> list[str]:
    """The absolute module names an import statement reaches (``from .x import y`` -> ``pkg.x``
    and ``pkg.x.y``, since ``y`` may be a submodule)."""
    if isinstance(node, ast.Import):
        return [alias.name for alias in node.names]
    base = _package(path)[: len(_package(path)) - node.level + 1] if node.level else []
    module = ".".join([*base, *(node.module.split(".") if node.module else [])])
    return [module, *(f"{module}.{alias.name}" for alias in node.names)]


def _own_private_names(tree: ast.Module) -> set[str]:
    """Private names this module defines: functions, classes, class attributes, and
    attributes it assigns on ``self`` / ``cls``."""
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            names.add(node.id)
        elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
            names.add(node.attr)
    return {n for n in names if n.startswith("_")}


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(ROOT)))
def test_no_kernel_rows_or_foreign_privates_above_the_model(path):
    tree = ast.parse(path.read_text())
    own = _own_private_names(tree)
    problems = []
    for node in ast.walk(tree):
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            reached = _imported(path, node)
            bad = [m for m in reached if m.startswith(FORBIDDEN)]
            if bad:
                problems.append(f"line {node.lineno}: imports {bad[0]}")
            if isinstance(node, ast.ImportFrom):
                private = [a.name for a in node.names if a.name.startswith("_") and a.name != "__future__"]
                if private and node.module != "__future__":
                    problems.append(f"line {node.lineno}: imports private {private}")
        elif isinstance(node, ast.Attribute) and node.attr.startswith("_") and not node.attr.startswith("__"):
            value = node.value
            if isinstance(value, ast.Name) and value.id in ("self", "cls"):
                continue
            if node.attr not in own:
                problems.append(f"line {node.lineno}: uses another module's private {ast.unparse(node)}")
    assert not problems, f"{path.relative_to(ROOT)}: " + "; ".join(problems)


def test_the_check_sees_a_violation():
    """The rule is not vacuous: a module written the old way fails it."""
    bad = ROOT / "taga_envs" / "envs" / "_probe_violation_for_test.py"
    source = ("from ..model.layout import STATE_HIP_X\n"
              "def f(batch):\n    return batch._index(batch.state, STATE_HIP_X)\n")
    tree = ast.parse(source)
    imports = [n for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
    assert _imported(bad, imports[0])[0] == "taga_envs.model.layout"
    attrs = [n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute) and n.attr.startswith("_")]
    assert attrs == ["_index"] and "_index" not in _own_private_names(tree)
