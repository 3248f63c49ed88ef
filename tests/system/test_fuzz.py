"""Fuzzing the entry points as a new user's mistakes arrive: every input either works, with
nothing non-finite in what it returns, or raises ValueError / TypeError naming the field;
nothing hangs (the profile's deadline bounds each example).

Surfaces: the model's parameters, terrain specs, the options of the three envs (single,
vector, pair, their conflicting pairs included), actions, reward weights, curriculum files,
the config classes of every YAML, train and bench configs mutated one key at a time, and
the command line.

Profiles (``tests/conftest.py``): ``HYPOTHESIS_PROFILE=ci`` (default, derandomized, few
examples: the file runs in well under a minute) and ``HYPOTHESIS_PROFILE=long`` (ten times
the examples, random), which ``python scripts/fuzz.py`` runs. The slower tests take a share
of the profile's ``max_examples`` (``_share``), so that the long profile scales them too.
"""

from __future__ import annotations

import contextlib
import copy
import dataclasses
import io
import math
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from gymnasium.vector import AutoresetMode
from hypothesis import event, given, note, settings
from hypothesis import strategies as st

from taga_envs import pair_v0
from taga_envs.cli import main as cli_main
from taga_envs.config import Config, ConfigError, build
from taga_envs.config import keys as config_keys
from taga_envs.envs.biped import TagaBipedEnv
from taga_envs.envs.core import ACTION_MODES as BIPED_ACTION_MODES
from taga_envs.envs.core import REWARD_WEIGHT_MAX, RewardWeights
from taga_envs.envs.curriculum import Curriculum, CurriculumRule
from taga_envs.envs.pair import ACTION_MODES as PAIR_ACTION_MODES
from taga_envs.envs.pair import PULSE_AMPLITUDE, PULSE_DURATION, U0_HIP_LIMIT, PairRewardWeights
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
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _share(fraction: float) -> settings:
    """Settings of a slower test: ``fraction`` of the profile's examples (at least 10)."""
    return settings(max_examples=max(10, int(settings.default.max_examples * fraction)))


def assert_finite(*values: Any) -> None:
    """Every number in ``values`` (arrays, dicts of them, scalars; strings and bools skipped) is finite."""
    for value in values:
        if isinstance(value, dict):
            assert_finite(*value.values())
        elif isinstance(value, np.ndarray) and value.dtype.kind in "fc":
            assert np.isfinite(value).all(), value
        elif isinstance(value, (float, np.floating)):
            assert math.isfinite(value), value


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
weight_values = st.one_of(st.floats(0.0, 2 * REWARD_WEIGHT_MAX), numbers, junk)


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
    "reward_weights": st.one_of(st.builds(
        RewardWeights, forward=st.floats(0, REWARD_WEIGHT_MAX), energy=st.floats(0, REWARD_WEIGHT_MAX),
        fall=st.floats(0, REWARD_WEIGHT_MAX), action=st.floats(0, REWARD_WEIGHT_MAX),
        target_speed=st.one_of(st.none(), st.floats(0.1, 4.9))), junk),
    "params": st.one_of(st.just(BipedParams()), junk),
    "curriculum": st.one_of(st.sampled_from(["slopes", "flat_only"]), junk),
    "action_deadzone": st.one_of(st.floats(-0.1, 0.6), numbers, junk),
    "render_mode": st.one_of(st.sampled_from(["rgb_array", "human", "rgb"]), junk),
}
ALIASES = {"pushes": ("pushes", "Push."), "reward_weights": ("reward",), "terrain": TERRAIN_NAMES,
           "target_speed": ("target_speed",), "curriculum": ("curriculum", "curricula")}
EXTREME_ACTIONS = (1.0, -1.0, 5.0, -5.0, 0.3)
"""Actions of every step of a fuzzed env: the box's corners, beyond them (clipped), and inside."""


def _names(kwargs: dict[str, Any]) -> tuple[str, ...]:
    return tuple(name for key in kwargs for name in ALIASES.get(key, (key,)))


def no_biped_conflict(kwargs: dict[str, Any], curriculum: Any) -> None:
    """An accepted biped config gives no option that another overrides (the conflicts the
    envs refuse): no terrain or pushes beside a curriculum, one target speed."""
    if curriculum is not None:
        assert kwargs.get("terrain") is None and not kwargs.get("pushes"), kwargs
    weights = kwargs.get("reward_weights")
    assert kwargs.get("target_speed") is None or weights is None or weights.target_speed is None, kwargs


