"""PPO training speed: pair training agent steps/s against biped training steps/s, same run.

Trains ``configs/train/pair_sync.yaml`` and ``configs/train/biped_terrain.yaml`` (their
env counts, PPO settings and networks; the biped's first stage without its fixed-CPG shadow)
for ``--minutes`` of wall-clock each, one after the other, with evaluation and checkpoints
pushed past the end (they would cost the same wall time in both), and reports SB3 env steps
per second of ``learn`` from each run's ``training.json`` (pair: agent steps, 2 per pair
step). The runs go to a temporary folder.

``--shadow`` also trains ``biped_terrain.yaml``'s first stage with its shadow and replay
twice, the shadows stepped on a second thread while the learners step
(``CPGShadowVecEnv.concurrent``, the default) and one after the other, and reports the ratio.

    python benchmarks/bench_training.py [--minutes 1.5] [--pair-first] [--shadow] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # agents/

from agents import ppo  # noqa: E402
from agents.cpg_shadow import CPGShadowVecEnv  # noqa: E402

TRAIN = Path(__file__).resolve().parents[1] / "configs" / "train"
CONFIGS: dict[str, dict] = {"biped_terrain": {"shadow_fall": 0.0, "shadow_replay": 0.0}, "pair_sync": {}}
"""The measured configs and their overrides (the biped without its shadow)."""
SHADOW_RUNS = {"biped_shadow": True, "biped_shadow_sequential": False}
"""``--shadow``'s runs of ``biped_terrain.yaml`` with its shadow: label -> ``CPGShadowVecEnv.concurrent``."""


def measure(name: str, minutes: float, out_dir: Path, *, concurrent_shadow: bool = True,
            overrides: dict | None = None) -> dict[str, float]:
    """Train ``name``'s first stage for ``minutes``; its ``training.json`` (steps, wall s, steps/s)."""
    previous, CPGShadowVecEnv.concurrent = CPGShadowVecEnv.concurrent, concurrent_shadow
    try:
        run_dir = ppo.train(TRAIN / f"{name}.yaml", overrides={
            "time_limit_minutes": minutes, "out_dir": str(out_dir), "total_timesteps": 10**9,
            "checkpoint_freq": 10**9, "eval": {"eval_freq": 10**9}, "stages": [], **(overrides or {})})
    finally:
        CPGShadowVecEnv.concurrent = previous
    return json.loads((run_dir / "training.json").read_text())


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=1.5, help="wall-clock per training (default 1.5)")
    ap.add_argument("--json", default=None, help="also write the figures to this JSON file")
    ap.add_argument("--pair-first", action="store_true", help="train the pair config first")
    ap.add_argument("--shadow", action="store_true",
                    help="also biped_terrain.yaml with its shadows, concurrent and sequential")
    args = ap.parse_args(argv)
    order = list(CONFIGS)[::-1] if args.pair_first else list(CONFIGS)
    with tempfile.TemporaryDirectory() as tmp:
        res: dict = {name: measure(name, args.minutes, Path(tmp), overrides=CONFIGS[name]) for name in order}
        if args.shadow:
            for label, concurrent in SHADOW_RUNS.items():
                res[label] = measure("biped_terrain", args.minutes, Path(tmp), concurrent_shadow=concurrent)
    res["pair_over_biped"] = res["pair_sync"]["steps_per_s"] / res["biped_terrain"]["steps_per_s"]
    if args.shadow:
        res["shadow_concurrent_over_sequential"] = (res["biped_shadow"]["steps_per_s"]
                                                    / res["biped_shadow_sequential"]["steps_per_s"])
    for name in (*CONFIGS, *(SHADOW_RUNS if args.shadow else ())):
        r = res[name]
        print(f"{name:<24} {r['steps']:>9d} steps in {r['wall_clock_s']:6.1f} s "
              f"= {r['steps_per_s']:8.1f} steps/s")
    print(f"pair / biped training steps/s: {res['pair_over_biped']:.2f}")
    if args.shadow:
        ratio = res["shadow_concurrent_over_sequential"]
        print(f"shadow concurrent / sequential training steps/s: {ratio:.2f}")
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
