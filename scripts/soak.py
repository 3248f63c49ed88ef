"""Soak test (not a unit test): many random-action steps per env kind, memory and open files sampled.

    python scripts/soak.py [--steps 1000000] [--samples 20] [--kinds single,vector,pair,restore]

Each kind runs ``--steps`` env steps (a vector step of 8 envs counts 8) with uniform
random actions on random terrain (slopes up to +-25 %, rough ground), resetting every
ended episode. The resident set size (RSS) and the number of open file descriptors are
sampled ``--samples`` times per kind; the table reports them with the steps per second,
the episodes, the diverged ones and the count of non-finite observations. Memory that
grows with steps, or open files that pile up, show as an RSS / fd end far above the
half-way sample (the start includes one-time loading of compiled code; the terrain spec
cache fills up to its bound, ``terrain.SPEC_CACHE_BYTES``, 16 MB).

Kinds: ``single`` (TagaBiped-v0), ``vector x8`` (the native vector env, 8 envs),
``pair`` (taga_pair_v0), ``single + restore`` (TagaBiped-v0 with ``get_state`` every 10
steps and ``set_state`` of the last snapshot every 50).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field

import numpy as np

from taga_envs import pair_v0
from taga_envs.envs.biped import TagaBipedEnv
from taga_envs.envs.vector import TagaBipedVectorEnv
from taga_envs.model import Irregular, Slope, Terrain

PAGE_BYTES = os.sysconf("SC_PAGE_SIZE") if hasattr(os, "sysconf") else 4096
VECTOR_ENVS = 8
RESTORE_EVERY = 50
SNAPSHOT_EVERY = 10


def rss_mb() -> float:
    """Resident set size of this process (MB), from /proc (Linux) or the peak from getrusage."""
    try:
        with open("/proc/self/statm") as fh:
            return int(fh.read().split()[1]) * PAGE_BYTES / 1e6
    except OSError:  # not Linux: the peak is the best there is
        import resource

        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        return peak / (1e6 if sys.platform == "darwin" else 1e3)


def open_files() -> int:
    """Open file descriptors of this process (-1 where /proc/self/fd is missing)."""
    try:
        return len(os.listdir("/proc/self/fd")) - 1  # minus the one listdir holds
    except OSError:
        return -1


def random_terrain(rng: np.random.Generator) -> Terrain:
    """Half slopes of -25 % to +25 % from 2-5 m, half rough ground (roughness up to 8 cm)."""
    if rng.random() < 0.5:
        return Slope(float(rng.uniform(-0.25, 0.25)), start=float(rng.uniform(2.0, 5.0)))
    return Irregular(int(rng.integers(0, 2**31)), float(rng.uniform(0.0, 0.08)))


@dataclass
class Tally:
    """Counts of one kind's run."""

    steps: int = 0
    episodes: int = 0
    diverged: int = 0
    non_finite: int = 0
    rss: list[float] = field(default_factory=list)
    fds: list[int] = field(default_factory=list)


def single_steps(rng: np.random.Generator, restore: bool) -> Iterator[tuple[int, np.ndarray, bool, bool]]:
    """(env steps, observation, episode ended, diverged) of ``TagaBiped-v0`` forever."""
    env = TagaBipedEnv(terrain=random_terrain, action_mode="u0+gains+hip")
    env.reset(seed=int(rng.integers(2**31)))
    env.action_space.seed(int(rng.integers(2**31)))
    snapshot = env.get_state()
    n = 0
    while True:
        obs, _, terminated, truncated, info = env.step(env.action_space.sample())
        n += 1
        ended = terminated or truncated
        yield 1, obs, ended, bool(info["diverged"])
        if ended:
            env.reset()
        if restore and n % SNAPSHOT_EVERY == 0:
            snapshot = env.get_state()
        if restore and n % RESTORE_EVERY == 0:
            env.set_state(snapshot)


def vector_steps(rng: np.random.Generator) -> Iterator[tuple[int, np.ndarray, int, int]]:
    """Steps of the native vector env of ``VECTOR_ENVS`` envs (autoreset inside)."""
    env = TagaBipedVectorEnv(VECTOR_ENVS, terrain=random_terrain, action_mode="u0+gains+hip")
    env.reset(seed=int(rng.integers(2**31)))
    env.action_space.seed(int(rng.integers(2**31)))
    while True:
        obs, _, terminated, truncated, info = env.step(env.action_space.sample())
        yield VECTOR_ENVS, obs, int((terminated | truncated).sum()), int(info["diverged"].sum())


