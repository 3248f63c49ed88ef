"""Issue 12: episode length through every path, state save and restore, no hangs
(Ctrl-C), the pair env freed, caller arrays untouched, infos of one shape, and every
bad input from the issue a clear error naming its field."""

from __future__ import annotations

import gc
import math
import os
import pickle
import signal
import subprocess
import sys
import time
import weakref
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import taga_envs  # noqa: F401  (registers TagaBiped-v0)
from taga_envs import pair_v0
from taga_envs.cli import main as cli_main
from taga_envs.envs.biped import TagaBipedEnv
from taga_envs.envs.curriculum import Curriculum
from taga_envs.envs.vector import TagaBipedVectorEnv
from taga_envs.model import (
    NOMINAL,
    BipedBatch,
    BodyParams,
    Flat,
    Push,
    Sinusoid,
    Slope,
    parse_terrain,
    simulate,
    validate_dt,
)
from taga_envs.model import batch as batch_module
from taga_envs.model.layout import AUX_ACTIVE, AUX_TD_COUNT_L, AUX_TD_COUNT_R

ROOT = Path(__file__).resolve().parents[2]
ZERO9 = np.zeros(9, np.float32)


def _curriculum() -> Curriculum:
    return Curriculum.from_dict({
        "window": 1, "advance_threshold": 0.5, "fallback_threshold": 0.2,
        "levels": [{"name": "flat", "terrain": "flat"},
                   {"name": "cliff", "terrain": {"kind": "slope", "grade": 0.6, "start": 0.5}}]})


def _run_until_done(env, action=ZERO9, limit=100_000) -> tuple[int, bool, bool, dict]:
    for n in range(1, limit + 1):
        _, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            return n, terminated, truncated, info
    raise AssertionError("episode did not end")


# --- 1. episode length ----------------------------------------------------------------------
def test_the_registered_spec_says_the_default_episode_length():
    assert gym.spec("TagaBiped-v0").max_episode_steps == 1000
    assert gym.make("TagaBiped-v0").spec.max_episode_steps == 1000


def test_gym_make_max_episode_steps_is_the_episode_length():
    env = gym.make("TagaBiped-v0", max_episode_steps=1200)
    assert env.spec.max_episode_steps == 1200
    env.reset(seed=0)
    steps, terminated, truncated, _ = _run_until_done(env)
    assert (steps, terminated, truncated) == (1200, False, True)  # not the env's old internal 1000
    short = gym.make("TagaBiped-v0", max_episode_steps=5)
    short.reset(seed=0)
    assert _run_until_done(short)[:3] == (5, False, True)


def test_the_env_kwarg_and_the_vector_env_and_make_vec_truncate_where_told():
    env = TagaBipedEnv(max_episode_steps=7)
    env.reset(seed=0)
    assert _run_until_done(env)[:3] == (7, False, True)
    for vec in (TagaBipedVectorEnv(3, max_episode_steps=7),
                gym.make_vec("TagaBiped-v0", num_envs=3, vectorization_mode="vector_entry_point",
                             max_episode_steps=7)):
        vec.reset(seed=0)
        for step in range(1, 8):
            _, _, terminated, truncated, _ = vec.step(np.zeros((3, 9)))
            assert truncated.all() == (step == 7) and not terminated.any()
    default = gym.make_vec("TagaBiped-v0", num_envs=2, vectorization_mode="vector_entry_point")
    assert default.core.max_episode_steps == 1000


def test_the_sb3_adapter_truncates_where_told():
    sb3_vec = pytest.importorskip("agents.sb3_vec")
    env = sb3_vec.TagaSB3VecEnv(2, max_episode_steps=6)
    env.reset()
    for step in range(1, 7):
        _, _, dones, infos = env.step(np.zeros((2, 9), np.float32))
        assert dones.all() == (step == 6)
    assert all(info["TimeLimit.truncated"] for info in infos)
    pairs = sb3_vec.PairSB3VecEnv(1, max_cycles=6)
    pairs.reset()
    for step in range(1, 7):
        _, _, dones, infos = pairs.step(np.zeros((2, 1), np.float32))
        assert dones.all() == (step == 6)
    assert all(info["TimeLimit.truncated"] for info in infos)


def test_the_curriculum_sees_every_episode_cut_by_a_time_limit():
    env = gym.make("TagaBiped-v0", curriculum=_curriculum(), max_episode_steps=150)
    curriculum = env.unwrapped.curriculum
    env.reset(seed=0)
    for _ in range(3):
        _run_until_done(env)
        env.reset()
    assert curriculum.episodes == 3
    # Flat walked (up), the 60 % cliff fell (down), flat again (up): as without the wrapper.
    assert curriculum.level_index == 1
    # A user's own TimeLimit around the env: its cuts are recorded at the next reset too.
    own = gym.wrappers.TimeLimit(TagaBipedEnv(curriculum=_curriculum()), 150)
    own.reset(seed=0)
    _run_until_done(own)
    own.reset()
    assert own.unwrapped.curriculum.episodes == 1 and own.unwrapped.curriculum.level_index == 1


