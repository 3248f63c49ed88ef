"""Sphinx extension: the env pages from the env classes' docstrings and config classes.

A page holds a block such as

    ```{taga-env} taga_envs.envs.biped.TagaBipedEnv
    :arguments: BipedEnvConfig
    :level: 2
    ```

and the build replaces it, before the page is parsed, with the class docstring (Markdown,
in Gymnasium's sections), its ``##`` headings at ``level`` (default 2), and at the top of
its Arguments section the table ``taga_envs.envs.config.arguments_table`` makes of the
named config classes (several, space-separated, in order). So the page shows what
``help()`` shows, and its Arguments table cannot drift from the constructors (a test holds
the config classes equal to their signatures).

A block ``{taga-config} agents.config.TrainConfig`` (one or more dotted config classes)
becomes the table of their keys (the same function, ``head="key"``): the train, bench and
sweep YAML references. A block ``{taga-shipped} curricula`` (or ``suites``, ``models``)
becomes the table of the files that ship with the package under that kind
(``taga_envs.data.names``), each with the ``description`` its YAML holds (else the first
sentence of its leading comment). A block
``{taga-cli} simulate`` becomes what ``taga-envs simulate --help`` prints.

``expand`` and ``render_env`` are plain functions of the page text: ``tests/docs`` reads
the pages through them without Sphinx.
"""

from __future__ import annotations

import importlib
import inspect
import os
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from typing import Any

BLOCK = re.compile(r"^```\{taga-env\}[ \t]+(?P<target>\S+)[ \t]*\n(?P<options>(?::[\w-]+:.*\n)*)```[ \t]*$",
                   re.MULTILINE)
"""A ``{taga-env}`` block: the class's dotted path, then ``:name: value`` option lines."""
CONFIG = re.compile(r"^```\{taga-config\}[ \t]+(?P<targets>[^\n]+?)[ \t]*\n```[ \t]*$", re.MULTILINE)
"""A ``{taga-config}`` block: config classes (dotted paths) whose keys to tabulate."""
CLI = re.compile(r"^```\{taga-cli\}[ \t]+(?P<command>[\w-]+)[ \t]*\n```[ \t]*$", re.MULTILINE)
"""A ``{taga-cli}`` block: the ``taga-envs`` subcommand whose ``--help`` to print."""
HELP_COLUMNS = "90"
"""The width argparse wraps the printed ``--help`` to (``COLUMNS``), so that pages do not
depend on the terminal the build runs in."""
SHIPPED = re.compile(r"^```\{taga-shipped\}[ \t]+(?P<kind>\w+)[ \t]*\n```[ \t]*$", re.MULTILINE)
"""A ``{taga-shipped}`` block: the kind of shipped file to list."""
MODEL_KINDS = {"biped": "a `TagaBiped-v0` higher center (`--biped-model`)",
               "pair": "a pair coordinator (`--pair-model`)"}
"""How the models table describes a shipped model, by its training config's ``kind``."""
BLOCK_NAMES = ("taga-env", "taga-config", "taga-cli", "taga-shipped")
OPTIONS = ("arguments", "level")
HEADING = re.compile(r"^(#{2,6}) ")
ARGUMENTS_HEADING = "Arguments"


def _import(dotted: str) -> Any:
    module, _, name = dotted.rpartition(".")
    return getattr(importlib.import_module(module), name)


def parse_options(text: str) -> dict[str, str]:
    """The ``:name: value`` lines of a block as a dict (unknown names raise ``ValueError``)."""
    options = {}
    for line in text.splitlines():
        name, _, value = line[1:].partition(":")
        if name not in OPTIONS:
            raise ValueError(f"taga-env: unknown option {name!r} (allowed: {', '.join(OPTIONS)})")
        options[name] = value.strip()
    return options


def render_env(target: str, options: dict[str, str] | None = None) -> str:
    """The Markdown that replaces a ``{taga-env}`` block of class ``target`` (dotted path)."""
    options = options or {}
    cls = _import(target)
    doc = inspect.getdoc(cls)
    if not doc:
        raise ValueError(f"taga-env: {target} has no docstring")
    level = int(options.get("level", "2"))
    classes = [_import(f"taga_envs.envs.config.{name}") for name in options.get("arguments", "").split()]
    lines, out, fenced, placed = doc.splitlines(), [], False, not classes
    for line in lines:
        if line.startswith("```"):
            fenced = not fenced
        match = None if fenced else HEADING.match(line)
        if match:
            depth = len(match.group(1)) - 2 + level
            title = line[match.end():].strip()
            out.append("#" * depth + " " + title)
            if title == ARGUMENTS_HEADING and classes:
                from taga_envs.envs.config import arguments_table

                out += ["", arguments_table(*classes)]
                placed = True
            continue
        out.append(line)
    if not placed:
        raise ValueError(f"taga-env: {target}'s docstring has no '## {ARGUMENTS_HEADING}' section "
                         "for its arguments table")
    return "\n".join(out) + "\n"


