"""``residual_gate="phase"``: the residual acts only once the pair's phase says that
equation (5) has done what it can (``taga_envs.envs.gate.PhaseGate``)."""

from __future__ import annotations

import numpy as np
import pytest

from agents.analytic_coupler import make_contender
from taga_envs import pair_v0
from taga_envs.analysis.sync import summary
from taga_envs.envs.gate import (
    GATE_BAND,
    GATE_GAIN,
    GATE_GAIN_LIMIT,
    GATE_PROGRESS,
    GATE_SETTLED,
    GATE_STALL_MAX,
    GATE_STIFF_FULL,
    PhaseGate,
    stride_window,
)
from taga_envs.envs.pair import distance_action
from taga_envs.envs.rollout import rollout
from taga_envs.model.layout import P_A

WINDOW = stride_window(0.02)


def _first_open(trace: np.ndarray, since: np.ndarray, delay: float) -> int | None:
    """The step after which the rule of the gate's docstring opens, read off a whole
    ``|dphi|`` trace with plain means (an independent reading of the rule)."""
    samples = 0
    for i in range(len(trace)):
        samples = samples + 1 if since[i] >= -1e-9 else 0
        now = float(np.mean(trace[i - WINDOW + 1:i + 1])) if i + 1 >= WINDOW else np.inf
        before = float(np.mean(trace[i - 2 * WINDOW + 1:i - WINDOW + 1])) if i + 1 >= 2 * WINDOW else np.inf
        if samples >= WINDOW and now <= GATE_BAND:
            return i
        if (samples >= 2 * WINDOW and since[i] >= delay - 1e-9 and now > (1 - GATE_PROGRESS) * before
                and now <= GATE_STALL_MAX):
            return i
        if samples >= 2 * WINDOW and max(now, before) <= GATE_SETTLED:
            return i
    return None


def test_the_gate_opens_in_band_on_a_stall_after_the_delay_and_latches():
    assert WINDOW == 59
    steps = 8 * WINDOW
    since = (np.arange(steps) - 10) * 0.02  # the interaction starts at step 10
    # Equation (5) converging by 10 % a stride, then settled at 0.1 cycles.
    converging = 0.4 * 0.9 ** (np.arange(steps) / WINDOW)
    settled = np.where(np.arange(steps) < 4 * WINDOW, converging, 0.1)
    # Through 0 on the way to a steady error: in band, then out of it again.
    crossing = np.abs(0.2 - np.arange(steps) / (2.0 * WINDOW) * 0.1)
    # Creeping from 0.065 towards 0.03 by 8 % a stride: converging, never in band in these
    # strides, but two strides inside the lock tolerance open it.
    creeping = 0.065 * 0.92 ** (np.arange(steps) / WINDOW)
    assert 1.0 - GATE_PROGRESS > 0.92, "the creep shrinks faster than a stall"
    assert creeping[-1] > GATE_BAND and creeping[-2 * WINDOW] < GATE_SETTLED
    # Held near anti-phase: no progress, but not a stall; then leaving it, stalled at 0.3.
    anti = np.where(np.arange(steps) < 5 * WINDOW, 0.45, 0.3)
    for trace, delay, opens in ((converging, 1.0, False), (settled, 1.0, True), (settled, 20.0, False),
                                (crossing, 50.0, True), (creeping, 50.0, True), (anti, 1.0, True),
                                (anti[:5 * WINDOW], 1.0, False)):
        gate = PhaseGate(1, WINDOW, delay)
        history = [bool(gate.update(trace[i:i + 1], since[i:i + 1])[0]) for i in range(len(trace))]
        want = _first_open(trace, since, delay)
        assert (want is not None) == opens
        got = history.index(True) if any(history) else None
        assert got == want, (delay, got, want)
        if opens:
            assert all(history[got:]), "latched"
    gate.restart()
    assert not gate.open.any() and gate.samples.sum() == 0 and not gate.history.any()


def test_the_gate_counts_nothing_before_the_interaction():
    gate = PhaseGate(2, WINDOW, 0.0)
    for _ in range(3 * WINDOW):
        gate.update(np.zeros(2), np.array([-1.0, 0.0]))
    assert gate.samples.tolist() == [0, 3 * WINDOW] and gate.open.tolist() == [False, True]


@pytest.mark.parametrize(("character", "phase_offset", "delay", "steps", "in_band"),
                         [({"mass_scale": 1.1}, -0.3, 8.5, 450, True),  # equation 5 passes through 0
                          ({"leg_scale": 1.05}, 0.35, 4.0, 600, False)])  # it settles at 0.08-0.1: a stall