def pair_steps(rng: np.random.Generator) -> Iterator[tuple[int, np.ndarray, bool, bool]]:
    """Steps of ``taga_pair_v0`` (both agents random, reset at every end)."""
    env = pair_v0.parallel_env(terrain=random_terrain, interaction_start=1.0)
    env.reset(seed=int(rng.integers(2**31)))
    while True:
        obs, _, terms, truncs, infos = env.step({a: env.action_space(a).sample() for a in env.agents})
        ended = any(terms.values()) or any(truncs.values())
        yield 1, np.stack(list(obs.values())), ended, any(i["diverged"] for i in infos.values())
        if ended:
            env.reset()


def soak(name: str, steps: Iterator[tuple[int, np.ndarray, int, int]], total: int, samples: int) -> dict:
    """Run ``steps`` until ``total`` env steps, sampling RSS and open files ``samples`` times."""
    tally = Tally(rss=[rss_mb()], fds=[open_files()])
    every = max(1, total // max(1, samples))
    next_sample = every
    start = time.perf_counter()
    for count, obs, ended, diverged in steps:
        tally.steps += count
        tally.episodes += int(ended)
        tally.diverged += int(diverged)
        tally.non_finite += int(np.count_nonzero(~np.isfinite(obs)))
        if tally.steps >= next_sample:
            tally.rss.append(rss_mb())
            tally.fds.append(open_files())
            next_sample += every
        if tally.steps >= total:
            break
    wall = time.perf_counter() - start
    return {"kind": name, "steps": tally.steps, "steps/s": tally.steps / wall,
            "rss_start": tally.rss[0], "rss_half": tally.rss[len(tally.rss) // 2], "rss_end": tally.rss[-1],
            "rss_max": max(tally.rss),
            "fd_start": tally.fds[0], "fd_end": tally.fds[-1], "episodes": tally.episodes,
            "diverged": tally.diverged, "non_finite": tally.non_finite, "wall_s": wall}


KINDS: dict[str, tuple[str, Callable[[np.random.Generator], Iterator]]] = {
    "single": ("single", lambda rng: single_steps(rng, restore=False)),
    "vector": (f"vector x{VECTOR_ENVS}", vector_steps),
    "pair": ("pair", pair_steps),
    "restore": ("single + restore", lambda rng: single_steps(rng, restore=True)),
}


def table(rows: Sequence[dict]) -> str:
    """The rows as a Markdown table."""
    head = ("| kind | steps | steps/s | RSS start (MB) | RSS half-way (MB) | RSS end (MB) | RSS max (MB) | "
            "open files start | open files end | episodes | diverged | non-finite obs | wall (s) |")
    lines = [head, "|" + "---|" * head.count(" | ") + "---|"]
    for r in rows:
        cells = (r["kind"], r["steps"], f"{r['steps/s']:.0f}", f"{r['rss_start']:.1f}",
                 f"{r['rss_half']:.1f}", f"{r['rss_end']:.1f}", f"{r['rss_max']:.1f}", r["fd_start"],
                 r["fd_end"], r["episodes"], r["diverged"], r["non_finite"], f"{r['wall_s']:.1f}")
        lines.append("| " + " | ".join(map(str, cells)) + " |")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=float, default=1e6, help="env steps per kind (default 1e6)")
    parser.add_argument("--samples", type=int, default=20,
                        help="RSS / open-file samples per kind (default 20)")
    parser.add_argument("--kinds", default=",".join(KINDS),
                        help=f"comma-separated subset of {','.join(KINDS)}")
    parser.add_argument("--seed", type=int, default=0, help="seed of the actions and terrains (default 0)")
    args = parser.parse_args(argv)
    kinds = [k.strip() for k in args.kinds.split(",") if k.strip()]
    unknown = [k for k in kinds if k not in KINDS]
    if unknown or not args.steps >= 1 or args.samples < 1:
        parser.error(f"--kinds must be among {', '.join(KINDS)} (got {unknown}); "
                     "--steps >= 1; --samples >= 1")
    rng = np.random.default_rng(args.seed)
    rows = []
    for key in kinds:
        name, make = KINDS[key]
        rows.append(soak(name, make(rng), int(args.steps), args.samples))
        print(f"{name}: done", file=sys.stderr, flush=True)
    print(table(rows))
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        print("soak: interrupted", file=sys.stderr)
        sys.exit(130)
