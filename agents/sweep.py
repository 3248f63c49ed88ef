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

import argparse
import csv
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

SWEEP_KEYS = ("train", "name", "metric", "mode", "num_samples", "cpus_per_trial", "scheduler",
              "search_space", "seed")
SAMPLERS = ("choice", "uniform", "loguniform", "randint", "grid")
SCHEDULER_KEYS = ("type", "grace_period", "reduction_factor", "max_t")
METRIC = "episode_return_mean"


def _fail(source: str, key: str, detail: str) -> ValueError:
    return ValueError(f"{source}: {key}: {detail}")


def _positive_int(source: str, key: str, value: Any, default: int) -> int:
    value = default if value is None else value
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise _fail(source, key, f"must be an integer >= 1, got {value!r}")
    return value


def _check_sampler(source: str, key: str, spec: Any) -> None:
    if not isinstance(spec, Mapping):
        return  # a fixed value
    if len(spec) != 1 or next(iter(spec)) not in SAMPLERS:
        raise _fail(source, f"search_space.{key}",
                    f"must be a value or one of {{{', '.join(SAMPLERS)}: ...}}")
    kind, args = next(iter(spec.items()))
    if not isinstance(args, list) or not args:
        raise _fail(source, f"search_space.{key}.{kind}", f"must be a non-empty list, got {args!r}")
    if kind in ("uniform", "loguniform", "randint"):
        ok = len(args) == 2 and all(isinstance(a, (int, float)) and not isinstance(a, bool)
                                    and math.isfinite(a) for a in args) and args[0] < args[1]
        if not ok or (kind == "loguniform" and args[0] <= 0):
            raise _fail(source, f"search_space.{key}.{kind}",
                        f"must be [low, high] with low < high, got {args!r}")


def load_sweep(path: str | Path) -> dict[str, Any]:
    """The validated sweep config; ``train`` resolved to an absolute path."""
    path = Path(path)
    source = str(path)
    if not path.is_file():
        raise ValueError(f"{source}: sweep config not found")
    raw = yaml.safe_load(path.read_text()) or {}
    if not isinstance(raw, Mapping):
        raise ValueError(f"{source}: the sweep config must be a mapping")
    unknown = sorted(set(raw) - set(SWEEP_KEYS))
    if unknown:
        raise _fail(source, unknown[0], f"unknown key (allowed: {', '.join(SWEEP_KEYS)})")
    if "train" not in raw:
        raise _fail(source, "train", "is required (the train YAML to sweep over)")
    train = Path(str(raw["train"]))
    train = (train if train.is_absolute() else path.parent / train).resolve()
    if not train.is_file():
        raise _fail(source, "train", f"file {raw['train']!r} not found")
    mode = raw.get("mode", "max")
    if mode not in ("max", "min"):
        raise _fail(source, "mode", f"must be max or min, got {mode!r}")
    space = raw.get("search_space") or {}
    if not isinstance(space, Mapping):
        raise _fail(source, "search_space", "must be a mapping of dotted keys")
    for key, spec in space.items():
        _check_sampler(source, str(key), spec)
    scheduler = raw.get("scheduler") or {"type": "asha"}
    if not isinstance(scheduler, Mapping) or scheduler.get("type") not in ("asha", "none"):
        raise _fail(source, "scheduler.type", "must be asha or none")
    for key in set(scheduler) - set(SCHEDULER_KEYS):
        raise _fail(source, f"scheduler.{key}", f"unknown key (allowed: {', '.join(SCHEDULER_KEYS)})")
    name = raw.get("name", path.stem)
    if not isinstance(name, str) or not name or "/" in name:
        raise _fail(source, "name", f"must be a non-empty string without '/', got {name!r}")
    return {
        "source": source, "train": str(train), "name": name,
        "metric": str(raw.get("metric", METRIC)), "mode": mode,
        "num_samples": _positive_int(source, "num_samples", raw.get("num_samples"), 1),
        "cpus_per_trial": _positive_int(source, "cpus_per_trial", raw.get("cpus_per_trial"), 1),
        "scheduler": dict(scheduler), "search_space": dict(space),
        "seed": _positive_int(source, "seed", raw.get("seed"), 1),
    }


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


def _scheduler(sweep: Mapping[str, Any]) -> Any:
    from ray.tune.schedulers import ASHAScheduler

    spec = sweep["scheduler"]
    if spec["type"] == "none":
        return None
    return ASHAScheduler(time_attr="training_iteration", grace_period=int(spec.get("grace_period", 1)),
                         reduction_factor=float(spec.get("reduction_factor", 2)),
                         max_t=int(spec.get("max_t", 10**6)))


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
        tune.with_parameters(_trial, train_config=sweep["train"], runs_dir=str(runs_dir)),
        {"cpu": sweep["cpus_per_trial"]})
    experiment = out_dir / sweep["name"]
    if tune.Tuner.can_restore(str(experiment)):
        tuner = tune.Tuner.restore(str(experiment), trainable=trainable, resume_unfinished=True,
                                   restart_errored=True)
    else:
        from ray.tune.search.basic_variant import BasicVariantGenerator

        tuner = tune.Tuner(
            trainable,
            param_space=_tune_space(sweep["search_space"]),
            tune_config=tune.TuneConfig(metric=sweep["metric"], mode=sweep["mode"],
                                        num_samples=sweep["num_samples"], scheduler=_scheduler(sweep),
                                        search_alg=BasicVariantGenerator(random_state=sweep["seed"])),
            run_config=tune.RunConfig(name=sweep["name"], storage_path=str(out_dir), verbose=0),
        )
    results = tuner.fit()
    write_results(results, sweep, out_dir)
    return out_dir


def write_results(results: Any, sweep: Mapping[str, Any], out_dir: Path) -> None:
    """``results.csv``, ``results.md`` (best first) and ``best.yaml``."""
    metric, sign = sweep["metric"], (-1.0 if sweep["mode"] == "max" else 1.0)
    keys = sorted(sweep["search_space"])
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
    (out_dir / "results.md").write_text(f"# Sweep {sweep['name']} ({sweep['mode']} {metric})\n\n"
                                        + "\n".join(lines) + "\n")
    best = next((r for r in rows if r["status"] == "done"), None)
    if best is not None:
        configs = sorted((out_dir / "runs" / best["trial"]).glob("*/config.yaml"))
        if configs:
            cfg = yaml.safe_load(configs[-1].read_text())
            cfg["name"] = f"{sweep['name']}_best"
            cfg["out_dir"] = "runs"
            (out_dir / "best.yaml").write_text(
                f"# Best trial {best['trial']} of sweep {sweep['name']}: {metric} = {_cell(best[metric])}\n"
                + yaml.safe_dump(cfg, sort_keys=False))


def _cell(value: Any) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="taga-envs sweep", description=__doc__.splitlines()[0])
    parser.add_argument("--config", required=True, help="configs/sweep/NAME.yaml")
    parser.add_argument("--out-dir", required=True, help="results folder (run again to resume)")
    args = parser.parse_args(argv)
    try:
        print(run_sweep(args.config, args.out_dir))
    except ValueError as exc:
        parser.exit(2, f"error: {exc}\n")
    return 0
