"""``scripts/pair_drive_map.py``: fixed hip drives -> steady phase and step-length difference."""

from __future__ import annotations

import json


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