def test_the_pair_env_max_cycles_through_the_parallel_and_the_aec_env():
    env = pair_v0.parallel_env(max_cycles=7)
    env.reset(seed=0)
    for cycle in range(1, 8):
        _, _, terms, truncs, _ = env.step({a: np.zeros(1, np.float32) for a in env.agents})
        assert all(truncs.values()) == (cycle == 7) and not any(terms.values())
    assert env.agents == []
    aec = pair_v0.env(max_cycles=7)
    aec.reset(seed=0)
    cycles = 0
    for agent in aec.agent_iter():
        _, _, termination, truncation, _ = aec.last()
        aec.step(None if termination or truncation else np.zeros(1, np.float32))
        cycles += agent == "biped_1" and not (termination or truncation)
    assert cycles == 7


# --- 2. state save and restore ----------------------------------------------------------------
def _batch_run(batch: BipedBatch, records: int) -> tuple[np.ndarray, np.ndarray]:
    S, _, A = batch.record(500, records, stop_when_done=False)  # 0.05 s per record
    return S, A


def test_a_batch_restored_continues_bit_for_bit_across_a_push_and_touchdowns():
    terrains = [Flat(), Sinusoid(4.0, 0.05, start=0.5), Slope(0.05, start=0.5)]
    batch = BipedBatch(NOMINAL, terrains, dt=1e-4)
    for i in range(3):
        batch.set_pushes(i, [Push(150.0, 0.2, 1.2)])
    batch.step(9000)  # 0.9 s: the push (1.2-1.4 s) is ahead
    snapshot = pickle.loads(pickle.dumps(batch.get_state()))
    first_S, first_A = _batch_run(batch, 30)  # to 2.4 s
    assert (first_A[-1, AUX_TD_COUNT_R] > first_A[0, AUX_TD_COUNT_R]).all()  # touchdowns inside
    assert (first_A[-1, AUX_TD_COUNT_L] > first_A[0, AUX_TD_COUNT_L]).all()
    # Meanwhile the batch gets other terrains (one tabled over the sine's table) and resets.
    batch.set_terrain(1, Sinusoid(2.0, 0.1, start=0.0))
    batch.set_terrain(2, Flat())
    batch.reset()
    batch.set_state(snapshot)
    again_S, again_A = _batch_run(batch, 30)
    np.testing.assert_array_equal(again_S, first_S)
    np.testing.assert_array_equal(again_A, first_A)
    fresh = BipedBatch(NOMINAL, Flat(), dt=1e-4, n=3)  # another batch of the same layout
    fresh.set_state(snapshot)
    fresh_S, fresh_A = _batch_run(fresh, 30)
    np.testing.assert_array_equal(fresh_S, first_S)
    np.testing.assert_array_equal(fresh_A, first_A)
    assert len(fresh.tables) < 4 * len(Sinusoid(4.0, 0.05).spec().table)  # a restore does not pile up tables


def test_a_batch_snapshot_of_one_biped_moves_to_another_lane():
    batch = BipedBatch(NOMINAL, Flat(), dt=1e-4, n=10)
    batch.set_pushes(3, [Push(120.0, 0.3, 0.5)])
    batch.step(3000)
    one = batch.get_state([3])
    expected, _ = _batch_run(batch, 10)
    batch.set_state(one, [9])
    moved, _ = _batch_run(batch, 10)
    np.testing.assert_array_equal(moved[:, 9], expected[:, 3])


def test_a_batch_refuses_a_snapshot_of_another_layout_or_params():
    batch = BipedBatch(NOMINAL, Flat(), dt=1e-4, n=2)
    snapshot = batch.get_state()
    with pytest.raises(ValueError, match="dt"):
        BipedBatch(NOMINAL, Flat(), dt=2e-4, n=2).set_state(snapshot)
    with pytest.raises(ValueError, match="BipedParams"):
        BipedBatch(NOMINAL.with_(u0=5.0), Flat(), dt=1e-4, n=2).set_state(snapshot)
    with pytest.raises(ValueError, match="holds biped 1"):
        BipedBatch(NOMINAL, Flat(), dt=1e-4, n=1).set_state(snapshot)
    with pytest.raises(ValueError, match="shape"):
        batch.set_state({**snapshot, "state": snapshot["state"][:, :30]})
    with pytest.raises(ValueError, match="'PairBatch' one"):
        pair_v0.parallel_env().sim.set_state(snapshot)


