#!/usr/bin/env python
"""Which fixed hip drives let a mismatched pair walk locked and at equal step lengths.

For one mismatch (``character``) and start phase, every pair of fixed hip drives
(u0_hip of biped_0, of biped_1) on a grid is held for the whole episode (``action_mode
level``, the pulses on, the benchmark's parameters ``CLAIM_PARAMS``), and the script
prints, per grid point, the mean phase difference over the last 10 strides (cycles) and
the step-length difference (%). A coordinator bounded by ``U0_HIP_LIMIT`` can only hold
the pair locked (|dphi| <= 0.05) at equal speed where some point inside the bounds has
both; ``docs/pair-env-notes.md`` reads the map for leg length x 1.05.

    python scripts/pair_drive_map.py --character leg_scale=1.05 --own -1,-0.8,-0.6 \\
        --other -1,-0.9 --json map.json
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from agents.analytic_coupler import make_contender
from taga_envs import pair_v0
from taga_envs.analysis.sync import summary
from taga_envs.envs.core import CONTROL_DT
from taga_envs.envs.rollout import rollout


def _levels(text: str) -> list[float]:
    return [float(x) for x in text.split(",") if x.strip()]


def _character(items: Sequence[str]) -> dict[str, float]:
    out = {}
    for item in items:
        key, _, value = item.partition("=")
        try:
            out[key.strip()] = float(value)
        except ValueError:
            raise SystemExit(f"--character: expected key=number, e.g. leg_scale=1.05, got {item!r}") from None
    return out


def drive_map(character: dict[str, float], phase_offset: float, own: Sequence[float],
              other: Sequence[float], duration: float = 40.0, seed: int = 0) -> list[dict[str, Any]]:
    """One dict per grid point: the two hip drives held, ``steady_phase_error`` (cycles,
    the last 10 strides), ``step_length_difference`` (relative) and ``fell``."""
    kwargs, _ = make_contender("pulse+eq5")
    steps = int(round(duration / CONTROL_DT))
    rows = []
    for u1 in other:
        for u0 in own:
            drives = {"biped_0": np.array([u0], np.float32), "biped_1": np.array([u1], np.float32)}
            env = pair_v0.parallel_env(**{**kwargs, "action_mode": "level"}, character=character,
                                       phase_offset=phase_offset, max_cycles=steps)
            s = summary(rollout(env, lambda obs, d=drives: d, seed=seed, steps=steps))
            rows.append({"u0_hip_0": u0, "u0_hip_1": u1, "steady_phase_error": s["steady_phase_error"],
                         "step_length_difference": s["step_length_difference"], "fell": s["fell"]})
    return rows


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--character", nargs="*", default=["leg_scale=1.05"], help="key=value of biped_1")
    parser.add_argument("--phase-offset", type=float, default=0.0, help="cycles")
    parser.add_argument("--own", type=_levels, default=_levels("-0.8,-0.5,-0.2,0.1,0.4"),
                        help="biped_0's hip drives, comma-separated")
    parser.add_argument("--other", type=_levels, default=_levels("-1,-0.8,-0.6,-0.3,0"),
                        help="biped_1's hip drives, comma-separated")
    parser.add_argument("--duration", type=float, default=40.0, help="s")
    parser.add_argument("--json", type=Path, default=None, help="also write the rows here")
    args = parser.parse_args(argv)
    rows = drive_map(_character(args.character), args.phase_offset, args.own, args.other, args.duration)
    print("| u0_hip_0 | u0_hip_1 | steady dphi (cycles) | step-length diff (%) | fell |")
    print("|---|---|---|---|---|")
    for r in rows:
        sld = r["step_length_difference"]
        print(f"| {r['u0_hip_0']:+.2f} | {r['u0_hip_1']:+.2f} | {r['steady_phase_error']:+.3f} | "
              f"{'-' if sld is None else f'{100 * sld:+.2f}'} | {r['fell']} |")
    if args.json is not None:
        args.json.write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
