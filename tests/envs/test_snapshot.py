"""Snapshots in their declared format (``taga_envs.envs.snapshot``): what ``get_state``
writes, what ``set_state`` refuses (naming the field path, changing nothing) and that a
snapshot kept in a file restores bit for bit; a hypothesis test corrupts random fields
of valid snapshots of every env kind."""

from __future__ import annotations

import math
import pickle
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import event, given, note
from hypothesis import strategies as st

from taga_envs import pair_v0
from taga_envs.envs.biped import TagaBipedEnv
from taga_envs.envs.curriculum import Curriculum
from taga_envs.envs.snapshot import SNAPSHOTS
from taga_envs.envs.vector import TagaBipedVectorEnv
from taga_envs.model import NOMINAL, BipedBatch, Slope
from taga_envs.model.batch import DRIVE_COLUMNS
from taga_envs.model.fields import AUX_FIELDS
from taga_envs.model.snapshot import FORMAT, SnapshotError, check_rng_state, render

ROOT = Path(__file__).resolve().parents[2]
ZERO1 = np.zeros(1, np.float32)
PAIR_ZERO = {"biped_0": ZERO1, "biped_1": ZERO1}


def _curriculum(review: float = 0.0) -> Curriculum:
    return Curriculum.from_dict({
        "window": 2, "advance_threshold": 0.5, "fallback_threshold": 0.2, "review": review,
        "levels": [{"name": "flat", "terrain": "flat"}, {"name": "gentle", "terrain": "slope:0.02@1"}]})


def _make(kind: str) -> Any:
    """An env of ``kind`` reset with seed 3 and stepped 30 times (pulses and touchdowns
    are ahead for the pair, a curriculum and noise for the bipeds)."""
    if kind == "biped":
        env = TagaBipedEnv(curriculum=_curriculum(), init_noise=0.02, max_episode_steps=200)
    elif kind == "vector":
        env = TagaBipedVectorEnv(2, curriculum=_curriculum(), init_noise=0.02, max_episode_steps=200)
    elif kind == "pair":
        env = pair_v0.parallel_env(interaction_start=0.3, init_noise=0.02, action_mode="residual",
                                   residual_gate="phase", gate_gain_rate=0.5, gate_gain_proportional=1.0)
    else:
        env = pair_v0.parallel_env(interaction_start=0.3, character_ranges=[{"u0_offset": [-0.3, 0.3]},
                                                                             {"leg_scale": [0.95, 1.05]}])
    env.reset(seed=3)
    for _ in range(30):
        _step(env, 0)
    return env


def _action(env: Any, t: int) -> Any:
    """A fixed action sequence: a small sine, the same for an env and its twin."""
    a = 0.3 * math.sin(0.3 * t)
    if isinstance(env, TagaBipedVectorEnv):
        return np.full((2, 9), a)
    if isinstance(env, TagaBipedEnv):
        return np.full(9, a, np.float32)
    return {"biped_0": np.array([a], np.float32), "biped_1": np.array([-a], np.float32)}


def _step(env: Any, t: int) -> Any:
    return env.step(_action(env, t))


def _trace(env: Any, steps: int = 40) -> bytes:
    """Every output of ``steps`` steps (resetting ended episodes), as bytes to compare."""
    out = []
    for t in range(steps):
        result = _step(env, t)
        out.append(result)
        done = result[2:4]
        if isinstance(env, TagaBipedVectorEnv):
            continue
        ended = (done[0] or done[1]) if isinstance(env, TagaBipedEnv) else not env.agents
        if ended:
            out.append(env.reset())
    return pickle.dumps(out)


KINDS = ("biped", "vector", "pair", "drawn")
RECORDS = {"biped": "TagaBipedEnv", "vector": "TagaBipedVectorEnv", "pair": "TagaPairEnv",
           "drawn": "TagaPairEnv"}


