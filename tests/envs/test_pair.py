"""taga_pair_v0 (two coupled bipeds): PettingZoo API, the seed paper's claims 6 and 7, errors.

The claim tests run with ``agents.analytic_coupler.CLAIM_PARAMS`` (= ``CORRECTED_1991``)
and the default pulse (-0.75 for 0.4 s: ``PULSE_AMPLITUDE``, ``PULSE_DURATION``) and
equation (5) gains, via ``make_contender``.
Each rollout is 20-60 s of simulated walking (1-3 s of wall time).
"""

from __future__ import annotations

import math
import os
import warnings

import numpy as np
import pytest
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test

from agents.analytic_coupler import CLAIM_PARAMS, make_contender
from taga_envs import pair_v0
from taga_envs.analysis.sync import (
    phase_difference,
    steady_phase_error,
    step_length_difference,
    stride_mean_hip_distance,
    time_to_lock,
)
from taga_envs.envs.mismatch import character_text, parse_character
from taga_envs.envs.pair import (
    AGENTS,
    INTERACTION_START,
    PAIR_OBS_SIZE,
    PULSE_AMPLITUDE,
    TagaPairEnv,
)
from taga_envs.envs.rollout import rollout
from taga_envs.model import NOMINAL, Flat
from taga_envs.model.group import PairBatch
from taga_envs.model.params import NOMINAL_STRIDE_PERIOD

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
ZERO = {agent: np.zeros(1, np.float32) for agent in AGENTS}


def contender_env(name: str, seconds: float, **kwargs) -> tuple[TagaPairEnv, object]:
    env_kwargs, policy = make_contender(name)
    return pair_v0.parallel_env(**{**env_kwargs, **kwargs, "max_cycles": int(round(seconds / 0.02))}), policy


# --- PettingZoo API ----------------------------------------------------------------------------
def test_parallel_api_test_passes():
    env = pair_v0.parallel_env()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parallel_api_test(env, num_cycles=150)


def test_parallel_seed_test_passes():
    parallel_seed_test(lambda: pair_v0.parallel_env(init_noise=0.02), num_cycles=50)


def test_aec_api_test_passes():
    api_test(pair_v0.env(max_cycles=60), num_cycles=60)


def test_module_convention_and_metadata():
    par = pair_v0.parallel_env()
    assert isinstance(par, TagaPairEnv)
    assert par.metadata["name"] == "taga_pair_v0" and par.metadata["is_parallelizable"]
    assert par.metadata["render_fps"] == 50
    assert par.possible_agents == list(AGENTS)
    assert par.observation_space("biped_0").shape == (PAIR_OBS_SIZE,)
    assert par.action_space("biped_1").shape == (1,)
    assert par.action_space("biped_1") is par.action_space("biped_1")
    aec = pair_v0.env()
    aec.reset(seed=1)
    assert aec.agent_selection == "biped_0"
    assert pair_v0.raw_env().possible_agents == list(AGENTS)


# --- claim 6: identical bipeds ----------------------------------------------------------------
@pytest.mark.parametrize("offset", [0.3, -0.3])
def test_identical_bipeds_pulse_locks_in_phase(offset):
    env, policy = contender_env("pulse_only", 30.0, character={}, phase_offset=offset)
    rec = rollout(env, policy, seed=0)
    assert not rec.fell.any() and rec.truncated
    times, dphi = phase_difference(rec)
    assert abs(dphi[1] - offset) < 0.05, "starts where phase_offset put it"
    below = np.nonzero(np.abs(dphi) < 0.1)[0]
    assert below.size and times[below[0]] < 15.0, f"never below 0.1 within 15 s: {np.round(dphi, 3)}"
    late = np.abs(dphi[times > 20.0])
    assert late.max() < 0.5 * abs(dphi[below[0]]), "keeps shrinking after crossing 0.1"
    assert abs(steady_phase_error(dphi, 5)) < 0.01
    assert time_to_lock(dphi, times, tol=0.05, strides=5) is not None
    assert math.copysign(1.0, dphi[1]) == math.copysign(1.0, offset)


