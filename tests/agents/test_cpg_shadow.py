"""The fixed-CPG shadow: the same episodes as the plain adapter, a penalty only on avoidable falls."""

from __future__ import annotations

import logging
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from agents import cpg_shadow, ppo
from agents.config import TrainConfig
from agents.cpg_shadow import REPLAY_BUFFER, CPGShadowVecEnv
from agents.sb3_vec import TagaSB3VecEnv
from taga_envs.envs.core import RewardWeights

ROOT = Path(__file__).resolve().parents[2]
TINY = ROOT / "configs" / "train" / "tiny_biped.yaml"
PENALTY = 100.0
KWARGS = dict(action_mode="u0+gains", action_deadzone=0.1, max_episode_steps=150, init_noise=0.01,
              curriculum="randomized")


def test_shadow_changes_only_the_reward_of_falls_the_cpg_does_not_take() -> None:
    """Envs 0-1 halve every sensory gain (they fall where the CPG walks), envs 2-3 send
    action 0 (they are the CPG, so their falls are never avoidable; env 3's shadow is made
    to fall, so that its learner walks on with the shadow down); the plain adapter on
    the same seeds gives the same observations and ends, and the same rewards except
    -PENALTY on each avoidable fall."""
    kwargs = dict(KWARGS, reward_weights=RewardWeights(target_speed=1.3))
    shadowed = CPGShadowVecEnv(4, penalty=PENALTY, **kwargs)
    plain = TagaSB3VecEnv(4, **kwargs)
    shadowed.seed(3)
    plain.seed(3)
    np.testing.assert_array_equal(shadowed.reset(), plain.reset())
    shadowed._shadow_actions[3, 1:] = -1.0  # env 3's shadow falls first: its learner outlives it
    avoidable = {0: 0, 1: 0, 2: 0, 3: 0}
    down_steps = 0
    for _ in range(300):
        actions = np.zeros((4, 9), np.float32)
        actions[:2, 1:] = -1.0
        actions[1, 0] = 1.0
        obs, reward, dones, infos = shadowed.step(actions)
        obs_p, reward_p, dones_p, infos_p = plain.step(actions)
        np.testing.assert_array_equal(obs, obs_p)
        np.testing.assert_array_equal(dones, dones_p)
        for i in range(4):
            up = infos[i]["shadow_up"]
            down_steps += not up
            fell = bool(dones[i]) and not infos[i]["TimeLimit.truncated"]
            if dones[i]:
                assert infos[i]["avoidable_fall"] == (fell and up)
                avoidable[i] += infos[i]["avoidable_fall"]
            expected = np.float32(reward_p[i])
            if fell and up:
                expected = expected - np.float32(PENALTY)
            assert reward[i] == expected
    assert avoidable[2] == avoidable[3] == 0
    assert avoidable[0] + avoidable[1] > 0  # halved gains fall where the CPG walks
    assert down_steps > 0


def test_shadow_is_the_fixed_cpg_of_the_same_episode() -> None:
    """After a reset the shadow holds the learner's state; stepped with action 0 it is
    the fixed CPG bit for bit (a learner also sending 0 stays equal to it)."""
    env = CPGShadowVecEnv(2, penalty=PENALTY, **KWARGS)
    env.seed(5)
    env.reset()
    np.testing.assert_array_equal(env.shadow.core.observe()["obs"], env.venv.core.observe()["obs"])
    for _ in range(40):
        env.step(np.zeros((2, 9), np.float32))
    np.testing.assert_array_equal(env.shadow.core.observe()["obs"], env.venv.core.observe()["obs"])


