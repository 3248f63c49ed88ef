"""A train config's ``stages``: follow-on trainings in one run, each from the previous model."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch

from agents import ppo
from agents.config import ConfigError, TrainConfig
from agents.curves import learning_curves

ROOT = Path(__file__).resolve().parents[2]
TINY = ROOT / "configs" / "train" / "tiny_biped.yaml"
SECOND = {"total_timesteps": 1024, "shadow_fall": 50.0, "shadow_replay": 0.5,
          "ppo": {"learning_rate": 1.0e-5}}
"""The second stage: the headline's kind of change (shadow, replay, a lower learning rate)."""


def _weights(model) -> dict[str, torch.Tensor]:
    return {k: v.detach().clone() for k, v in model.policy.state_dict().items()}


def test_stages_equal_the_trainings_run_one_after_another(tmp_path):
    """Stage 2 of a staged run is ``init_from`` stage 1's model, bit for bit: the same
    policy weights and VecNormalize statistics as two separate trainings."""
    first_dir, _, _ = ppo.train_run(TINY, overrides={"out_dir": str(tmp_path / "a")})
    _, alone, alone_env = ppo.train_run(TINY, overrides={"out_dir": str(tmp_path / "b"), **SECOND},
                                        init_from=first_dir / "model.zip")
    run_dir, staged, staged_env = ppo.train_run(TINY, overrides={"out_dir": str(tmp_path / "c"),
                                                                 "stages": [SECOND]})
    expected, got = _weights(alone), _weights(staged)
    assert expected.keys() == got.keys()
    for key in expected:
        torch.testing.assert_close(got[key], expected[key], rtol=0, atol=0)
    np.testing.assert_array_equal(staged_env.obs_rms.mean, alone_env.obs_rms.mean)
    np.testing.assert_array_equal(staged_env.ret_rms.var, alone_env.ret_rms.var)

    stage_dirs = sorted(p.name for p in run_dir.iterdir() if p.is_dir())
    assert stage_dirs == ["stage1-tiny_biped", "stage2-tiny_biped_stage2"]
    report = json.loads((run_dir / "training.json").read_text())
    assert [s["steps"] for s in report["stages"]] == [2048, 1024]
    assert report["steps"] == 3072
    # The run folder's model is the last stage's, with its statistics: evaluate reads it.
    assert (run_dir / "model.zip").read_bytes() == (run_dir / stage_dirs[1] / "model.zip").read_bytes()
    policy = ppo.load_policy(run_dir / "model.zip")
    np.testing.assert_array_equal(policy.normalizer.obs_rms.mean, staged_env.obs_rms.mean)
    stage2 = ppo.resolved_config(run_dir / stage_dirs[1] / "config.yaml")
    assert stage2["shadow_replay"] == 0.5 and stage2["ppo"]["learning_rate"] == 1.0e-5
    assert stage2["n_envs"] == 4 and stage2["stages"] == []
    assert ppo.evaluate(run_dir, episodes=1, max_steps=20, verbose=False)["episodes"] == 1
    # Learning curves of the whole run: stage 2's points follow stage 1's, 2048 steps on.
    whole = learning_curves(run_dir)["eval_reward"]
    parts = [learning_curves(run_dir / name)["eval_reward"] for name in stage_dirs]
    np.testing.assert_array_equal(whole[0], np.concatenate([parts[0][0], parts[1][0] + 2048]))
    np.testing.assert_array_equal(whole[1], np.concatenate([parts[0][1], parts[1][1]]))


def test_a_spent_budget_skips_the_later_stages(tmp_path):
    run_dir = ppo.train(TINY, overrides={"out_dir": str(tmp_path), "total_timesteps": 10**7,
                                         "time_limit_minutes": 0.05, "stages": [SECOND]})
    report = json.loads((run_dir / "training.json").read_text())
    first, second = report["stages"]
    assert 0 < first["steps"] < 10**7
    assert second["steps"] == 0 and "budget" in second["skipped"]
    assert (run_dir / "model.zip").read_bytes() == next(run_dir.glob("stage1-*/model.zip")).read_bytes()


def test_an_interrupted_stage_ends_the_run(tmp_path):
    """Ctrl-C in stage 1 keeps its model (as in a one-stage run) and runs no later stage."""

    def interrupt(_figures):
        raise KeyboardInterrupt

    run_dir = ppo.train(TINY, overrides={"out_dir": str(tmp_path), "stages": [SECOND]}, report=interrupt)
    first, second = json.loads((run_dir / "training.json").read_text())["stages"]
    assert first["interrupted"] and 0 < first["steps"] < 2048
    assert second == {"name": "tiny_biped_stage2", "steps": 0, "skipped": "stage 1 was interrupted"}
    assert (run_dir / "model.zip").read_bytes() == next(run_dir.glob("stage1-*/model.zip")).read_bytes()


@pytest.mark.parametrize(
    ("stages", "key"),
    [
        ({"total_timesteps": 5}, "stages"),
        ([{"kind": "pair"}], "stages[0].kind"),
        ([{"normalize": False}], "stages[0].normalize"),
        ([{"stages": [{}]}], "stages[0].stages"),
        ([3], "stages[0]"),
        ([{}, {"ppo": {"learning_rate": -1.0}}], "stages[1].ppo.learning_rate"),
        ([{"shadow_replay": 2.0}], "stages[0].shadow_replay"),
        ([{"env": {"action_deadzone": -0.5}}], "stages[0].env"),
        ([{"no_such_key": 1}], "stages[0].no_such_key"),
    ],
)
def test_bad_stages_name_the_stage_and_key(stages, key):
    with pytest.raises(ConfigError) as err:
        TrainConfig.load(TINY, {"stages": stages})
    assert err.value.path == key
    assert str(TINY) in str(err.value)
    if key == "stages[0].env":
        assert "action_deadzone = -0.5 is outside" in str(err.value)


def test_rllib_runs_take_no_stages():
    with pytest.raises(ConfigError, match="stages"):
        TrainConfig.load(ROOT / "tests" / "data" / "rllib_tiny_biped.yaml", {"stages": [{}]},
                         check_envs=False)
