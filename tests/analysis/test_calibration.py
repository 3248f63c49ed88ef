"""The calibration: gait tests (``walked``, ``steady``, ``phase_at``), the claim suite's
parameter mapping, and ``scripts/calibrate.py`` in ``--smoke`` mode (files, resume)."""

from __future__ import annotations

import json
import pickle
from dataclasses import replace

import numpy as np
import pytest

from taga_envs.analysis.claims import (
    CLAIMS,
    LOWER,
    PARAM_NAMES,
    UPPER,
    params_from_vector,
    to_normalized,
    to_physical,
)
from taga_envs.analysis.gait import phase_at, steady, steady_period, walked
from taga_envs.model import CORRECTED_1991, Flat, Push, simulate_batch


@pytest.fixture(scope="module")
def runs(corrected_flat_run):
    """A normal 20 s flat walk (the session's), one knocked over by a 2000 N push at 4 s,
    a 4 s start."""
    fallen = simulate_batch([CORRECTED_1991], [Flat()], duration=14.0, pushes=[[Push(2000.0, 0.2, 4.0)]],
                            record_interval=0.05)[0]
    short = simulate_batch([CORRECTED_1991], [Flat()], duration=4.0, record_interval=0.05)[0]
    return {"normal": corrected_flat_run, "fallen": fallen, "short": short}


def _standing(tr):
    """``tr`` edited to stop at t = 8 s and stand there: hip x frozen, no more steps."""
    state = tr.state.copy()
    stop = int(np.searchsorted(tr.time, 8.0))
    state[stop:, 0] = state[stop, 0]
    keep_r = tr.right_touchdown_times <= 8.0
    keep_l = tr.left_touchdown_times <= 8.0
    return replace(tr, state=state, right_touchdown_times=tr.right_touchdown_times[keep_r],
                   right_touchdown_x=tr.right_touchdown_x[keep_r],
                   left_touchdown_times=tr.left_touchdown_times[keep_l],
                   left_touchdown_x=tr.left_touchdown_x[keep_l])


def test_walked_normal_run(runs):
    assert walked(runs["normal"])


def test_fallen_run_has_not_walked(runs):
    assert runs["fallen"].fell
    assert not walked(runs["fallen"])


def test_standing_run_has_not_walked(runs):
    standing = _standing(runs["normal"])
    assert not standing.fell
    assert not walked(standing)
    # still moving forward but no longer stepping is not walking either
    no_steps = replace(runs["normal"], right_touchdown_times=runs["normal"].right_touchdown_times[:3])
    assert not walked(no_steps)


def test_walked_speed_threshold(runs):
    assert not walked(runs["normal"], min_speed=5.0)
    assert not walked(runs["normal"], last=100.0)  # window longer than the run


def test_steady(runs):
    assert steady(runs["normal"])
    assert not steady(runs["fallen"])
    assert not steady(_standing(runs["normal"]))  # strides stopped long before the end
    assert not steady(runs["short"])  # from the initial condition: too few strides
    tr = runs["normal"]
    td = tr.right_touchdown_times.copy()
    td[-2] += 0.03  # one stride 3 % longer, the next 3 % shorter
    assert not steady(replace(tr, right_touchdown_times=td))
    assert steady(replace(tr, right_touchdown_times=td), tol=0.1)


def test_phase_at(runs):
    tr = runs["normal"]
    period = steady_period(tr)
    assert period == pytest.approx(1.098, rel=0.01)
    td = tr.right_touchdown_times[-3]
    assert phase_at(tr, td) == pytest.approx(0.0, abs=1e-9)
    assert phase_at(tr, td + 0.25 * period, period=period) == pytest.approx(0.25, abs=1e-9)
    assert phase_at(tr, td + 0.5 * period) == pytest.approx(0.5, abs=0.01)
    with pytest.raises(ValueError):
        phase_at(tr, 0.0)


def test_parameter_mapping():
    x = (LOWER + UPPER) / 2
    assert np.allclose(to_physical(to_normalized(x)), x)
    assert np.allclose(to_physical(np.full(11, 2.0)), UPPER)  # clipped to the box
    p = params_from_vector([73.5, 52.2, 5.74] + [1.0] * 8)
    assert p == CORRECTED_1991
    p = params_from_vector([80.0, 60.0, 5.5, 2.0, 1, 1, 1, 1, 1, 1, 0.5])
    assert (p.torque.ankle_flexor, p.torque.ankle_extensor, p.u0) == (80.0, 60.0, 5.5)
    assert p.feedback.a1 == 3.0 and p.feedback.a8 == 0.75
    assert p.torque.hip_extensor == CORRECTED_1991.torque.hip_extensor
    assert len(PARAM_NAMES) == 11


def test_calibrate_smoke_writes_files_and_resumes(tmp_path, load_script):
    script = load_script("calibrate")
    out = tmp_path / "calib"
    best = script.main(["--smoke", "--generations", "1", "--out", str(out), "--quiet"])
    log = (out / "log.jsonl").read_text().splitlines()
    assert len(log) == 1
    saved = json.loads((out / "best.json").read_text())
    assert saved["score"] == pytest.approx(best["score"])
    assert set(saved["claims"]) == set(CLAIMS)
    assert all(isinstance(c["passed"], bool) for c in saved["claims"].values())
    assert set(saved["vector"]) == set(PARAM_NAMES)
    assert saved["params"]["u0"] == pytest.approx(saved["vector"]["u0"])

    script.main(["--smoke", "--resume", "--out", str(out), "--quiet"])  # up to the default 2
    log = [json.loads(line) for line in (out / "log.jsonl").read_text().splitlines()]
    assert [r["generation"] for r in log] == [1, 2]
    with open(out / "state.pkl", "rb") as fh:
        assert pickle.load(fh)["generation"] == 2

    # resuming gives the same generations as one uninterrupted run
    fresh = tmp_path / "fresh"
    script.main(["--smoke", "--out", str(fresh), "--quiet"])
    log_fresh = [json.loads(line) for line in (fresh / "log.jsonl").read_text().splitlines()]
    assert [r["score_best"] for r in log_fresh] == pytest.approx([r["score_best"] for r in log])


def test_a_population_in_chunks_scores_the_same_bits_as_in_one_batch():
    """What ``calibrate.py --ray`` relies on: members evaluated in separate chunks (as Ray
    tasks do) get the same scores, claims and gaits as in one batch."""
    from taga_envs.analysis.claims import SMOKE, _evaluate_chunk, evaluate

    rng = np.random.default_rng(4)
    xs = [to_physical(np.clip(to_normalized(np.array([73.5, 52.2, 5.74] + [1.0] * 8))
                              + rng.normal(0.0, 0.05, 11), 0.0, 1.0)) for _ in range(3)]
    whole, stats = evaluate(xs, SMOKE)
    parts = _evaluate_chunk(xs[:1], SMOKE) + _evaluate_chunk(xs[1:], SMOKE)
    assert [ev.score for ev, _ in parts] == [ev.score for ev in whole]
    assert [ev.claims for ev, _ in parts] == [ev.claims for ev in whole]
    assert [ev.gait for ev, _ in parts] == [ev.gait for ev in whole]
    assert sum(share["n_bipeds"] for _, share in parts) == stats["n_bipeds"]
