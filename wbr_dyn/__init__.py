"""wbr-dyn: models, estimators and controllers for wheeled bipedal robots.

The library layer: numpy, scipy and Pinocchio only. ``sim`` (the simulators)
and ``analysis`` (metrics, plots, replay) build on it; it imports neither.

Its layers, each a subpackage, point one way:

- ``terrain``: terrains as exact height functions, and terrain files;
- ``model``: the URDF in Pinocchio, the planar leg, static stances, the
  W-SDIP and the wheeled inverted pendulum;
- ``estimation``: contact detection and contact-force estimation;
- ``control``: the controller interface and registry, the paper's stack,
  DIABLO's balance, the suspensions.

The run log, parameter overrides, checks and errors sit at the top. The names
below are the public API, imported on first use.
"""

import importlib
from typing import TYPE_CHECKING

_EXPORTS = {
    "Command": "control.controller",
    "Controller": "control.controller",
    "LegIndices": "model.robot_model",
    "Observation": "control.controller",
    "ParameterError": "exceptions",
    "PlanarLeg": "model.planar_leg",
    "RobotModel": "model.robot_model",
    "RobotParameters": "model.robot_parameters",
    "RunLog": "run_log",
    "SingularLegError": "exceptions",
    "Terrain": "terrain.kinds",
    "UrdfError": "exceptions",
    "WbrDynError": "exceptions",
    "controller_names": "control.registry",
    "default_urdf_path": "paths",
    "load_plugin": "control.registry",
    "load_robot_model": "model.robot_model",
    "load_terrain": "terrain.files",
    "make_controller": "control.registry",
    "register_controller": "control.registry",
}

__all__ = [
    "Command",
    "Controller",
    "LegIndices",
    "Observation",
    "ParameterError",
    "PlanarLeg",
    "RobotModel",
    "RobotParameters",
    "RunLog",
    "SingularLegError",
    "Terrain",
    "UrdfError",
    "WbrDynError",
    "controller_names",
    "default_urdf_path",
    "load_plugin",
    "load_robot_model",
    "load_terrain",
    "make_controller",
    "register_controller",
]

if TYPE_CHECKING:
    from .control.controller import Command, Controller, Observation
    from .control.registry import (
        controller_names,
        load_plugin,
        make_controller,
        register_controller,
    )
    from .exceptions import ParameterError, SingularLegError, UrdfError, WbrDynError
    from .model.planar_leg import PlanarLeg
    from .model.robot_model import LegIndices, RobotModel, load_robot_model
    from .model.robot_parameters import RobotParameters
    from .paths import default_urdf_path
    from .run_log import RunLog
    from .terrain.files import load_terrain
    from .terrain.kinds import Terrain


def __getattr__(name: str) -> object:
    """The public names, each imported from its module on first use (PEP 562)."""
    if name not in _EXPORTS:
        raise AttributeError(f"module 'wbr_dyn' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_EXPORTS})