@pytest.mark.parametrize("offset", [0.3, -0.3])
def test_identical_bipeds_without_pulse_stay_where_they_started(offset):
    env, policy = contender_env("no_coupling", 20.0, character={}, phase_offset=offset)
    rec = rollout(env, policy, seed=0)
    _, dphi = phase_difference(rec)
    assert len(dphi) >= 15
    assert np.all(np.abs(dphi[1:] - offset) < 0.05), np.round(dphi, 3)


# --- claim 7: slightly different bipeds ---------------------------------------------------------
def test_mismatched_bipeds_drift_apart_without_interaction():
    env, policy = contender_env("no_coupling", 60.0)  # default character: u0 + 0.15
    rec = rollout(env, policy, seed=0)
    assert not rec.fell.any()
    t, d = stride_mean_hip_distance(rec)
    sel = t > 10.0
    slope, intercept = np.polyfit(t[sel], d[sel], 1)
    fit = slope * t[sel] + intercept
    r2 = 1.0 - np.sum((d[sel] - fit) ** 2) / np.sum((d[sel] - d[sel].mean()) ** 2)
    assert slope > 0.008 and r2 > 0.95, (slope, r2)  # grows linearly, ~1.4 cm/s
    assert abs(d[-1]) > 0.6 and abs(d[-1]) > 1.6 * abs(d[np.argmin(np.abs(t - 30.0))])
    times, dphi = phase_difference(rec)
    assert abs(dphi[-1] - dphi[2]) > 0.1, "the phases drift too"


def test_mismatched_bipeds_pulse_alone_locks_phase_but_not_position():
    env, policy = contender_env("pulse_only", 60.0)
    rec = rollout(env, policy, seed=0)
    _, dphi = phase_difference(rec)
    assert abs(steady_phase_error(dphi)) < 0.03
    assert abs(step_length_difference(rec)) > 0.004
    _, d = stride_mean_hip_distance(rec)
    assert d[-1] > 0.4


@pytest.mark.parametrize("offset", [0.3])
def test_mismatched_bipeds_pulse_and_eq5_reach_absolute_coordination(offset):
    env, policy = contender_env("pulse+eq5", 60.0, phase_offset=offset)
    rec = rollout(env, policy, seed=0)
    assert not rec.fell.any() and rec.truncated
    times, dphi = phase_difference(rec)
    lock = time_to_lock(dphi, times, tol=0.05, strides=5)
    assert lock is not None and lock < 30.0
    assert abs(steady_phase_error(dphi)) < 0.02
    assert abs(step_length_difference(rec)) < 0.02
    t, d = stride_mean_hip_distance(rec)
    assert np.abs(d[t > 30.0]).max() < 0.05, "side by side, bounded distance"
    assert np.ptp(rec.u0_hip[-500:], axis=0).max() < 0.05, "u0_hip settles"


# --- mechanics ------------------------------------------------------------------------------
def test_pulses_reach_the_other_biped_after_interaction_start():
    env = pair_v0.parallel_env(params=CLAIM_PARAMS, character={}, phase_offset=0.3, max_cycles=400)
    obs, _ = env.reset(seed=0)
    seen = np.zeros(2)
    td_sent = np.zeros((2, 2))
    for _ in range(400):
        obs, _, _, _, infos = env.step(ZERO)
        for i, agent in enumerate(AGENTS):
            seen[i] = min(seen[i], obs[agent][67:69].min())
            if infos[agent]["time"] >= env._interaction_time:
                td_sent[i] += infos[agent]["touchdowns"]
            assert obs[agent][70] == (infos[agent]["time"] >= env._interaction_time - 1e-9)
    assert np.allclose(seen, PULSE_AMPLITUDE)
    received = np.array([infos[a]["pulses_received"] for a in AGENTS])
    assert np.allclose(received[::-1], td_sent)


