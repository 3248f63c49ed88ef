"""The benchmark of learned vs analytic higher centers, same seeds and conditions for every contender.

Single biped (``TagaBiped-v0`` physics, ``NOMINAL``): the fixed CPG (action 0) and, if a
``model.zip`` is given, a learned PPO higher center, over a terrain suite (slopes, the hill,
sinusoids, irregular ground seeds) and pushes (forces x phases). Per condition: success
(the env's rule: no fall within the duration and at least ``analysis.gait.MIN_WALKING_SPEED``
= 0.6 m/s on average; standing still is not walking), distance (m), speed (m/s), cost of
transport ``work / (m g distance)`` (work = the cumulative positive-and-negative joint work |tau w|, J).

Pair (``taga_pair_v0``, ``CLAIM_PARAMS``): ``no_coupling``, ``pulse_only``, ``analytic``
(pulses + equation (5)) and, if given, a learned coordinator, over mismatches (biped_1's
``character``) x start phases (``phase_offset``) x seeds: locked (|dphi| <= tol for every
stride from some time on, at least 5 strides), time to lock (s), steady phase error
(cycles, mean of the last 10 strides), step-length difference (relative), falls.

``bench(config)`` returns the rows (``BIPED_COLUMNS`` / ``PAIR_COLUMNS`` plus ``suite``)
and, with ``out_dir``, writes ``<out_dir>/<name>-<timestamp>/``: ``bench.md`` (summary
tables), ``biped.csv``, ``pair.csv``, ``success_vs_slope.png``, ``phase_difference.png``,
``results.json`` and ``suite.yaml`` (the conditions run, a bench YAML ``--config`` reads).

Judging a model on a suite drawn after it was chosen. A model tuned while being read on
a suite is partly fitted to that suite, so its score there flatters it. ``taga-envs bench
--draw`` draws a fresh suite of the same family (``agents.bench_draw.DEFAULT_DRAW``: slopes,
hills, sinusoids, composites, irregular ground, pushes of both signs at drawn phases; pair
mismatches of u0, leg length and mass from anti-phase and drawn starts) from a seed nobody
used, runs every contender on it and keeps ``suite.yaml`` beside the results. Choose the
model first, then draw: the result is one anyone can repeat, on any machine, from the
command and seed in ``suite.yaml``'s header (``--draw --dry-run`` writes only the suite).

At the start the command says on stderr what it runs (the suites, the runs per suite and
contender, the models, the run folder; an empty config, an empty file or ``{}``, runs the
defaults and says ``all defaults``), then counts the runs done (a bar on a terminal, else
a line every tenth); stdout holds the summary tables and the run folder.

    taga-envs bench --suite heldout --biped-model biped_terrain --pair-model pair_sync
    taga-envs bench --draw --seed 4711 --biped-model biped_terrain
    taga-envs bench --draw configs/bench/drawn_anti.yaml --pair-model pair_sync
    taga-envs bench --config runs/drawn_s4711-.../suite.yaml --biped-model biped_terrain
"""

from __future__ import annotations

import csv
import dataclasses
import datetime as _dt
import math
import shlex
import sys
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, TextIO

import numpy as np
import yaml

from agents.bench_draw import DEFAULT_DRAW, draw_suite, fresh_seed, suite_yaml
from agents.config import BenchConfig, eval_env_kwargs, read_yaml
from taga_envs import data
from taga_envs.console import OneLineParser, one_line
from taga_envs.envs.core import CONTROL_DT, episode_succeeded
from taga_envs.envs.mismatch import character_text
from taga_envs.model import NOMINAL, Push
from taga_envs.model.params import NOMINAL_STRIDE_PERIOD

BIPED_COLUMNS = (
    "suite",
    "contender",
    "condition",
    "terrain",
    "push_force",
    "push_phase",
    "slope",
    "seed",
    "success",
    "fell",
    "distance",
    "speed",
    "cost_of_transport",
    "duration",
)
"""Columns of a biped row (``slope`` is None for non-slope terrains, push fields None without a push)."""
PAIR_COLUMNS = (
    "suite",
    "contender",
    "mismatch",
    "phase_offset",
    "seed",
    "locked",
    "time_to_lock",
    "steady_phase_error",
    "step_length_difference",
    "falls",
    "final_hip_distance",
    "duration",
)
"""Columns of a pair row."""
PAIR_CONTENDERS = ("no_coupling", "pulse_only", "analytic")
"""Analytic pair contenders (``analytic`` = ``make_contender("pulse+eq5")``); ``learned`` is added
when ``pair.model`` is set."""
NOMINAL_PERIOD = NOMINAL_STRIDE_PERIOD
"""NOMINAL flat stride period (s): a push at phase p starts ``p * NOMINAL_PERIOD`` after ``start``."""



