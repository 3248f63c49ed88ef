"""``scripts/seed_report.py``: benchmark folders of several seeds -> mean and spread."""

from __future__ import annotations

import csv
from pathlib import Path


def _write(folder: Path, learned_success: list[bool]) -> Path:
    folder.mkdir()
    rows = []
    for contender, flags in (("fixed_cpg", [True, False]), ("learned", learned_success)):
        for k, ok in enumerate(flags):
            rows.append({"suite": "biped", "contender": contender, "condition": f"c{k}", "seed": 0,
                         "success": ok, "fell": not ok, "distance": 20.0, "speed": 1.0,
                         "cost_of_transport": 0.5, "duration": 20.0})
    with (folder / "biped.csv").open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    return folder


def test_report_gives_each_seed_then_mean_and_range(tmp_path, load_script):
    script = load_script("seed_report")
    a = _write(tmp_path / "s0", [True, True])    # wins c1
    b = _write(tmp_path / "s1", [False, True])   # wins c1, loses c0
    table = script.report([a, b], "default").splitlines()
    assert table[0].startswith("| default | biped success | fixed CPG success | runs won | runs lost")
    assert table[2].startswith("| s0 | 1 | 0.5 | 1 | 0 | - |")
    assert table[3].startswith("| s1 | 0.5 | 0.5 | 1 | 1 | c0 |")
    assert table[4].startswith("| mean | 0.75 | 0.5 | 1 | 0.5 |")
    assert table[5].startswith("| min-max | 0.5-1 | 0.5-0.5 | 1-1 | 0-1 |")


def test_a_folder_without_the_learned_biped_leaves_a_gap_not_an_error(tmp_path, load_script):
    """Biped and pair models benchmarked apart: a folder holding no learned biped rows
    shows "-" for the biped columns and stays out of their mean."""
    script = load_script("seed_report")
    a = _write(tmp_path / "s0", [True, True])
    empty = tmp_path / "s1"
    empty.mkdir()
    table = script.report([a, empty], "default").splitlines()
    assert table[3].startswith("| s1 | - | - | - | - |")
    assert table[4].startswith("| mean | 1 | 0.5 | 1 | 0 |")
