"""Bench suites drawn from a declared family (``agents.bench_draw``) and the ``taga-envs bench``
command line: the same seed gives the same YAML bytes on any machine, the drawn suite runs,
bad draws are refused naming the key, ``--dry-run`` runs nothing."""

from __future__ import annotations

import hashlib
import io
import json
from pathlib import Path

import pytest
import yaml

from agents import bench_draw, benchmark
from agents.config import BenchConfig

ROOT = Path(__file__).resolve().parents[2]
DRAWN_SEED_11_SHA256 = "e5285bdd0fc534368106dc4e60d94bc62594a97cf920207f03887d4d5a5d2a14"
"""sha256 of the YAML ``taga-envs bench --draw --seed 11 --dry-run`` writes (the default draw)."""
TINY_DRAW = {
    "name": "tiny_drawn",
    "draw": {
        "biped": {"duration": 3.0, "seeds": 1, "slopes": {"count": 2}, "hills": None, "sines": {"count": 1},
                  "composites": None, "irregular": None,
                  "pushes": {"forward_count": 1, "backward_count": 0, "phases": 1, "start": 1.0}},
        "pair": {"duration": 6.0, "mismatches": 1, "phase_offsets": {"fixed": [0.3], "count": 0}},
    },
}
"""A drawn suite of seconds: 4 biped runs, 1 pair run per contender."""


def _dry_run(out_dir: Path, *flags: str, capsys: pytest.CaptureFixture[str]) -> Path:
    assert benchmark.main(["--draw", *flags, "--dry-run", "--out-dir", str(out_dir)]) == 0
    path = Path(capsys.readouterr().out.strip())
    assert path.parent == out_dir and path.is_file()
    return path


def test_the_same_seed_writes_the_same_bytes_on_any_machine(tmp_path, capsys):
    first = _dry_run(tmp_path / "a", "--seed", "11", capsys=capsys).read_bytes()
    again = _dry_run(tmp_path / "b", "--seed", "11", capsys=capsys).read_bytes()
    other = _dry_run(tmp_path / "c", "--seed", "12", capsys=capsys).read_bytes()
    assert first == again
    assert hashlib.sha256(first).hexdigest() == DRAWN_SEED_11_SHA256
    assert other != first
    assert first.startswith(b"# Bench suite drawn by `taga-envs bench --draw --seed 11`")
    drawn, again_drawn = (yaml.safe_load(t) for t in (first, other))
    assert drawn["biped"]["slopes"] != again_drawn["biped"]["slopes"]
    assert drawn["pair"]["mismatches"] != again_drawn["pair"]["mismatches"]


def test_the_default_draw_is_the_one_off_suites_family(tmp_path, capsys):
    assert BenchConfig.load(ROOT / "configs" / "bench" / "drawn.yaml").draw == bench_draw.DEFAULT_DRAW
    cfg = BenchConfig.load(_dry_run(tmp_path, "--seed", "3", capsys=capsys)).to_dict()
    plan = benchmark.suite_plan(cfg)
    assert plan["biped"][0] == 126 and plan["pair"][0] == 56
    biped, pair = cfg["biped"], cfg["pair"]
    assert all(-0.21 <= g <= 0.21 for g in biped["slopes"]) and len(set(biped["slopes"])) == 7
    kinds = [t.split(":")[0] for t in biped["terrains"]]
    assert kinds.count("hill") == 2 + 2 and kinds.count("sine") == 4  # two composites start on a hill
    assert sum("+" in t for t in biped["terrains"]) == 4
    forces = biped["pushes"]["forces"]
    assert sum(f < 0 for f in forces) == 4 and sum(f > 0 for f in forces) == 4
    assert pair["phase_offsets"][0] == 0.5 and len(set(pair["phase_offsets"])) == 4
    assert [sorted(m) for m in pair["mismatches"][:4]] == [["u0_offset"], ["leg_scale"], ["mass_scale"],
                                                            ["leg_scale", "mass_scale"]]


def test_the_anti_phase_family_starts_at_both_anti_phases(tmp_path, capsys):
    anti = str(ROOT / "configs" / "bench" / "drawn_anti.yaml")
    path = _dry_run(tmp_path, anti, "--seed", "5", capsys=capsys)
    pair = BenchConfig.load(path).pair
    assert pair.phase_offsets[:2] == (0.5, -0.5)
    assert all(0.42 <= abs(p) <= 0.49 for p in pair.phase_offsets[2:])
    assert BenchConfig.load(path).biped is None


