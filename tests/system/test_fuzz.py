"""Fuzzing the entry points: every input either works or raises ValueError /
TypeError naming the field; nothing hangs (the profile's deadline bounds each example).

Profiles (``tests/conftest.py``): ``HYPOTHESIS_PROFILE=ci`` (default, derandomized, few
examples) and ``HYPOTHESIS_PROFILE=long`` (many random examples, for local runs).
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import math
import os
import tempfile
from typing import Any

import numpy as np
import pytest
import yaml
from hypothesis import event, given, note
from hypothesis import strategies as st

from taga_envs import pair_v0
from taga_envs.cli import main as cli_main
from taga_envs.envs.biped import TagaBipedEnv
from taga_envs.envs.core import ACTION_MODES as BIPED_ACTION_MODES
from taga_envs.envs.core import RewardWeights
from taga_envs.envs.curriculum import Curriculum
from taga_envs.envs.pair import ACTION_MODES as PAIR_ACTION_MODES
from taga_envs.envs.vector import TagaBipedVectorEnv
from taga_envs.model import (
    BipedParams,
    BodyParams,
    Composite,
    FeedbackGains,
    Flat,
    GroundParams,
    Hill,
    Irregular,
    JointParams,
    NeuralParams,
    Push,
    Sinusoid,
    Slope,
    Terrain,
    TorqueGains,
    parse_terrain,
)

ERRORS = (ValueError, TypeError)


@pytest.fixture(scope="module", autouse=True)
def _compiled():
    """Load (or on a cold cache compile) every numba entry point before the first example,
    so that the profile's per-example deadline measures the example, not the compiler."""
    from taga_envs.precompile import STAGES

    for _, stage in STAGES:
        stage()
TERRAIN_NAMES = ("terrain", "Flat", "Slope", "Hill", "Sinusoid", "Irregular", "Composite")

# --- values a hostile but fair user passes ---------------------------------------------------------
huge_ints = st.sampled_from([10**400, -(10**400), 2**63, 2**64 + 1, -(2**70)])
junk = st.one_of(
    st.none(), st.booleans(), st.text(max_size=8), huge_ints, st.complex_numbers(max_magnitude=10),
    st.lists(st.floats(allow_nan=True), max_size=3),
    st.dictionaries(st.text(max_size=3), st.integers(), max_size=2),
    st.just(object()), st.just(b"0.1"), st.just(np.array([0.1, 0.2])),
)
numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**6, 10**6), huge_ints,
    st.floats(-1e3, 1e3).map(np.float32), st.integers(-1000, 1000).map(np.int64),
    st.floats(-1e3, 1e3).map(np.float64),
)
anything = st.one_of(numbers, junk)


def names_field(err: BaseException, names: tuple[str, ...]) -> bool:
    """Whether the error's message names one of ``names``."""
    text = str(err)
    return any(name in text for name in names)


def check_error(err: BaseException, names: tuple[str, ...]) -> None:
    event("refused")  # --hypothesis-show-statistics shows how many inputs were refused
    assert isinstance(err, ERRORS), f"{type(err).__name__}: {err}"
    assert not isinstance(err, OverflowError), err
    assert names_field(err, names), f"{err!r} names none of {names}"
    assert len(str(err)) < 600


# --- params ---------------------------------------------------------------------------------------------
PARAM_CLASSES = (BodyParams, JointParams, GroundParams, NeuralParams, TorqueGains, FeedbackGains)


@given(cls=st.sampled_from(PARAM_CLASSES), data=st.data(), value=anything)
def test_fuzz_param_fields(cls, data, value):
    field = data.draw(st.sampled_from([f.name for f in dataclasses.fields(cls)]))
    try:
        made = cls(**{field: value})
    except ERRORS as err:
        check_error(err, (f"{cls.__name__}.{field}",))
        return
    stored = getattr(made, field)
    assert type(stored) is float and math.isfinite(stored)  # numbers are stored as floats
    BipedParams(**{_part(cls): made})


def _part(cls: type) -> str:
    return {BodyParams: "body", JointParams: "joints", GroundParams: "ground", NeuralParams: "neural",
            TorqueGains: "torque", FeedbackGains: "feedback"}[cls]


