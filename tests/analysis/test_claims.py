"""NOMINAL (the calibrated set) against the seed paper's claims (docs/model.md)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from taga_envs.analysis import steady, walked
from taga_envs.analysis.prc import pair_stability, pulse_phase_response
from taga_envs.analysis.ptc import phase_transition_curve
from taga_envs.model import NOMINAL, BipedParams, Flat, Irregular, Push, Sinusoid, Slope, simulate_batch

PHASES = np.linspace(0.0, 1.0, 5, endpoint=False)
ROOT = Path(__file__).resolve().parents[2]


def test_nominal_is_the_recorded_calibration():
    record = json.loads((ROOT / "configs" / "calibration" / "nominal.json").read_text())
    assert BipedParams.from_dict(record["params"]) == NOMINAL
    assert record["passed_all"] is True


def test_nominal_walks_steadily_like_a_person(nominal_flat_run):
    m = nominal_flat_run.metrics()
    assert steady(nominal_flat_run) and walked(nominal_flat_run)
    assert m.period_spread < 0.01
    assert 0.9 <= m.period <= 1.3 and 1.0 <= m.speed <= 1.8 and 0.05 <= m.double_support <= 0.25


def _push_starts(flat) -> tuple[np.ndarray, float]:
    period = flat.metrics().period
    td = flat.right_touchdown_times
    t0 = td[td >= 8.0][0]
    return t0 + PHASES * period, period


def test_280_n_push_is_absorbed_at_every_phase_and_840_n_topples_it(nominal_flat_run):
    starts, period = _push_starts(nominal_flat_run)
    pushes = [[Push(280.0, 0.2, float(s))] for s in starts] + [[Push(840.0, 0.2, float(s))] for s in starts]
    runs = simulate_batch([NOMINAL] * len(pushes), [Flat()] * len(pushes), duration=20.0, pushes=pushes)
    for start, run in zip(starts, runs[:5], strict=True):
        assert walked(run), f"280 N at t = {start:.2f} s"
        end_times, durations, _ = run.strides()
        after = end_times > start + 0.2
        # Back to the steady stride within 5 strides after the push.
        assert np.all(np.abs(durations[after][5:] - period) / period < 0.01)
    assert any(run.fell for run in runs[5:]), "a 3x larger push should make it fall"


def test_slopes_and_rough_ground_are_walked(nominal_flat_run):
    terrains = [Slope(0.10), Slope(-0.15), Sinusoid(8.0, 0.16), Irregular(seed=1)]
    runs = simulate_batch([NOMINAL] * len(terrains), terrains, duration=20.0)
    for terrain, run in zip(terrains, runs, strict=True):
        assert walked(run), terrain
    # The stride length changes by itself on the slope (the seed's Fig. 5).
    uphill_stride = runs[0].metrics(start=12.0).stride_length
    assert abs(uphill_stride - nominal_flat_run.metrics().stride_length) > 0.02


def test_weak_push_ptc_stays_near_the_identity():
    result = phase_transition_curve(NOMINAL, force=200.0, phases=PHASES)
    assert not result.fell.any()
    assert np.all(np.abs(result.shift) <= 0.15)


def test_pulse_prc_makes_in_phase_walking_stable():
    prc = pulse_phase_response(NOMINAL, neuron="both", amplitude=-1.5, duration=0.05,
                               phases=np.linspace(0.0, 1.0, 24, endpoint=False))
    equilibria = dict(pair_stability(prc))
    assert equilibria.get(0.0) is True
