"""``python -m analysis.docs build | check | collect FOLDER`` (see the package's doc).

- ``build``: rewrite every generated block of ``README.md`` and ``docs/*.md``;
- ``check``: exit 1 and name the blocks that differ from what the files give;
- ``collect FOLDER``: copy the summaries that ``make results`` wrote under
  ``FOLDER`` into ``docs/results/`` (never the run logs, figures or replays).
"""

import argparse
import shutil
import sys
from pathlib import Path

from wbr_dyn.exceptions import WbrDynError

from ..reproduction.reproduction_results import FILES
from .blocks import RESULTS, Sources
from .pages import build_pages, page_paths

ROOT = Path(__file__).resolve().parents[2]

# What `make results` writes for a robot (relative to its folder) -> where the docs read it.
ROBOT_FILES = {
    **{f"reproduce/{name}": f"reproduction/{name}" for name in FILES},
    "validation.json": "validation.json",
    "k_tuning/k_fit.json": "k_fit.json",
    "k_tuning_leg_weight/k_fit.json": "k_fit_leg_weight.json",
    "limits.json": "limits.json",
}
# What it writes for the shipped robot alone.
COLLECTED = {
    **ROBOT_FILES,
    "transmissibility/transmissibility.csv": "transmissibility.csv",
    "engines/engines.json": "engines.json",
    "closed_chain.json": "closed_chain.json",
    "hold_bound.csv": "hold_bound.csv",
    "harm_front/front.csv": "harm_front/front.csv",
    "harm_front/front.png": "harm_front/front.png",
    "harm_bound/cells.csv": "harm_bound/cells.csv",
    "harm_bound/bound.json": "harm_bound/bound.json",
    **{f"mujoco/reproduce/{name}": f"mujoco/reproduction/{name}" for name in FILES},
    **{
        f"estimate/{terrain}_{rate}.json": f"estimate/{terrain}_{rate}.json"
        for terrain in ("slope", "rugged", "sine")
        for rate in ("1khz", "50hz")
    },
    **{
        f"studies/{study}/{name}": f"studies/{study}/{name}"
        for study in (
            "smoke",
            "hybrid_gains",
            "hold_time",
            "hold_time_ideal_imu",
            "hold_calibration",
        )
        for name in ("study.json", "trials.json", "table.parquet")
    },
}
# The long studies' (`make studies`), copied when they are there.
LONG_STUDIES = (
    "admittance_best",
    "admittance_best_world",
    "robustness",
    "robustness_load",
    "guard_impact",
    "robustness_target",
    "robustness_hybrid",
    "robustness_hybrid_stiff",
    "mobility",
    "mobility_mujoco",
    "mobility_upkie",
)
# The mobility maps of the mobility studies (`wbr mobility`, `make studies`).
MOBILITY_STUDIES = ("mobility", "mobility_mujoco", "mobility_upkie")
OPTIONAL = {
    **{
        f"studies/{study}/{name}": f"studies/{study}/{name}"
        for study in LONG_STUDIES
        for name in ("study.json", "trials.json", "table.parquet")
    },
    **{
        f"mobility/{study}/{name}": f"mobility/{study}/{name}"
        for study in MOBILITY_STUDIES
        for name in ("cells.csv", "limits.json", "map.png")
    },
}
# Other robots, each in a folder of its name beside the shipped robot's files, and the
# files the docs read of each: Upkie's all, DIABLO's Webots model its reproduction; the
# target stabilizer on held-out terrain (`wbr compare`, its report's tables); and the
# paper terrains and the held-out ones with noise-free sensors.
OTHER_ROBOTS = {
    "upkie": ROBOT_FILES,
    "diablo_webots": {
        **{f"reproduce/{name}": f"reproduction/{name}" for name in FILES},
        "validation.json": "validation.json",
    },
    "target_holdout": {name: f"reproduction/{name}" for name in FILES},
    "noise_free_sensors": {f"reproduce/{name}": f"reproduction/{name}" for name in FILES},
    "noise_free_holdout": {name: f"reproduction/{name}" for name in FILES},
}


def collect(folder: Path, root: Path = ROOT) -> list[Path]:
    """Copy the summaries under ``folder`` into ``docs/results``; the files written."""
    target = root / RESULTS
    written = []
    pairs = dict(COLLECTED)
    for faults in sorted((folder / "faults").glob("*/faults.csv")):
        pairs[str(faults.relative_to(folder))] = f"faults/{faults.parent.name}.csv"
    for robot, files in OTHER_ROBOTS.items():
        pairs.update({f"{robot}/{a}": f"{robot}/{b}" for a, b in files.items()})
    optional = dict(OPTIONAL)
    for study in LONG_STUDIES:  # a stress matrix's maps (analysis.studies.robustness_maps)
        for found in sorted((folder / "studies" / study / "figures").glob("map_*.png")):
            name = str(found.relative_to(folder))
            optional[name] = name
    required = dict.fromkeys(pairs, True) | dict.fromkeys(optional, False)
    for source, destination in (pairs | optional).items():
        path = folder / source
        if not path.is_file():
            if required[source]:
                raise WbrDynError(f"{path} not found: `make results` writes it")
            continue
        out = target / destination
        out.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(path, out)
        written.append(out)
    return written


def main(argv: list[str] | None = None) -> int:
    """``python -m analysis.docs build|check|collect``; the exit status."""
    parser = argparse.ArgumentParser(prog="python -m analysis.docs", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    commands.add_parser("build", help="rewrite the generated blocks")
    commands.add_parser("check", help="exit 1 if a generated block is stale")
    gather = commands.add_parser("collect", help="copy result summaries into docs/results")
    gather.add_argument("folder", type=Path)
    args = parser.parse_args(argv)
    try:
        if args.command == "collect":
            for path in collect(args.folder):
                print(f"collected {path.relative_to(ROOT)}")
            return 0
        sources = Sources(ROOT)
        pages = build_pages(sources, page_paths(ROOT))
        stale = [path for path, (old, new) in pages.items() if old != new]
        if args.command == "check":
            for path in stale:
                print(f"stale: {path.relative_to(ROOT)} (run `make docs`)")
            return 1 if stale else 0
        for path, (old, new) in pages.items():
            if old != new:
                path.write_text(new, encoding="utf-8")
                print(f"wrote {path.relative_to(ROOT)}")
        return 0
    except WbrDynError as exc:
        print(f"Error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
