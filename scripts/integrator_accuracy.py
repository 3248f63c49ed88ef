#!/usr/bin/env python
"""Accuracy of the integrators against the RK4 reference (dt 5e-5 s), as data.

For each integrator and step of ``CASES`` (and the reference itself) the NOMINAL biped
walks every terrain family of ``TERRAINS`` from the initial condition of docs/model.md;
over the last half of the run the script measures the gait:

================  ==========================================================================
figure            definition
================  ==========================================================================
period            mean right-touchdown to right-touchdown time (s)
stride_length     mean distance between successive right touchdowns (m)
speed             stride_length / period: the speed over the same whole strides (m/s; the
                  hip's advance over a fixed window would depend on the phase at its ends)
duty_factor       fraction of the window each ankle is on the ground (mean of both; contact
                  sampled every ``SAMPLE_DT`` s)
double_support    fraction of the window with both ankles on the ground (kernel counter)
period_spread     (max - min) / mean of the window's stride periods (flat ground: a few 1e-4)
================  ==========================================================================

and, on flat ground, the push-to-fall threshold: the smallest forward force of a
``PUSH_DURATION`` s push at ``PUSH_TIME`` s after which the biped falls within
``PUSH_AFTER`` s (``PUSH_CANDIDATES`` forces per round, each round refining the bracket
between the largest force walked and the smallest fallen). Every figure is given with
its relative difference to the reference, and each case with the change of its flat gait
when its step is halved. A case qualifies when its flat-ground period, stride length and
speed are all within ``QUALIFY`` (0.5 %) of the reference. ``terrain_worst`` is a case's
largest difference in those three over the terrains where RK4 at its default step (the
first case) is within ``QUALIFY`` of the reference itself: on 9 % uphill the gait is
irregular (strides of 1.16 to 1.31 m within 10 s) and RK4 at 1e-4 s is 3 % off there, so
those figures measure the gait's sensitivity, not an integrator's error (the per-terrain
differences are all in the file).

    python scripts/integrator_accuracy.py            # writes results/integrator_accuracy.json
    python scripts/integrator_accuracy.py --quick --out /tmp/accuracy.json
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from taga_envs.model import NOMINAL, Flat, Hill, Irregular, Push, Sinusoid, Slope, simulate_batch
from taga_envs.provenance import provenance

OUT = Path(__file__).resolve().parents[1] / "results" / "integrator_accuracy.json"
REFERENCE = ("rk4", 5e-5)
CASES = (("rk4", 1e-4), ("rk4", 2e-4), ("semi_implicit", 2e-4), ("semi_implicit", 5e-4),
         ("semi_implicit", 1e-3), ("semi_implicit", 2e-3))
QUICK_CASES = (("rk4", 2e-4), ("semi_implicit", 1e-3))
TERRAINS = {
    "flat": Flat(),
    "uphill_9": Slope(0.09),
    "downhill_14": Slope(-0.14),
    "hill_9_-9": Hill(0.09, -0.09),
    "sinusoid_8m_16cm": Sinusoid(8.0, 0.16),
    "irregular_5cm": Irregular(seed=0, roughness=0.05),
}
"""The seed paper's terrain families (docs/model.md), each starting 3 m ahead."""
GAIT_FIGURES = ("period", "stride_length", "speed", "duty_factor", "double_support")
HALF_STEP_FIGURES = ("period", "stride_length", "speed")
QUALIFY = 0.005
"""Largest relative difference of the flat-ground period, stride length and speed from the
reference for a case to qualify."""
SAMPLE_DT = 2e-3
"""Recording interval (s): the contact flags of the duty factor (a multiple of every dt)."""
PUSH_TIME = 10.0
PUSH_DURATION = 0.2
PUSH_AFTER = 6.0
PUSH_MAX = 3000.0
"""Largest force tried (N); a case that walks it has no threshold below it."""
PUSH_CANDIDATES = 8


def _relative(value: float | None, reference: float | None) -> float | None:
    if value is None or reference is None or reference == 0.0:
        return None
    return value / reference - 1.0


