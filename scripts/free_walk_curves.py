#!/usr/bin/env python
"""Stride period, length and speed of one uncoupled biped against a held hip drive.

Each (character, hip drive) is one biped of one batch, on flat ground, with no pulses
(`CLAIM_PARAMS`, the pair benchmark's): the drive u0_hip is ramped from 0 over
``--ramp`` seconds (a coordinator moves it at a bounded rate; a step from 0 to -1.5 at
the start makes bipeds fall that walk at -1.5), held for ``--hold`` seconds, and the last
``--strides`` right-to-right strides give the period (s), the stride length (m) and the
speed (m/s). A biped that fell, or whose last periods spread by more than 10 ms (no
regular gait), gets none.

A phase-locked pair walks one period; at equal step lengths it also walks one speed.
So for each character and each drive of biped_1 the script finds the nominal biped_0's
drive of the same speed (interpolated on its curve) and prints how far apart the two
free periods are there: the frequency difference that the pulses would have to entrain
for a coordinator whose drives settle at that point. ``--a2`` also walks each biped_1
character with its sensory gain a2 scaled by each factor given (the pair env's
``gate_gain_rate`` moves that factor): a lower a2 lengthens the period at every drive.
``docs/rationale/pair-coordinator.md`` reads it.

    python scripts/free_walk_curves.py --character leg_scale=0.95 leg_scale=1.05 --json curves.json
    python scripts/free_walk_curves.py --character leg_scale=0.955 --a2 0.85,0.9,0.95,1
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from agents.analytic_coupler import make_contender
from taga_envs.envs.gate import GATE_GAIN
from taga_envs.envs.mismatch import character_text, parse_character
from taga_envs.model import BipedParams, Flat
from taga_envs.model.group import CHUNK_DT, PairBatch, character_params

IRREGULAR_S = 0.01
"""Spread (std, s) of the last periods above which a gait is not regular."""


def _levels(text: str) -> list[float]:
    return [float(x) for x in text.split(",") if x.strip()]


def _character(text: str) -> dict[str, float]:
    """``"leg_scale=0.95,mass_scale=1.05"`` -> a character dict (``"nominal"``: {})."""
    if text == "nominal":
        return {}
    try:
        return parse_character(text)
    except ValueError as err:
        raise SystemExit(f"--character: {err}") from None


def scaled_a2(params: BipedParams, factor: float) -> BipedParams:
    """``params`` with the sensory gain a2 times ``factor``."""
    factors = [1.0] * 8
    factors[GATE_GAIN] = float(factor)
    return params.with_(feedback=params.feedback.scaled(factors))


def free_walk(characters: Sequence[dict[str, float]], drives: Sequence[float], *, ramp: float = 12.0,
              hold: float = 20.0, strides: int = 7,
              a2_factors: Sequence[float] = (1.0,)) -> list[dict[str, Any]]:
    """One dict per (character, a2 factor, drive): ``period`` (s), ``stride_length`` (m),
    ``speed`` (m/s), None where the biped fell or walked no regular gait. The nominal
    character (``{}``) walks with a2 as it is only."""
    kwargs, _ = make_contender("pulse+eq5")
    params, keys = [], []
    for character in characters:
        for factor in (a2_factors if character else (1.0,)):
            biped = scaled_a2(character_params(kwargs["params"], character), factor)
            for u in drives:
                params.append(biped)
                keys.append((character, float(factor), float(u)))
    if len(params) % 2:  # a PairBatch holds pairs; the spare biped is not reported
        params.append(params[-1])
    limit = max(1.0, max(abs(u) for u in drives))
    sim = PairBatch(params, Flat(), pulse_amplitude=0.0, u0_hip_limit=limit)
    sim.reset()
    target = np.array([u for _, _, u in keys] + [0.0] * (len(params) - len(keys)))
    chunks_per_update = 50  # the drive moves every 0.1 s
    n_updates = max(1, int(round(ramp / (chunks_per_update * CHUNK_DT))))
    for k in range(n_updates):
        sim.set_u0_hip(target * (k + 1) / n_updates)
        sim.advance(chunks_per_update)
    sim.advance(int(round(hold / CHUNK_DT)))
    fell, diverged = sim.ended()
    rows = []
    for i, (character, factor, u) in enumerate(keys):
        touchdowns = np.array(sim.events[i][0]).reshape(-1, 2)[-(strides + 1):]
        periods, lengths = np.diff(touchdowns[:, 0]), np.diff(touchdowns[:, 1])
        regular = not (fell[i] or diverged[i]) and len(periods) == strides and periods.std() <= IRREGULAR_S
        period = float(periods.mean()) if regular else None
        length = float(lengths.mean()) if regular else None
        rows.append({"character": character, "a2_factor": factor, "u0_hip": u, "period": period,
                     "stride_length": length,
                     "speed": None if period is None else length / period})
    return rows


def period_gaps(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """``rows`` with ``nominal_u0_hip``, the nominal drive of the same speed (interpolated),
    and ``period_gap``, the row's period over the nominal one there, minus 1: both None for
    the nominal rows, for points without a regular gait and outside the nominal curve."""
    nominal = [r for r in rows if not r["character"] and r["period"] is not None]
    if len(nominal) < 2:
        raise SystemExit("the nominal biped walks at fewer than two of the drives: nothing to compare with")
    speed = np.array([r["speed"] for r in nominal])
    order = np.argsort(speed)
    speed = speed[order]
    drive = np.array([r["u0_hip"] for r in nominal])[order]
    period = np.array([r["period"] for r in nominal])[order]
    out = []
    for r in rows:
        if not r["character"] or r["period"] is None or not speed[0] <= r["speed"] <= speed[-1]:
            out.append({**r, "nominal_u0_hip": None, "period_gap": None})
            continue
        gap = r["period"] / np.interp(r["speed"], speed, period) - 1.0
        nominal_drive = float(np.interp(r["speed"], speed, drive))
        out.append({**r, "nominal_u0_hip": nominal_drive, "period_gap": float(gap)})
    return out


def _cell(value: float | None, fmt: str, scale: float = 1.0) -> str:
    return "-" if value is None else format(scale * value, fmt)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--character", nargs="*", default=["leg_scale=0.95", "leg_scale=1.05"],
                        help="biped_1 characters, each key=value[,key=value] (the nominal one is added)")
    parser.add_argument("--drives", type=_levels, default=[round(0.2 * k, 1) for k in range(-10, 9)],
                        help="hip drives u0_hip, comma-separated (default -2 to 1.6 in steps of 0.2)")
    parser.add_argument("--a2", type=_levels, default=[1.0],
                        help="factors on biped_1's sensory gain a2, comma-separated (default 1)")
    parser.add_argument("--ramp", type=float, default=12.0, help="s from 0 to the drive")
    parser.add_argument("--hold", type=float, default=20.0, help="s at the drive before the strides are read")
    parser.add_argument("--strides", type=int, default=7, help="strides averaged")
    parser.add_argument("--json", type=Path, default=None, help="also write the rows here")
    args = parser.parse_args(argv)
    characters = [{}, *[c for c in map(_character, args.character) if c]]
    if not args.a2 or not all(0.5 <= f <= 1.5 for f in args.a2):
        raise SystemExit(f"--a2: factors in [0.5, 1.5], got {args.a2}")
    walked = free_walk(characters, args.drives, ramp=args.ramp, hold=args.hold, strides=args.strides,
                       a2_factors=args.a2)
    rows = period_gaps(walked)
    print("| character | a2 factor | u0_hip | period (s) | stride (m) | speed (m/s) "
          "| nominal u0_hip, same speed | period gap (%) |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        name = character_text(r["character"]) or "nominal"
        print(f"| {name} | {r['a2_factor']:.3g} | {r['u0_hip']:+.2f} | {_cell(r['period'], '.4f')} | "
              f"{_cell(r['stride_length'], '.4f')} | {_cell(r['speed'], '.4f')} | "
              f"{_cell(r['nominal_u0_hip'], '+.2f')} | {_cell(r['period_gap'], '+.2f', 100.0)} |")
    if args.json is not None:
        args.json.write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
