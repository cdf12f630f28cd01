"""Run every benchmark and write the figures to a JSON file (``make bench``)."""

import argparse
import json
import os
import platform
import sys
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import pinocchio as pin

from . import (
    bench_cli,
    bench_closed_loop,
    bench_head_stabilizer,
    bench_planar_leg,
    bench_reproduce,
    bench_setup,
    bench_study,
)

BENCHMARKS = {
    "cli": bench_cli.run,
    "closed_loop": bench_closed_loop.run,
    "head_stabilizer": bench_head_stabilizer.run,
    "planar_leg": bench_planar_leg.run,
    "reproduce": bench_reproduce.run,
    "setup": bench_setup.run,
    "study": bench_study.run,
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results.json"))
    parser.add_argument("--only", choices=sorted(BENCHMARKS), action="append")
    args = parser.parse_args()
    results = json.loads(args.out.read_text()) if args.out.is_file() else {}
    results["machine"] = {
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "cpu_count": os.cpu_count(),
        "numpy": np.__version__,
        "pinocchio": pin.__version__,
    }
    dates = results.setdefault("dates", {})  # each part's, as --only re-runs some
    for name in args.only or sorted(BENCHMARKS):
        print(f"running {name} ...", flush=True)
        results[name] = BENCHMARKS[name]()
        dates[name] = results["machine"]["date"][:10]
        print(json.dumps(results[name], indent=2))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    temporary = args.out.with_suffix(".tmp")
    temporary.write_text(json.dumps(results, indent=2) + "\n")
    temporary.replace(args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
