"""Analyses: push phase transition curves, pulse phase response and the two-biped map,
slope limits, the u0 sweep (walk / run). Small resolutions; figures from docs/model.md
and measured values of ``CORRECTED_1991``."""

from __future__ import annotations

import numpy as np
import pytest

from taga_envs.analysis.limits import grade_table, slope_limits
from taga_envs.analysis.phase import wrap_phase
from taga_envs.analysis.prc import (
    Pulse,
    pair_map,
    pair_stability,
    periodic_interpolator,
    pulse_phase_response,
    run_pulsed,
    simulate_pair,
)
from taga_envs.analysis.ptc import circular_mean, phase_advances, phase_transition_curve
from taga_envs.analysis.walkrun import u0_sweep
from taga_envs.model import CORRECTED_1991

PHASES = np.arange(20) / 20


# --------------------------------------------------------------------------- helpers

def test_wrap_and_circular_mean():
    assert wrap_phase(0.5, include_upper=True) == pytest.approx(0.5)
    assert wrap_phase(-0.5, include_upper=True) == pytest.approx(0.5)
    assert wrap_phase(0.5) == pytest.approx(-0.5) and wrap_phase(-0.5) == pytest.approx(-0.5)
    assert wrap_phase(0.75) == pytest.approx(-0.25)
    assert wrap_phase(1.1) == pytest.approx(0.1)
    assert circular_mean(np.array([0.49, -0.49])) == pytest.approx(0.5, abs=1e-9)
    assert np.isnan(circular_mean(np.zeros(0)))


def test_phase_advances_from_shifted_touchdowns():
    T = 1.1
    ref = 0.3 + T * np.arange(30)
    pert = np.concatenate([ref[:10], ref[10:] - 0.05 * T])  # touchdowns 5 % of a cycle early
    adv = phase_advances(ref, pert, T, after=ref[9] + 0.01)
    assert len(adv) == 20
    np.testing.assert_allclose(adv, 0.05, atol=1e-12)
    late = phase_advances(ref, ref + 0.6 * T, T, after=0.0)  # 0.6 late = 0.4 early
    np.testing.assert_allclose(late, 0.4, atol=1e-12)


# --------------------------------------------------------------------------- PTC

@pytest.fixture(scope="module")
def ptc200():
    return phase_transition_curve(CORRECTED_1991, force=200.0, duration=0.2, phases=np.arange(5) / 5,
                                  settle=8.0, after=6.0)


def test_ptc_200n_stays_near_identity_where_it_recovers(ptc200):
    """The seed: a 200 N push delays the new phase slightly at every old phase. With
    CORRECTED_1991 it is a slight *advance* (+0.01 .. +0.06) where the biped recovers,
    and it falls at old phases 0.2 and 0.8 (8 of 20 phases fall at full resolution)."""
    r = ptc200
    assert r.period == pytest.approx(1.098, rel=0.01)
    assert r.old_phase.shape == r.shift.shape == r.fell.shape == (5,)
    live = ~r.fell
    assert live.sum() >= 3
    assert np.all(np.abs(r.new_phase[live] - r.old_phase[live]) <= 0.15)
    assert np.all(r.converged[live])
    assert np.all(r.shift[live] > 0.0)  # advanced, not delayed (contradicts the seed)
    assert np.all(np.isnan(r.shift[r.fell]))
    assert len(r.double_support) == 2
    assert r.double_support[0][0] < 0.1 and 0.45 < r.double_support[1][0] < 0.6


def test_ptc_rejects_bad_phases():
    with pytest.raises(ValueError):
        phase_transition_curve(CORRECTED_1991, phases=[0.2, 1.0])


# --------------------------------------------------------------------------- PRC

def test_pulse_prc_signs_for_corrected_1991():
    """Inhibiting the right hip flexor does nothing at right touchdown (the flexor is
    silent then), delays the step in mid right stance, advances it before right swing."""
    r = pulse_phase_response(CORRECTED_1991, neuron=0, amplitude=-1.5, duration=0.05,
                             phases=[0.0, 0.3, 0.8], settle=6.0, after=5.0)
    assert not r.fell.any()
    assert abs(r.shift[0]) < 0.003
    assert r.shift[1] < -0.004
    assert r.shift[2] > 0.02


def test_run_pulsed_without_pulses_matches_itself_and_pulses_shift():
    runs = run_pulsed(CORRECTED_1991, [[], [Pulse(0, -1.5, 3.3, 0.05)], []], duration=6.0)
    np.testing.assert_array_equal(runs.right_touchdowns[0], runs.right_touchdowns[2])
    assert not np.array_equal(runs.right_touchdowns[0], runs.right_touchdowns[1])
    assert runs.hip_x.shape == (len(runs.times), 3)
    assert not runs.fell.any()
    with pytest.raises(ValueError):
        Pulse(12, 1.0, 0.0, 0.1)