def _nested(snapshot: Mapping[str, Any]) -> list[Mapping[str, Any]]:
    """The snapshot and the snapshots of kinds inside it (core, batch, sim)."""
    out = [snapshot]
    for value in snapshot.values():
        if isinstance(value, Mapping) and "kind" in value:
            out += _nested(value)
    return out


@pytest.mark.parametrize("kind", KINDS)
def test_get_state_writes_the_declared_fields_in_order(kind):
    env = _make(kind)
    snapshot = env.get_state()
    assert snapshot["kind"] == RECORDS[kind]
    kinds = []
    for part in _nested(snapshot):
        record = SNAPSHOTS[part["kind"]]
        assert part["format"] == FORMAT == 1
        assert tuple(part) == record.keys, part["kind"]
        kinds.append(part["kind"])
    assert kinds[-1] == "BipedBatch" and len(kinds) == 3
    batch = snapshot["core" if kind in ("biped", "vector") else "sim"]["batch"]
    assert batch["drives"].shape[1] == len(DRIVE_COLUMNS)


@pytest.mark.parametrize("kind", KINDS)
def test_a_snapshot_survives_pickle_and_a_file_and_restores_bit_for_bit(kind, tmp_path):
    env = _make(kind)
    snapshot = env.get_state()
    path = tmp_path / "snapshot.pkl"
    with open(path, "wb") as stream:
        pickle.dump(snapshot, stream)
    expected = _trace(env)
    with open(path, "rb") as stream:
        loaded = pickle.load(stream)
    other = _make(kind)
    other.reset(seed=11)  # another episode entirely
    other.set_state(loaded)
    assert _trace(other) == expected
    env.set_state(pickle.loads(pickle.dumps(snapshot)))
    assert _trace(env) == expected


def _late_corruption(kind: str, snapshot: dict) -> None:
    """Corrupt a field checked last (a rule over the whole snapshot), so that every
    field before it passed: a restore that wrote as it checked would have written them."""
    if kind == "biped":
        snapshot["terrain_spec"] = "slope:0.5@1"
    elif kind == "vector":
        snapshot["terrain_specs"][1] = "slope:0.5@1"
    else:
        snapshot["phase_offset"] = 0.25


@pytest.mark.parametrize("kind", KINDS)
def test_a_refused_snapshot_leaves_the_env_as_its_untouched_twin(kind):
    env, twin = _make(kind), _make(kind)
    snapshot = env.get_state()
    if kind == "drawn":  # the snapshot's drawn character differs from the one the env walks with next
        for e in (env, twin):
            e.reset(seed=8)
        assert env.character != snapshot["character"]
    for t in range(7):
        _step(env, t)
        _step(twin, t)
    bad = pickle.loads(pickle.dumps(snapshot))
    _late_corruption(kind, bad)
    with pytest.raises(SnapshotError) as refused:
        env.set_state(bad)
    assert refused.value.path[-1] in ("terrain_spec", 1, "phase_offset")
    assert _trace(env) == _trace(twin)


def _corrupt(snapshot: dict, path: tuple, value: Any) -> dict:
    bad = pickle.loads(pickle.dumps(snapshot))
    holder = bad
    for key in path[:-1]:
        holder = holder[key]
    holder[path[-1]] = value
    return bad


def _refusal(env: Any, bad: Any) -> SnapshotError:
    before = pickle.dumps(env.get_state())
    with pytest.raises(SnapshotError) as refused:
        env.set_state(bad)
    assert pickle.dumps(env.get_state()) == before, "a refused snapshot changed the env"
    return refused.value


@pytest.mark.parametrize("kind", ["biped", "vector", "pair"])
def test_every_missing_field_is_named(kind):
    env = _make(kind)
    snapshot = env.get_state()
    for key in snapshot:
        bad = pickle.loads(pickle.dumps(snapshot))
        del bad[key]
        err = _refusal(env, bad)
        assert str(err).startswith(f"set_state: {key} is missing"), str(err)
        assert err.path == (key,)