def test_observation_relative_columns_are_antisymmetric():
    env = pair_v0.parallel_env(params=CLAIM_PARAMS, max_cycles=100)
    obs, _ = env.reset(seed=0)
    for _ in range(100):
        obs, _, _, _, infos = env.step(ZERO)
    a, b = obs["biped_0"], obs["biped_1"]
    assert a.dtype == np.float32 and a.shape == (PAIR_OBS_SIZE,)
    assert a[62] == pytest.approx(-b[62]) and a[63] == pytest.approx(-b[63])
    assert a[62] == pytest.approx(infos["biped_0"]["hip_distance"], abs=1e-5)
    assert 0.0 <= a[66] < 1.2 and a[64] >= 0 and a[65] >= 0
    assert a[41] == pytest.approx(CLAIM_PARAMS.u0) and b[41] == pytest.approx(CLAIM_PARAMS.u0 + 0.15)


def test_action_modes_and_higher_center_switch():
    steps = int(round((INTERACTION_START + 1.0) / 0.02))
    for mode, higher, expected in (("rate", True, 0.5 * 1.0 * 0.02 * 50), ("level", True, 0.4),
                                   ("rate", False, 0.0)):
        env = pair_v0.parallel_env(params=CLAIM_PARAMS, action_mode=mode, higher_center=higher,
                                   max_cycles=steps)
        env.reset(seed=0)
        action = {a: np.array([0.4 if mode == "level" else 1.0], np.float32) for a in AGENTS}
        for _ in range(steps):
            _, _, _, _, infos = env.step(action)
        assert infos["biped_0"]["u0_hip"] == pytest.approx(expected, abs=1e-6), mode


def test_fall_terminates_both_agents():
    env = pair_v0.parallel_env(params=CLAIM_PARAMS, character={}, phase_offset=0.3,
                               interaction_start=0.0, max_cycles=500, reward_mode="individual")
    env.reset(seed=0)
    for _ in range(500):
        _, rewards, terms, truncs, infos = env.step(ZERO)
        if any(terms.values()):
            break
    assert all(terms.values()) and not any(truncs.values()) and env.agents == []
    down = [infos[a]["fell"] or infos[a]["diverged"] for a in AGENTS]
    assert any(down)
    faller = AGENTS[down.index(True)]
    assert rewards[faller] < -5.0
    with pytest.raises(RuntimeError):
        env.step(ZERO)


def test_same_seed_gives_identical_episode():
    def run(seed):
        env = pair_v0.parallel_env(init_noise=0.02, max_cycles=120)
        obs, _ = env.reset(seed=seed)
        rng = np.random.default_rng(7)
        out = [np.concatenate([obs[a] for a in AGENTS])]
        while env.agents:
            obs, rew, _, _, _ = env.step({a: rng.uniform(-1, 1, 1).astype(np.float32) for a in AGENTS})
            out.append(np.concatenate([obs[a] for a in AGENTS] + [np.array(list(rew.values()))]))
        return out

    first, second, other = run(3), run(3), run(4)
    assert len(first) == len(second)
    assert all(np.array_equal(x, y) for x, y in zip(first, second, strict=True))
    assert not np.array_equal(first[-1], other[-1])


DRAWN = {"character_ranges": [{"u0_offset": [-0.3, 0.3]},
                              {"leg_scale": [0.95, 1.05], "mass_scale": [0.9, 1.1]}],
         "phase_offset_range": [-0.5, 0.5], "interaction_start": 0.5, "max_cycles": 150,
         "action_mode": "residual"}


def test_drawn_mismatch_is_the_fixed_env_it_drew_and_seeded():
    """A reset with ranges draws a character and start phase from the seed: the episode is
    the one a fixed env of that character and phase gives (bit for bit), the same seed
    draws the same, another seed another, and the draws stay within their boxes."""
    env = pair_v0.parallel_env(**DRAWN)
    rng = np.random.default_rng(2)
    actions = rng.uniform(-1, 1, (150, 2)).astype(np.float32)
    draws = {}
    for seed in (5, 6, 5):
        obs, _ = env.reset(seed=seed)
        character, offset = dict(env.character), env.phase_offset
        fixed = pair_v0.parallel_env(**{k: v for k, v in DRAWN.items() if "range" not in k},
                                     character=character, phase_offset=offset)
        want, _ = fixed.reset(seed=seed)
        for a in actions:
            act = {agent: a[i:i + 1] for i, agent in enumerate(AGENTS)}
            assert all(np.array_equal(obs[x], want[x]) for x in AGENTS)
            if not env.agents:
                break
            obs, *_ = env.step(act)
            want, *_ = fixed.step(act)
        draws.setdefault(seed, []).append((character, offset))
        assert -0.5 <= offset <= 0.5
        assert set(character) in ({"u0_offset"}, {"leg_scale", "mass_scale"})
        assert all(0.9 <= v <= 1.1 or abs(v) <= 0.3 for v in character.values())
    assert draws[5][0] == draws[5][1] and draws[5][0] != draws[6][0]


