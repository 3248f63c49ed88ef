"""``taga-envs report``: the documents' result tables, generated from the committed result files.

The result files under ``results/`` are what the benchmarks wrote (``taga-envs bench``'s
``results.json``, copied as ``results/bench_<suite>.json``; ``benchmarks/bench_core.py``,
``bench_envs.py`` and ``bench_pair.py`` with ``--json results/speed_<name>.json``), each with
the config, models, machine and software versions it came from. A Markdown document asks
for a table between two markers::

    <!-- report:speed -->
    (generated; replaced on every `taga-envs report`)
    <!-- /report:speed -->

``taga-envs report`` rewrites every marked block of ``README.md`` and ``docs/**/*.md`` from
the files; ``taga-envs report --check`` changes nothing and exits with status 1, naming each
document whose tables differ from what the files give (a test runs it). ``table_names``
lists what can be asked for.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

RESULTS_DIR = "results"
"""The folder of committed result files, relative to the repository root."""
DOCUMENTS = ("README.md", "docs")
"""Where marked blocks are looked for: files, or folders searched for ``*.md``."""
MARKER = re.compile(r"<!-- report:(?P<name>[A-Za-z0-9_.:-]+) -->\n(?P<body>.*?)<!-- /report:(?P=name) -->",
                    re.S)

Results = Mapping[str, Mapping[str, Any]]


# --- reading --------------------------------------------------------------------------------


def load_results(folder: str | Path) -> dict[str, dict[str, Any]]:
    """Every ``*.json`` of ``folder`` by file stem (``bench_default``, ``speed_envs``, ...)."""
    folder = Path(folder)
    if not folder.is_dir():
        raise ValueError(f"results folder {str(folder)!r} does not exist")
    out = {}
    for path in sorted(folder.glob("*.json")):
        try:
            out[path.stem] = json.loads(path.read_text())
        except json.JSONDecodeError as err:
            raise ValueError(f"{path}: not valid JSON ({err.msg} at line {err.lineno})") from None
    return out


# --- formatting -----------------------------------------------------------------------------


def _num(value: Any, digits: int = 3, scale: float = 1.0, suffix: str = "") -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    return f"{float(value) * scale:,.{digits}f}{suffix}"


def _table(header: Sequence[str], rows: Iterable[Sequence[str]], align: Sequence[str] | None = None) -> str:
    align = align or ["---"] + ["---:"] * (len(header) - 1)
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(align) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def _versions(record: Mapping[str, Any], names: Sequence[str]) -> str:
    versions = record.get("versions") or record.get("provenance", {}).get("versions", {})
    return ", ".join(f"{n} {versions[n]}" for n in names if versions.get(n))


def _machine(record: Mapping[str, Any]) -> str:
    machine = record.get("machine") or record.get("provenance", {}).get("machine", {})
    cpus = machine.get("usable_cpus") or machine.get("logical_cpus")
    return f"{machine.get('model', 'unknown CPU')} ({machine.get('llvm_host_cpu', '?')}), {cpus} CPUs"


def _source(stem: str, record: Mapping[str, Any], names: Sequence[str]) -> str:
    load = record.get("loadavg_1min_start")
    load_text = f", load average {load:.1f} at the start" if load is not None else ""
    return (f"\n<sub>From `{RESULTS_DIR}/{stem}.json`: {_machine(record)}{load_text}; "
            f"{_versions(record, names)}.</sub>\n")


# --- bench tables ---------------------------------------------------------------------------

CONTENDER_TEXT = {
    "fixed_cpg": "fixed CPG (action 0)",
    "learned": "learned",
    "no_coupling": "no coupling",
    "pulse_only": "pulses only",
    "analytic": "pulses + equation (5)",
}


def _contenders(record: Mapping[str, Any], suite: str) -> list[str]:
    return list(dict.fromkeys(r["contender"] for r in record["rows"] if r["suite"] == suite))


def _rows(record: Mapping[str, Any], suite: str, contender: str) -> list[Mapping[str, Any]]:
    return [r for r in record["rows"] if r["suite"] == suite and r["contender"] == contender]


def _summaries(record: Mapping[str, Any], suite: str) -> dict[str, Mapping[str, Any]]:
    """``agents.benchmark.summarize`` of the record's rows (the summary ``bench.md`` shows), by contender."""
    from agents.benchmark import summarize

    return {s["contender"]: s for s in summarize(record["rows"]) if s["suite"] == suite}


def _model_note(record: Mapping[str, Any], suite: str) -> str:
    model = record.get("models", {}).get(suite)
    return f"`{model['name']}` (sha256 {model['sha256']})" if model else "none"


