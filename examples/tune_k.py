"""Fit the wheel-torque coupling gains k1, k2 of the force estimator (the paper's
eq. 6) against full rigid-body dynamics, on runs you record.

    python examples/tune_k.py [--out k_tuning] [--duration SECONDS]

The baseline drives the paper's slope and rugged terrain in PyBullet; Pinocchio's
full model gives the contact force the planar leg should see; least squares gives
k1, k2, written as a config file any command takes (``--config k_gains.toml``).
"""

import argparse
from pathlib import Path

from sim.runner import run
from sim.tune_k import tune_k


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("k_tuning"), help="output folder")
    parser.add_argument(
        "--duration", type=float, default=None, help="[s] of each run (default: its terrain)"
    )
    args = parser.parse_args(argv)
    overrides = {} if args.duration is None else {"scenario.duration": args.duration}
    logs = {terrain: run(terrain, "baseline", overrides) for terrain in ("slope", "rugged")}
    fit, text = tune_k(logs, "pinocchio", args.out / "k_gains.toml", args.out)
    print(text)
    print(f"k1 = {fit.k[0]:.3f}, k2 = {fit.k[1]:.3f}")


if __name__ == "__main__":
    main()