def test_snapshot_restores_the_drawn_character():
    """``set_state`` of a snapshot taken in one drawn episode, into the env after it drew
    another, puts that episode's character back: it continues bit for bit."""
    env = pair_v0.parallel_env(**DRAWN)
    env.reset(seed=1)
    for _ in range(40):
        env.step(ZERO)
    snapshot, character = env.get_state(), dict(env.character)
    tail = [env.step(ZERO)[0]["biped_1"] for _ in range(30)]
    env.reset(seed=2)
    assert env.character != character
    env.set_state(snapshot)
    assert env.character == character
    assert all(np.array_equal(env.step(ZERO)[0]["biped_1"], want) for want in tail)


def test_rewards_shared_and_individual():
    for mode in ("shared", "individual"):
        env = pair_v0.parallel_env(reward_mode=mode, max_cycles=10)
        env.reset(seed=0)
        _, rewards, _, _, _ = env.step(ZERO)
        assert rewards["biped_0"] == pytest.approx(rewards["biped_1"])  # both alive: equal
        assert -5.0 < rewards["biped_0"] <= 1.5


def test_render_rgb_array_and_human():
    env = pair_v0.parallel_env(render_mode="rgb_array", character={"leg_scale": 1.02})
    env.reset(seed=0)
    env.step(ZERO)
    frame = env.render()
    assert frame.shape == (400, 600, 3) and frame.dtype == np.uint8
    human = pair_v0.parallel_env(render_mode="human", max_cycles=3)
    human.reset(seed=0)
    human.step(ZERO)
    assert human.render() is None
    human.close()


# --- errors -------------------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs, field", [
    ({"params": "nominal"}, "params"),
    ({"character": {"u0_offset": float("nan")}}, "u0_offset"),
    ({"character": {"leg_scale": 3.0}}, "leg_scale"),
    ({"character": {"height": 1.0}}, "height"),
    ({"character": 0.15}, "character"),
    ({"pulse": 1}, "pulse"),
    ({"pulse_amplitude": float("inf")}, "pulse_amplitude"),
    ({"pulse_duration": 0.0}, "pulse_duration"),
    ({"higher_center": "yes"}, "higher_center"),
    ({"action_mode": "torque"}, "action_mode"),
    ({"phase_offset": 2.0}, "phase_offset"),
    ({"interaction_start": -1.0}, "interaction_start"),
    ({"max_cycles": 0}, "max_cycles"),
    ({"control_dt": 0.021}, "control_dt"),
    ({"dt": 3e-4}, "dt"),
    ({"reward_mode": "selfish"}, "reward_mode"),
    ({"reward_weights": {"phase": -1.0}}, "phase"),
    ({"reward_weights": {"tempo": 1.0}}, "tempo"),
    ({"reward_weights": {"lock_band": 0.7}}, "lock_band"),
    ({"reward_weights": {"lock_band": 0.0}}, "lock_band"),
    ({"reward_weights": {"drive": -1.0}}, "drive"),
    ({"terrain": "moon:3"}, "terrain"),
    ({"init_noise": 1.0}, "init_noise"),
    ({"render_mode": "ascii"}, "render_mode"),
    ({"character_ranges": {"height": [0.9, 1.1]}}, "height"),
    ({"character_ranges": [{"leg_scale": [0.9, 1.5]}]}, "leg_scale"),
    ({"character_ranges": [{"mass_scale": [1.1, 0.9]}]}, "mass_scale"),
    ({"character_ranges": [{"u0_offset": 0.3}]}, "u0_offset"),
    ({"character_ranges": []}, "character_ranges"),
    ({"character_ranges": [{}]}, "character_ranges"),
    ({"character_ranges": {"u0_offset": [0, 0.2]}, "character": {"u0_offset": 0.1}}, "character_ranges"),
    ({"phase_offset_range": [0.2]}, "phase_offset_range"),
    ({"phase_offset_range": [-2.0, 0.0]}, "phase_offset_range"),
])
def test_invalid_kwargs_raise_value_error_naming_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        pair_v0.parallel_env(**kwargs)


