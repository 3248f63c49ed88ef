"""TagaBiped-v0 and its native vector env against Gymnasium / SB3 expectations."""

from __future__ import annotations

import os
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import taga_envs  # noqa: F401  (registers TagaBiped-v0)
from taga_envs.envs.biped import TagaBipedEnv
from taga_envs.envs.core import U0_RANGE, RewardWeights
from taga_envs.envs.vector import TagaBipedVectorEnv
from taga_envs.model import NOMINAL, Irregular, Slope

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
MODES = ("u0", "u0+gains", "u0+gains+hip")


@pytest.mark.parametrize("mode", MODES)
def test_gymnasium_env_checker_passes_without_warnings(mode):
    env = gym.make("TagaBiped-v0", action_mode=mode)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped, skip_render_check=True)
    assert env.action_space.shape == ({"u0": 1, "u0+gains": 9, "u0+gains+hip": 11}[mode],)
    assert env.observation_space.shape == (62,)


@pytest.mark.parametrize("mode", MODES)
def test_sb3_env_checker_passes_without_warnings(mode):
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sb3_check_env(TagaBipedEnv(action_mode=mode), warn=True)


@pytest.mark.parametrize("mode", ["sync", "async", "vector_entry_point"])
def test_make_vec_works_in_every_mode(mode):
    envs = gym.make_vec("TagaBiped-v0", num_envs=2, vectorization_mode=mode)
    obs, _ = envs.reset(seed=3)
    assert obs.shape == (2, 62)
    obs, reward, terminated, truncated, _ = envs.step(np.zeros((2, 9), np.float32))
    assert obs.shape == (2, 62) and reward.shape == (2,) and not terminated.any()
    if mode == "vector_entry_point":
        assert isinstance(envs, TagaBipedVectorEnv)
    envs.close()


def _rollout(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        out.append(np.append(obs, [reward, terminated, truncated]))
        if terminated or truncated:
            break
    return np.concatenate(out)


def test_same_seed_replays_bit_for_bit():
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (150, 9)).astype(np.float32)
    env = TagaBipedEnv(terrain=lambda r: Irregular(seed=int(r.integers(1000))), init_noise=0.02)
    a = _rollout(env, 7, actions)
    b = _rollout(env, 7, actions)
    c = _rollout(env, 8, actions)
    assert np.array_equal(a, b)
    assert not np.array_equal(a[:62], c[:62]), "another seed must give another start"


def test_vector_env_equals_single_envs_with_the_same_seeds():
    n, steps, seed = 5, 120, 11
    rng = np.random.default_rng(1)
    actions = rng.uniform(-1, 1, (steps, n, 9)).astype(np.float32)
    terrain = lambda r: Irregular(seed=int(r.integers(1000)), roughness=0.02)  # noqa: E731
    vec = TagaBipedVectorEnv(n, terrain=terrain, init_noise=0.01, max_episode_steps=50)
    obs, _ = vec.reset(seed=seed)
    vec_obs, vec_rew = [obs], []
    for t in range(steps):
        obs, reward, *_ = vec.step(actions[t])
        vec_obs.append(obs)
        vec_rew.append(reward)
    vec_obs, vec_rew = np.stack(vec_obs), np.stack(vec_rew)
    for i in range(n):
        single = TagaBipedEnv(terrain=terrain, init_noise=0.01, max_episode_steps=50)
        obs, _ = single.reset(seed=seed + i)
        assert np.array_equal(obs, vec_obs[0, i])
        done = False
        for t in range(steps):
            if done:  # NEXT_STEP autoreset: the vector env resets on this step
                obs, _ = single.reset()
                reward, done = 0.0, False
            else:
                obs, reward, terminated, truncated, _ = single.step(actions[t, i])
                done = terminated or truncated
            assert np.array_equal(obs, vec_obs[t + 1, i]), (i, t)
            assert reward == vec_rew[t, i]


def test_zero_action_walks_the_whole_episode():
    env = gym.make("TagaBiped-v0")
    env.reset(seed=0)
    steps, total = 0, 0.0
    for _ in range(1000):
        _, reward, terminated, truncated, info = env.step(np.zeros(9, np.float32))
        steps += 1
        total += reward
        assert not terminated
        if truncated:
            break
    assert steps == 1000 and truncated
    assert info["distance"] > 20.0  # NOMINAL walks 1.26 m/s
    assert total > 0, "walking must earn more than its metabolic cost"