@given(data=st.one_of(st.dictionaries(st.sampled_from(["u0", "fall_height", "body", "torque", "speed"]),
                                      st.one_of(anything, st.dictionaries(st.sampled_from(
                                          ["hip_mass", "ankle_flexor", "nope"]), anything, max_size=2)),
                                      max_size=3), junk))
def test_fuzz_params_from_dict(data):
    try:
        BipedParams.from_dict(data)
    except ERRORS as err:
        check_error(err, ("BipedParams", "field", *(cls.__name__ + "." for cls in PARAM_CLASSES)))


# --- terrain specs --------------------------------------------------------------------------------------
number_text = st.one_of(
    st.floats(-2.0, 2.0).map(repr), st.integers(-5, 300).map(str), st.floats(allow_nan=True).map(repr),
    st.sampled_from(["", " ", "nan", "inf", "-inf", "1e999", "1e+2", "abc", "0x10", "1_0", "+1", "--1"]),
)
kinds = st.sampled_from(["flat", "slope", "hill", "sine", "irregular", "", "mountain", "Slope", " slope "])


@st.composite
def terrain_specs(draw) -> str:
    parts = []
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(kinds)
        args = draw(st.lists(number_text, max_size=5))
        text = kind + (":" + ",".join(args) if args or draw(st.booleans()) else "")
        if draw(st.booleans()):
            text += "@" + draw(number_text)
        parts.append(text)
    return "+".join(parts)


@given(spec=st.one_of(terrain_specs(), st.text(max_size=20), junk))
def test_fuzz_terrain_specs(spec):
    try:
        terrain = parse_terrain(spec)
    except ERRORS as err:
        check_error(err, TERRAIN_NAMES)
        return
    note(terrain.spec_string())
    assert parse_terrain(terrain.spec_string()).spec_string() == terrain.spec_string()
    heights = terrain.height(np.linspace(-5.0, 50.0, 23))
    assert np.isfinite(heights).all()


small = st.floats(-0.9, 0.9)
terrains = st.one_of(
    st.builds(Flat, st.floats(-50, 50)), st.builds(Slope, small, st.floats(-100, 100)),
    st.builds(Hill, st.floats(0.01, 0.5), st.floats(-0.5, -0.01), st.floats(-100, 100), st.floats(0.5, 50)),
    st.builds(Sinusoid, st.floats(0.1, 100), st.floats(0, 1), st.floats(-100, 100), st.floats(1, 300)),
    st.builds(Irregular, st.integers(0, 2**64 - 1), st.floats(0, 0.5), st.floats(1, 10), st.floats(-10, 10),
              st.floats(1, 300)),
)


@given(parts=st.lists(terrains, min_size=1, max_size=3))
def test_fuzz_terrain_spec_strings_round_trip(parts):
    try:
        terrain: Terrain = parts[0] if len(parts) == 1 else Composite(tuple(parts))
    except ValueError as err:  # too many slope changes for the kernel
        check_error(err, ("Composite.parts",))
        return
    assert parse_terrain(terrain.spec_string()) == terrain
    assert str(terrain) == terrain.spec_string()


# --- env kwargs ------------------------------------------------------------------------------------------
ENV_VALUES: dict[str, st.SearchStrategy] = {
    "terrain": st.one_of(terrain_specs(), terrains, junk),
    "action_mode": st.one_of(st.sampled_from(["u0", "u0+gains", "u0+gains+hip", "U0", ""]), junk),
    "control_dt": st.one_of(st.sampled_from([0.02, 0.01, 0.04, np.float32(0.02), 0.0201, 1e4, 0.0]),
                            numbers, junk),
    "dt": st.one_of(st.sampled_from([1e-4, 2e-4, 5e-5, 1e-12, 1e-300, 3e-4, np.float32(1e-4)]),
                    numbers, junk),
    "max_episode_steps": st.one_of(st.integers(-3, 2000), st.just(np.int64(50)), huge_ints, junk),
    "target_speed": st.one_of(st.floats(0.0, 6.0), numbers, junk),
    "init_noise": st.one_of(st.floats(0.0, 0.3), numbers, junk),
    "pushes": st.one_of(st.lists(st.one_of(
        st.builds(Push, st.floats(-500, 500), st.floats(0.01, 1), st.floats(0, 5)),
        st.tuples(numbers, numbers, numbers), junk), max_size=5), junk),
    "reward_weights": st.one_of(st.builds(RewardWeights), junk),
    "params": st.one_of(st.just(BipedParams()), junk),
    "curriculum": junk,
    "render_mode": st.one_of(st.sampled_from(["rgb_array", "human", "rgb"]), junk),
}
ALIASES = {"pushes": ("pushes", "Push."), "reward_weights": ("reward",), "terrain": TERRAIN_NAMES,
           "target_speed": ("target_speed",)}


