"""Terrain curricula: YAML configs, the advance / fall-back rule, sampling, validation."""

from __future__ import annotations

import copy
import math
import pickle
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from taga_envs.data import resolve
from taga_envs.envs.curriculum import Curriculum, CurriculumError, Level, load_curriculum
from taga_envs.model import Flat, Hill, Irregular, Push, Sinusoid, Slope, Terrain

CONFIG_DIR = resolve("curricula", "default").parent
CONFIGS = sorted(CONFIG_DIR.glob("*.yaml"))


def make(n_levels: int = 4, window: int = 10, advance: float = 0.8, fallback: float = 0.3,
         **extra: Any) -> Curriculum:
    levels = [{"name": f"slope {i}", "terrain": {"kind": "slope", "grade": 0.02 * i}}
              for i in range(n_levels)]
    return Curriculum.from_dict({"window": window, "advance_threshold": advance,
                                 "fallback_threshold": fallback, "levels": levels, **extra})


def base_config() -> dict[str, Any]:
    return {
        "window": 10,
        "advance_threshold": 0.8,
        "fallback_threshold": 0.3,
        "levels": [
            {"name": "flat", "terrain": "flat"},
            {"name": "slope", "terrain": {"kind": "slope", "grade": [0.02, 0.05], "start": 3.0}},
            {"name": "rough", "terrain": {"kind": "irregular", "roughness": 0.04},
             "pushes": [{"force": 280, "duration": 0.2, "start": [6.0, 9.0]}]},
        ],
    }


# ---- the shipped configs ---------------------------------------------------------------------------------


def test_configs_exist():
    names = {p.name for p in CONFIGS}
    assert {"default.yaml", "flat_only.yaml", "slopes.yaml"} <= names


def test_shipped_curricula_are_reachable_by_name_and_a_path_still_works(tmp_path):
    """``curriculum="slopes"`` (``gym.make`` and the vector env) is the shipped file; a path
    is read as given; a string that is neither raises a ``ValueError`` naming the field
    and the shipped names."""
    import gymnasium as gym

    import taga_envs  # noqa: F401 - registers TagaBiped-v0
    from taga_envs.envs.vector import TagaBipedVectorEnv

    env = gym.make("TagaBiped-v0", curriculum="slopes")
    assert env.unwrapped.curriculum.source == str(CONFIG_DIR / "slopes.yaml")
    assert env.unwrapped.curriculum.n_levels == Curriculum.from_yaml(CONFIG_DIR / "slopes.yaml").n_levels
    env.close()
    vec = TagaBipedVectorEnv(2, curriculum="flat_only")
    assert [c.n_levels for c in vec.curricula] == [1, 1]
    vec.close()
    own = tmp_path / "mine.yaml"
    own.write_text((CONFIG_DIR / "flat_only.yaml").read_text())
    assert load_curriculum(own).source == str(own) and load_curriculum(str(own)).n_levels == 1
    shipped = "beyond, default, flat_only, randomized, slopes"
    with pytest.raises(ValueError, match=rf"^curriculum: 'slope' is neither a file nor a shipped name "
                                         rf"\(shipped: {shipped}\)"):
        gym.make("TagaBiped-v0", curriculum="slope")
    with pytest.raises(ValueError, match=r"^curriculum: cannot read '.*missing\.yaml': no such file"):
        TagaBipedVectorEnv(1, curriculum=str(tmp_path / "missing.yaml"))


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.name)
def test_every_config_loads_and_samples_every_level(path):
    cur = Curriculum.from_yaml(path)
    assert cur.n_levels >= 1
    assert cur.level_index == (cur.n_levels - 1 if path.name == "randomized.yaml" else 0)  # a mixture
    rng = np.random.default_rng(0)
    for i in range(cur.n_levels):
        cur.set_level(i)
        terrain, pushes = cur.sample(rng)
        assert isinstance(terrain, Terrain)
        assert all(isinstance(p, Push) for p in pushes)
        terrain.spec()  # compiles for the kernel
        assert np.isfinite(terrain.height(np.linspace(0.0, 50.0, 11))).all()


