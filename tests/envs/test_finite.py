"""Nothing non-finite leaves a step: reward weights have a finite maximum, and a value that is
not finite anyway (a weight forced past its check) ends the episode as a diverging one does."""

from __future__ import annotations

import math

import numpy as np
import pytest

from agents.sb3_pair import PairBatchSB3VecEnv
from taga_envs.envs.biped import TagaBipedEnv
from taga_envs.envs.core import REWARD_WEIGHT_MAX, RewardWeights
from taga_envs.envs.pair import PairRewardWeights, TagaPairEnv
from taga_envs.envs.vector import TagaBipedVectorEnv


def _force(weights, **values) -> None:
    """Put values past the check into frozen weights (what no valid configuration can do)."""
    for name, value in values.items():
        object.__setattr__(weights, name, value)


@pytest.mark.parametrize("cls", [RewardWeights, PairRewardWeights])
def test_every_reward_weight_is_refused_past_the_maximum_naming_it(cls):
    names = [name for name in ("forward", "alive", "energy", "fall", "action", "phase", "distance", "speed",
                               "drive", "lock") if name in cls.__dataclass_fields__]
    for name in names:
        assert getattr(cls(**{name: REWARD_WEIGHT_MAX}), name) == REWARD_WEIGHT_MAX
        with pytest.raises(ValueError, match=rf"{cls.__name__}\.{name} = 1e\+308 is outside the allowed"):
            cls(**{name: 1e308})


@pytest.mark.parametrize("weights", [{"energy": REWARD_WEIGHT_MAX}, {"forward": REWARD_WEIGHT_MAX},
                                     {"fall": REWARD_WEIGHT_MAX, "alive": REWARD_WEIGHT_MAX}])
def test_the_largest_weights_give_finite_rewards(weights):
    env = TagaBipedEnv(reward_weights=RewardWeights(**weights))
    env.reset(seed=0)
    for _ in range(60):
        obs, reward, terminated, truncated, info = env.step(np.ones(9, np.float32))
        assert math.isfinite(reward) and np.isfinite(obs).all()
        if terminated or truncated:
            break


def test_a_non_finite_reward_ends_the_single_env_episode_diverged():
    """energy = 1e308 made the first reward -inf with terminated False."""
    env = TagaBipedEnv()
    env.reset(seed=0)
    _force(env.core.reward, energy=1e308)
    obs, reward, terminated, truncated, info = env.step(np.zeros(9, np.float32))
    assert (reward, terminated, truncated, info["diverged"]) == (-10.0, True, False, True)
    assert np.isfinite(obs).all() and all(np.isfinite(v).all() for v in info.values())
    with pytest.raises(RuntimeError, match="reset"):  # ended as any episode does
        env.step(np.zeros(9, np.float32))


def test_a_non_finite_reward_ends_only_that_vector_env_which_then_restarts():
    env = TagaBipedVectorEnv(3)
    env.reset(seed=0)
    base = env.core.reward
    env.core.reward = RewardWeights()
    _force(env.core.reward, forward=math.inf)  # inf * a speed of 0 is NaN, else +-inf
    _, reward, terminated, truncated, info = env.step(np.zeros((3, 9), np.float32))
    assert terminated.all() and info["diverged"].all() and not truncated.any()
    assert np.isfinite(reward).all() and all(np.isfinite(v).all() for v in info.values())
    env.core.reward = base
    obs, reward, terminated, _, info = env.step(np.zeros((3, 9), np.float32))  # the autoreset step
    assert not terminated.any() and not info["diverged"].any() and np.isfinite(obs).all()


def test_a_non_finite_reward_ends_the_pair_episode_diverged():
    env = TagaPairEnv()
    env.reset(seed=0)
    _force(env.reward_weights, phase=math.inf)
    obs, rewards, terms, truncs, infos = env.step({a: np.zeros(1, np.float32) for a in env.agents})
    assert rewards == {"biped_0": -10.0, "biped_1": -10.0} and all(terms.values()) and env.agents == []
    assert all(info["diverged"] for info in infos.values())
    assert all(np.isfinite(o).all() for o in obs.values())


def test_a_non_finite_reward_ends_that_pair_of_the_sb3_batch():
    env = PairBatchSB3VecEnv(2)
    env.reset()
    _force(env.settings.reward_weights, speed=math.inf)  # |dv| > 0 once the bipeds move apart
    for _ in range(5):
        env.step_async(np.zeros((4, 1), np.float32))
        obs, rewards, dones, infos = env.step_wait()
        assert np.isfinite(obs).all() and np.isfinite(rewards).all()
        if dones.any():
            break
    assert dones.any() and all(infos[i]["diverged"] for i in np.nonzero(dones)[0])


def test_a_non_finite_reward_ends_that_env_of_the_sb3_adapter_which_restarts_it():
    from agents.sb3_vec import TagaSB3VecEnv

    env = TagaSB3VecEnv(2)
    env.reset()
    env.venv.core.reward = RewardWeights()
    _force(env.venv.core.reward, energy=math.inf)
    env.step_async(np.zeros((2, 9), np.float32))
    obs, rewards, dones, infos = env.step_wait()
    assert dones.all() and all(info["diverged"] for info in infos)
    assert np.isfinite(obs).all() and np.isfinite(rewards).all()
    assert all(np.isfinite(info["terminal_observation"]).all() for info in infos)
