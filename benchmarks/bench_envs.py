"""Speed benchmark of the ``TagaBiped-v0`` Gymnasium envs against ``BipedalWalker-v3``.

What is measured, in one run (wall-clock, ``time.perf_counter``, best of ``--repeats``
runs of about ``--seconds`` each, because shared machines are noisy):

1. **Single env.** Random actions (``env.action_space.sample()``, action space seeded),
   seeded first reset, a reset on termination/truncation (counted in the time), for

   * ``gym.make("TagaBiped-v0")`` -- the env with Gymnasium's default wrappers
     (order enforcing, passive env checker);
   * ``TagaBipedEnv()`` -- the unwrapped class;
   * ``TagaBipedEnv(dt=1e-4)`` -- the reference RK4 step of ``simulate`` (the envs
     default to 2e-4 s, the coarsest stable step, ``core.ENV_DT``); twice the kernel work
     (the control step stays 20 ms, so one ``env.step`` is still 1/50 simulated s).

2. **Native vector env.** ``gym.make_vec("TagaBiped-v0", num_envs=N,
   vectorization_mode="vector_entry_point")`` for N = 16 and 256, random actions of shape
   (N, 9) from ``envs.action_space.sample()``; autoreset is internal (next-step mode).
   The figure is the aggregate ``N * vector steps / wall``.
3. **Peer.** ``gym.make("BipedalWalker-v3")`` single env, random actions, reset on
   termination/truncation (``bench_core.bench_walker``).
4. **Vector env resets against N.** For N = 256, 4,096, 16,384 and 65,536 (``--reset-sizes``):
   ``gym.make_vec`` (make), a seeded full ``reset`` (best of ``--repeats``), one step of zero
   actions, and ``reset(options={"reset_mask": mask})`` of 1 % of the envs (best of
   ``--repeats``), with the reset time per env. A reset touches only the envs it resets, so
   the time per env should not grow with N.

How to read the figures:

* Both envs advance 1/50 simulated second per ``env.step`` (TagaBiped control step 20 ms,
  BipedalWalker ``FPS = 50``), so env steps/s is a like-for-like comparison: the ratio
  *steps/s / BipedalWalker steps/s* is also the ratio of simulated seconds per wall
  second. (Internally a TagaBiped step is 100 RK4 steps of 2e-4 s, or 200 of 1e-4 s.)
* *RTF* (realtime factor) = simulated s per wall s = ``steps_per_s / 50``.
* Issue targets: single env ratio >= 1.0 (stated against ``gym.make``; shown for the
  single-env rows at the default step), vector N=256 aggregate >= 5x BipedalWalker's single-env steps/s.
* Random actions make the biped fall now and then; the resets are part of the timed loop
  for both envs, and their counts are reported.

Usage::

    python benchmarks/bench_envs.py               # full run (about 1 minute)
    python benchmarks/bench_envs.py --quick       # smoke test
    python benchmarks/bench_envs.py --json out.json
    python benchmarks/bench_envs.py --resets-only  # part 4 alone (about 30 s)

The first ``import taga_envs`` + step in a fresh process loads numba's on-disk cache
(seconds), or compiles the kernels (minutes) when the cache is missing or stale.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable
from typing import Any

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import gymnasium as gym  # noqa: E402
import numba  # noqa: E402
import numpy as np  # noqa: E402
from bench_core import WALKER_FPS, bench_walker, env_bench_header, env_bench_parser, finish_run  # noqa: E402

import taga_envs  # noqa: E402, F401 - registers TagaBiped-v0
from taga_envs.envs.biped import TagaBipedEnv  # noqa: E402

ENV_ID = "TagaBiped-v0"
CONTROL_FPS = 50  # TagaBiped control step 20 ms
VECTOR_SIZES = (16, 256)
SINGLE_TARGET = 1.0  # single env steps/s >= 1.0x BipedalWalker
VECTOR_TARGET = 5.0  # vector N=256 aggregate >= 5x BipedalWalker single env
VECTOR_TARGET_N = 256
RESET_SIZES = (256, 4096, 16384, 65536)
RESET_FRACTION = 0.01  # the masked reset restarts 1 % of the envs (at least one)


# --- timing -------------------------------------------------------------------------------
def timed_loop(step: Callable[[], int], chunk: int, seconds: float) -> tuple[int, float]:
    """Call ``step`` (returns env steps done) in chunks of ``chunk`` calls until ``seconds``
    of wall time have passed; (env steps, wall s)."""
    n = 0
    t0 = time.perf_counter()
    deadline = t0 + seconds
    while True:
        for _ in range(chunk):
            n += step()
        now = time.perf_counter()
        if now >= deadline:
            return n, now - t0


def bench_single(name: str, make: Callable[[], gym.Env], seconds: float, repeats: int,
                 warmup: int, seed: int = 0) -> dict[str, Any]:
    """Random-action ``env.step`` calls per second of one env, best of ``repeats``."""
    env = make()
    env.reset(seed=seed)
    env.action_space.seed(seed)
    resets = 0

    def step() -> int:
        nonlocal resets
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            env.reset()
            resets += 1
        return 1

    for _ in range(warmup):
        step()
    resets = 0
    runs = [timed_loop(step, 50, seconds) for _ in range(repeats)]
    env.close()
    rates = [n / wall for n, wall in runs]
    steps_per_s = max(rates)
    total = sum(n for n, _ in runs)
    return {"case": name, "n": 1, "steps_per_s": steps_per_s, "steps_per_s_all": rates,
            "rtf": steps_per_s / CONTROL_FPS, "env_steps_timed": total, "resets": resets,
            "mean_episode_steps": total / max(resets, 1)}


def bench_vector(n: int, seconds: float, repeats: int, warmup: int, seed: int = 0) -> dict[str, Any]:
    """Aggregate env steps/s (``n * vector steps / wall``) of the native vector env."""
    envs = gym.make_vec(ENV_ID, num_envs=n, vectorization_mode="vector_entry_point")
    envs.reset(seed=seed)
    envs.action_space.seed(seed)
    ends = 0

    def step() -> int:
        nonlocal ends
        _, _, terminated, truncated, _ = envs.step(envs.action_space.sample())
        ends += int(np.count_nonzero(terminated | truncated))
        return n

    for _ in range(warmup):
        step()
    ends = 0
    runs = [timed_loop(step, 1, seconds) for _ in range(repeats)]
    envs.close()
    rates = [k / wall for k, wall in runs]
    steps_per_s = max(rates)
    total = sum(k for k, _ in runs)
    return {"case": f"make_vec N={n}", "n": n, "steps_per_s": steps_per_s, "steps_per_s_all": rates,
            "rtf": steps_per_s / CONTROL_FPS, "env_steps_timed": total, "resets": ends,
            "mean_episode_steps": total / max(ends, 1),
            "vector_steps_per_s": steps_per_s / n}


def bench_resets(n: int, repeats: int, seed: int = 0) -> dict[str, Any]:
    """Wall seconds of make, a seeded full reset, one step and a masked reset of
    ``RESET_FRACTION`` of the envs of the native vector env of ``n`` envs (default kwargs;
    the resets best of ``repeats``)."""
    t0 = time.perf_counter()
    envs = gym.make_vec(ENV_ID, num_envs=n, vectorization_mode="vector_entry_point")
    make_s = time.perf_counter() - t0
    full = []
    for r in range(repeats):
        t0 = time.perf_counter()
        envs.reset(seed=seed + r)
        full.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    envs.step(np.zeros(envs.action_space.shape, dtype=np.float32))
    step_s = time.perf_counter() - t0
    k = max(1, round(n * RESET_FRACTION))
    mask = np.zeros(n, dtype=bool)
    mask[np.linspace(0, n - 1, k).astype(np.int64)] = True  # spread over the batch
    partial = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        envs.reset(options={"reset_mask": mask})
        partial.append(time.perf_counter() - t0)
    envs.close()
    return {"n": n, "make_s": make_s, "reset_s": min(full), "reset_s_all": full,
            "reset_us_per_env": 1e6 * min(full) / n, "step_s": step_s, "partial_k": k,
            "partial_reset_s": min(partial), "partial_reset_s_all": partial,
            "partial_us_per_env": 1e6 * min(partial) / k}


# --- report -------------------------------------------------------------------------------
def print_resets(rows: list[dict[str, Any]], repeats: int) -> None:
    print(f"Vector env resets against N (default kwargs; resets best of {repeats}):")
    head = (f"{'N':>7} {'make s':>8} {'reset s':>8} {'us/env':>7} {'step s':>8} {'k (1 %)':>8} "
            f"{'reset k s':>10} {'us/env':>7}")
    print(head)
    print("-" * len(head))
    for r in rows:
        print(f"{r['n']:>7d} {r['make_s']:>8.3f} {r['reset_s']:>8.3f} {r['reset_us_per_env']:>7.1f} "
              f"{r['step_s']:>8.3f} {r['partial_k']:>8d} {r['partial_reset_s']:>10.4f} "
              f"{r['partial_us_per_env']:>7.1f}")
    print("reset s: a seeded full reset; reset k s: reset(options={'reset_mask': mask}) of k envs;")
    print("us/env: that time per reset env. step s: one step of zero actions (all N envs).")


def target_for(row: dict[str, Any]) -> float | None:
    if row["n"] == 1:  # the target is for the default step; dt = 1e-4 is shown for reference
        return None if "1e-4" in row["case"] else SINGLE_TARGET
    return VECTOR_TARGET if row["n"] == VECTOR_TARGET_N else None


def print_report(res: dict[str, Any]) -> None:
    m, nb = res["machine"], res["numba"]
    print(f"CPU      : {m['model']} (llvm: {m['llvm_host_cpu']}), avx512f={'yes' if m['avx512f'] else 'no'}, "
          f"avx2={'yes' if m['avx2'] else 'no'}, cpus={m['usable_cpus']}/{m['logical_cpus']}")
    print(f"numba    : {nb['version']}, threads={nb['num_threads']}, threading layer={nb['threading_layer']}")
    print(f"software : python {res['python']}, numpy {res['numpy']}, gymnasium {gym.__version__}, "
          f"kernel.py sha256 {res['kernel_sha256']}")
    print(f"mode     : {'quick' if res['quick'] else 'full'}, {res['seconds']:g} s per repeat, "
          f"best of {res['repeats']}, load avg {res['loadavg_1min_start']:.2f} -> "
          f"{res['loadavg_1min_end']:.2f}, total {res['total_wall_s']:.0f} s")
    print()
    if "taga" in res:
        print_speed(res)
    if "resets" in res:
        print_resets(res["resets"], res["repeats"])


def print_speed(res: dict[str, Any]) -> None:
    walker = res["bipedal_walker"]
    w_sps = walker["steps_per_s"]
    head = (f"{'case':<28} {'steps/s':>10} {'RTF':>8} {'resets':>7} {'ep len':>7} "
            f"{'x BW':>7} {'target':>7} {'met':>4}")
    print(head)
    print("-" * len(head))
    for row in res["taga"]:
        ratio = row["steps_per_s"] / w_sps
        target = target_for(row)
        t_txt = f">={target:g}" if target is not None else ""
        met = ("yes" if ratio >= target else "NO") if target is not None else ""
        print(f"{row['case']:<28} {row['steps_per_s']:>10.4g} {row['rtf']:>8.1f} {row['resets']:>7d} "
              f"{row['mean_episode_steps']:>7.0f} {ratio:>7.2f} {t_txt:>7} {met:>4}".rstrip())
    print(f"{'BipedalWalker-v3':<28} {w_sps:>10.4g} {walker['rtf']:>8.1f} {walker['resets']:>7d} "
          f"{'':>7} {1.0:>7.2f}")
    print()
    print("steps/s = env.step calls/s (vector: N * vector steps/s); both envs step 1/50 simulated s,")
    print("so x BW (= steps/s / BipedalWalker steps/s) is also the simulated-time ratio. RTF = steps/s / 50.")
    print("resets = episodes ended during the timed repeats; ep len = mean env steps per episode.")
    print()


def numba_info() -> dict[str, Any]:
    try:
        layer = numba.threading_layer()
    except ValueError:  # no parallel region ran
        layer = "not initialised"
    return {"version": numba.__version__, "num_threads": numba.get_num_threads(), "threading_layer": layer}


def main(argv: list[str] | None = None) -> int:
    ap = env_bench_parser(__doc__.splitlines()[0])
    ap.add_argument("--resets-only", action="store_true", help="run only the vector env resets against N")
    ap.add_argument("--reset-sizes", type=int, nargs="+", default=list(RESET_SIZES), metavar="N",
                    help=f"num_envs of the reset part (default {' '.join(map(str, RESET_SIZES))})")
    args = ap.parse_args(argv)

    t_start = time.perf_counter()
    res, seconds, warmup = env_bench_header(args)
    print("loading / compiling numba kernels (first step) ...", file=sys.stderr, flush=True)
    t0 = time.perf_counter()
    env = TagaBipedEnv()
    env.reset(seed=0)
    env.step(np.zeros(env.action_space.shape, dtype=np.float32))
    env.close()
    res["first_step_s"] = time.perf_counter() - t0
    print(f"  first step after {res['first_step_s']:.1f} s", file=sys.stderr, flush=True)

    singles: list[tuple[str, Callable[[], gym.Env]]] = [
        ('gym.make("TagaBiped-v0")', lambda: gym.make(ENV_ID)),
        ("TagaBipedEnv() unwrapped", lambda: TagaBipedEnv()),
        ("TagaBipedEnv(dt=1e-4)", lambda: TagaBipedEnv(dt=1e-4)),
    ]
    res["resets"] = []
    for n in args.reset_sizes:
        row = bench_resets(n, args.repeats)
        res["resets"].append(row)
        print(f"  resets N={n}: reset {row['reset_s']:.3f} s, {row['partial_k']} envs "
              f"{row['partial_reset_s']:.4f} s", file=sys.stderr, flush=True)
    if args.resets_only:
        res["numba"] = numba_info()
        return finish_run(res, t_start, args.json, print_report)
    res["taga"] = []
    for name, make in singles:
        row = bench_single(name, make, seconds, args.repeats, warmup)
        res["taga"].append(row)
        print(f"  {name}: {row['steps_per_s']:.0f} steps/s", file=sys.stderr, flush=True)
    for n in VECTOR_SIZES:
        row = bench_vector(n, seconds, args.repeats, max(2, warmup // 10))
        res["taga"].append(row)
        print(f"  {row['case']}: {row['steps_per_s']:.0f} steps/s", file=sys.stderr, flush=True)
    res["numba"] = numba_info()
    res["bipedal_walker"] = bench_walker(seconds, args.repeats)
    w_sps = res["bipedal_walker"]["steps_per_s"]
    res["walker_fps"] = WALKER_FPS
    res["ratios"] = {row["case"]: row["steps_per_s"] / w_sps for row in res["taga"]}
    res["targets"] = {row["case"]: {"target": target_for(row), "met": row["steps_per_s"] / w_sps >= t}
                      for row in res["taga"] if (t := target_for(row)) is not None}
    return finish_run(res, t_start, args.json, print_report)


if __name__ == "__main__":
    raise SystemExit(main())