def _episode_trace(env, actions: np.ndarray) -> list[tuple]:
    """Observations, rewards, ends and infos of ``actions``, resetting at every end."""
    trace = []
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        trace.append((obs.tobytes(), reward, terminated, truncated,
                      {k: (v.tobytes() if isinstance(v, np.ndarray) else v) for k, v in info.items()}))
        if terminated or truncated:
            obs, info = env.reset()
            trace.append((obs.tobytes(), env.terrain_spec))
    return trace


def _random_slope(rng: np.random.Generator) -> Slope:
    return Slope(float(rng.uniform(-0.05, 0.05)), start=float(rng.uniform(0.5, 2.0)))


def test_the_env_restored_continues_bit_for_bit_through_a_push_an_episode_end_and_a_reset():
    kwargs = dict(terrain=_random_slope, init_noise=0.02, pushes=[Push(200.0, 0.2, 1.0)],
                  max_episode_steps=120, curriculum=None)
    env = TagaBipedEnv(**kwargs)
    env.reset(seed=5)
    actions = np.random.default_rng(0).uniform(-0.3, 0.3, (160, 9)).astype(np.float32)
    for a in actions[:40]:  # 0.8 s in: the push at 1.0-1.2 s and the time limit at 120 are ahead
        env.step(a)
    snapshot = pickle.loads(pickle.dumps(env.get_state()))
    first = _episode_trace(env, actions)
    assert any(len(t) == 2 for t in first)  # an episode ended and the next began in the window
    assert sum(t[4]["touchdowns"] != bytes(16) for t in first if len(t) == 5) > 3
    env.set_state(snapshot)
    assert _episode_trace(env, actions) == first
    other = TagaBipedEnv(**kwargs)
    other.reset(seed=99)  # another episode entirely
    other.set_state(snapshot)
    assert _episode_trace(other, actions) == first


def test_the_env_restores_its_curriculum_position():
    env = TagaBipedEnv(curriculum=_curriculum(), max_episode_steps=150)
    env.reset(seed=0)
    snapshot = env.get_state()
    _run_until_done(env)
    env.reset()
    assert env.curriculum.level_index == 1
    env.set_state(snapshot)
    assert env.curriculum.level_index == 0 and env.curriculum.episodes == 0
    with pytest.raises(ValueError, match="curriculum"):
        TagaBipedEnv().set_state(snapshot)


def test_the_vector_env_restores_all_envs_and_moves_one_env():
    kwargs = dict(terrain=_random_slope, init_noise=0.02, max_episode_steps=60,
                  pushes=[Push(150.0, 0.2, 0.6)])
    vec = TagaBipedVectorEnv(3, **kwargs)
    vec.reset(seed=11)
    actions = np.random.default_rng(1).uniform(-0.3, 0.3, (100, 3, 9))
    for a in actions[:20]:
        vec.step(a)
    everything = pickle.loads(pickle.dumps(vec.get_state()))
    one = vec.get_state(index=1)

    def trace(v, acts):
        out = []
        for a in acts:
            obs, reward, terminated, truncated, info = v.step(a)
            out.append((obs.copy(), reward.copy(), terminated.copy(), truncated.copy(),
                        v.terrain_specs))
        return out

    first = trace(vec, actions[20:])
    assert any(t[3].any() for t in first)  # autoresets inside the window
    vec.set_state(everything)
    for a, b in zip(trace(vec, actions[20:]), first, strict=True):
        for x, y in zip(a, b, strict=True):
            np.testing.assert_array_equal(x, y)
    moved_actions = actions[20:].copy()  # env 1's state and RNG in env 2, given env 1's actions
    moved_actions[:, 2] = moved_actions[:, 1]
    vec.set_state(everything)
    vec.set_state(one, index=2)
    for a, b in zip(trace(vec, moved_actions), first, strict=True):
        np.testing.assert_array_equal(a[0][2], b[0][1])
        assert a[1][2] == b[1][1] and a[4][2] == b[4][1]


