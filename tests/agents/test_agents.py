"""SB3 PPO agents, the SB3 VecEnv adapters and the learned-vs-analytic benchmark (tiny sizes)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from stable_baselines3.common.vec_env import VecCheckNan, VecMonitor

from agents import benchmark, ppo
from agents.config import BenchConfig, TrainConfig
from agents.sb3_vec import PairSB3VecEnv, TagaSB3VecEnv

ROOT = Path(__file__).resolve().parents[2]
TRAIN = ROOT / "configs" / "train"
TINY_CONFIGS = {"tiny_biped": TRAIN / "tiny_biped.yaml",
                "tiny_pair": ROOT / "tests" / "data" / "tiny_pair.yaml"}


@pytest.mark.slow
@pytest.mark.parametrize("name", ["tiny_biped", "tiny_pair"])
def test_tiny_ppo_run_writes_everything_and_reloads(name: str, tmp_path: Path) -> None:
    run_dir = ppo.train(TINY_CONFIGS[name], overrides={"out_dir": str(tmp_path)})
    assert run_dir.parent == tmp_path and run_dir.name.startswith(f"{name}-")
    assert (run_dir / "model.zip").is_file()
    assert list((run_dir / "checkpoints").glob("ppo_*_steps.zip"))
    assert list((run_dir / "tb").rglob("events.out.tfevents.*"))
    assert (run_dir / "eval" / "evaluations.npz").is_file()
    resolved = yaml.safe_load((run_dir / "config.yaml").read_text())
    assert resolved["total_timesteps"] == 2048 and resolved["name"] == name and "base" not in resolved
    gif = tmp_path / "eval.gif"
    metrics = ppo.evaluate(run_dir, episodes=1, gif=gif, max_steps=30, verbose=False)
    assert metrics["episodes"] == 1 and np.isfinite(metrics["mean_return"])
    assert gif.is_file() and gif.stat().st_size > 0
    ckpt = sorted((run_dir / "checkpoints").glob("*.zip"))[0]
    assert np.isfinite(
        ppo.evaluate(run_dir, episodes=1, checkpoint=str(ckpt), max_steps=10, verbose=False)["mean_return"]
    )


def _contract(env: object, n: int, obs_dim: int, act_dim: int, steps: int) -> None:
    venv = VecMonitor(VecCheckNan(env, raise_exception=True))
    venv.seed(3)
    obs = venv.reset()
    assert obs.shape == (n, obs_dim) and obs.dtype == np.float32
    ended = 0
    for _ in range(steps):
        obs, rew, dones, infos = venv.step(np.zeros((n, act_dim), np.float32))
        assert obs.shape == (n, obs_dim) and rew.shape == (n,) and dones.shape == (n,) and len(infos) == n
        for i in np.nonzero(dones)[0]:
            ended += 1
            assert infos[i]["terminal_observation"].shape == (obs_dim,)
            assert "TimeLimit.truncated" in infos[i] and "episode" in infos[i] and "is_success" in infos[i]
            assert not np.array_equal(infos[i]["terminal_observation"], obs[i])  # obs is the reset obs
    assert ended >= n
    venv.close()


def test_biped_adapter_contract_and_reset_obs() -> None:
    _contract(TagaSB3VecEnv(3, max_episode_steps=15), 3, 62, 9, 32)
    # After an auto-reset the returned obs equals a fresh reset's obs (same seed stream).
    env = TagaSB3VecEnv(2, max_episode_steps=5, seeds=[7, 8])
    first = env.reset()
    for _ in range(5):
        obs, _, dones, _ = env.step(np.zeros((2, 9), np.float32))
    assert dones.all()
    np.testing.assert_allclose(obs, first)  # flat terrain, no noise: reset state is deterministic
    # One more step integrates the fresh bipeds (no NEXT_STEP frozen step).
    obs2, rew, dones, _ = env.step(np.zeros((2, 9), np.float32))
    assert not dones.any() and np.all(rew != 0.0) and not np.array_equal(obs2, obs)
    assert env.get_attr("num_envs") == [2, 2] and env.env_is_wrapped(object) == [False, False]


def test_pair_adapter_contract() -> None:
    _contract(PairSB3VecEnv(2, max_cycles=12), 4, 71, 1, 26)


def test_tiny_bench_columns_and_analytic_locks(tmp_path: Path) -> None:
    cfg = yaml.safe_load((ROOT / "configs" / "bench" / "tiny.yaml").read_text())
    cfg["out_dir"] = str(tmp_path)
    rows = benchmark.bench(cfg)
    biped = [r for r in rows if r["suite"] == "biped"]
    pair = [r for r in rows if r["suite"] == "pair"]
    assert {r["contender"] for r in biped} == {"fixed_cpg"}
    assert {r["contender"] for r in pair} == set(benchmark.PAIR_CONTENDERS)
    assert all(tuple(r) == benchmark.BIPED_COLUMNS for r in biped)
    assert all(tuple(r) == benchmark.PAIR_COLUMNS for r in pair)
    assert len(biped) == len(benchmark.biped_conditions(benchmark.load_bench_config(cfg)["biped"]))
    flat = next(r for r in biped if r["slope"] == 0.0)
    assert flat["success"] and flat["speed"] > 0.6 and 0.0 < flat["cost_of_transport"] < 10.0
    analytic = next(r for r in pair if r["contender"] == "analytic")
    assert analytic["locked"] and analytic["falls"] == 0 and abs(analytic["steady_phase_error"]) < 0.05
    assert not next(r for r in pair if r["contender"] == "no_coupling")["locked"]
    out = benchmark.bench.last_run_dir  # type: ignore[attr-defined]
    for name in ("bench.md", "biped.csv", "pair.csv", "success_vs_slope.png", "phase_difference.png",
                 benchmark.RESULTS_FILE, benchmark.SUITE_FILE):
        assert (out / name).is_file(), name


@pytest.mark.parametrize(
    ("override", "named"),
    [
        ({"learning_rte": 1e-3}, "learning_rte"),
        ({"ppo": {"gamma": 1.5}}, "ppo.gamma"),
        ({"ppo": {"n_stepz": 5}}, "ppo.n_stepz"),
        ({"n_envs": 0}, "n_envs"),
        ({"eval": {"seeds": []}}, "eval.seeds"),
        ({"env": {"max_episode_steps": -3}}, "env"),
        ({"env": {"bogus": 1}}, "env.bogus"),
        ({"kind": "triped"}, "kind"),
        ({"env": {"reward_weights": {"energi": 0.1}}}, "reward_weights.energi"),
        ({"env": {"reward_weights": {"fall": -1.0}}}, "fall"),
        ({"time_limit_minutes": 0}, "time_limit_minutes"),
    ],
)
def test_bad_config_fails_naming_key_and_file(override: dict, named: str, tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({"base": str(TRAIN / "tiny_biped.yaml"), **override}))
    with pytest.raises(ValueError, match=named) as info:
        TrainConfig.from_yaml(path)
    assert "bad.yaml" in str(info.value)


def test_wall_clock_limit_stops_training_and_reports_it(tmp_path: Path) -> None:
    run_dir = ppo.train(TRAIN / "tiny_biped.yaml", overrides={
        "out_dir": str(tmp_path), "total_timesteps": 10**7, "time_limit_minutes": 0.05,
        "env": {"reward_weights": {"energy": 0.0005}}})
    report = yaml.safe_load((run_dir / "training.json").read_text())
    assert 0 < report["steps"] < 10**7
    # The 3-s budget runs from the start of the run (building the envs included) and
    # ``wall_clock_s`` is the time in ``learn``: at most the budget, plus the last rollout and eval.
    assert 0.0 < report["wall_clock_s"] < 60.0
    assert (run_dir / "model.zip").is_file()


def test_pair_adapter_takes_one_character_and_start_phase_per_pair() -> None:
    env = PairSB3VecEnv(3, character=[{"u0_offset": 0.1}, {"leg_scale": 1.02}],
                        phase_offset=[0.2, -0.3])
    assert [p.phase_offset for p in env.pairs] == [0.2, -0.3, 0.2]
    assert [dict(p.character).get("leg_scale", 1.0) for p in env.pairs] == [1.0, 1.02, 1.0]
    env.close()
    with pytest.raises(ValueError, match="character"):
        PairSB3VecEnv(1, character=[])


def test_bad_bench_config_names_key() -> None:
    with pytest.raises(ValueError, match=r"pair\.mismatchez"):
        benchmark.load_bench_config({"pair": {"mismatchez": []}})


BENCH_CONFIGS = sorted([*(ROOT / "configs" / "bench").glob("*.yaml"),
                        *(ROOT / "taga_envs" / "data" / "suites").glob("*.yaml")])


@pytest.mark.parametrize("path", BENCH_CONFIGS, ids=lambda p: p.name)
def test_every_bench_config_loads_and_its_conditions_make_envs(path: Path) -> None:
    """A suite with a bad terrain, mismatch key or value fails here, not minutes into a bench
    run; a draw config's suite is drawn (with two seeds) and checked the same way."""
    if BenchConfig.load(path).draw is not None:
        for seed in (0, 1):
            check_bench_conditions(benchmark.drawn_suite(path, seed)[0])
    else:
        check_bench_conditions(benchmark.load_bench_config(path))


