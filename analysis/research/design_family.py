"""The target design's family: the shipped design and its neighbours in spectrum and weight.

The target stabilizer (:mod:`wbr_dyn.control.wiener_target`) is designed
from a terrain spectrum (its waviness w and the grade G_g of its persisting
ramps) and a velocity weight lambda. Its neighbours in those three are what
the design rule could have given for another idea of the terrain: the
do-no-harm front (:mod:`.harm_front`) and the family's limit against the
causal bound (:mod:`.target_family`) rate them all.
"""

import dataclasses

from wbr_dyn.control.wiener_target import TargetDesign

WAVINESSES = (1.5, 2.0, 2.5, 3.0)  # [-] the design spectrum's w (no grade)
GRADES = (1e-4, 1e-3, 1e-2)  # [m^3] G_g added to the shipped spectrum (class B is 64e-6)
WEIGHT_SCALES = (1.0 / 3.0, 1.0, 3.0)  # [-] of each spectrum's balanced lambda


def design_family(shipped: TargetDesign) -> dict[str, TargetDesign]:
    """By label, the designs around ``shipped``.

    Each spectrum of ``WAVINESSES`` and each of the shipped spectrum with a grade of ``GRADES``,
    with each spectrum's balanced lambda times ``WEIGHT_SCALES``; the shipped design's own among
    them.
    """
    spectra = [dataclasses.replace(shipped.spectrum, waviness=w) for w in WAVINESSES]
    spectra += [dataclasses.replace(shipped.spectrum, grade=g) for g in GRADES]
    designs = {}
    for spectrum in spectra:
        balanced = TargetDesign.balanced(spectrum)
        for scale in WEIGHT_SCALES:
            weight = balanced.velocity_weight * scale
            design = dataclasses.replace(shipped, spectrum=spectrum, velocity_weight=weight)
            if spectrum == shipped.spectrum and scale == 1.0:
                design = shipped
            grade = f", G_g = {spectrum.grade:g}" if spectrum.grade else ""
            label = f"w = {spectrum.waviness:g}{grade}, lambda = {design.velocity_weight:.3f} s"
            designs[label] = design
    return designs
