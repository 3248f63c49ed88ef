"""The two integrators: RK4 (the reference) and semi-implicit Euler (the stiff dampers
implicit): options validated everywhere, batched runs equal single ones bit for bit, the
implicit solve is the solve of ``M + dt C``, and the semi-implicit gait matches RK4's."""

from __future__ import annotations

import math

import numpy as np
import pytest

from taga_envs.model import (
    DT_MAX,
    DT_MAX_SEMI_IMPLICIT,
    INTEGRATORS,
    NOMINAL,
    BipedBatch,
    Flat,
    Hill,
    Irregular,
    Sinusoid,
    Slope,
    kernel,
    simulate,
    simulate_batch,
    validate_dt,
)
from taga_envs.model.group import CouplingGraph, GroupBatch, PairBatch

QUALIFYING_DTS = (5e-4, 1e-3)
"""Semi-implicit steps whose gait is within 0.5 % of the RK4 reference (and whose half
step moves it by less than 0.5 %)."""


def _varied(n: int):
    kinds = [Flat(), Slope(0.05), Slope(-0.08, 2.0), Hill(), Sinusoid(8.0, 0.16), Irregular(seed=3)]
    return [NOMINAL.with_(u0=4.8 + 0.07 * i) for i in range(n)], [kinds[i % len(kinds)] for i in range(n)]


@pytest.mark.parametrize(("integrator", "dt"), [("rk4", 2e-4), ("semi_implicit", 1e-3)])
def test_a_batch_gives_every_biped_the_bits_of_its_single_run(integrator, dt):
    params, terrains = _varied(11)  # a full block and a partial one
    batched = simulate_batch(params, terrains, duration=3.0, dt=dt, record_interval=0.02,
                             stop_when_all_done=False, integrator=integrator)
    for i in range(11):
        single = simulate(params[i], terrains[i], duration=3.0, dt=dt, record_interval=0.02,
                          integrator=integrator)
        n = len(single.time)  # a lone biped that falls ends early; in the batch it stays frozen
        assert single.integrator == batched[i].integrator == integrator
        assert np.array_equal(single.state, batched[i].state[:n])
        assert np.array_equal(single.torques, batched[i].torques[:n])
        assert np.array_equal(single.right_touchdown_times, batched[i].right_touchdown_times)


@pytest.mark.parametrize("make", [
    lambda v: BipedBatch(NOMINAL, integrator=v),
    lambda v: simulate(NOMINAL, duration=0.1, integrator=v),
    lambda v: simulate_batch([NOMINAL], duration=0.1, integrator=v),
    lambda v: PairBatch([NOMINAL, NOMINAL], Flat(), integrator=v),
    lambda v: GroupBatch([NOMINAL] * 3, Flat(), graph=CouplingGraph.ring(3), integrator=v),
])
@pytest.mark.parametrize("bad", ["euler", "RK4", 4, None])
def test_an_unknown_integrator_is_refused_naming_the_choices(make, bad):
    with pytest.raises(ValueError, match=r"integrator must be one of \('rk4', 'semi_implicit'\)"):
        make(bad)


def test_each_integrator_has_its_own_dt_range():
    assert INTEGRATORS == ("rk4", "semi_implicit")
    assert validate_dt(DT_MAX) == DT_MAX
    with pytest.raises(ValueError, match=r"dt = 0.0005 is outside .* for the rk4 integrator"):
        validate_dt(5e-4)
    for dt in (*QUALIFYING_DTS, DT_MAX_SEMI_IMPLICIT):
        assert validate_dt(dt, "semi_implicit") == dt
        assert BipedBatch(NOMINAL, dt=dt, integrator="semi_implicit").dt == dt
    for bad in (1.01 * DT_MAX_SEMI_IMPLICIT, 0.0):
        with pytest.raises(ValueError, match="dt = .* semi_implicit integrator"):
            BipedBatch(NOMINAL, dt=bad, integrator="semi_implicit")
    with pytest.raises(ValueError, match="dt must be a finite number"):
        BipedBatch(NOMINAL, dt=math.nan, integrator="semi_implicit")


def test_a_snapshot_records_its_integrator_and_restores_only_into_the_same():
    rk, si = BipedBatch(NOMINAL, dt=2e-4), BipedBatch(NOMINAL, dt=2e-4, integrator="semi_implicit")
    si.step(2000)
    snapshot = si.get_state()
    assert snapshot["integrator"] == "semi_implicit"
    with pytest.raises(ValueError, match="integrator = 'semi_implicit' differs from this batch's 'rk4'"):
        rk.set_state(snapshot)
    pair_si = PairBatch([NOMINAL, NOMINAL], Flat(), integrator="semi_implicit")
    pair_si.advance(200)
    with pytest.raises(ValueError, match="integrator"):
        PairBatch([NOMINAL, NOMINAL], Flat()).set_state(pair_si.get_state())
    again = BipedBatch(NOMINAL, dt=2e-4, integrator="semi_implicit")
    again.set_state(snapshot)
    si.step(500)
    again.step(500)
    assert np.array_equal(si.state, again.state) and np.array_equal(si.aux, again.aux)