def test_the_phase_gate_is_equation5_until_it_opens_then_the_residual_acts(character, phase_offset, delay,
                                                                            steps, in_band):
    """Until the gate opens, any residual gives the run of equation (5) alone, bit for bit
    and at no action price; the step it opens at is the rule read off equation (5)'s own
    phase trace; from the next step on the residual acts."""
    kwargs, coupler = make_contender("pulse+eq5")
    setting = {"character": character, "phase_offset": phase_offset, "max_cycles": steps}
    analytic = pair_v0.parallel_env(**kwargs, **setting)
    gated = pair_v0.parallel_env(**{**kwargs, **setting, "action_mode": "residual", "residual_gate": "phase",
                                    "residual_delay": delay, "reward_weights": {"action": 0.5}})
    obs_a, _ = analytic.reset(seed=4)
    obs_g, _ = gated.reset(seed=4)
    rng = np.random.default_rng(2)
    trace, since, first_difference = [], [], None
    for step in range(steps):
        residual = {agent: rng.uniform(-0.5, 0.5, 1).astype(np.float32) for agent in obs_g}
        obs_a, rew_a, _, _, info_a = analytic.step(coupler(obs_a))
        obs_g, rew_g, *_ = gated.step(residual)
        trace.append(abs(info_a["biped_0"]["phase_difference"]))
        since.append(analytic.sim.time - analytic._interaction_time)
        same = all(np.array_equal(obs_a[k], obs_g[k]) for k in obs_a) and rew_a == rew_g
        if first_difference is None and not same:
            first_difference = step
    opened = _first_open(np.array(trace), np.array(since), delay)
    assert opened is not None and first_difference == opened + 1, (opened, first_difference)
    assert (np.mean(trace[opened - WINDOW + 1:opened + 1]) <= GATE_BAND) == in_band
    assert gated._gate.open.all()


def test_a_residual_gate_outside_its_choices_is_refused():
    with pytest.raises(ValueError, match="residual_gate"):
        pair_v0.parallel_env(residual_gate="lock")


def test_slowing_ramps_from_the_band_behind_an_open_gate_only():
    """``PhaseGate.slowing``: 0 while the gate is shut; open, minus the rate times the last
    stride's mean |dphi| past ``GATE_BAND`` over ``GATE_SETTLED``, full from their sum on."""
    gate = PhaseGate(4, WINDOW, 0.0)
    levels = np.array([GATE_BAND, GATE_BAND + 0.5 * GATE_SETTLED, GATE_BAND + 2.0 * GATE_SETTLED, 0.2])
    for _ in range(WINDOW):
        gate.update(levels, np.zeros(4))
    assert gate.open.tolist() == [True, False, False, False], "only the first in band"
    gate.open[:] = [True, True, True, False]
    got = gate.slowing(0.4)
    assert got[0] == 0.0 and got[1] == pytest.approx(-0.2) and got[2] == -0.4 and got[3] == 0.0


def _drives_and_lock(gate_slowing: float, steps: int) -> tuple[np.ndarray, dict]:
    kwargs, _ = make_contender("pulse+eq5")
    env = pair_v0.parallel_env(**{**kwargs, "action_mode": "residual", "residual_gate": "phase",
                                  "residual_delay": 4.0, "u0_hip_limit": 1.6, "gate_slowing": gate_slowing},
                               character={"leg_scale": 0.96}, phase_offset=0.2, max_cycles=steps)
    rec = rollout(env, None, seed=0)  # a zero residual: equation (5) and the slowing alone
    return rec.u0_hip, summary(rec, tol=0.05)


def test_gate_slowing_locks_the_steady_error_equation5_leaves_on_a_shorter_leg():
    """Leg x 0.96 from 0.2 cycles: equation (5) walks the pair at a steady 0.11-cycle error
    with the drives at +-0.2; the slowing (0.3) lowers both drives together once a stall
    opens the gate, and the pair locks. Before the gate opens the two runs are the same."""
    plain_u0, plain = _drives_and_lock(0.0, 2000)
    slowed_u0, slowed = _drives_and_lock(0.3, 2000)
    assert plain["time_to_lock"] is None and abs(plain["steady_phase_error"]) > 0.1
    assert slowed["time_to_lock"] is not None and abs(slowed["steady_phase_error"]) < 0.05
    assert not plain["fell"] and not slowed["fell"]
    differ = np.nonzero((plain_u0 != slowed_u0).any(axis=1))[0]
    assert differ[0] > 200, "equation (5) alone until the gate opens"
    assert slowed_u0[-1].max() < -1.0 < plain_u0[-1].min(), "both drives lower together"


