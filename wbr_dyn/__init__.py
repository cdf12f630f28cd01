"""wbr-dyn: models, estimators and controllers for wheeled bipedal robots.

The library layer: numpy and Pinocchio only. ``sim`` (PyBullet) and
``analysis`` (metrics, plots, replay) build on it; it imports neither.
"""

from .exceptions import ParameterError, SingularLegError, UrdfError, WbrDynError
from .paths import default_urdf_path
from .planar_leg import PlanarLeg
from .robot_model import LegIndices, RobotModel, load_robot_model
from .robot_parameters import RobotParameters

__all__ = [
    "LegIndices",
    "ParameterError",
    "PlanarLeg",
    "RobotModel",
    "RobotParameters",
    "SingularLegError",
    "UrdfError",
    "WbrDynError",
    "default_urdf_path",
    "load_robot_model",
]
