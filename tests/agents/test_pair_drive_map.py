"""``scripts/pair_drive_map.py``: fixed hip drives -> steady phase and step-length difference."""

from __future__ import annotations

import json

import pytest

from agents.analytic_coupler import make_contender
from taga_envs import pair_v0
from taga_envs.analysis.sync import summary
from taga_envs.envs.rollout import rollout


def test_equal_drives_on_identical_bipeds_walk_alike_and_a_lower_drive_shortens_the_step(tmp_path, capsys,
                                                                                          load_script):
    """Identical bipeds with the same drive, started in phase, walk the same gait (0
    phase and step-length difference, exactly); holding biped_1's drive at -0.5 makes its
    steps shorter (by more than 1 %), and the table and the JSON say so."""
    out = tmp_path / "map.json"
    args = ["--character", "--own=0", "--other=0,-0.5", "--duration", "12", "--json", str(out)]
    assert load_script("pair_drive_map").main(args) == 0
    same, lower = json.loads(out.read_text())
    assert same["steady_phase_error"] == 0.0 and same["step_length_difference"] == 0.0
    assert lower["u0_hip_1"] == -0.5 and lower["step_length_difference"] < -0.01
    assert not same["fell"] and not lower["fell"]
    table = capsys.readouterr().out
    assert "| +0.00 | -0.50 |" in table and table.count("\n") == 4


def test_common_drive_zero_is_equation5_and_drives_past_the_bound_are_refused(tmp_path, load_script):
    """``--common``: a mean hip drive held at 0 is equation (5) alone (the same lock time,
    phase and step-length difference as the analytic coupler's run, exactly); -0.6 walks
    another gait; a drive outside ``--u0-hip-limit`` is refused before anything runs."""
    script = load_script("pair_drive_map")
    out = tmp_path / "common.json"
    args = ["--character", "u0_offset=0.15", "--phase-offset", "0.3", "--common=0,-0.6", "--duration", "16",
            "--json", str(out)]
    assert script.main(args) == 0
    zero, slower = json.loads(out.read_text())
    kwargs, coupler = make_contender("pulse+eq5")
    env = pair_v0.parallel_env(**kwargs, character={"u0_offset": 0.15}, phase_offset=0.3, max_cycles=800)
    want = summary(rollout(env, coupler, seed=0, steps=800))
    for key in ("time_to_lock", "steady_phase_error", "step_length_difference", "fell"):
        assert zero[key] == want[key], key
    assert zero["time_to_lock"] is not None
    assert (slower["time_to_lock"], slower["step_length_difference"]) != (zero["time_to_lock"],
                                                                         zero["step_length_difference"])
    with pytest.raises(SystemExit):
        script.main(["--common=-1.2", "--duration", "1"])
    assert script.main(["--common=-1.2", "--u0-hip-limit", "1.3", "--duration", "4", "--character"]) == 0
