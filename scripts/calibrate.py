#!/usr/bin/env python
"""Calibrate the Taga biped against the seed paper's claims with CMA-ES.

Searches the 11 quantities of ``taga_envs.analysis.claims.PARAM_NAMES`` (ankle gains
p_af in [20, 150] N m and p_ae in [40, 200] N m, u0 in [4.8, 6.5], a multiplier in
[0.6, 1.6] on each feedback gain a1..a8 of ``CORRECTED_1991``; docs/model.md) in
normalized [0, 1]^11 coordinates with box bounds, starting from ``CORRECTED_1991``.
Every generation is scored by ``claims.evaluate`` (three batched ``simulate_batch``
calls: flat + terrains for all, then the 280 N and 840 N pushes for those that walk
on flat ground; about 350 simulated s per walking candidate). The score is a penalty
(0 = every claim passed; see ``taga_envs.analysis.claims``).

Output directory (``--out``, default ``runs/calibration/``):

* ``log.jsonl``: one line per generation (scores, sigma, timings, generation's best);
* ``best.json``: the best candidate so far (``BipedParams.to_dict()``, the 11 values,
  score, per-claim pass / fail and margins, flat gait figures, the command);
* ``state.pkl``: the pickled ``cma`` object and bookkeeping, for ``--resume``.

Stops after ``--generations`` generations (counted from the start, also on resume),
when a candidate passes every claim (unless ``--no-stop-on-pass``), or after
``--max-minutes`` of wall time. Deterministic for a given ``--seed`` (>= 1).

Examples::

    python scripts/calibrate.py --generations 60 --popsize 32 --seed 1 --out runs/calibration
    python scripts/calibrate.py --resume --generations 80 --out runs/calibration
    python scripts/calibrate.py --smoke --out /tmp/calib_smoke
    python scripts/calibrate.py --export configs/calibration/nominal.json --out runs/calibration
    python scripts/calibrate.py --ray auto --popsize 64 --out runs/calibration   # on a Ray cluster

``--ray [local|auto|ADDRESS]`` spreads every generation's population over Ray tasks (each
chunk of members one ``claims.evaluate``, i.e. three batched kernel calls); the scores,
``best.json`` and the CMA-ES path are the same bits as a run here (``timings`` aside).
"""

from __future__ import annotations

import argparse
import json
import os
import pickle
import shlex
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import cma
import numpy as np
from tqdm import tqdm

from taga_envs.analysis.claims import (
    CLAIMS,
    PARAM_NAMES,
    SMOKE,
    Evaluation,
    Suite,
    evaluate,
    evaluate_population,
    gait_figures,
    params_from_vector,
    robustness,
    to_normalized,
    to_physical,
    vector_dict,
)
from taga_envs.analysis.tasks import TaskRunner
from taga_envs.model import CORRECTED_1991, Flat, simulate

X0_CORRECTED = np.array([CORRECTED_1991.torque.ankle_flexor, CORRECTED_1991.torque.ankle_extensor,
                         CORRECTED_1991.u0] + [1.0] * 8)
"""Starting point (physical values): ``CORRECTED_1991``."""


def _write_json(path: Path, data: Any) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(data, indent=2, default=_json_default) + "\n")
    os.replace(tmp, path)


def _json_default(obj: Any) -> Any:
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(f"not JSON serializable: {type(obj).__name__}")


def _best_record(ev: Evaluation, generation: int, suite: Suite, command: str) -> dict[str, Any]:
    return {"generation": generation, **ev.to_dict(),
            "claims_passed": [k for k in CLAIMS if ev.claims[k]["passed"]],
            "claims_failed": [k for k in CLAIMS if not ev.claims[k]["passed"]],
            "suite": suite.to_dict(), "command": command}