@pytest.mark.parametrize(("kind", "path", "value", "message"), [
    ("pair", ("sim", "last_touchdown", 1, 0), math.nan,
     "set_state: sim.last_touchdown[1, 0] is nan; must be finite"),
    ("pair", ("sim", "last_period", 1), math.nan, "set_state: sim.last_period[1] is nan; must be finite"),
    ("pair", ("sim", "clock_offset", 1), math.inf, "set_state: sim.clock_offset[1] is inf; must be finite"),
    ("biped", ("core", "batch", "aux", 0, AUX_FIELDS["work"]), math.nan,
     f"set_state: core.batch.aux[0, {AUX_FIELDS['work']}] is nan; must be finite"),
    ("biped", ("core", "batch", "aux", 0, AUX_FIELDS["fell"]), 0.5, "must be a whole number"),
    ("biped", ("core", "batch", "state", 0, 6), 2e3,
     "set_state: core.batch.state[0, 6] = 2000.0 must be <= 1000.0"),
    ("pair", ("last_dx", 0), math.nan, "set_state: last_dx[0] is nan"),
])
def test_a_non_finite_or_impossible_array_entry_is_refused_by_its_element(kind, path, value, message):
    env = _make(kind)
    snapshot = env.get_state()
    bad = pickle.loads(pickle.dumps(snapshot))
    holder = bad
    for key in path[:-2]:
        holder = holder[key]
    holder[path[-2]][path[-1]] = value
    assert message in str(_refusal(env, bad))


@pytest.mark.parametrize(("field", "value"), [
    ("has_uint32", True), ("has_uint32", -1), ("has_uint32", 2), ("has_uint32", 2**63),
    ("uinteger", True), ("uinteger", -1), ("uinteger", 2**32), ("uinteger", 2**63), ("uinteger", 2**70),
    ("bit_generator", "MT19937"), ("extra", 1),
])
def test_an_rng_state_numpy_would_take_or_mangle_is_refused(field, value):
    env = _make("biped")
    bad = _corrupt(env.get_state(), ("rng", field), value)
    err = _refusal(env, bad)
    assert err.path[0] == "rng" and re.match(r"^set_state: (unknown field ')?rng", str(err)), str(err)


@pytest.mark.parametrize(("field", "value"), [(field, value) for field in ("state", "inc")
                                               for value in (2**128, -1, True, 1.5, "x")] + [("inc", 4)])
def test_a_pcg64_counter_outside_128_bits_or_an_even_increment_is_refused(field, value):
    env = _make("vector")
    bad = _corrupt(env.get_state(), ("rngs", 1, "state", field), value)
    assert _refusal(env, bad).path == ("rngs", 1, "state", field)


def test_numpy_errors_of_another_bit_generator_become_one_refusal_naming_the_field():
    """An env whose generator is an MT19937 writes and restores its state; numpy's own
    errors for a bad one (OverflowError, ValueError) become a ``SnapshotError``."""
    env = TagaBipedEnv()
    env.reset(seed=0)
    env.np_random = np.random.Generator(np.random.MT19937(5))
    snapshot = env.get_state()
    draws = env.np_random.random(3)
    env.set_state(snapshot)
    assert np.array_equal(env.np_random.random(3), draws)
    for path, value in ((("rng", "state", "pos"), 2**70), (("rng", "state", "key"), np.zeros(3, np.uint32)),
                        (("rng", "state", "pos"), True)):
        err = _refusal(env, _corrupt(snapshot, path, value))
        assert err.path[0] == "rng" and isinstance(err, ValueError)
    with pytest.raises(SnapshotError, match=r"^set_state: rng is not a valid MT19937 state \(OverflowError"):
        check_rng_state({**snapshot["rng"], "state": {**snapshot["rng"]["state"], "pos": 2**70}}, ("rng",),
                        np.random.MT19937)