def gait(run: Any) -> dict[str, Any]:
    """The gait figures of one ``Trajectory`` over the last half of its run."""
    m = run.metrics()
    half = run.time >= 0.5 * run.duration
    walked = not (run.fell or run.diverged) and m.period is not None
    return {
        "fell": bool(run.fell),
        "diverged": bool(run.diverged),
        "n_strides": m.n_strides,
        "period": m.period if walked else None,
        "stride_length": m.stride_length if walked else None,
        "speed": m.stride_length / m.period if walked else None,
        "duty_factor": float(run.contacts[half].mean()) if walked else None,
        "double_support": m.double_support if walked else None,
        "period_spread": m.period_spread if walked else None,
    }


def terrain_gaits(integrator: str, dt: float, duration: float) -> dict[str, dict[str, Any]]:
    """``gait`` on every terrain of ``TERRAINS``, one batch."""
    runs = simulate_batch([NOMINAL] * len(TERRAINS), list(TERRAINS.values()), duration=duration, dt=dt,
                          record_interval=SAMPLE_DT, stop_when_all_done=False, integrator=integrator)
    return {name: gait(run) for name, run in zip(TERRAINS, runs, strict=True)}


def _falls(integrator: str, dt: float, forces: np.ndarray) -> np.ndarray:
    """Whether the flat-ground biped falls after each push of ``forces`` (N)."""
    pushes = [[Push(float(f), PUSH_DURATION, PUSH_TIME)] for f in forces]
    runs = simulate_batch([NOMINAL] * len(forces), Flat(), duration=PUSH_TIME + PUSH_DURATION + PUSH_AFTER,
                          dt=dt, pushes=pushes, record_interval=0.1, stop_when_all_done=False,
                          integrator=integrator)
    return np.array([run.fell for run in runs])


def push_threshold(integrator: str, dt: float, rounds: int) -> dict[str, float | None]:
    """The bracket ``[walked, fell]`` (N) around the smallest push that makes it fall."""
    lo, hi = 0.0, PUSH_MAX
    forces = np.linspace(lo, hi, PUSH_CANDIDATES + 1)[1:]  # the first round includes PUSH_MAX
    for _ in range(rounds):
        fell = _falls(integrator, dt, forces)
        if not fell.any() and hi == PUSH_MAX and forces[-1] == PUSH_MAX:
            return {"force": None, "walked": PUSH_MAX, "fell": None, "resolution": None}
        if fell.any():
            k = int(np.argmax(fell))
            lo, hi = (lo if k == 0 else float(forces[k - 1])), float(forces[k])
        else:
            lo = float(forces[-1])
        forces = np.linspace(lo, hi, PUSH_CANDIDATES + 2)[1:-1]
    return {"force": 0.5 * (lo + hi), "walked": lo, "fell": hi, "resolution": hi - lo}


def measure(integrator: str, dt: float, duration: float, rounds: int) -> dict[str, Any]:
    """Gaits at the step and at half of it (with the change), and the push threshold."""
    gaits = terrain_gaits(integrator, dt, duration)
    halves = terrain_gaits(integrator, dt / 2, duration)
    half_step = {name: {k: halves[name][k] for k in HALF_STEP_FIGURES} for name in TERRAINS}
    for name, figures in half_step.items():
        figures["change"] = {k: _relative(gaits[name][k], figures[k]) for k in HALF_STEP_FIGURES}
    return {"integrator": integrator, "dt": dt, "gait": gaits, "half_step": half_step,
            "push_threshold": push_threshold(integrator, dt, rounds)}



def compare(case: dict[str, Any], reference: dict[str, Any]) -> dict[str, Any]:
    """``case`` with the relative differences to ``reference`` and its verdict."""
    for name, figures in case["gait"].items():
        figures["difference"] = {k: _relative(figures[k], reference["gait"][name][k]) for k in GAIT_FIGURES}
    flat = case["gait"]["flat"]
    push = case["push_threshold"]
    push["difference"] = _relative(push["force"], reference["push_threshold"]["force"])
    errors = [flat["difference"][k] for k in ("period", "stride_length", "speed")]
    case["flat_worst"] = None if None in errors else max(abs(e) for e in errors)
    case["terrains_walked"] = sum(not (f["fell"] or f["diverged"]) for f in case["gait"].values())
    case["qualifies"] = case["flat_worst"] is not None and case["flat_worst"] <= QUALIFY
    return case