def test_default_config_goes_from_flat_through_terrains_to_pushes():
    cur = Curriculum.from_yaml(CONFIG_DIR / "default.yaml")
    rng = np.random.default_rng(0)
    samples = [level.sample(rng) for level in cur.levels]
    kinds = [type(t).__name__ for t, _ in samples]
    assert kinds[0] == "Flat" and not samples[0][1]
    # blocks appear in the order flat, slopes, hill, sinusoid, irregular, pushes
    order = ["Flat", "Slope", "Hill", "Sinusoid", "Irregular"]
    firsts = [kinds.index(k) for k in order]
    assert firsts == sorted(firsts)
    grades = [t.grade for t, _ in samples if isinstance(t, Slope)]
    assert max(grades) == pytest.approx(0.15) and min(grades) == pytest.approx(-0.15)
    assert max(abs(g) for g in grades[:2]) < max(abs(g) for g in grades[-2:])
    hills = [t for t, _ in samples if isinstance(t, Hill)]
    assert hills and hills[0].up == pytest.approx(0.09) and hills[0].down == pytest.approx(-0.09)
    sines = [t for t, _ in samples if isinstance(t, Sinusoid)]
    assert all(s.wavelength == 8.0 for s in sines)
    amps = [s.amplitude for s in sines]
    assert amps == sorted(amps) and amps[-1] == pytest.approx(0.16)
    rough = [t.roughness for t, _ in samples if isinstance(t, Irregular)]
    assert len(rough) >= 2 and rough == sorted(rough)
    forces = [p.force_x for _, ps in samples for p in ps]
    assert forces == sorted(forces) and forces[-1] == pytest.approx(280.0)
    assert all(kinds.index("Irregular") < i for i, (_, ps) in enumerate(samples) if ps)


def test_flat_only_is_one_flat_level():
    cur = Curriculum.from_yaml(CONFIG_DIR / "flat_only.yaml")
    assert cur.n_levels == 1
    terrain, pushes = cur.sample(np.random.default_rng(0))
    assert terrain == Flat() and pushes == []
    for _ in range(100):
        assert cur.record(True) == 0


# ---- the rule ----------------------------------------------------------------------------------------------


def test_all_success_advances_one_level_per_window():
    cur = make(n_levels=4, window=10)
    indices = [cur.record(True) for _ in range(50)]
    assert indices[:9] == [0] * 9
    assert indices[9] == 1  # first change after min_episodes = window episodes
    assert indices[19] == 2 and indices[29] == 3
    assert indices[-1] == 3  # never above the last level
    assert cur.level is cur.levels[3]


def test_all_failure_falls_back_and_stops_at_zero():
    cur = make(n_levels=4, window=10, start_level=3)
    assert cur.level_index == 3
    indices = [cur.record(False) for _ in range(50)]
    assert indices[8] == 3 and indices[9] == 2 and indices[19] == 1 and indices[29] == 0
    assert indices[-1] == 0


def test_mixed_sequence_between_thresholds_stays_put():
    cur = make(n_levels=4, window=10, start_level=1)
    for i in range(200):
        assert cur.record(i % 2 == 0) == 1  # 50 % success: between 0.3 and 0.8
    assert cur.success_rate == pytest.approx(0.5)


def test_thresholds_are_inclusive_for_advance_exclusive_for_fallback():
    cur = make(window=10, start_level=1)
    for i in range(10):
        cur.record(i < 8)  # exactly 0.8
    assert cur.level_index == 2
    cur = make(window=10, start_level=1)
    for i in range(10):
        cur.record(i < 3)  # exactly 0.3: not below
    assert cur.level_index == 1


def test_review_replays_earlier_levels_without_moving_the_level():
    cur = make(n_levels=4, window=10, start_level=3, review=0.4)
    rng = np.random.default_rng(0)
    grades = []
    for _ in range(400):
        terrain, _ = cur.sample(rng)
        grades.append(round(terrain.grade, 6))
        cur.record(terrain.grade < 0.05)  # fails every episode at the current level (0.06)
        if cur.level_index != 3:
            break
    # Review episodes succeed here, the current level never: the window must hold only
    # current-level failures, so the level drops after exactly 10 of them.
    assert cur.level_index == 2
    current = sum(g == 0.06 for g in grades)
    assert current == 10 and len(grades) > current
    assert set(grades) <= {0.0, 0.02, 0.04, 0.06}
    shares = make(n_levels=4, start_level=3, review=0.4)
    picks = [shares.sample(rng)[0].grade for _ in range(2000)]
    assert np.mean(np.isclose(picks, 0.06)) == pytest.approx(0.6, abs=0.04)
    for g in (0.0, 0.02, 0.04):  # earlier levels uniformly
        assert np.mean(np.isclose(picks, g)) == pytest.approx(0.4 / 3, abs=0.03)