# --- config: agents.config.BenchConfig --------------------------------------------------------


def load_bench_config(config: str | Path | Mapping[str, Any] | None) -> dict[str, Any]:
    """``BenchConfig.load(config)`` (defaults merged with a YAML path or dict; errors name the
    file and the dotted key) as the plain mapping the suites read."""
    return BenchConfig.load(config).to_dict()


# --- contenders -------------------------------------------------------------------------------


def _load_model(path: str | Path) -> Any:
    """An SB3 ``model.zip`` (behind its frozen ``VecNormalize`` statistics if it was
    trained with ``normalize``: ``agents.ppo.load_policy``), or an RLlib checkpoint (its
    folder, or a run folder holding one): all answer ``predict(obs, deterministic=True)``
    and have ``action_space``."""
    from agents import rllib_backend
    from agents.ppo import load_policy

    path = Path(path)
    if path.is_dir():
        return rllib_backend.RLlibPolicy(path / rllib_backend.CHECKPOINT_DIR
                                         if rllib_backend.is_rllib_run(path) else path)
    return load_policy(path)


def resolve_model(value: str | Path, field: str = "model") -> Path:
    """A model given by name (a shipped one, ``taga_envs.data.names("models")``:
    ``biped_terrain``, ``pair_sync``) or by path (a ``model.zip``, an RLlib run folder) as
    its path; neither raises a ``ValueError`` naming ``field``."""
    path = Path(value)
    if path.exists():
        return path
    return data.resolve("models", str(value), field)


def _run_config(model_path: str | Path) -> dict[str, Any] | None:
    """The run config a model was trained with: ``<name>.config.yaml`` beside ``<name>.zip``
    (how the shipped models in ``taga_envs/data/models/`` keep several), else the ``config.yaml``
    of its folder or the one above."""
    p = Path(model_path).resolve()
    beside = p.with_name(f"{p.stem}.config.yaml")
    # an RLlib run folder (or its checkpoint folder) holds its config.yaml / the one above
    for path in (p / "config.yaml", beside, p.parent / "config.yaml", p.parent.parent / "config.yaml"):
        if path.is_file():
            return yaml.safe_load(path.read_text())
    return None


def _model_env(model_path: str | Path) -> dict[str, Any]:
    """The env kwargs a model is run with: its run config's ``env`` with ``eval.env``'s
    overrides on top (what ``evaluate`` uses, so a setting for deployment, e.g.
    ``residual_gate``, goes in ``eval.env``); ``{}`` without a config."""
    return eval_env_kwargs(_run_config(model_path) or {})


