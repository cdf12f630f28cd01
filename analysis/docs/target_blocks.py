"""The generated blocks of ``docs/stabilizer.md``: the target stabilizer against the limit."""

from ..tables import table
from ..target_report import (
    HOLDOUT_TARGET,
    PREDICTION_HEADERS,
    WORLD_HEADERS,
    prediction_rows,
    ratio_rows,
    verdict,
    world_rows,
)
from .blocks import REPRODUCTION, Sources, block

SOURCE = (
    f"`docs/results/reproduction/`, {REPRODUCTION}; `docs/results/target_holdout/`, "
    "`wbr compare` on `studies/target_holdout/` (`make results`)"
)


def _reproduction(sources: Sources, folder: str):
    """The paper terrains' reproduction, or that of ``docs/results/<folder>/``."""
    return sources.robot(folder).reproduction if folder else sources.reproduction


@block("stabilizer.ratios", SOURCE)
def _ratios(sources: Sources, folder: str) -> str:
    rows, headers = ratio_rows(_reproduction(sources, folder))
    return table(rows, headers)


@block("stabilizer.prediction", SOURCE)
def _prediction(sources: Sources, folder: str) -> str:
    return table(prediction_rows(_reproduction(sources, folder)), PREDICTION_HEADERS)


@block("stabilizer.world", SOURCE)
def _world(sources: Sources, _: str) -> str:
    return table(world_rows(sources.reproduction), WORLD_HEADERS)


@block("stabilizer.verdict", SOURCE)
def _verdict(sources: Sources, folder: str) -> str:
    if folder:
        return verdict(_reproduction(sources, folder), HOLDOUT_TARGET, "held-out terrain")
    return verdict(sources.reproduction)