@pytest.mark.parametrize(("kind", "path", "value", "message"), [
    ("biped", ("core", "batch", "n"), 1, "unknown field 'core.batch.n'"),
    ("biped", ("foo",), 1, "set_state: unknown field 'foo'"),
    ("biped", ("format",), 2, "set_state: format = 2: this version reads snapshot format 1 only"),
    ("biped", ("format",), True, "format = True"),
    ("biped", ("kind",), "TagaPairEnv", "kind is 'TagaPairEnv'; this needs a 'TagaBipedEnv' one"),
    ("biped", ("terrain_spec",), "", "terrain_spec must be a non-empty string"),
    ("biped", ("terrain_spec",), "slope:0.1@1", "terrain_spec = 'slope:0.1@1' differs from 'flat'"),
    ("biped", ("curriculum", "reviewing"), True,
     "curriculum.reviewing = True, but only a curriculum with review"),
    ("biped", ("curriculum", "reviewing"), "yes", "curriculum.reviewing must be a bool"),
    ("biped", ("curriculum", "history"), [True, False, True], "curriculum.history has 3 entries; at most 2"),
    ("biped", ("curriculum", "episodes_at_level"), 5,
     "curriculum.history has 0 outcomes; episodes_at_level = 5 leaves 2"),
    ("biped", ("config", "n"), True, "config.n must be an integer"),
    ("biped", ("core", "u0", 0), 5.0, "core.u0[0] = 5.0 differs from what the kernel runs with"),
    ("vector", ("curricula",), None, "curricula must be a list"),
    ("vector", ("action_space_rng",), None, "action_space_rng must be a dict"),
    ("vector", ("index",), 1, "core.batch.indices has shape (2,); must have shape (1,)"),
    ("pair", ("agents",), 5, "agents must be one of ([], ['biped_0', 'biped_1']), got 5"),
    ("pair", ("config", "u0_hip_limit"), True, "config.u0_hip_limit must be a real number, got True"),
    ("pair", ("config", "dt"), 1e-4, "config.dt = 0.0001 differs from this env's 0.0002"),
    ("pair", ("sim", "exact_until"), -1, "sim.exact_until = -1 is outside the allowed range"),
    ("pair", ("character",), {"u0_offset": 0.2}, "character = {'u0_offset': 0.2} differs from this env's"),
    ("pair", ("steps",), 29, "steps = 29, but sim.chunk = 300"),
    ("pair", ("phase_offset",), 0.5, "phase_offset = 0.5 must be the env's own"),
    ("pair", ("prev_counts",), np.zeros((2, 2)), "prev_counts[0, 0] = 0.0 differs from the"),
    ("pair", ("sim", "pulse_amplitude"), np.zeros((2, 2)), "sim.pulse_amplitude = array"),
    ("pair", ("sim", "batch", "biped_params"), None, "sim.batch.biped_params must be a list"),
    ("pair", ("gate", "samples"), np.zeros(1, np.int32), "gate.samples has dtype int32; must be int64"),
    ("drawn", ("character",), {"u0_offset": 0.5}, "character.u0_offset = 0.5 is outside the allowed range"),
    ("drawn", ("character",), {"mass_scale": 1.0}, "has keys ['mass_scale']; a draw of character_ranges"),
])
def test_fields_set_state_used_to_ignore_or_trip_on_are_refused_by_name(kind, path, value, message):
    env = _make(kind)
    err = _refusal(env, _corrupt(env.get_state(), path, value))
    assert message in str(err), str(err)


def test_a_curriculum_snapshot_on_an_env_without_one_is_refused():
    with_one, plain = _make("biped"), TagaBipedEnv(init_noise=0.02, max_episode_steps=200)
    plain.reset(seed=3)
    snapshot = {**with_one.get_state(), "config": plain.get_state()["config"]}
    assert "curriculum must be None (this env has no curriculum)" in str(_refusal(plain, snapshot))


