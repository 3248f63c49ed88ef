"""Speed benchmark of the ``taga_pair_v0`` PettingZoo env against PettingZoo's multiwalker.

What is measured, in one run (wall-clock, ``time.perf_counter``, best of ``--repeats``
runs of about ``--seconds`` each, because shared machines are noisy):

1. **Pair env.** ``pair_v0.parallel_env()`` (two bipeds in one ``BipedBatch`` of 2,
   dt = 2e-4 s as ``TagaBiped-v0``; touchdown pulses switch at 2 ms chunk boundaries, the
   kernel runs several chunks per call where no pulse can switch), random actions from
   each agent's seeded ``action_space(agent).sample()``, a seeded first reset and a reset
   whenever the episode ends (counted in the time); also with ``dt=1e-4`` (the default
   before) and through the AEC wrapper ``pair_v0.env()`` (one ``env.step`` per agent; the
   pair advances once per cycle).
2. **Batched pairs for training.** ``agents.sb3_pair.PairBatchSB3VecEnv`` with K = 64
   pairs (one ``PairBatch`` of 128 bipeds, the SB3 adapter training uses), random
   actions, and for comparison ``agents.sb3_vec.PairSB3VecEnv`` (64 separate pair envs).
   Their *steps/s* row counts pair steps (vector steps x K), so *x MW* compares simulated
   pair-seconds with multiwalker's simulated seconds.
3. **Peer.** ``multiwalker_v10.parallel_env()`` (``multiwalker_v9`` before PettingZoo 1.28;
   ``pettingzoo.sisl``, Box2D, 3 walkers),
   random actions, seeded reset, reset when all agents are done.

How to read the figures:

* *steps/s* = parallel ``env.step`` calls per second (AEC: full cycles, i.e. steps of
  every agent, per second). Both envs advance 1/50 simulated second per parallel step
  (pair control step 20 ms, multiwalker ``FPS = 50``), so *x MW* = steps/s ratio is also
  the ratio of simulated seconds per wall second.
* *agent-steps/s* = steps/s x number of agents (pair 2, multiwalker 3): the
  observations/actions delivered to learners per second.
* *RTF* = simulated s per wall s = steps/s / 50.

Usage::

    python benchmarks/bench_pair.py               # full run (about 1 minute)
    python benchmarks/bench_pair.py --quick       # smoke test
    python benchmarks/bench_pair.py --json out.json
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable
from typing import Any

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(1, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # agents/

import numpy as np  # noqa: E402
from bench_core import env_bench_header, env_bench_parser, finish_run  # noqa: E402
from bench_envs import timed_loop  # noqa: E402

from agents.sb3_pair import PairBatchSB3VecEnv  # noqa: E402
from agents.sb3_vec import PairSB3VecEnv  # noqa: E402
from taga_envs import pair_v0  # noqa: E402
from taga_envs.model.dispatch import thread_limit  # noqa: E402

CONTROL_FPS = 50  # pair control step 20 ms; multiwalker FPS = 50
K_PAIRS = 64


def _seed_spaces(env: Any, seed: int) -> None:
    for i, agent in enumerate(env.possible_agents):
        env.action_space(agent).seed(seed + i)


def bench_parallel(name: str, make: Callable[[], Any], seconds: float, repeats: int, warmup: int,
                   seed: int = 0) -> dict[str, Any]:
    """Random-action parallel ``env.step`` calls per second, best of ``repeats``."""
    env = make()
    env.reset(seed=seed)
    _seed_spaces(env, seed)
    n_agents = len(env.possible_agents)
    resets = 0

    def step() -> int:
        nonlocal resets
        env.step({agent: env.action_space(agent).sample() for agent in env.agents})
        if not env.agents:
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
    return {"case": name, "agents": n_agents, "steps_per_s": steps_per_s, "steps_per_s_all": rates,
            "agent_steps_per_s": steps_per_s * n_agents, "rtf": steps_per_s / CONTROL_FPS,
            "env_steps_timed": total, "resets": resets, "mean_episode_steps": total / max(resets, 1)}


def bench_aec(name: str, make: Callable[[], Any], seconds: float, repeats: int, warmup: int,
              seed: int = 0) -> dict[str, Any]:
    """Random-action AEC cycles (one step of every agent) per second, best of ``repeats``."""
    env = make()
    env.reset(seed=seed)
    _seed_spaces(env, seed)
    n_agents = len(env.possible_agents)
    resets = 0

    def cycle() -> int:
        nonlocal resets
        for _ in range(n_agents):
            agent = env.agent_selection
            _, _, term, trunc, _ = env.last()
            env.step(None if term or trunc else env.action_space(agent).sample())
            if not env.agents:
                env.reset()
                resets += 1
                break
        return 1

    for _ in range(warmup):
        cycle()
    resets = 0
    runs = [timed_loop(cycle, 50, seconds) for _ in range(repeats)]
    env.close()
    rates = [n / wall for n, wall in runs]
    steps_per_s = max(rates)
    total = sum(n for n, _ in runs)
    return {"case": name, "agents": n_agents, "steps_per_s": steps_per_s, "steps_per_s_all": rates,
            "agent_steps_per_s": steps_per_s * n_agents, "rtf": steps_per_s / CONTROL_FPS,
            "env_steps_timed": total, "resets": resets, "mean_episode_steps": total / max(resets, 1)}


def bench_vector(name: str, make: Callable[[], Any], seconds: float, repeats: int, warmup: int,
                 seed: int = 0) -> dict[str, Any]:
    """Random-action SB3 ``VecEnv.step`` calls per second, best of ``repeats``, reported as
    pair steps (vector steps x pairs) and agent steps (x 2 more)."""
    venv = make()
    venv.seed(seed)
    venv.reset()
    n_pairs = venv.num_envs // 2
    rng = np.random.default_rng(seed)
    resets = 0

    def step() -> int:
        nonlocal resets
        _, _, dones, _ = venv.step(rng.uniform(-1.0, 1.0, (venv.num_envs, 1)).astype(np.float32))
        resets += int(dones.sum()) // 2
        return n_pairs

    for _ in range(warmup):
        step()
    resets = 0
    runs = [timed_loop(step, 5, seconds) for _ in range(repeats)]
    venv.close()
    rates = [n / wall for n, wall in runs]
    steps_per_s = max(rates)
    total = sum(n for n, _ in runs)
    return {"case": name, "agents": 2 * n_pairs, "steps_per_s": steps_per_s, "steps_per_s_all": rates,
            "agent_steps_per_s": steps_per_s * 2, "rtf": steps_per_s / CONTROL_FPS,
            "env_steps_timed": total, "resets": resets, "mean_episode_steps": total / max(resets, 1),
            "vector_steps_per_s": steps_per_s / n_pairs}


def one_thread(bench: Callable[..., dict[str, Any]]) -> Callable[..., dict[str, Any]]:
    """``bench`` with the kernel on the calling thread only (128 bipeds go to the kernel's
    threads otherwise; they wait for each other at every call, so a core taken by another
    process slows all of them: this row shows the batch without that)."""

    def run(*args: Any, **kwargs: Any) -> dict[str, Any]:
        with thread_limit(1):
            return bench(*args, **kwargs)

    return run


def print_report(res: dict[str, Any]) -> None:
    m = res["machine"]
    print(f"CPU      : {m['model']} (llvm: {m['llvm_host_cpu']}), "
          f"cpus={m['usable_cpus']}/{m['logical_cpus']}")
    print(f"software : python {res['python']}, numpy {res['numpy']}, pettingzoo {res['pettingzoo']}, "
          f"kernel.py sha256 {res['kernel_sha256']}")
    print(f"mode     : {'quick' if res['quick'] else 'full'}, {res['seconds']:g} s per repeat, "
          f"best of {res['repeats']}, load avg {res['loadavg_1min_start']:.2f} -> "
          f"{res['loadavg_1min_end']:.2f}, total {res['total_wall_s']:.0f} s")
    print()
    mw = res["multiwalker"]
    head = (f"{'case':<34} {'agents':>6} {'steps/s':>9} {'agent-steps/s':>13} {'RTF':>7} "
            f"{'resets':>6} {'ep len':>7} {'x MW':>6}")
    print(head)
    print("-" * len(head))
    for row in [*res["taga_pair"], mw]:
        print(f"{row['case']:<34} {row['agents']:>6d} {row['steps_per_s']:>9.4g} "
              f"{row['agent_steps_per_s']:>13.4g} {row['rtf']:>7.1f} {row['resets']:>6d} "
              f"{row['mean_episode_steps']:>7.0f} {row['steps_per_s'] / mw['steps_per_s']:>6.2f}")
    print()
    print("steps/s = parallel env.step calls/s (AEC: full agent cycles/s); both envs step 1/50 simulated s,")
    print("so x MW (= steps/s / multiwalker steps/s) is also the simulated-time ratio. RTF = steps/s / 50.")
    print("K = 64 rows: steps/s = pair steps/s (vector steps/s x 64), agents = 128, agent-steps/s x 2.")


def multiwalker() -> tuple[str, Any]:
    """``(name, module)`` of the newest multiwalker the installed PettingZoo has: 1.28 made
    ``multiwalker_v9`` a stub that raises ``DeprecatedEnv`` and added ``multiwalker_v10``."""
    import importlib

    for version in (10, 9):
        name = f"multiwalker_v{version}"
        try:
            return name, importlib.import_module(f"pettingzoo.sisl.{name}")
        except ImportError:
            continue
    raise ImportError("pettingzoo.sisl has neither multiwalker_v10 nor multiwalker_v9")


def main(argv: list[str] | None = None) -> int:
    args = env_bench_parser(__doc__.splitlines()[0]).parse_args(argv)

    import pettingzoo
    mw_name, mw_module = multiwalker()

    t_start = time.perf_counter()
    res, seconds, warmup = env_bench_header(args, pettingzoo=pettingzoo.__version__)
    print("loading / compiling numba kernels (first step) ...", file=sys.stderr, flush=True)
    env = pair_v0.parallel_env()
    env.reset(seed=0)
    env.step({agent: np.zeros(1, np.float32) for agent in env.agents})
    env.close()

    res["taga_pair"] = []
    for name, make, fn in (
            ("pair_v0.parallel_env()", lambda: pair_v0.parallel_env(), bench_parallel),
            ("pair_v0.parallel_env(dt=1e-4)", lambda: pair_v0.parallel_env(dt=1e-4), bench_parallel),
            ("pair_v0.env() (AEC cycles)", lambda: pair_v0.env(), bench_aec),
            (f"PairBatchSB3VecEnv(K={K_PAIRS})", lambda: PairBatchSB3VecEnv(K_PAIRS), bench_vector),
            (f"PairBatchSB3VecEnv(K={K_PAIRS}), 1 thread", lambda: PairBatchSB3VecEnv(K_PAIRS),
             one_thread(bench_vector)),
            (f"PairSB3VecEnv(K={K_PAIRS}, separate)", lambda: PairSB3VecEnv(K_PAIRS), bench_vector)):
        row = fn(name, make, seconds, args.repeats, warmup)
        res["taga_pair"].append(row)
        print(f"  {name}: {row['steps_per_s']:.0f} steps/s", file=sys.stderr, flush=True)
    res["multiwalker"] = bench_parallel(f"{mw_name}.parallel_env()", mw_module.parallel_env,
                                        seconds, args.repeats, warmup)
    mw = res["multiwalker"]["steps_per_s"]
    res["ratios"] = {row["case"]: row["steps_per_s"] / mw for row in res["taga_pair"]}
    return finish_run(res, t_start, args.json, print_report)


if __name__ == "__main__":
    raise SystemExit(main())