def no_pair_conflict(env) -> None:
    """An accepted pair config gives no option that another overrides."""
    assert env.phase_offset == 0.0 or env.phase_offset_range is None
    assert env.pulse or (env.pulse_amplitude, env.pulse_duration) == (PULSE_AMPLITUDE, PULSE_DURATION)
    assert env.action_mode in ("residual", "differential") or \
        (env.residual_deadzone, env.residual_delay, env.residual_gate) == (0.0, 0.0, "time")
    assert env.higher_center or (env.action_mode, env.u0_hip_limit) == ("rate", U0_HIP_LIMIT)


def _steps_ok(env, steps: int = 3) -> None:
    """A few steps of extreme actions: every observation, reward and info is finite."""
    shape = env.action_space.shape
    for k in range(steps):
        obs, reward, terminated, truncated, info = env.step(np.full(shape, EXTREME_ACTIONS[k], np.float32))
        assert_finite(obs, reward, info)
        if np.ndim(terminated) == 0 and (terminated or truncated):
            env.reset(seed=k)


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
    no_biped_conflict(kwargs, env.curriculum)
    if env.core.substeps > 2000:  # a valid but slow control step: construction was the point
        return
    assert_finite(*env.reset(seed=0))
    _steps_ok(env)


VECTOR_VALUES: dict[str, st.SearchStrategy] = {
    "num_envs": st.one_of(st.integers(-1, 4), st.just(np.int64(2)), huge_ints, junk),
    "autoreset_mode": st.one_of(st.sampled_from([AutoresetMode.NEXT_STEP, AutoresetMode.DISABLED,
                                                 AutoresetMode.SAME_STEP, "NextStep", "Disabled", "next"]),
                                junk),
    "terrain": st.one_of(ENV_VALUES["terrain"], st.lists(st.one_of(terrain_specs(), terrains), max_size=3)),
    **{k: ENV_VALUES[k] for k in ("action_mode", "control_dt", "max_episode_steps", "target_speed",
                                   "init_noise", "pushes", "reward_weights", "curriculum",
                                   "action_deadzone")},
}


@_share(0.5)
@given(kwargs=st.dictionaries(st.sampled_from(sorted(VECTOR_VALUES)), st.none(), min_size=1, max_size=4)
       .flatmap(lambda keys: st.fixed_dictionaries({k: VECTOR_VALUES[k] for k in keys})))
def test_fuzz_vector_env_kwargs(kwargs):
    try:
        env = TagaBipedVectorEnv(**kwargs)
    except ERRORS as err:
        check_error(err, _names(kwargs))
        return
    no_biped_conflict(kwargs, env.curricula)
    if env.core.substeps * env.num_envs > 2000:
        return
    assert_finite(*env.reset(seed=0))
    for k in range(3):
        if env.autoreset_mode is AutoresetMode.DISABLED and env._autoreset.any():
            env.reset(options={"reset_mask": env._autoreset.copy()})
        actions = np.full(env.action_space.shape, EXTREME_ACTIONS[k], np.float32)
        assert_finite(*env.step(actions))



