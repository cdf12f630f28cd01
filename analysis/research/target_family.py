"""The target design's family against the causal bound, at its best.

The shipped design (:mod:`wbr_dyn.control.wiener_target`) is one point of a
family (:func:`~analysis.research.design_family.design_family`: the spectrum's
waviness, its grade, the velocity weight). Each design of the family is run
through the model of :mod:`.target_prediction` on every terrain of a
reproduction with the legs following their reference exactly and the wheels'
path velocity known exactly (``ideal_both``): what is left is the design's
own ratio to the causal bound, z_d / Z_bound and v_d / V_bound per terrain.
The family's best design is the one whose worst ratio over the terrains is
least: chosen on those very terrains, with perfect legs and estimate, it is
what a design of this family could reach there at most, in the model. Where
that worst ratio stays above the stabilizer's target, no choice of the
family's spectrum or weight meets the target, before the simulator's noise,
pitch and contact are counted.

Here the family's records; :mod:`.target_family_report` ranks them against the
bound.
"""

from ..bounds.target_prediction import (
    PredictionInputs,
    PredictionRecord,
    ideal_variant,
    prediction_setting,
)
from .design_family import design_family

FAMILY_VARIANT = "family: "  # PredictionRecord.variant's prefix, the design's label after it
IDEAL = "ideal_both"  # the model variant every design of the family is rated in


def family_records(name: str, inputs: PredictionInputs) -> list[PredictionRecord]:
    """Per design of the family around the ``wiener-target`` run's, its ``IDEAL`` model RMSE.

    On terrain ``name``.
    """
    parameters, servo, travel = prediction_setting(inputs.target_log, inputs.robot)
    records = []
    for label, design in design_family(parameters.design).items():
        ideal, ideal_servo = ideal_variant(design, servo, IDEAL)
        records.append(
            PredictionRecord(name, FAMILY_VARIANT + label, *inputs.rmse(ideal, ideal_servo, travel))
        )
    return records
