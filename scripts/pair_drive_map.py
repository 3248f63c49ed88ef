#!/usr/bin/env python
"""Which fixed hip drives let a mismatched pair walk locked and at equal step lengths.

Two maps, both with the pulses on and the benchmark's parameters ``CLAIM_PARAMS``:

* the grid (default): every pair of fixed hip drives (u0_hip of biped_0, of biped_1)
  is held for the whole episode (``action_mode level``, scaled by ``--u0-hip-limit``);
* ``--common m1,m2,...``: equation (5) runs, and on top of it the pair's mean hip drive
  is held at each m (``action_mode residual``, the same residual ``2 (m - mean u0_hip)``
  on both agents), the lever a learned residual has besides equation (5)'s own.

Per row the script prints the time to lock (s, |dphi| <= 0.05 from then on), the mean
phase difference over the last 10 strides (cycles) and the step-length difference (%).
A coordinator bounded by ``--u0-hip-limit`` can only hold the pair locked (|dphi| <=
0.05) at equal speed where some point inside the bound has both;
``docs/rationale/pair-coordinator.md`` reads the maps for leg length x 1.05 and for the common drive.

    python scripts/pair_drive_map.py --character leg_scale=1.05 --own -1,-0.8,-0.6 \\
        --other -1,-0.9 --json map.json
    python scripts/pair_drive_map.py --character mass_scale=1.1 --phase-offset 0.3,-0.3 \\
        --common 0,-1.4 --u0-hip-limit 1.8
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
from taga_envs.envs.mismatch import parse_character
from taga_envs.envs.pair import U0_HIP_INDEX, U0_HIP_LIMIT
from taga_envs.envs.rollout import rollout


def _levels(text: str) -> list[float]:
    return [float(x) for x in text.split(",") if x.strip()]


def _character(items: Sequence[str]) -> dict[str, float]:
    try:
        return parse_character(",".join(items))
    except ValueError as err:
        raise SystemExit(f"--character: {err}") from None


def _row(env: Any, policy: Any, steps: int, seed: int, **fields: Any) -> dict[str, Any]:
    s = summary(rollout(env, policy, seed=seed, steps=steps))
    return {**fields, "time_to_lock": s["time_to_lock"], "steady_phase_error": s["steady_phase_error"],
            "step_length_difference": s["step_length_difference"], "fell": s["fell"]}


def drive_map(character: dict[str, float], phase_offset: float, own: Sequence[float],
              other: Sequence[float], duration: float = 40.0, seed: int = 0,
              u0_hip_limit: float = U0_HIP_LIMIT) -> list[dict[str, Any]]:
    """One dict per grid point: the two hip drives held (within +-``u0_hip_limit``),
    ``time_to_lock`` (s or None), ``steady_phase_error`` (cycles, the last 10 strides),
    ``step_length_difference`` (relative) and ``fell``."""
    kwargs, _ = make_contender("pulse+eq5")
    steps = int(round(duration / CONTROL_DT))
    rows = []
    for u1 in other:
        for u0 in own:
            # level mode sets u0_hip = limit * a
            drives = {"biped_0": np.array([u0 / u0_hip_limit], np.float32),
                      "biped_1": np.array([u1 / u0_hip_limit], np.float32)}
            env = pair_v0.parallel_env(**{**kwargs, "action_mode": "level"}, character=character,
                                       phase_offset=phase_offset, max_cycles=steps, u0_hip_limit=u0_hip_limit)
            rows.append(_row(env, lambda obs, d=drives: d, steps, seed, u0_hip_0=u0, u0_hip_1=u1,
                             phase_offset=phase_offset))
    return rows


def common_drive_runs(character: dict[str, float], phase_offset: float, means: Sequence[float],
                      duration: float = 40.0, seed: int = 0,
                      u0_hip_limit: float = U0_HIP_LIMIT) -> list[dict[str, Any]]:
    """One dict per common drive m: equation (5) with the pair's mean hip drive held at m
    (it moves there at equation 5's rate bound, 0.5 /s); m = 0 is equation (5) alone.
    Fields as ``drive_map``'s, with ``mean_u0_hip`` for the two drives."""
    kwargs, _ = make_contender("pulse+eq5")
    steps = int(round(duration / CONTROL_DT))
    rows = []
    for m in means:
        def hold_mean(obs: dict[str, np.ndarray], m: float = m) -> dict[str, np.ndarray]:
            mean = 0.5 * (float(obs["biped_0"][U0_HIP_INDEX]) + float(obs["biped_1"][U0_HIP_INDEX]))
            residual = np.array([np.clip(2.0 * (m - mean), -1.0, 1.0)], np.float32)
            return {agent: residual for agent in obs}

        env = pair_v0.parallel_env(**{**kwargs, "action_mode": "residual"}, character=character,
                                   phase_offset=phase_offset, max_cycles=steps, u0_hip_limit=u0_hip_limit)
        rows.append(_row(env, hold_mean, steps, seed, mean_u0_hip=m, phase_offset=phase_offset))
    return rows


def _cell(value: float | None, fmt: str, scale: float = 1.0) -> str:
    return "-" if value is None else format(scale * value, fmt)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--character", nargs="*", default=["leg_scale=1.05"], help="key=value of biped_1")
    parser.add_argument("--phase-offset", type=_levels, default=[0.0], help="cycles, comma-separated")
    parser.add_argument("--own", type=_levels, default=_levels("-0.8,-0.5,-0.2,0.1,0.4"),
                        help="biped_0's hip drives, comma-separated")
    parser.add_argument("--other", type=_levels, default=_levels("-1,-0.8,-0.6,-0.3,0"),
                        help="biped_1's hip drives, comma-separated")
    parser.add_argument("--common", type=_levels, default=None,
                        help="instead of the grid: equation (5) with the pair's mean hip drive held at each")
    parser.add_argument("--u0-hip-limit", type=float, default=U0_HIP_LIMIT, help="the env's hip-drive bound")
    parser.add_argument("--duration", type=float, default=40.0, help="s")
    parser.add_argument("--json", type=Path, default=None, help="also write the rows here")
    args = parser.parse_args(argv)
    limit = args.u0_hip_limit
    drives = args.common if args.common is not None else [*args.own, *args.other]
    outside = [d for d in drives if abs(d) > limit]
    if outside:
        parser.error(f"drives {outside} are outside --u0-hip-limit {limit} (+-)")
    character = _character(args.character)
    rows: list[dict[str, Any]] = []
    for offset in args.phase_offset:
        if args.common is not None:
            rows += common_drive_runs(character, offset, args.common, args.duration, u0_hip_limit=limit)
        else:
            rows += drive_map(character, offset, args.own, args.other, args.duration, u0_hip_limit=limit)
    head = "| mean u0_hip |" if args.common is not None else "| u0_hip_0 | u0_hip_1 |"
    print(f"{head} start (cycles) | lock (s) | steady dphi (cycles) | step-length diff (%) | fell |")
    print("|---" * (head.count("|") + 4) + "|")
    for r in rows:
        drive = (f"| {r['mean_u0_hip']:+.2f} |" if args.common is not None
                 else f"| {r['u0_hip_0']:+.2f} | {r['u0_hip_1']:+.2f} |")
        sld = _cell(r["step_length_difference"], "+.2f", 100)
        print(f"{drive} {r['phase_offset']:+.2f} | {_cell(r['time_to_lock'], '.2f')} | "
              f"{_cell(r['steady_phase_error'], '+.3f')} | {sld} | {r['fell']} |")
    if args.json is not None:
        args.json.write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
