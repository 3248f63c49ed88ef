"""Offscreen RGB frames, GIF export and the human viewer (pygame, dummy video driver)."""

from __future__ import annotations

import os

os.environ["SDL_VIDEODRIVER"] = "dummy"
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from taga_envs.model import NOMINAL, Flat, simulate  # noqa: E402
from taga_envs.model.terrain import Hill  # noqa: E402
from taga_envs.render import FRAME_SIZE, HumanViewer, render_frame, write_gif  # noqa: E402
from taga_envs.render.frames import PALETTE, frame_indices  # noqa: E402

L1, L2 = NOMINAL.body.thigh_length, NOMINAL.body.shank_length


@pytest.fixture(scope="module")
def walk():
    return simulate(NOMINAL, Flat(), duration=1.0)


def _standing(x: float = 0.0) -> np.ndarray:
    state = np.zeros(36)
    state[0], state[1] = x, 1.09
    state[2:6] = [1.45, 1.6, 1.75, 1.85]
    return state


def _colour_mask(frame: np.ndarray, colour, tol: int = 12) -> np.ndarray:
    return np.all(np.abs(frame.astype(int) - np.asarray(colour)) <= tol, axis=-1)


def test_frame_shape_dtype_not_blank():
    frame = render_frame(_standing(), Flat(), L1, L2, text="t = 0.00 s")
    assert frame.shape == (*FRAME_SIZE, 3)
    assert frame.dtype == np.uint8
    assert float(frame.var()) > 0
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) >= 20
    assert _colour_mask(frame, PALETTE[0]).sum() > 50  # the hip disc


def test_custom_size_and_terrain():
    frame = render_frame(_standing(4.0), Hill(), L1, L2, size=(120, 200), pixels_per_meter=60.0)
    assert frame.shape == (120, 200, 3)
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) >= 10


def test_biped_moves_with_fixed_camera():
    def centroid(x: float) -> float:
        frame = render_frame(_standing(x), Flat(), L1, L2, camera_x=0.0)
        cols = np.nonzero(_colour_mask(frame, PALETTE[0]))[1]
        assert cols.size > 50
        return float(cols.mean())

    a, b = centroid(0.0), centroid(0.5)
    assert b - a == pytest.approx(0.5 * 150.0, abs=6.0)


def test_camera_follows_first_biped():
    a = render_frame(_standing(0.0), Flat(), L1, L2)
    b = render_frame(_standing(7.0), Flat(), L1, L2)
    body_a, body_b = _colour_mask(a, PALETTE[0]), _colour_mask(b, PALETTE[0])
    assert abs(np.nonzero(body_a)[1].mean() - np.nonzero(body_b)[1].mean()) < 2.0
    assert not np.array_equal(a, b)  # the tick labels differ


def test_two_bipeds_in_two_colours():
    states = np.stack([_standing(0.0), _standing(1.0)])
    frame = render_frame(states, Flat(), L1, L2)
    for colour in PALETTE[:2]:
        assert _colour_mask(frame, colour).sum() > 50
    red = (250, 0, 0)
    custom = render_frame(states, Flat(), L1, L2, colors=[PALETTE[0], red])
    assert _colour_mask(custom, red).sum() > 50
    assert _colour_mask(frame, red).sum() == 0


def test_forces_and_contacts_change_the_image():
    state = _standing()
    forces = np.array([50.0, 600.0, -30.0, 400.0])
    plain = render_frame(state, Flat(), L1, L2, ground_forces=forces)
    arrows = render_frame(state, Flat(), L1, L2, ground_forces=forces, show_forces=True)
    assert np.abs(plain.astype(int) - arrows).sum(axis=-1).astype(bool).sum() > 100
    marked = render_frame(state, Flat(), L1, L2, contacts=np.array([True, True]))
    assert np.abs(plain.astype(int) - marked).sum(axis=-1).astype(bool).sum() > 20


def test_bad_shapes_raise():
    with pytest.raises(ValueError):
        render_frame(np.zeros(3), Flat(), L1, L2)
    with pytest.raises(ValueError):
        render_frame(np.stack([_standing(), _standing()]), Flat(), L1, L2, contacts=np.ones(2, bool))


def test_nonfinite_state_does_not_crash():
    state = _standing()
    state[2] = np.nan
    frame = render_frame(state, Flat(), L1, L2, camera_x=0.0)
    assert frame.shape == (*FRAME_SIZE, 3)


def test_frame_indices():
    time = np.arange(0, 1.0001, 0.01)
    idx = frame_indices(time, 0.04)
    assert len(idx) == 26
    assert idx[0] == 0 and idx[-1] == 100


def test_write_gif_roundtrip(walk, tmp_path):
    import imageio.v3 as iio

    path = write_gif(walk, tmp_path / "sub" / "walk.gif", fps=25, size=(100, 150))
    assert path.exists() and path.suffix == ".gif"
    frames = iio.imread(path, index=None)
    expected = len(frame_indices(walk.time, 1 / 25))
    assert frames.shape[0] == expected == 26
    assert frames.shape[1:3] == (100, 150)
    assert not np.array_equal(frames[0], frames[-1])

    fast = write_gif(walk, tmp_path / "fast.gif", fps=10, every=0.2, size=(60, 90), show_forces=True)
    assert iio.imread(fast, index=None).shape[0] == 6


def test_human_viewer_dummy_driver():
    viewer = HumanViewer()
    frame = render_frame(_standing(), Flat(), L1, L2, size=(80, 120))
    viewer.show(frame, fps=200.0)
    viewer.show(frame, fps=200.0)
    assert viewer.is_open
    viewer.show(render_frame(_standing(), Flat(), L1, L2, size=(60, 90)), fps=0)  # resize
    viewer.close()
    viewer.close()
    assert viewer.closed and not viewer.is_open
    with pytest.raises(ValueError):
        viewer.show(np.zeros((4, 4)), fps=10)