def biped_table(stem: str, record: Mapping[str, Any]) -> str:
    """One row per biped contender: runs walked, distance, speed, cost of transport, and the
    runs only it or only the fixed CPG walks."""
    h2h = {h["contender"]: h for h in record.get("head_to_head", []) if h["suite"] == "biped"}
    summaries = _summaries(record, "biped")
    body = []
    for name in _contenders(record, "biped"):
        rows = _rows(record, "biped", name)
        walked = sum(bool(r["success"]) for r in rows)
        h, summary = h2h.get(name), summaries[name]
        body.append([
            CONTENDER_TEXT.get(name, name),
            f"{walked}/{len(rows)}",
            _num(summary["distance"], 1),
            _num(summary["speed"], 3),
            _num(summary["cost_of_transport"], 3),
            f"{h['wins']} / {h['losses']}" if h else "-",
        ])
    header = ["contender", "walks", "distance (m)", "speed (m/s)", "cost of transport",
              "only it / only the fixed CPG walks"]
    note = f"\n<sub>Learned model: {_model_note(record, 'biped')}.</sub>\n" if record.get("models") else ""
    return _table(header, body) + note + _source(stem, record, ("taga_envs", "numba", "stable-baselines3"))


def pair_table(stem: str, record: Mapping[str, Any]) -> str:
    """One row per pair contender: runs locked, mean time to lock, the step-length difference
    (mean and largest), falls, and on the runs both lock, how often it is not later than
    equation (5)."""
    h2h = {h["contender"]: h for h in record.get("head_to_head", []) if h["suite"] == "pair"}
    summaries = _summaries(record, "pair")
    body = []
    for name in _contenders(record, "pair"):
        rows = _rows(record, "pair", name)
        h, summary = h2h.get(name), summaries[name]
        body.append([
            CONTENDER_TEXT.get(name, name),
            f"{sum(bool(r['locked']) for r in rows)}/{len(rows)}",
            _num(summary["time_to_lock"], 1),
            _num(summary["abs_step_length_difference"], 3, 100, " %"),
            _num(summary["max_abs_step_length_difference"], 3, 100, " %"),
            str(summary["falls"]),
            f"{h['not_later']}/{h['both_lock']}" if h else "-",
        ])
    header = ["contender", "locked", "time to lock (s)", "step-length difference", "largest",
              "falls", "not later than eq. (5)"]
    note = f"\n<sub>Learned model: {_model_note(record, 'pair')}.</sub>\n" if record.get("models") else ""
    return _table(header, body) + note + _source(stem, record, ("taga_envs", "numba", "stable-baselines3"))


# --- speed tables ---------------------------------------------------------------------------


def _speed_rows(results: Results) -> list[tuple[str, float, float, str]]:
    """(case, taga figure, peer figure, unit) from the speed result files that exist."""
    out: list[tuple[str, float, float, str]] = []
    envs = results.get("speed_envs")
    if envs:
        peer = envs["bipedal_walker"]["steps_per_s"]
        for row in envs["taga"]:
            out.append((f"`{row['case']}`", row["steps_per_s"], peer, "env steps/s vs BipedalWalker-v3"))
    core = results.get("speed_core")
    if core:
        peer = core["bipedal_walker"]["rtf"]
        integrators = [("", "RK4", core.get("dt", 1e-4)),
                       ("_semi_implicit", "semi-implicit", core.get("semi_implicit_dt"))]
        for key, name, dt in integrators:
            for row in core.get(f"taga_batch{key}", []):
                threads = "" if not row.get("parallel") else ", threaded"
                out.append((f"kernel, {row['n']} biped{'s' if row['n'] > 1 else ''}{threads}, {name} "
                            f"dt {dt:g} s", row["rtf"], peer, "realtime factor vs BipedalWalker-v3"))
    pair = results.get("speed_pair")
    if pair:
        peer = pair["multiwalker"]["steps_per_s"]
        for row in pair["taga_pair"]:
            out.append((f"`{row['case']}`", row["steps_per_s"], peer,
                        f"env steps/s vs `{pair['multiwalker']['case']}`"))
    return out


SUMMARY_CASES = ('`gym.make("TagaBiped-v0")`', "`make_vec N=256`", "kernel, 1 biped, RK4 dt 0.0001 s",
                 "kernel, 1 biped, semi-implicit dt 0.001 s",
                 "kernel, 1024 bipeds, threaded, RK4 dt 0.0001 s", "`pair_v0.parallel_env()`",
                 "`PairBatchSB3VecEnv(K=64)`")
"""The cases of the short speed table (``speed.summary``): one env, a large batch, the pair."""


def speed_table(results: Results, cases: Sequence[str] | None = None) -> str:
    """Every measured case (or those of ``cases``) with its peer from the same run and the ratio."""
    rows = [row for row in _speed_rows(results) if cases is None or row[0] in cases]
    if not rows:
        return "(no speed result files)\n"
    body = [[case, _num(value, 0), _num(peer, 0), f"{value / peer:.2f}x", unit]
            for case, value, peer, unit in rows]
    first = next(results[k] for k in ("speed_envs", "speed_core", "speed_pair") if k in results)
    return (_table(["case", "taga_envs", "peer, same run", "ratio", "measure"], body,
                   ["---", "---:", "---:", "---:", "---"])
            + _source("speed_*", first, ("taga_envs", "numba", "gymnasium", "pettingzoo")))


