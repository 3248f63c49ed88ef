"""``scripts/calibrate.py --ray local``: the population on Ray tasks gives the run a local
calibration gives (scores, CMA-ES path, best candidate), timings aside. Ray venv only."""

from __future__ import annotations

import json

import pytest

pytestmark = pytest.mark.ray

TIMINGS = {"wall_s", "total_wall_s", "commands", "command", "source"}


def _without_timings(record):
    if isinstance(record, dict):
        return {k: _without_timings(v) for k, v in record.items() if k not in TIMINGS}
    return record


def test_calibration_on_ray_tasks_equals_the_local_run(tmp_path, load_script):
    import ray

    script = load_script("calibrate")
    script.main(["--smoke", "--generations", "1", "--out", str(tmp_path / "here"), "--quiet"])
    try:
        script.main(["--smoke", "--generations", "1", "--out", str(tmp_path / "ray"), "--quiet",
                     "--ray", "local"])
    finally:
        ray.shutdown()
    def records(run: str) -> list:
        log = (tmp_path / run / "log.jsonl").read_text().splitlines()
        best = json.loads((tmp_path / run / "best.json").read_text())
        return [_without_timings(json.loads(line)) for line in log] + [_without_timings(best)]

    assert records("here") == records("ray")