def test_shadow_fall_config_makes_the_shadow_env_and_is_checked(tmp_path: Path) -> None:
    cfg = ppo.resolved_config(TINY, {"shadow_fall": 50.0})
    env = ppo.make_vec_env(cfg)
    assert isinstance(env, CPGShadowVecEnv) and env.penalty == 50.0
    assert not isinstance(ppo.make_eval_env(cfg), CPGShadowVecEnv)  # evaluation sees the plain env
    assert not isinstance(ppo.make_vec_env(ppo.resolved_config(TINY)), CPGShadowVecEnv)
    replaying = ppo.make_vec_env(ppo.resolved_config(TINY, {"shadow_replay": 0.25}))
    assert isinstance(replaying, CPGShadowVecEnv) and replaying.replay == 0.25 and replaying.penalty == 0.0
    for override, message in (({"shadow_fall": -1.0}, r"shadow_fall: -1\.0 is outside"),
                              ({"shadow_fall": 5.0, "backend": "rllib"},
                               "shadow_fall: the fixed-CPG shadow is for kind: biped"),
                              ({"shadow_replay": 1.5}, r"shadow_replay: 1\.5 is outside"),
                              ({"shadow_replay": 0.5, "backend": "rllib"},
                               "shadow_replay: the fixed-CPG shadow is for kind: biped")):
        path = tmp_path / "bad.yaml"
        path.write_text(yaml.safe_dump({"base": str(TINY), **override}))
        with pytest.raises(ValueError, match=message):
            TrainConfig.from_yaml(path)
    with pytest.raises(ValueError, match="shadow_fall"):
        CPGShadowVecEnv(1, penalty=float("nan"))


def _episode_starts(env: CPGShadowVecEnv, steps: int) -> tuple[list[list[np.ndarray]], int]:
    """The first observation of every episode of each of ``env``'s rows over ``steps``
    steps (rows 0-1 halve every sensory gain: they fall where the CPG walks), and the
    number of avoidable falls."""
    starts = [[row.copy()] for row in env.reset()]
    avoidable = 0
    actions = np.zeros((env.num_envs, 9), np.float32)
    actions[:2, 1:] = -1.0
    for _ in range(steps):
        obs, _, dones, infos = env.step(actions)
        for i in np.nonzero(dones)[0]:
            starts[i].append(obs[i].copy())
            avoidable += infos[i]["avoidable_fall"]
    return starts, avoidable


def test_replay_restarts_avoidable_falls_and_leaves_the_fresh_episodes_as_they_were() -> None:
    """With ``replay`` 0.5 every avoidable fall's episode start joins the buffer and some
    episodes restart one of them (the first observation of that episode); every other
    episode of a row is the one the same row has at that place without replay (a replay
    takes the place of one fresh draw and does not move the row's later draws)."""
    replayed = CPGShadowVecEnv(3, penalty=PENALTY, replay=0.5, **KWARGS)
    plain = CPGShadowVecEnv(3, penalty=PENALTY, **KWARGS)
    replayed.seed(4)
    plain.seed(4)
    starts, avoidable = _episode_starts(replayed, 1200)
    fresh, _ = _episode_starts(plain, 2400)
    figures = replayed.replay_figures
    assert figures["added"] == avoidable > 0 and figures["buffer"] == min(avoidable, REPLAY_BUFFER)
    assert plain.replay_figures == {"buffer": 0, "added": 0, "replayed": 0}
    falls = [s for row in range(2) for s in starts[row]]
    again = 0
    for row in range(3):
        assert len(fresh[row]) >= len(starts[row])
        for start, own in zip(starts[row], fresh[row], strict=False):
            if not np.array_equal(start, own):
                assert any(np.array_equal(start, s) for s in falls)  # a replayed start
                again += 1
    assert again == figures["replayed"] > 0


def test_removed_shadow_options_are_refused_naming_them(tmp_path: Path) -> None:
    """``shadow_speed_term`` and ``shadow_action_price``, at the top or in a stage, are
    refused with one line that names the key and says it was removed."""
    for override, key in (({"shadow_speed_term": "always"}, "shadow_speed_term"),
                          ({"shadow_action_price": 0.0}, "shadow_action_price"),
                          ({"stages": [{"shadow_action_price": 1.0}]}, r"stages\[0\]\.shadow_action_price")):
        path = tmp_path / "removed.yaml"
        path.write_text(yaml.safe_dump({"base": str(TINY), **override}))
        message = rf"^{re.escape(str(path))}: {key}: this option was removed; "
        with pytest.raises(ValueError, match=message) as err:
            TrainConfig.from_yaml(path)
        assert "\n" not in str(err.value)
    with pytest.raises(TypeError, match="action_price"):
        CPGShadowVecEnv(1, penalty=1.0, action_price=1.0, **KWARGS)


