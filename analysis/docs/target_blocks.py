"""The generated blocks of ``docs/stabilizer.md``: the target stabilizer against the limit."""

from ..output.result_files import read_records
from ..output.tables import table
from ..reproduction.paper_tables import CLAIMS
from ..reproduction.target_report import (
    BOUND_TARGET,
    HOLD_CONTROLLER,
    HOLDOUT_TARGET,
    PREDICTION_HEADERS,
    WORLD_HEADERS,
    prediction_rows,
    ratio_rows,
    verdict,
    world_rows,
)
from ..research.harm_front import FrontPoint
from ..research.hold_bound import HoldRecord
from ..research.target_family_report import family_headers, family_rows, family_verdict
from .blocks import REPRODUCTION, Sources, block

SOURCE = (
    f"`docs/results/reproduction/`, {REPRODUCTION}; `docs/results/target_holdout/`, "
    "`wbr compare` on `studies/target_holdout/` (`make results`)"
)


NOISE_FREE_SOURCE = (
    f"{SOURCE}; `docs/results/noise_free_sensors/` and `docs/results/noise_free_holdout/`, "
    "the same with `--config configs/noise_free_sensors.toml` (`make results`)"
)
# Where the hold's world claims were measured: (results folder, terrain, sensors).
HOLD_SETS = (
    ("", "paper terrains", "DIABLO's simulated sensors"),
    ("target_holdout", "held-out terrains", "DIABLO's simulated sensors"),
    ("noise_free_sensors", "paper terrains", "noise-free sensors"),
    ("noise_free_holdout", "held-out terrains", "noise-free sensors"),
)


def _reproduction(sources: Sources, folder: str):
    """The paper terrains' reproduction, or that of ``docs/results/<folder>/``."""
    return sources.robot(folder).reproduction if folder else sources.reproduction


@block("stabilizer.ratios", SOURCE)
def _ratios(sources: Sources, folder: str) -> str:
    rows, headers = ratio_rows(_reproduction(sources, folder))
    return table(rows, headers)


@block("stabilizer.prediction", NOISE_FREE_SOURCE)
def _prediction(sources: Sources, folder: str) -> str:
    return table(prediction_rows(_reproduction(sources, folder)), PREDICTION_HEADERS)


@block("stabilizer.world", NOISE_FREE_SOURCE)
def _world(sources: Sources, folder: str) -> str:
    return table(world_rows(_reproduction(sources, folder)), WORLD_HEADERS)


@block("stabilizer.hold_verdict", NOISE_FREE_SOURCE)
def _hold_verdict(sources: Sources, _: str) -> str:
    parts = []
    for folder, terrain, sensors in HOLD_SETS:
        rows = world_rows(_reproduction(sources, folder))
        met = sum(row[-1] == "met" for row in rows)
        parts.append(f"{met} of {len(rows)} {terrain} with {sensors}")
    return (
        f"`{HOLD_CONTROLLER}` meets the paper's claims on the world reference (z MAE and RMSE "
        "49%, z P2P 35% better than the baseline's, the run completed) on " + "; ".join(parts) + "."
    )


@block("stabilizer.family", SOURCE)
def _family(sources: Sources, folder: str) -> str:
    reproduction = _reproduction(sources, folder)
    target, where = (
        (HOLDOUT_TARGET, "held-out terrains") if folder else (BOUND_TARGET, "paper terrains")
    )
    return (
        family_verdict(reproduction, target, where)
        + "\n\n"
        + table(family_rows(reproduction), family_headers(reproduction))
    )


@block("stabilizer.verdict", NOISE_FREE_SOURCE)
def _verdict(sources: Sources, folder: str) -> str:
    if folder:
        return verdict(_reproduction(sources, folder), HOLDOUT_TARGET, "held-out terrain")
    return verdict(sources.reproduction, hold=False) + " " + _hold_verdict(sources, "")


FRONT_SOURCE = (
    "`docs/results/harm_front/front.csv`, `wbr research harm-front` on "
    "`studies/robustness_logs.toml`'s baseline runs (`make results`)"
)


def _points(sources: Sources) -> list[FrontPoint]:
    return read_records(sources.path(sources.results / "harm_front" / "front.csv"), FrontPoint)


def _front_sentence(points: list[FrontPoint]) -> str:
    best = max(points, key=lambda p: (p.harmless, p.better))
    return (
        f"Of the {len(points)} designs, the rule is met by {sum(p.met for p in points)}. The most "
        f"cells with z within 10% of the model baseline's is {best.harmless:.0%} "
        f"(w = {best.waviness:g}, G_g = {best.grade:g} m^3, lambda = "
        f"{best.velocity_weight:.3f} s), where v_z is 25% better in {best.better:.0%}; "
        f"the most cells with v_z 25% better is {max(p.better for p in points):.0%}."
    )


@block("stabilizer.front", FRONT_SOURCE)
def _front(sources: Sources, _: str) -> str:
    points = _points(sources)
    rows = [
        (
            f"{p.waviness:g}",
            f"{p.grade:g}",
            f"{p.velocity_weight:.3f}" + (" (shipped)" if p.shipped else ""),
            str(p.cells),
            f"{p.harmless:.0%}",
            f"{p.better:.0%}",
            "met" if p.met else "not met",
        )
        for p in points
    ]
    headers = (
        "waviness w",
        "grade G_g [m^3]",
        "lambda [s]",
        "cells",
        "z within 10%",
        "v_z 25% better",
        "rule",
    )
    return _front_sentence(points) + "\n\n" + table(rows, headers)


@block("stabilizer.front_verdict", FRONT_SOURCE)
def _front_verdict(sources: Sources, _: str) -> str:
    return _front_sentence(_points(sources))


HOLD_SOURCE = (
    "`docs/results/hold_bound.csv`, `wbr research hold-bound` on `wbr reproduce`'s baseline runs "
    "(`make results`)"
)


@block("stabilizer.hold_bound", HOLD_SOURCE)
def _hold_bound(sources: Sources, _: str) -> str:
    records = read_records(sources.path(sources.results / "hold_bound.csv"), HoldRecord)
    target = 1.0 - CLAIMS[("z", "RMSE")] / 100.0
    rows = [
        (
            r.name.split("__")[0],
            f"{1e3 * r.run_rmse:.1f}",
            f"{r.bound_rmse / r.run_rmse:.2f}",
            f"{r.calibrated_rmse / r.run_rmse:.2f}",
        )
        for r in records
    ]
    known = sum(r.bound_rmse / r.run_rmse <= target for r in records)
    learnt = sum(r.calibrated_rmse / r.run_rmse <= target for r in records)
    noise = ", ".join(sorted({f"{r.accelerometer_noise:g}" for r in records}))
    standing = ", ".join(sorted({f"{r.standstill:g}" for r in records}))
    headers = (
        "terrain",
        "baseline's world z RMSE [mm]",
        "floor / baseline, bias known",
        f"floor / baseline, bias learnt standing {standing} s",
    )
    return (
        f"With the runs' accelerometer noise ({noise} m/s^2 per control period), the floor "
        f"is within the z RMSE claim (at most {target:.2f} of the baseline's) on {known} of "
        f"{len(records)} paper terrains when the bias is known, and on {learnt} of "
        f"{len(records)} when it is learnt from the scenario's {standing} s standstill.\n\n"
        + table(rows, headers)
    )
