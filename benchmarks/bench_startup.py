"""Start-up benchmark: how long a new user waits for the first step.

Each case is a fresh Python process, timed from its start to its end (wall-clock):

1. *cold first step*: an empty ``NUMBA_CACHE_DIR``, ``gym.make("TagaBiped-v0")``,
   ``reset``, one ``step`` (compiles everything the env uses);
2. *cold simulate*: an empty cache, ``taga-envs simulate --duration 1``;
3. *cold compile*: an empty cache, ``taga-envs compile`` (every entry point);
4. *warm first step*: the cache of case 3, the same as case 1;
5. the peer: ``gym.make("BipedalWalker-v3")``, ``reset``, one ``step``, in the same run.

Usage::

    python benchmarks/bench_startup.py            # all cases (a few minutes on 2 cores)
    python benchmarks/bench_startup.py --warm     # warm cases and the peer only
    python benchmarks/bench_startup.py --json out.json
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

FIRST_STEP = """
import gymnasium as gym, numpy as np
import taga_envs
env = gym.make("TagaBiped-v0"); env.reset(seed=0); env.step(np.zeros(env.action_space.shape, np.float32))
"""
PEER = """
import gymnasium as gym
env = gym.make("BipedalWalker-v3"); env.reset(seed=0); env.step(env.action_space.sample())
"""
CLI = [sys.executable, "-m", "taga_envs.cli"]
TARGETS = {"cold first step": 30.0, "cold simulate --duration 1": 30.0, "cold compile": 60.0,
           "warm first step": 1.0}


def _timed(command: list[str], cache: Path) -> float:
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_")}
    env["NUMBA_CACHE_DIR"] = str(cache)
    start = time.perf_counter()
    subprocess.run(command, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def run(warm_only: bool) -> dict[str, float]:
    with tempfile.TemporaryDirectory() as tmp:
        tmp_path = Path(tmp)
        results: dict[str, float] = {}
        python = [sys.executable, "-c"]
        if not warm_only:
            results["cold first step"] = _timed([*python, FIRST_STEP], tmp_path / "a")
            results["cold simulate --duration 1"] = _timed([*CLI, "simulate", "--duration", "1"],
                                                           tmp_path / "b")
        results["cold compile"] = _timed([*CLI, "compile", "--quiet"], tmp_path / "c")
        results["warm first step"] = min(_timed([*python, FIRST_STEP], tmp_path / "c") for _ in range(3))
        results["peer: BipedalWalker-v3 first step"] = min(
            _timed([*python, PEER], tmp_path / "c") for _ in range(3))
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--warm", action="store_true", help="skip the cold first step and simulate")
    parser.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    args = parser.parse_args()
    load = os.getloadavg()[0]
    results = run(args.warm)
    peer = results["peer: BipedalWalker-v3 first step"]
    print(f"cpus={os.cpu_count()}  load avg before {load:.2f}, after {os.getloadavg()[0]:.2f}")
    print(f"{'case':36s} {'wall s':>8s} {'vs peer':>8s} {'target':>8s}")
    for name, seconds in results.items():
        target = TARGETS.get(name)
        verdict = "" if target is None else f"<= {target:g}" + (" ok" if seconds <= target else " MISSED")
        print(f"{name:36s} {seconds:8.2f} {seconds / peer:7.1f}x {verdict}")
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