def test_review_zero_draws_like_no_review():
    a, b = make(start_level=2), make(start_level=2, review=0.0)
    ra, rb = np.random.default_rng(3), np.random.default_rng(3)
    assert [a.sample(ra)[0] for _ in range(5)] == [b.sample(rb)[0] for _ in range(5)]
    with pytest.raises(CurriculumError, match="review"):
        make(review=1.0)


def test_window_clears_on_level_change():
    cur = make(window=5)
    for _ in range(5):
        cur.record(True)
    assert cur.level_index == 1 and cur.episodes_at_level == 0 and cur.success_rate is None
    for _ in range(4):  # the old successes do not count at the new level
        assert cur.record(True) == 1
    assert cur.record(True) == 2


def test_window_slides_and_min_episodes_waits():
    cur = make(window=5, min_episodes=12)
    for _ in range(11):
        assert cur.record(True) == 0
    assert cur.record(True) == 1
    cur = make(window=5, min_episodes=2)  # rate over the episodes so far once min_episodes reached
    cur.record(True)
    assert cur.level_index == 0
    assert cur.record(True) == 1
    cur = make(window=4, start_level=1)
    for ok in [False, False, True, True]:  # 0.5 over the window
        cur.record(ok)
    assert cur.level_index == 1
    assert cur.record(True) == 1  # window [F, T, T, T]: 0.75
    assert cur.record(True) == 2  # window [T, T, T, T]: 1.0


@settings(max_examples=200, deadline=None)
@given(outcomes=st.lists(st.booleans(), max_size=300), window=st.integers(1, 12),
       n_levels=st.integers(1, 5), start=st.integers(0, 4))
def test_level_index_always_in_bounds_and_moves_by_at_most_one(outcomes, window, n_levels, start):
    cur = make(n_levels=n_levels, window=window, start_level=min(start, n_levels - 1))
    previous = cur.level_index
    for ok in outcomes:
        index = cur.record(ok)
        assert 0 <= index < cur.n_levels
        assert abs(index - previous) <= 1
        assert index == cur.level_index
        assert cur.level is cur.levels[index]
        assert len(cur.state_dict()["history"]) <= window
        previous = index


# ---- sampling ------------------------------------------------------------------------------------------


def test_same_seed_same_terrain_and_pushes():
    cur = Curriculum.from_dict(base_config())
    for index in range(cur.n_levels):
        cur.set_level(index)
        a = [cur.sample(np.random.default_rng(7)) for _ in range(3)]
        b = [cur.sample(np.random.default_rng(7)) for _ in range(3)]
        assert a == b
    rng_a, rng_b = np.random.default_rng(3), np.random.default_rng(3)
    assert [cur.sample(rng_a) for _ in range(5)] == [cur.sample(rng_b) for _ in range(5)]


def test_ranges_are_drawn_per_episode_within_bounds():
    cur = Curriculum.from_dict(base_config())
    cur.set_level(1)
    rng = np.random.default_rng(0)
    grades = [cur.sample(rng)[0].grade for _ in range(200)]
    assert all(0.02 <= g <= 0.05 for g in grades)
    assert len(set(grades)) == 200
    assert min(grades) < 0.025 and max(grades) > 0.045
    cur.set_level(2)
    starts = [cur.sample(rng)[1][0].start for _ in range(200)]
    assert all(6.0 <= s <= 9.0 for s in starts) and len(set(starts)) == 200


def test_irregular_levels_draw_a_fresh_seed_per_episode():
    cur = Curriculum.from_dict(base_config())
    cur.set_level(2)
    rng = np.random.default_rng(0)
    terrains = [cur.sample(rng)[0] for _ in range(50)]
    assert all(isinstance(t, Irregular) for t in terrains)
    assert len({t.seed for t in terrains}) == 50
    x = np.arange(5.0, 30.0)
    assert not np.array_equal(terrains[0].height(x), terrains[1].height(x))


