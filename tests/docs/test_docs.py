"""The docs site: env pages that cannot drift from the constructors, links that stay inside
the repository, and (slow) the whole Sphinx build with warnings as errors.

The env pages are read as the build reads them, through ``docs/_ext/taga_docs.py`` (its
functions need no Sphinx), so these tests run without the ``docs`` extra.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import inspect
import math
import re
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from taga_envs.envs.biped import TagaBipedEnv
from taga_envs.envs.config import BipedEnvConfig, PairEnvConfig, VectorEnvConfig, format_default
from taga_envs.envs.pair import TagaPairEnv
from taga_envs.envs.vector import TagaBipedVectorEnv

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
ENV_PAGES = {TagaBipedEnv: "envs/biped.md", TagaBipedVectorEnv: "envs/biped.md", TagaPairEnv: "envs/pair.md"}
GYMNASIUM_SECTIONS = ("Description", "Action Space", "Observation Space", "Rewards", "Starting State",
                      "Episode End", "Arguments", "Version History")
ROW = re.compile(r"^\| `(?P<name>\w+)` \| (?P<kind>.*?) \| (?P<allowed>.*?) \| `(?P<default>.*?)` \| .* \|$")


def _extension() -> Any:
    spec = importlib.util.spec_from_file_location("taga_docs", DOCS / "_ext" / "taga_docs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


EXT = _extension()


def _dotted(cls: type) -> str:
    return f"{cls.__module__}.{cls.__qualname__}"


def _rendered(cls: type) -> str:
    """The Markdown the build puts on ``cls``'s page for its ``{taga-env}`` block."""
    page = (DOCS / ENV_PAGES[cls]).read_text()
    found = [options for target, options in EXT.blocks(page) if target == _dotted(cls)]
    assert len(found) == 1, f"{ENV_PAGES[cls]} shows {_dotted(cls)} once"
    return EXT.render_env(_dotted(cls), found[0])


def _arguments_rows(markdown: str) -> dict[str, re.Match]:
    """The rows of the table under the Arguments heading, by argument name."""
    lines = markdown.splitlines()
    start = next(i for i, line in enumerate(lines) if re.fullmatch(r"#+ Arguments", line))
    rows = {}
    for line in lines[start + 1:]:
        if line.startswith("#"):
            break
        match = ROW.match(line)
        if match:
            rows[match["name"]] = match
    return rows


@pytest.mark.parametrize("cls", list(ENV_PAGES), ids=lambda c: c.__name__)
def test_every_constructor_option_is_in_its_pages_arguments_table_with_its_default(cls):
    rows = _arguments_rows(_rendered(cls))
    params = {n: p for n, p in inspect.signature(cls.__init__).parameters.items() if n != "self"}
    assert set(rows) == set(params), "the table lists exactly the constructor's options"
    for name, param in params.items():
        assert rows[name]["default"] == format_default(param.default), name
        assert rows[name]["kind"].strip() and rows[name]["allowed"].strip(), f"{name}: type and range shown"


@pytest.mark.parametrize("cls", list(ENV_PAGES), ids=lambda c: c.__name__)
def test_env_pages_show_the_docstring_in_gymnasiums_sections(cls):
    rendered = _rendered(cls)
    headings = [line.lstrip("#").strip() for line in rendered.splitlines() if re.match(r"#+ ", line)]
    assert [h for h in headings if h in GYMNASIUM_SECTIONS] == list(GYMNASIUM_SECTIONS)
    assert inspect.getdoc(cls).splitlines()[0] in rendered


def test_an_env_block_without_an_arguments_section_is_refused():
    with pytest.raises(ValueError, match="Arguments"):
        EXT.render_env("taga_envs.envs.config.BipedEnvConfig", {"arguments": "BipedEnvConfig"})


# --- the ranges the tables print are the ones the constructors enforce ---------------------------

_PAIR_GATE = {"residual_gate": "phase", "action_mode": "residual"}
"""The gate rules take values above 0 only behind the phase gate, in a residual mode (the
residual options only in a residual mode)."""
_TOO_COSTLY = {("num_envs", "high")}
"""Ends not constructed at (a million envs take seconds and 4.8 GB): only the value past them is tried."""


def _bounded(config: type, env: type, extra: dict[str, Any] | None = None) -> list[tuple]:
    return [(env, f.name, f.metadata["bounds"], extra or {}) for f in dataclasses.fields(config)
            if "bounds" in f.metadata]


BOUNDED = [
    *_bounded(BipedEnvConfig, TagaBipedEnv),
    *_bounded(VectorEnvConfig, TagaBipedVectorEnv),
    *[(env, name, bounds, _PAIR_GATE if name.startswith(("gate_", "residual_")) else {})
      for env, name, bounds, _ in _bounded(PairEnvConfig, TagaPairEnv)],
]


def _past(value: float, direction: int) -> float:
    """The nearest value beyond a bound: the next integer, or a relative 1e-6 further."""
    if isinstance(value, int):
        return value + direction
    return value + direction * max(abs(value) * 1e-6, 1e-9)


