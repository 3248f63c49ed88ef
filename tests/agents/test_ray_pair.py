"""The pair on RLlib: K pairs as one multi-agent env in one batch (the same numbers as the
SB3 pair adapter, agents leaving when their pair ends), one training iteration with 0 and
1 env runners and shared / separate policies, checkpoints that reload and act per side,
``evaluate`` and the benchmark on them. Ray virtualenv only (``-m ray``)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.ray

REPO = Path(__file__).resolve().parents[2]
TINY_PAIR = REPO / "tests" / "data" / "rllib_tiny_pair.yaml"
PAIR_KWARGS = {"character": [{"u0_offset": 0.2}, {"mass_scale": 1.05}, {"leg_scale": 0.97}],
               "phase_offset": [0.3, -0.2, 0.0], "max_cycles": 60, "action_mode": "residual"}


@pytest.fixture(scope="module")
def local_ray():
    import ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def test_multi_agent_env_is_the_batched_pair_adapter_with_agent_ids():
    from agents.rllib_pair import PairMultiAgentEnv, agent_id, policy_of
    from agents.sb3_pair import PairBatchSB3VecEnv

    env = PairMultiAgentEnv({"n_pairs": 3, **PAIR_KWARGS})
    ref = PairBatchSB3VecEnv(3, **PAIR_KWARGS)
    ref.seed(11)
    obs, infos = env.reset(seed=11)
    want = ref.reset()
    assert list(obs) == env.possible_agents == [agent_id(k, j) for k in range(3) for j in range(2)]
    assert all(np.array_equal(obs[a], want[i]) for i, a in enumerate(env.possible_agents))
    rng = np.random.default_rng(2)
    for step in range(60):
        actions = rng.uniform(-1, 1, (6, 1)).astype(np.float32)
        obs, rew, term, trunc, infos = env.step({a: actions[i] for i, a in enumerate(env.agents)})
        want, want_rew, dones, want_infos = ref.step(actions)
        for i, agent in enumerate(env.possible_agents):
            final = want_infos[i].get("terminal_observation", want[i])
            assert np.array_equal(obs[agent], final) and rew[agent] == float(want_rew[i]), (step, agent)
        if dones.any():
            break
    assert step == 59 and all(trunc[a] for a in env.possible_agents) and trunc["__all__"]
    assert not term["__all__"] and env.agents == []
    assert policy_of("pair2_biped_1", "separate") == "biped_1"
    assert policy_of("pair2_biped_1", "shared") == "shared"


def test_a_pair_that_ends_leaves_while_the_others_walk_on():
    from agents.rllib_pair import PairMultiAgentEnv

    # pair 0's biped_1 has too little tonic drive to walk (u0 - 2): it falls after 3 s
    env = PairMultiAgentEnv({"n_pairs": 2, "max_cycles": 300, "character": [{"u0_offset": -2.0}, {}]})
    env.reset(seed=0)
    for _ in range(300):
        _, _, term, trunc, _ = env.step({a: np.zeros(1, np.float32) for a in env.agents})
        if term.get("pair0_biped_0"):
            break
    assert term["pair0_biped_0"] and term["pair0_biped_1"], "pair 0 fell"
    assert env.agents == ["pair1_biped_0", "pair1_biped_1"] and not term["__all__"]
    _, _, term, trunc, _ = env.step({a: np.zeros(1, np.float32) for a in env.agents})
    assert set(term) == {"pair1_biped_0", "pair1_biped_1", "__all__"}, "the ended pair is not RLlib's"


@pytest.mark.parametrize(("runners", "policies"), [(0, "shared"), (1, "separate")])
def test_pair_trains_one_iteration_and_its_checkpoint_reloads_and_evaluates(local_ray, tmp_path, runners,
                                                                            policies):
    from agents import benchmark, ppo, rllib_backend

    rllib = {"num_env_runners": runners, "num_cpus": 2, "policies": policies}
    run_dir = ppo.train(TINY_PAIR, {"out_dir": str(tmp_path), "total_timesteps": 1024, "rllib": rllib})
    lines = [json.loads(line) for line in (run_dir / "metrics.jsonl").read_text().splitlines()]
    assert len(lines) == 1 and lines[0]["env_steps"] >= 1024
    policy = rllib_backend.RLlibPolicy(run_dir / rllib_backend.CHECKPOINT_DIR)
    assert len(policy.modules) == (1 if policies == "shared" else 2)
    obs = np.random.default_rng(0).normal(size=(4, 71)).astype(np.float32)
    action, _ = policy.predict(obs)
    again, _ = rllib_backend.RLlibPolicy(run_dir / rllib_backend.CHECKPOINT_DIR).predict(obs)
    assert action.shape == (4, 1) and np.array_equal(action, again), "a reload acts the same"
    if policies == "separate":  # rows 2k + j go to side j's module
        side_1 = policy.modules[1]
        mean, _ = policy._mean_and_log_std(side_1, obs[1::2])
        assert np.array_equal(action[1::2], np.clip(mean, -1, 1))
    metrics = ppo.evaluate(run_dir, episodes=2, max_steps=30, verbose=False)
    assert metrics["episodes"] == 2
    if runners == 0:  # a contender in the pair benchmark beside equation (5)
        rows = benchmark.bench({"name": "t", "biped": None, "out_dir": "",
                                "pair": {"duration": 6.0, "seeds": [0], "mismatches": [{"u0_offset": 0.15}],
                                         "phase_offsets": [0.3], "model": str(run_dir)}})
        assert "learned" in {r["contender"] for r in rows}