def test_low_drive_changes_the_speed_measurably():
    def speed_over_last_5_s(action0: float) -> float:
        env = TagaBipedEnv(action_mode="u0")
        env.reset(seed=0)
        x = []
        for _ in range(500):  # 5 s of walking, then 5 s of the tested drive
            env.step(np.zeros(1, np.float32))
        for _ in range(250):
            _, _, terminated, _, info = env.step(np.array([action0], np.float32))
            assert not terminated
            x.append(info["distance"])
        return (x[-1] - x[0]) / (249 * 0.02)

    nominal, minimum = speed_over_last_5_s(0.0), speed_over_last_5_s(-1.0)
    assert abs(nominal - minimum) > 0.05, (nominal, minimum)


def test_actions_are_clipped_and_bad_actions_raise():
    env = TagaBipedEnv(action_mode="u0")
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.array([5.0], np.float32))
    assert env.core.u0[0] == pytest.approx(env.core.params.u0 + U0_RANGE)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan], np.float32))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(9, np.float32))
    vec = TagaBipedVectorEnv(2)
    vec.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        vec.step(np.zeros((3, 9)))


def test_rejected_action_changes_no_drive():
    env = TagaBipedEnv(action_mode="u0+gains+hip")
    env.reset(seed=0)
    env.step(np.full(11, 0.5, np.float32))
    before = env.core.batch.params.copy()
    bad = np.full(11, 0.9, np.float32)
    bad[10] = np.nan  # the last entry is bad: nothing before it may be written
    with pytest.raises(ValueError, match="finite"):
        env.step(bad)
    assert np.array_equal(env.core.batch.params, before)


def test_observation_and_reward_follow_the_documented_tables():
    from taga_envs.envs.core import PROFILE_OFFSETS, RewardWeights
    from taga_envs.model.layout import OBS_ANKLE, OBS_CONTACT_L, OBS_CONTACT_R

    weights = RewardWeights(forward=1.3, alive=0.7, energy=0.01, fall=4.0)
    env = TagaBipedEnv(terrain="slope:0.08@1", action_mode="u0+gains+hip", reward_weights=weights)
    env.reset(seed=0)
    rng = np.random.default_rng(5)
    for _ in range(60):
        action = rng.uniform(-0.4, 0.4, 11).astype(np.float32)
        obs, reward, _, _, info = env.step(action)
    batch = env.core.batch
    state, probe = batch.state_matrix()[0], batch.probe()[:, 0]
    points = np.concatenate([[state[0], probe[OBS_ANKLE], probe[OBS_ANKLE + 2]], state[0] + PROFILE_OFFSETS])
    ground = batch.terrain_at(points[None])[0][0]
    a = np.clip(action.astype(np.float64), -1, 1)
    expected = np.concatenate([
        [state[1] - ground[0]], state[6:8], state[2:6] - np.pi / 2, state[8:12],
        [state[2] - state[3], state[4] - state[5], probe[OBS_ANKLE + 1] - ground[1],
         probe[OBS_ANKLE + 3] - ground[2], probe[OBS_CONTACT_R], probe[OBS_CONTACT_L]],
        np.maximum(state[12:24], 0.0), state[24:36],
        [env.core.params.u0 + U0_RANGE * a[0]], 2.0 ** a[1:9], a[9:11], ground[3:] - ground[0]])
    np.testing.assert_allclose(obs, expected.astype(np.float32), rtol=1e-6, atol=1e-6)
    assert obs[15] == 1.0 or obs[16] == 1.0  # walking: at least one foot on the ground
    dt = env.core.control_dt
    assert reward == pytest.approx(1.3 * info["speed"] + 0.7 - 0.01 * info["energy"] / dt)
    assert info["speed"] > 0.5 and info["energy"] > 0.0


@pytest.mark.parametrize("kwargs, match", [
    (dict(action_mode="torques"), "action_mode"),
    (dict(control_dt=0.00015), "control_dt"),
    (dict(dt=1e-3), "dt"),
    (dict(max_episode_steps=0), "max_episode_steps"),
    (dict(terrain="slope:3"), "Slope.grade"),
    (dict(init_noise=-1.0), "init_noise"),
    (dict(target_speed=-1.0), "target_speed"),
    (dict(render_mode="ascii"), "render_mode"),
])
def test_bad_kwargs_raise_naming_the_field(kwargs, match):
    with pytest.raises(ValueError, match=match):
        TagaBipedEnv(**kwargs)


def test_fall_terminates_with_the_penalty():
    env = TagaBipedEnv(terrain=Slope(0.25, 1.0))
    env.reset(seed=0)
    for _ in range(1000):
        _, reward, terminated, truncated, info = env.step(np.zeros(9, np.float32))
        if terminated:
            break
    assert terminated and info["fell"] and not info["diverged"]
    assert reward < -5.0


