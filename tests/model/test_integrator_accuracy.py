"""``scripts/integrator_accuracy.py``: the integrators' gait and push threshold against the
RK4 reference, as data (``results/integrator_accuracy.json``)."""

from __future__ import annotations

import json
from pathlib import Path

RESULT = Path(__file__).resolve().parents[2] / "results" / "integrator_accuracy.json"


def test_the_quick_table_measures_both_integrators_against_the_reference(tmp_path, load_script):
    script = load_script("integrator_accuracy")
    out = tmp_path / "accuracy.json"
    assert script.main(["--quick", "--out", str(out)]) == 0
    result = json.loads(out.read_text())
    assert result["quick"] and result["provenance"]["versions"]["numba"]
    assert [(c["integrator"], c["dt"]) for c in result["cases"]] == list(script.QUICK_CASES)
    reference = result["reference"]
    assert set(reference["gait"]) == set(script.TERRAINS)
    assert not any(g["fell"] or g["diverged"] for g in reference["gait"].values())
    push = reference["push_threshold"]
    assert 0.0 < push["walked"] < push["force"] < push["fell"] <= script.PUSH_MAX
    for case in result["cases"]:
        flat = case["gait"]["flat"]["difference"]
        assert case["qualifies"] == (max(abs(flat[k]) for k in ("period", "stride_length", "speed"))
                                     <= script.QUALIFY)
        assert case["terrains_walked"] == len(script.TERRAINS)
        assert 0.3 < case["gait"]["flat"]["duty_factor"] < 0.8
    assert result["qualifying"] == [{"integrator": c["integrator"], "dt": c["dt"]}
                                    for c in result["cases"] if c["qualifies"]]


def test_the_committed_table_names_the_qualifying_semi_implicit_steps():
    """The full run: RK4 at both steps and the semi-implicit step up to 1e-3 s keep the flat
    gait within 0.5 % of RK4 at 5e-5 s; at 2e-3 s the speed is more than 1 % off."""
    result = json.loads(RESULT.read_text())
    assert not result["quick"]
    qualifying = {(q["integrator"], q["dt"]) for q in result["qualifying"]}
    assert {("rk4", 1e-4), ("rk4", 2e-4), ("semi_implicit", 5e-4), ("semi_implicit", 1e-3)} <= qualifying
    assert ("semi_implicit", 2e-3) not in qualifying
    by_case = {(c["integrator"], c["dt"]): c for c in result["cases"]}
    assert by_case[("semi_implicit", 5e-4)]["terrain_worst"] < 0.005
