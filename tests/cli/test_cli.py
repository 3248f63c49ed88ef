"""`taga-envs simulate`: the JSON of design.md, the plot, and errors on stderr."""

from __future__ import annotations

import json
from pathlib import Path

from taga_envs.cli import main

DESIGN_FIELDS = {"fell", "fall_time", "diverged", "period", "stride_length", "speed",
                 "double_support", "distance", "realtime_factor"}


def test_simulate_json_has_every_design_field(capsys):
    assert main(["simulate", "--duration", "6", "--params", "corrected1991", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == DESIGN_FIELDS
    assert out["fell"] is False and out["fall_time"] is None and out["diverged"] is False
    assert 1.0 < out["period"] < 1.2
    assert out["distance"] > 5.0
    assert out["realtime_factor"] > 0


def test_simulate_reports_a_fall_and_its_time(capsys):
    assert main(["simulate", "--duration", "6", "--push", "1500:0.2@2", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["fell"] is True and 2.0 < out["fall_time"] < 6.0


def test_simulate_plot_writes_a_png(tmp_path, capsys):
    path = tmp_path / "walk.png"
    assert main(["simulate", "--duration", "4", "--terrain", "slope:0.05@1", "--plot", str(path)]) == 0
    assert path.stat().st_size > 10_000
    assert "plot" in capsys.readouterr().out


def test_simulate_gif_writes_an_animation(tmp_path):
    import imageio.v3 as iio

    path = tmp_path / "walk.gif"
    assert main(["simulate", "--duration", "2", "--gif", str(path)]) == 0
    frames = iio.imread(path, index=None)
    assert frames.shape[0] >= 40 and frames.shape[1:3] == (400, 600)


def test_simulate_creates_the_missing_folders_of_plot_and_gif(tmp_path, monkeypatch, capsys):
    """The README's demo writes ``out/walk.png`` in a fresh clone, where ``out/`` (git-ignored)
    does not exist yet."""
    monkeypatch.chdir(tmp_path)
    assert main(["simulate", "--duration", "1", "--plot", "out/walk.png", "--gif", "out/gif/walk.gif"]) == 0
    assert (tmp_path / "out" / "walk.png").stat().st_size > 10_000
    assert (tmp_path / "out" / "gif" / "walk.gif").stat().st_size > 10_000
    out = capsys.readouterr().out
    assert "plot: out/walk.png" in out and "gif: out/gif/walk.gif" in out


def test_bad_input_exits_2_with_the_field_on_stderr(capsys):
    assert main(["simulate", "--dt", "0.01"]) == 2
    assert "dt" in capsys.readouterr().err
    assert main(["simulate", "--terrain", "slope:9"]) == 2
    assert "Slope.grade" in capsys.readouterr().err
    assert main(["simulate", "--push", "abc"]) == 2
    assert "FX:DUR@T0" in capsys.readouterr().err
    assert main(["simulate", "--params", "fast"]) == 2
    assert "params" in capsys.readouterr().err


def test_config_errors_of_every_agents_command_are_one_line_naming_the_key(tmp_path, capsys):
    """A duplicate key (PyYAML's own text spans four lines), a wrong type where a preset name
    belongs, a curriculum's window beyond what the code holds: one line each, the key named."""
    dup = tmp_path / "dup.yaml"
    dup.write_text("name: a\nname: b\n")
    for command in ("train", "bench"):  # sweep reads its YAML so too, once Ray is there
        assert main([command, "--config", str(dup)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "duplicate key 'name' at line 2, column 1" in err, err
    bad = tmp_path / "bad.yaml"
    bad.write_text("base: " + str(Path(__file__).parents[1] / "data" / "tiny_pair.yaml") + "\n"
                   "env: {params: [1]}\n")
    assert main(["train", "--config", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "env.params: must be one of ('nominal', 'corrected1991', 'claim')" in err
    curriculum = tmp_path / "huge.yaml"
    curriculum.write_text("window: 9223372036854775808\nadvance_threshold: 0.8\nfallback_threshold: 0.2\n"
                          "levels: [{name: flat, terrain: flat}]\n")
    bad.write_text(f"base: {Path(__file__).parents[2] / 'configs' / 'train' / 'tiny_biped.yaml'}\n"
                   f"curriculum: {curriculum}\n")
    assert main(["train", "--config", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "window: 9223372036854775808 is outside the allowed range [1, 1000000]" \
        in err


def test_reproduce_command_writes_the_figure(tmp_path, capsys):
    assert main(["reproduce", "fig8", "--out", str(tmp_path), "--quick"]) == 0
    assert (tmp_path / "fig8.png").stat().st_size > 10_000
    assert "fig8.png" in capsys.readouterr().out
    assert main(["reproduce", "fig6", "--out", str(tmp_path)]) == 2


def test_train_and_evaluate_commands_run_a_tiny_config(tmp_path):
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    config = root / "configs" / "train" / "tiny_biped.yaml"
    assert main(["train", "--config", str(config), "--out-dir", str(tmp_path)]) == 0
    runs = [p for p in tmp_path.iterdir() if (p / "model.zip").exists()]
    assert len(runs) == 1 and (runs[0] / "config.yaml").exists()
    assert main(["evaluate", str(runs[0]), "--episodes", "1"]) == 0
    assert main(["train", "--config", str(tmp_path / "missing.yaml")]) == 2


def test_ray_commands_without_the_extra_name_it(tmp_path, monkeypatch, capsys):
    import sys

    from taga_envs.cli import main

    monkeypatch.setitem(sys.modules, "ray", None)  # as in a virtualenv without the extra
    assert main(["sweep", "--config", "configs/sweep/tiny.yaml", "--out-dir", str(tmp_path)]) == 2
    assert main(["reproduce", "fig4", "--quick", "--ray", "local", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all('pip install "taga_envs[ray]"' in line for line in err)
