"""RLlib sampling benchmark: the native vector env against RLlib's default vectorization.

What is measured (wall-clock, best of ``--repeats``), all in one run on one machine:

1. ``TagaBiped-v0`` sampled by an RLlib PPO env runner (new API stack, random-init
   policy, ``explore=True``) for N envs per runner, once with
   ``gym_env_vectorize_mode="vector_entry_point"`` (one ``TagaBipedVectorEnv``, one
   kernel call per runner step) and once with RLlib's default ``"sync"`` mode (N
   single envs in a Gymnasium ``SyncVectorEnv``). Ratio native / default. Both with
   ``agents.rllib_backend``'s env settings (no per-env action unsquash / clip: the envs
   clip themselves) and one torch thread; the "plain" columns repeat both with RLlib's
   default env settings.
2. The time split: the same number of vector-env steps with random actions outside
   RLlib (the env's share); the rest of the sample time is RLlib's (module forward
   pass, connectors, episode bookkeeping).
3. The peer: ``BipedalWalker-v3`` under the same RLlib config (sync vectorization).
4. 1 vs 2 remote env runners (native vector env): aggregate env-steps/s.
6. A phase transition curve (20 phases, 280 N) here in one batch vs on Ray tasks on
   this machine: the overhead, and from it the expected speed-up on k such machines.
5. PPO training steps/s, RLlib vs SB3, on ``configs/train/rllib_biped.yaml`` (biped_terrain's
   env and PPO settings without the SB3-only shadow and stages: 16 bipeds, rollouts of 256
   steps, 10 epochs, 128x128 policy), both running ``--train-steps`` env steps from the
   same YAML (``backend`` switched).

Usage::

    python benchmarks/bench_ray.py                  # N = 16, 64, 256 (a few minutes)
    python benchmarks/bench_ray.py --quick          # N = 16 only, short samples
    python benchmarks/bench_ray.py --json out.json

Needs the [ray] extra (its own virtualenv: ``pip install -e ".[ray]"``).
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

TAGA = "taga_envs:TagaBiped-v0"
"""The module prefix makes every Ray worker import taga_envs, which registers the env."""


def _config(env_id: str, n_envs: int, mode: str, runners: int = 0, plain: bool = False) -> Any:
    """The sampling config; ``plain``: RLlib's defaults, else ``agents.rllib_backend``'s
    settings (no per-env action unsquash / clip: both envs clip to their own Box(-1, 1))."""
    from ray.rllib.algorithms.ppo import PPOConfig

    env_settings = {} if plain else {"normalize_actions": False, "clip_actions": False}
    return (PPOConfig()
            .environment(env_id, **env_settings)
            .env_runners(num_env_runners=runners, num_envs_per_env_runner=n_envs,
                         gym_env_vectorize_mode=mode, rollout_fragment_length=64)
            .training(train_batch_size_per_learner=64 * n_envs * max(1, runners), minibatch_size=64)
            .rl_module(model_config={"fcnet_hiddens": [64, 64]}))


def _sample_rate(env_id: str, n_envs: int, mode: str, steps: int, repeats: int, plain: bool = False) -> float:
    """Env steps per second of one local env runner's ``sample``."""
    algo = _config(env_id, n_envs, mode, plain=plain).build_algo()
    try:
        runner = algo.env_runner
        runner.sample(num_timesteps=n_envs * 4, random_actions=False)  # warm up
        best = float("inf")
        for _ in range(repeats):
            start = time.perf_counter()
            runner.sample(num_timesteps=steps)
            best = min(best, time.perf_counter() - start)
        return steps / best
    finally:
        algo.stop()


def _remote_rate(n_envs: int, runners: int, steps: int, repeats: int) -> float:
    """Aggregate env steps per second of ``runners`` remote env runners sampling at once."""
    algo = _config(TAGA, n_envs, "vector_entry_point", runners).build_algo()
    try:
        group = algo.env_runner_group
        group.foreach_env_runner(lambda r: r.sample(num_timesteps=n_envs * 4), local_env_runner=False)
        best = float("inf")
        for _ in range(repeats):
            start = time.perf_counter()
            group.foreach_env_runner(lambda r: r.sample(num_timesteps=steps), local_env_runner=False)
            best = min(best, time.perf_counter() - start)
        return runners * steps / best
    finally:
        algo.stop()