class LearnedCoordinator:
    """A parameter-shared PPO policy as a pair policy: ``act(observations) -> actions``."""

    def __init__(self, model: Any) -> None:
        self.model = model

    def act(self, observations: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Both agents' actions from one batched ``predict`` (deterministic)."""
        agents = list(observations)
        action, _ = self.model.predict(np.stack([observations[a] for a in agents]), deterministic=True)
        return {a: np.asarray(action[i], np.float32).reshape(1) for i, a in enumerate(agents)}

    __call__ = act


# --- biped suite ------------------------------------------------------------------------------


def biped_conditions(cfg: Mapping[str, Any]) -> list[dict[str, Any]]:
    """The suite's conditions: ``{condition, terrain, pushes, slope, push_force, push_phase}``."""
    conds: list[dict[str, Any]] = []
    for g in cfg["slopes"]:
        conds.append(
            {
                "condition": f"slope {100 * g:+.0f}%",
                "terrain": f"slope:{g}@{cfg['slope_start']}",
                "slope": float(g),
            }
        )
    for t in cfg["terrains"]:
        conds.append({"condition": t, "terrain": t})
    for s in cfg["irregular_seeds"]:
        conds.append(
            {"condition": f"irregular seed {s}", "terrain": f"irregular:{s},{cfg['irregular_roughness']}"}
        )
    pushes = cfg.get("pushes")
    if pushes:
        for f in pushes["forces"]:
            for ph in pushes["phases"]:
                start = float(pushes["start"]) + float(ph) * NOMINAL_PERIOD
                conds.append(
                    {
                        "condition": f"push {f:g} N @ {ph:g}",
                        "terrain": "flat",
                        "pushes": (Push(float(f), float(pushes["duration"]), start),),
                        "push_force": float(f),
                        "push_phase": float(ph),
                    }
                )
    for c in conds:
        c.setdefault("pushes", ())
        c.setdefault("slope", None)
        c.setdefault("push_force", None)
        c.setdefault("push_phase", None)
    return conds


def _run_biped_group(
    conds: Sequence[Mapping[str, Any]],
    seed: int,
    steps: int,
    policy: Any,
    action_mode: str,
    init_noise: float,
    action_deadzone: float = 0.0,
) -> list[dict[str, Any]]:
    """One ``TagaBipedVectorEnv`` of all ``conds`` sharing the same pushes, one episode each."""
    from taga_envs.envs.vector import TagaBipedVectorEnv

    env = TagaBipedVectorEnv(
        len(conds),
        [c["terrain"] for c in conds],
        action_mode=action_mode,
        max_episode_steps=steps,
        init_noise=init_noise,
        pushes=list(conds[0]["pushes"]),
        action_deadzone=action_deadzone,
    )
    obs, _ = env.reset(seed=[seed] * len(conds))
    n = len(conds)
    alive = np.ones(n, bool)
    final: list[dict[str, Any]] = [{} for _ in range(n)]
    for _ in range(steps):
        action = (
            np.zeros((n, env.core.n_actions))
            if policy is None
            else policy.predict(obs, deterministic=True)[0]
        )
        obs, _, term, trunc, info = env.step(action)
        for i in np.nonzero(alive & (term | trunc))[0]:
            final[i] = {
                "fell": bool(info["fell"][i] or info["diverged"][i]),
                "distance": float(info["distance"][i]),
                "work": float(info["work"][i]),
                "time": float(info["time"][i]),
                "truncated": bool(trunc[i]),
            }
        alive &= ~(term | trunc)
        if not alive.any():
            break
    weight = NOMINAL.body.total_mass * NOMINAL.body.gravity  # N
    rows = []
    for c, f in zip(conds, final, strict=True):
        dist = f["distance"]
        rows.append(
            {
                "condition": c["condition"],
                "terrain": c["terrain"],
                "push_force": c["push_force"],
                "push_phase": c["push_phase"],
                "slope": c["slope"],
                "seed": seed,
                # The env's rule (curricula use it too): standing still is not walking.
                "success": episode_succeeded(f["truncated"], f["fell"], dist, f["time"], CONTROL_DT),
                "fell": f["fell"],
                "distance": dist,
                "speed": dist / max(f["time"], 1e-9),
                "cost_of_transport": f["work"] / (weight * dist) if dist > 0.1 else math.nan,
                "duration": f["time"],
            }
        )
    return rows


def bench_biped(cfg: Mapping[str, Any],
                progress: Callable[[int], None] | None = None) -> list[dict[str, Any]]:
    """Biped rows for ``fixed_cpg`` and (with ``model``) ``learned``, every condition x seed;
    ``progress(n)`` is called after every ``n`` runs."""
    steps = int(round(cfg["duration"] / CONTROL_DT))
    conds = biped_conditions(cfg)
    contenders: list[tuple[str, Any, str, float]] = [("fixed_cpg", None, "u0+gains", 0.0)]
    if cfg.get("model"):
        model = _load_model(cfg["model"])
        mode = {1: "u0", 9: "u0+gains", 11: "u0+gains+hip"}[int(model.action_space.shape[0])]
        # The dead band the model was trained with is part of its action mapping.
        deadzone = float(_model_env(cfg["model"]).get("action_deadzone", 0.0))
        contenders.append(("learned", model, mode, deadzone))
    groups: dict[tuple, list[dict[str, Any]]] = {}
    for c in conds:
        groups.setdefault(tuple(c["pushes"]), []).append(c)
    rows = []
    for name, policy, mode, deadzone in contenders:
        for seed in cfg["seeds"]:
            for group in groups.values():
                for r in _run_biped_group(group, int(seed), steps, policy, mode, float(cfg["init_noise"]),
                                          deadzone):
                    rows.append({"suite": "biped", "contender": name, **r})
                if progress is not None:
                    progress(len(group))
    return [{k: r[k] for k in BIPED_COLUMNS} for r in rows]


# --- pair suite -------------------------------------------------------------------------------


def _pair_contenders(cfg: Mapping[str, Any]) -> list[tuple[str, dict[str, Any], Any]]:
    from agents.analytic_coupler import make_contender

    out = []
    for name, analytic in (
        ("no_coupling", "no_coupling"),
        ("pulse_only", "pulse_only"),
        ("analytic", "pulse+eq5"),
    ):
        kwargs, policy = make_contender(analytic)
        out.append((name, kwargs, policy))
    if cfg.get("model"):
        kwargs, _ = make_contender("pulse+eq5")
        model_env = _model_env(cfg["model"])
        for key in (
            "pulse",
            "pulse_amplitude",
            "pulse_duration",
            "action_mode",
            "residual_deadzone",
            "residual_delay",
            "residual_gate",
            "gate_slowing",
            "gate_gain_rate",
            "gate_gain_proportional",
            "gate_distance_gain",
            "u0_hip_limit",
            "interaction_start",
            "reward_mode",
            "higher_center",
        ):
            if key in model_env:
                kwargs[key] = model_env[key]
        out.append(("learned", kwargs, LearnedCoordinator(_load_model(cfg["model"]))))
    return out


def bench_pair(cfg: Mapping[str, Any], traces: dict[str, Any] | None = None,
               progress: Callable[[int], None] | None = None) -> list[dict[str, Any]]:
    """Pair rows for every contender x mismatch x phase offset x seed. ``traces`` (a dict, filled
    if given) gets ``contender -> (times, dphi)`` of the first condition, for the plot;
    ``progress(1)`` is called after every run."""
    from taga_envs import pair_v0
    from taga_envs.analysis.sync import phase_difference, summary
    from taga_envs.envs.rollout import rollout

    steps = int(round(cfg["duration"] / CONTROL_DT))
    rows = []
    for name, kwargs, policy in _pair_contenders(cfg):
        for mismatch in cfg["mismatches"]:
            for offset in cfg["phase_offsets"]:
                for seed in cfg["seeds"]:
                    env = pair_v0.parallel_env(
                        **kwargs, character=dict(mismatch), phase_offset=float(offset), max_cycles=steps
                    )
                    rec = rollout(env, policy, seed=int(seed), steps=steps)
                    s = summary(rec, tol=float(cfg["tol"]))
                    if traces is not None and name not in traces:
                        traces[name] = phase_difference(rec)
                    rows.append(
                        {
                            "suite": "pair",
                            "contender": name,
                            "mismatch": character_text(mismatch) or "identical",
                            "phase_offset": float(offset),
                            "seed": int(seed),
                            "locked": s["time_to_lock"] is not None and not s["fell"],
                            "time_to_lock": s["time_to_lock"],
                            "steady_phase_error": s["steady_phase_error"],
                            "step_length_difference": s["step_length_difference"],
                            "falls": int(rec.fell.sum()),
                            "final_hip_distance": s["final_hip_distance"],
                            "duration": s["duration"],
                        }
                    )
                    env.close()
                    if progress is not None:
                        progress(1)
    return rows


# --- report -----------------------------------------------------------------------------------


def _mean(values: Sequence[Any]) -> float | None:
    vals = [float(v) for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]
    return float(np.mean(vals)) if vals else None


def _fmt(v: Any) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.3f}"
    return str(v)


