"""Observation normalization (VecNormalize) saved and loaded with a model; learning curves."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from stable_baselines3.common.vec_env import VecNormalize

from agents import ppo
from agents.config import NORMALIZE_DEFAULTS
from agents.curves import CURVE_TAGS, learning_curves
from agents.curves import main as curves_main

ROOT = Path(__file__).resolve().parents[2]
TRAIN = ROOT / "configs" / "train"


@pytest.fixture(scope="module")
def normalized_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("norm")
    # No action dead band here: a policy trained for 2048 steps acts within biped_terrain's
    # 0.1 band, where it is the fixed CPG with or without normalization, and this module
    # checks that normalization changes what the policy does.
    return ppo.train_run(TRAIN / "tiny_biped.yaml", overrides={"out_dir": str(out), "normalize": True,
                                                                "env": {"action_deadzone": 0.0}})


def test_vecnormalize_statistics_round_trip_with_the_model(normalized_run):
    run_dir, model, env = normalized_run
    assert isinstance(env, VecNormalize) and env.obs_rms.count > 2048
    assert (run_dir / "model.vecnormalize.pkl").is_file()
    assert list((run_dir / "checkpoints").glob("ppo_vecnormalize_*_steps.pkl"))
    policy = ppo.load_policy(run_dir / "model.zip")
    assert isinstance(policy, ppo.NormalizedPolicy)
    np.testing.assert_array_equal(policy.normalizer.obs_rms.mean, env.obs_rms.mean)
    # Raw observations of the eval envs: the loaded policy acts as the in-memory model on the
    # in-memory normalization, and not as the model on raw observations.
    cfg = ppo.resolved_config(run_dir / "config.yaml")
    venv = ppo.make_eval_env(cfg, n=4)
    raw = venv.reset()
    for _ in range(20):
        raw, _, _, _ = venv.step(np.random.default_rng(0).uniform(-1, 1, (4, 9)).astype(np.float32))
    env.training = False
    expected, _ = model.predict(env.normalize_obs(raw), deterministic=True)
    got, _ = policy.predict(raw, deterministic=True)
    np.testing.assert_array_equal(got, expected)
    unnormalized, _ = model.predict(raw, deterministic=True)
    assert not np.array_equal(got, unnormalized)
    ckpt = sorted((run_dir / "checkpoints").glob("ppo_*_steps.zip"))[0]
    assert isinstance(ppo.load_policy(ckpt), ppo.NormalizedPolicy)


def test_training_goes_on_from_a_model_and_its_statistics(normalized_run, tmp_path):
    """``init_from``: the network and the VecNormalize statistics of a saved model are where
    training starts; the config's PPO settings apply (a learning rate of 1e-8 leaves the
    weights where they were), and the statistics go on counting from the saved ones."""
    import torch

    run_dir, model, env = normalized_run
    before = {k: v.clone() for k, v in model.policy.state_dict().items()}
    again, continued, env2 = ppo.train_run(
        TRAIN / "tiny_biped.yaml", init_from=run_dir / "model.zip",
        overrides={"out_dir": str(tmp_path), "normalize": True, "total_timesteps": 1024,
                   "env": {"action_deadzone": 0.0}, "ppo": {"learning_rate": 1e-8}})
    assert continued.num_timesteps == 1024
    assert continued.policy.optimizer.param_groups[0]["lr"] == pytest.approx(1e-8)
    after = continued.policy.state_dict()
    assert before.keys() == after.keys()
    for key in before:
        torch.testing.assert_close(after[key], before[key], rtol=0, atol=1e-6)
    assert env2.obs_rms.count == pytest.approx(env.obs_rms.count + 1024, abs=8)
    assert (again / "model.vecnormalize.pkl").is_file()
    with pytest.raises(ValueError, match="init_from"):
        ppo.train_run(TRAIN / "tiny_biped.yaml", init_from=tmp_path / "none.zip",
                      overrides={"out_dir": str(tmp_path / "x")})
    assert not (tmp_path / "x").exists(), "refused before the run folder is made"


def test_evaluate_uses_the_saved_normalization(normalized_run, tmp_path):
    run_dir = normalized_run[0]
    with_stats = ppo.evaluate(run_dir, episodes=2, max_steps=40, verbose=False)
    assert with_stats == ppo.evaluate(run_dir, episodes=2, max_steps=40, verbose=False)
    stats = run_dir / "model.vecnormalize.pkl"
    moved = tmp_path / "stats.pkl"
    stats.rename(moved)
    try:
        without = ppo.evaluate(run_dir, episodes=2, max_steps=40, verbose=False)
    finally:
        moved.rename(stats)
    assert without["mean_return"] != with_stats["mean_return"]


def test_normalize_config_is_validated(tmp_path):
    base = ppo.resolved_config(TRAIN / "tiny_biped.yaml")
    assert base["normalize"] == NORMALIZE_DEFAULTS  # biped_terrain.yaml (its base) says true
    cfg = ppo.resolved_config(TRAIN / "tiny_biped.yaml", {"normalize": {"norm_reward": False}})
    assert cfg["normalize"] == {**NORMALIZE_DEFAULTS, "norm_reward": False}
    with pytest.raises(ValueError, match="normalize.clip_ob"):
        ppo.resolved_config(TRAIN / "tiny_biped.yaml", {"normalize": {"clip_obs": -1}})
    with pytest.raises(ValueError, match="normalize.norm_ob"):
        ppo.resolved_config(TRAIN / "tiny_biped.yaml", {"normalize": {"norm_obs": "yes"}})


def test_learning_curves_from_a_tiny_run(normalized_run, tmp_path):
    run_dir = normalized_run[0]
    curves = learning_curves(run_dir)
    assert {"train_reward", "eval_reward", "eval_success"} <= set(curves) <= set(CURVE_TAGS)
    steps, values = curves["eval_reward"]
    assert len(steps) >= 1 and np.all(np.diff(steps) > 0) and np.isfinite(values).all()
    assert np.all((curves["eval_success"][1] >= 0) & (curves["eval_success"][1] <= 1))
    assert curves["train_reward"][0][-1] <= 2048 + 1024
    png, js = tmp_path / "curves.png", tmp_path / "curves.json"
    assert curves_main([str(run_dir), "--out", str(png), "--json", str(js)]) == 0
    assert png.stat().st_size > 5_000 and js.stat().st_size > 50
    with pytest.raises(SystemExit):
        curves_main([str(tmp_path / "missing")])


def test_seed_band_is_the_mean_and_range_of_the_runs_within_the_steps_all_reached():
    from agents.curves import seed_band

    a = (np.array([0, 10, 20]), np.array([0.0, 1.0, 2.0]))
    b = (np.array([0, 5, 15]), np.array([2.0, 2.0, 4.0]))
    grid, mean, low, high = seed_band([a, b])
    assert grid.tolist() == [0, 5, 10, 15]  # b stops at 15: nothing past the shortest run
    assert np.allclose(mean, [1.0, 1.25, 2.0, 2.75])  # a at 5 is 0.5, b at 10 is 3.0
    assert np.allclose(low, [0.0, 0.5, 1.0, 1.5]) and np.allclose(high, [2.0, 2.0, 3.0, 4.0])


def test_curves_of_several_runs_draw_one_figure_and_keep_each_run_in_the_json(normalized_run, tmp_path):
    import json

    run_dir = normalized_run[0]
    png, js = tmp_path / "seeds.png", tmp_path / "seeds.json"
    assert curves_main([str(run_dir), str(run_dir), "--out", str(png), "--json", str(js)]) == 0
    assert png.stat().st_size > 5_000
    assert list(json.loads(js.read_text())) == [run_dir.name]  # the same folder twice: one key


def test_bench_runs_a_normalized_model_as_a_contender(normalized_run):
    """The benchmark takes a model with saved statistics (the NormalizedPolicy carries the
    model's spaces, from which the benchmark picks the action mode)."""
    from agents import benchmark

    cfg = benchmark.load_bench_config(ROOT / "configs" / "bench" / "tiny.yaml")
    cfg["biped"]["model"] = str(normalized_run[0] / "model.zip")
    rows = benchmark.bench({**cfg, "pair": None, "out_dir": ""})
    contenders = {r["contender"] for r in rows if r["suite"] == "biped"}
    assert len(contenders) == 2 and "fixed_cpg" in contenders