def _mass_matrix(q, body):
    """The 6x6 mass matrix of docs/model.md at q = (X, Y, aR, bR, aL, bL), from numpy."""
    m1, m2, l1, l2 = body.thigh_mass, body.shank_mass, body.thigh_length, body.shank_length
    KA, KB = l1 * (0.5 * m1 + m2), 0.5 * m2 * l2
    JA, JB, KC = m1 * l1 * l1 / 3.0 + m2 * l1 * l1, m2 * l2 * l2 / 3.0, 0.5 * m2 * l1 * l2
    M = np.zeros((6, 6))
    M[0, 0] = M[1, 1] = body.total_mass
    for a, b in ((2, 3), (4, 5)):
        G = np.array([[-KA * np.sin(q[a]), -KB * np.sin(q[b])], [-KA * np.cos(q[a]), -KB * np.cos(q[b])]])
        M[0:2, [a, b]] = G
        M[[a, b], 0:2] = G.T
        M[a, a], M[b, b] = JA, JB
        M[a, b] = M[b, a] = KC * np.cos(q[a] - q[b])
    return M, (KA, KB, JA, JB, KC)


def _damping_matrix(q, l1, l2, cx, cy, ck):
    """Sum of b J^T J over the dampers: ankles (x, y), knees (thigh - shank rate)."""
    C = np.zeros((6, 6))
    for side, (a, b) in enumerate(((2, 3), (4, 5))):
        jx = np.zeros(6)
        jy = np.zeros(6)
        jx[0], jx[a], jx[b] = 1.0, -l1 * np.sin(q[a]), -l2 * np.sin(q[b])
        jy[1], jy[a], jy[b] = 1.0, -l1 * np.cos(q[a]), -l2 * np.cos(q[b])
        jk = np.zeros(6)
        jk[a], jk[b] = 1.0, -1.0
        C += cx[side] * np.outer(jx, jx) + cy[side] * np.outer(jy, jy) + ck[side] * np.outer(jk, jk)
    return C


@pytest.mark.parametrize("seed", range(4))
def test_the_implicit_solve_is_the_solve_of_m_plus_dt_c(seed):
    rng = np.random.default_rng(seed)
    body = NOMINAL.body
    q = np.concatenate([[0.3, 1.0], rng.uniform(0.9, 2.2, 4)])
    r = rng.normal(0.0, 300.0, 6)
    cx, cy, ck = rng.uniform(0, 1000, 2), rng.uniform(0, 1000, 2) * (seed % 2), rng.uniform(10, 1010, 2)
    dt = 1e-3
    M, (KA, KB, JA, JB, KC) = _mass_matrix(q, body)
    l1, l2 = body.thigh_length, body.shank_length
    trig = tuple(f(q[i]) for i in (2, 3, 4, 5) for f in (np.sin, np.cos))
    got = kernel._implicit_solve(body.total_mass, KA, KB, JA, JB, KC, l1, l2, dt, cx[0], cy[0], ck[0],
                                 cx[1], cy[1], ck[1], *r, trig)
    want = np.linalg.solve(M + dt * _damping_matrix(q, l1, l2, cx, cy, ck), r)
    np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-10 * np.abs(want).max())
    plain = kernel._implicit_solve(body.total_mass, KA, KB, JA, JB, KC, l1, l2, dt, *([0.0] * 6), *r, trig)
    np.testing.assert_allclose(plain, np.linalg.solve(M, r), rtol=1e-10, atol=1e-10)


def _gait(run):
    """Period (s), stride length (m) and speed over the same whole strides (m/s): the
    speed of a fixed time window would depend on the gait phase at its ends."""
    m = run.metrics()
    assert not run.fell and not run.diverged and m.n_strides >= 6
    return np.array([m.period, m.stride_length, m.stride_length / m.period])


def test_the_semi_implicit_gait_is_within_half_a_percent_of_the_rk4_reference():
    """20 s on flat ground, figures over the last 10 s; the reference is RK4 at 5e-5 s."""
    reference = _gait(simulate(NOMINAL, Flat(), duration=20.0, dt=5e-5))
    for dt in QUALIFYING_DTS:
        coarse = _gait(simulate(NOMINAL, Flat(), duration=20.0, dt=dt, integrator="semi_implicit"))
        half = _gait(simulate(NOMINAL, Flat(), duration=20.0, dt=dt / 2, integrator="semi_implicit"))
        assert np.all(np.abs(coarse / reference - 1.0) < 0.005), (dt, coarse / reference - 1.0)
        assert np.all(np.abs(coarse / half - 1.0) < 0.005), (dt, coarse / half - 1.0)