def parse_args(argv: Sequence[str] | None = None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--generations", type=int, default=None,
                    help="total generations, counted from the start (default 60; 2 with --smoke)")
    ap.add_argument("--popsize", type=int, default=None,
                    help="CMA-ES population (default 32; 4 with --smoke; ignored on --resume)")
    ap.add_argument("--sigma0", type=float, default=0.25,
                    help="initial step size in normalized coordinates (default 0.25)")
    ap.add_argument("--seed", type=int, default=1, help="CMA-ES seed, >= 1 (default 1)")
    ap.add_argument("--out", type=Path, default=Path("runs/calibration"), help="output directory")
    ap.add_argument("--resume", action="store_true", help="continue from OUT/state.pkl")
    ap.add_argument("--max-minutes", type=float, default=None, help="stop after this wall time (min)")
    ap.add_argument("--no-stop-on-pass", action="store_true",
                    help="keep going after a candidate passes every claim")
    ap.add_argument("--smoke", action="store_true",
                    help="tiny settings for tests: 2 generations, popsize 4, short runs")
    ap.add_argument("--export", type=Path, default=None,
                    help="write OUT/best.json plus a dt-halving check of its flat gait to this path; exit")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    ap.add_argument("--ray", nargs="?", const="local", default=None, metavar="ADDRESS",
                    help="evaluate each population on Ray tasks: local (default), auto or a cluster address")
    args = ap.parse_args(argv)
    if args.generations is None:
        args.generations = 2 if args.smoke else 60
    if args.popsize is None:
        args.popsize = 4 if args.smoke else 32
    if args.seed < 1:
        ap.error("--seed must be >= 1 (cma treats 0 as 'seed from the clock')")
    if args.popsize < 2 or args.generations < 1:
        ap.error("--popsize must be >= 2 and --generations >= 1")
    return args


def margins(ev: Evaluation, suite: Suite) -> dict[str, Any]:
    """How comfortably each claim passes (or how far it fails): gait figures' distance to
    the nearer band edge (s, m/s, fraction; negative outside), walking speed over the last
    window minus ``min_speed`` (m/s), push counts, stride spread vs the tolerance."""
    g = ev.gait
    out: dict[str, Any] = {}
    for key, band in (("period", suite.period_band), ("speed", suite.speed_band),
                      ("double_support", suite.double_support_band)):
        v = g[key]
        out[f"flat_gait.{key}"] = None if v is None else min(v - band[0], band[1] - v)
    out["flat_steady.spread_vs_tol"] = f"{g['period_spread_last5']:.2e} < {suite.steady_tol}"
    for key in ("flat_walk", "uphill_10", "downhill_15", "sinusoid", "hill", "irregular"):
        c = ev.claims[key]
        out[f"{key}.speed_minus_min"] = None if "speed_last" not in c else c["speed_last"] - suite.min_speed
    c = ev.claims["push_280"]
    out["push_280.walked"] = f"{c.get('n_walked', 0)}/{suite.n_phases}"
    c = ev.claims["push_840_falls"]
    out["push_840_falls.fell"] = f"{sum(c.get('fell', []))}/{suite.n_big_phases}"
    return out


def export(out: Path, target: Path) -> dict[str, Any]:
    """Copy ``out/best.json`` to ``target`` with the flat gait re-measured at dt / 2."""
    best = json.loads((out / "best.json").read_text())
    suite = Suite(**{k: tuple(v) if isinstance(v, list) else v for k, v in best["suite"].items()})
    x = [best["vector"][k] for k in PARAM_NAMES]
    params = params_from_vector(x)
    half = simulate(params, Flat(), duration=suite.terrain_duration, dt=suite.dt / 2,
                    record_interval=suite.record_interval)
    best["gait_dt_half"] = {"dt": suite.dt / 2, **gait_figures(half, suite)}
    fresh = evaluate([x], suite)[0][0]  # deterministic: re-run for the full per-claim detail
    if not np.isclose(fresh.score, best["score"], atol=1e-9):
        raise RuntimeError(f"re-evaluation gave score {fresh.score}, best.json says {best['score']}")
    best["claims"] = fresh.claims
    best["margins"] = margins(fresh, suite)
    best["robustness"] = robustness(x, suite)
    best["export_command"] = shlex.join(["python", "scripts/calibrate.py", "--export", str(target),
                                         "--out", str(out)])
    best["source"] = str(out / "best.json")
    target.parent.mkdir(parents=True, exist_ok=True)
    _write_json(target, best)
    return best