def summarize(rows: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """One summary row per (suite, contender)."""
    out = []
    for suite in ("biped", "pair"):
        for name in dict.fromkeys(r["contender"] for r in rows if r["suite"] == suite):
            sel = [r for r in rows if r["suite"] == suite and r["contender"] == name]
            if suite == "biped":
                out.append(
                    {
                        "suite": suite,
                        "contender": name,
                        "runs": len(sel),
                        "success_rate": _mean([r["success"] for r in sel]),
                        "distance": _mean([r["distance"] for r in sel]),
                        "speed": _mean([r["speed"] for r in sel]),
                        "cost_of_transport": _mean([r["cost_of_transport"] for r in sel]),
                    }
                )
            else:
                out.append(
                    {
                        "suite": suite,
                        "contender": name,
                        "runs": len(sel),
                        "lock_rate": _mean([r["locked"] for r in sel]),
                        "time_to_lock": _mean([r["time_to_lock"] for r in sel]),
                        "abs_steady_phase_error": _mean(
                            [abs(r["steady_phase_error"]) for r in sel if r["steady_phase_error"] is not None]
                        ),
                        "abs_step_length_difference": _mean(
                            [
                                abs(r["step_length_difference"])
                                for r in sel
                                if r["step_length_difference"] is not None
                            ]
                        ),
                        "max_abs_step_length_difference": max(
                            (abs(r["step_length_difference"]) for r in sel
                             if r["step_length_difference"] is not None), default=None),
                        "falls": int(sum(r["falls"] for r in sel)),
                    }
                )
    return out


def head_to_head(rows: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Every contender against the reference of its suite (``fixed_cpg``, ``analytic``) on
    the same runs (condition x seed; mismatch x start phase x seed).

    Biped: runs only the contender walks (``wins``), only the reference walks (``losses``),
    and the conditions of each. Pair: runs both lock and, over those, the mean time to
    lock of each and how often the contender is faster; runs only one of them locks."""
    out: list[dict[str, Any]] = []
    for suite, ref, key, ok in (
        ("biped", "fixed_cpg", ("condition", "seed"), "success"),
        ("pair", "analytic", ("mismatch", "phase_offset", "seed"), "locked"),
    ):
        by = {(r["contender"], *(r[k] for k in key)): r for r in rows if r["suite"] == suite}
        names = dict.fromkeys(r["contender"] for r in rows if r["suite"] == suite)
        if ref not in names:
            continue
        for name in names:
            if name == ref:
                continue
            pairs = [(by[k], by[(ref, *k[1:])]) for k in by if k[0] == name and (ref, *k[1:]) in by]
            only_c = [c for c, r in pairs if c[ok] and not r[ok]]
            only_r = [c for c, r in pairs if r[ok] and not c[ok]]
            row: dict[str, Any] = {"suite": suite, "contender": name, "reference": ref, "runs": len(pairs)}
            if suite == "biped":
                row.update({
                    "wins": len(only_c), "losses": len(only_r),
                    "won_on": ", ".join(dict.fromkeys(c["condition"] for c in only_c)) or "-",
                    "lost_on": ", ".join(dict.fromkeys(c["condition"] for c in only_r)) or "-",
                })
            else:
                both = [(c, r) for c, r in pairs if c[ok] and r[ok]]
                row.update({
                    "both_lock": len(both),
                    "time_to_lock": _mean([c["time_to_lock"] for c, _ in both]),
                    "reference_time_to_lock": _mean([r["time_to_lock"] for _, r in both]),
                    "faster": sum(c["time_to_lock"] < r["time_to_lock"] for c, r in both),
                    "not_later": sum(c["time_to_lock"] <= r["time_to_lock"] for c, r in both),
                    "only_contender_locks": len(only_c), "only_reference_locks": len(only_r),
                })
            out.append(row)
    return out


def _markdown(rows: Sequence[Mapping[str, Any]]) -> str:
    if not rows:
        return ""
    cols = list(rows[0])
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(_fmt(r[c]) for c in cols) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def write_report(
    rows: Sequence[Mapping[str, Any]], out: Path, traces: Mapping[str, Any] | None = None
) -> None:
    """``bench.md``, ``biped.csv``, ``pair.csv`` and the two plots into ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    summary_rows = summarize(rows)
    md = ["# Benchmark: learned vs analytic higher centers\n"]
    for suite, cols in (("biped", BIPED_COLUMNS), ("pair", PAIR_COLUMNS)):
        sel = [r for r in rows if r["suite"] == suite]
        if not sel:
            continue
        with (out / f"{suite}.csv").open("w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=list(cols))
            writer.writeheader()
            writer.writerows(sel)
        summ = [{k: v for k, v in s.items() if k != "suite"} for s in summary_rows if s["suite"] == suite]
        md += [
            f"\n## {suite}: summary\n\n",
            _markdown(summ),
            f"\n## {suite}: head to head on the same runs\n\n",
            _markdown([{k: v for k, v in h.items() if k != "suite"} for h in head_to_head(rows)
                       if h["suite"] == suite]) or "(no reference contender)\n",
            f"\n## {suite}: every run\n\n",
            _markdown([{k: v for k, v in r.items() if k != "suite"} for r in sel]),
        ]
    (out / "bench.md").write_text("".join(md))

    slope_rows = [r for r in rows if r["suite"] == "biped" and r["slope"] is not None]
    if slope_rows:
        fig, ax = plt.subplots(figsize=(5, 3.5))
        for name in dict.fromkeys(r["contender"] for r in slope_rows):
            grades = sorted({r["slope"] for r in slope_rows if r["contender"] == name})
            rate = [
                _mean([r["success"] for r in slope_rows if r["contender"] == name and r["slope"] == g])
                for g in grades
            ]
            ax.plot(100 * np.asarray(grades), rate, "o-", label=name)
        ax.set(xlabel="slope (%)", ylabel="success rate", ylim=(-0.05, 1.05), title="success vs slope")
        ax.legend()
        fig.tight_layout()
        fig.savefig(out / "success_vs_slope.png", dpi=120)
        plt.close(fig)
    if traces:
        fig, ax = plt.subplots(figsize=(6, 3.5))
        for name, (t, d) in traces.items():
            ax.plot(t, d, ".-", label=name)
        ax.set(
            xlabel="time (s)", ylabel="phase difference (cycles)", title="phase difference, first condition"
        )
        ax.axhline(0.0, color="k", lw=0.5)
        ax.legend()
        fig.tight_layout()
        fig.savefig(out / "phase_difference.png", dpi=120)
        plt.close(fig)


SUITE_FILE = "suite.yaml"
"""The conditions a bench run ran, as a bench YAML (``--config`` reads it), in its run folder."""
PROGRESS_STEPS = 10
"""Without a terminal, a progress line on stderr every 1/10 of the runs."""
PREFIX = "taga-envs bench"


class _Progress:
    """Runs done of ``total``: a tqdm counter on a terminal, else a line every tenth; silent
    without a stream."""

    def __init__(self, total: int, stream: TextIO | None) -> None:
        self.total, self.stream, self.done, self.reported = total, stream, 0, 0
        self.bar = None
        if stream is not None and total > 0 and getattr(stream, "isatty", lambda: False)():
            from tqdm import tqdm

            self.bar = tqdm(total=total, file=stream, unit="run", desc=PREFIX, leave=False)

    def __call__(self, n: int) -> None:
        self.done += n
        if self.bar is not None:
            self.bar.update(n)
        elif self.stream is not None and self.total > 0:
            tenth = self.done * PROGRESS_STEPS // self.total
            if tenth > self.reported:
                self.reported = tenth
                print(f"{PREFIX}: {self.done}/{self.total} runs ({100 * self.done // self.total} %)",
                      file=self.stream, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def suite_plan(cfg: Mapping[str, Any]) -> dict[str, tuple[int, list[str]]]:
    """``suite -> (runs per contender, contenders)`` of a resolved bench config (a contender
    ``learned = <model name>``)."""
    plan = {}
    for suite in ("biped", "pair"):
        c = cfg.get(suite)
        if c is None:
            continue
        if suite == "biped":
            runs, names = len(biped_conditions(c)) * len(c["seeds"]), ["fixed_cpg"]
        else:
            runs = len(c["mismatches"]) * len(c["phase_offsets"]) * len(c["seeds"])
            names = list(PAIR_CONTENDERS)
        if c.get("model"):
            names.append(f"learned = {Path(c['model']).stem}")
        plan[suite] = (runs, names)
    return plan


def _runs_text(plan: Mapping[str, tuple[int, list[str]]]) -> str:
    return " and ".join(f"{runs} {suite}" for suite, (runs, _) in plan.items()) + " runs per contender"


def _rerun_line(cfg: Mapping[str, Any]) -> str:
    """How to run a suite file again, with a model flag for each suite it holds."""
    flags = "".join(f" [--{suite}-model NAME_OR_PATH]" for suite in ("biped", "pair") if cfg.get(suite))
    return f"Run it: taga-envs bench --config THIS_FILE{flags}"


def _conditions(cfg: Mapping[str, Any]) -> dict[str, Any]:
    """The suite part of a config (``name``, ``biped``, ``pair``), models left out."""
    out: dict[str, Any] = {"name": cfg["name"]}
    for suite in ("biped", "pair"):
        c = cfg.get(suite)
        out[suite] = None if c is None else {k: v for k, v in c.items() if k != "model"}
    return out


def _all_defaults(config: str | Path | Mapping[str, Any] | None) -> bool:
    """Whether ``config`` sets no condition: nothing, or only ``out_dir``, ``name`` and models."""
    raw = read_yaml(Path(config)) if isinstance(config, (str, Path)) else (config or {})
    return all(k in ("out_dir", "name") or (k in ("biped", "pair") and isinstance(v, Mapping)
                                               and set(v) <= {"model"}) for k, v in raw.items())


def drawn_suite(config: str | Path | Mapping[str, Any], seed: int | None = None,
                origin: str | None = None) -> tuple[dict[str, Any], str]:
    """The suite a config with a ``draw:`` block draws with ``seed`` (default: the block's,
    else a fresh one): ``(config, yaml_text)``, the config with its models and ``out_dir``,
    the text its conditions as bench YAML under a header naming the command (``origin``,
    e.g. ``--draw``; default ``--config <path>``) and the seed."""
    spec = BenchConfig.load(config)
    if spec.draw is None:
        raise ValueError(f"{config if isinstance(config, (str, Path)) else '<dict>'}: no draw: block "
                         "(a plain suite runs with --config)")
    seed = spec.draw.seed if seed is None else seed
    seed = fresh_seed() if seed is None else seed
    suite = draw_suite(spec.draw, seed, f"{spec.name}_s{seed}")
    full = {**suite, "out_dir": spec.out_dir}
    for name in ("biped", "pair"):
        model = getattr(spec, name).model if getattr(spec, name) is not None else None
        if model and suite[name] is None:
            raise ValueError(f"{name}.model: the draw draws no {name} suite (draw.{name}: null)")
        if model:
            full[name] = {**suite[name], "model": model}
    cfg = BenchConfig.load(full).to_dict()  # the drawn conditions checked as any suite's
    if origin is None:
        origin = f"--config {config}" if isinstance(config, (str, Path)) else None
    command = (f"taga-envs bench {origin} --seed {seed}" if origin
               else f"agents.benchmark.bench(<dict>, seed={seed})")
    cfg["draw"] = {"seed": seed, "command": command}  # in results.json: how the suite was drawn
    default = dataclasses.replace(spec.draw, seed=None) == DEFAULT_DRAW
    given = origin.split(" ", 1)[1] if origin and " " in origin else "the <dict>"  # "--draw FILE"
    family = ("the default draw, agents.bench_draw.DEFAULT_DRAW" if default
              else f"the draw: block of {given}")
    header = [f"Bench suite drawn by `{command}`:",
              f"{family}, with numpy.random.default_rng([{seed}, stream]);",
              f"{_runs_text(suite_plan(cfg))}.", _rerun_line(cfg)]
    return cfg, suite_yaml(suite, header)


def bench(config: str | Path | Mapping[str, Any] | None = None, *, seed: int | None = None,
          log: TextIO | None = None, origin: str | None = None) -> list[dict[str, Any]]:
    """Run the benchmark; returns every row (``BIPED_COLUMNS`` / ``PAIR_COLUMNS``).

    A config with a ``draw:`` block runs the suite drawn with ``seed`` (``drawn_suite``).
    Models (``biped.model``, ``pair.model``) are shipped names or paths (``resolve_model``).
    With ``out_dir``, writes the report to ``<out_dir>/<name>-<timestamp>/`` (the path is in
    ``bench.last_run_dir``), ``suite.yaml`` included. With ``log`` (a stream: the command
    line's stderr), says what it runs (the suites, runs per contender, the models, where
    results go; ``origin`` says where the config came from) and how far it is."""
    if BenchConfig.load(config).draw is not None:
        cfg, suite_text = drawn_suite(config, seed, origin)  # type: ignore[arg-type]
    else:
        if seed is not None:
            raise ValueError("seed: only a config with a draw: block takes a seed")
        cfg = load_bench_config(config)
        suite_text = suite_yaml(_conditions(cfg), [
            f"The conditions of a bench run ({origin or 'from Python'}); {_runs_text(suite_plan(cfg))}.",
            _rerun_line(cfg)])
    for suite in ("biped", "pair"):
        if cfg[suite] is not None and cfg[suite].get("model"):
            cfg[suite]["model"] = str(resolve_model(cfg[suite]["model"], f"{suite}.model"))
    run_dir = None
    if cfg["out_dir"]:
        stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S-%f")
        run_dir = Path(cfg["out_dir"]) / f"{cfg['name']}-{stamp}"
    plan = suite_plan(cfg)
    if log is not None:
        where = origin or ("a config" if config is not None else "no config")
        if "draw" in cfg:
            where = f"`{cfg['draw']['command']}`"
        elif config is None or _all_defaults(config):
            where += " (all defaults)"
        suites = "; ".join(f"{suite}: {runs} runs x {len(names)} contender{'s' * (len(names) > 1)} "
                           f"({', '.join(names)})" for suite, (runs, names) in plan.items())
        print(f"{PREFIX}: {cfg['name']} from {where}: {suites}", file=log)
        print(f"{PREFIX}: results into {run_dir if run_dir else 'the returned rows only (no out_dir)'}",
              file=log, flush=True)
    progress = _Progress(sum(runs * len(names) for runs, names in plan.values()), log)
    rows: list[dict[str, Any]] = []
    traces: dict[str, Any] = {}
    try:
        if cfg["biped"] is not None:
            rows += bench_biped(cfg["biped"], progress)
        if cfg["pair"] is not None:
            rows += bench_pair(cfg["pair"], traces, progress)
    finally:
        progress.close()
    if run_dir is not None:
        write_report(rows, run_dir, traces)
        write_results(rows, cfg, run_dir / RESULTS_FILE)
        (run_dir / SUITE_FILE).write_text(suite_text, encoding="utf-8", newline="\n")
        bench.last_run_dir = run_dir  # type: ignore[attr-defined]
    return rows


RESULTS_FILE = "results.json"
"""The machine-readable record of a bench run, beside ``bench.md`` in its run folder;
``results/bench_<suite>.json`` are committed copies that ``taga-envs report`` tabulates."""


def results_record(rows: Sequence[Mapping[str, Any]], cfg: Mapping[str, Any]) -> dict[str, Any]:
    """What a bench run found and what it ran: the resolved config (model paths as given,
    with their content digests), the provenance, the summaries, the head-to-head rows and
    every run's row. Floats are JSON numbers; NaN is written as ``None``."""
    from taga_envs.provenance import file_digest, provenance

    models = {}
    for suite in ("biped", "pair"):
        model = (cfg.get(suite) or {}).get("model")
        if model:
            path = Path(model)
            zip_path = path if path.suffix == ".zip" or path.is_dir() else path.with_suffix(".zip")
            models[suite] = {"name": path.stem,
                             "sha256": file_digest(zip_path) if zip_path.is_file() else None}
    config = {k: v for k, v in cfg.items() if k != "out_dir"}
    for suite in ("biped", "pair"):
        if config.get(suite) and config[suite].get("model"):
            config[suite] = {**config[suite], "model": Path(config[suite]["model"]).name}
    return _finite({
        "kind": "bench",
        "name": cfg["name"],
        "config": config,
        "models": models,
        **provenance(),
        "summary": summarize(rows),
        "head_to_head": head_to_head(rows),
        "rows": [dict(r) for r in rows],
    })


def _finite(value: Any) -> Any:
    """``value`` with NaN and infinities replaced by ``None`` (strict JSON) and tuples as lists."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, Mapping):
        return {str(k): _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    if isinstance(value, np.generic):
        return _finite(value.item())
    return value


def write_results(rows: Sequence[Mapping[str, Any]], cfg: Mapping[str, Any], path: Path) -> None:
    """``results_record`` as indented JSON at ``path``."""
    import json

    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(results_record(rows, cfg), indent=1, allow_nan=False) + "\n")


def build_parser() -> OneLineParser:
    """The ``taga-envs bench`` command line."""
    parser = OneLineParser(prog=PREFIX, description=__doc__.split("\n\n")[0])
    which = parser.add_mutually_exclusive_group()
    which.add_argument("--suite", metavar="NAME", help="a shipped suite by name "
                       f"({', '.join(data.names('suites')) or 'none'}) or a bench YAML's path")
    which.add_argument("--config", metavar="FILE",
                       help="a bench YAML; one with a draw: block draws its suite")
    which.add_argument("--draw", nargs="?", const="", metavar="FILE",
                       help="draw a fresh suite: of the default family, or of FILE's draw: block")
    parser.add_argument("--seed", type=int, default=None,
                        help="the draw's seed (default: the draw: block's, else a fresh one, reported)")
    parser.add_argument("--dry-run", action="store_true",
                        help="write the drawn suite's YAML into --out-dir, print its path, run nothing")
    parser.add_argument("--out-dir", default="runs", help="the run folders' parent (default runs)")
    parser.add_argument("--biped-model", metavar="NAME_OR_PATH",
                        help="the learned biped contender: a shipped model's name or a model.zip")
    parser.add_argument("--pair-model", metavar="NAME_OR_PATH",
                        help="the learned pair coordinator: a shipped model's name or a model.zip")
    return parser


def _config_of(args: Any) -> tuple[dict[str, Any], str]:
    """The raw config the flags name and where it came from (``--suite heldout``, ...)."""
    if args.suite is not None:
        path = data.resolve("suites", args.suite, "--suite")
        return read_yaml(path), f"--suite {shlex.quote(args.suite)}"
    if args.draw is not None:
        if args.draw == "":
            return {"name": "drawn", "draw": {}}, "--draw"
        raw = read_yaml(Path(args.draw))
        if raw.get("draw") is None:
            raise ValueError(f"{args.draw}: --draw takes a config with a draw: block "
                             "(a plain suite runs with --config)")
        return raw, f"--draw {shlex.quote(args.draw)}"
    if args.config is not None:
        return read_yaml(Path(args.config)), f"--config {shlex.quote(args.config)}"  # duplicate keys refused
    return {}, "no config"


def main(argv: Sequence[str] | None = None) -> int:
    """``taga-envs bench [--suite NAME | --config FILE | --draw [FILE]] [--seed S] [--dry-run]
    [--out-dir DIR] [--biped-model NAME_OR_PATH] [--pair-model NAME_OR_PATH]``: the summary
    tables and the run folder on stdout; what runs, and progress, on stderr."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        raw, origin = _config_of(args)
        drawing = raw.get("draw") is not None
        if not drawing and (args.seed is not None or args.dry_run):
            parser.error(f"{'--seed' if args.seed is not None else '--dry-run'} needs a draw "
                         "(--draw, or a config with a draw: block)")
        raw = dict(raw)
        raw.setdefault("out_dir", args.out_dir)
        for suite, model, flag in (("biped", args.biped_model, "--biped-model"),
                                   ("pair", args.pair_model, "--pair-model")):
            if not model:
                continue
            if suite in raw and raw[suite] is None:
                raise ValueError(f"{flag}: the suite has no {suite} part ({suite}: null)")
            raw[suite] = {**(raw.get(suite) or {}), "model": str(resolve_model(model, flag))}
        if args.dry_run:
            cfg, text = drawn_suite({**raw, "out_dir": None}, args.seed, origin)
            path = Path(args.out_dir) / f"{cfg['name']}.yaml"
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text, encoding="utf-8", newline="\n")  # the same bytes on any OS
            print(path)
            return 0
        rows = bench(raw, seed=args.seed, log=sys.stderr, origin=origin)
    except ValueError as exc:
        parser.exit(2, f"{parser.prog}: error: {one_line(exc)}\n")  # YAML errors span lines
    summ = summarize(rows)
    for suite in ("biped", "pair"):
        print(_markdown([r for r in summ if r["suite"] == suite]))
    print(getattr(bench, "last_run_dir", ""))
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