def test_envs_refuse_snapshots_of_another_kind_or_configuration_and_stay_unchanged():
    env = TagaBipedEnv()
    env.reset(seed=0)
    vec = TagaBipedVectorEnv(2)
    vec.reset(seed=0)
    with pytest.raises(ValueError, match="TagaBipedEnv"):
        vec.set_state(env.get_state())
    with pytest.raises(ValueError, match="TagaBipedVectorEnv"):
        env.set_state(vec.get_state())
    with pytest.raises(ValueError, match="action_mode"):
        TagaBipedEnv(action_mode="u0").set_state(env.get_state())
    with pytest.raises(ValueError, match="n ="):
        TagaBipedVectorEnv(3).set_state(vec.get_state())
    with pytest.raises(ValueError, match="index"):
        vec.set_state(vec.get_state(), index=1)
    with pytest.raises(ValueError, match="snapshot must be a dict"):
        env.set_state("not a snapshot")
    before = env.get_state()
    bad = env.get_state()
    bad["core"]["batch"]["aux"] = bad["core"]["batch"]["aux"][:, :3]
    with pytest.raises(ValueError, match="aux"):
        env.set_state(bad)
    after = env.get_state()
    np.testing.assert_array_equal(after["core"]["batch"]["state"], before["core"]["batch"]["state"])
    pair = pair_v0.parallel_env()
    pair.reset(seed=0)
    with pytest.raises(ValueError, match="params"):
        pair_v0.parallel_env(character={}).set_state(pair.get_state())


def _corrupt(snapshot: dict, path: tuple, value) -> dict:
    """A deep copy of ``snapshot`` with the entry at ``path`` replaced by ``value``."""
    bad = pickle.loads(pickle.dumps(snapshot))
    holder = bad
    for key in path[:-1]:
        holder = holder[key]
    holder[path[-1]] = value
    return bad


_JUNK_RNG = {"bit_generator": "PCG64", "state": "junk"}
_NAN_STATE = np.full((1, 36), np.nan)


@pytest.mark.parametrize(("kind", "path", "value", "match"), [
    ("biped", ("rng",), _JUNK_RNG, r"set_state: rng\."),
    ("biped", ("action_space_rng",), _JUNK_RNG, "action_space_rng"),
    ("biped", ("curriculum", "level_index"), 7, "level_index"),
    ("biped", ("core", "steps"), np.array([-5]), "steps"),
    ("biped", ("core", "batch", "state"), _NAN_STATE, "state"),
    ("biped", ("episode_open",), "yes", "episode_open"),
    ("vector", ("terrain_specs",), [], "terrain_specs"),
    ("vector", ("terrains",), ["flat", "flat"], "terrains"),
    ("vector", ("autoreset",), np.zeros(1, bool), "autoreset"),
    ("vector", ("rngs",), [_JUNK_RNG, _JUNK_RNG], "rngs"),
    ("vector", ("action_space_rng",), _JUNK_RNG, "action_space_rng"),
    ("vector", ("curricula",), [{}, {}], "state"),
    ("pair", ("gate",), None, "gate"),
    ("pair", ("steps",), "abc", "steps"),
    ("pair", ("last_dx",), np.zeros(3), "last_dx"),
    ("pair", ("hip_drive",), np.zeros(3), "hip_drive"),
    ("pair", ("prev_counts",), np.zeros(7), "prev_counts"),
    ("pair", ("rng",), _JUNK_RNG, "rng"),
    ("pair", ("sim", "chunk"), "abc", "chunk"),
])
def test_a_refused_snapshot_names_its_key_and_changes_nothing(kind, path, value, match):
    """The snapshot is taken, the env steps on, then a corrupted copy is refused: the env
    must still be where it stepped to (no part of the snapshot applied)."""
    if kind == "biped":
        env = TagaBipedEnv(curriculum=_curriculum(), init_noise=0.02)
        env.reset(seed=0)
        act = ZERO9
    elif kind == "vector":
        env = TagaBipedVectorEnv(2, curriculum=_curriculum(), init_noise=0.02)
        env.reset(seed=0)
        act = np.zeros((2, 9))
    else:
        env = pair_v0.parallel_env(init_noise=0.02)
        env.reset(seed=0)
        act = {"biped_0": np.zeros(1, np.float32), "biped_1": np.zeros(1, np.float32)}
    snapshot = env.get_state()
    for _ in range(3):
        env.step(act)
    before = pickle.dumps(env.get_state())
    with pytest.raises(ValueError, match=match):
        env.set_state(_corrupt(snapshot, path, value))
    assert pickle.dumps(env.get_state()) == before
    env.set_state(snapshot)  # the good one still restores