@_share(0.5)
@given(cls=st.sampled_from([RewardWeights, PairRewardWeights]), data=st.data())
def test_fuzz_reward_weights(cls, data):
    """Any weights: refused naming the weight, or every reward of a few extreme steps finite
    (``energy=1e308`` made the first reward -inf, ``forward=1e308`` +inf within 60 steps)."""
    names = [f.name for f in dataclasses.fields(cls)]
    values = data.draw(st.dictionaries(st.sampled_from(names), weight_values, min_size=1, max_size=3))
    try:
        weights = cls(**values)
    except ERRORS as err:
        check_error(err, tuple(f"{cls.__name__}.{name}" for name in values))
        return
    if cls is RewardWeights:
        env = TagaBipedEnv(reward_weights=weights, action_mode="u0")
        assert_finite(*env.reset(seed=0))
        _steps_ok(env, 5)
        return
    env = pair_v0.parallel_env(reward_weights=weights, interaction_start=0.0)
    env.reset(seed=0)
    for k in range(3):
        if not env.agents:
            env.reset(seed=k)
        assert_finite(*env.step({a: np.full(1, EXTREME_ACTIONS[k], np.float32) for a in env.agents}))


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
        st.dictionaries(st.sampled_from(["phase", "alive", "lock_band", "nope"]), weight_values, max_size=2),
        junk),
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
    "character_ranges": st.one_of(st.lists(st.dictionaries(
        st.sampled_from(["u0_offset", "leg_scale", "mass_scale", "x"]),
        st.one_of(st.lists(st.floats(-1.0, 2.0), min_size=2, max_size=2), numbers), max_size=2), max_size=2),
        junk),
    "phase_offset_range": st.one_of(st.lists(st.floats(-1.2, 1.2), min_size=2, max_size=2), junk),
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
    no_pair_conflict(env)
    assert_finite(*env.reset(seed=0))
    for k in range(3):
        if not env.agents:
            env.reset(seed=k)
        assert_finite(*env.step({a: np.full(1, EXTREME_ACTIONS[k], np.float32) for a in env.agents}))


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
    optional={"min_episodes": st.one_of(st.integers(-1, 10), yaml_anything),
              "start_level": st.one_of(st.integers(-1, 4), yaml_anything),
              "review": st.one_of(st.floats(0, 1), yaml_anything), "description": yaml_anything,
              "bogus": st.integers()})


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


# --- config classes and config files ---------------------------------------------------------------------
# The values a YAML file can hold; ``config_values`` adds numpy scalars, which the classes take too.
yaml_values = st.one_of(
    st.none(), st.booleans(), st.integers(-10, 10**6), huge_ints,
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=6), st.sampled_from(["1e-3", "0x10", "nan", "", "true", "ppo"]),
    st.lists(st.one_of(st.integers(-3, 300), st.floats(-2, 2), st.text(max_size=2)), max_size=3),
    st.dictionaries(st.sampled_from(["a", "pi", "vf", "u0_offset", "kind"]), st.integers(-2, 64), max_size=2),
)
config_values = st.one_of(yaml_values, st.floats(-1e3, 1e3).map(np.float64),
                          st.integers(0, 100).map(np.int64))


def _config_classes() -> dict[type, dict[str, Any]]:
    """Every config class of the YAML files with a valid mapping of it (its defaults, where it
    has them), imported here: the agents layer loads torch."""
    from agents import bench_draw
    from agents import config as agent_config

    classes: dict[type, dict[str, Any]] = {
        CurriculumRule: {"window": 5, "advance_threshold": 0.8, "fallback_threshold": 0.2},
        RewardWeights: {}, PairRewardWeights: {},
    }
    for module in (agent_config, bench_draw):
        for value in vars(module).values():
            if isinstance(value, type) and issubclass(value, Config) and value is not Config \
                    and value.__module__ == module.__name__:
                try:
                    classes[value] = value().to_dict()
                except (TypeError, ValueError):  # a required key: the mapping comes from a file
                    continue
    return classes


CONFIG_CLASSES = _config_classes()


@_share(1.0)
@given(cls=st.sampled_from(sorted(CONFIG_CLASSES, key=lambda c: c.__name__)), data=st.data(),
       value=config_values)
def test_fuzz_config_classes(cls, data, value):
    """One key of a valid mapping set to any value: the class is built (and reads back from
    its ``to_dict``), or a ``ConfigError`` names that key, whatever the value's type."""
    key = data.draw(st.sampled_from(config_keys(cls)))
    mapping = {**CONFIG_CLASSES[cls], key: value}
    try:
        made = build(cls, mapping, "fuzz.yaml")
    except ERRORS as err:
        check_error(err, (key,))
        assert isinstance(err, ConfigError) and str(err).startswith("fuzz.yaml: "), repr(err)
        return
    assert build(cls, made.to_dict()) == made


def _leaves(data: Any, prefix: tuple = ()) -> list[tuple]:
    """Every key path of a nested mapping (mappings and their keys, lists as wholes)."""
    out = []
    if isinstance(data, dict):
        for key, value in data.items():
            out.append((*prefix, key))
            out += _leaves(value, (*prefix, key))
    return out


