"""Vector env resets cost O(k) for k envs whatever N is, and stay bit-identical to single envs.

The scaling checks count work, not seconds: the Python function calls of a reset (a
per-env Python path would grow with N), the bipeds each batched write touches, and the
terrain tables kept. Kernel calls run on one thread here (``thread_limit(1)``) so that the
thread pool's hand-offs do not enter the counts.
"""

from __future__ import annotations

import pickle
import sys
from collections.abc import Callable

import numpy as np
import pytest
from gymnasium.utils import seeding

from taga_envs.envs.biped import TagaBipedEnv
from taga_envs.envs.generators import seeded_generators
from taga_envs.envs.vector import TagaBipedVectorEnv
from taga_envs.model import BipedBatch, Irregular, Slope, parse_terrain
from taga_envs.model.dispatch import thread_limit

_CORE_ROWS = ("u0", "gain_factors", "hip_drive", "steps", "start_x", "_prev_x", "_prev_work", "_prev_td",
              "_ended", "_action_cost")
"""The core's per-env arrays (drives, step bookkeeping)."""


def _python_calls(fn: Callable[[], object]) -> int:
    """Python-level function calls (profile ``call`` events) while ``fn()`` runs."""
    count = 0

    def hook(frame: object, event: str, arg: object) -> None:
        nonlocal count
        if event == "call":
            count += 1

    previous = sys.getprofile()
    sys.setprofile(hook)
    try:
        fn()
    finally:
        sys.setprofile(previous)
    return count


def _mask(n: int, envs: list[int]) -> np.ndarray:
    mask = np.zeros(n, dtype=bool)
    mask[envs] = True
    return mask


def _irregular(rng: np.random.Generator) -> Irregular:
    return Irregular(seed=int(rng.integers(10**6)), roughness=0.02)


def _slope(rng: np.random.Generator) -> Slope:
    """A drawn slope of three grades (so that the terrain spec cache always holds it and
    its misses do not enter the call counts)."""
    return Slope(float(rng.choice((-0.04, 0.0, 0.04))), start=1.0)


def _reset_calls(n: int, **kwargs: object) -> dict[str, int]:
    """Python calls of a seeded full reset, a masked reset of 3 envs (one in the last
    block) and a step that autoresets every env, at ``num_envs = n`` (at most 2000: a
    larger step is cut into more kernel calls, ``INTERRUPT_WORK``)."""
    vec = TagaBipedVectorEnv(n, max_episode_steps=2, **kwargs)
    zero = np.zeros((n, vec.core.n_actions))
    vec.reset(seed=0)  # warm: caches, index arrays, every generator made
    vec.step(zero)
    mask = _mask(n, [0, 9, n - 1])
    vec.reset(options={"reset_mask": mask})
    calls = {"full": _python_calls(lambda: vec.reset(seed=1)),
             "masked": _python_calls(lambda: vec.reset(options={"reset_mask": mask}))}
    vec.reset(seed=2)
    vec.step(zero)
    vec.step(zero)  # every env truncated: the next step restarts all of them
    calls["autoreset"] = _python_calls(lambda: vec.step(zero))
    assert not vec._autoreset.any()
    return calls


@pytest.mark.parametrize("kwargs", [{}, {"terrain": "sine:3,0.04@1", "pushes": [(100.0, 0.1, 0.5)]}],
                         ids=["default", "tabled-terrain-and-push"])
def test_resets_without_draws_do_no_python_work_per_env(kwargs):
    """Envs whose reset draws nothing (a fixed terrain, no noise): a full reset, a masked
    reset and a step's autoreset of every env run the same Python calls at N = 64 and
    N = 1536: the per-env work is all in array operations."""
    with thread_limit(1):
        small, large = _reset_calls(64, **kwargs), _reset_calls(1536, **kwargs)
    assert small == large


def test_resets_with_draws_do_python_work_per_reset_env_only():
    """Envs that draw at reset (a callable terrain, init noise): a masked reset of 3 envs
    runs the same Python calls at N = 64 and N = 1536 (O(k) + O(1), nothing per other env)."""
    with thread_limit(1):
        small = _reset_calls(64, terrain=_slope, init_noise=0.02)
        large = _reset_calls(1536, terrain=_slope, init_noise=0.02)
    assert small["masked"] == large["masked"]
    assert large["full"] > small["full"]  # the draws of every env are per-env work, as they must be


def test_a_masked_reset_writes_only_the_envs_it_resets(monkeypatch):
    n, envs = 45, [0, 17, 40, 44]  # 45: the last block is padded; 40 is its lane 0
    vec = TagaBipedVectorEnv(n, terrain="irregular:2,0.03", init_noise=0.03)
    vec.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(5):
        obs, *_ = vec.step(rng.uniform(-1, 1, (n, 9)))
    batch, core = vec.core.batch, vec.core

    def rows() -> list[np.ndarray]:
        kernel = [a.transpose(0, 2, 1).reshape(-1, a.shape[1])[:n].copy()
                  for a in (batch.state, batch.aux, batch.params)]
        running = [getattr(core, name).reshape(n, -1).copy() for name in _CORE_ROWS]
        return kernel + running

    written: list[int] = []
    real_write = BipedBatch._write_params

    def spy(self, lanes, row_ids, values, **kw):  # noqa: ANN001
        written.append(len(lanes))
        return real_write(self, lanes, row_ids, values, **kw)

    monkeypatch.setattr(BipedBatch, "_write_params", spy)
    monkeypatch.setattr(core, "observe", lambda: pytest.fail("a masked reset observed every env"))
    before = rows()
    reset_obs, info = vec.reset(options={"reset_mask": _mask(n, envs)})
    after = rows()
    assert written and set(written) == {len(envs)}  # every batched write covers the k envs alone
    for old, new in zip(before, after, strict=True):
        changed = np.flatnonzero((old != new).any(axis=1))
        assert set(changed.tolist()) <= set(envs)
    assert np.flatnonzero((before[0] != after[0]).any(axis=1)).tolist() == envs  # the states restarted
    keep = ~_mask(n, envs)
    np.testing.assert_array_equal(reset_obs[keep], obs[keep])  # the other rows as the step returned them
    monkeypatch.undo()
    np.testing.assert_array_equal(reset_obs, vec.core.observe()["obs"])  # and as a fresh observation
    assert info["_distance"].tolist() == _mask(n, envs).tolist()


