"""Files that ship with the package, reachable by name from any install.

``curricula/<name>.yaml`` (terrain curricula: ``curriculum="slopes"``), ``suites/<name>.yaml``
(benchmark suites: ``taga-envs bench --suite default``) and ``models/<name>.zip`` with its
``<name>.config.yaml`` and statistics (the committed models: ``--biped-model biped_terrain``).
``resolve`` turns a name into the shipped file and passes a path through, so every option
that takes one of these accepts both.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

KINDS = {"curricula": ".yaml", "suites": ".yaml", "models": ".zip"}
"""Kind of shipped file -> the suffix of the file a name stands for."""


def _folder(kind: str) -> Path:
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {', '.join(KINDS)}, got {kind!r}")
    return Path(str(resources.files(__name__) / kind))


def names(kind: str) -> list[str]:
    """The names shipped for ``kind`` (``"curricula"``, ``"suites"``, ``"models"``), sorted."""
    folder, suffix = _folder(kind), KINDS[kind]
    if not folder.is_dir():
        return []
    return sorted(p.name[: -len(suffix)] for p in folder.iterdir()
                  if p.name.endswith(suffix) and not p.name.endswith(".config.yaml"))


def resolve(kind: str, name_or_path: str | Path, field: str | None = None) -> Path:
    """The file for ``name_or_path``: an existing path as given, else the shipped file of
    that name (``"slopes"`` -> ``.../data/curricula/slopes.yaml``). A string that is
    neither raises ``ValueError`` naming ``field`` (default: the kind) and the names shipped."""
    path = Path(name_or_path)
    if path.exists():
        return path
    text = str(name_or_path)
    if "/" not in text and "\\" not in text:
        shipped = _folder(kind) / (text if text.endswith(KINDS[kind]) else text + KINDS[kind])
        if shipped.is_file():
            return shipped
    label = field or kind
    shipped_names = ", ".join(names(kind)) or "none"
    if "/" in text or "\\" in text or path.suffix:
        raise ValueError(f"{label}: cannot read {text!r}: no such file "
                         f"(or give a shipped name: {shipped_names})")
    raise ValueError(f"{label}: {text!r} is neither a file nor a shipped name (shipped: {shipped_names})")
