"""``taga-envs train`` says what it runs and how far it is; an empty config is refused;
the agent subcommands' usage lines and errors name ``taga-envs <command>``."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest

from agents import ppo
from agents.config import TrainConfig
from taga_envs.cli import main

ROOT = Path(__file__).resolve().parents[2]
TINY = ROOT / "configs" / "train" / "tiny_biped.yaml"


def test_train_prints_the_config_the_budget_the_folder_and_progress_on_stderr(tmp_path, capsys):
    assert main(["train", "--config", str(TINY), "--out-dir", str(tmp_path), "--total-timesteps", "300"]) == 0
    out, err = capsys.readouterr()
    run_dir = Path(out.strip().splitlines()[-1])
    assert run_dir.parent == tmp_path and (run_dir / "model.zip").is_file()
    lines = err.strip().splitlines()
    start, where = lines[0], lines[1]
    assert start.startswith(f"taga-envs train: tiny_biped from {TINY}: ")
    for part in ("kind biped", "backend sb3", "4 envs", "300 env steps", "curriculum randomized",
                 "max_episode_steps=100"):
        assert part in start
    assert "dt=" not in start  # options at their defaults are not listed
    assert where == (f"taga-envs train: results in {run_dir}/ (config.yaml now; model.zip and "
                     "training.json at the end)")
    progress = [line for line in lines if re.fullmatch(r"taga-envs train: +\d+ % \(.*steps/s.*", line)]
    assert progress[0].startswith("taga-envs train:   5 % (") and "of 300 steps)" in progress[0]
    assert progress[-1].startswith("taga-envs train: 100 % (")  # and no line past 100 %
    assert len(progress) <= 20 and lines[-1].startswith("taga-envs train: done, 1,024 steps (whole rollouts)")


def test_the_start_lines_sum_the_stages_and_name_the_time_limit(tmp_path):
    loaded = TrainConfig.load(TINY, {"total_timesteps": 2048, "time_limit_minutes": 5,
                                     "stages": [{"total_timesteps": 1024}]})
    start, where = ppo.describe_training(loaded, "tiny.yaml", tmp_path / "run")
    assert "3,072 env steps in 2 stages (2,048 + 1,024)" in start and "at most 5 min" in start
    assert where.startswith(f"taga-envs train: results in {tmp_path / 'run'}/")


@pytest.mark.parametrize("text", ["", "# only a comment\n", "{}\n"])
def test_an_empty_config_is_refused_naming_the_file(tmp_path, capsys, text):
    config = tmp_path / "empty.yaml"
    config.write_text(text)
    out_dir = tmp_path / "runs"
    assert main(["train", "--config", str(config), "--out-dir", str(out_dir)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0].startswith(f"taga-envs train: error: config {config}: the file holds no keys")
    assert not out_dir.exists()  # nothing started


def test_the_progress_bar_is_for_a_terminal_or_when_the_config_asks(monkeypatch):
    import importlib.util

    # SB3's bar needs tqdm and rich (the train extra's SB3 brings them; the Ray virtualenv may not).
    bar_available = all(importlib.util.find_spec(name) is not None for name in ("tqdm", "rich"))
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True, raising=False)
    assert ppo._progress_bar_wanted({"progress_bar": False}, verbose=True) is bar_available
    assert not ppo._progress_bar_wanted({"progress_bar": False}, verbose=False)  # the library stays quiet
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False, raising=False)
    assert not ppo._progress_bar_wanted({"progress_bar": False}, verbose=True)  # progress lines instead
    assert ppo._progress_bar_wanted({"progress_bar": True}, verbose=False)


@pytest.mark.parametrize("args", [["train"], ["evaluate"], ["curves"], ["sweep"], ["train", "--bogus"],
                                  ["curves", "/no/such/run"], ["evaluate", "/no/such/run"]])
def test_agent_subcommands_name_themselves_in_usage_and_errors(args, capsys):
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"taga-envs {args[0]}: error: "), err
    assert "agents." not in err[0]


@pytest.mark.parametrize("command", ["train", "evaluate", "curves", "sweep"])
def test_agent_subcommand_help_shows_taga_envs_usage(command, capsys):
    assert main([command, "--help"]) == 0
    assert capsys.readouterr().out.startswith(f"usage: taga-envs {command} ")


class _FakeModel:
    """What the progress callback reads of an SB3 model."""

    def __init__(self) -> None:
        self.num_timesteps = 0
        self.ep_info_buffer = [{"r": 12.0}]
        self.logger = None

    def get_env(self) -> None:
        return None


@pytest.mark.parametrize("first_s, early", [(1e9, False), (0.0, True)])
def test_progress_lines_every_5_percent_and_one_early_line(monkeypatch, capsys, first_s, early):
    monkeypatch.setattr(ppo, "FIRST_PROGRESS_S", first_s)
    model = _FakeModel()
    callback = ppo._progress_lines(1000, "stage 1 of 2: ")
    callback.init_callback(model)
    callback.on_training_start({}, {})
    for _ in range(110):  # 1,100 steps: SB3 overshoots the budget to a whole rollout
        model.num_timesteps += 10
        callback.on_step()
    callback.on_training_end()
    lines = capsys.readouterr().err.strip().splitlines()
    shares = [int(re.match(r"taga-envs train: stage 1 of 2: +(\d+) %", line)[1]) for line in lines[:-1]]
    assert shares == ([1] if early else []) + list(range(5, 101, 5))
    assert "min left" in lines[0] and "mean episode return 12.0" in lines[0]
    assert lines[-1].startswith("taga-envs train: stage 1 of 2: done, 1,100 steps (whole rollouts) in ")