def test_adapt_gain_moves_only_open_gates_against_the_lead_within_the_limit():
    gate = PhaseGate(3, WINDOW, 0.0)
    gate.open[:] = [True, False, True]
    dphi = np.array([0.1, -0.1, 0.2, -0.2, -0.05, 0.05])  # partner's lag behind each biped
    got = gate.adapt_gain(0.5, dphi, 0.02)
    assert got[0] == pytest.approx(1.0 - 0.5 * 0.1 * 0.02) and got[1] == pytest.approx(1.0 + 0.5 * 0.1 * 0.02)
    assert got[2:4].tolist() == [1.0, 1.0], "a shut gate keeps its factors"
    assert got[4] > 1.0 > got[5], "the follower (biped 4 lags) quickens, the leader slows"
    for _ in range(10_000):
        got = gate.adapt_gain(1.0, dphi, 0.02)
    assert got.max() == 1.0 + GATE_GAIN_LIMIT and got.min() == 1.0 - GATE_GAIN_LIMIT
    gate.restart(np.array([0]))
    assert gate.gain[0].tolist() == [1.0, 1.0] and gate.gain[2].tolist() != [1.0, 1.0]
    state = gate.get_state()
    other = PhaseGate(3, WINDOW, 0.0)
    other.set_state(state)
    assert np.array_equal(other.gain, gate.gain)
    bad = {**state, "gain": np.full((3, 2), 1.0 + 2 * GATE_GAIN_LIMIT)}
    with pytest.raises(ValueError, match="gate gain must lie within"):
        other.set_state(bad)
    assert np.array_equal(other.gain, gate.gain), "a refused state changes nothing"


def _gain_run(rate: float, steps: int = 2000) -> tuple[object, dict, np.ndarray]:
    kwargs, _ = make_contender("pulse+eq5")
    env = pair_v0.parallel_env(**{**kwargs, "action_mode": "residual", "residual_gate": "phase",
                                  "residual_delay": 4.0, "u0_hip_limit": 1.6, "gate_slowing": 0.3,
                                  "gate_gain_rate": rate},
                               character={"leg_scale": 0.952}, phase_offset=0.2, max_cycles=steps)
    rec = rollout(env, None, seed=0)  # a zero residual: equation (5), the slowing and the gain rule
    return env, summary(rec, tol=0.05), rec.u0_hip


def test_gate_gain_rate_locks_a_leg_whose_period_gap_the_hip_drives_leave():
    """Leg x 0.952 from 0.2 cycles: at equal speed its free period is 1.76 % shorter than the
    nominal one (scripts/free_walk_curves.py), wider than the pulses hold, so equation (5)
    with the slowing stays about 0.06 cycles apart; with the gain rule (0.1) the leader's a2
    goes down, the follower's up, and the pair locks (with a zero residual its step lengths
    end 0.11 % apart, against 0.35 % without the rule)."""
    plain_env, plain, plain_u0 = _gain_run(0.0)
    env, ruled, ruled_u0 = _gain_run(0.1)
    assert plain["time_to_lock"] is None and abs(plain["steady_phase_error"]) > 0.05
    assert ruled["time_to_lock"] is not None and abs(ruled["steady_phase_error"]) < 0.02
    assert abs(ruled["step_length_difference"]) < 0.5 * abs(plain["step_length_difference"])
    assert not plain["fell"] and not ruled["fell"]
    factor = env.unwrapped._gate.gain.reshape(-1)
    assert factor[1] < 1.0 < factor[0], "the shorter (faster) leg's a2 lowered, the nominal one's raised"
    base = np.array([p.feedback.as_tuple()[GATE_GAIN] for p in env.unwrapped.params])
    kernel_a2 = env.unwrapped.sim.batch.param_row(P_A + GATE_GAIN)
    assert np.array_equal(kernel_a2, base * factor), "the kernel walks with the scaled a2"
    assert np.array_equal(plain_env.unwrapped.sim.batch.param_row(P_A + GATE_GAIN), base)
    differ = np.nonzero((plain_u0 != ruled_u0).any(axis=1))[0]
    assert differ[0] > 200, "equation (5) alone until the gate opens"
    _, infos = env.reset(seed=0)
    assert env.unwrapped._gate.gain.tolist() == [[1.0, 1.0]], "a reset sets the factors back to 1"
    assert [infos[a]["a2_factor"] for a in infos] == [1.0, 1.0]
    assert np.array_equal(env.unwrapped.sim.batch.param_row(P_A + GATE_GAIN), base)


