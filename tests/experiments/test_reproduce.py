"""``reproduce``: every figure is written as a non-blank PNG of the documented size."""

from __future__ import annotations

import json

import numpy as np
import pytest

from taga_envs.analysis.pulsemap import PULSE_CLASSES
from taga_envs.envs.pair import PULSE_AMPLITUDE, PULSE_DURATION
from taga_envs.experiments.reproduce import EXTRA_FIGURES, FIGURE_SIZES, FIGURES, pixel_size, reproduce


@pytest.fixture(scope="module")
def all_quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    return out, reproduce("all", out, quick=True, progress=False)


@pytest.mark.slow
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
    assert EXTRA_FIGURES == ("fig7map",)
    assert set(FIGURE_SIZES) == set(FIGURES) | set(EXTRA_FIGURES)


@pytest.mark.slow
def test_fig7_json_default_pulse_has_exactly_one_stable_equilibrium_at_zero(all_quick):
    """The pair env's default pulse, NOMINAL (the env's default params), pair runs started
    0.25 and 0.5 cycles apart: both settle in phase, so in-phase is the one stable relation."""
    out, _ = all_quick
    data = json.loads((out / "fig7.json").read_text())
    assert data["pulse"] == {"amplitude": PULSE_AMPLITUDE, "duration": PULSE_DURATION, "target": "both"}
    assert data["params"]["preset"] == "nominal"
    stable = [e for e in data["equilibria"] if e["stable"]]
    assert len(stable) == 1 and abs(stable[0]["phase_difference"]) < 0.01, data["equilibria"]
    assert all(r["settled"] and not r["fell"] for r in data["runs"]) and data["class"] == "in-phase only"
    assert any(abs(r["initial"]) > 0.4 for r in data["runs"]), "one run starts near anti-phase"
    assert {"phase_difference": -0.5, "stable": False, "basin": []} in data["equilibria"]


@pytest.mark.slow
def test_fig7map_quick_writes_png_and_json(tmp_path):
    import matplotlib.image as mpimg

    (path,) = reproduce("fig7map", tmp_path, quick=True)
    assert path == tmp_path / "fig7map.png"
    width, height = pixel_size("fig7map")
    assert mpimg.imread(str(path)).shape[:2] == (height, width)
    data = json.loads((tmp_path / "fig7map.json").read_text())
    default_pulse = {"amplitude": PULSE_AMPLITUDE, "duration": PULSE_DURATION, "target": "both"}
    assert data["default_pulse"] == default_pulse
    assert set(data["maps"]) == {"NOMINAL", "CORRECTED_1991"}
    for name, m in data["maps"].items():
        cells = {(c["amplitude"], c["duration"]): c for c in m["cells"]}
        assert len(cells) == len(m["amplitudes"]) * len(m["durations"]) == 2
        for cell in cells.values():
            assert cell["class"] in PULSE_CLASSES and len(cell["runs"]) == len(m["starts"])
            assert all(isinstance(e["stable"], bool) for e in cell["equilibria"])
        default = cells[(PULSE_AMPLITUDE, PULSE_DURATION)]
        assert default["class"] == "in-phase only", (name, default)
        # The seed's 50 ms pulse: some start ends away from in-phase (the map's point).
        short = cells[(PULSE_AMPLITUDE, 0.05)]
        assert short["class"] != "in-phase only" and any(abs(r["final"]) > 0.05 for r in short["runs"]), short


def test_reproduce_rejects_unknown_figure(tmp_path):
    with pytest.raises(ValueError, match="fig3"):
        reproduce("fig6", tmp_path)
    with pytest.raises(ValueError):
        reproduce("fig3", tmp_path, params="nominal")  # type: ignore[arg-type]
    assert not any(tmp_path.iterdir())


@pytest.mark.slow
def test_fig4_writes_its_numbers_beside_the_png(tmp_path):
    import json

    from taga_envs.experiments.reproduce import reproduce

    reproduce("fig4", tmp_path, quick=True)
    numbers = json.loads((tmp_path / "fig4.json").read_text())
    assert [c["force"] for c in numbers["curves"]] == [200.0, 280.0]
    for curve in numbers["curves"]:
        assert len(curve["shift"]) == len(curve["old_phase"]) == len(curve["fell"]) == 5
        assert all((s is None) == f for s, f in zip(curve["shift"], curve["fell"], strict=True))


@pytest.mark.slow
def test_figures_write_their_numbers_and_two_runs_agree_byte_for_byte(tmp_path):
    import json

    from taga_envs.experiments.reproduce import reproduce

    for name in ("fig3", "fig5", "walkrun"):
        reproduce(name, tmp_path / "a", quick=True)
        numbers = json.loads((tmp_path / "a" / f"{name}.json").read_text())
        assert numbers["figure"] == name
    reproduce("fig3", tmp_path / "b", quick=True)
    assert (tmp_path / "a" / "fig3.json").read_bytes() == (tmp_path / "b" / "fig3.json").read_bytes()
    fig3 = json.loads((tmp_path / "a" / "fig3.json").read_text())
    assert fig3["run"]["right_touchdown_times"] and fig3["push"]["force"] == 280.0
    fig5 = json.loads((tmp_path / "a" / "fig5.json").read_text())
    assert len(fig5["terrains"]) >= 3 and all("fell" in t["run"] for t in fig5["terrains"])


@pytest.mark.slow
def test_fig8_writes_its_numbers_and_two_quick_runs_agree_byte_for_byte(all_quick, tmp_path):
    out, _ = all_quick
    (path,) = reproduce("fig8", tmp_path, quick=True)
    assert path == tmp_path / "fig8.png"
    assert (tmp_path / "fig8.json").read_bytes() == (out / "fig8.json").read_bytes()
    data = json.loads((tmp_path / "fig8.json").read_text())
    assert data["figure"] == "fig8" and data["quick"] is True and data["params"]["preset"] == "corrected1991"
    free, coupled = data["panels"]
    assert (free["contender"], coupled["contender"]) == ("no_coupling", "pulse+eq5")
    assert (free["pulse"], coupled["pulse"]) == (False, True)
    for panel in (free, coupled):
        assert panel["end_time"] == pytest.approx(data["duration"])
        for td in panel["right_touchdowns"].values():
            times = [t for t, _ in td]
            assert len(times) >= 5 and times == sorted(times)
        pd = panel["phase_difference"]
        assert len(pd["times"]) == len(pd["dphi"]) == len(panel["right_touchdowns"]["biped_0"]) - 1
    # Coupled, the mismatched bipeds stay closer in phase and position than uncoupled.
    assert abs(coupled["phase_difference"]["dphi"][-1]) < abs(free["phase_difference"]["dphi"][-1])
    assert abs(coupled["hip_gap"]["final"]) < abs(free["hip_gap"]["final"])