def test_each_family_has_its_own_stream():
    """Drawing fewer slopes leaves the pushes and the mismatches as they were."""
    base = bench_draw.draw_suite(bench_draw.DEFAULT_DRAW, 9, "x")
    fewer = BenchConfig.load({"draw": {"biped": {"slopes": {"count": 3}}}}).draw
    other = bench_draw.draw_suite(fewer, 9, "x")
    assert len(other["biped"]["slopes"]) == 3
    assert other["biped"]["pushes"] == base["biped"]["pushes"]
    assert other["biped"]["terrains"] == base["biped"]["terrains"]
    assert other["pair"] == base["pair"]


def test_a_tiny_drawn_suite_runs_and_its_yaml_runs_again(tmp_path):
    log = io.StringIO()
    rows = benchmark.bench({**TINY_DRAW, "out_dir": str(tmp_path)}, seed=4, log=log)
    assert len([r for r in rows if r["suite"] == "biped"]) == 4
    assert len([r for r in rows if r["suite"] == "pair"]) == len(benchmark.PAIR_CONTENDERS)
    run_dir = benchmark.bench.last_run_dir  # type: ignore[attr-defined]
    assert run_dir.name.startswith("tiny_drawn_s4-")
    suite = run_dir / benchmark.SUITE_FILE
    assert suite.read_text() == benchmark.drawn_suite(TINY_DRAW, 4)[1]
    record = json.loads((run_dir / benchmark.RESULTS_FILE).read_text())
    assert record["config"]["draw"] == {"seed": 4, "command": "agents.benchmark.bench(<dict>, seed=4)"}
    again = BenchConfig.load(suite).to_dict()
    assert {r["condition"] for r in rows if r["suite"] == "biped"} == {
        c["condition"] for c in benchmark.biped_conditions(again["biped"])}
    text = log.getvalue()
    assert "from `agents.benchmark.bench(<dict>, seed=4)`: biped: 4 runs x 1 contender (fixed_cpg)" in text
    assert "pair: 1 runs x 3 contenders" in text and str(run_dir) in text
    assert "7/7 runs (100 %)" in text


@pytest.mark.parametrize(("draw", "named"), [
    ({"biped": {"slopes": {"grade": [-2.0, 0.1]}}}, r"draw\.biped\.slopes\.grade\[0\]: -2\.0 is outside"),
    ({"biped": {"slopes": {"count": 100}}}, r"draw\.biped\.slopes\.grade: .* 100 distinct"),
    ({"biped": {"hills": {"up": [0.2, 0.1]}}}, r"draw\.biped\.hills\.up: range .* low > high"),
    ({"biped": {"sines": {"amplitude": [0.1, 0.2]}}}, r"draw\.biped\.sines\.amplitude: .*max_grade"),
    ({"biped": {"pushes": {"start": [5.0, 19.5]}}}, r"draw\.biped\.pushes\.start: .*duration"),
    ({"biped": {"pushes": {"backward": [10.0, 20.0]}}}, r"draw\.biped\.pushes\.backward\[0\]: .*\[-5000"),
    ({"biped": {"seeds": 0}}, r"draw\.biped\.seeds: 0 is outside"),
    ({"pair": {"kinds": [{"leg": [1.0, 1.1]}]}}, r"draw\.pair\.kinds\[0\]\.leg: unknown character key"),
    ({"pair": {"kinds": [{"mass_scale": [0.5, 1.0]}]}}, r"draw\.pair\.kinds\[0\]\.mass_scale\[0\]"),
    ({"pair": {"phase_offsets": {"count": 40}}}, r"draw\.pair\.phase_offsets\.count: 40 distinct"),
    ({"pair": {"phase_offsets": {"fixed": [0.5, 0.5]}}}, r"draw\.pair\.phase_offsets\.fixed"),
    ({"seed": -1}, r"draw\.seed: -1 is outside"),
    ({"biped": None, "pair": None}, r"draw: biped and pair are both null"),
    ({"bipd": {}}, r"draw\.bipd: unknown key"),
])
def test_bad_draws_are_refused_naming_the_key(draw, named):
    with pytest.raises(ValueError, match=named):
        BenchConfig.load({"draw": draw})


