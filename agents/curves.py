"""Learning curves of a PPO run folder: episode reward and success against env steps.

Read from what ``agents.ppo.train`` already logs: the TensorBoard events under ``tb/``
(``rollout/ep_rew_mean``, ``rollout/success_rate``: training episodes, means over SB3's
last 100; ``eval/mean_reward``, ``eval/success_rate``: the held-out eval envs,
``EvalCallback``), with ``eval/evaluations.npz`` as the eval source where the events hold
no eval scalars. Steps are SB3 env steps over all envs (pair: agent steps).

    taga-envs curves RUN_DIR [--out FILE.png] [--json FILE.json]
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np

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


def learning_curves(run_dir: str | Path) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """``name -> (env steps, values)`` for the ``CURVE_TAGS`` names a run logged."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise ValueError(f"{run_dir}: not a run folder")
    scalars = _event_scalars(run_dir / "tb") if (run_dir / "tb").is_dir() else {}
    curves = {name: scalars[tag] for name, tag in CURVE_TAGS.items() if tag in scalars}
    npz = run_dir / "eval" / "evaluations.npz"
    if npz.is_file():
        for name, curve in _npz_eval(npz).items():
            curves.setdefault(name, curve)
    if not curves:
        raise ValueError(f"{run_dir}: no training logs (tb/ events or eval/evaluations.npz)")
    return curves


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
        ax.set_xlabel("env steps", fontsize=9)
        ax.set_ylabel(label, fontsize=9)
        ax.grid(True, lw=0.3, alpha=0.5)
        if ax.lines:
            ax.legend(fontsize=8, frameon=False)
    ax_s.set_ylim(-0.05, 1.05)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, format="png")
    return path


def main(argv: Sequence[str] | None = None) -> int:
    """``curves RUN_DIR [--out PNG] [--json FILE]``."""
    parser = argparse.ArgumentParser(prog="taga-envs curves", description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir")
    parser.add_argument("--out", default=None, help="PNG path (default RUN_DIR/curves.png)")
    parser.add_argument("--json", default=None, help="also write the curves as JSON")
    args = parser.parse_args(argv)
    run_dir = Path(args.run_dir)
    try:
        curves = learning_curves(run_dir)
    except ValueError as exc:
        parser.exit(2, f"error: {exc}\n")
    out = plot_curves(curves, args.out or run_dir / "curves.png", title=run_dir.name)
    if args.json:
        Path(args.json).write_text(json.dumps(
            {k: {"steps": s.tolist(), "values": v.tolist()} for k, (s, v) in curves.items()}, indent=1))
    print(out)
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
