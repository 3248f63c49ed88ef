"""``scripts/free_walk_curves.py``: an uncoupled biped's period, stride and speed against its hip drive."""

from __future__ import annotations

import json

import pytest


def test_nominal_curve_matches_the_spec_gait_and_a_longer_leg_needs_a_slower_period(tmp_path, load_script):
    """At u0_hip = 0 the nominal biped walks the reference gait of docs/model.md (period 1.098 s, stride
    1.697 m, section 6); a lower drive walks slower with longer periods and shorter
    strides (claim 8's direction); leg x 1.05 strides longer at the same drive, and at the
    nominal speed its period is longer (a positive gap), which the JSON holds too."""
    out = tmp_path / "curves.json"
    args = ["--character", "leg_scale=1.05", "--drives=-0.4,-0.2,0", "--ramp", "6", "--hold", "8",
            "--strides", "3", "--json", str(out)]
    assert load_script("free_walk_curves").main(args) == 0
    rows = json.loads(out.read_text())
    nominal = {r["u0_hip"]: r for r in rows if not r["character"]}
    longer = {r["u0_hip"]: r for r in rows if r["character"] == {"leg_scale": 1.05}}
    assert nominal[0.0]["period"] == pytest.approx(1.098, rel=5e-3)
    assert nominal[0.0]["stride_length"] == pytest.approx(1.697, rel=5e-3)
    assert nominal[-0.4]["period"] > nominal[-0.2]["period"] > nominal[0.0]["period"]
    assert nominal[-0.4]["speed"] < nominal[-0.2]["speed"] < nominal[0.0]["speed"]
    assert all(longer[u]["stride_length"] > nominal[u]["stride_length"] for u in nominal)
    gaps = [r["period_gap"] for r in longer.values() if r.get("period_gap") is not None]
    assert gaps and all(g > 0.005 for g in gaps)


def test_a_character_that_cannot_be_read_is_refused(load_script):
    with pytest.raises(SystemExit):
        load_script("free_walk_curves").main(["--character", "leg_scale=long", "--drives=0"])


def test_a_lower_a2_lengthens_the_period_at_every_drive(tmp_path, load_script):
    """``--a2``: biped_1 walks with its sensory gain a2 scaled; at each drive a factor of 0.9
    gives it a longer period than 1.0 and 1.1 a shorter one (what ``gate_gain_rate``
    relies on), and the nominal biped walks once, unscaled."""
    out = tmp_path / "curves.json"
    args = ["--character", "leg_scale=0.96", "--a2", "0.9,1,1.1", "--drives=-0.4,0", "--ramp", "6",
            "--hold", "8", "--strides", "3", "--json", str(out)]
    assert load_script("free_walk_curves").main(args) == 0
    rows = json.loads(out.read_text())
    assert sorted(r["a2_factor"] for r in rows if not r["character"]) == [1.0, 1.0]
    period = {(r["a2_factor"], r["u0_hip"]): r["period"] for r in rows if r["character"]}
    for u in (-0.4, 0.0):
        assert period[(0.9, u)] > period[(1.0, u)] > period[(1.1, u)]
    with pytest.raises(SystemExit):
        load_script("free_walk_curves").main(["--a2", "3", "--drives=0"])