def test_a_snapshot_with_moved_gain_factors_continues_bit_for_bit_in_another_env():
    """Past the gate's opening (factors and the kernel's a2 moved), a snapshot restored into
    a fresh env with the same settings walks on with the same observations and factors."""
    kwargs, _ = make_contender("pulse+eq5")
    settings = {**kwargs, "action_mode": "residual", "residual_gate": "phase", "residual_delay": 4.0,
                "u0_hip_limit": 1.6, "gate_slowing": 0.3, "gate_gain_rate": 1.0,
                "gate_gain_proportional": 1.0, "gate_distance_gain": 3.0,
                "character": {"leg_scale": 0.952}, "phase_offset": 0.2, "max_cycles": 2000}
    env = pair_v0.parallel_env(**settings)
    env.reset(seed=0)
    zero = {a: np.zeros(1, np.float32) for a in env.possible_agents}
    for _ in range(700):
        env.step(zero)
    assert env.unwrapped._gate.open[0] and abs(env.unwrapped._gate.gain - 1.0).max() > 1e-3
    snapshot = env.unwrapped.get_state()

    def walk(e) -> list:
        out = []
        for _ in range(100):
            obs, _, _, _, infos = e.step(zero)
            out.append((obs["biped_0"].tobytes(), obs["biped_1"].tobytes(), infos["biped_1"]["a2_factor"]))
        return out

    first = walk(env)
    other = pair_v0.parallel_env(**settings)
    other.reset(seed=5)
    other.unwrapped.set_state(snapshot)
    assert walk(other) == first
    assert first[-1][2] != first[0][2], "the factor kept moving in the window"


def test_the_rules_behind_a_stalled_gate_lock_equation5s_creep_from_anti_phase_sooner():
    """Mass x 0.96 from anti-phase: equation (5) leaves 0.5 within a few strides, then creeps
    from about 0.15 to 0.05 cycles at 5-8 % a stride and locks only at 20.6 s. At
    ``GATE_PROGRESS`` that creep is a stall: the gate opens while the pair is still outside
    the band, and with a zero residual the slowing and the gain rule (the deployment's 0.3)
    lock it seconds sooner."""
    kwargs, coupler = make_contender("pulse+eq5")
    setting = {"character": {"mass_scale": 0.96}, "phase_offset": 0.5, "max_cycles": 2000}
    alone = summary(rollout(pair_v0.parallel_env(**kwargs, **setting), coupler, seed=11))
    env = pair_v0.parallel_env(**{**kwargs, **setting, "action_mode": "residual", "residual_gate": "phase",
                                  "residual_delay": 4.0, "u0_hip_limit": 1.6, "gate_slowing": 0.3,
                                  "gate_gain_rate": 0.3})
    ruled = summary(rollout(env, None, seed=11))
    assert alone["time_to_lock"] > 20.0 and not alone["fell"] and not ruled["fell"]
    assert ruled["time_to_lock"] < alone["time_to_lock"] - 3.0, (ruled["time_to_lock"], alone["time_to_lock"])


def test_the_proportional_part_moves_the_walked_factor_of_open_gates_only():
    gate = PhaseGate(2, WINDOW, 0.0)
    gate.open[:] = [True, False]
    dphi = np.array([0.02, -0.02, 0.1, -0.1])
    integral_only = gate.adapt_gain(0.5, dphi, 0.02).copy()
    assert np.array_equal(integral_only, gate.gain.reshape(-1)), "no proportional part: the integral itself"
    walked = gate.adapt_gain(0.5, dphi, 0.02, proportional=2.0)
    assert walked[0] == pytest.approx(gate.gain[0, 0] - 2.0 * 0.02)
    assert walked[1] == pytest.approx(gate.gain[0, 1] + 0.04)
    assert walked[2:].tolist() == [1.0, 1.0], "a shut gate walks with its (unmoved) integral"
    integral = 1.0 - 2 * 0.5 * 0.02 * 0.02
    assert abs(gate.gain[0, 0] - integral) < 1e-12, "the integral ignores the proportional part"
    big = gate.adapt_gain(0.0, np.array([0.5, -0.5, 0.0, 0.0]), 0.02, proportional=5.0)
    assert big[:2].tolist() == [1.0 - GATE_GAIN_LIMIT, 1.0 + GATE_GAIN_LIMIT], "clipped to the bound"
    state = gate.get_state()
    other = PhaseGate(2, WINDOW, 0.0)
    other.set_state(state)
    assert np.array_equal(other.factor, gate.factor)
    with pytest.raises(ValueError, match="gate factor must lie within"):
        other.set_state({**state, "factor": np.full((2, 2), 2.0)})
    gate.restart(np.array([0]))
    assert gate.factor[0].tolist() == [1.0, 1.0]