def test_beside_a_draw_a_suite_sets_only_its_model():
    with pytest.raises(ValueError, match=r"biped\.slopes: is drawn"):
        BenchConfig.load({"draw": {}, "biped": {"slopes": [0.1]}})
    with pytest.raises(ValueError, match=r"pair: null beside a draw: block"):
        BenchConfig.load({"draw": {}, "pair": None})
    with pytest.raises(ValueError, match=r"pair\.model: the draw draws no pair suite"):
        benchmark.drawn_suite({"draw": {"pair": None}, "pair": {"model": "x.zip"}}, 1)


def test_dry_run_writes_only_the_suite_and_runs_nothing(tmp_path, capsys, monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("--dry-run ran the benchmark")

    monkeypatch.setattr(benchmark, "bench", refuse)
    monkeypatch.setattr(benchmark, "bench_biped", refuse)
    out = tmp_path / "suites"
    path = _dry_run(out, str(ROOT / "configs" / "bench" / "drawn_short.yaml"), "--seed", "2", capsys=capsys)
    assert [p.name for p in out.iterdir()] == [path.name] == ["drawn_short_s2.yaml"]
    assert len(BenchConfig.load(path).pair.mismatches) == 10


@pytest.mark.parametrize(("argv", "message"), [
    (["--seed", "3"], "--seed needs a draw"),
    (["--dry-run"], "--dry-run needs a draw"),
    (["--draw", "--seed", "-1", "--dry-run"], "draw seed must be an integer"),
    (["--suite", "nope"], "--suite: 'nope' is neither a file nor a shipped name"),
    (["--suite", "default", "--draw"], "not allowed with argument"),
    (["--draw", "--biped-model", "no_such_model"], "--biped-model: 'no_such_model' is neither"),
])
def test_the_command_line_refuses_in_one_line_as_taga_envs_bench(argv, message, capsys, tmp_path):
    with pytest.raises(SystemExit) as info:
        benchmark.main([*argv, "--out-dir", str(tmp_path)])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("taga-envs bench: error: ") and message in err and len(err.splitlines()) == 1


def test_the_usage_line_says_taga_envs_bench(capsys):
    with pytest.raises(SystemExit):
        benchmark.main(["--help"])
    out = capsys.readouterr().out
    assert out.startswith("usage: taga-envs bench ") and "--draw [FILE]" in out
    assert "agents.benchmark" not in out


def test_an_empty_config_says_all_defaults(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(benchmark, "bench_biped", lambda cfg, progress=None: [])
    monkeypatch.setattr(benchmark, "bench_pair", lambda cfg, traces=None, progress=None: [])
    empty = tmp_path / "empty.yaml"
    empty.write_text("")
    assert benchmark.main(["--config", str(empty), "--out-dir", ""]) == 0
    err = capsys.readouterr().err
    assert f"from --config {empty} (all defaults): biped: " in err
    assert "runs x 1 contender (fixed_cpg); pair: " in err


def test_a_plain_run_keeps_its_conditions_as_a_suite_file(tmp_path, monkeypatch):
    monkeypatch.setattr(benchmark, "bench_biped", lambda cfg, progress=None: [])
    monkeypatch.setattr(benchmark, "bench_pair", lambda cfg, traces=None, progress=None: [])
    tiny = ROOT / "configs" / "bench" / "tiny.yaml"
    benchmark.bench({**yaml.safe_load(tiny.read_text()), "out_dir": str(tmp_path)})
    suite = benchmark.bench.last_run_dir / benchmark.SUITE_FILE  # type: ignore[attr-defined]
    assert BenchConfig.load(suite).to_dict() == BenchConfig.load(tiny).to_dict()


def test_suite_resolves_a_shipped_name(tmp_path, capsys, monkeypatch):
    from taga_envs import data

    seen = {}

    def fake(config, **kwargs):
        seen.update(config=config, **kwargs)
        return []

    monkeypatch.setattr(benchmark, "bench", fake)
    assert benchmark.main(["--suite", "default", "--out-dir", str(tmp_path)]) == 0
    shipped = data.resolve("suites", "default")
    assert shipped.parent == Path(data.__file__).parent / "suites"
    assert seen["origin"] == "--suite default"
    assert {k: v for k, v in seen["config"].items() if k != "out_dir"} == yaml.safe_load(shipped.read_text())


def test_progress_without_a_terminal_is_a_line_every_tenth():
    stream = io.StringIO()
    progress = benchmark._Progress(40, stream)
    for _ in range(40):
        progress(1)
    lines = stream.getvalue().splitlines()
    assert len(lines) == 10 and lines[0].endswith("4/40 runs (10 %)") and lines[-1].endswith("(100 %)")
