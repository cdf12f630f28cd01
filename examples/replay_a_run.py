"""Run one scenario and replay it in meshcat: a self-contained HTML file you open in
any browser, offline, or a live viewer on loopback.

    python examples/replay_a_run.py [--terrain sine] [--html replay.html | --serve]

``wbr run`` and ``wbr replay RUN.npz`` do the same from the command line.
"""

import argparse
from pathlib import Path

from analysis.replay.replay import ReplayOptions, serve, write_html
from sim.runner import run
from wbr_dyn.model.robot_model import load_robot_model


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--terrain", default="sine", help="a built-in terrain or a file")
    parser.add_argument("--controller", default="admittance")
    parser.add_argument("--html", type=Path, default=Path("replay.html"))
    parser.add_argument("--serve", action="store_true", help="a live viewer instead")
    parser.add_argument("--duration", type=float, default=None, help="[s] of the run")
    args = parser.parse_args(argv)
    robot = load_robot_model()
    overrides = {} if args.duration is None else {"scenario.duration": args.duration}
    log = run(args.terrain, args.controller, overrides, robot)
    print(f"{args.controller} on {args.terrain}: {log.status} after {log.time[-1]:.2f} s")
    logs = {f"{args.controller} on {args.terrain}": log}
    options = ReplayOptions(follow=True)
    if args.serve:
        serve(robot, logs, options, announce=print)
    else:
        print(f"wrote {write_html(robot, logs, args.html, options)}")


if __name__ == "__main__":
    main()
