"""The [ray] extra: RLlib trains the biped through the native vector env (its checkpoint
reloads, ``evaluate`` and the benchmark run it), Tune sweeps, analyses as Ray tasks.
Runs in the Ray virtualenv only (``python -m pytest -q -m ray``); nothing here imports
ray at collection."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.ray

REPO = Path(__file__).resolve().parents[2]
TINY = REPO / "tests" / "data" / "rllib_tiny_biped.yaml"


@pytest.fixture(scope="module")
def local_ray():
    import ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def test_env_runners_step_the_native_vector_env(local_ray):
    from agents import ppo, rllib_backend
    from taga_envs.envs.vector import TagaBipedVectorEnv

    cfg = ppo.resolved_config(TINY)
    algo = rllib_backend.ppo_config(cfg, {"max_episode_steps": 50}).build_algo()
    try:
        env = algo.env_runner.env.unwrapped
        assert isinstance(env, TagaBipedVectorEnv) and env.num_envs == cfg["n_envs"]
    finally:
        algo.stop()


@pytest.mark.parametrize("runners", [0, 1])
def test_one_iteration_trains_saves_and_evaluates(local_ray, tmp_path, runners):
    from agents import ppo, rllib_backend

    run_dir = ppo.train(TINY, {"out_dir": str(tmp_path), "total_timesteps": 1024,
                               "rllib": {"num_env_runners": runners, "num_cpus": 2}})
    lines = [json.loads(line) for line in (run_dir / "metrics.jsonl").read_text().splitlines()]
    assert len(lines) == 1 and lines[0]["env_steps"] >= 1024
    assert json.loads((run_dir / "training.json").read_text())["backend"] == "rllib"

    policy = rllib_backend.RLlibPolicy(run_dir / rllib_backend.CHECKPOINT_DIR)
    obs = np.zeros((3, 62), np.float32)
    action, _ = policy.predict(obs)
    again, _ = rllib_backend.RLlibPolicy(run_dir / rllib_backend.CHECKPOINT_DIR).predict(obs)
    assert action.shape == (3, 9) and np.array_equal(action, again), "a reload acts the same"
    metrics = ppo.evaluate(run_dir, episodes=2, max_steps=20, verbose=False)
    assert metrics["episodes"] == 2 and 0.0 <= metrics["success_rate"] <= 1.0
    if runners == 0:  # the checkpoint is a benchmark contender, in the same table as SB3's
        from agents import benchmark

        rows = benchmark.bench({"name": "t", "pair": None, "out_dir": "",
                                "biped": {"duration": 1.0, "seeds": [0], "slopes": [0.0], "terrains": [],
                                          "irregular_seeds": [], "pushes": {"forces": [], "phases": []},
                                          "model": str(run_dir)}})
        assert {r["contender"] for r in rows} == {"fixed_cpg", "learned"}


def test_a_non_checkpoint_is_refused(tmp_path):
    from agents import rllib_backend

    with pytest.raises(ValueError, match="not an RLlib checkpoint"):
        rllib_backend.RLlibPolicy(tmp_path)


def test_tiny_sweep_writes_its_table_and_best_config_and_resumes(local_ray, tmp_path):
    from agents import ppo, sweep

    out = sweep.run_sweep(REPO / "configs" / "sweep" / "tiny.yaml", tmp_path / "sweep")
    rows = (out / "results.csv").read_text().strip().splitlines()
    assert len(rows) == 1 + 2, "a header and one row per trial"
    assert "episode_return_mean" in rows[0] and "ppo.learning_rate" in rows[0]
    table = (out / "results.md").read_text()
    assert table.count("| done |") == 2
    best = ppo.resolved_config(out / "best.yaml")
    assert best["name"] == "tiny_best"
    runs = sorted(p.name for p in (out / "runs").iterdir())
    sweep.run_sweep(REPO / "configs" / "sweep" / "tiny.yaml", tmp_path / "sweep")  # resumes
    assert sorted(p.name for p in (out / "runs").iterdir()) == runs, "finished trials do not rerun"


def test_sweep_config_errors_name_the_file_and_key(tmp_path):
    from agents import sweep

    bad = tmp_path / "bad.yaml"
    bad.write_text("train: ../nowhere.yaml\n")
    with pytest.raises(ValueError, match=r"bad\.yaml: train: file"):
        sweep.load_sweep(bad)
    bad.write_text(f"train: {TINY}\nsearch_space: {{ppo.learning_rate: {{loguniform: [0, 1]}}}}\n")
    with pytest.raises(ValueError, match=r"search_space\.ppo\.learning_rate\.loguniform"):
        sweep.load_sweep(bad)
    bad.write_text(f"train: {TINY}\nnum_trials: 3\n")
    with pytest.raises(ValueError, match="num_trials: unknown key"):
        sweep.load_sweep(bad)


def test_fig4_on_ray_tasks_writes_the_same_numbers_as_the_local_run(local_ray, tmp_path):
    from taga_envs.analysis.tasks import TaskRunner
    from taga_envs.experiments.reproduce import reproduce

    reproduce("fig4", tmp_path / "local", quick=True)
    reproduce("fig4", tmp_path / "ray", quick=True, tasks=TaskRunner("local", chunks=3))
    local = (tmp_path / "local" / "fig4.json").read_bytes()
    assert local == (tmp_path / "ray" / "fig4.json").read_bytes()
    assert b'"shift"' in local and b"nan" not in local.lower()


def test_prc_and_slope_limits_on_ray_tasks_equal_the_local_run(local_ray):
    from taga_envs.analysis.limits import slope_limits
    from taga_envs.analysis.prc import pulse_phase_response
    from taga_envs.analysis.tasks import TaskRunner

    ray_tasks = TaskRunner("local", chunks=2)
    kw = dict(amplitude=-1.5, duration=0.1, phases=[0.0, 0.25, 0.5, 0.75], settle=5.0, after=4.0)
    here, there = pulse_phase_response(**kw), pulse_phase_response(tasks=ray_tasks, **kw)
    assert np.array_equal(here.shift, there.shift, equal_nan=True)
    assert all(np.array_equal(a, b) for a, b in zip(here.advances, there.advances, strict=True))
    limits = dict(iterations=1, duration=6.0)
    assert slope_limits(**limits) == slope_limits(tasks=ray_tasks, **limits)