def test_irregular_with_a_given_seed_is_fixed():
    level = Level("fixed", {"kind": "irregular", "seed": 42, "roughness": [0.01, 0.03]})
    rng = np.random.default_rng(0)
    seeds = {level.sample(rng)[0].seed for _ in range(10)}
    assert seeds == {42}


def test_cli_string_terrains():
    level = Level("cli", "slope:0.05@3")
    assert level.sample(np.random.default_rng(0)) == (Slope(0.05, 3.0), [])
    assert isinstance(Level("h", "hill:0.09,-0.09").sample(np.random.default_rng(0))[0], Hill)


# ---- copies and state ----------------------------------------------------------------------------------


def test_copies_are_independent():
    cur = make(window=3)
    cur.record(True)
    twin = cur.copy()
    for _ in range(2):
        twin.record(True)
    assert twin.level_index == 1 and cur.level_index == 0
    assert cur.state_dict()["history"] == [True]
    cur.record(False)
    assert twin.state_dict()["history"] == []
    clones = [cur.copy() for _ in range(3)]
    clones[0].set_level(3)
    assert [c.level_index for c in clones] == [3, 0, 0]


def test_state_dict_round_trip():
    cur = make(window=5)
    for ok in [True] * 5 + [True, False, True]:
        cur.record(ok)
    state = cur.state_dict()
    assert state["level_index"] == 1 and state["history"] == [True, False, True]
    fresh = make(window=5)
    fresh.load_state_dict(copy.deepcopy(state))
    assert fresh.state_dict() == state
    assert fresh.level_index == 1 and fresh.success_rate == pytest.approx(2 / 3)
    for ok in [True, True, True, False, True]:
        assert fresh.record(ok) == cur.record(ok)
    restored = pickle.loads(pickle.dumps(cur))
    assert restored.state_dict() == cur.state_dict()
    yaml.safe_load(yaml.safe_dump(state))  # plain data


@pytest.mark.parametrize("change, field", [
    ({"level_names": ["a", "b", "c", "d"]}, "state.level_names"),
    ({"level_index": 9}, "state.level_index"),
    ({"history": [True] * 6}, "state.history"),
    ({"history": [1, 0]}, "state.history"),
])
def test_load_state_dict_rejects_a_mismatch(change, field):
    cur = make(window=5)
    state = {**cur.state_dict(), **change}
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        cur.load_state_dict(state)


# ---- validation ----------------------------------------------------------------------------------------


def write(tmp_path: Path, data: Any, name: str = "bad.yaml") -> Path:
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else yaml.safe_dump(data), encoding="utf-8")
    return path


def edit(path: list[Any], value: Any) -> dict[str, Any]:
    """The base config with the entry at ``path`` set to ``value`` (``...`` deletes it)."""
    data = base_config()
    node = data
    for key in path[:-1]:
        node = node[key]
    if value is ...:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return data


