"""``residual_gate="phase"``: the residual acts only once the pair's phase says that
equation (5) has done what it can (``taga_envs.envs.gate.PhaseGate``)."""

from __future__ import annotations

import numpy as np
import pytest

from agents.analytic_coupler import make_contender
from taga_envs import pair_v0
from taga_envs.envs.gate import (
    GATE_BAND,
    GATE_PROGRESS,
    GATE_SETTLED,
    GATE_STALL_MAX,
    PhaseGate,
    stride_window,
)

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
    # Creeping from 0.065 towards 0.03 by 5 % a stride: converging, never in band in these
    # strides, but two strides inside the lock tolerance open it.
    creeping = 0.065 * 0.95 ** (np.arange(steps) / WINDOW)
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