def test_coupled_pair_closes_a_phase_difference_of_0_3():
    """Spec section 7 workshop run: same-side inhibitory pulses, bipeds 0.3 apart: the
    difference falls toward ~0.1 within ~10 s (then creeps; in phase is not reached)."""
    r = simulate_pair(CORRECTED_1991, (0.3,), neuron="both", amplitude=-1.5, duration=0.05, total=12.0,
                      settle=6.0)
    d = r.difference[0]
    assert not r.fell.any() and len(d) >= 8
    assert abs(d[0] - 0.3) < 0.06
    assert 0.05 < d[-1] < 0.16
    assert np.all(np.diff(r.times[0]) > 0.9)


def test_pair_stability_on_synthetic_prcs():
    # P = -a sin(2 pi phi): G(d) = -2a sin(2 pi d); in phase stable, anti-phase unstable.
    a = 0.02
    eq = pair_stability((PHASES, -a * np.sin(2 * np.pi * PHASES)))
    assert [round(d, 6) for d, _ in eq] == [0.0, 0.5]
    assert [s for _, s in eq] == [True, False]
    # The opposite sign swaps them.
    assert [s for _, s in pair_stability((PHASES, a * np.sin(2 * np.pi * PHASES)))] == [False, True]
    # P = a sin(4 pi phi): G = 2a sin(4 pi d): 0 and 1/2 unstable, 1/4 and 3/4 stable.
    eq = pair_stability((PHASES, a * np.sin(4 * np.pi * PHASES)))
    np.testing.assert_allclose([d for d, _ in eq], [0.0, 0.25, 0.5, 0.75], atol=2e-3)
    assert [s for _, s in eq] == [False, True, False, True]
    # Overshoot: F'(0) = 1 - 4 pi a < -1 makes the in-phase fixed point unstable.
    assert pair_stability((PHASES, -0.2 * np.sin(2 * np.pi * PHASES)))[0] == (0.0, False)


def test_pair_map_slopes_noise_floor_and_arrays():
    a = 0.02
    m = pair_map((PHASES, -a * np.sin(2 * np.pi * PHASES)))
    assert m.d.shape == m.p_d.shape == m.p_1md.shape == m.change.shape == m.next_d.shape
    np.testing.assert_allclose(m.change, m.p_d - m.p_1md)
    np.testing.assert_allclose(m.next_d, m.d + m.change)
    slopes = {round(e.phase_difference, 3): e.slope for e in m.equilibria}
    assert slopes[0.0] == pytest.approx(1 - 4 * np.pi * a, abs=0.02)
    assert slopes[0.5] == pytest.approx(1 + 4 * np.pi * a, abs=0.02)
    # A PRC flat up to measurement noise (below the floor) near in-phase: one neutral point, not many.
    rng = np.random.default_rng(0)
    # (-0.5, 0.5], the PTC's wrap, which this PRC was drawn with (it decides the 0.2 / 0.8 edge).
    near = np.abs(wrap_phase(PHASES, include_upper=True)) < 0.2
    flat_near_zero = np.where(near, 5e-4 * rng.standard_normal(20), -a * np.sin(2 * np.pi * PHASES))
    eq = pair_map((PHASES, flat_near_zero)).equilibria
    near_zero = [e for e in eq if abs(wrap_phase(e.phase_difference, include_upper=True)) < 0.25]
    assert len(near_zero) == 1 and near_zero[0].phase_difference == 0.0


def test_periodic_interpolator_passes_through_samples():
    y = np.cos(2 * np.pi * PHASES)
    f, df = periodic_interpolator(PHASES, y)
    np.testing.assert_allclose(f(PHASES), y, atol=1e-12)
    assert f(1.0 + 0.123) == pytest.approx(float(f(0.123)))
    assert df(0.25) == pytest.approx(-2 * np.pi, rel=0.05)
    with pytest.raises(ValueError):
        periodic_interpolator(PHASES[:2], y[:2])


# --------------------------------------------------------------------------- slopes

def test_slope_limits_bracket_zero_and_flat_walks():
    r = slope_limits(CORRECTED_1991, -0.3, 0.2, iterations=2, per_iteration=1, duration=12.0)
    up, down = r
    assert r.flat_walked
    assert -0.3 < down < 0.0 < up < 0.2
    assert r.uphill_failed > up and r.downhill_failed < down
    table = grade_table(r)
    assert table.shape == (7, 2)
    assert table[:, 1][table[:, 0] == 0.0][0] == 1.0
    with pytest.raises(ValueError):
        slope_limits(CORRECTED_1991, 0.1, 0.2)


# --------------------------------------------------------------------------- u0 sweep