def test_partial_resets_equal_single_envs_with_the_same_seeds():
    """Env i of the vector env, reset in part (its generator going on, or seeded anew) and
    autoreset, stays bit-identical to a single env seeded ``seed + i`` given the same calls."""
    n, steps, seed = 5, 70, 11
    kwargs = dict(terrain=_irregular, init_noise=0.02, max_episode_steps=25)
    plan = {9: ([1, 3], None), 30: ([0, 2, 4], [50, None, 52, None, 54]), 47: ([4], 7)}
    rng = np.random.default_rng(2)
    actions = rng.uniform(-1, 1, (steps, n, 9)).astype(np.float32)
    vec = TagaBipedVectorEnv(n, **kwargs)
    singles = [TagaBipedEnv(**kwargs) for _ in range(n)]
    vec_obs, _ = vec.reset(seed=seed)
    for i, single in enumerate(singles):
        np.testing.assert_array_equal(single.reset(seed=seed + i)[0], vec_obs[i])
    done = [False] * n
    for t in range(steps):
        vec_obs, vec_reward, *_ = vec.step(actions[t])
        for i, single in enumerate(singles):
            if done[i]:  # NEXT_STEP autoreset: the vector env restarts it on this step
                obs, reward, done[i] = single.reset()[0], 0.0, False
            else:
                obs, reward, terminated, truncated, _ = single.step(actions[t, i])
                done[i] = terminated or truncated
            np.testing.assert_array_equal(obs, vec_obs[i], err_msg=f"env {i}, step {t}")
            assert reward == vec_reward[i]
        if t not in plan:
            continue
        envs, seeds = plan[t]
        reset_obs, _ = vec.reset(seed=seeds, options={"reset_mask": _mask(n, envs)})
        for i, single in enumerate(singles):
            if i in envs:
                env_seed = seeds + i if isinstance(seeds, int) else None if seeds is None else seeds[i]
                np.testing.assert_array_equal(single.reset(seed=env_seed)[0], reset_obs[i])
                done[i] = False  # the masked reset dropped its pending autoreset
            else:
                np.testing.assert_array_equal(reset_obs[i], vec_obs[i])


def test_one_tabled_terrain_for_all_envs_keeps_one_table():
    """The same tabled terrain for every env is one table in the batch, however many envs
    full, masked and auto resets restart."""
    n, spec = 40, "sine:3,0.04@1"
    vec = TagaBipedVectorEnv(n, terrain=spec, max_episode_steps=3)
    vec.reset(seed=0)
    vec.reset(options={"reset_mask": _mask(n, [2, 30])})
    for _ in range(7):  # two rounds of autoresets
        vec.step(np.zeros((n, 9)))
    vec.reset()
    assert len(vec.core.batch.tables) == 2 + len(parse_terrain(spec).spec().table)


def test_per_env_tabled_terrains_reuse_their_tables():
    """Each env drawing a new tabled terrain per episode rewrites its own table slot: the
    tables do not grow with the number of episodes."""
    n = 4
    vec = TagaBipedVectorEnv(n, terrain=_irregular, max_episode_steps=2)
    vec.reset(seed=0)
    size = len(vec.core.batch.tables)
    for _ in range(9):  # three rounds of autoresets, new terrains each
        vec.step(np.zeros((n, 9)))
    vec.reset(options={"reset_mask": _mask(n, [1, 2])})
    table = len(_irregular(np.random.default_rng(0)).spec().table)
    assert size == len(vec.core.batch.tables) == 2 + n * table


def test_bulk_seeded_generators_are_gymnasiums():
    """``seeded_generators`` (the seeded resets' bulk hashing) gives Gymnasium's
    ``seeding.np_random(s)`` generators: the same states, draws, pickles and spawns,
    for one- to four-word seeds and, one by one, larger ones."""
    rng = np.random.default_rng(3)
    seeds = [0, 1, 2**32 - 1, 2**32, 2**64 - 1, 2**64, 2**128 - 1, 2**128, 2**200 + 7,
             *range(2, 300), *(int(s) for s in rng.integers(0, 2**63, 300))]
    made = seeded_generators(seeds)
    for seed, generator in zip(seeds, made, strict=True):
        assert generator.bit_generator.state == seeding.np_random(seed)[0].bit_generator.state, seed
    mine, theirs = made[3], seeding.np_random(seeds[3])[0]
    np.testing.assert_array_equal(mine.normal(size=6), theirs.normal(size=6))
    again = pickle.loads(pickle.dumps(mine))
    np.testing.assert_array_equal(again.normal(size=6), pickle.loads(pickle.dumps(theirs)).normal(size=6))
    assert [c.bit_generator.state for c in made[5].spawn(2)] == \
        [c.bit_generator.state for c in seeding.np_random(seeds[5])[0].spawn(2)]
