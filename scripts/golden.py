"""Golden digests: SHA-256 of fixed-seed runs of every layer, to prove a refactor or a
kernel restructuring changed no bit.

``python scripts/golden.py --write`` records ``tests/data/golden.json``;
``tests/system/test_golden.py`` recomputes every digest and compares. Each entry hashes the
float64 bytes of what a user sees: trajectories, batch state after stepping (serial and
threaded kernels), probes, terrain queries, coupled pairs, env episodes (single, vector,
pair, every action mode: observations, rewards, terminations, truncations, numeric
infos). The model-layer cases run under both integrators (``*_semi_implicit``).
"""

from __future__ import annotations

import argparse
import hashlib
import json
from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np

GOLDEN_PATH = Path(__file__).resolve().parents[1] / "tests" / "data" / "golden.json"


def _digest(arrays: Iterable[np.ndarray]) -> str:
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(np.asarray(a, dtype=np.float64)).tobytes())
    return h.hexdigest()


def _numeric_info(info: dict) -> list[np.ndarray]:
    out = []
    for key in sorted(info):
        value = info[key]
        if isinstance(value, np.ndarray) and value.dtype.kind in "USO":
            continue  # string arrays are not numbers
        if isinstance(value, (bool, int, float, np.number, np.bool_, np.ndarray)):
            out.append(np.atleast_1d(np.asarray(value, dtype=np.float64)))
    return out


SEMI_IMPLICIT_DT = 1e-3
"""The semi-implicit integrator's step in its digests (s). It fuses multiplies and adds,
so its digests hold on CPUs with FMA (every x86-64 since Haswell and Zen, arm64)."""


def simulate_trajectory(integrator: str = "rk4") -> str:
    from taga_envs.model import NOMINAL, Push, Slope, simulate

    dt = 1e-4 if integrator == "rk4" else SEMI_IMPLICIT_DT
    run = simulate(NOMINAL, Slope(0.05, start=1.0), duration=4.0, dt=dt,
                   pushes=[Push(150.0, 0.1, 2.0)], integrator=integrator)
    return _digest([run.time, run.state, run.ankles, run.contacts, run.torques, run.ground_forces,
                    run.double_support_time, run.work, run.right_touchdown_times,
                    run.right_touchdown_x, run.left_touchdown_times, run.left_touchdown_x,
                    [run.fell, run.diverged]])


def _batch(n: int, integrator: str = "rk4"):
    from taga_envs.model import NOMINAL, BipedBatch, Irregular, Sinusoid, Slope

    params = [NOMINAL.with_(u0=4.8 + 0.05 * i) for i in range(n)]
    terrains = [(Slope(0.08), Sinusoid(4.0, 0.05), Irregular(seed=i, roughness=0.02))[i % 3]
                for i in range(n)]
    dt = 2e-4 if integrator == "rk4" else SEMI_IMPLICIT_DT
    return BipedBatch(params, terrains, dt=dt, integrator=integrator)


def batch_step(n: int, integrator: str = "rk4") -> str:
    batch = _batch(n, integrator)
    batch.step(3000)
    return _digest([batch.state, batch.aux, batch.probe()])


def batch_record(integrator: str = "rk4") -> str:
    batch = _batch(5, integrator)
    state, obs, aux = batch.record(50, 40)
    x = np.linspace(-1.0, 6.0, 5 * 7).reshape(5, 7)
    height, slope = batch.terrain_at(x)
    return _digest([state, obs, aux, height, slope])