@pytest.mark.parametrize("actions, field", [
    ({"biped_0": np.array([np.nan], np.float32), "biped_1": np.zeros(1)}, "biped_0"),
    ({"biped_0": np.zeros(1), "biped_1": np.zeros(2)}, "shape"),
    ({"biped_0": np.zeros(1), "biped_1": np.zeros(1), "biped_2": np.zeros(1)}, "biped_2"),
    ({"biped_0": np.zeros(1)}, "biped_1"),
    ([0.0, 0.0], "actions"),
])
def test_invalid_actions_raise_value_error(actions, field):
    env = pair_v0.parallel_env()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=field):
        env.step(actions)
    with pytest.raises(ValueError, match="agent"):
        env.observation_space("biped_7")


def test_residual_mode_with_zero_action_is_the_analytic_coupler_bit_for_bit():
    """``action_mode="residual"``: a = 0 leaves equation (5) acting alone (the same
    observations as the pulse+eq5 contender, step by step), a != 0 moves u0_hip
    away from it, and the residual's price (``reward_weights.action``) is paid."""
    kwargs, coupler = make_contender("pulse+eq5")
    common = {**kwargs, "character": {"leg_scale": 1.03}, "phase_offset": 0.3, "max_cycles": 400}
    analytic = pair_v0.parallel_env(**common)
    residual = pair_v0.parallel_env(**{**common, "action_mode": "residual"})
    priced = pair_v0.parallel_env(**{**common, "action_mode": "residual", "reward_weights": {"action": 0.5}})
    obs_a, _ = analytic.reset(seed=4)
    obs_r, _ = residual.reset(seed=4)
    priced.reset(seed=4)
    zero = {agent: np.zeros(1, np.float32) for agent in obs_r}
    push = {agent: np.full(1, 0.4, np.float32) for agent in obs_r}
    for _ in range(300):
        obs_a, rew_a, *_ = analytic.step(coupler(obs_a))
        obs_r, rew_r, *_ = residual.step(zero)
        assert all(np.array_equal(obs_a[k], obs_r[k]) for k in obs_a) and rew_a == rew_r
        _, rew_p, _, _, info_p = priced.step(push)
    _, _, _, _, info_r = residual.step(zero)
    assert min(info_p[k]["u0_hip"] for k in info_p) > max(info_r[k]["u0_hip"] for k in info_r) + 0.1, \
        "a positive residual raised u0_hip above equation (5)'s"
    unpriced = pair_v0.parallel_env(**{**common, "action_mode": "residual"})
    unpriced.reset(seed=4)
    for _ in range(300):
        _, rew_u, *_ = unpriced.step(push)
    assert np.isclose(rew_u["biped_0"] - rew_p["biped_0"], 0.5 * 0.4 ** 2, rtol=1e-5)


def test_drive_and_lock_reward_terms():
    """``reward_weights.drive`` charges the square of the pair's mean hip drive (0 under
    equation 5, which moves the two drives oppositely; a common residual raises it) and
    ``lock`` pays while the phase difference is inside ``lock_band``; the dynamics are
    the same with and without them."""
    from taga_envs.envs.pair import U0_HIP_INDEX

    kwargs, _ = make_contender("pulse+eq5")
    common = {**kwargs, "character": {"u0_offset": 0.15}, "phase_offset": 0.05, "max_cycles": 400,
              "action_mode": "residual"}
    plain = pair_v0.parallel_env(**common)
    weights = {"drive": 2.0, "lock": 0.7, "lock_band": 0.03}
    shaped = pair_v0.parallel_env(**{**common, "reward_weights": weights})
    plain.reset(seed=1)
    shaped.reset(seed=1)
    push = {agent: np.full(1, 0.3, np.float32) for agent in plain.agents}
    inside = outside = 0
    for _ in range(300):
        obs_p, rew_p, *_ = plain.step(push)
        obs_s, rew_s, _, _, info = shaped.step(push)
        assert all(np.array_equal(obs_p[k], obs_s[k]) for k in obs_p)
        mean_drive = 0.5 * (float(obs_s["biped_0"][U0_HIP_INDEX]) + float(obs_s["biped_1"][U0_HIP_INDEX]))
        locked = abs(info["biped_0"]["phase_difference"]) <= 0.03
        inside, outside = inside + locked, outside + (not locked)
        expected = -2.0 * mean_drive ** 2 + 0.7 * locked
        assert np.isclose(rew_s["biped_0"] - rew_p["biped_0"], expected, rtol=1e-9, atol=1e-12)
        assert rew_s["biped_0"] == rew_s["biped_1"]
    assert mean_drive > 0.2, "a common positive residual raised the mean drive"
    assert inside > 0 and outside > 0, "the run passed through the lock band and outside it"