def _train_files() -> dict[str, dict[str, Any]]:
    from agents.config import read_yaml

    files = {"pair": "tests/data/tiny_pair.yaml", "biped": "configs/train/tiny_biped.yaml"}
    return {kind: read_yaml(Path(ROOT) / name, with_base=True) for kind, name in files.items()}


TRAIN_FILES = _train_files()


def _mutated(raw: dict[str, Any], path: tuple, value: Any) -> dict[str, Any]:
    out = copy.deepcopy(raw)
    node = out
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return out


@_share(0.5)
@given(kind=st.sampled_from(["biped", "pair"]), data=st.data(), value=config_values)
def test_fuzz_train_configs(kind, data, value):
    """A tiny train config with one key (in the file, or an env option it leaves out) set to
    any value: it loads, its envs built, or the error names the file and that key."""
    from agents.config import TrainConfig
    from taga_envs.envs.config import BipedEnvConfig, PairEnvConfig, yaml_keys

    raw = TRAIN_FILES[kind]
    env_keys = yaml_keys(BipedEnvConfig if kind == "biped" else PairEnvConfig)
    paths = sorted({*(p for p in _leaves(raw) if p[0] != "stages"), *(("env", k) for k in env_keys)}, key=str)
    path = data.draw(st.sampled_from(paths))
    note(f"{'.'.join(map(str, path))} = {value!r}")
    try:
        cfg = TrainConfig.load(_mutated(raw, path, value), source="fuzz.yaml")
    except ERRORS as err:
        check_error(err, (str(path[-1]),))
        assert str(err).startswith("fuzz.yaml"), err
        return
    assert TrainConfig.load(cfg.to_dict(), check_envs=False).to_dict() == cfg.to_dict()


BENCH_FILE = yaml.safe_load((Path(ROOT) / "configs" / "bench" / "tiny.yaml").read_text(encoding="utf-8"))


@_share(0.5)
@given(data=st.data(), value=config_values)
def test_fuzz_bench_configs(data, value):
    """The tiny bench config with one key set to any value: it loads, or the error names that key."""
    from agents.config import BenchConfig

    path = data.draw(st.sampled_from(sorted(_leaves(BENCH_FILE), key=str)))
    try:
        cfg = BenchConfig.load(_mutated(BENCH_FILE, path, value))
    except ERRORS as err:
        check_error(err, (str(path[-1]),))
        return
    assert BenchConfig.load(cfg.to_dict()) == cfg


SWEEP_FILE = yaml.safe_load((Path(ROOT) / "configs" / "sweep" / "tiny.yaml").read_text(encoding="utf-8"))
SWEEP_FILE["train"] = str(Path(ROOT) / "configs" / "train" / "tiny_biped.yaml")


@_share(0.3)
@given(data=st.data(), value=st.one_of(yaml_values, st.dictionaries(
    st.sampled_from(["uniform", "loguniform", "randint", "choice", "grid", "normal"]),
    st.one_of(st.lists(st.one_of(st.floats(-1, 2), st.integers(-2, 4), huge_ints), max_size=3), yaml_values),
    min_size=1, max_size=2)))
def test_fuzz_sweep_configs(data, value):
    """The tiny sweep config with one key (a search-space entry included) set to any value:
    it loads, or the error names the file and that key."""
    from agents.config import SweepConfig

    paths = sorted({*_leaves(SWEEP_FILE), ("search_space", "env.reward_weights.fall")}, key=str)
    path = data.draw(st.sampled_from(paths))
    fd, name = tempfile.mkstemp(suffix=".yaml")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            yaml.safe_dump(_mutated(SWEEP_FILE, path, value), fh)
        try:
            SweepConfig.load(name)
        except ERRORS as err:
            check_error(err, (str(path[-1]),))
            assert str(err).startswith(name), err
    finally:
        os.unlink(name)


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


def test_the_fuzz_script_runs_this_file_under_the_long_profile(load_script):
    cmd, env = load_script("fuzz").command(["-k", "env", "--seed", "7"])
    assert env["HYPOTHESIS_PROFILE"] == "long"
    assert cmd[1:3] == ["-m", "pytest"] and cmd[4] == os.path.abspath(__file__)
    assert cmd[-3:] == ["-k", "env", "--hypothesis-seed=7"]