def test_logging_the_replay_never_draws_from_its_generator(caplog: pytest.LogCaptureFixture,
                                                           monkeypatch: pytest.MonkeyPatch) -> None:
    """The replay's figures logged on every step with an episode end (``REPLAY_LOG_EVERY``
    1, INFO) or not at all (the default rate, the logger above INFO): the same episode
    starts, avoidable falls and replay figures, and the replay's generator in the same state."""
    runs = {}
    for level, every in ((logging.INFO, 1), (logging.WARNING, cpg_shadow.REPLAY_LOG_EVERY)):
        monkeypatch.setattr(cpg_shadow, "REPLAY_LOG_EVERY", every)
        caplog.clear()
        with caplog.at_level(level, logger=cpg_shadow.__name__):
            env = CPGShadowVecEnv(3, penalty=PENALTY, replay=0.5, **KWARGS)
            env.seed(4)
            starts, avoidable = _episode_starts(env, 800)
        logged = [r for r in caplog.records if r.getMessage().startswith("shadow replay:")]
        runs[level] = {"starts": starts, "avoidable": avoidable, "figures": env.replay_figures,
                       "rng": env._replay_rng.bit_generator.state, "logged": len(logged)}
    on, off = runs[logging.INFO], runs[logging.WARNING]
    assert on["logged"] > 0 and off["logged"] == 0
    assert on["figures"] == off["figures"] and on["figures"]["replayed"] > 0
    assert on["avoidable"] == off["avoidable"] and on["rng"] == off["rng"]
    for row_on, row_off in zip(on["starts"], off["starts"], strict=True):
        assert len(row_on) == len(row_off)
        for a, b in zip(row_on, row_off, strict=True):
            np.testing.assert_array_equal(a, b)


def test_concurrent_shadow_step_gives_the_sequential_numbers() -> None:
    """The shadows stepped on a second thread while the learners step (the default) give
    the observations, rewards, ends and infos of the shadows stepped first, bit for bit,
    over episode ends, avoidable falls and replayed starts; 16 rows (two kernel blocks per
    batch), random actions, rows 0-3 with every sensory gain halved (they fall where the
    CPG walks)."""
    envs = [CPGShadowVecEnv(16, penalty=PENALTY, replay=0.5, **KWARGS) for _ in range(2)]
    envs[1].concurrent = False
    rng = np.random.default_rng(7)
    for env in envs:
        env.seed(5)
    np.testing.assert_array_equal(envs[0].reset(), envs[1].reset())
    ends = 0
    for _ in range(400):
        actions = rng.uniform(-1.0, 1.0, (16, 9)).astype(np.float32)
        actions[:4, 1:] = -1.0
        (obs, reward, dones, infos), (obs_s, reward_s, dones_s, infos_s) = (env.step(actions) for env in envs)
        np.testing.assert_array_equal(obs, obs_s)
        np.testing.assert_array_equal(reward, reward_s)
        np.testing.assert_array_equal(dones, dones_s)
        np.testing.assert_array_equal(envs[0].shadow_up, envs[1].shadow_up)
        for item, item_s in zip(infos, infos_s, strict=True):
            np.testing.assert_equal(item, item_s)
        ends += int(dones.sum())
    assert ends > 16 and envs[0].replay_figures == envs[1].replay_figures
    assert envs[0].replay_figures["replayed"] > 0


def test_a_failed_learner_step_waits_for_its_shadow_step() -> None:
    """A learner step that raises (a NaN action) leaves no shadow step running behind it:
    the shadows end the call where the sequential order leaves them (stepped once)."""
    envs = [CPGShadowVecEnv(2, penalty=PENALTY, **KWARGS) for _ in range(2)]
    envs[1].concurrent = False
    for env in envs:
        env.seed(1)
        env.reset()
        with pytest.raises(ValueError, match="action"):
            env.step(np.full((2, 9), np.nan, np.float32))
    states = [env.shadow.get_state(index=0)["core"] for env in envs]
    np.testing.assert_equal(states[0], states[1])
    assert int(np.max(states[0]["steps"])) == 1