INVALID = [
    # top level
    (["window"], 0, "window", r"outside the allowed range \[1, 1000000\]"),
    (["window"], 2**63, "window", r"outside the allowed range \[1, 1000000\]"),
    (["window"], 2.5, "window", "integer"),
    (["window"], True, "window", "integer"),
    (["window"], ..., "window", "missing"),
    (["advance_threshold"], 1.5, "advance_threshold", r"1\.5 is outside the allowed range \[0.0, 1.0\]"),
    (["advance_threshold"], "high", "advance_threshold", "number"),
    (["fallback_threshold"], -0.1, "fallback_threshold", "outside"),
    (["fallback_threshold"], 0.9, "fallback_threshold", "must be < advance_threshold"),
    (["fallback_threshold"], ..., "fallback_threshold", "missing"),
    (["min_episodes"], 0, "min_episodes", r"outside the allowed range \[1, 1000000000\]"),
    (["start_level"], 3, "start_level", r"3 is outside the allowed range \[0, 2\]"),
    (["color"], "red", "color", "unknown key"),
    (["levels"], [], "levels", "non-empty"),
    (["levels"], "flat", "levels", "non-empty list"),
    # a level
    (["levels", 1, "name"], ..., "levels[1].name", "missing"),
    (["levels", 1, "name"], 3, "levels[1].name", "string"),
    (["levels", 1, "name"], "flat", "levels[1].name", "duplicate"),
    (["levels", 1, "speed"], 3, "levels[1].speed", "unknown key"),
    (["levels", 1, "terrain"], ..., "levels[1].terrain", "missing"),
    (["levels", 1, "terrain"], 7, "levels[1].terrain", "string or a mapping"),
    (["levels", 1], "flat", "levels[1]", "mapping"),
    # a terrain
    (["levels", 0, "terrain"], "slope:1.7", "levels[0].terrain", "Slope.grade"),
    (["levels", 0, "terrain"], "mountain", "levels[0].terrain", "kind must be"),
    (["levels", 1, "terrain", "grade"], 1.7, "levels[1].terrain.grade", r"1.7 is outside .*\[-1.0, 1.0\]"),
    (["levels", 1, "terrain", "grade"], [0.1, 1.7], "levels[1].terrain.grade[1]", "1.7 is outside"),
    (["levels", 1, "terrain", "grade"], [0.05, 0.02], "levels[1].terrain.grade", "low > high"),
    (["levels", 1, "terrain", "grade"], [0.05], "levels[1].terrain.grade", r"\[low, high\]"),
    (["levels", 1, "terrain", "grade"], "steep", "levels[1].terrain.grade", "number"),
    (["levels", 1, "terrain", "grade"], math.inf, "levels[1].terrain.grade", "finite number"),
    (["levels", 1, "terrain", "grade"], ..., "levels[1].terrain.grade", "missing"),
    (["levels", 1, "terrain", "kind"], "cliff", "levels[1].terrain.kind", "not one of"),
    (["levels", 1, "terrain", "kind"], ..., "levels[1].terrain.kind", "missing"),
    (["levels", 1, "terrain", "amplitude"], 0.1, "levels[1].terrain.amplitude", "unknown key"),
    (["levels", 2, "terrain", "roughness"], 2.0, "levels[2].terrain.roughness", "outside"),
    (["levels", 2, "terrain", "correlation_length"], 0.5, "levels[2].terrain.correlation_length", "outside"),
    (["levels", 2, "terrain", "seed"], -1, "levels[2].terrain.seed", r"outside the allowed range \[0, "),
    (["levels", 2, "terrain", "seed"], 1.5, "levels[2].terrain.seed", "integer"),
    (["levels", 2, "terrain", "seed"], [1, 2], "levels[2].terrain.seed", "integer"),
    # a push
    (["levels", 2, "pushes"], {"force": 280}, "levels[2].pushes", "list"),
    (["levels", 2, "pushes", 0], 280, "levels[2].pushes[0]", "mapping"),
    (["levels", 2, "pushes", 0, "duration"], 0.0, "levels[2].pushes[0].duration", "> 0"),
    (["levels", 2, "pushes", 0, "duration"], ..., "levels[2].pushes[0].duration", "missing"),
    (["levels", 2, "pushes", 0, "start"], [-1.0, 2.0], "levels[2].pushes[0].start[0]", ">= 0"),
    (["levels", 2, "pushes", 0, "force"], "big", "levels[2].pushes[0].force", "number"),
    (["levels", 2, "pushes", 0, "torque"], 1.0, "levels[2].pushes[0].torque", "unknown key"),
]


@pytest.mark.parametrize("path, value, field, detail", INVALID,
                         ids=[f"{row[2]}={row[1]!r}" for row in INVALID])
def test_invalid_field_names_the_field_and_the_file(tmp_path, path, value, field, detail):
    data = edit(path, value)
    file = write(tmp_path, data)
    with pytest.raises(ValueError) as info:
        Curriculum.from_yaml(file)
    message = str(info.value)
    assert message.startswith(f"{file}: {field}: "), message
    assert re.search(detail, message), message
    assert isinstance(info.value, CurriculumError) and info.value.path == field
    with pytest.raises(ValueError, match=f"^<dict>: {re.escape(field)}: "):
        Curriculum.from_dict(data)


def test_the_docstring_example_message(tmp_path):
    data = base_config()
    data["levels"][2] = {"name": "steep", "terrain": {"kind": "slope", "grade": 1.7}}
    file = write(tmp_path, data, "x.yaml")
    with pytest.raises(ValueError, match=r"x\.yaml: levels\[2\]\.terrain\.grade: 1\.7 is outside"):
        Curriculum.from_yaml(file)