def test_a_batch_snapshot_restores_into_another_lane_and_refuses_a_repeated_biped():
    batch = BipedBatch(NOMINAL, Slope(0.03, 0.5), dt=1e-4, n=4)
    batch.step(2000)
    batch.set_state(batch.get_state([2]), [0])
    np.testing.assert_array_equal(batch.state_matrix()[0], batch.state_matrix()[2])
    two = batch.get_state([1, 2])
    two["indices"][1] = 1
    with pytest.raises(SnapshotError, match=r"^set_state: indices\[1\] = 1 repeats a biped$"):
        batch.set_state(two)


# --- the fuzz test ---------------------------------------------------------------------------
_ENVS: dict[str, tuple[Any, dict]] = {}


def _fuzz_env(kind: str) -> tuple[Any, dict]:
    """One env per kind for every example, and its snapshot (restored before each)."""
    if kind not in _ENVS:
        env = _make(kind)
        _ENVS[kind] = env, env.get_state()
    return _ENVS[kind]


def _leaves(value: Any, path: tuple = ()) -> list[tuple[tuple, Any]]:
    """Every (path, value) of a snapshot: dicts, lists and tuples descended into, the
    containers themselves included."""
    out = [(path, value)]
    if isinstance(value, Mapping):
        for key, item in value.items():
            out += _leaves(item, (*path, key))
    elif isinstance(value, (list, tuple)):
        for j, item in enumerate(value):
            out += _leaves(item, (*path, j))
    return out


def _replace(value: Any, path: tuple, fn: Any) -> Any:
    """``value`` with the entry at ``path`` replaced by ``fn(entry)`` (``_DROP``: removed),
    rebuilding the containers on the way (tuples too)."""
    if not path:
        return fn(value)
    head, rest = path[0], path[1:]
    if isinstance(value, Mapping):
        out = dict(value)
        new = _replace(value[head], rest, fn)
        if new is _DROP:
            del out[head]
        else:
            out[head] = new
        return out
    items = list(value)
    items[head] = _replace(value[head], rest, fn)
    return type(value)(items)


_DROP = object()


def _exists(value: Any, path: tuple) -> bool:
    for part in path:
        if isinstance(part, tuple):
            return isinstance(value, np.ndarray) and value.ndim == len(part) and all(
                0 <= i < n for i, n in zip(part, value.shape, strict=True))
        if isinstance(value, Mapping):
            if part not in value:
                return False
            value = value[part]
        elif isinstance(value, (list, tuple)) and isinstance(part, int) and 0 <= part < len(value):
            value = value[part]
        else:
            return False
    return True