def check_bench_conditions(cfg: dict) -> None:
    """Every terrain of ``cfg`` parses and every mismatch makes a pair env."""
    from taga_envs import pair_v0
    from taga_envs.model.terrain import parse_terrain

    assert cfg["biped"] is not None or cfg["pair"] is not None
    for condition in benchmark.biped_conditions(cfg["biped"]) if cfg["biped"] else []:
        parse_terrain(condition["terrain"])
    for mismatch in (cfg["pair"] or {}).get("mismatches", []):
        env = pair_v0.parallel_env(character=dict(mismatch))
        assert env.unwrapped.character == dict(mismatch)
        env.close()


def test_bench_finds_a_models_config_beside_it(tmp_path: Path) -> None:
    (tmp_path / "pair_a.config.yaml").write_text(yaml.safe_dump({"env": {"action_mode": "level"}}))
    (tmp_path / "config.yaml").write_text(yaml.safe_dump({"env": {"action_mode": "rate"}}))
    assert benchmark._run_config(tmp_path / "pair_a.zip")["env"]["action_mode"] == "level"
    assert benchmark._run_config(tmp_path / "pair_b.zip")["env"]["action_mode"] == "rate"


def test_bench_runs_a_model_with_its_eval_env_overrides(tmp_path: Path) -> None:
    (tmp_path / "config.yaml").write_text(yaml.safe_dump({
        "env": {"residual_delay": 8.5, "residual_gate": "time", "u0_hip_limit": 1.6},
        "eval": {"env": {"residual_gate": "phase", "phase_offset": -0.3}}}))
    env = benchmark._model_env(tmp_path / "model.zip")
    assert (env["residual_gate"], env["residual_delay"], env["phase_offset"]) == ("phase", 8.5, -0.3)
    assert benchmark._model_env(tmp_path / "none" / "deeper" / "model.zip") == {}


