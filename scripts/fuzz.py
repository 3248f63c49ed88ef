"""The fuzz suite with many random examples (not the CI run): a hunt for inputs that crash,
overflow, go non-finite or fail to name their field.

    python scripts/fuzz.py [-k PATTERN] [--seed N] [any other pytest option]

Runs ``tests/system/test_fuzz.py`` under the hypothesis profile ``long`` (``tests/conftest.py``:
ten times the CI profile's examples, drawn at random, a longer deadline per example), so every
run tries inputs the derandomized CI run never does. ``--seed N`` makes a run repeatable
(hypothesis' ``--hypothesis-seed``); a failure prints the falsifying example and a
``@reproduce_failure`` blob to paste over the test. The exit status is pytest's (0: nothing
found). ``-k env`` runs the env tests alone, ``-k config`` the config-file ones.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SUITE = ROOT / "tests" / "system" / "test_fuzz.py"


def command(argv: Sequence[str]) -> tuple[list[str], dict[str, str]]:
    """The pytest command line and environment for ``argv`` (this script's arguments)."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seed", type=int, default=None, help="hypothesis' random seed (a repeatable run)")
    args, rest = parser.parse_known_args(argv)
    cmd = [sys.executable, "-m", "pytest", "-q", str(SUITE), "--hypothesis-show-statistics",
           "-p", "no:cacheprovider", *rest]
    if args.seed is not None:
        cmd.append(f"--hypothesis-seed={args.seed}")
    return cmd, {**os.environ, "HYPOTHESIS_PROFILE": "long"}


def main(argv: Sequence[str] | None = None) -> int:
    cmd, env = command(sys.argv[1:] if argv is None else argv)
    return subprocess.call(cmd, cwd=ROOT, env=env)


if __name__ == "__main__":
    sys.exit(main())
