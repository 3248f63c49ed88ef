"""Options where one would silently override the other are refused together, naming both
(the env docstrings' Arguments sections list them); each alone still works."""

from __future__ import annotations

import gymnasium as gym
import pytest

import taga_envs  # noqa: F401 - registers TagaBiped-v0
from taga_envs.envs.core import RewardWeights
from taga_envs.envs.pair import TagaPairEnv
from taga_envs.envs.vector import TagaBipedVectorEnv
from taga_envs.model import Flat, Push

BIPED_CONFLICTS = [
    ({"curriculum": "slopes", "terrain": lambda rng: Flat()}, ("terrain", "curriculum")),
    ({"curriculum": "slopes", "terrain": "slope:0.05@3"}, ("terrain", "curriculum")),
    ({"curriculum": "slopes", "pushes": [Push(100.0, 0.1, 1.0)]}, ("pushes", "curriculum")),
    ({"target_speed": 1.0, "reward_weights": RewardWeights(target_speed=1.2)},
     ("target_speed", "reward_weights.target_speed")),
]
PAIR_CONFLICTS = [
    ({"character": {}, "character_ranges": [{"u0_offset": [0.0, 0.1]}]}, ("character", "character_ranges")),
    ({"phase_offset": 0.2, "phase_offset_range": [0.0, 0.3]}, ("phase_offset", "phase_offset_range")),
    ({"pulse": False, "pulse_amplitude": -1.0}, ("pulse_amplitude", "pulse=False")),
    ({"pulse": False, "pulse_duration": 0.2}, ("pulse_duration", "pulse=False")),
    ({"action_mode": "rate", "residual_deadzone": 0.1}, ("residual_deadzone", "action_mode='rate'")),
    ({"action_mode": "level", "residual_delay": 1.0}, ("residual_delay", "action_mode='level'")),
    ({"action_mode": "rate", "residual_gate": "phase"}, ("residual_gate", "action_mode='rate'")),
    ({"higher_center": False, "action_mode": "residual"}, ("action_mode", "higher_center=False")),
    ({"higher_center": False, "u0_hip_limit": 1.6}, ("u0_hip_limit", "higher_center=False")),
]


def _ids(value) -> str:
    return "-".join(value) if isinstance(value, tuple) else ""


def _refused(make, kwargs, names) -> None:
    with pytest.raises(ValueError, match="cannot be given together") as info:
        make(**kwargs)
    assert all(name in str(info.value) for name in names), info.value
    for key in kwargs:  # each option alone works (the conflict, not the value, was refused)
        alone = {key: kwargs[key]}
        if key.startswith("residual_"):  # alone: in the residual mode, where it acts
            alone["action_mode"] = "residual"
        make(**alone)


@pytest.mark.parametrize(("kwargs", "names"), BIPED_CONFLICTS, ids=_ids)
def test_biped_conflicts_are_refused_in_the_single_and_the_vector_env(kwargs, names):
    _refused(lambda **kw: gym.make("TagaBiped-v0", **kw), kwargs, names)
    _refused(lambda **kw: TagaBipedVectorEnv(2, **kw), kwargs, names)


def test_a_terrain_list_beside_a_curriculum_is_refused():
    with pytest.raises(ValueError, match="terrain and curriculum cannot be given together"):
        TagaBipedVectorEnv(2, terrain=["flat", "flat"], curriculum="slopes")


def test_empty_pushes_beside_a_curriculum_are_not_given():
    assert gym.make("TagaBiped-v0", curriculum="slopes", pushes=[]).unwrapped.curriculum is not None


@pytest.mark.parametrize(("kwargs", "names"), PAIR_CONFLICTS, ids=_ids)
def test_pair_conflicts_are_refused(kwargs, names):
    _refused(TagaPairEnv, kwargs, names)


def test_the_defaults_beside_their_overrides_are_not_given():
    """The default of an overridden option is what it would be anyway: allowed."""
    TagaPairEnv(pulse=False, pulse_amplitude=TagaPairEnv().pulse_amplitude)
    TagaPairEnv(higher_center=False, action_mode="rate", residual_deadzone=0.0)
    TagaPairEnv(phase_offset=0.0, phase_offset_range=[0.0, 0.3])
