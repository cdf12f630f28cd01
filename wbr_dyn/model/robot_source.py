"""Where a robot comes from: a URDF and its roles file, or a robot that ships with wbr-dyn.

Small and picklable, so that parallel runs load the same robot in their own
processes (each loads it once).
"""

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from ..exceptions import UrdfError
from ..paths import shipped_robots
from .robot_model import RobotModel, load_robot_model


@dataclass(frozen=True)
class RobotSource:
    """A URDF path (None.

    The shipped DIABLO) and its description's path (None: beside it or from the tree).
    """

    urdf: str | None = None
    description: str | None = None

    @classmethod
    def shipped(cls, name: str) -> "RobotSource":
        """A robot of ``urdf/`` by name."""
        robots = shipped_robots()
        if name not in robots:
            raise UrdfError(f"unknown robot {name!r}; shipped: {', '.join(sorted(robots))}")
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