@pytest.mark.parametrize("env, name, bounds, extra", BOUNDED, ids=lambda v: v if isinstance(v, str) else "")
def test_the_printed_range_is_the_constructors(env, name, bounds, extra):
    low, high, low_open, high_open = bounds
    for end, value, is_open, direction in (("low", low, low_open, -1), ("high", high, high_open, 1)):
        refused = [value] if is_open else [_past(value, direction)]
        for bad in refused:
            with pytest.raises(ValueError, match=name):
                env(**{**extra, name: bad})
        if not is_open and (name, end) not in _TOO_COSTLY:
            env(**{**extra, name: value})  # the closed end itself is allowed
    if low_open or high_open:
        inside = (low + high) / 2 if math.isfinite(high) else low + 1
        env(**{**extra, name: inside})


# --- links ----------------------------------------------------------------------------------------

LINK = re.compile(r"\]\((?P<target>[^)\s]+)\)")
DOC_ROLE = re.compile(r"\{doc\}`(?:[^`<]*<)?(?P<target>[^`>]+)>?`")
OUTSIDE = re.compile(r"(?<![\w/])(?:\.\./)+shared/|\bshared/spec\b")


def _doc_files() -> list[Path]:
    return [p for p in DOCS.rglob("*") if p.is_file() and p.suffix in (".md", ".py")
            and "_build" not in p.relative_to(DOCS).parts]


def _inside_repository(path: Path) -> bool:
    return path.resolve().is_relative_to(ROOT)


def test_no_docs_file_links_outside_the_repository():
    bad = []
    for path in _doc_files():
        text = path.read_text()
        for match in LINK.finditer(text):
            target = match["target"].split("#")[0]
            if not target or re.match(r"(https?|mailto):", target):
                continue
            resolved = path.parent / target
            if target.startswith(("/", "file:")) or not _inside_repository(resolved) or not resolved.exists():
                bad.append(f"{path.relative_to(ROOT)}: ({match['target']})")
        for match in DOC_ROLE.finditer(text):
            target = match["target"]
            resolved = (DOCS if target.startswith("/") else path.parent) / (target.lstrip("/") + ".md")
            if not _inside_repository(resolved) or not resolved.exists():
                bad.append(f"{path.relative_to(ROOT)}: {{doc}}`{target}`")
        bad += [f"{path.relative_to(ROOT)}: {m.group(0)}" for m in OUTSIDE.finditer(text)]
    assert not bad, "links that leave the repository or point at nothing:\n" + "\n".join(bad)


@pytest.mark.parametrize("cls", list(ENV_PAGES), ids=lambda c: c.__name__)
def test_the_generated_env_pages_point_at_nothing_outside_the_repository(cls):
    assert not OUTSIDE.search(_rendered(cls))


# --- commands -------------------------------------------------------------------------------------

COMMAND = re.compile(r"^\s*(?:\$ )?taga-envs (?P<command>[a-z]+)(?P<rest>[^#\n]*)", re.MULTILINE)
FENCE = re.compile(r"^```(?:bash|console|shell)\n(?P<body>.*?)^```", re.MULTILINE | re.DOTALL)


def _shown_commands() -> dict[str, set[str]]:
    """Every ``taga-envs COMMAND --flag`` of the docs' shell blocks: command -> flags."""
    shown: dict[str, set[str]] = {}
    for path in _doc_files():
        for block in FENCE.finditer(path.read_text()):
            body = block["body"].replace("\\\n", " ")
            for match in COMMAND.finditer(body):
                flags = re.findall(r"(?<!\S)--[\w-]+", match["rest"])
                shown.setdefault(match["command"], set()).update(flags)
    return shown


@pytest.mark.slow
def test_the_commands_the_docs_show_exist_with_their_flags():
    shown = _shown_commands()
    assert {"simulate", "train", "bench"} <= set(shown)
    for command, flags in shown.items():
        text = EXT.cli_help(command)  # raises for a command that is not one
        missing = sorted(f for f in flags if not re.search(rf"(?<![\w-]){re.escape(f)}(?![\w-])", text))
        assert not missing, f"taga-envs {command}: {missing} not in its --help"


# --- the build ------------------------------------------------------------------------------------

@pytest.mark.slow
def test_the_docs_build_with_warnings_as_errors(tmp_path):
    if importlib.util.find_spec("sphinx") is None or importlib.util.find_spec("myst_parser") is None:
        pytest.skip('Sphinx and MyST are not installed: pip install -e ".[docs]"')
    out = tmp_path / "html"
    done = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-b", "html", "-q",
                           str(DOCS), str(out), "-d", str(tmp_path / "doctrees")],
                          capture_output=True, text=True, cwd=ROOT, timeout=600, check=False)
    assert done.returncode == 0, done.stderr[-4000:]
    biped = (out / "envs" / "biped.html").read_text()
    assert "max_episode_steps" in biped and "Starting State" in biped
    shutil.rmtree(out)
