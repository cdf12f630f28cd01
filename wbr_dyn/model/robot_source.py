"""Where a robot comes from: a URDF and its roles file, or a robot that ships with wbr-dyn.

Small and picklable, so that parallel runs load the same robot in their own
processes (each loads it once).
"""

import importlib
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from ..exceptions import UrdfError
from ..paths import shipped_robots
from .robot_model import RobotModel, load_robot_model

# A robot from an installed description package: python:MODULE
PYTHON_ROBOT = "python:"


@dataclass(frozen=True)
class RobotSource:
    """A URDF path (None: the shipped DIABLO) and its roles file's (None: beside it or its tree)."""

    urdf: str | None = None
    description: str | None = None

    @classmethod
    def named(cls, name: str) -> "RobotSource":
        """A robot by name: one of ``urdf/``, or ``python:MODULE``.

        ``python:MODULE`` is an installed description package's ``URDF_PATH`` (the convention
        of ``upkie_description`` and ``robot_descriptions``).

        Raises:
            UrdfError: no robot ships by that name, or the package is missing or names no URDF.
        """
        if name.startswith(PYTHON_ROBOT):
            return cls(str(_package_urdf(name)))
        robots = shipped_robots()
        if name not in robots:
            raise UrdfError(
                f"unknown robot {name!r}; shipped: {', '.join(sorted(robots))}, "
                f"or {PYTHON_ROBOT}MODULE of an installed description package"
            )
        return cls(str(robots[name]))

    def load(self) -> RobotModel:
        """The robot model (loaded once per process)."""
        return _load(self.urdf, self.description)

    @classmethod
    def of_log(cls, metadata: dict) -> "RobotSource":
        """The robot a run log was run with, from its metadata.

        Its ``robot``, or the ``urdf`` alone of logs that have no ``robot``.
        """
        record = metadata.get("robot") or {"urdf": metadata.get("urdf")}
        return cls(record.get("urdf"), record.get("description"))


@lru_cache(maxsize=8)
def _load(urdf: str | None, description: str | None) -> RobotModel:
    return load_robot_model(
        Path(urdf) if urdf else None, Path(description) if description else None
    )


def _package_urdf(name: str) -> Path:
    """The ``URDF_PATH`` of the description package ``python:MODULE`` names."""
    module_name = name.removeprefix(PYTHON_ROBOT)
    try:
        module = importlib.import_module(module_name)
    except ImportError as error:
        raise UrdfError(
            f"robot {name!r}: no Python package {module_name!r} is installed ({error})"
        ) from None
    urdf = getattr(module, "URDF_PATH", None)
    if not isinstance(urdf, str | Path) or not Path(urdf).is_file():
        raise UrdfError(f"robot {name!r}: the package has no URDF_PATH naming a file, got {urdf!r}")
    return Path(urdf).resolve()
