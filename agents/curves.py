"""Learning curves of a PPO run folder: episode reward and success against env steps.

Read from what ``agents.ppo.train`` already logs: the TensorBoard events under ``tb/``
(``rollout/ep_rew_mean``, ``rollout/success_rate``: training episodes, means over SB3's
last 100; ``eval/mean_reward``, ``eval/success_rate``: the held-out eval envs,
``EvalCallback``), with ``eval/evaluations.npz`` as the eval source where the events hold
no eval scalars. Steps are SB3 env steps over all envs (pair: agent steps).

    taga-envs curves RUN_DIR [RUN_DIR ...] [--out FILE.png] [--json FILE.json]

With several run folders (seeds of one config) each run is drawn thin and their mean
(on the union of their logged steps, each run interpolated, within the steps all reached)
bold, with the min-max band.
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from taga_envs.console import EXIT_USAGE, OneLineParser, one_line

CURVE_TAGS = {
    "train_reward": "rollout/ep_rew_mean",
    "train_success": "rollout/success_rate",
    "eval_reward": "eval/mean_reward",
    "eval_success": "eval/success_rate",
}
"""Curve name -> TensorBoard scalar tag."""


def _event_scalars(tb_dir: Path) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Every scalar tag of the event files under ``tb_dir``: ``tag -> (steps, values)``,
    sorted by step (later files win on repeated steps)."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    merged: dict[str, dict[int, float]] = {}
    for events in sorted(tb_dir.rglob("events.out.tfevents.*")):
        acc = EventAccumulator(str(events), size_guidance={"scalars": 0})
        acc.Reload()
        for tag in acc.Tags().get("scalars", []):
            merged.setdefault(tag, {}).update({int(e.step): float(e.value) for e in acc.Scalars(tag)})
    out = {}
    for tag, points in merged.items():
        steps = np.array(sorted(points), dtype=np.int64)
        out[tag] = (steps, np.array([points[s] for s in steps]))
    return out


def _npz_eval(path: Path) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """``eval_reward`` / ``eval_success`` from ``EvalCallback``'s ``evaluations.npz``."""
    data = np.load(path)
    steps = data["timesteps"].astype(np.int64)
    out = {"eval_reward": (steps, data["results"].mean(axis=1))}
    if "successes" in data.files and data["successes"].size:
        out["eval_success"] = (steps, data["successes"].astype(np.float64).mean(axis=1))
    return out


def _stage_dirs(run_dir: Path) -> list[Path]:
    """The ``stage<k>-<name>/`` run folders of a staged run, in stage order (none otherwise)."""
    found = [(int(match[1]), p) for p in run_dir.glob("stage*-*")
             if p.is_dir() and (match := re.fullmatch(r"stage(\d+)-.+", p.name))]
    return [p for _, p in sorted(found)]


def learning_curves(run_dir: str | Path) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """``name -> (env steps, values)`` for the ``CURVE_TAGS`` names a run logged. A staged
    run's stages follow one another: each stage's steps start where the previous stage's
    training ended (SB3 counts every stage from 0)."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise ValueError(f"{run_dir}: not a run folder")
    stages = _stage_dirs(run_dir)
    if stages and not (run_dir / "tb").is_dir():
        parts: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {}
        offset = 0
        for stage in stages:
            for name, (steps, values) in learning_curves(stage).items():
                parts.setdefault(name, []).append((steps + offset, values))
            offset += int(json.loads((stage / "training.json").read_text())["steps"])
        return {name: (np.concatenate([s for s, _ in runs]), np.concatenate([v for _, v in runs]))
                for name, runs in parts.items()}
    scalars = _event_scalars(run_dir / "tb") if (run_dir / "tb").is_dir() else {}
    curves = {name: scalars[tag] for name, tag in CURVE_TAGS.items() if tag in scalars}
    npz = run_dir / "eval" / "evaluations.npz"
    if npz.is_file():
        for name, curve in _npz_eval(npz).items():
            curves.setdefault(name, curve)
    if not curves:
        raise ValueError(f"{run_dir}: no training logs (tb/ events or eval/evaluations.npz)")
    return curves


def _label_axes(ax: Any, label: str) -> None:
    ax.set_xlabel("env steps", fontsize=9)
    ax.set_ylabel(label, fontsize=9)
    ax.grid(True, lw=0.3, alpha=0.5)
    if ax.lines:
        ax.legend(fontsize=8, frameon=False)


def _save(fig: Any, ax_success: Any, title: str, path: str | Path) -> Path:
    ax_success.set_ylim(-0.05, 1.05)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, format="png")
    return path


def plot_curves(curves: dict[str, tuple[np.ndarray, np.ndarray]], path: str | Path, title: str = "") -> Path:
    """Two panels, reward and success rate against env steps (training and eval)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11.0, 4.0), dpi=100)
    FigureCanvasAgg(fig)
    ax_r, ax_s = fig.subplots(1, 2)
    for ax, kind, label in ((ax_r, "reward", "episode return"), (ax_s, "success", "success rate")):
        for split, style in (("train", "-"), ("eval", "o-")):
            curve = curves.get(f"{split}_{kind}")
            if curve is not None:
                ax.plot(curve[0], curve[1], style, ms=3, lw=1.2, label=f"{split}"
                        + (" (mean of last 100 episodes)" if split == "train" else " (held-out seeds)"))
        _label_axes(ax, label)
    return _save(fig, ax_s, title, path)