def test_exponent_without_dot_gets_a_hint(tmp_path):
    text = yaml.safe_dump(base_config()).replace("- 0.02", "- 2e-2")
    file = write(tmp_path, text)
    with pytest.raises(ValueError, match=r"levels\[1\]\.terrain\.grade\[0\]: .*write 1\.0e-3"):
        Curriculum.from_yaml(file)


@pytest.mark.parametrize("text", [
    "window: [1, 2\nlevels: []\n",
    "levels:\n  - name: flat\n   terrain: flat\n",
    "window: 10\nwindow: 20\n",
    "\tbad: tab\n",
])
def test_malformed_yaml_names_the_file(tmp_path, text):
    file = write(tmp_path, text, "broken.yaml")
    with pytest.raises(ValueError, match=rf"^{file}: malformed YAML"):
        Curriculum.from_yaml(file)


@pytest.mark.parametrize("text, detail", [("", "empty file"), ("- 1\n- 2\n", "expected a mapping"),
                                          ("just text", "expected a mapping")])
def test_non_mapping_yaml_names_the_file(tmp_path, text, detail):
    file = write(tmp_path, text, "odd.yaml")
    with pytest.raises(ValueError, match=rf"^{file}: .*{detail}"):
        Curriculum.from_yaml(file)


def test_direct_construction_validates_too():
    with pytest.raises(ValueError, match=r"^terrain\.grade: "):
        Level("x", {"kind": "slope", "grade": 3.0})
    with pytest.raises(ValueError, match=r"^pushes\[0\]\.duration: "):
        Level("x", "flat", [{"force": 1.0, "duration": -1.0, "start": 0.0}])
    with pytest.raises(ValueError, match=r"^<curriculum>: levels: "):
        Curriculum([], 10, 0.8, 0.3)
    with pytest.raises(ValueError, match=r"^<curriculum>: fallback_threshold: "):
        Curriculum([Level("flat", "flat")], 10, 0.5, 0.5)


def test_from_dict_does_not_alias_its_input():
    data = base_config()
    cur = Curriculum.from_dict(data)
    data["levels"][1]["terrain"]["grade"] = [0.5, 0.6]
    rng = np.random.default_rng(0)
    cur.set_level(1)
    assert 0.02 <= cur.sample(rng)[0].grade <= 0.05


def test_composite_terrain_draws_each_part_and_adds_their_heights():
    level = Level(name="slope + sine", terrain={"kind": "composite", "parts": [
        {"kind": "slope", "grade": [-0.1, 0.1], "start": 2.0},
        {"kind": "sine", "wavelength": [4.0, 8.0], "amplitude": 0.05}]})
    rng = np.random.default_rng(5)
    terrain, pushes = level.sample(rng)
    assert pushes == [] and type(terrain).__name__ == "Composite"
    slope, sine = terrain.parts
    assert isinstance(slope, Slope) and isinstance(sine, Sinusoid) and -0.1 <= slope.grade <= 0.1
    x = np.linspace(0.0, 20.0, 41)
    assert np.allclose(terrain.height(x), slope.height(x) + sine.height(x))
    again, _ = level.sample(np.random.default_rng(5))
    assert again == terrain, "one rng state, one terrain"


@pytest.mark.parametrize(("parts", "where"), [
    ([], "terrain.parts"),
    ([{"kind": "slope", "grade": 2.0}], "terrain.parts[0].grade"),
    ([{"kind": "composite", "parts": ["flat"]}], "terrain.parts"),
    ([{"kind": "hill", "up": 0.1, "down": -0.1}] * 3, "terrain.parts"),  # 6 slope changes > 4
])
def test_bad_composite_names_the_part(parts, where):
    with pytest.raises(CurriculumError, match=re.escape(where)):
        Level(name="bad", terrain={"kind": "composite", "parts": parts})


def test_randomized_config_draws_every_family_uniformly():
    curriculum = Curriculum.from_yaml(CONFIG_DIR / "randomized.yaml")
    rng = np.random.default_rng(0)
    names = [type(curriculum.sample(rng)[0]).__name__ for _ in range(1400)]
    counts = {name: names.count(name) for name in set(names)}
    assert set(counts) == {"Flat", "Slope", "Hill", "Sinusoid", "Irregular", "Composite"}
    assert 60 < counts["Hill"] < 145 and 60 < counts["Sinusoid"] < 145  # one level each of 14: ~100
