"""The design family's best against the bound, on hand-made records."""

import pytest

from analysis.bounds.target_prediction import PredictionRecord
from analysis.reproduction.reproduction_results import BoundRecord, Reproduction
from analysis.research.target_family import FAMILY_VARIANT
from analysis.research.target_family_report import family_ratios, family_rows, family_verdict


def _bounds() -> list[BoundRecord]:
    """Terrains a and b, each bounded at 10 mm and 100 mm/s (2 s of memory); terrain c
    only at another memory, so it has no bound of its own."""
    found = []
    for name in ("a", "b"):
        found.append(BoundRecord(name, 0.02, 0.01, 0.005, 0.015, "z", 2.0))
        found.append(BoundRecord(name, 0.2, 0.1, 0.05, 0.15, "v_z", 2.0))
    found.append(BoundRecord("c", 0.02, 0.001, 0.001, 0.001, "z", 0.5))
    return found


def test_the_best_design_is_the_least_worst_ratio_over_the_terrains_hand_derived():
    """d1's ratios: a 1.1 / 1.1, b 1.2 / 1.0 (worst 1.2); d2's: a 1.05 / 1.15, b 1.0 / 1.0
    (worst 1.15, within a target of 1.15). The shipped design's own record ("design",
    ratio 1) and terrain c (no bound at 2 s) do not count."""
    predictions = [
        PredictionRecord("a", FAMILY_VARIANT + "d1", 0.011, 0.11),
        PredictionRecord("b", FAMILY_VARIANT + "d1", 0.012, 0.10),
        PredictionRecord("a", FAMILY_VARIANT + "d2", 0.0105, 0.115),
        PredictionRecord("b", FAMILY_VARIANT + "d2", 0.010, 0.10),
        PredictionRecord("c", FAMILY_VARIANT + "d2", 0.1, 1.0),
        PredictionRecord("a", "design", 0.01, 0.1),
    ]
    reproduction = Reproduction({}, [], _bounds(), [], {}, predictions)
    ratios = family_ratios(reproduction)
    assert set(ratios) == {"d1", "d2"} and set(ratios["d2"]) == {"a", "b"}
    assert ratios["d1"]["b"] == pytest.approx((1.2, 1.0))
    rows = family_rows(reproduction)
    assert [row[:2] for row in rows] == [("d2", "1.15"), ("d1", "1.20")]
    assert rows[0][2:] == ("1.05 / 1.15", "1.00 / 1.00")
    sentence = family_verdict(reproduction, 1.15, "terrains")
    assert "Of the 2 designs" in sentence and "1 keep every z and v_z RMSE" in sentence
    assert "the best (d2) reaches a worst ratio of 1.15" in sentence
    assert family_verdict(Reproduction({}, [], _bounds(), [], {}, []), 1.15, "terrains") == ""
