"""Sphinx configuration of the taga_envs documentation (MyST Markdown pages, autodoc).

Build: ``python -m sphinx -W --keep-going -b html docs docs/_build/html`` (the ``docs``
extra). The env pages come from the env classes' docstrings and config classes through
the extension in ``_ext/taga_docs.py``; nothing is executed but imports.
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

project = "taga_envs"
author = "taga_envs contributors"
copyright = "taga_envs contributors"  # noqa: A001 - the name Sphinx reads

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "taga_docs",
]

source_suffix = {".md": "markdown"}
root_doc = "index"
# The lab notes are distilled into the pages; they are not pages themselves.
exclude_patterns = ["_build", "_ext", "*-notes.md", "pair-coupling.md", "figures/*.json"]

myst_enable_extensions = ["colon_fence", "deflist", "dollarmath"]
myst_heading_anchors = 3

autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_typehints_format = "short"
autodoc_preserve_defaults = True  # defaults as written (NOMINAL), not their long reprs
autodoc_default_options = {"members": True, "show-inheritance": False}
napoleon_google_docstring = True
napoleon_numpy_docstring = False

html_theme = "furo"
html_title = "taga_envs"
html_static_path: list[str] = []
