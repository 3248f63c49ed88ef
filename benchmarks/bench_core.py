"""Speed benchmark of the Taga biped kernel against Gymnasium's ``BipedalWalker-v3``.

What is measured (wall-clock, ``time.perf_counter``, best of ``--repeats`` runs because
shared machines are noisy):

1. **Single biped.** ``BipedBatch(NOMINAL, dt=dt, n=1, integrator=...).step(n_steps)``
   -- the bare kernel -- and ``simulate(NOMINAL, duration=20.0)``, the full recording path
   (state sampled every 10 ms into a ``Trajectory``, metrics computed).
2. **Batch.** ``BipedBatch(NOMINAL, dt=dt, n=N, integrator=...).step(n_steps)`` for N = 1,
   16, 256, 1024. Batches of at least ``PARALLEL_MIN_BIPEDS`` bipeds are spread over the
   numba threads. Step counts are calibrated so each timed call takes about ``--target``
   seconds. Bipeds are reset (untimed) before every repeat and checked to still be
   walking afterwards (a fallen biped is frozen and would cost nothing).
3. **Peer.** ``gym.make("BipedalWalker-v3")`` with a seeded reset, random actions from
   ``env.action_space.sample()`` and a reset on termination/truncation.

Both integrators run, in the same process: RK4 at dt = 1e-4 s (the reference) and the
semi-implicit step at ``--semi-implicit-dt`` (default 1e-3 s, the largest step whose
flat-ground gait is within 0.5 % of the RK4 reference at 5e-5 s:
``results/integrator_accuracy.json``; 5e-4 s keeps every terrain family within it). The
operations per biped-step of each (``flop_count.py``, counted by running the kernel)
give the arithmetic rate reached (GFLOP/s).

How to read the figures:

* *realtime factor* (RTF) = simulated seconds per wall second. For a batch it is the
  aggregate ``N * simulated seconds / wall second``. BipedalWalker simulates 1/FPS =
  1/50 s per ``env.step``, so its RTF is ``steps_per_s / 50``.
* *RTF ratio* = Taga RTF / BipedalWalker RTF: how many times more simulated walking
  time per wall second Taga produces. This is the like-for-like comparison.
* *steps/s ratio* = Taga kernel steps/s (``N * n_steps / wall``: an RK4 step of 1e-4 s
  is four derivative evaluations, a semi-implicit step one) / BipedalWalker ``env.step``
  calls per second (one Box2D step of 1/50 s plus the gym wrappers). A Taga step covers
  20-200x less simulated time than a BipedalWalker step, so this ratio shows raw call
  throughput only, not useful simulated time.

Usage::

    python benchmarks/bench_core.py               # full run (a few minutes)
    python benchmarks/bench_core.py --quick       # smoke test
    python benchmarks/bench_core.py --json out.json

The first run compiles the numba kernels (minutes); they are cached on disk after that.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import platform
import sys
import time
from collections.abc import Callable
from typing import Any

import numba
import numpy as np

import taga_envs.model.kernel as _kernel_module
from taga_envs.model import NOMINAL, BipedBatch, simulate
from taga_envs.model.batch import PARALLEL_MIN_BIPEDS
from taga_envs.provenance import cpu_info, provenance

DT = 1e-4
"""The RK4 step (s)."""
SEMI_IMPLICIT_DT = 1e-3
"""The semi-implicit step (s): the largest that qualifies (``results/integrator_accuracy.json``)."""
BATCH_SIZES = (1, 16, 256, 1024)
SIM_DURATION = 20.0
WALKER_FPS = 50  # gymnasium.envs.box2d.bipedal_walker.FPS


# --- machine ------------------------------------------------------------------------------
def kernel_fingerprint() -> str:
    """First 12 hex digits of the sha256 of ``kernel.py``: the kernel is under active
    development, so results are only comparable between runs with the same fingerprint."""
    try:
        with open(_kernel_module.__file__, "rb") as fh:
            return hashlib.sha256(fh.read()).hexdigest()[:12]
    except OSError:
        return "unknown"


# --- timing helpers -----------------------------------------------------------------------
def best_of(fn: Callable[[], float], repeats: int) -> tuple[float, list[float]]:
    """Run ``fn`` (returns its own timed wall seconds) ``repeats`` times; (min, all)."""
    walls = [fn() for _ in range(repeats)]
    return min(walls), walls


def calibrate_steps(batch: BipedBatch, target_s: float, probe_s: float) -> int:
    """Step count for which one ``batch.step`` call takes about ``target_s`` seconds."""
    n_steps = 100
    while True:
        t0 = time.perf_counter()
        batch.step(n_steps)
        wall = time.perf_counter() - t0
        if wall >= probe_s or n_steps >= 1 << 30:
            break
        n_steps *= 4 if wall < probe_s / 8 else 2
    return max(10, round(n_steps * target_s / wall))


# --- Taga ---------------------------------------------------------------------------------
def bench_batch(n: int, target_s: float, repeats: int, probe_s: float, integrator: str = "rk4",
                dt: float = DT) -> dict[str, Any]:
    batch = BipedBatch(NOMINAL, dt=dt, n=n, integrator=integrator)
    batch.step(10)  # compile / load from cache
    n_steps = calibrate_steps(batch, target_s, probe_s)
    all_walking = True

    def once() -> float:
        nonlocal all_walking
        batch.reset()
        t0 = time.perf_counter()
        batch.step(n_steps)
        wall = time.perf_counter() - t0
        all_walking &= bool(np.all(batch.active))
        return wall

    wall, walls = best_of(once, repeats)
    steps_per_s = n * n_steps / wall
    return {
        "integrator": integrator,
        "dt": dt,
        "n": n,
        "n_steps": n_steps,
        "sim_s_per_biped": n_steps * dt,
        "parallel": n >= PARALLEL_MIN_BIPEDS,
        "wall_s_best": wall,
        "wall_s_all": walls,
        "steps_per_s": steps_per_s,
        "rtf": steps_per_s * dt,
        "all_walking": all_walking,
    }


def bench_simulate(repeats: int, integrator: str = "rk4", dt: float = DT) -> dict[str, Any]:
    simulate(NOMINAL, duration=0.1, dt=dt, integrator=integrator)  # compile / load from cache
    fell = False

    def once() -> float:
        nonlocal fell
        t0 = time.perf_counter()
        traj = simulate(NOMINAL, duration=SIM_DURATION, dt=dt, integrator=integrator)
        wall = time.perf_counter() - t0
        fell |= bool(traj.fell)
        return wall

    wall, walls = best_of(once, repeats)
    return {"integrator": integrator, "dt": dt, "duration_s": SIM_DURATION, "record_interval_s": 0.01,
            "wall_s_best": wall, "wall_s_all": walls, "rtf": SIM_DURATION / wall, "fell": fell}


# --- peer ---------------------------------------------------------------------------------
def bench_walker(target_s: float, repeats: int, seed: int = 0) -> dict[str, Any]:
    import gymnasium as gym

    env = gym.make("BipedalWalker-v3")
    env.reset(seed=seed)
    env.action_space.seed(seed)
    resets = 0

    def once() -> tuple[int, float]:
        nonlocal resets
        n = 0
        t0 = time.perf_counter()
        deadline = t0 + target_s
        while True:
            for _ in range(100):
                _, _, terminated, truncated, _ = env.step(env.action_space.sample())
                n += 1
                if terminated or truncated:
                    env.reset()
                    resets += 1
            now = time.perf_counter()
            if now >= deadline:
                return n, now - t0

    for _ in range(200):  # warm-up
        env.step(env.action_space.sample())
    runs = [once() for _ in range(repeats)]
    env.close()
    rates = [n / wall for n, wall in runs]
    steps_per_s = max(rates)
    return {"env": "BipedalWalker-v3", "fps": WALKER_FPS, "steps_per_s": steps_per_s,
            "steps_per_s_all": rates, "rtf": steps_per_s / WALKER_FPS, "resets": resets,
            "gymnasium": gym.__version__}


# --- report -------------------------------------------------------------------------------
def _integrator_rows(res: dict[str, Any]) -> list[tuple[str, list[dict[str, Any]], dict[str, Any]]]:
    """(integrator, batch rows, simulate row) of each integrator benchmarked."""
    return [("rk4", res["taga_batch"], res["taga_simulate"]),
            ("semi_implicit", res["taga_batch_semi_implicit"], res["taga_simulate_semi_implicit"])]


def print_report(res: dict[str, Any]) -> None:
    m, nb, walker = res["machine"], res["numba"], res["bipedal_walker"]
    print(f"CPU      : {m['model']} (llvm: {m['llvm_host_cpu']}), avx512f={'yes' if m['avx512f'] else 'no'}, "
          f"avx2={'yes' if m['avx2'] else 'no'}, cpus={m['usable_cpus']}/{m['logical_cpus']}")
    print(f"numba    : {nb['version']}, threads={nb['num_threads']}, threading layer={nb['threading_layer']}")
    print(f"software : python {res['python']}, numpy {res['numpy']}, gymnasium {walker['gymnasium']}, "
          f"kernel.py sha256 {res['kernel_sha256']}")
    print(f"mode     : {'quick' if res['quick'] else 'full'}, rk4 dt={DT:g} s, semi_implicit dt="
          f"{res['semi_implicit_dt']:g} s, best of {res['repeats']}, "
          f"load avg {res['loadavg_1min_start']:.2f} -> {res['loadavg_1min_end']:.2f}, "
          f"total {res['total_wall_s']:.0f} s")
    flops = res.get("flops_per_step") or {}
    if flops:
        print(f"flops    : {flops['rk4']} per RK4 biped-step, {flops['semi_implicit']} per semi-implicit "
              "biped-step (counted by flop_count.py)")
    print()
    w_rtf, w_sps = walker["rtf"], walker["steps_per_s"]
    head = (f"{'case':<38} {'steps':>10} {'wall s':>7} {'steps/s':>12} {'RTF':>10} "
            f"{'RTF/BW':>8} {'steps/BW':>9} {'GFLOP/s':>8}")
    print(head)
    print("-" * len(head))
    for integrator, rows, sim in _integrator_rows(res):
        per_step = flops.get(integrator)
        for row in rows:
            tag = f"{integrator} dt={row['dt']:g} N={row['n']}" + (" (par)" if row["parallel"] else "")
            flag = "" if row["all_walking"] else "  !fell"
            gflops = f"{row['steps_per_s'] * per_step / 1e9:>8.2f}" if per_step else f"{'':>8}"
            print(f"{tag:<38} {row['n'] * row['n_steps']:>10.3g} {row['wall_s_best']:>7.2f} "
                  f"{row['steps_per_s']:>12.4g} {row['rtf']:>10.1f} {row['rtf'] / w_rtf:>8.1f} "
                  f"{row['steps_per_s'] / w_sps:>9.0f} {gflops}{flag}")
        sim_sps = sim["rtf"] / sim["dt"]
        tag = f"{integrator} simulate(20 s, rec 10 ms)"
        print(f"{tag:<38} {SIM_DURATION / sim['dt']:>10.3g} {sim['wall_s_best']:>7.2f} "
              f"{sim_sps:>12.4g} {sim['rtf']:>10.1f} {sim['rtf'] / w_rtf:>8.1f} {sim_sps / w_sps:>9.0f}"
              f"{'':>9}{'  !fell' if sim['fell'] else ''}")
    print(f"{'BipedalWalker-v3 (random)':<38} {'':>10} {'':>7} {w_sps:>12.4g} {w_rtf:>10.1f} "
          f"{1.0:>8.1f} {1.0:>9.0f}")
    print()
    print("RTF = simulated s per wall s (batch: summed over bipeds). RTF/BW = Taga RTF / BipedalWalker RTF.")
    print("steps/BW = Taga integration steps/s / BipedalWalker env.step/s (1/50 s each).")


def finish_run(res: dict[str, Any], t_start: float, json_path: str | None,
               report: Callable[[dict[str, Any]], None]) -> int:
    """Close a benchmark run: wall time and load, the printed report, the optional JSON."""
    res["total_wall_s"] = time.perf_counter() - t_start
    res["loadavg_1min_end"] = os.getloadavg()[0]
    print(file=sys.stderr)
    report(res)
    if json_path:
        with open(json_path, "w") as fh:
            json.dump(res, fh, indent=2)
        print(f"\nwrote {json_path}")
    return 0

def env_bench_parser(description: str) -> argparse.ArgumentParser:
    """The command line shared by the env benchmarks (bench_envs, bench_pair)."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--quick", action="store_true", help="short repeats, for a smoke test")
    ap.add_argument("--json", metavar="FILE", help="also write all figures as JSON to FILE")
    ap.add_argument("--repeats", type=int, default=3, help="timed repeats per case (best is kept)")
    ap.add_argument("--seconds", type=float, default=None,
                    help="wall seconds per timed repeat (default 3, quick 0.3)")
    return ap