def test_rgb_array_frames_are_documented_and_not_blank():
    env = gym.make("TagaBiped-v0", render_mode="rgb_array")
    env.reset(seed=0)
    env.step(np.zeros(9, np.float32))
    frame = env.render()
    assert frame.shape == (400, 600, 3) and frame.dtype == np.uint8
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 10
    assert env.metadata["render_fps"] == 50


def test_record_video_writes_a_file(tmp_path):
    from gymnasium.wrappers import RecordVideo

    env = RecordVideo(gym.make("TagaBiped-v0", render_mode="rgb_array", max_episode_steps=30),
                      str(tmp_path), episode_trigger=lambda e: True, disable_logger=True)
    env.reset(seed=0)
    done = False
    while not done:
        _, _, terminated, truncated, _ = env.step(np.zeros(9, np.float32))
        done = terminated or truncated
    env.close()
    videos = list(tmp_path.glob("*.mp4"))
    assert videos and videos[0].stat().st_size > 1000


def _quick_curriculum():
    from taga_envs.envs.curriculum import Curriculum

    return Curriculum.from_dict({
        "window": 1, "advance_threshold": 0.5, "fallback_threshold": 0.2,
        "levels": [{"name": "flat", "terrain": "flat"},
                   {"name": "cliff", "terrain": {"kind": "slope", "grade": 0.6, "start": 0.5}}]})


def test_curriculum_moves_the_env_between_levels():
    env = TagaBipedEnv(curriculum=_quick_curriculum(), max_episode_steps=150)
    _, info = env.reset(seed=0)
    assert info["level"] == 0
    levels = []
    for _ in range(3):
        done = False
        while not done:
            _, _, terminated, truncated, info = env.step(np.zeros(9, np.float32))
            done = terminated or truncated
        levels.append(info["level"])
        env.reset()
    # Flat walked (advance), the 60 % cliff fell (back down), flat walked again.
    assert levels == [1, 0, 1]


def test_vector_env_keeps_one_curriculum_per_env():
    vec = TagaBipedVectorEnv(2, curriculum=_quick_curriculum(), max_episode_steps=150)
    vec.reset(seed=0)
    actions = np.zeros((2, 9))
    for _ in range(151):
        _, _, _, _, info = vec.step(actions)
    assert info["level"].tolist() == [1, 1]
    assert vec.curricula[0] is not vec.curricula[1]