def test_differential_mode_acts_on_the_difference_only():
    """``action_mode="differential"``: a residual common to both agents does nothing (the
    same run as equation 5 alone, bit for bit), and an opposite one acts as in ``residual``
    mode; the pair's mean hip drive stays at its start (0) while ``residual`` mode lets a
    common residual move it."""
    from taga_envs.envs.pair import U0_HIP_INDEX, residual_action

    r = np.array([0.3, 0.1, -0.5, 0.7])
    assert np.allclose(residual_action("differential", r, 0.0), [0.1, -0.1, -0.6, 0.6], rtol=0, atol=1e-15)
    half = 0.5 * (0.5 - 0.1) / 0.9  # the dead band first: 0.05 acts as 0, -0.5 as -0.4 / 0.9
    assert np.allclose(residual_action("differential", np.array([0.05, -0.5]), 0.1), [half, -half],
                       rtol=0, atol=1e-15)
    kwargs, coupler = make_contender("pulse+eq5")
    setting = {"character": {"mass_scale": 1.1}, "phase_offset": 0.35, "max_cycles": 400}
    analytic = pair_v0.parallel_env(**kwargs, **setting)
    common = {**kwargs, **setting, "reward_weights": {"action": 0.5}}
    differential = pair_v0.parallel_env(**{**common, "action_mode": "differential"})
    obs_a, _ = analytic.reset(seed=3)
    obs_d, _ = differential.reset(seed=3)
    rng = np.random.default_rng(1)
    for _ in range(300):
        same = rng.uniform(-1.0, 1.0, 1).astype(np.float32)
        obs_a, rew_a, *_ = analytic.step(coupler(obs_a))
        obs_d, rew_d, *_ = differential.step(dict.fromkeys(obs_d, same))
        assert all(np.array_equal(obs_a[k], obs_d[k]) for k in obs_a) and rew_a == rew_d
    opposite = pair_v0.parallel_env(**{**common, "action_mode": "differential"})
    one_sided = pair_v0.parallel_env(**{**common, "action_mode": "residual"})
    residual = pair_v0.parallel_env(**{**common, "action_mode": "residual"})
    for env in (opposite, one_sided, residual):
        env.reset(seed=3)
    bias = np.full(1, -0.4, np.float32)
    for _ in range(300):
        a = int(rng.integers(-6, 7)) / 8  # eighths: a +- 0.25 and their half difference are exact
        obs_o, rew_o, *_ = opposite.step({"biped_0": np.array([a + 0.25], np.float32),
                                          "biped_1": np.array([-a + 0.25], np.float32)})
        obs_s, rew_s, *_ = one_sided.step({"biped_0": np.array([a], np.float32),
                                           "biped_1": np.array([-a], np.float32)})
        obs_r, *_ = residual.step({"biped_0": bias, "biped_1": bias})
        assert all(np.array_equal(obs_o[k], obs_s[k]) for k in obs_o) and rew_o == rew_s
    mean = {name: 0.5 * sum(float(o[k][U0_HIP_INDEX]) for k in o) for name, o in
            (("differential", obs_o), ("residual", obs_r))}
    assert abs(mean["differential"]) < 1e-12 and mean["residual"] < -0.3, mean


