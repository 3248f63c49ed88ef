"""The kernel's entry point: a step with its probe in one call, probes that change nothing,
workspaces kept with the batch (one per thread), partial and full blocks alike."""

from __future__ import annotations

import numpy as np
import pytest

from taga_envs.model import NOMINAL, BipedBatch, Flat, Irregular, Sinusoid, Slope, dispatch
from taga_envs.model.layout import N_OBS


def _batch(n: int) -> BipedBatch:
    kinds = (Slope(0.05), Sinusoid(4.0, 0.05), Irregular(seed=3, roughness=0.02))
    terrains = [kinds[i % 3] for i in range(n)]
    return BipedBatch([NOMINAL.with_(u0=4.9 + 0.04 * i) for i in range(n)], terrains, dt=2e-4)


@pytest.mark.parametrize("n", [1, 5, 8, 11])
def test_a_step_with_its_probe_is_the_step_then_the_probe(n):
    fused, apart = _batch(n), _batch(n)
    buffer = np.full((N_OBS, n), np.nan)
    for _ in range(40):
        fused.step(37, probe=buffer)
        apart.step(37)
        assert np.array_equal(buffer, apart.probe())
    assert np.array_equal(fused.state, apart.state) and np.array_equal(fused.aux, apart.aux)


def test_a_probe_changes_nothing_the_next_step_sees():
    probed, plain = _batch(9), _batch(9)
    for _ in range(30):
        probed.probe()
        probed.step(53)
        probed.probe()
        plain.step(53)
    assert np.array_equal(probed.state, plain.state) and np.array_equal(probed.aux, plain.aux)


def test_step_probe_of_no_steps_is_a_probe_and_a_bad_buffer_is_refused():
    batch = _batch(3)
    batch.step(100)
    buffer = np.zeros((N_OBS, 3))
    batch.step(0, probe=buffer)
    assert np.array_equal(buffer, batch.probe())
    assert batch.probe(buffer) is buffer
    for bad in (np.zeros((N_OBS, 2)), np.zeros((N_OBS, 3), np.float32), np.zeros((3, N_OBS)).T):
        with pytest.raises(ValueError, match="out must be a C-contiguous float64 array"):
            batch.step(1, probe=bad)


def test_chunked_steps_with_a_probe_match_one_call(monkeypatch):
    from taga_envs.model import batch as batch_module

    monkeypatch.setattr(batch_module, "INTERRUPT_WORK", 70)  # 7 steps per call for 10 bipeds
    chunked, whole = _batch(10), _batch(10)
    a, b = np.zeros((N_OBS, 10)), np.zeros((N_OBS, 10))
    chunked.step_chunked(150, probe=a)
    whole.step(150, probe=b)
    assert np.array_equal(a, b) and np.array_equal(chunked.state, whole.state)


def test_threads_take_a_workspace_each_and_give_the_serial_bits(monkeypatch):
    monkeypatch.setattr(dispatch.config, "NUMBA_NUM_THREADS", 2)
    n = 8 * dispatch.kernel.L
    threaded, serial = BipedBatch(NOMINAL, Flat(), n=n), BipedBatch(NOMINAL, Flat(), n=n)
    threaded.step(200)
    assert len(threaded._workspaces) == 2
    with dispatch.thread_limit(1):
        serial.step(200)
    assert len(serial._workspaces) == 1
    assert np.array_equal(threaded.state, serial.state) and np.array_equal(threaded.aux, serial.aux)


@pytest.mark.parametrize(("integrator", "dt"), [("rk4", 2e-4), ("semi_implicit", 1e-3)])
def test_probes_and_terrain_of_some_lanes_are_those_of_the_whole_batch(integrator, dt):
    kinds = (Slope(0.05), Sinusoid(4.0, 0.05), Irregular(seed=3, roughness=0.02))
    batch = BipedBatch([NOMINAL.with_(u0=4.9 + 0.04 * i) for i in range(13)],
                       [kinds[i % 3] for i in range(13)], dt=dt, integrator=integrator)
    batch.step(int(round(0.6 / dt)))
    lanes = [11, 2, 7]
    assert np.array_equal(batch.probe_lanes(lanes), batch.probe()[:, lanes])
    x = np.linspace(0.0, 9.0, 13 * 4).reshape(13, 4)
    height, slope = batch.terrain_at(x)
    some = batch.terrain_at_lanes(lanes, x[lanes])
    assert np.array_equal(some[0], height[lanes]) and np.array_equal(some[1], slope[lanes])