def test_u0_sweep_speeds_rise_in_the_walk_range():
    r = u0_sweep(CORRECTED_1991, (4.5, 5.0, 5.5, 6.0), hold=6.0)
    up = r.branch("up")
    down = r.branch("down")
    assert [s.u0 for s in up] == [4.5, 5.0, 5.5, 6.0]
    assert [s.u0 for s in down] == [5.5, 5.0, 4.5]
    assert all(s.gait == "walk" for s in r.segments)
    speeds = [s.speed for s in up]
    assert all(b > a for a, b in zip(speeds, speeds[1:], strict=False)), speeds
    assert speeds[0] == pytest.approx(1.40, abs=0.05) and speeds[-1] == pytest.approx(1.57, abs=0.05)
    assert all(s.flight == 0.0 and 0.05 < s.double_support < 0.2 for s in r.segments)
    assert r.time["up"].shape == r.hip_x["up"].shape == r.u0["up"].shape
    assert np.all(np.diff(r.time["down"]) > 0)


def test_u0_sweep_finds_running_at_high_drive():
    r = u0_sweep(CORRECTED_1991, (6.0, 7.5), hold=8.0, down=False)
    walk, run = r.segments
    assert walk.gait == "walk" and run.gait == "run"
    assert run.flight > r.flight_min and run.double_support < 0.01
    assert run.speed > walk.speed
    assert r.transition("up", "run") == 7.5
    with pytest.raises(ValueError):
        u0_sweep(CORRECTED_1991, (6.0, 5.0))


def test_pulse_map_equilibria_and_classes_from_run_outcomes():
    """``analysis.pulsemap``: settled ends cluster into stable equilibria, neighbouring
    starts ending apart mark an unstable one, and 0 / 0.5 are added as unstable by symmetry."""
    from taga_envs.analysis.pulsemap import classify, equilibria

    starts = np.array([0.1, 0.3, 0.45, 0.5])
    ok, none = np.ones(4, bool), np.zeros(4, bool)
    eqs = equilibria(starts, np.array([0.001, -0.002, 0.49, -0.498]), ok, none)
    assert [(e["phase_difference"], e["stable"]) for e in eqs] == [(-0.0005, True), (0.375, False),
                                                                  (0.496, True)]
    assert eqs[-1]["basin"] == [0.45, 0.5] and classify(eqs, ok, none) == "in- and anti-phase"
    only = equilibria(starts, np.zeros(4), ok, none)
    assert [(e["phase_difference"], e["stable"]) for e in only] == [(0.0, True), (-0.5, False)]
    assert classify(only, ok, none) == "in-phase only"
    assert classify(only, ok, np.array([False, True, False, False])) == "fall"
    assert classify(only, np.array([True, False, True, True]), none) == "unsettled"
    creep = equilibria(starts, np.array([0.1, 0.11, 0.47, 0.48]), ok, none)
    assert classify(creep, ok, none) == "other" and not any(e["stable"] for e in creep
                                                            if abs(e["phase_difference"]) < 0.05)


class _ChunksHere:
    """A TaskRunner stand-in that cuts the list into 3 chunks and runs them one by one
    here: what Ray tasks do, without Ray (tests/agents/test_ray.py runs the real thing)."""

    def map(self, fn, items):
        items = list(items)
        edges = [len(items) * k // 3 for k in range(4)]
        out = []
        for a, b in zip(edges[:-1], edges[1:], strict=True):
            if b > a:
                out.extend(fn(items[a:b]))
        return out


def _same_arrays(a, b):
    import dataclasses

    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, tuple):
            assert len(x) == len(y), f.name
            assert all(np.array_equal(u, v, equal_nan=True) for u, v in zip(x, y, strict=True)), f.name
        elif isinstance(x, np.ndarray):
            assert np.array_equal(x, y, equal_nan=True), f.name
        else:
            assert x == y or (x != x and y != y), f.name


def test_analyses_cut_into_chunks_give_the_same_numbers_as_one_batch():
    from taga_envs.analysis.limits import grades_walked
    from taga_envs.analysis.prc import pulse_phase_response
    from taga_envs.analysis.ptc import phase_transition_curve
    from taga_envs.model import NOMINAL

    phases = [0.0, 0.2, 0.4, 0.6, 0.8]
    kw = dict(phases=phases, settle=5.0, after=4.0)
    _same_arrays(phase_transition_curve(force=400.0, **kw),
                 phase_transition_curve(force=400.0, tasks=_ChunksHere(), **kw))
    _same_arrays(pulse_phase_response(amplitude=-1.5, duration=0.1, **kw),
                 pulse_phase_response(amplitude=-1.5, duration=0.1, tasks=_ChunksHere(), **kw))
    grades = [0.0, 0.12, -0.2, 0.3, -0.35]
    assert grades_walked(NOMINAL, grades, duration=6.0) == grades_walked(NOMINAL, grades, duration=6.0,
                                                                          tasks=_ChunksHere())
