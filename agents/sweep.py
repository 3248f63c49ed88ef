"""Ray Tune sweeps over a train YAML: ``taga-envs sweep --config FILE --out-dir DIR``.

A sweep YAML names a train config (SB3 or RLlib backend), a search space of dotted keys
into it, the metric to rank trials by and an early-stopping scheduler::

    train: ../train/tiny_biped.yaml       # relative to the sweep file
    name: tiny
    metric: episode_return_mean           # reported after every rollout / iteration
    mode: max
    num_samples: 2                        # trials (grid values multiply them)
    cpus_per_trial: 1
    scheduler: {type: asha, grace_period: 1, reduction_factor: 2}
    search_space:
      ppo.learning_rate: {loguniform: [1.0e-4, 1.0e-3]}
      seed: {choice: [0, 1, 2]}
      env.reward_weights.alive: {uniform: [1.0, 3.0]}

Each trial is one ``agents.ppo.train`` run in ``DIR/runs/<trial>``; the sweep writes
``DIR/results.csv`` and ``DIR/results.md`` (one row per trial, best first) and
``DIR/best.yaml`` (the best trial's resolved train config, ready for ``taga-envs train``).
Run the same command again after an interrupt: Tune resumes the unfinished trials.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from agents.config import METRIC, SweepConfig
from taga_envs.console import EXIT_USAGE, OneLineParser, one_line


def load_sweep(path: str | Path) -> SweepConfig:
    """The validated sweep config (``agents.config.SweepConfig``); ``train`` resolved to an
    absolute path, errors naming the file and the dotted key."""
    return SweepConfig.load(path)


def _nest(flat: Mapping[str, Any]) -> dict[str, Any]:
    """``{"ppo.learning_rate": x}`` -> ``{"ppo": {"learning_rate": x}}``."""
    out: dict[str, Any] = {}
    for dotted, value in flat.items():
        node = out
        *heads, last = dotted.split(".")
        for head in heads:
            node = node.setdefault(head, {})
        node[last] = value
    return out


def _tune_space(space: Mapping[str, Any]) -> dict[str, Any]:
    from ray import tune

    samplers = {"choice": tune.choice, "grid": tune.grid_search,
                "uniform": lambda a: tune.uniform(*a), "loguniform": lambda a: tune.loguniform(*a),
                "randint": lambda a: tune.randint(*a)}
    out = {}
    for key, spec in space.items():
        if isinstance(spec, Mapping):
            kind, args = next(iter(spec.items()))
            out[key] = samplers[kind](args)
        else:
            out[key] = spec
    return out


def _trial(params: dict[str, Any], *, train_config: str, runs_dir: str) -> None:
    """One Tune trial: a training run with the sampled overrides, reporting after every
    rollout (SB3) or iteration (RLlib)."""
    from ray import tune

    from agents import ppo

    trial = tune.get_context().get_trial_id()
    # agents.ppo.train merges these into the train config, nested keys included.
    overrides = {**_nest(params), "out_dir": str(Path(runs_dir) / trial), "progress_bar": False}

    def report(metrics: Mapping[str, Any]) -> None:
        value = metrics.get(METRIC)
        tune.report({**{k: v for k, v in metrics.items() if v is not None},
                     METRIC: float(value) if value is not None else float("nan")})

    ppo.train(train_config, overrides, report=report)


def _scheduler(sweep: SweepConfig) -> Any:
    from ray.tune.schedulers import ASHAScheduler

    spec = sweep.scheduler
    if spec.type == "none":
        return None
    return ASHAScheduler(time_attr="training_iteration", grace_period=spec.grace_period,
                         reduction_factor=spec.reduction_factor, max_t=spec.max_t)


def run_sweep(config: str | Path, out_dir: str | Path) -> Path:
    """Run (or resume) a sweep; return ``out_dir`` with the result files."""
    from taga_envs.extras import require_ray

    ray = require_ray()
    from ray import tune

    sweep = load_sweep(config)
    out_dir = Path(out_dir).resolve()
    runs_dir = out_dir / "runs"
    runs_dir.mkdir(parents=True, exist_ok=True)
    if not ray.is_initialized():
        ray.init(include_dashboard=False, log_to_driver=False)
    trainable = tune.with_resources(
        tune.with_parameters(_trial, train_config=sweep.train, runs_dir=str(runs_dir)),
        {"cpu": sweep.cpus_per_trial})
    experiment = out_dir / sweep.name
    if tune.Tuner.can_restore(str(experiment)):
        tuner = tune.Tuner.restore(str(experiment), trainable=trainable, resume_unfinished=True,
                                   restart_errored=True)
    else:
        from ray.tune.search.basic_variant import BasicVariantGenerator

        tuner = tune.Tuner(
            trainable,
            param_space=_tune_space(sweep.search_space),
            tune_config=tune.TuneConfig(metric=sweep.metric, mode=sweep.mode,
                                        num_samples=sweep.num_samples, scheduler=_scheduler(sweep),
                                        search_alg=BasicVariantGenerator(random_state=sweep.seed)),
            run_config=tune.RunConfig(name=sweep.name, storage_path=str(out_dir), verbose=0),
        )
    results = tuner.fit()
    write_results(results, sweep, out_dir)
    return out_dir


def write_results(results: Any, sweep: SweepConfig, out_dir: Path) -> None:
    """``results.csv``, ``results.md`` (best first) and ``best.yaml``."""
    metric, sign = sweep.metric, (-1.0 if sweep.mode == "max" else 1.0)
    keys = sorted(sweep.search_space)
    rows = []
    for result in results:
        m = result.metrics or {}
        value = m.get(metric)
        rows.append({"trial": m.get("trial_id", ""), **{k: result.config.get(k) for k in keys},
                     metric: value, "iterations": m.get("training_iteration"),
                     "status": "error" if result.error else "done", "path": result.path})
    rows.sort(key=lambda r: sign * r[metric] if isinstance(r[metric], (int, float))
              and math.isfinite(r[metric]) else math.inf)
    columns = ["trial", *keys, metric, "iterations", "status"]
    with (out_dir / "results.csv").open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    for r in rows:
        lines.append("| " + " | ".join(_cell(r.get(c)) for c in columns) + " |")
    (out_dir / "results.md").write_text(f"# Sweep {sweep.name} ({sweep.mode} {metric})\n\n"
                                        + "\n".join(lines) + "\n")
    best = next((r for r in rows if r["status"] == "done"), None)
    if best is not None:
        configs = sorted((out_dir / "runs" / best["trial"]).glob("*/config.yaml"))
        if configs:
            cfg = yaml.safe_load(configs[-1].read_text())
            cfg["name"] = f"{sweep.name}_best"
            cfg["out_dir"] = "runs"
            (out_dir / "best.yaml").write_text(
                f"# Best trial {best['trial']} of sweep {sweep.name}: {metric} = {_cell(best[metric])}\n"
                + yaml.safe_dump(cfg, sort_keys=False))


def _cell(value: Any) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def main(argv: Sequence[str] | None = None) -> int:
    parser = OneLineParser(prog="taga-envs sweep", description=__doc__.splitlines()[0])
    parser.add_argument("--config", required=True, help="configs/sweep/NAME.yaml")
    parser.add_argument("--out-dir", required=True, help="results folder (run again to resume)")
    args = parser.parse_args(argv)
    try:
        print(run_sweep(args.config, args.out_dir))
    except ValueError as exc:
        parser.exit(EXIT_USAGE, f"{parser.prog}: error: {one_line(exc)}\n")
    return 0
