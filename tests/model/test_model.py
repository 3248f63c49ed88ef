"""The simulator against the spec: reference gait, convergence in dt, u0 sweep,
kinematics, energy conservation, batch == single, determinism, pure-Python path."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from taga_envs.model import (
    CORRECTED_1991,
    BipedBatch,
    Flat,
    GroundParams,
    Hill,
    Irregular,
    JointParams,
    Sinusoid,
    Slope,
    TorqueGains,
    simulate,
    simulate_batch,
)
from taga_envs.model.energy import mechanical_energy
from taga_envs.model.layout import N_STATE


def test_reference_gait_matches_spec_section_6(corrected_flat_run):
    m = corrected_flat_run.metrics()
    assert not corrected_flat_run.fell and not corrected_flat_run.diverged
    assert m.period == pytest.approx(1.098, rel=0.01)
    assert m.stride_length == pytest.approx(1.697, rel=0.01)
    assert m.speed == pytest.approx(1.545, rel=0.01)
    assert 0.05 <= m.double_support <= 0.15
    assert m.n_strides >= 7


def test_halving_dt_moves_gait_less_than_one_percent(corrected_flat_run):
    fine = simulate(CORRECTED_1991, Flat(), duration=20.0, dt=5e-5).metrics()
    coarse = corrected_flat_run.metrics()
    for name in ("period", "stride_length", "speed"):
        a, b = getattr(coarse, name), getattr(fine, name)
        assert abs(a - b) / b < 0.01, name


def test_u0_sweep_speeds_up_without_falling():
    u0s = [4.5, 5.0, 5.5, 6.0]
    runs = simulate_batch([CORRECTED_1991.with_(u0=u) for u in u0s], duration=20.0)
    speeds = [r.metrics().speed for r in runs]
    assert not any(r.fell for r in runs)
    assert all(b > a for a, b in zip(speeds, speeds[1:], strict=False)), speeds
    # Spec section 6: 4.5 walks at 1.40 m/s, 6.0 at 1.57 m/s.
    assert speeds[0] == pytest.approx(1.40, abs=0.02)
    assert speeds[-1] == pytest.approx(1.57, abs=0.02)


def _forward_kinematics(state: np.ndarray, l1: float, l2: float) -> np.ndarray:
    X, Y = state[:, 0], state[:, 1]
    out = []
    for a, b in ((state[:, 2], state[:, 3]), (state[:, 4], state[:, 5])):
        knee_x, knee_y = X + l1 * np.cos(a), Y - l1 * np.sin(a)
        out += [knee_x + l2 * np.cos(b), knee_y - l2 * np.sin(b)]
    return np.stack(out, axis=1)


def test_joints_hold_after_100_s_of_walking():
    run = simulate(CORRECTED_1991, Flat(), duration=100.0, record_interval=0.5)
    assert not run.fell
    body = CORRECTED_1991.body
    ankles = _forward_kinematics(run.state, body.thigh_length, body.shank_length)
    # The generalized coordinates make the joints exact; the kernel's ankles (its own
    # polynomial sin/cos) must agree with forward kinematics at every sample.
    assert np.max(np.abs(ankles - run.ankles)) < 1e-9
    # Right-leg chain: thigh distal end == shank proximal end, both from their COMs.
    a, b = run.state[:, 2], run.state[:, 3]
    l1, l2 = body.thigh_length, body.shank_length
    thigh_com = np.stack([run.hip_x + 0.5 * l1 * np.cos(a), run.hip_y - 0.5 * l1 * np.sin(a)], 1)
    shank_com = np.stack([run.hip_x + l1 * np.cos(a) + 0.5 * l2 * np.cos(b),
                          run.hip_y - l1 * np.sin(a) - 0.5 * l2 * np.sin(b)], 1)
    knee_from_thigh = thigh_com + 0.5 * l1 * np.stack([np.cos(a), -np.sin(a)], 1)
    knee_from_shank = shank_com - 0.5 * l2 * np.stack([np.cos(b), -np.sin(b)], 1)
    assert np.max(np.abs(knee_from_thigh - knee_from_shank)) < 1e-9


def test_passive_chain_conserves_energy():
    passive = CORRECTED_1991.with_(
        torque=TorqueGains(0, 0, 0, 0, 0, 0),
        joints=JointParams(hip_damping=0.0, knee_damping=0.0, knee_stop_stiffness=10000.0,
                           knee_stop_damping=0.0),
        ground=GroundParams(stiffness=0.0, damping=0.0))
    batch = BipedBatch(passive, dt=1e-4)
    s0 = batch.state_matrix()[0]
    # Swing the links so that the knee stop is hit and the chain moves internally.
    s0[6:12] = [0.4, 1.0, 3.0, -4.0, -2.5, 5.0]
    batch.reset(state=s0[None, :])
    energies, hits = [], 0
    for _ in range(200):
        batch.step(100)
        s = batch.state_matrix()
        hits += int((s[0, 2] - s[0, 3] > 0) or (s[0, 4] - s[0, 5] > 0))
        energies.append(mechanical_energy(s, passive)["total"][0])
    e0 = mechanical_energy(s0[None, :], passive)["total"][0]
    scale = max(abs(e0), np.max(np.abs(energies)))
    assert hits > 0, "the test should exercise the knee stop"
    assert np.max(np.abs(np.asarray(energies) - e0)) / scale < 1e-6


def _varied_batch():
    terrains = [Flat(), Slope(0.05), Slope(-0.08, 2.0), Hill(0.09, -0.09), Sinusoid(8.0, 0.16),
                Irregular(seed=3), Irregular(seed=4, roughness=0.03), Sinusoid(5.0, 0.05)]
    params, terr = [], []
    for i in range(32):
        params.append(CORRECTED_1991.with_(u0=4.6 + 0.05 * i))
        terr.append(terrains[i % len(terrains)])
    return params, terr


def test_batch_equals_single_runs():
    params, terrains = _varied_batch()
    duration = 4.0
    batched = simulate_batch(params, terrains, duration=duration, record_interval=0.05)
    for i in range(32):
        single = simulate(params[i], terrains[i], duration=duration, record_interval=0.05)
        # A lone biped that falls ends its run early; in the batch it stays frozen.
        n = len(single.time)
        assert np.max(np.abs(single.state - batched[i].state[:n])) <= 1e-12
        assert np.array_equal(batched[i].state[n:], np.repeat(single.state[-1:], len(batched[i].time) - n, 0))
        assert np.array_equal(single.right_touchdown_times, batched[i].right_touchdown_times)


def test_identical_runs_are_bit_identical():
    params, terrains = _varied_batch()
    a = simulate_batch(params, terrains, duration=2.0)
    b = simulate_batch(params, terrains, duration=2.0)
    for ra, rb in zip(a, b, strict=True):
        assert np.array_equal(ra.state, rb.state)
        assert np.array_equal(ra.torques, rb.torques)


def test_terrain_kernel_matches_numpy_evaluation():
    _, terrains = _varied_batch()
    terrains = terrains[:8]
    batch = BipedBatch(CORRECTED_1991, terrains)
    x = np.tile(np.linspace(-2.0, 60.0, 997), (8, 1))
    height, slope = batch.terrain_at(x)
    for i, terrain in enumerate(terrains):
        np.testing.assert_allclose(height[i], terrain.height(x[i]), atol=1e-12)
        np.testing.assert_allclose(slope[i], terrain.slope(x[i]), atol=1e-9)


def test_stops_flags_and_freezes_a_divergence():
    # Ground far too stiff for dt: the validator allows it, RK4 blows up at touchdown.
    absurd = CORRECTED_1991.with_(ground=GroundParams(stiffness=1e12, damping=1000.0))
    with pytest.warns(RuntimeWarning, match="diverged"):
        run = simulate(absurd, duration=3.0)
    assert run.diverged and run.diverge_time is not None
    assert np.all(np.isfinite(run.state))


def test_injected_nan_force_is_flagged_not_returned():
    batch = BipedBatch(CORRECTED_1991, n=3)
    from taga_envs.model.layout import P_PUSH

    batch.params[0, P_PUSH, 1] = np.nan  # biped 1's push force, bypassing validation
    batch.params[0, P_PUSH + 2, 1] = 0.0
    batch.params[0, P_PUSH + 3, 1] = 1.0
    batch.step(500)
    state = batch.state_matrix()
    assert np.all(np.isfinite(state))
    from taga_envs.model.layout import AUX_ACTIVE, AUX_DIVERGED

    assert batch.aux_row(AUX_DIVERGED).tolist() == [0.0, 1.0, 0.0]
    assert batch.aux_row(AUX_ACTIVE).tolist() == [1.0, 0.0, 1.0]


def test_pure_python_path_gives_the_same_numbers():
    code = (
        "import json, numpy as np\n"
        "from taga_envs.model import BipedBatch, CORRECTED_1991, Sinusoid\n"
        "b = BipedBatch(CORRECTED_1991, [Sinusoid(4.0, 0.05, start=0.1)], dt=1e-4)\n"
        "b.step(60)\n"
        "print(json.dumps([float(v).hex() for v in b.state_matrix()[0]]))\n"
    )
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True, timeout=600)
    slow = [float.fromhex(v) for v in json.loads(out.stdout)]
    batch = BipedBatch(CORRECTED_1991, [Sinusoid(4.0, 0.05, start=0.1)], dt=1e-4)
    batch.step(60)
    fast = batch.state_matrix()[0]
    assert len(slow) == N_STATE
    assert np.array_equal(np.asarray(slow), fast)
