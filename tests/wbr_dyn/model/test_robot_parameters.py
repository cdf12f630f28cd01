"""The robot's parameters: the signed ones may be any finite number, the ranges must not
be empty, and a refusal names what was wrong."""

import dataclasses

import pytest

from wbr_dyn import ParameterError


@pytest.mark.parametrize(
    "signed",
    [
        {"hip_lower": -2.0, "hip_upper": -0.1},
        {"knee_lower": -2.5, "knee_upper": -0.2},
        {"wheel_lateral_offset": -0.05},
    ],
)
def test_signed_parameters_may_be_negative(robot, signed):
    """A hip or knee whose whole range lies below zero, a wheel on the other side."""
    parameters = dataclasses.replace(robot.parameters, **signed)
    for name, value in signed.items():
        assert getattr(parameters, name) == value


@pytest.mark.parametrize("joint", ["hip", "knee"])
def test_an_empty_range_is_refused_naming_both_ends(robot, joint):
    with pytest.raises(ParameterError, match=rf"^{joint}_lower must be below {joint}_upper, "):
        dataclasses.replace(robot.parameters, **{f"{joint}_lower": 0.5, f"{joint}_upper": 0.5})