def env_bench_header(args: argparse.Namespace, **extra: Any) -> tuple[dict[str, Any], float, int]:
    """(result header, seconds per repeat, warm-up steps) for an env benchmark run."""
    seconds = args.seconds if args.seconds is not None else (0.3 if args.quick else 3.0)
    res: dict[str, Any] = {"quick": args.quick, "repeats": args.repeats, "seconds": seconds,
                           "python": platform.python_version(), "numpy": np.__version__, **extra,
                           "machine": cpu_info(), "provenance": provenance(),
                           "kernel_sha256": kernel_fingerprint(),
                           "loadavg_1min_start": os.getloadavg()[0]}
    return res, seconds, 20 if args.quick else 100

def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="tiny step counts, for a smoke test")
    ap.add_argument("--json", metavar="FILE", help="also write all figures as JSON to FILE")
    ap.add_argument("--repeats", type=int, default=3, help="timed repeats per case (best is kept)")
    ap.add_argument("--target", type=float, default=None,
                    help="wall seconds per Taga timed call (default 3, quick 0.1)")
    ap.add_argument("--walker-seconds", type=float, default=None,
                    help="wall seconds of BipedalWalker stepping per repeat (default 5, quick 0.5)")
    ap.add_argument("--semi-implicit-dt", type=float, default=SEMI_IMPLICIT_DT,
                    help=f"the semi-implicit integrator's step (s, default {SEMI_IMPLICIT_DT:g})")
    ap.add_argument("--no-flops", action="store_true", help="skip counting the operations per step")
    args = ap.parse_args(argv)
    target = args.target if args.target is not None else (0.1 if args.quick else 3.0)
    walker_s = args.walker_seconds if args.walker_seconds is not None else (0.5 if args.quick else 5.0)
    probe_s = min(0.3, target / 3)

    t_start = time.perf_counter()
    res: dict[str, Any] = {"quick": args.quick, "repeats": args.repeats, "dt": DT,
                           "semi_implicit_dt": args.semi_implicit_dt,
                           "python": platform.python_version(), "numpy": np.__version__,
                           "machine": cpu_info(), "provenance": provenance(),
                           "kernel_sha256": kernel_fingerprint(),
                           "loadavg_1min_start": os.getloadavg()[0]}
    print("compiling / loading kernels ...", file=sys.stderr, flush=True)
    for key, integrator, dt in (("", "rk4", DT), ("_semi_implicit", "semi_implicit", args.semi_implicit_dt)):
        rows = []
        for n in BATCH_SIZES:
            rows.append(bench_batch(n, target, args.repeats, probe_s, integrator, dt))
            print(f"  {integrator} N={n}: {rows[-1]['rtf']:.1f}x realtime", file=sys.stderr, flush=True)
        res[f"taga_batch{key}"] = rows
        res[f"taga_single{key}"] = rows[0]
        res[f"taga_simulate{key}"] = bench_simulate(args.repeats, integrator, dt)
    if not args.no_flops:
        from flop_count import count_flops

        res["flops_per_step"] = count_flops()
    try:
        layer = numba.threading_layer()
    except ValueError:  # no parallel region ran
        layer = "not initialised"
    res["numba"] = {"version": numba.__version__, "num_threads": numba.get_num_threads(),
                    "threading_layer": layer}
    res["bipedal_walker"] = bench_walker(walker_s, args.repeats)
    w = res["bipedal_walker"]
    res["ratios"] = {
        **{f"batch_N{r['n']}_rtf_vs_walker": r["rtf"] / w["rtf"] for r in res["taga_batch"]},
        **{f"batch_N{r['n']}_steps_vs_walker": r["steps_per_s"] / w["steps_per_s"]
           for r in res["taga_batch"]},
        "simulate_rtf_vs_walker": res["taga_simulate"]["rtf"] / w["rtf"],
        **{f"semi_implicit_batch_N{r['n']}_rtf_vs_walker": r["rtf"] / w["rtf"]
           for r in res["taga_batch_semi_implicit"]},
        "semi_implicit_simulate_rtf_vs_walker": res["taga_simulate_semi_implicit"]["rtf"] / w["rtf"],
        **{f"semi_implicit_vs_rk4_N{a['n']}_rtf": b["rtf"] / a["rtf"]
           for a, b in zip(res["taga_batch"], res["taga_batch_semi_implicit"], strict=True)},
    }
    return finish_run(res, t_start, args.json, print_report)


if __name__ == "__main__":
    raise SystemExit(main())
