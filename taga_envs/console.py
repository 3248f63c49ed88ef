"""Command-line conventions shared by ``taga-envs`` and the parsers of ``agents``.

One-line errors on stderr and the exit statuses: the base layer, so that ``agents``
(below the command line) can use them without importing ``taga_envs.cli``.
"""

from __future__ import annotations

import argparse

EXIT_USAGE = 2
"""Exit status of every error: bad flags, bad values, unreadable or unwritable files."""
EXIT_INTERRUPTED = 130
"""Exit status after Ctrl-C (128 + SIGINT, the shell convention)."""


def one_line(message: object) -> str:
    """``message`` with its line breaks and runs of spaces collapsed (YAML errors span lines)."""
    return " ".join(str(message).split())


class OneLineParser(argparse.ArgumentParser):
    """An ``ArgumentParser`` whose errors are one line on stderr (exit status 2)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(EXIT_USAGE, f"{self.prog}: error: {one_line(message)}\n")
