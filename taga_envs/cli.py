"""``taga-envs``: the command line.

    taga-envs simulate [--duration S] [--dt S] [--u0 X] [--params nominal|corrected1991|paper1991]
                       [--terrain SPEC] [--push FX:DUR@T0 ...] [--json] [--plot FILE] [--gif FILE]
    taga-envs reproduce fig3|fig4|fig5|fig7|fig7map|fig8|walkrun|all [--out DIR] [--quick] [--ray ADDR]
    taga-envs train --config FILE | evaluate RUN_DIR | curves RUN_DIR
    taga-envs bench [--suite NAME | --config FILE | --draw [FILE]] [--seed S] [--dry-run]
    taga-envs sweep --config FILE --out-dir DIR
    taga-envs compile
    taga-envs report [--check] [--root DIR]

Errors go to stderr as one line (no traceback) with exit status 2; Ctrl-C stops any
command within about a second with exit status 130.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Sequence

import yaml

from .console import EXIT_INTERRUPTED, EXIT_USAGE, OneLineParser, one_line
from .extras import MissingExtraError
from .model import Push, parse_terrain, preset, simulate

USER_ERRORS = (ValueError, TypeError, OSError, yaml.YAMLError, MissingExtraError)
"""What a user's input can cause (a bad value or type, a missing or unwritable file,
malformed YAML): reported as one line, never as a traceback."""


def _report(command: str, err: BaseException) -> int:
    if isinstance(err, KeyboardInterrupt):
        print(f"taga-envs {command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    text = one_line(err) or type(err).__name__
    if isinstance(err, OSError) and err.filename is not None and str(err.filename) not in text:
        text = f"{text}: {err.filename}"
    print(f"taga-envs {command}: error: {text}", file=sys.stderr)
    return EXIT_USAGE


def _round(value: float | None, digits: int = 4) -> float | None:
    if value is None or not math.isfinite(value):
        return None
    return round(float(value), digits)


def simulate_summary(args: argparse.Namespace) -> tuple[dict, object]:
    """Run the ``simulate`` command; return the JSON summary and the trajectory."""
    params = preset(args.params)
    if args.u0 is not None:
        params = params.with_(u0=args.u0)
    terrain = parse_terrain(args.terrain)
    pushes = [Push.parse(p) for p in args.push]
    trajectory = simulate(params, terrain, duration=args.duration, dt=args.dt, pushes=pushes)
    wall = trajectory.wall_time  # the run alone, without numba's first-call compile
    m = trajectory.metrics()
    summary = {
        "fell": trajectory.fell,
        "fall_time": _round(trajectory.fall_time),
        "diverged": trajectory.diverged,
        "period": _round(m.period),
        "stride_length": _round(m.stride_length),
        "speed": _round(m.speed),
        "double_support": _round(m.double_support),
        "distance": _round(float(trajectory.hip_x[-1] - trajectory.hip_x[0])),
        "realtime_factor": _round(trajectory.duration / wall if wall > 0 else None, 1),
    }
    return summary, trajectory


def _cmd_simulate(args: argparse.Namespace) -> int:
    summary, trajectory = simulate_summary(args)
    if args.plot:
        from .render.figures import plot_walk

        plot_walk(trajectory, args.plot)
    if args.gif:
        from .render.frames import write_gif

        write_gif(trajectory, args.gif)
    if args.json:
        print(json.dumps(summary))
    else:
        for key, value in summary.items():
            print(f"{key:>16}: {value}")
        for name in ("plot", "gif"):
            if getattr(args, name):
                print(f"{name:>16}: {getattr(args, name)}")
    return 0


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from .analysis.tasks import TaskRunner
    from .experiments.reproduce import reproduce

    tasks = TaskRunner(args.ray)
    for path in reproduce(args.figure, args.out, params=preset(args.params), quick=args.quick,
                          tasks=tasks):
        print(path)
    return 0


def _cmd_compile(args: argparse.Namespace) -> int:
    from .model.jit import kernel_cache_dir
    from .precompile import compile_all

    start = time.perf_counter()
    seconds = compile_all(progress=not args.quiet)
    for name, value in seconds.items():
        print(f"{name:>16}: {value:.1f} s")
    print(f"{'total':>16}: {time.perf_counter() - start:.1f} s")
    print(f"{'cache':>16}: {kernel_cache_dir()}")
    return 0


def _cmd_report(args: argparse.Namespace) -> int:
    from .experiments.report import RESULTS_DIR, report

    changed = report(args.root, check=args.check)
    names = ", ".join(str(p) for p in changed)
    if args.check:
        if changed:
            print(f"taga-envs report: tables differ from {RESULTS_DIR}/ in {names} "
                  "(run `taga-envs report` and commit)", file=sys.stderr)
            return 1
        print(f"taga-envs report: every table matches {RESULTS_DIR}/")
        return 0
    print(f"taga-envs report: updated {names}" if changed else "taga-envs report: nothing to update")
    return 0


AGENT_COMMANDS = ("train", "evaluate", "bench", "curves", "sweep")


def _cmd_agents(args: argparse.Namespace) -> int:
    # Training, evaluation and the benchmark live in ``agents`` (SB3, torch: the train extra).
    if args.command == "bench":
        from agents.benchmark import main as bench_main

        return int(bench_main(args.rest) or 0)
    if args.command == "sweep":
        from agents.sweep import main as sweep_main

        return int(sweep_main(args.rest) or 0)
    if args.command == "curves":
        from agents.curves import main as curves_main

        return int(curves_main(args.rest) or 0)
    from agents.ppo import main as ppo_main

    return int(ppo_main([args.command, *args.rest]) or 0)


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="taga-envs", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    sim = sub.add_parser("simulate", help="walk one biped and report its gait")
    sim.add_argument("--duration", type=float, default=20.0, help="simulated time (s), default 20")
    sim.add_argument("--dt", type=float, default=1e-4, help="RK4 step (s), default 1e-4")
    sim.add_argument("--u0", type=float, default=None, help="tonic drive (default: the preset's)")
    sim.add_argument("--params", default="nominal", help="nominal | corrected1991 | paper1991")
    sim.add_argument("--terrain", default="flat",
                     help="flat | slope:GRADE[@START] | hill:UP,DOWN[@START] | "
                          "sine:WAVELENGTH,AMPLITUDE[@START] | irregular:SEED[,ROUGHNESS]")
    sim.add_argument("--push", action="append", default=[], metavar="FX:DUR@T0",
                     help="forward push on the hip, e.g. 280:0.2@8.3 (repeatable)")
    sim.add_argument("--json", action="store_true", help="print one JSON object")
    sim.add_argument("--plot", default=None, metavar="FILE",
                     help="write a PNG: stick figure every 0.1 s, stride length and duration")
    sim.add_argument("--gif", default=None, metavar="FILE",
                     help="write an animated GIF of the walk (25 frames per simulated second)")
    sim.set_defaults(func=_cmd_simulate)
    rep = sub.add_parser("reproduce", help="recompute the seed paper's figures as PNGs")
    rep.add_argument("figure", help="fig3 | fig4 | fig5 | fig7 | fig7map | fig8 | walkrun | all "
                                    "(all: every one but fig7map, which takes minutes)")
    rep.add_argument("--out", default="figures", help="output folder (default ./figures)")
    rep.add_argument("--params", default="nominal", help="nominal | corrected1991 | paper1991")
    rep.add_argument("--quick", action="store_true", help="coarse resolutions (seconds per figure)")
    rep.add_argument("--ray", default=None, metavar="local|auto|ADDRESS",
                     help="spread the batched runs over Ray tasks (the [ray] extra); same numbers")
    rep.set_defaults(func=_cmd_reproduce)
    comp = sub.add_parser("compile", help="compile every numba entry point into the cache ahead of "
                                          "time (once per machine, image or cluster node)")
    comp.add_argument("--quiet", action="store_true", help="no progress bar")
    comp.set_defaults(func=_cmd_compile)
    rpt = sub.add_parser("report", help="regenerate the result tables of README.md and docs/ from "
                                          "results/*.json")
    rpt.add_argument("--check", action="store_true",
                     help="change nothing; exit 1 if a committed table differs from the result files")
    rpt.add_argument("--root", default=".", help="the repository root (default: the current folder)")
    rpt.set_defaults(func=_cmd_report)
    for name, text in (("train", "train a PPO higher center: train --config configs/train/NAME.yaml"),
                       ("evaluate", "replay a run's checkpoint: evaluate RUN_DIR [--gif FILE]"),
                       ("bench", "fixed CPG / analytic coupler / learned: bench --suite NAME | "
                                 "--config FILE | --draw [FILE]"),
                       ("curves", "learning curves of a run: curves RUN_DIR [--out FILE.png]"),
                       ("sweep", "Ray Tune sweep (the [ray] extra): sweep --config FILE --out-dir DIR")):
        cmd = sub.add_parser(name, help=text, add_help=False)
        cmd.add_argument("rest", nargs=argparse.REMAINDER)
        cmd.set_defaults(func=_cmd_agents)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] in AGENT_COMMANDS:  # their own parsers take every flag, --help included
        args = argparse.Namespace(command=argv[0], rest=argv[1:])
        try:
            return _cmd_agents(args)
        except (*USER_ERRORS, KeyboardInterrupt) as err:
            return _report(args.command, err)
        except SystemExit as done:  # their parsers exit on --help and on bad input
            return int(done.code or 0) if isinstance(done.code, int) or done.code is None else EXIT_USAGE
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as done:  # bad flags (one line, status 2) or --help (status 0)
        return int(done.code or 0) if isinstance(done.code, int) or done.code is None else EXIT_USAGE
    try:
        return int(args.func(args))
    except (*USER_ERRORS, KeyboardInterrupt) as err:
        return _report(args.command, err)


if __name__ == "__main__":
    sys.exit(main())