def test_residual_delay_is_equation5_until_it_ends():
    """``residual_delay``: until that long after the interaction starts, any residual gives
    the run of equation (5) alone, bit for bit and at no action price; from then on it
    acts. A delay outside [0, 600] s is refused, naming it."""
    kwargs, coupler = make_contender("pulse+eq5")
    setting = {"character": {"mass_scale": 1.1}, "phase_offset": -0.3, "max_cycles": 300}
    analytic = pair_v0.parallel_env(**kwargs, **setting)
    delayed = pair_v0.parallel_env(**{**kwargs, **setting, "action_mode": "residual", "residual_delay": 1.0,
                                      "reward_weights": {"action": 0.5}})
    obs_a, _ = analytic.reset(seed=4)
    obs_d, _ = delayed.reset(seed=4)
    start = INTERACTION_START + 0.3 * NOMINAL_STRIDE_PERIOD  # biped_0 is held 0.3 strides
    rng = np.random.default_rng(2)
    first_difference = None
    for _ in range(300):
        time = delayed.sim.time
        residual = {agent: rng.uniform(-0.5, 0.5, 1).astype(np.float32) for agent in obs_d}
        obs_a, rew_a, *_ = analytic.step(coupler(obs_a))
        obs_d, rew_d, *_ = delayed.step(residual)
        same = all(np.array_equal(obs_a[k], obs_d[k]) for k in obs_a) and rew_a == rew_d
        if first_difference is None and not same:
            first_difference = time
    assert first_difference is not None and abs(first_difference - (start + 1.0)) < 0.02 + 1e-9
    with pytest.raises(ValueError, match="residual_delay"):
        pair_v0.parallel_env(**{**kwargs, "action_mode": "residual", "residual_delay": -1.0})


def test_u0_hip_limit_bounds_the_hip_drive_in_every_mode():
    """``u0_hip_limit``: a rate action held at -1 runs the drive down to -limit and no
    further; ``level`` maps a in [-1, 1] onto [-limit, limit]; the default (1.0) is the
    earlier bound; a limit outside [0, 3] is refused, naming it, and the engine's own
    (``PairBatch``) refuses a negative one and clips to its bound."""
    steps = int(round((INTERACTION_START + 3.5) / 0.02))
    for mode, action, limit, want in [("rate", -1.0, 1.6, -1.6), ("rate", -1.0, 1.0, -1.0),
                                      ("level", -0.5, 1.6, -0.8), ("level", 1.0, 0.3, 0.3)]:
        env = pair_v0.parallel_env(action_mode=mode, u0_hip_limit=limit, max_cycles=steps, character={})
        env.reset(seed=0)
        highest = 0.0
        for _ in range(steps):
            env.step({agent: np.array([action], np.float32) for agent in env.agents})
            highest = max(highest, float(np.abs(env.sim.u0_hip).max()))
        assert np.allclose(env.sim.u0_hip, want, rtol=0, atol=1e-12), (mode, limit, env.sim.u0_hip)
        assert highest <= limit + 1e-12
    with pytest.raises(ValueError, match=r"u0_hip_limit.*\[0.0, 3.0\]"):
        pair_v0.parallel_env(u0_hip_limit=3.5)
    with pytest.raises(ValueError, match="u0_hip_limit"):
        PairBatch([NOMINAL, NOMINAL], Flat(), u0_hip_limit=-0.5)
    sim = PairBatch([NOMINAL, NOMINAL], Flat(), u0_hip_limit=0.4)
    sim.set_u0_hip(np.array([-2.0, 0.1]))
    assert sim.u0_hip.tolist() == [-0.4, 0.1]


