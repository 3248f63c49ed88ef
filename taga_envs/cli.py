"""``taga-envs``: the command line.

    taga-envs simulate [--duration S] [--dt S] [--u0 X] [--params nominal|corrected1991|paper1991]
                       [--terrain SPEC] [--push FX:DUR@T0 ...] [--json] [--plot FILE] [--gif FILE]
    taga-envs reproduce fig3|fig4|fig5|fig7|fig7map|fig8|walkrun|all [--out DIR] [--quick]
    taga-envs train --config FILE | evaluate RUN_DIR | bench --config FILE | curves RUN_DIR

Errors go to stderr with exit status 2.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence

from .model import Push, parse_terrain, preset, simulate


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
    from .render.reproduce import reproduce

    for path in reproduce(args.figure, args.out, params=preset(args.params), quick=args.quick):
        print(path)
    return 0


AGENT_COMMANDS = ("train", "evaluate", "bench", "curves")


def _cmd_agents(args: argparse.Namespace) -> int:
    # Training, evaluation and the benchmark live in ``agents`` (SB3, torch: the train extra).
    if args.command == "bench":
        from agents.benchmark import main as bench_main

        return int(bench_main(args.rest) or 0)
    if args.command == "curves":
        from agents.curves import main as curves_main

        return int(curves_main(args.rest) or 0)
    from agents.ppo import main as ppo_main

    return int(ppo_main([args.command, *args.rest]) or 0)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="taga-envs", description=__doc__.split("\n")[0])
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
    rep.set_defaults(func=_cmd_reproduce)
    for name, text in (("train", "train a PPO higher center: train --config configs/train/NAME.yaml"),
                       ("evaluate", "replay a run's checkpoint: evaluate RUN_DIR [--gif FILE]"),
                       ("bench", "fixed CPG / analytic coupler / learned: bench --config FILE"),
                       ("curves", "learning curves of a run: curves RUN_DIR [--out FILE.png]")):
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
        except ValueError as err:
            print(f"taga-envs {args.command}: error: {err}", file=sys.stderr)
            return 2
        except SystemExit as done:  # their parsers exit on --help and on bad input
            return int(done.code or 0) if isinstance(done.code, int) or done.code is None else 2
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except ValueError as err:
        print(f"taga-envs {args.command}: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