def _names(kwargs: dict[str, Any]) -> tuple[str, ...]:
    return tuple(name for key in kwargs for name in ALIASES.get(key, (key,)))


def _step_ok(env, action) -> None:
    obs = env.step(action)[0]
    assert np.isfinite(obs).all()


@given(kwargs=st.dictionaries(st.sampled_from(sorted(ENV_VALUES)), st.none(), min_size=1, max_size=4)
       .flatmap(lambda keys: st.fixed_dictionaries({k: ENV_VALUES[k] for k in keys})))
def test_fuzz_env_kwargs(kwargs):
    if isinstance(kwargs.get("render_mode"), str) and kwargs["render_mode"] == "human":  # no windows in CI
        kwargs.pop("render_mode")
    try:
        env = TagaBipedEnv(**kwargs)
    except ERRORS as err:
        check_error(err, _names(kwargs))
        return
    if env.core.substeps > 2000:  # a valid but slow control step: construction was the point
        return
    env.reset(seed=0)
    _step_ok(env, np.zeros(env.action_space.shape, np.float32))


PAIR_VALUES: dict[str, st.SearchStrategy] = {
    "character": st.one_of(st.dictionaries(st.sampled_from(["u0_offset", "leg_scale", "mass_scale", "x"]),
                                           numbers, max_size=2), junk),
    "pulse": st.one_of(st.booleans(), junk), "higher_center": st.one_of(st.booleans(), junk),
    "pulse_amplitude": st.one_of(st.floats(-12, 12), numbers, junk),
    "pulse_duration": st.one_of(st.floats(0, 1.2), numbers, junk),
    "action_mode": st.one_of(st.sampled_from([*PAIR_ACTION_MODES, "u0"]), junk),
    "phase_offset": st.one_of(st.floats(-1.2, 1.2), numbers, junk),
    "interaction_start": st.one_of(st.floats(0, 700), numbers, junk),
    "max_cycles": st.one_of(st.integers(-2, 5000), huge_ints, junk),
    "control_dt": st.one_of(st.sampled_from([0.02, 0.004, 0.003, 1e4]), numbers, junk),
    "dt": st.one_of(st.sampled_from([1e-4, 2e-4, 5e-5, 3e-5, 1e-12]), numbers, junk),
    "reward_mode": st.one_of(st.sampled_from(["shared", "individual", "both"]), junk),
    "reward_weights": st.one_of(
        st.dictionaries(st.sampled_from(["phase", "alive", "nope"]), numbers, max_size=2), junk),
    "terrain": st.one_of(terrain_specs(), terrains, junk),
    "init_noise": st.one_of(st.floats(0, 0.3), numbers, junk),
    "residual_deadzone": st.one_of(st.floats(-0.1, 0.6), numbers, junk),
    "residual_delay": st.one_of(st.floats(-1, 700), numbers, junk),
    "residual_gate": st.one_of(st.sampled_from(["time", "phase", "lock"]), junk),
    "gate_slowing": st.one_of(st.floats(-0.5, 1.5), numbers, junk),
    "gate_gain_rate": st.one_of(st.floats(-0.5, 1.5), numbers, junk),
    "gate_gain_proportional": st.one_of(st.floats(-0.5, 6.0), numbers, junk),
    "gate_distance_gain": st.one_of(st.floats(-0.5, 11.0), numbers, junk),
    "u0_hip_limit": st.one_of(st.floats(-0.5, 3.5), numbers, junk),
    "render_mode": st.one_of(st.just("rgb_array"), junk),
}


@given(kwargs=st.dictionaries(st.sampled_from(sorted(PAIR_VALUES)), st.none(), min_size=1, max_size=4)
       .flatmap(lambda keys: st.fixed_dictionaries({k: PAIR_VALUES[k] for k in keys})))