def _description(kind: str, name: str) -> str:
    import yaml

    from taga_envs.data import resolve

    path = resolve(kind, name)
    if kind == "models":
        path = path.with_name(name + ".config.yaml")
    if not path.is_file():
        return ""
    data = yaml.safe_load(path.read_text())
    if not isinstance(data, dict):
        return ""
    if kind == "models":
        return MODEL_KINDS.get(data.get("kind"), "")
    return str(data.get("description", "")) or _header_sentence(path.read_text())


def _header_sentence(text: str) -> str:
    """The first sentence of a YAML file's leading comment block ("" without one)."""
    words = []
    for line in text.splitlines():
        if not line.startswith("#"):
            break
        words.append(line.lstrip("#").strip())
    header = " ".join(w for w in words if w)
    match = re.match(r"(.+?\.)(\s|$)", header)
    return match.group(1) if match else header


def render_shipped(kind: str) -> str:
    """The Markdown table of the shipped files of ``kind`` and their descriptions."""
    from taga_envs.data import names

    shipped = names(kind)
    if not shipped:
        raise ValueError(f"taga-shipped: no {kind} ship with the package")
    lines = ["| name | what it is |", "|---|---|"]
    lines += [f"| `{name}` | {_description(kind, name).replace('|', chr(92) + '|')} |" for name in shipped]
    return "\n".join(lines) + "\n"


def render_config(targets: str) -> str:
    """The key table of the config classes ``targets`` (dotted paths, space-separated)."""
    from taga_envs.envs.config import arguments_table

    return arguments_table(*(_import(t) for t in targets.split()), head="key") + "\n"


def cli_help(command: str) -> str:
    """``taga-envs COMMAND --help`` as printed (a fresh process: the agents' commands parse
    their own flags); a failing command raises ``ValueError`` with its stderr."""
    env = {**os.environ, "COLUMNS": HELP_COLUMNS}
    done = subprocess.run([sys.executable, "-m", "taga_envs.cli", command, "--help"], capture_output=True,
                          text=True, env=env, timeout=300, check=False)
    if done.returncode != 0:
        raise ValueError(f"taga-cli: taga-envs {command} --help failed: {done.stderr.strip()}")
    return done.stdout.rstrip() + "\n"


def render_cli(command: str, helps: dict[str, str] | None = None) -> str:
    """A ``text`` code block of ``taga-envs COMMAND --help``."""
    text = (helps or {}).get(command) or cli_help(command)
    return f"```text\n$ taga-envs {command} --help\n{text}```"


def expand(text: str) -> str:
    """A page's text with every ``{taga-env}``, ``{taga-config}``, ``{taga-cli}`` and
    ``{taga-shipped}`` block rendered (the ``--help`` texts two processes at a time)."""
    text = BLOCK.sub(lambda m: render_env(m.group("target"), parse_options(m.group("options"))), text)
    text = CONFIG.sub(lambda m: render_config(m.group("targets")), text)
    commands = list(dict.fromkeys(m.group("command") for m in CLI.finditer(text)))
    with ThreadPoolExecutor(max_workers=2) as pool:
        helps = dict(zip(commands, pool.map(cli_help, commands), strict=True))
    text = CLI.sub(lambda m: render_cli(m.group("command"), helps), text)
    return SHIPPED.sub(lambda m: render_shipped(m.group("kind")), text)


def blocks(text: str) -> list[tuple[str, dict[str, str]]]:
    """The ``(target, options)`` of every ``{taga-env}`` block of a page, in order."""
    return [(m.group("target"), parse_options(m.group("options"))) for m in BLOCK.finditer(text)]


def _source_read(app: Any, docname: str, source: list[str]) -> None:
    if not any(f"{{{name}}}" in source[0] for name in BLOCK_NAMES):
        return
    try:
        source[0] = expand(source[0])
    except (ImportError, AttributeError, ValueError, subprocess.TimeoutExpired) as err:
        from sphinx.errors import ExtensionError

        raise ExtensionError(f"{docname}: {err}") from err


def setup(app: Any) -> dict[str, Any]:
    app.connect("source-read", _source_read)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