def test_residual_deadzone_is_equation5_inside_and_reaches_the_bound_outside():
    """``residual_deadzone``: residuals with |a| <= the band act (and cost) nothing, so a
    policy inside it is the analytic coupler bit for bit; outside, the band is subtracted
    and rescaled (|a| = 1 still acts as 1, a = 0.6 with a 0.2 band as 0.5)."""
    from taga_envs.envs.pair import residual_action

    a = np.array([-1.0, -0.6, -0.2, 0.0, 0.1, 0.2, 0.6, 1.0])
    shrunk = residual_action("residual", a, 0.2)
    assert np.allclose(shrunk, [-1.0, -0.5, 0.0, 0.0, 0.0, 0.0, 0.5, 1.0], rtol=0, atol=1e-15)
    assert np.array_equal(shrunk[2:6], np.zeros(4)) and abs(shrunk[[0, -1]]).tolist() == [1.0, 1.0]
    assert residual_action("rate", a, 0.2) is a and residual_action("residual", a, 0.0) is a
    kwargs, coupler = make_contender("pulse+eq5")
    common = {**kwargs, "character": {"u0_offset": 0.15}, "phase_offset": -0.3, "max_cycles": 300,
              "action_mode": "residual", "reward_weights": {"action": 0.5}}
    setting = {k: common[k] for k in ("character", "phase_offset", "max_cycles")}
    analytic = pair_v0.parallel_env(**kwargs, **setting)
    banded = pair_v0.parallel_env(**{**common, "residual_deadzone": 0.2})
    obs_a, _ = analytic.reset(seed=2)
    obs_b, _ = banded.reset(seed=2)
    rng = np.random.default_rng(0)
    for _ in range(250):
        inside = {agent: rng.uniform(-0.2, 0.2, 1).astype(np.float32) for agent in obs_b}
        obs_a, *_ = analytic.step(coupler(obs_a))
        obs_b, rew_b, *_ = banded.step(inside)
        assert all(np.array_equal(obs_a[k], obs_b[k]) for k in obs_a)
    outside = pair_v0.parallel_env(**{**common, "residual_deadzone": 0.2})
    plain = pair_v0.parallel_env(**common)
    outside.reset(seed=2)
    plain.reset(seed=2)
    for _ in range(250):
        obs_o, rew_o, *_ = outside.step({agent: np.full(1, 0.6, np.float32) for agent in obs_b})
        obs_p, rew_p, *_ = plain.step({agent: np.full(1, 0.5, np.float32) for agent in obs_b})
    assert all(np.allclose(obs_o[k], obs_p[k], rtol=1e-5, atol=1e-6) for k in obs_o)
    assert np.isclose(rew_o["biped_0"], rew_p["biped_0"], rtol=1e-5, atol=1e-6)
    with pytest.raises(ValueError, match="residual_deadzone"):
        pair_v0.parallel_env(**{**common, "residual_deadzone": 0.5})


def test_aec_refuses_a_bad_action_at_its_own_step_and_buffers_nothing():
    aec = pair_v0.env()
    aec.reset(seed=0)
    with pytest.raises(ValueError, match="action for biped_0 must be finite"):
        aec.step(np.array([np.nan], np.float32))
    assert aec.agent_selection == "biped_0"  # still biped_0's turn
    aec.step(np.zeros(1, np.float32))
    aec.step(np.zeros(1, np.float32))  # biped_1's valid step steps the pair
    assert aec.agent_selection == "biped_0"
    aec.step(np.zeros(1, np.float32))
    with pytest.raises(ValueError, match="action for biped_1 must have shape"):
        aec.step(np.zeros(2, np.float32))
    aec.step(np.zeros(1, np.float32))


@pytest.mark.parametrize("options", ["garbage", 5, [1]])
def test_pair_reset_refuses_options_that_are_no_dict(options):
    env = pair_v0.parallel_env()
    with pytest.raises(ValueError, match="options must be None or a dict"):
        env.reset(seed=0, options=options)
    env.reset(seed=0, options={"options": 1})  # what PettingZoo's API tests pass


def test_a_character_written_as_text_reads_back_and_bad_items_are_named():
    """``character_text`` / ``parse_character``: the benchmark's ``mismatch`` column form
    round-trips (empty for no mismatch); an item that is not key=number is named."""
    character = {"leg_scale": 0.975, "mass_scale": 1.05}
    assert character_text(character) == "leg_scale=0.975,mass_scale=1.05"
    assert parse_character(character_text(character)) == character
    assert character_text({}) == "" and parse_character("") == {}
    for bad in ("leg_scale", "leg_scale=long", "=1.05", "u0_offset=0.1,mass_scale"):
        with pytest.raises(ValueError, match="expected key=number"):
            parse_character(bad)