def test_human_mode_opens_a_window_and_closes(monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    env = gym.make("TagaBiped-v0", render_mode="human")
    env.reset(seed=0)
    env.step(np.zeros(9, np.float32))
    viewer = env.unwrapped._viewer
    assert viewer is not None and viewer.is_open
    env.close()
    assert env.unwrapped._viewer is None


def test_vector_env_renders_one_frame_per_env():
    vec = TagaBipedVectorEnv(3, render_mode="rgb_array")
    vec.reset(seed=0)
    vec.step(np.zeros((3, 9)))
    frames = vec.render()
    assert len(frames) == 3 and all(f.shape == (400, 600, 3) for f in frames)


def test_random_actions_never_diverge_at_the_default_step():
    env = TagaBipedEnv()
    env.action_space.seed(1)
    env.reset(seed=1)
    episodes = 0
    for _ in range(5000):
        _, _, terminated, truncated, info = env.step(env.action_space.sample())
        assert not info["diverged"]
        if terminated or truncated:
            episodes += 1
            env.reset()
    assert episodes >= 3


@pytest.mark.parametrize(("norm", "cost"), [("squared", np.square), ("absolute", np.abs)])
def test_action_price_is_paid_per_step_and_zero_by_default(norm, cost):
    """``RewardWeights.action`` subtracts action * mean(cost(clip(a))) from each step's
    reward, cost a**2 or, with ``action_norm`` "absolute", |a| (0.5 x 0.1 = 0.05 for every
    component at 0.1, ten times the squared price there); the default weight 0 leaves the
    rewards bit for bit, and another norm is refused with the field and the allowed values."""
    from taga_envs.envs.core import RewardWeights

    plain = TagaBipedEnv()
    priced = TagaBipedEnv(reward_weights=RewardWeights(action=0.5, action_norm=norm))
    plain.reset(seed=1)
    priced.reset(seed=1)
    spread = np.linspace(-1.5, 1.5, 9).astype(np.float32)  # some beyond the box: clipped
    for step in range(20):
        action = spread if step % 2 else np.full(9, 0.1, dtype=np.float32)
        price = 0.5 * np.mean(cost(np.clip(action.astype(np.float64), -1, 1)))
        _, r_plain, *_ = plain.step(action)
        _, r_priced, *_ = priced.step(action)
        assert np.isclose(r_plain - r_priced, price, rtol=1e-12, atol=1e-12)
    assert RewardWeights().action == 0.0 and RewardWeights().action_norm == "squared"
    with pytest.raises(ValueError, match="action"):
        RewardWeights(action=-1.0)
    with pytest.raises(ValueError, match=r"action_norm must be one of \('squared', 'absolute'\)"):
        RewardWeights(action=0.5, action_norm="l1")


def test_action_deadzone_inside_is_the_fixed_cpg_and_outside_reaches_the_bound():
    """``action_deadzone``: every component within the band acts as 0 (the episode is the
    fixed CPG's bit for bit, and costs no action price); outside it the band is subtracted
    and rescaled (0.65 with a 0.3 band acts as 0.5; 1 as 1); NaN is still refused."""
    weights = RewardWeights(action=0.5)
    kwargs = {"terrain": "sine:8,0.08", "max_episode_steps": 150, "init_noise": 0.01,
              "reward_weights": weights}
    fixed = TagaBipedVectorEnv(3, **kwargs)
    banded = TagaBipedVectorEnv(3, action_deadzone=0.3, **kwargs)
    obs_f, _ = fixed.reset(seed=[1, 2, 3])
    obs_b, _ = banded.reset(seed=[1, 2, 3])
    rng = np.random.default_rng(5)
    for _ in range(150):
        obs_f, rew_f, *_ = fixed.step(np.zeros((3, 9)))
        obs_b, rew_b, *_ = banded.step(rng.uniform(-0.3, 0.3, (3, 9)))
        assert np.array_equal(obs_f, obs_b) and np.array_equal(rew_f, rew_b)
    plain = TagaBipedVectorEnv(2, **kwargs)
    banded.close()
    banded = TagaBipedVectorEnv(2, action_deadzone=0.3, **kwargs)
    plain.reset(seed=[4, 5])
    banded.reset(seed=[4, 5])
    pattern = np.array([[0.5, -0.5, 1.0, -1.0, 0.0, 0.5, 0.25, -0.25, 0.0]] * 2)
    shifted = np.sign(pattern) * (np.abs(pattern) * 0.7 + 0.3) * (pattern != 0)
    for _ in range(50):
        obs_p, rew_p, *_ = plain.step(pattern)
        obs_b, rew_b, *_ = banded.step(shifted)
    assert np.allclose(obs_p, obs_b, rtol=1e-6, atol=1e-6) and np.allclose(rew_p, rew_b, rtol=1e-6)
    assert np.allclose(banded.core.u0, NOMINAL.u0 + 1.5 * 0.5)
    with pytest.raises(ValueError, match="finite"):
        banded.step(np.full((2, 9), np.nan))
    with pytest.raises(ValueError, match="action_deadzone"):
        TagaBipedVectorEnv(1, action_deadzone=0.5)


def test_vector_env_refused_step_resets_no_env():
    """A NaN action is refused before the pending autoresets draw from their generators:
    the refused step changes nothing, and the next step equals an env never given it."""
    pair = [TagaBipedVectorEnv(2, init_noise=0.05, max_episode_steps=2) for _ in range(2)]
    zero = np.zeros((2, 9))
    for vec in pair:
        vec.reset(seed=0)
        vec.step(zero)
        vec.step(zero)  # both envs truncated: autoreset pending
        vec.reset_env(1)
    bad = zero.copy()
    bad[1, 0] = np.nan  # env 1 acts; env 0's row would be ignored
    with pytest.raises(ValueError, match="finite"):
        pair[0].step(bad)
    first, second = (vec.step(zero)[0] for vec in pair)
    np.testing.assert_array_equal(first, second)


def test_vector_env_refuses_a_negative_seed_before_recording_the_curriculum():
    vec = TagaBipedVectorEnv(2, curriculum=_quick_curriculum(), max_episode_steps=150)
    vec.reset(seed=0)
    for _ in range(5):
        vec.step(np.zeros((2, 9)))
    before = [c.state_dict() for c in vec.curricula]
    with pytest.raises(ValueError, match="seed"):
        vec.reset(seed=-1)
    assert [c.state_dict() for c in vec.curricula] == before


@pytest.mark.parametrize("options", ["garbage", 5, [1], {"terrain": "flat"}])
def test_reset_refuses_options_it_would_ignore(options):
    for env in (TagaBipedEnv(), TagaBipedVectorEnv(2)):
        with pytest.raises(ValueError, match="options must be None or an empty dict"):
            env.reset(seed=0, options=options)
        env.reset(seed=0, options={})
        env.reset(seed=0, options=None)