@pytest.mark.parametrize("gate", [{}, {"action_mode": "residual", "residual_gate": "phase"}])
def test_the_pair_env_restored_continues_bit_for_bit_across_pulses_and_touchdowns(gate):
    """With the phase gate the snapshot is taken before it opens: the restored env must
    carry its phase history to open it at the same step."""
    env = pair_v0.parallel_env(interaction_start=0.5, max_cycles=2000, **gate)
    env.reset(seed=3)
    rng = np.random.default_rng(2)
    actions = rng.uniform(-1, 1, (200, 2)).astype(np.float32)
    for a in actions[:30]:
        env.step({"biped_0": a[:1], "biped_1": a[1:]})
    snapshot = pickle.loads(pickle.dumps(env.get_state()))

    def trace(e):
        out = []
        for a in actions[30:]:
            obs, rewards, _, _, infos = e.step({"biped_0": a[:1], "biped_1": a[1:]})
            out.append((obs["biped_0"].tobytes(), obs["biped_1"].tobytes(), rewards["biped_0"],
                        infos["biped_0"]["pulses_received"].tobytes(),
                        infos["biped_1"]["touchdowns"].tobytes()))
        return out, e.sim.get_state()["events"]

    assert not env._gate.open.any()
    first, events = trace(env)
    assert env.sim.pulses_received.sum() > 4 and len(events[0][0]) > 3
    assert env._gate.open.all() == bool(gate)
    env.set_state(snapshot)
    assert trace(env)[0] == first
    fresh = pair_v0.parallel_env(interaction_start=0.5, max_cycles=2000, **gate)
    fresh.set_state(snapshot)
    again, again_events = trace(fresh)
    assert again == first
    for mine, theirs in zip(again_events, events, strict=True):
        np.testing.assert_array_equal(mine[0], theirs[0])


# --- 3. no hangs -------------------------------------------------------------------------------
@pytest.mark.parametrize("dt", [1e-12, 1e-300, 5e-7])
def test_dt_is_bounded_from_below(dt):
    with pytest.raises(ValueError, match="dt"):
        validate_dt(dt)
    with pytest.raises(ValueError, match="dt"):
        TagaBipedEnv(dt=dt)


def test_control_dt_and_durations_are_bounded_from_above():
    with pytest.raises(ValueError, match="control_dt"):
        TagaBipedEnv(control_dt=1e4)
    with pytest.raises(ValueError, match="control_dt"):
        pair_v0.parallel_env(control_dt=1e4)
    with pytest.raises(ValueError, match="record_interval"):
        simulate(duration=1e5)  # 10 million samples would take 5.5 GiB
    with pytest.raises(ValueError, match="duration"):
        simulate(duration=1e6, record_interval=10.0)


def test_chunked_kernel_work_is_bit_identical_to_one_call(monkeypatch):
    def run(chunked: bool) -> tuple[np.ndarray, ...]:
        batch = BipedBatch(NOMINAL, Flat(), dt=1e-4, n=3)
        batch.set_pushes(1, [Push(2000.0, 0.3, 0.5)])  # biped 1 falls: the record stops early
        batch.set_pushes(0, [Push(2000.0, 0.3, 0.4)])
        batch.set_pushes(2, [Push(2000.0, 0.3, 0.6)])
        (batch.step_chunked if chunked else batch.step)(2000)
        record = batch.record_chunked if chunked else batch.record
        S, P, A = record(10, 3000)
        return S, P, A, batch.state.copy(), batch.aux.copy()

    whole = run(False)
    monkeypatch.setattr(batch_module, "INTERRUPT_WORK", 100)  # calls of 33 steps / 3 records
    chunked = run(True)
    assert len(whole[0]) < 3001 and not whole[2][-1, AUX_ACTIVE].any()  # it did stop early
    for a, b in zip(chunked, whole, strict=True):
        np.testing.assert_array_equal(a, b)


def test_long_env_steps_run_in_chunks_with_the_same_numbers(monkeypatch):
    from taga_envs.envs import core

    def observe() -> np.ndarray:
        env = TagaBipedEnv(dt=1e-5, control_dt=0.05)
        env.reset(seed=0)
        return np.stack([env.step(np.full(9, 0.2, np.float32))[0] for _ in range(4)])

    whole = observe()
    monkeypatch.setattr(core, "INTERRUPT_WORK", 700)
    monkeypatch.setattr(batch_module, "INTERRUPT_WORK", 700)
    np.testing.assert_array_equal(observe(), whole)