def _actions(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    return rng.uniform(-1.2, 1.2, shape).astype(np.float32)


def env_episode(mode: str) -> str:
    import gymnasium as gym

    import taga_envs  # noqa: F401

    env = gym.make("TagaBiped-v0", action_mode=mode, terrain="sine:3,0.04@1", init_noise=0.02)
    rng = np.random.default_rng(5)
    obs, info = env.reset(seed=3)
    out = [obs, *_numeric_info(info)]
    for _ in range(250):
        obs, reward, terminated, truncated, info = env.step(_actions(rng, env.action_space.shape))
        out += [obs, [reward, terminated, truncated], *_numeric_info(info)]
        if terminated or truncated:
            obs, info = env.reset()
            out += [obs, *_numeric_info(info)]
    return _digest(out)


def vector_episode(mode: str) -> str:
    from taga_envs.envs.vector import TagaBipedVectorEnv

    envs = TagaBipedVectorEnv(4, action_mode=mode, terrain="irregular:2,0.03", init_noise=0.05,
                              max_episode_steps=60)
    rng = np.random.default_rng(6)
    obs, info = envs.reset(seed=9)
    out = [obs]
    for _ in range(150):
        obs, reward, terminated, truncated, info = envs.step(_actions(rng, envs.action_space.shape))
        out += [obs, reward, terminated, truncated, *_numeric_info(info)]
    return _digest(out)


def pair_episode(action_mode: str) -> str:
    from taga_envs import pair_v0

    env = pair_v0.parallel_env(action_mode=action_mode, phase_offset=0.3, max_cycles=150,
                               interaction_start=1.0)
    rng = np.random.default_rng(7)
    obs, infos = env.reset(seed=4)
    out = [obs[a] for a in sorted(obs)]
    while env.agents:
        actions = {a: _actions(rng, env.action_space(a).shape) for a in env.agents}
        obs, rewards, terms, truncs, infos = env.step(actions)
        for a in sorted(obs):
            out += [obs[a], [rewards[a], terms[a], truncs[a]], *_numeric_info(infos[a])]
    return _digest(out)


def pair_batch(integrator: str) -> str:
    """Two coupled pairs (pulses, speculation, a held start) stepped by ``PairBatch``."""
    from taga_envs.model import NOMINAL, Flat
    from taga_envs.model.group import PairBatch

    dt = 2e-4 if integrator == "rk4" else SEMI_IMPLICIT_DT
    pairs = PairBatch([NOMINAL, NOMINAL.with_(u0=5.2), NOMINAL, NOMINAL.with_(u0=5.6)], Flat(), dt=dt,
                      pulse_start=1.0, integrator=integrator)
    pairs.reset(hold=np.array([0, 150, 0, 90]))
    pairs.advance(2500)
    return _digest([pairs.batch.state, pairs.batch.aux, pairs.pulses_received,
                    *(pairs.touchdowns(i) for i in range(4))])


def ptc() -> str:
    from taga_envs.analysis.ptc import phase_transition_curve

    result = phase_transition_curve(force=280.0, phases=[0.0, 0.3, 0.6, 0.9], settle=5.0, after=4.0)
    return _digest([result.old_phase, result.shift, result.fell, result.converged,
                    [result.period, result.t0], *result.advances])


def bench_biped_table() -> str:
    from agents.benchmark import bench

    rows = bench({"name": "golden", "pair": None, "out_dir": "",
                  "biped": {"duration": 3.0, "seeds": [0], "slopes": [0.0, 0.1], "terrains": ["sine:4,0.05"],
                            "irregular_seeds": [2], "pushes": {"forces": [280.0], "phases": [0.25],
                                                               "start": 1.5, "duration": 0.2}}})
    return _digest([[v for v in row.values() if isinstance(v, (int, float))] for row in rows])


CASES: dict[str, Callable[[], str]] = {
    "ptc": ptc,
    "bench_biped_table": bench_biped_table,
    "simulate": simulate_trajectory,
    "batch_serial_12": lambda: batch_step(12),
    "batch_threaded_40": lambda: batch_step(40),
    "batch_record_terrain": batch_record,
    **{f"env_{m}": (lambda m=m: env_episode(m)) for m in ("u0", "u0+gains", "u0+gains+hip")},
    **{f"vector_{m}": (lambda m=m: vector_episode(m)) for m in ("u0", "u0+gains", "u0+gains+hip")},
    **{f"pair_{m}": (lambda m=m: pair_episode(m)) for m in ("rate", "level")},
    "simulate_semi_implicit": lambda: simulate_trajectory("semi_implicit"),
    "batch_serial_12_semi_implicit": lambda: batch_step(12, "semi_implicit"),
    "batch_threaded_40_semi_implicit": lambda: batch_step(40, "semi_implicit"),
    "batch_record_terrain_semi_implicit": lambda: batch_record("semi_implicit"),
    "pair_batch_rk4": lambda: pair_batch("rk4"),
    "pair_batch_semi_implicit": lambda: pair_batch("semi_implicit"),
}


def compute() -> dict[str, str]:
    return {name: fn() for name, fn in CASES.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help=f"record {GOLDEN_PATH}")
    args = parser.parse_args()
    digests = compute()
    if args.write:
        GOLDEN_PATH.write_text(json.dumps(digests, indent=1, sort_keys=True) + "\n")
    print(json.dumps(digests, indent=1, sort_keys=True))


if __name__ == "__main__":
    main()