def test_fuzz_pair_env_kwargs(kwargs):
    try:
        env = pair_v0.parallel_env(**kwargs)
    except ERRORS as err:
        check_error(err, _names(kwargs) + ("character",))
        return
    env.reset(seed=0)
    obs = env.step({a: np.zeros(1, np.float32) for a in env.agents})[0]
    assert all(np.isfinite(o).all() for o in obs.values())


# --- actions in every mode, single, vector and pair --------------------------------------------------------
_ENVS: dict[Any, Any] = {}


def _env(kind: str, mode: str):
    """One env per kind and mode for the whole module (building them per example is the slow part)."""
    key = (kind, mode)
    if key not in _ENVS:
        if kind == "single":
            _ENVS[key] = TagaBipedEnv(action_mode=mode)
        elif kind == "vector":
            _ENVS[key] = TagaBipedVectorEnv(2, action_mode=mode)
        else:
            _ENVS[key] = pair_v0.parallel_env(action_mode=mode, interaction_start=0.0)
        _ENVS[key].reset(seed=0)
    return _ENVS[key]


dtypes = st.sampled_from([np.float32, np.float64, np.int64, np.int8, np.uint8, np.bool_, np.complex64,
                          np.str_, object, np.float16])


@st.composite
def actions(draw, shape: tuple[int, ...]) -> Any:
    """Arrays of the right or a wrong shape and any dtype, lists, scalars and junk."""
    which = draw(st.integers(0, 4))
    if which == 0:
        shape = draw(st.one_of(st.just(shape), st.lists(st.integers(0, 12), max_size=3).map(tuple)))
        values = draw(st.lists(st.floats(allow_nan=True, allow_infinity=True, width=32),
                               min_size=int(np.prod(shape)), max_size=int(np.prod(shape))))
        return np.array(values, dtype=np.float64).reshape(shape).astype(draw(dtypes))
    if which == 1:
        return np.array(draw(st.lists(st.floats(-3, 3), min_size=int(np.prod(shape)),
                                      max_size=int(np.prod(shape))))).reshape(shape).tolist()
    if which == 2:
        return draw(st.lists(st.one_of(st.floats(-2, 2), st.booleans(), st.text(max_size=2), st.none()),
                             min_size=shape[-1], max_size=shape[-1]))
    return draw(anything)


@st.composite
def env_and_action(draw):
    kind = draw(st.sampled_from(["single", "vector", "pair"]))
    modes = PAIR_ACTION_MODES if kind == "pair" else BIPED_ACTION_MODES
    mode = draw(st.sampled_from(modes))
    env = _env(kind, mode)
    if kind == "pair":
        action = {"biped_0": draw(actions((1,))), "biped_1": draw(actions((1,)))}
        if draw(st.booleans()):
            action = draw(st.one_of(st.just({"biped_0": np.zeros(1)}), junk, st.just({"x": 1, **action})))
        return kind, env, action
    shape = env.action_space.shape
    return kind, env, draw(actions(shape))


def _valid_action(kind: str, env) -> Any:
    if kind == "pair":
        return {a: np.zeros(1, np.float32) for a in ("biped_0", "biped_1")}
    return np.zeros(env.action_space.shape, np.float32)


def _step(kind: str, env, action) -> None:
    if kind == "pair" and not env.agents:
        env.reset(seed=1)
    out = env.step(action)
    if kind == "single" and (out[2] or out[3]):
        env.reset(seed=1)


@given(case=env_and_action())
def test_fuzz_actions(case):
    kind, env, action = case
    try:
        _step(kind, env, action)
    except ERRORS as err:
        check_error(err, ("action",))
        _step(kind, env, _valid_action(kind, env))  # a refused action leaves the env working


# --- curriculum files --------------------------------------------------------------------------------------
yaml_junk = st.one_of(st.none(), st.booleans(), st.text(max_size=8), huge_ints,
                      st.lists(st.floats(allow_nan=True), max_size=3),
                      st.dictionaries(st.text(max_size=3), st.integers(), max_size=2))
yaml_anything = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**6, 10**6),
                          yaml_junk)