def test_head_to_head_compares_the_same_runs() -> None:
    def biped(name: str, cond: str, seed: int, ok: bool) -> dict:
        return {"suite": "biped", "contender": name, "condition": cond, "seed": seed, "success": ok}

    def pair(name: str, offset: float, locked: bool, t: float | None) -> dict:
        return {"suite": "pair", "contender": name, "mismatch": "u0_offset=0.15", "phase_offset": offset,
                "seed": 0, "locked": locked, "time_to_lock": t}

    rows = [biped("fixed_cpg", "a", 0, True), biped("learned", "a", 0, False),
            biped("fixed_cpg", "b", 0, False), biped("learned", "b", 0, True),
            biped("fixed_cpg", "b", 1, False), biped("learned", "b", 1, True),
            pair("analytic", 0.3, True, 10.0), pair("learned", 0.3, True, 8.0),
            pair("analytic", 0.45, True, 9.0), pair("learned", 0.45, True, 12.0),
            pair("analytic", 0.5, True, 6.0), pair("learned", 0.5, True, 6.0),
            pair("analytic", -0.3, False, None), pair("learned", -0.3, True, 7.0)]
    (b,), (p,) = ([h for h in benchmark.head_to_head(rows) if h["suite"] == s] for s in ("biped", "pair"))
    assert (b["runs"], b["wins"], b["losses"], b["won_on"], b["lost_on"]) == (3, 2, 1, "b", "a")
    assert (p["both_lock"], p["faster"], p["not_later"], p["only_contender_locks"],
            p["only_reference_locks"]) == (3, 1, 2, 1, 0)
    assert p["time_to_lock"] == pytest.approx(26 / 3) and p["reference_time_to_lock"] == pytest.approx(25 / 3)
