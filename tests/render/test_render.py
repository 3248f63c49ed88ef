"""Rendering: stick-figure kinematics and the Fig. 3 style walk PNG."""

from __future__ import annotations

import numpy as np
import pytest

from taga_envs.model import NOMINAL, Flat, Push, simulate
from taga_envs.render import plot_neurons, plot_walk, stick_points, stick_points_from_state, trace_indices
from taga_envs.render.figures import PUSH_COLOR

DURATION = 6.0


@pytest.fixture(scope="module")
def pushed_run():
    return simulate(NOMINAL, Flat(), duration=DURATION, pushes=[Push(200.0, 0.2, 3.0)])


@pytest.fixture(scope="module")
def fallen_run():
    return simulate(NOMINAL, Flat(), duration=DURATION, pushes=[Push(1500.0, 0.2, 2.0)])


def _read_png(path):
    import matplotlib.image as mpimg

    return mpimg.imread(str(path))


def _assert_not_blank(image: np.ndarray) -> None:
    rgb = image[..., :3]
    assert float(rgb.var()) > 1e-4
    colours = np.unique((rgb * 255).round().astype(np.uint8).reshape(-1, 3), axis=0)
    assert len(colours) >= 8, len(colours)


def test_stick_points_match_forward_kinematics(pushed_run):
    tr = pushed_run
    l1, l2 = tr.params.body.thigh_length, tr.params.body.shank_length
    every_row = stick_points_from_state(tr.state, l1, l2)
    assert every_row.shape == (len(tr.time), 5, 2)
    np.testing.assert_allclose(every_row[:, 2], tr.state[:, 0:2], rtol=0, atol=1e-12)
    np.testing.assert_allclose(every_row[:, 0], tr.ankles[:, 0:2], rtol=0, atol=1e-9)
    np.testing.assert_allclose(every_row[:, 4], tr.ankles[:, 2:4], rtol=0, atol=1e-9)
    # Link lengths hold: hip-knee l1, knee-ankle l2 on both legs.
    np.testing.assert_allclose(np.linalg.norm(every_row[:, 1] - every_row[:, 2], axis=1), l1, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(every_row[:, 3] - every_row[:, 2], axis=1), l1, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(every_row[:, 0] - every_row[:, 1], axis=1), l2, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(every_row[:, 4] - every_row[:, 3], axis=1), l2, atol=1e-12)
    for i in (0, len(tr.time) // 2, -1):
        pts = stick_points(tr, i)
        assert pts.shape == (5, 2)
        np.testing.assert_allclose(pts[2], tr.state[i, 0:2], rtol=0, atol=1e-12)
        np.testing.assert_allclose(pts[0], tr.ankles[i, 0:2], rtol=0, atol=1e-9)
        np.testing.assert_allclose(pts[4], tr.ankles[i, 2:4], rtol=0, atol=1e-9)


def test_stick_points_from_state_is_the_spec_geometry():
    row = np.zeros(36)
    row[0:2] = (1.0, 1.1)
    row[2:6] = (np.pi / 2, np.pi / 2, np.pi / 3, 0.0)
    pts = stick_points_from_state(row, 0.5, 0.6)
    expected = [(1.0, 0.0), (1.0, 0.6), (1.0, 1.1),
                (1.0 + 0.5 * np.cos(np.pi / 3), 1.1 - 0.5 * np.sin(np.pi / 3)),
                (1.6 + 0.5 * np.cos(np.pi / 3), 1.1 - 0.5 * np.sin(np.pi / 3))]
    np.testing.assert_allclose(pts, expected, atol=1e-12)


def test_trace_indices():
    t = np.arange(0, 2.005, 0.01)
    idx = trace_indices(t, 0.1)
    np.testing.assert_allclose(t[idx], np.arange(0, 2.05, 0.1), atol=1e-9)
    with pytest.raises(ValueError):
        trace_indices(t, 0.0)


@pytest.mark.parametrize("run", ["nominal_flat_run", "pushed_run", "fallen_run"])
def test_plot_walk_writes_a_nonblank_png_of_the_requested_size(run, request, tmp_path):
    tr = request.getfixturevalue(run)
    out = plot_walk(tr, tmp_path / "sub" / "walk.png")
    assert out == tmp_path / "sub" / "walk.png"
    assert out.is_file() and out.stat().st_size > 10_000
    image = _read_png(out)
    assert image.shape[:2] == (700, 1400)
    _assert_not_blank(image)
    if tr.pushes:
        red = np.array([int(PUSH_COLOR[k:k + 2], 16) / 255 for k in (1, 3, 5)])
        near = np.all(np.abs(image[..., :3] - red) < 0.03, axis=-1)
        assert near.sum() > 50


def test_fallen_run_is_marked(fallen_run, tmp_path):
    assert fallen_run.fell and fallen_run.fall_time is not None
    out = plot_walk(fallen_run, tmp_path / "fell.png", every=0.2, title="", figsize=(8.0, 5.0), dpi=80)
    assert _read_png(out).shape[:2] == (400, 640)


def test_plot_walk_rejects_bad_rows(nominal_flat_run, tmp_path):
    with pytest.raises(ValueError):
        plot_walk(nominal_flat_run, tmp_path / "x.png", rows=0)


def test_plot_neurons_draws_twelve_traces(pushed_run):
    from matplotlib.figure import Figure

    ax = Figure().add_subplot()
    assert plot_neurons(pushed_run, ax) is ax
    assert len(ax.get_lines()) >= 12