level = st.fixed_dictionaries(
    {"name": st.one_of(st.text(min_size=1, max_size=6), yaml_junk),
     "terrain": st.one_of(terrain_specs(), st.fixed_dictionaries(
         {"kind": st.sampled_from(["slope", "hill", "sine", "irregular", "flat", "cliff"])},
         optional={"grade": st.one_of(small, st.lists(small, min_size=2, max_size=2), yaml_anything),
                   "start": st.one_of(st.floats(0, 10), yaml_anything),
                   "seed": st.one_of(st.integers(-1, 10), yaml_anything),
                   "roughness": st.floats(-0.1, 0.2)}), yaml_anything)},
    optional={"pushes": st.one_of(st.lists(st.fixed_dictionaries(
        {"force": st.one_of(st.floats(-500, 500), yaml_anything),
         "duration": st.one_of(st.floats(0, 1), yaml_anything),
         "start": st.one_of(st.lists(st.floats(0, 10), min_size=2, max_size=2), yaml_anything)}),
        max_size=6), yaml_junk),
        "extra": yaml_anything})
curricula = st.fixed_dictionaries(
    {"window": st.one_of(st.integers(-1, 30), yaml_anything),
     "advance_threshold": st.one_of(st.floats(0, 1.2), yaml_anything),
     "fallback_threshold": st.one_of(st.floats(-0.1, 1), yaml_anything),
     "levels": st.one_of(st.lists(level, min_size=1, max_size=3), yaml_anything)},
    optional={"min_episodes": st.integers(-1, 10), "start_level": st.integers(-1, 4),
              "review": st.floats(0, 1), "bogus": st.integers()})


@given(data=st.one_of(curricula, st.text(max_size=40)))
def test_fuzz_curriculum_files(data):
    text = yaml.safe_dump(data) if isinstance(data, dict) else data
    fd, path = tempfile.mkstemp(suffix=".yaml")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        try:
            curriculum = Curriculum.from_yaml(path)
        except ERRORS as err:
            check_error(err, (path,))
            assert str(err).startswith(path)
            return
        rng = np.random.default_rng(0)
        for _ in range(3):
            terrain, pushes = curriculum.sample(rng)
            assert isinstance(terrain, Terrain) and len(pushes) <= 4
            assert np.isfinite(terrain.height(np.linspace(0, 30, 7))).all()
            curriculum.record(bool(rng.integers(2)))
    finally:
        os.unlink(path)


# --- CLI flags ----------------------------------------------------------------------------------------------
flag_values = {
    "--duration": st.sampled_from(["0.05", "0.3", "0", "-1", "nan", "inf", "1e9", "abc", "", "1e5"]),
    "--dt": st.sampled_from(["1e-4", "2e-4", "5e-5", "1e-300", "1e-12", "0", "x", "3e-4", "nan"]),
    "--u0": st.sampled_from(["5.0", "nan", "1e400", "-60", "x", "0"]),
    "--params": st.sampled_from(["nominal", "corrected1991", "paper1991", "fast", ""]),
    "--terrain": st.one_of(terrain_specs(), st.sampled_from(["flat", "slope:0.05@1"])),
    "--push": st.sampled_from(["280:0.2@0.1", "abc", "1:1@nan", "1:0@1", "1e400:1@1", "1:1:1@1"]),
    "--bogus": st.just("1"),
}


@given(flags=st.dictionaries(st.sampled_from(sorted(flag_values)), st.none(), max_size=4)
       .flatmap(lambda keys: st.fixed_dictionaries({k: flag_values[k] for k in keys})),
       command=st.sampled_from(["simulate", "reproduce"]), figure=st.sampled_from(["fig6", "nope", ""]))
def test_fuzz_cli_flags(flags, command, figure):
    argv = [command] + ([figure, "--out", tempfile.gettempdir()] if command == "reproduce" else [])
    if command == "simulate":
        flags.setdefault("--duration", "0.05")
    for flag, value in flags.items():
        argv += [flag, value] if command == "simulate" or flag == "--params" else []
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        code = cli_main(argv + ["--json"] if command == "simulate" else argv)
    note(f"{argv} -> {code}: {err.getvalue()}")
    assert code in (0, 2)
    if code == 2:
        lines = err.getvalue().strip().splitlines()
        assert len(lines) == 1 and "Traceback" not in err.getvalue()
    else:
        assert out.getvalue().strip().startswith("{")