def _worst(case: dict[str, Any], terrains: Sequence[str]) -> float | None:
    values = [abs(d[k]) for d in (case["gait"][name]["difference"] for name in terrains)
              for k in HALF_STEP_FIGURES if d[k] is not None]
    return max(values) if values else None


def judged_terrains(probe: dict[str, Any]) -> list[str]:
    """The terrains where ``probe`` (RK4 at its default step) is within ``QUALIFY``."""
    return [name for name, figures in probe["gait"].items()
            if all(figures["difference"][k] is not None and abs(figures["difference"][k]) <= QUALIFY
                   for k in HALF_STEP_FIGURES)]


def run(quick: bool) -> dict[str, Any]:
    duration = 8.0 if quick else 20.0
    rounds = 2 if quick else 4
    cases = QUICK_CASES if quick else CASES
    print(f"reference {REFERENCE[0]} dt {REFERENCE[1]:g} s ...", file=sys.stderr, flush=True)
    reference = measure(*REFERENCE, duration, rounds)
    out = []
    for integrator, dt in cases:
        print(f"{integrator} dt {dt:g} s ...", file=sys.stderr, flush=True)
        out.append(compare(measure(integrator, dt, duration, rounds), reference))
    judged = judged_terrains(out[0])
    for case in out:
        case["terrain_worst"] = _worst(case, judged)
    return {
        "what": "gait and push-to-fall threshold of each integrator and step against the RK4 reference "
                "(scripts/integrator_accuracy.py)",
        "quick": quick,
        "params": "NOMINAL",
        "duration_s": duration,
        "gait_window": "last half of the run",
        "push": {"time_s": PUSH_TIME, "duration_s": PUSH_DURATION, "after_s": PUSH_AFTER, "max_n": PUSH_MAX,
                 "rounds": rounds, "candidates_per_round": PUSH_CANDIDATES},
        "qualify_tolerance": QUALIFY,
        "terrain_worst_over": judged,
        "reference": reference,
        "cases": out,
        "qualifying": [{"integrator": c["integrator"], "dt": c["dt"]} for c in out if c["qualifies"]],
        "provenance": provenance(),
    }


def print_table(result: dict[str, Any]) -> None:
    print(f"{'integrator':<14} {'dt':>7} {'period':>8} {'stride':>8} {'speed':>8} {'duty':>8} {'2-supp':>8} "
          f"{'terrain':>8} {'walked':>6} {'push N':>8} {'push':>8} {'half dt':>8}  qualifies")
    for c in result["cases"]:
        d = c["gait"]["flat"]["difference"]
        half = c["half_step"]["flat"]["change"]
        worst_half = max((abs(v) for v in half.values() if v is not None), default=None)
        cells = [d["period"], d["stride_length"], d["speed"], d["duty_factor"], d["double_support"],
                 c["terrain_worst"]]
        text = " ".join(f"{100 * v:>7.3f}%" if v is not None else f"{'-':>8}" for v in cells)
        push = c["push_threshold"]
        force = f"{push['force']:>8.1f}" if push["force"] is not None else f"{'-':>8}"
        pd = f"{100 * push['difference']:>7.2f}%" if push["difference"] is not None else f"{'-':>8}"
        hd = f"{100 * worst_half:>7.3f}%" if worst_half is not None else f"{'-':>8}"
        print(f"{c['integrator']:<14} {c['dt']:>7.0e} {text} {c['terrains_walked']:>6} {force} {pd} {hd}  "
              f"{'yes' if c['qualifies'] else 'no'}")
    ref = result["reference"]
    print(f"reference: RK4 dt {ref['dt']:g} s, flat period {ref['gait']['flat']['period']:.5f} s, stride "
          f"{ref['gait']['flat']['stride_length']:.5f} m, push threshold {ref['push_threshold']['force']} N")


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="8 s runs, two cases, two push rounds (a test)")
    parser.add_argument("--out", type=Path, default=OUT, help=f"the JSON file (default {OUT})")
    args = parser.parse_args(argv)
    result = run(args.quick)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=1) + "\n")
    print_table(result)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