def resets_table(results: Results) -> str:
    """The native vector env's reset times against N (``bench_envs.py``'s reset section)."""
    envs = results.get("speed_envs") or {}
    rows = envs.get("resets")
    if not rows:
        return "(no reset figures in results/speed_envs.json)\n"
    body = [[f"{r['n']:,}", _num(r["make_s"], 3), _num(r["reset_s"], 3), _num(r["reset_us_per_env"], 1),
             f"{r['partial_k']:,}", _num(r["partial_reset_s"], 4), _num(r["step_s"], 3)] for r in rows]
    header = ["N", "make (s)", "full reset (s)", "per env (µs)", "k = 1 %", "reset of k (s)", "one step (s)"]
    return _table(header, body) + _source("speed_envs", envs, ("taga_envs", "numba", "gymnasium"))


def integrators_table(results: Results) -> str:
    """Each integrator and step against the RK4 reference (``scripts/integrator_accuracy.py``):
    the largest relative difference of period, stride length and speed on flat ground and over
    the terrain families, flat double support, and the push-to-fall threshold."""
    record = results.get("integrator_accuracy")
    if not record:
        return "(no results/integrator_accuracy.json)\n"
    ref = record["reference"]
    tol = record["qualify_tolerance"]
    body = [["RK4 (reference)", f"{ref['dt']:g}", "-", "-", "-",
             _num((ref.get("push_threshold") or {}).get("force"), 0), "-"]]
    for case in record["cases"]:
        push = case.get("push_threshold") or {}
        flat = case["gait"]["flat"].get("difference", {})
        terrain = case.get("terrain_worst")
        body.append([
            "RK4" if case["integrator"] == "rk4" else "semi-implicit",
            f"{case['dt']:g}",
            _num(case.get("flat_worst"), 2, 100, " %"),
            _num(terrain, 2, 100, " %"),
            _num(flat.get("double_support"), 1, 100, " %"),
            f"{_num(push.get('force'), 0)} ({_num(push.get('difference'), 1, 100, ' %')})",
            "every terrain" if terrain is not None and terrain <= tol
            else ("flat only" if case.get("qualifies") else "no"),
        ])
    header = ["integrator", "dt (s)", "gait, flat", "gait, terrains", "double support, flat",
              "push-to-fall (N)", f"within {100 * tol:g} %"]
    return _table(header, body, ["---", "---:", "---:", "---:", "---:", "---:", "---"]) + _source(
        "integrator_accuracy", record, ("taga_envs", "numba"))


# --- the catalogue --------------------------------------------------------------------------


def tables(results: Results) -> dict[str, Callable[[], str]]:
    """Table name -> a function that renders it from ``results`` (names as markers use them)."""
    out: dict[str, Callable[[], str]] = {"speed": lambda: speed_table(results),
                                         "speed.summary": lambda: speed_table(results, SUMMARY_CASES),
                                         "speed.resets": lambda: resets_table(results),
                                         "integrators": lambda: integrators_table(results)}
    for stem, record in results.items():
        if record.get("kind") != "bench":
            continue
        suites = {r["suite"] for r in record.get("rows", [])}
        if "biped" in suites:
            out[f"{stem}.biped"] = lambda s=stem, r=record: biped_table(s, r)
        if "pair" in suites:
            out[f"{stem}.pair"] = lambda s=stem, r=record: pair_table(s, r)
    return out


def table_names(results: Results) -> list[str]:
    """The names a ``<!-- report:NAME -->`` marker may use with these results."""
    return sorted(tables(results))


def render(text: str, results: Results, where: str = "<text>") -> str:
    """``text`` with every marked block replaced by its table; an unknown name raises
    ``ValueError`` naming ``where`` and the names available."""
    catalogue = tables(results)

    def fill(match: re.Match[str]) -> str:
        name = match["name"]
        if name not in catalogue:
            raise ValueError(f"{where}: report:{name} is not a table of the results "
                             f"(available: {', '.join(sorted(catalogue))})")
        return f"<!-- report:{name} -->\n{catalogue[name]()}<!-- /report:{name} -->"

    return MARKER.sub(fill, text)


def documents(root: str | Path) -> list[Path]:
    """The Markdown files of ``DOCUMENTS`` under ``root`` (a built site's copies left out)."""
    root = Path(root)
    paths: list[Path] = []
    for entry in DOCUMENTS:
        path = root / entry
        found = sorted(p for p in path.rglob("*.md") if "_build" not in p.parts) if path.is_dir() else [path]
        paths += [p for p in found if p.is_file()]
    return paths


def report(root: str | Path = ".", check: bool = False) -> list[Path]:
    """Regenerate the marked tables of every document under ``root`` from ``root/results``
    (a document without markers renders to itself). Returns the documents that changed
    (``check=True``: that would change; nothing written)."""
    root = Path(root)
    results = load_results(root / RESULTS_DIR)
    changed = []
    for path in documents(root):
        text = path.read_text()
        new = render(text, results, str(path.relative_to(root)))
        if new != text:
            changed.append(path)
            if not check:
                path.write_text(new)
    return changed
