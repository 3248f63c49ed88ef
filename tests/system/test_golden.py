"""The recorded golden digests still match: kernel restructurings and refactors change
no bit of what a user sees (``scripts/golden.py`` says what each digest covers)."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "golden.py"
_spec = importlib.util.spec_from_file_location("golden", SCRIPT)
golden = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(golden)
RECORDED = json.loads(golden.GOLDEN_PATH.read_text())


def test_every_case_is_recorded():
    assert set(RECORDED) == set(golden.CASES)


@pytest.mark.parametrize("name", sorted(golden.CASES))
def test_digest_unchanged(name):
    assert golden.CASES[name]() == RECORDED[name]