def _env_only_rate(n_envs: int, steps: int) -> float:
    """Env steps per second of the native vector env alone, random actions."""
    import gymnasium as gym

    envs = gym.make_vec("TagaBiped-v0", num_envs=n_envs, vectorization_mode="vector_entry_point")
    envs.reset(seed=0)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (max(1, steps // n_envs), *envs.action_space.shape)).astype(np.float32)
    start = time.perf_counter()
    for a in actions:
        envs.step(a)
    rate = len(actions) * n_envs / (time.perf_counter() - start)
    envs.close()
    return rate


def _training_rate(backend: str, steps: int, out_dir: Path) -> float:
    """Env steps per second of a whole PPO training run (sampling and updates)."""
    from agents import ppo

    config = Path(__file__).resolve().parents[1] / "configs" / "train" / "rllib_biped.yaml"
    overrides = {"backend": backend, "total_timesteps": steps, "time_limit_minutes": None,
                 "out_dir": str(out_dir), "eval": {"eval_freq": 10**9}, "checkpoint_freq": 10**9}
    run_dir = ppo.train(config, overrides)
    return float(json.loads((run_dir / "training.json").read_text())["steps_per_s"])


def _ptc_times(n_phases: int) -> dict[str, float]:
    """Wall seconds of one PTC here (one batch) and on Ray tasks (one per CPU)."""
    from taga_envs.analysis.ptc import phase_transition_curve
    from taga_envs.analysis.tasks import TaskRunner

    phases = [k / n_phases for k in range(n_phases)]
    times = {}
    for name, tasks in (("local", TaskRunner()), ("ray", TaskRunner("local"))):
        start = time.perf_counter()
        phase_transition_curve(phases=phases, tasks=tasks)
        times[name] = time.perf_counter() - start
    cpus = os.cpu_count() or 1
    # Ray time = overhead + local time / cpus (the chunks run side by side).
    times["overhead"] = max(0.0, times["ray"] - times["local"] / cpus)
    for k in (2, 4, 8):
        times[f"speedup_{k}_machines"] = times["local"] / (times["overhead"] + times["local"] / (k * cpus))
    return times


def run(sizes: tuple[int, ...], steps_per_env: int, repeats: int, train_steps: int) -> dict[str, Any]:
    import ray
    import torch

    import taga_envs  # noqa: F401  (registers TagaBiped-v0)
    from taga_envs.precompile import compile_all

    compile_all(progress=False)
    # The local env runner's forward passes are small (N x 62 -> 64 -> 64): one torch
    # thread each beats two that contend (remote runners get OMP_NUM_THREADS=1 from Ray).
    torch.set_num_threads(1)
    ray.init(num_cpus=os.cpu_count(), include_dashboard=False, log_to_driver=False)
    rows: list[dict[str, Any]] = []
    try:
        for n in sizes:
            steps = n * steps_per_env
            native = _sample_rate(TAGA, n, "vector_entry_point", steps, repeats)
            default = _sample_rate(TAGA, n, "sync", steps, repeats)
            plain_native = _sample_rate(TAGA, n, "vector_entry_point", steps, repeats, plain=True)
            plain_default = _sample_rate(TAGA, n, "sync", steps, repeats, plain=True)
            peer = _sample_rate("BipedalWalker-v3", n, "sync", steps, repeats)
            env_only = _env_only_rate(n, steps)
            rows.append({"envs_per_runner": n, "native_steps_per_s": native, "default_steps_per_s": default,
                         "ratio": native / default, "peer_steps_per_s": peer, "native_vs_peer": native / peer,
                         "env_share": native / env_only, "plain_native_steps_per_s": plain_native,
                         "plain_default_steps_per_s": plain_default,
                         "plain_ratio": plain_native / plain_default})
        n = sizes[0]
        runner_rates = {k: _remote_rate(n, k, n * steps_per_env, repeats) for k in (1, 2)}
        with tempfile.TemporaryDirectory() as tmp:
            training = {b: _training_rate(b, train_steps, Path(tmp)) for b in ("sb3", "rllib")}
        ptc = _ptc_times(20)
    finally:
        ray.shutdown()
    remote = {"envs_per_runner": n, **{str(k): v for k, v in runner_rates.items()}}
    return {"rows": rows, "remote_runners": remote, "training_steps_per_s": training, "ptc_s": ptc}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="N = 16 only, short samples")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--train-steps", type=int, default=None,
                        help="env steps per training run (default 32768; 8192 with --quick)")
    parser.add_argument("--json", metavar="FILE")
    args = parser.parse_args()
    sizes = (16,) if args.quick else (16, 64, 256)
    load = os.getloadavg()[0]
    train_steps = args.train_steps or (8192 if args.quick else 32768)
    result = run(sizes, 16 if args.quick else 64, 1 if args.quick else args.repeats, train_steps)
    print(f"cpus={os.cpu_count()}  load avg {load:.2f} -> {os.getloadavg()[0]:.2f}")
    print(f"{'envs/runner':>11} {'native/s':>10} {'default/s':>10} {'ratio':>6} {'env share':>9} "
          f"{'BW-v3/s':>9} {'vs BW':>6} {'plain native/s':>14} {'plain default/s':>15} {'ratio':>6}")
    for r in result["rows"]:
        print(f"{r['envs_per_runner']:>11} {r['native_steps_per_s']:>10.0f} "
              f"{r['default_steps_per_s']:>10.0f} "
              f"{r['ratio']:>5.2f}x {100 * r['env_share']:>8.0f}% {r['peer_steps_per_s']:>9.0f} "
              f"{r['native_vs_peer']:>5.2f}x {r['plain_native_steps_per_s']:>14.0f} "
              f"{r['plain_default_steps_per_s']:>15.0f} {r['plain_ratio']:>5.2f}x")
    rr = result["remote_runners"]
    print(f"remote env runners ({rr['envs_per_runner']} envs each, native): 1 runner {rr['1']:.0f} steps/s, "
          f"2 runners {rr['2']:.0f} steps/s ({rr['2'] / rr['1']:.2f}x)")
    tr = result["training_steps_per_s"]
    print(f"PPO training ({train_steps} env steps, biped_terrain.yaml settings): "
          f"SB3 {tr['sb3']:.0f} steps/s, "
          f"RLlib {tr['rllib']:.0f} steps/s (RLlib / SB3 = {tr['rllib'] / tr['sb3']:.2f}x)")
    p = result["ptc_s"]
    print(f"PTC (20 phases): here {p['local']:.1f} s, Ray tasks on this machine {p['ray']:.1f} s "
          f"(overhead {p['overhead']:.1f} s); expected on 2 / 4 / 8 such machines: "
          f"{p['speedup_2_machines']:.1f}x / {p['speedup_4_machines']:.1f}x / {p['speedup_8_machines']:.1f}x")
    print("env share = the time the env alone needs for the same steps / the sample time (the rest is RLlib)")
    print("plain = RLlib's default env settings (per-env action unsquash / clip), same torch thread")
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