def _interrupt(args: list[str], wait_s: float = 3.0) -> tuple[int, float, str]:
    """Run the CLI in a subprocess, send SIGINT ``wait_s`` after it started main(), and
    return (exit status, seconds from SIGINT to exit, stderr)."""
    code = ("import sys; from taga_envs.cli import main; print('ready', flush=True); "
            "sys.exit(main(sys.argv[1:]))")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    proc = subprocess.Popen([sys.executable, "-c", code, *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env, cwd=ROOT)
    assert proc.stdout.readline().strip() == "ready"
    time.sleep(wait_s)
    assert proc.poll() is None, "the command ended before the interrupt"
    sent = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    return proc.returncode, time.perf_counter() - sent, err


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to a child process is POSIX")
def test_ctrl_c_stops_a_long_simulate_within_about_a_second():
    code, elapsed, err = _interrupt(["simulate", "--duration", "9000"])
    assert code == 130 and elapsed < 3.0  # ~1 s measured; slack for a loaded CI machine
    assert err.strip() == "taga-envs simulate: interrupted"


@pytest.mark.slow
@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to a child process is POSIX")
def test_ctrl_c_stops_reproduce_and_leaves_only_complete_pngs(tmp_path):
    code, elapsed, err = _interrupt(["reproduce", "all", "--out", str(tmp_path)], wait_s=5.0)
    assert code == 130 and elapsed < 3.0
    assert "Traceback" not in err and err.strip().endswith("taga-envs reproduce: interrupted")
    from PIL import Image

    for png in tmp_path.glob("*.png"):
        with Image.open(png) as image:
            image.load()  # a truncated PNG raises here
    assert not list(tmp_path.glob(".*partial"))


# --- 4. the pair env is freed ----------------------------------------------------------------------
def test_a_closed_pair_env_is_freed():
    refs = []
    for seed in range(30):
        env = pair_v0.parallel_env(max_cycles=5)
        env.reset(seed=seed)
        env.step({a: env.action_space(a).sample() for a in env.agents})
        assert env.observation_space("biped_0").shape == (71,)
        env.close()
        refs.append(weakref.ref(env))
        del env
    gc.collect()
    assert all(ref() is None for ref in refs)


# --- 5. caller arrays are never modified ----------------------------------------------------------
def test_the_vector_env_never_writes_into_the_callers_action_array():
    vec = TagaBipedVectorEnv(3, max_episode_steps=2)
    vec.reset(seed=0)
    actions = np.full((3, 9), 0.7)  # float64: the env's own dtype, so no copy by conversion
    restarts, ended = 0, np.zeros(3, bool)
    for _ in range(7):
        # A step after an end restarts those envs and ignores their actions (even NaN ones),
        # zeroing them internally; it must not zero them in the caller's array.
        actions[1, 0] = math.nan if ended[1] else 0.7
        restarts += int(ended.all())
        before = actions.copy()
        _, _, terminated, truncated, _ = vec.step(actions)
        np.testing.assert_array_equal(actions, before)
        ended = terminated | truncated
    assert restarts >= 2


def test_the_single_pair_and_sb3_envs_leave_caller_arrays_alone():
    env = TagaBipedEnv()
    env.reset(seed=0)
    action = np.full(9, 3.0)  # clipped inside, not in the caller's array
    env.step(action)
    assert (action == 3.0).all()
    pair = pair_v0.parallel_env()
    pair.reset(seed=0)
    acts = {"biped_0": np.array([5.0]), "biped_1": np.array([-5.0])}
    pair.step(acts)
    assert acts["biped_0"][0] == 5.0 and acts["biped_1"][0] == -5.0
    sb3_vec = pytest.importorskip("agents.sb3_vec")
    sb3 = sb3_vec.TagaSB3VecEnv(2, max_episode_steps=1)
    sb3.reset()
    arr = np.full((2, 9), 2.0, np.float32)
    sb3.step(arr)
    sb3.step(arr)
    assert (arr == 2.0).all()


# --- 6. infos of one shape ---------------------------------------------------------------------------
def _plain(value) -> bool:
    return isinstance(value, (bool, int, float, str, np.ndarray, np.bool_, np.number))


def test_single_env_infos_have_the_same_keys_at_reset_and_step_and_plain_values():
    env = TagaBipedEnv(terrain="slope:0.05@2+sine:8,0.05@1", curriculum=None)
    obs, reset_info = env.reset(seed=0)
    _, _, _, _, step_info = env.step(ZERO9)
    assert set(reset_info) == set(step_info)
    assert all(_plain(v) for info in (reset_info, step_info) for v in info.values())
    terrain = env.core.batch.terrains[0]
    assert "terrain" not in reset_info  # a string: TorchRL's spec readers take numbers only
    assert parse_terrain(env.terrain_spec) == terrain
    assert reset_info["distance"] == 0.0 and reset_info["fell"] is False
    with_curriculum = TagaBipedEnv(curriculum=_curriculum())
    _, reset_info = with_curriculum.reset(seed=0)
    _, _, _, _, step_info = with_curriculum.step(ZERO9)
    assert set(reset_info) == set(step_info) == {*env.reset()[1], "level"}


def test_vector_env_infos_match_the_single_env_keys_with_masks():
    single = TagaBipedEnv()
    keys = set(single.reset(seed=0)[1])
    vec = TagaBipedVectorEnv(2, terrain=[Flat(), "irregular:3,0.02"], max_episode_steps=2)
    _, reset_info = vec.reset(seed=0)
    infos = [reset_info] + [vec.step(np.zeros((2, 9)))[4] for _ in range(3)]  # with an autoreset
    for info in infos:
        assert {k for k in info if not k.startswith("_")} == keys
        assert all(info[f"_{k}"].all() for k in keys)
        assert all(isinstance(v, np.ndarray) and len(v) == 2 for v in info.values())
    assert all(info[k].dtype.kind in "biuf" for info in infos for k in info)  # numbers and bools only
    assert vec.terrain_specs == ("flat", "irregular:3,0.02@3.0")


def test_pair_env_infos_have_the_same_keys_at_reset_and_step():
    env = pair_v0.parallel_env(terrain="slope:0.02")
    _, reset_infos = env.reset(seed=0)
    _, _, _, _, step_infos = env.step({a: np.zeros(1, np.float32) for a in env.agents})
    for agent in ("biped_0", "biped_1"):
        assert set(reset_infos[agent]) == set(step_infos[agent])
        assert all(_plain(v) for v in step_infos[agent].values())
        assert step_infos[agent]["terrain"] == "slope:0.02@3.0"


# --- 7. bad inputs of the issue ------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["target_speed", "max_episode_steps", "init_noise", "control_dt"])
@pytest.mark.parametrize("value", [True, False])
def test_bools_are_not_numbers(name, value):
    with pytest.raises(TypeError, match=name) as info:
        TagaBipedEnv(**{name: value})
    assert isinstance(info.value, ValueError)  # also a ValueError, as the envs raised before


def test_numpy_scalars_are_numbers():
    env = TagaBipedEnv(control_dt=np.float32(0.02), max_episode_steps=np.int64(5),
                       init_noise=np.float32(0.01), target_speed=np.float64(1.2), dt=np.float32(1e-4))
    env.reset(seed=0)
    assert _run_until_done(env)[:3] == (5, False, True)
    assert type(BodyParams(hip_mass=np.float32(40.0)).hip_mass) is float
    pair_v0.parallel_env(max_cycles=np.int64(3), pulse_amplitude=np.float32(-0.5), pulse=np.bool_(True))


@pytest.mark.parametrize("make", [
    lambda: BodyParams(hip_mass=10**400), lambda: TagaBipedEnv(target_speed=10**400),
    lambda: TagaBipedEnv(control_dt=10**400), lambda: Push(10**400, 0.1, 1.0),
    lambda: TagaBipedEnv(max_episode_steps=10**400), lambda: Slope(10**400),
])
def test_ints_beyond_the_float_range_give_value_errors(make):
    with pytest.raises(ValueError) as info:
        make()
    assert not isinstance(info.value, OverflowError) and len(str(info.value)) < 300


@pytest.mark.parametrize("pushes", [None, 1, True, "", "280:0.2@8.3", [5], [(1.0, 2.0)], [Push(1, 1, 1)] * 5])
def test_bad_pushes_name_the_field(pushes):
    with pytest.raises(ValueError, match="pushes"):
        TagaBipedEnv(pushes=pushes)
    with pytest.raises(ValueError, match="pushes"):
        TagaBipedVectorEnv(2, pushes=pushes)


@pytest.mark.parametrize("action", ["abc", "0.5", b"1", 1 + 2j, {"a": 1}, object(), None, [True] * 9,
                                    np.array(["1"] * 9), np.full(9, 1j), [0.1] * 8 + [None]])
def test_bad_actions_name_the_field_in_every_env(action):
    env = TagaBipedEnv()
    env.reset(seed=0)
    with pytest.raises((ValueError, TypeError), match="action"):
        env.step(action)
    env.step(ZERO9)  # the env still works
    vec = TagaBipedVectorEnv(2)
    vec.reset(seed=0)
    with pytest.raises((ValueError, TypeError), match="actions"):
        vec.step([action, action])
    pair = pair_v0.parallel_env()
    pair.reset(seed=0)
    with pytest.raises((ValueError, TypeError), match="action"):
        pair.step({"biped_0": action, "biped_1": np.zeros(1)})


def test_seeds_are_checked_and_numpy_ints_seed_like_ints():
    env = TagaBipedEnv(init_noise=0.05)
    for seed in ("abc", -1, 1.5, True, [1]):
        with pytest.raises(ValueError, match="seed"):
            env.reset(seed=seed)
    assert (env.reset(seed=np.int64(4))[0] == env.reset(seed=4)[0]).all()
    pair = pair_v0.parallel_env(init_noise=0.05)
    with pytest.raises(ValueError, match="seed"):
        pair.reset(seed="abc")
    assert (pair.reset(seed=np.int64(4))[0]["biped_0"] == pair.reset(seed=4)[0]["biped_0"]).all()
    with pytest.raises(ValueError, match=r"seed\[1\]"):
        TagaBipedVectorEnv(2).reset(seed=[0, "x"])


@pytest.mark.parametrize("spec", ["flat:@1e999", "slope:0.05@", "slope:nan", "sine:8,inf", "slope:0.1@3@4",
                                  "flat+", "hill:0.1", "irregular:1.5", "irregular:-1"])
def test_bad_terrain_specs_name_the_terrain(spec):
    with pytest.raises(ValueError, match="terrain|Irregular"):
        TagaBipedEnv(terrain=spec)


def test_a_curriculum_level_with_five_pushes_is_refused_at_load(tmp_path):
    path = tmp_path / "pushy.yaml"
    pushes = "\n".join(f"      - {{force: 100, duration: 0.1, start: {i + 1}}}" for i in range(5))
    path.write_text("window: 2\nadvance_threshold: 0.8\nfallback_threshold: 0.2\nlevels:\n"
                    "  - name: flat\n    terrain: flat\n  - name: shoved\n    terrain: flat\n"
                    f"    pushes:\n{pushes}\n")
    with pytest.raises(ValueError, match=rf"^{path}: levels\[1\]\.pushes: 5 pushes; at most 4"):
        TagaBipedEnv(curriculum=str(path))
    with pytest.raises(ValueError, match="cannot read"):
        TagaBipedEnv(curriculum=str(tmp_path / "missing.yaml"))


def test_gym_make_with_a_non_string_render_mode_names_it():
    for mode in (1, ["human"], "rgb"):
        with pytest.raises(ValueError, match="render_mode"):
            gym.make("TagaBiped-v0", render_mode=mode)
    with pytest.raises(ValueError, match="render_mode"):
        pair_v0.parallel_env(render_mode=1)


@pytest.mark.parametrize("args", [
    ["bench", "--config", "MISSING.yaml"], ["simulate", "--dt", "1e-300"], ["simulate", "--duration", "1e5"],
    ["simulate", "--duration", "abc"], ["simulate", "--terrain", "flat:@1e999"], ["simulate", "--bogus"],
    ["train", "--config", "MISSING.yaml"], ["simulate", "--push", "1:1@inf"], ["frobnicate"],
])
def test_cli_errors_exit_2_with_one_line(args, capsys):
    assert cli_main(args) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_cli_reproduce_into_an_unwritable_folder_is_one_line(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    assert cli_main(["reproduce", "fig3", "--quick", "--out", str(blocker / "sub")]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "file" in err


# --- the soak script --------------------------------------------------------------------------------------
@pytest.mark.slow
def test_the_soak_script_prints_its_table():
    script = ROOT / "scripts" / "soak.py"
    out = subprocess.run([sys.executable, str(script), "--steps", "400", "--samples", "4"],
                         capture_output=True, text=True, timeout=600, cwd=ROOT,
                         env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert out.returncode == 0, out.stderr
    rows = [line for line in out.stdout.splitlines() if line.startswith("|")]
    kinds = {row.split("|")[1].strip() for row in rows[2:]}
    assert {"single", "vector x8", "pair", "single + restore"} <= kinds
    for row in rows[2:]:
        cells = [c.strip() for c in row.split("|")[1:-1]]
        assert int(cells[1]) >= 400 and float(cells[3]) > 0  # steps done, RSS measured


def test_restore_episode_restarts_an_old_episode_and_keeps_the_envs_own_draws():
    """``restore_episode`` puts env 1 back at another env's episode start (the same
    observation, and the same steps after it as that episode's), while env 1's next
    reset draws what it would have drawn without the restore (its generator and
    curriculum stay its own)."""
    kwargs = dict(max_episode_steps=40, init_noise=0.02, curriculum="randomized")
    env, untouched = TagaBipedVectorEnv(2, **kwargs), TagaBipedVectorEnv(2, **kwargs)
    obs, _ = env.reset(seed=[3, 4])
    untouched.reset(seed=[3, 4])
    start = env.get_state(index=0)
    zeros = np.zeros((2, 9))
    first = [env.step(zeros)[0][0].copy() for _ in range(5)]
    env.restore_episode(start, 1)
    np.testing.assert_array_equal(env.core.observe()["obs"][1], obs[0])
    again = [env.step(zeros)[0][1].copy() for _ in range(5)]
    np.testing.assert_array_equal(np.array(again), np.array(first))
    with pytest.raises(ValueError):
        env.restore_episode({**start, "kind": "TagaPairEnv"}, 1)
    env.reset_env(1)
    untouched.reset_env(1)
    np.testing.assert_array_equal(env.core.observe()["obs"][1], untouched.core.observe()["obs"][1])
    assert env.terrain_specs[1] == untouched.terrain_specs[1]