def seed_band(runs: Sequence[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                                       np.ndarray]:
    """``(steps, mean, low, high)`` of one curve over several runs: every run interpolated
    onto the union of their steps up to the last step all runs reached."""
    end = min(int(steps[-1]) for steps, _ in runs)
    grid = np.unique(np.concatenate([steps[steps <= end] for steps, _ in runs]))
    values = np.stack([np.interp(grid, steps, vals) for steps, vals in runs])
    return grid, values.mean(axis=0), values.min(axis=0), values.max(axis=0)


def plot_seed_curves(runs: Sequence[dict[str, tuple[np.ndarray, np.ndarray]]], labels: Sequence[str],
                     path: str | Path, title: str = "") -> Path:
    """Reward and success against env steps for several runs of one config (seeds): each
    run thin, the mean bold with the min-max band (training curves; eval curves dotted)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11.0, 4.0), dpi=100)
    FigureCanvasAgg(fig)
    ax_r, ax_s = fig.subplots(1, 2)
    for ax, kind, label in ((ax_r, "reward", "episode return"), (ax_s, "success", "success rate")):
        for split, color in (("train", "C0"), ("eval", "C3")):
            name = f"{split}_{kind}"
            present = [(run[name], lab) for run, lab in zip(runs, labels, strict=True) if name in run]
            for (steps, values), _ in present:
                ax.plot(steps, values, color=color, lw=0.6, alpha=0.45)
            if present:
                grid, mean, low, high = seed_band([curve for curve, _ in present])
                ax.fill_between(grid, low, high, color=color, alpha=0.15, lw=0)
                label_text = f"{split}: mean of {len(present)} seeds"
                if split == "eval":
                    label_text += " (held-out)"
                ax.plot(grid, mean, color=color, lw=1.8, label=label_text)
        _label_axes(ax, label)
    return _save(fig, ax_s, title, path)


def main(argv: Sequence[str] | None = None) -> int:
    """``curves RUN_DIR [RUN_DIR ...] [--out PNG] [--json FILE]``."""
    parser = OneLineParser(prog="taga-envs curves", description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir", nargs="+", help="one run folder, or several (seeds of one config)")
    parser.add_argument("--out", default=None, help="PNG path (default FIRST_RUN_DIR/curves.png)")
    parser.add_argument("--json", default=None, help="also write the curves as JSON")
    args = parser.parse_args(argv)
    run_dirs = [Path(d) for d in args.run_dir]
    try:
        runs = [learning_curves(d) for d in run_dirs]
    except ValueError as exc:
        parser.exit(EXIT_USAGE, f"{parser.prog}: error: {one_line(exc)}\n")
    target = args.out or run_dirs[0] / "curves.png"
    if len(runs) == 1:
        out = plot_curves(runs[0], target, title=run_dirs[0].name)
    else:
        out = plot_seed_curves(runs, [d.name for d in run_dirs], target,
                               title=f"{len(runs)} runs: " + ", ".join(d.name for d in run_dirs))
    if args.json:
        data = {d.name: {k: {"steps": s.tolist(), "values": v.tolist()} for k, (s, v) in run.items()}
                for d, run in zip(run_dirs, runs, strict=True)}
        Path(args.json).write_text(json.dumps(data if len(runs) > 1 else data[run_dirs[0].name], indent=1))
    print(out)
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