def test_the_distance_gain_adds_to_the_rows_of_open_gates_only():
    gate = PhaseGate(2, WINDOW, 0.0)
    gate.open[:] = [False, True]
    action = np.array([0.1, -0.1, 0.2, -0.2])
    distance = distance_action(np.array([0.04, -0.04, 0.02, -0.02]))
    assert distance.tolist() == pytest.approx([0.04, -0.04, 0.02, -0.02]), "c1 / tau0 / rate scale = 1"
    assert gate.stiffened(action, 0.0, distance) is action, "no gain: the action itself"
    stiff = gate.stiffened(action, 3.0, distance)
    assert stiff[:2].tolist() == action[:2].tolist(), "a shut gate: equation (5) as it is"
    assert stiff[2:].tolist() == pytest.approx([0.2 + 0.06, -0.2 - 0.06])
    # It fades from GATE_STIFF_FULL (full) to the lock tolerance (none) of the last stride's mean.
    gate.history[:, WINDOW:] = 0.5 * (GATE_STIFF_FULL + GATE_SETTLED)
    assert gate.stiffened(action, 3.0, distance)[2:].tolist() == pytest.approx([0.23, -0.23])
    gate.history[:, WINDOW:] = GATE_SETTLED + 0.01
    assert gate.stiffened(action, 3.0, distance).tolist() == action.tolist()


@pytest.mark.parametrize(("character", "phase_offset"),
                         [({"leg_scale": 0.975}, 0.5), ({"u0_offset": 0.3}, 0.5)])
def test_the_distance_gain_settles_the_step_lengths_an_anti_phase_start_leaves(character, phase_offset):
    """From anti-phase the pair locks at 15-17 s, 0.2-0.3 m apart; with a zero residual and
    the deployment's other rules, equation (5)'s distance loop leaves the step lengths 0.1-0.2 %
    apart at 40 s. Three times its distance term behind the open gate, in phase, leaves them
    within 0.06 % at the same lock time."""
    kwargs, _ = make_contender("pulse+eq5")
    setting = {**kwargs, "character": character, "phase_offset": phase_offset, "max_cycles": 2000,
               "action_mode": "residual", "residual_gate": "phase", "residual_delay": 4.0,
               "u0_hip_limit": 1.6, "gate_slowing": 0.3, "gate_gain_rate": 0.3, "gate_gain_proportional": 1.0}
    loose = summary(rollout(pair_v0.parallel_env(**setting), None, seed=11))
    stiff = summary(rollout(pair_v0.parallel_env(**setting, gate_distance_gain=3.0), None, seed=11))
    assert not loose["fell"] and not stiff["fell"]
    assert abs(loose["step_length_difference"]) > 0.001, loose
    assert abs(stiff["step_length_difference"]) < 0.0006, stiff
    assert stiff["time_to_lock"] == loose["time_to_lock"]


@pytest.mark.parametrize(("rule", "outside", "bound", "value"), [
    ("gate_slowing", 1.5, r"\[0.0, 1.0\]", 0.3),
    ("gate_gain_rate", -0.1, r"\[0.0, 1.0\]", 0.1),
    ("gate_gain_proportional", 6.0, r"\[0.0, 5.0\]", 1.0),
    ("gate_distance_gain", 11.0, r"\[0.0, 10.0\]", 3.0),
])
def test_a_rule_of_the_open_gate_needs_the_phase_gate_and_a_residual_mode(rule, outside, bound, value):
    with pytest.raises(ValueError, match=rf"{rule}.*{bound}"):
        pair_v0.parallel_env(action_mode="residual", residual_gate="phase", **{rule: outside})
    with pytest.raises(ValueError, match=f"{rule} = {value:g} needs residual_gate='phase'"):
        pair_v0.parallel_env(action_mode="residual", **{rule: value})
    with pytest.raises(ValueError, match=rule):
        pair_v0.parallel_env(action_mode="rate", residual_gate="phase", **{rule: value})
    env = pair_v0.parallel_env(action_mode="residual", residual_gate="phase", **{rule: value})
    assert getattr(env, rule) == value
    assert getattr(pair_v0.parallel_env(action_mode="rate", **{rule: 0.0}), rule) == 0.0
