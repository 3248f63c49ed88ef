"""The one validator (taga_envs.config), and a property over every config class built on it
(the classes themselves: ``tests/envs/test_env_config.py``, ``tests/agents/test_agent_config.py``)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from agents.config import PPOSettings
from taga_envs.config import Config, ConfigError, Integer, Number, build, integer, listof, nested, number
from taga_envs.validation import real


@dataclass(frozen=True)
class Inner(Config):
    rate: float = number(0.0, 1.0, low_open=True, default=0.5)
    sizes: tuple[int, ...] = listof(integer(1), default=(4,))


@dataclass(frozen=True)
class Outer(Config):
    count: int = integer(1, 10)
    inner: Inner = nested(Inner)


# --- the validator ----------------------------------------------------------------------------


def test_numpy_scalars_are_accepted_and_converted():
    cfg = build(Outer, {"count": np.int64(3), "inner": {"rate": np.float32(0.02), "sizes": [np.int8(2)]}})
    assert cfg.count == 3 and type(cfg.count) is int
    assert cfg.inner.rate == float(np.float32(0.02)) and type(cfg.inner.rate) is float
    assert cfg.inner.sizes == (2,) and type(cfg.inner.sizes[0]) is int
    ppo = PPOSettings.from_mapping({"learning_rate": np.float32(1e-3), "n_steps": np.int64(64)})
    assert ppo.learning_rate == float(np.float32(1e-3)) and ppo.n_steps == 64


@pytest.mark.parametrize("value", [True, False, np.bool_(True)])
def test_bools_are_not_numbers(value):
    with pytest.raises(ConfigError, match=r"^f\.yaml: inner\.rate: must be a real number, got .*bool"):
        build(Outer, {"count": 1, "inner": {"rate": value}}, "f.yaml")
    with pytest.raises(ConfigError, match=r"count: must be an integer"):
        build(Outer, {"count": value})
    with pytest.raises(ValueError, match="target_speed"):
        real("target_speed", value, 0.0, 5.0)


def test_errors_name_file_dotted_key_and_range():
    with pytest.raises(ConfigError) as info:
        build(Outer, {"count": 1, "inner": {"rate": 0.0}}, "configs/x.yaml")
    assert str(info.value) == "configs/x.yaml: inner.rate: 0.0 is outside the allowed range (0.0, 1.0]"
    assert info.value.path == "inner.rate" and info.value.source == "configs/x.yaml"
    with pytest.raises(ConfigError, match=r"^<dict>: inner\.sizes\[1\]: 0 must be >= 1$"):
        build(Outer, {"count": 1, "inner": {"sizes": [3, 0]}}, "<dict>")
    with pytest.raises(ConfigError, match=r"^count: missing required key$"):
        build(Outer, {})


def test_unknown_keys_are_named_with_the_allowed_ones():
    with pytest.raises(ConfigError, match=r"^f: inner\.rat: unknown key \(allowed: rate, sizes\)$"):
        build(Outer, {"count": 1, "inner": {"rat": 0.1}}, "f")


def test_direct_construction_checks_the_same_fields():
    with pytest.raises(ValueError, match=r"^Inner\.rate = 2\.0 is outside the allowed range \(0\.0, 1\.0\]$"):
        Inner(rate=2.0)
    with pytest.raises(TypeError, match=r"^Outer\.inner\.rate must be a real number"):
        Outer(count=1, inner={"rate": "x"})


def test_integers_compare_exactly_beyond_float_precision():
    with pytest.raises(ValueError, match="outside"):
        real("x", 2**53 + 1, 0, 2**53)
    assert real("x", 2**53, 0, 2**53) == 2.0**53
    with pytest.raises(ValueError, match="beyond the float range"):
        real("x", 10**400)


# --- a property: every declared range accepts just inside and refuses just outside ------------


def _declared_numbers() -> list[tuple[type, str, Number | Integer]]:
    """Every finite-ended number and integer field of the config classes."""
    from agents import config as agents_config
    from taga_envs.envs import curriculum
    from taga_envs.model import params

    out = []
    for module in (agents_config, curriculum, params):
        for cls in vars(module).values():
            if isinstance(cls, type) and issubclass(cls, Config) and dataclasses.is_dataclass(cls):
                for f in dataclasses.fields(cls):
                    check = f.metadata.get("check")
                    check = getattr(check, "inner", check)  # optional(...)
                    if isinstance(check, (Number, Integer)):
                        out.append((cls, f.name, check))
    return out


DECLARED = _declared_numbers()


def test_the_property_sees_the_config_classes():
    names = {(cls.__name__, name) for cls, name, _ in DECLARED}
    assert {("PPOSettings", "learning_rate"), ("BodyParams", "hip_mass"), ("CurriculumRule", "window"),
            ("BipedSuite", "duration"), ("TrainConfig", "n_envs")} <= names


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(DECLARED), st.sampled_from(["low", "high"]), st.booleans(),
       st.sampled_from([float, np.float64, int, np.int64]))
def test_values_just_inside_a_range_pass_and_just_outside_fail(entry, end, inside, kind):
    cls, name, check = entry
    bound = check.low if end == "low" else check.high
    if bound is None or not math.isfinite(bound):
        return
    is_open = getattr(check, f"{end}_open", False)
    outward = -1 if end == "low" else 1
    if isinstance(check, Integer) or kind in (int, np.int64):
        if isinstance(check, Number) and (is_open or float(bound) != int(bound)):
            return  # no integer sits just inside an open or fractional bound
        kind = {float: int, np.float64: np.int64}.get(kind, kind)  # an integer field takes ints only
        value = kind(int(bound) if inside else int(bound) + outward)
    else:
        # closed end: the bound itself is in, the next float out; open end: the reverse
        toward = math.inf * (-outward if inside else outward)
        value = kind(math.nextafter(float(bound), toward) if inside == is_open else float(bound))
    accepted = True
    try:
        check(value)
    except ConfigError:
        accepted = False
    assert accepted == inside, (cls.__name__, name, value)
    if not inside:  # the class names the field and the bound (field checks run before rules between fields)
        with pytest.raises(ConfigError) as info:
            build(cls, {name: value, **_required_fill(cls, name)})
        assert info.value.path == name and str(bound) in str(info.value), str(info.value)


def _required_fill(cls: type, skip: str) -> dict:
    """Valid values of the other required fields."""
    fill = {"CurriculumRule": {"window": 10, "advance_threshold": 0.8, "fallback_threshold": 0.3},
            "SweepConfig": {"train": "train.yaml"}}
    return {k: v for k, v in fill.get(cls.__name__, {}).items() if k != skip}