def main(argv: Sequence[str] | None = None) -> dict[str, Any]:
    """Run (or resume) the calibration; returns the best record (as in best.json)."""
    args = parse_args(argv)
    out: Path = args.out
    if args.export is not None:
        return export(out, args.export)
    out.mkdir(parents=True, exist_ok=True)
    suite = SMOKE if args.smoke else Suite()
    command = shlex.join(["python", "scripts/calibrate.py", *(sys.argv[1:] if argv is None else argv)])
    state_path, log_path, best_path = out / "state.pkl", out / "log.jsonl", out / "best.json"

    if args.resume:
        with open(state_path, "rb") as fh:
            state = pickle.load(fh)
        es: cma.CMAEvolutionStrategy = state["es"]
        np.random.set_state(state["np_random"])
        suite = state["suite"]
        state["commands"].append(command)
        # drop log lines written after the last saved state (an interrupted generation)
        if log_path.exists():
            lines = [ln for ln in log_path.read_text().splitlines() if ln.strip()]
            log_path.write_text("".join(ln + "\n" for ln in lines[:state["generation"]]))
    else:
        opts = {"bounds": [0.0, 1.0], "popsize": args.popsize, "seed": args.seed, "verbose": -9,
                "tolfun": 0.0, "tolflatfitness": 1000, "tolstagnation": 10**6}
        es = cma.CMAEvolutionStrategy(to_normalized(X0_CORRECTED).tolist(), args.sigma0, opts)
        state = {"es": es, "generation": 0, "best": None, "suite": suite, "commands": [command],
                 "wall_s": 0.0, "sim_s": 0.0}
        if log_path.exists():
            log_path.unlink()

    tasks = TaskRunner(args.ray)
    t_start = time.perf_counter()
    wall_before = state["wall_s"]
    bar = tqdm(total=args.generations, initial=state["generation"], disable=args.quiet,
               desc="calibrate", unit="gen", dynamic_ncols=True)
    stop_reason = "generations"
    try:
        while state["generation"] < args.generations:
            if state["best"] is not None and state["best"]["passed_all"] and not args.no_stop_on_pass:
                stop_reason = "passed"
                break
            if args.max_minutes is not None and time.perf_counter() - t_start > 60.0 * args.max_minutes:
                stop_reason = "time"
                break
            t0 = time.perf_counter()
            Z = es.ask()
            xs = [to_physical(z) for z in Z]
            evals, stats = evaluate_population(xs, suite, tasks)
            scores = [ev.score for ev in evals]
            es.tell(Z, scores)
            gen = state["generation"] + 1
            i_best = int(np.argmin(scores))
            if state["best"] is None or scores[i_best] < state["best"]["score"]:
                state["best"] = _best_record(evals[i_best], gen, suite, state["commands"][0])
                _write_json(best_path, state["best"])
            wall = time.perf_counter() - t0
            state["wall_s"] += wall
            state["sim_s"] += stats["sim_s"]
            record = {
                "generation": gen, "wall_s": round(wall, 3), "sim_s": round(stats["sim_s"], 1),
                "n_bipeds": stats["n_bipeds"], "sigma": float(es.sigma),
                "score_best": float(scores[i_best]), "score_median": float(np.median(scores)),
                "score_best_overall": state["best"]["score"],
                "n_flat_walkers": sum(ev.claims["flat_walk"]["passed"] for ev in evals),
                "n_passed_all": sum(ev.passed_all for ev in evals),
                "max_claims_passed": max(ev.n_passed for ev in evals),
                "best_vector": vector_dict(evals[i_best].x),
                "best_failed": [k for k in CLAIMS if not evals[i_best].claims[k]["passed"]],
            }
            with open(log_path, "a") as fh:
                fh.write(json.dumps(record, default=_json_default) + "\n")
            state["generation"] = gen
            state["np_random"] = np.random.get_state()
            tmp = state_path.with_suffix(".pkl.tmp")
            with open(tmp, "wb") as fh:
                pickle.dump(state, fh)
            os.replace(tmp, state_path)
            bar.update(1)
            bar.set_postfix(best=f"{state['best']['score']:.3f}", gen_best=f"{scores[i_best]:.3f}",
                            walkers=record["n_flat_walkers"], passed=record["max_claims_passed"])
        else:
            if state["best"] is not None and state["best"]["passed_all"]:
                stop_reason = "passed"
    finally:
        bar.close()
    best = state["best"]
    if best is not None:
        best["stop_reason"] = stop_reason
        best["commands"] = state["commands"]
        best["total_wall_s"] = round(wall_before + (time.perf_counter() - t_start), 1)
        best["total_sim_s"] = round(state["sim_s"], 1)
        _write_json(best_path, best)
    return best if best is not None else {}


if __name__ == "__main__":
    try:
        result = main()
    except KeyboardInterrupt:  # the last finished generation is in OUT/state.pkl
        print("calibrate: interrupted; continue with --resume", file=sys.stderr)
        sys.exit(130)
    if result:
        print(json.dumps({"score": result["score"], "passed_all": result["passed_all"],
                          "vector": result["vector"], "claims_failed": result["claims_failed"],
                          "gait": result["gait"], "stop_reason": result.get("stop_reason")}, indent=2))
