"""The target stabilizer's time-domain model against its frequency response."""

import math

import numpy as np
import pytest

from analysis.bounds.target_prediction import predicted_head
from wbr_dyn.control.wiener_target import LegServo, TargetDesign, design_taps, target_response

SERVO = LegServo(7.7, 2994.0, 200.0)


@pytest.mark.parametrize("frequency", [0.3, 1.0, 3.0])
def test_the_predicted_head_over_a_sine_has_the_designed_gain(frequency):
    """Steady state over a sinusoidal wheel path: the head's amplitude over the path's
    is |T (1 + j omega E G)|, which target_response gives from the taps by freqz."""
    design = TargetDesign.balanced()
    time = np.arange(0.0, 40.0, design.sampling_time)
    path = 0.01 * np.sin(2.0 * math.pi * frequency * time)
    grid, head = predicted_head(design, SERVO, time, path)
    settled = grid > 30.0
    phasor = np.exp(-2j * math.pi * frequency * grid[settled])
    on_grid = np.interp(grid, time, path)
    found = np.abs(np.mean(head[settled] * phasor)) / np.abs(np.mean(on_grid[settled] * phasor))
    expected = abs(target_response(design, SERVO, design_taps(design, SERVO), [frequency])[0])
    assert found == pytest.approx(expected, rel=0.02)
