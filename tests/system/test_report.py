"""The documents' result tables are generated from ``results/`` and match them; the README
is a landing page whose setup commands are the ones CI runs; no history in the project."""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

import pytest

from taga_envs.cli import main
from taga_envs.experiments import report

ROOT = Path(__file__).resolve().parents[2]


def test_committed_tables_equal_what_the_result_files_give(capsys) -> None:
    assert report.report(ROOT, check=True) == []
    assert main(["report", "--check", "--root", str(ROOT)]) == 0
    assert "matches" in capsys.readouterr().out


def test_every_result_file_says_where_it_came_from() -> None:
    results = report.load_results(ROOT / report.RESULTS_DIR)
    assert {"bench_default", "bench_heldout", "speed_envs", "speed_core", "speed_pair"} <= set(results)
    for stem, record in results.items():
        versions = record.get("versions") or record["provenance"]["versions"]
        assert versions["taga_envs"] and versions["numba"], stem
        machine = record.get("machine") or record["provenance"]["machine"]
        assert machine["logical_cpus"], stem
    for stem in ("bench_default", "bench_heldout"):
        record = results[stem]
        assert record["config"]["biped"]["model"] and record["config"]["pair"]["model"]
        assert {"biped", "pair"} == set(record["models"])


def _copy_tree(tmp_path: Path) -> Path:
    (tmp_path / "results").mkdir()
    for path in (ROOT / "results").glob("*.json"):
        (tmp_path / "results" / path.name).write_text(path.read_text())
    (tmp_path / "docs").mkdir()
    return tmp_path


def test_check_fails_on_a_drifted_table_and_report_mends_it(tmp_path, capsys) -> None:
    root = _copy_tree(tmp_path)
    doc = root / "README.md"
    doc.write_text("intro\n<!-- report:bench_default.pair -->\nold figures\n"
                   "<!-- /report:bench_default.pair -->\nend\n")
    assert main(["report", "--check", "--root", str(root)]) == 1
    assert "README.md" in capsys.readouterr().err
    assert "old figures" in doc.read_text()  # --check writes nothing
    assert main(["report", "--root", str(root)]) == 0
    text = doc.read_text()
    assert "old figures" not in text and text.startswith("intro\n") and text.endswith("end\n")
    assert "pulses + equation (5)" in text
    assert main(["report", "--check", "--root", str(root)]) == 0


def test_a_changed_result_file_changes_the_table(tmp_path) -> None:
    root = _copy_tree(tmp_path)
    (root / "docs" / "t.md").write_text("<!-- report:bench_default.biped -->\n"
                                        "<!-- /report:bench_default.biped -->\n")
    report.report(root)
    before = (root / "docs" / "t.md").read_text()
    path = root / "results" / "bench_default.json"
    record = json.loads(path.read_text())
    rows = [r for r in record["rows"] if r["suite"] == "biped" and r["contender"] == "fixed_cpg"]
    walked = sum(bool(r["success"]) for r in rows)
    rows[0]["success"] = not rows[0]["success"]
    path.write_text(json.dumps(record))
    assert report.report(root, check=True) == [root / "docs" / "t.md"]
    report.report(root)
    after = (root / "docs" / "t.md").read_text()
    assert f"| {walked}/{len(rows)} |" in before
    assert f"| {walked + (1 if rows[0]['success'] else -1)}/{len(rows)} |" in after


def test_an_unknown_table_name_is_refused_naming_the_document(tmp_path) -> None:
    root = _copy_tree(tmp_path)
    (root / "docs" / "x.md").write_text("<!-- report:nosuch -->\n<!-- /report:nosuch -->\n")
    with pytest.raises(ValueError, match=r"docs/x\.md: report:nosuch is not a table .*available: .*speed"):
        report.report(root)


def _fenced_commands(text: str) -> list[str]:
    return [block.strip() for block in re.findall(r"```bash\n(.*?)```", text, re.S)]


def test_readme_is_a_landing_page_whose_setup_commands_ci_runs() -> None:
    readme = (ROOT / "README.md").read_text()
    assert len(readme.splitlines()) <= 250
    setup = readme.split("## Setup", 1)[1].split("\n## ", 1)[0]
    install, tests = _fenced_commands(setup)[:2]
    assert "taga-envs simulate --plot out/walk.png" in install  # out/ is ignored by git
    ci = (ROOT / ".ci" / "run").read_text()
    assert tests in ci  # the README's test command, verbatim
    for part in install.split(" && "):
        if part.startswith("pip install"):
            assert part.replace("pip install", "") .strip().split()[-1] in ci


def test_readme_and_docs_point_only_inside_the_repository() -> None:
    for path in [ROOT / "README.md", ROOT / "CONTRIBUTING.md", *(ROOT / "docs").rglob("*.md")]:
        if "_build" in path.parts:
            continue
        text = path.read_text()
        assert not OUTSIDE.search(text), path
        for target in re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", text):
            if "://" in target or target.startswith("mailto:"):
                continue
            assert (path.parent / target).resolve().exists(), f"{path.relative_to(ROOT)}: {target}"


OUTSIDE = re.compile(r"shared/spec|taga-model\.md|seed-paper\.md|\bspec('s)? sections? \d|the spec's")
"""How a reference to the model's specification outside the repository reads (the docs' model page is
the repository's own)."""

HISTORY = [
    r"\b[Ss]top \d+\b", r"\b[Rr]ound \d+\b", r"\bstop-\d+\b", r"CI figures", r"clean clone of [0-9a-f]{7}",
    r"\bcommit `?[0-9a-f]{7,40}\b", r"\(commit `?[0-9a-f]{7,40}",
]


def test_no_history_and_no_outside_references_in_the_project() -> None:
    files = subprocess.run(
        ["git", "ls-files", "README.md", "CONTRIBUTING.md", "docs", "configs", "models", "taga_envs",
         "agents", "scripts", "benchmarks"],
        cwd=ROOT, capture_output=True, text=True, check=True,
    ).stdout.split()
    pattern = re.compile("|".join([*HISTORY, OUTSIDE.pattern]))
    found = []
    for name in files:
        path = ROOT / name
        if path.suffix not in {".md", ".py", ".yaml", ".yml", ".toml", ".txt"} or not path.is_file():
            continue
        for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            if pattern.search(line):
                found.append(f"{name}:{number}: {line.strip()[:100]}")
    assert not found, "\n".join(found[:40])
