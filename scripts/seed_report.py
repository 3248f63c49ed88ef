#!/usr/bin/env python
"""Several training seeds of one pair of configs, benchmarked: mean and spread per measure.

Reads benchmark folders written by ``taga-envs bench --out-dir`` (``biped.csv``,
``pair.csv``), one per seed, and prints a Markdown table per suite: for every seed the
learned contender's figures and its head-to-head with the reference (fixed CPG, equation
5), then the mean and the min-max over the seeds.

    python scripts/seed_report.py --label default runs/bench/s0_default runs/bench/s1_default ...
"""

from __future__ import annotations

import argparse
import csv
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from agents.benchmark import head_to_head, summarize

NUMBER_COLUMNS = {"push_force", "push_phase", "slope", "distance", "speed", "cost_of_transport", "duration",
                  "phase_offset", "time_to_lock", "steady_phase_error", "step_length_difference",
                  "final_hip_distance"}
INT_COLUMNS = {"seed", "falls"}
BOOL_COLUMNS = {"success", "fell", "locked"}


def _value(column: str, text: str) -> Any:
    if column in BOOL_COLUMNS:
        return text == "True"
    if text == "":
        return None
    if column in INT_COLUMNS:
        return int(text)
    if column in NUMBER_COLUMNS:
        return float(text)
    return text


def read_rows(folder: Path) -> list[dict[str, Any]]:
    """The rows of a benchmark folder (``<folder>/*/biped.csv`` or ``<folder>/biped.csv``)."""
    rows: list[dict[str, Any]] = []
    for name in ("biped.csv", "pair.csv"):
        found = sorted(folder.glob(name)) or sorted(folder.glob(f"*/{name}"))
        for path in found[-1:]:
            with path.open() as fh:
                rows += [{k: _value(k, v) for k, v in row.items()} for row in csv.DictReader(fh)]
    return rows


def seed_figures(rows: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The learned contender's figures in one benchmark run."""
    summary = {(s["suite"], s["contender"]): s for s in summarize(rows)}
    h2h = {h["suite"]: h for h in head_to_head(rows) if h["contender"] == "learned"}
    out: dict[str, Any] = {}
    if ("biped", "learned") in summary:
        out.update({"biped success": summary[("biped", "learned")]["success_rate"],
                    "fixed CPG success": summary[("biped", "fixed_cpg")]["success_rate"],
                    "runs won": h2h["biped"]["wins"], "runs lost": h2h["biped"]["losses"],
                    "lost on": h2h["biped"]["lost_on"]})
    if ("pair", "learned") in summary:
        pair, ref = summary[("pair", "learned")], summary[("pair", "analytic")]
        out.update({"pair locked": pair["lock_rate"], "eq. 5 locked": ref["lock_rate"],
                    "max step-length diff (%)": 100 * (pair["max_abs_step_length_difference"] or 0.0),
                    "pair falls": pair["falls"],
                    "no later than eq. 5": f"{h2h['pair']['not_later']}/{h2h['pair']['both_lock']}"})
    return out


def report(folders: Sequence[Path], label: str) -> str:
    """A Markdown table: one row per seed, then the mean and the min-max of the numbers."""
    per_seed = [seed_figures(read_rows(f)) for f in folders]
    # the union, in first-seen order: a folder benchmarked without one of the models has a gap
    columns = list(dict.fromkeys(c for figures in per_seed for c in figures))
    lines = [f"| {label} | " + " | ".join(columns) + " |", "|---" * (len(columns) + 1) + "|"]
    for folder, figures in zip(folders, per_seed, strict=True):
        lines.append(f"| {folder.name} | " + " | ".join(_show(figures.get(c, "-")) for c in columns) + " |")
    means, spreads = [], []
    for c in columns:
        values = [f[c] for f in per_seed if c in f]
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
            means.append(_show(sum(values) / len(values)))
            spreads.append(f"{_show(min(values))}-{_show(max(values))}")
        else:
            means.append("")
            spreads.append("")
    lines.append("| mean | " + " | ".join(means) + " |")
    lines.append("| min-max | " + " | ".join(spreads) + " |")
    return "\n".join(lines)


def _show(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.3f}".rstrip("0").rstrip(".") if value != int(value) else f"{value:.0f}"
    return str(value)


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folders", nargs="+", type=Path, help="one benchmark folder per seed")
    parser.add_argument("--label", default="seed")
    args = parser.parse_args(argv)
    print(report(args.folders, args.label))


if __name__ == "__main__":
    main()
