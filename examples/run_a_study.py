"""A study of your own, written in Python instead of a study file: the hybrid
suspension's passive damping swept over flat ground and the paper's sine, then the
tidy table read back.

    python examples/run_a_study.py [--out results/studies/damping] [--workers 2]

``wbr study FILE.toml`` runs the same from a file (docs/studies.md); a second run
finds the finished runs in ``--out`` and skips them.
"""

import argparse
from pathlib import Path

import pyarrow.parquet as pq

from sim.study.study_file import load_study
from sim.study.study_runner import run_study

STUDY = """
name = "damping"
description = "The hybrid suspension's passive damping on flat ground and a short sine."
mode = "grid"
controllers = ["hybrid-suspension"]
seeds = [0]

[fixed]
"scenario.stand_time" = 1.0

[parameters]
"controller.skyhook.passive_damping" = [150.0, 300.0]  # [N s/m]

[terrains]
train = ["flat", { kind = "sine", cycles = 1 }]

[objective]
quantity = "z"
metric = "RMSE"
reference = "lowpass"
relative_to = ""
aggregate = "mean"
"""


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("results/studies/damping"))
    parser.add_argument("--workers", type=int, default=2, help="1: serially, here")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "damping.toml"  # the study's file, kept with its results
    path.write_text(STUDY)
    study = load_study(path)
    report, meta = run_study(study, args.out, workers=args.workers, show_progress=False)
    print(f"{meta['runs']} runs ({meta['cached']} found done); report: {report}")
    damping = "controller.skyhook.passive_damping"
    for row in pq.read_table(args.out / "table.parquet").to_pylist():
        if (row["quantity"], row["metric"], row["reference"]) == ("z", "RMSE", "lowpass"):
            print(
                f"{row['controller']:18} {row['terrain']:15} damping "
                f"{row[damping] or '-':>6} N s/m: {row['status']}, "
                f"head z RMSE {1000 * row['value']:.2f} mm"
            )


if __name__ == "__main__":
    main()