@st.composite
def _corruption(draw: Any, snapshot: dict) -> tuple[str, Any]:
    """One corrupted copy of ``snapshot``: a key dropped or added, NaN / inf or another
    finite value in a float array, another dtype or shape, a bool or a huge int for an
    int, or a value of another type."""
    leaves = _leaves(snapshot)
    path, value = draw(st.sampled_from(leaves[1:]))
    ints = isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))
    options = ["type"]
    if isinstance(value, np.ndarray):
        options += ["dtype", "shape"] + (["element"] * 3 if value.size and value.dtype.kind == "f" else [])
        options += ["int_element"] if value.size and value.dtype.kind == "i" else []
    if ints:
        options += ["bool", "huge", "int"]
    if isinstance(value, float):
        options += ["float", "float"]
    if isinstance(path[-1], str):
        options += ["drop"]
    if isinstance(value, Mapping):
        options += ["add"]
    how = draw(st.sampled_from(options))
    if how == "drop":
        return f"drop {render(path)}", _replace(snapshot, path, lambda _: _DROP)
    if how == "add":
        return f"add to {render(path)}", _replace(snapshot, path, lambda v: {**v, "extra_field": 1})
    if how == "type":
        junk = draw(st.sampled_from(["x", None, [], {}, 1.5, (1, 2), object.__new__(object)]))
        return f"{render(path)} = {junk!r}", _replace(snapshot, path, lambda _: junk)
    if how == "bool":
        return f"{render(path)} = True", _replace(snapshot, path, lambda _: True)
    if how == "huge":
        big = draw(st.sampled_from([2**63, 2**64, 2**200, -1, -(2**63) - 1]))
        return f"{render(path)} = {big}", _replace(snapshot, path, lambda _: big)
    if how == "int":
        new = draw(st.integers(-5, 5))
        return f"{render(path)} += {new}", _replace(snapshot, path, lambda v: v + new)
    if how == "float":
        new = draw(st.sampled_from([math.nan, math.inf, -1e300, 1e300, 0.0, -1.0]) | st.floats(-10, 10))
        return f"{render(path)} = {new}", _replace(snapshot, path, lambda _: new)
    if how == "dtype":
        dtype = draw(st.sampled_from(["float32", "float64", "int64", "int32", "bool", "object"]))
        return f"{render(path)} as {dtype}", _replace(snapshot, path, lambda v: v.astype(dtype))
    if how == "shape":
        return f"{render(path)} reshaped", _replace(snapshot, path, lambda v: np.concatenate(
            [v.reshape(-1), v.reshape(-1)[:1]]) if v.size else np.zeros(1, v.dtype))
    at = tuple(draw(st.integers(0, n - 1)) for n in value.shape)
    if how == "int_element":
        new = draw(st.sampled_from([-1, 2**62, -(2**62)]) | st.integers(-3, 3))
    else:
        new = draw(st.sampled_from([math.nan, math.inf, -math.inf, 1e300, -1e300]) | st.floats(-10.0, 10.0))

    def put(v: np.ndarray) -> np.ndarray:
        out = v.copy()
        out[at] = new
        return out

    return f"{render(path)}[{at}] = {new}", _replace(snapshot, path, put)


def _finite(value: Any) -> bool:
    if isinstance(value, Mapping):
        return all(_finite(v) for v in value.values())
    if isinstance(value, (list, tuple)):
        return all(_finite(v) for v in value)
    if isinstance(value, np.ndarray):
        return value.dtype.kind not in "fc" or bool(np.isfinite(value).all())
    if isinstance(value, float):
        return math.isfinite(value)
    return True


def _steps_finitely(env: Any) -> None:
    """A few steps (a reset first where no episode is open), every output finite."""
    for t in range(3):
        try:
            result = _step(env, t)
        except RuntimeError as err:  # no open episode (the snapshot's, and a valid state)
            assert "reset" in str(err)
            env.reset()
            result = _step(env, t)
        assert _finite(result), result


@pytest.mark.parametrize("kind", KINDS)
@given(data=st.data())
def test_a_corrupted_snapshot_is_refused_naming_a_field_or_restores_a_working_env(kind, data):
    env, snapshot = _fuzz_env(kind)
    env.set_state(snapshot)
    what, bad = data.draw(_corruption(snapshot))
    note(what)
    before = pickle.dumps(env.get_state())
    try:
        env.set_state(bad)
    except SnapshotError as err:
        assert _exists(snapshot, err.path) or _exists(bad, err.path), (what, str(err))
        assert render(err.path) in str(err) or not err.path, (what, str(err))
        assert re.match(r"^set_state: ", str(err)), str(err)
        assert pickle.dumps(env.get_state()) == before, f"{what}: the refused snapshot changed the env"
        event("refused")
        return
    event("accepted")
    _steps_finitely(env)


def test_the_docs_name_every_field_and_the_format_version():
    text = (ROOT / "docs" / "guide" / "reliability.md").read_text()
    section = text[text.index("## Saving and restoring state"):]
    section = section[:section.index("\n## ", 3)]
    assert f"`format` ({FORMAT})" in section
    for kind, record in SNAPSHOTS.items():
        assert f"`{kind}`" in section, kind
        for name in record.fields:
            assert f"`{name}`" in section, (kind, name)
