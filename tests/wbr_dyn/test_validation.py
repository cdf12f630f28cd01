"""Parameter checks: each refuses what it should, and every parameter of a run is refused
by its own name when it is not a number (the message says what was wrong)."""

import dataclasses
import math
import re
from collections.abc import Iterator
from typing import Any

import pytest

from sim.scenario import RunParameters
from wbr_dyn import ParameterError
from wbr_dyn.control.admittance import AdmittanceParameters
from wbr_dyn.control.registry import controller_names, default_parameters
from wbr_dyn.model.actuators import MotorLimits
from wbr_dyn.model.leg_validation import LegValidationTolerances
from wbr_dyn.model.wsdip import WsdipModel
from wbr_dyn.terrain.files import load_terrain, terrain_names
from wbr_dyn.validation import (
    require_finite,
    require_interval,
    require_nonnegative,
    require_positive,
)


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf, "1.0", None])
def test_require_finite_refuses_what_is_not_a_finite_number(value):
    with pytest.raises(ParameterError, match=r"^gain must be a finite number, got "):
        require_finite("gain", value)


@pytest.mark.parametrize("value", [0, -1e-300, 0.0, 7, 1e308])
def test_require_finite_accepts_finite_numbers(value):
    require_finite("gain", value)


def test_require_positive_refuses_zero_and_accepts_the_smallest_number_above_it():
    with pytest.raises(ParameterError, match=r"^gain must be > 0, got 0.0$"):
        require_positive("gain", 0.0)
    with pytest.raises(ParameterError, match="finite"):
        require_positive("gain", math.inf)
    require_positive("gain", 5e-324)


def test_require_nonnegative_accepts_zero_and_refuses_the_largest_number_below_it():
    require_nonnegative("gain", 0.0)
    with pytest.raises(ParameterError, match=r"^gain must be >= 0, got -5e-324$"):
        require_nonnegative("gain", -5e-324)
    with pytest.raises(ParameterError, match="finite"):
        require_nonnegative("gain", math.nan)


def test_require_interval_names_both_bounds_and_refuses_an_empty_interval():
    require_interval("low", -1.0, "high", -0.5)
    with pytest.raises(ParameterError, match=r"^low must be below high, got \[0.5, 0.5\]$"):
        require_interval("low", 0.5, "high", 0.5)
    with pytest.raises(ParameterError, match=r"^low must be a finite"):
        require_interval("low", math.nan, "high", 1.0)
    with pytest.raises(ParameterError, match=r"^high must be a finite"):
        require_interval("low", 0.0, "high", math.inf)


def _float_fields(obj: Any, path: str) -> Iterator[tuple[Any, str, str]]:
    """(dataclass instance, field, dotted path) of every float field under ``obj``."""
    for field in dataclasses.fields(obj):
        value = getattr(obj, field.name)
        if dataclasses.is_dataclass(value) and not isinstance(value, type):
            yield from _float_fields(value, f"{path}.{field.name}")
        elif type(value) is float:
            yield obj, field.name, f"{path}.{field.name}"


def _trees(robot) -> Iterator[tuple[str, Any]]:
    yield "run", RunParameters.defaults(robot)
    yield "robot", robot.parameters
    yield "leg validation", LegValidationTolerances()
    yield "planar leg", robot.planar_leg
    yield "motor", MotorLimits(20.0, 8.0, 30.0)
    yield "wsdip", WsdipModel(15.4, 6000.0, 400.0, 15.4, AdmittanceParameters(), 11.9)
    for name in controller_names():
        yield name, default_parameters(name, robot)
    for kind in terrain_names():
        yield kind, load_terrain(kind)


def test_every_float_parameter_set_to_nan_is_refused_by_its_own_name(robot):
    """Every float field of the run's tree, the robot's parameters and planar leg, a motor,
    a W-SDIP model, every registered controller's tree and every built-in terrain: NaN
    raises a ParameterError whose message holds the field's name as a word."""
    unnamed, accepted, count = [], [], 0
    for root, tree in _trees(robot):
        for obj, name, path in _float_fields(tree, root):
            count += 1
            try:
                dataclasses.replace(obj, **{name: math.nan})
            except ParameterError as error:
                if not re.search(rf"(?<!\w){name}(?!\w)", str(error)):
                    unnamed.append(f"{path}: {error}")
            else:
                accepted.append(path)
    assert count > 500  # the walk reached the trees' leaves
    assert accepted == []
    assert unnamed == []


def test_a_motor_refuses_a_no_load_speed_of_zero_and_takes_the_smallest_above_it():
    with pytest.raises(ParameterError, match=r"^no_load_speed must be > 0"):
        MotorLimits(20.0, 8.0, 0.0)
    assert MotorLimits(20.0, 8.0, 5e-324).no_load_speed == 5e-324
