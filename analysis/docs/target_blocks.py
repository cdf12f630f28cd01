"""The generated blocks of ``docs/stabilizer.md``: the target stabilizer against the limit."""

from ..tables import table
from ..target_report import (
    PREDICTION_HEADERS,
    WORLD_HEADERS,
    prediction_rows,
    ratio_rows,
    verdict,
    world_rows,
)
from .blocks import REPRODUCTION, Sources, block

SOURCE = f"`docs/results/reproduction/`, {REPRODUCTION}"


@block("stabilizer.ratios", SOURCE)
def _ratios(sources: Sources, _: str) -> str:
    rows, headers = ratio_rows(sources.reproduction)
    return table(rows, headers)


@block("stabilizer.prediction", SOURCE)
def _prediction(sources: Sources, _: str) -> str:
    return table(prediction_rows(sources.reproduction), PREDICTION_HEADERS)


@block("stabilizer.world", SOURCE)
def _world(sources: Sources, _: str) -> str:
    return table(world_rows(sources.reproduction), WORLD_HEADERS)


@block("stabilizer.verdict", SOURCE)
def _verdict(sources: Sources, _: str) -> str:
    return verdict(sources.reproduction)
