"""``reproduce``: every figure is written as a non-blank PNG of the documented size."""

from __future__ import annotations

import numpy as np
import pytest

from taga_envs.render.reproduce import FIGURE_SIZES, FIGURES, pixel_size, reproduce


@pytest.fixture(scope="module")
def all_quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    return out, reproduce("all", out, quick=True, progress=False)


def test_reproduce_all_writes_every_png(all_quick):
    import matplotlib.image as mpimg

    out, paths = all_quick
    assert [p.name for p in paths] == [f"{name}.png" for name in FIGURES]
    for name, path in zip(FIGURES, paths, strict=True):
        assert path.parent == out and path.is_file() and path.stat().st_size > 10_000, name
        image = mpimg.imread(str(path))
        width, height = pixel_size(name)
        assert image.shape[:2] == (height, width), name
        rgb = image[::3, ::3, :3]
        assert float(rgb.var()) > 1e-3, name
        assert len(np.unique((rgb * 255).round().astype(np.uint8).reshape(-1, 3), axis=0)) > 50, name


def test_figure_names_and_sizes():
    assert FIGURES == ("fig3", "fig4", "fig5", "fig7", "fig8", "walkrun")
    assert set(FIGURE_SIZES) == set(FIGURES)


def test_reproduce_rejects_unknown_figure(tmp_path):
    with pytest.raises(ValueError, match="fig3"):
        reproduce("fig6", tmp_path)
    with pytest.raises(ValueError):
        reproduce("fig3", tmp_path, params="nominal")  # type: ignore[arg-type]
    assert not any(tmp_path.iterdir())


def test_fig4_writes_its_numbers_beside_the_png(tmp_path):
    import json

    from taga_envs.render.reproduce import reproduce

    reproduce("fig4", tmp_path, quick=True)
    numbers = json.loads((tmp_path / "fig4.json").read_text())
    assert [c["force"] for c in numbers["curves"]] == [200.0, 280.0]
    for curve in numbers["curves"]:
        assert len(curve["shift"]) == len(curve["old_phase"]) == len(curve["fell"]) == 5
        assert all((s is None) == f for s, f in zip(curve["shift"], curve["fell"], strict=True))
