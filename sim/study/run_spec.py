"""One run of a study, and the key that names its results.

The key is a hash of everything the run's outcome depends on: its terrain
(a file by content), its controller, every parameter it sets, its seed and
speed, its robot (the URDF's and description's contents), and the code
version (:func:`code_version`: the code a run executes, not the reports').
Running a study again finds a run's results under the same key and skips it;
any change to any of these gives a new key.
"""

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

import wbr_dyn
from wbr_dyn.model.robot_source import RobotSource

from ..provenance import package_versions
from .source_closure import run_sources
from .terrain_cases import TerrainCase

# packages whose versions change a run's numbers, part of the code version
PHYSICS_PACKAGES = ("pin", "pybullet", "mujoco", "numpy", "scipy")
# every package a study's results are stated with
STUDY_PACKAGES = (*PHYSICS_PACKAGES, "dask", "distributed", "optuna", "pyarrow")
# the robot files' suffixes (the shipped URDFs, their roles and motors, their meshes)
_ROBOT_SUFFIXES = {".toml", ".urdf", ".csv", ".obj", ".stl"}


@dataclass(frozen=True)
class RunSpec:
    """A terrain, a controller, the parameters set, a seed and a speed, a robot."""

    terrain: TerrainCase
    controller: str
    parameters: tuple[tuple[str, object], ...] = ()  # the study's varied ones
    fixed: tuple[tuple[str, object], ...] = ()  # set on every run of the study
    seed: int = 0
    speed: float | None = None  # [m/s] None: the scenario's default, scaled to the robot
    robot: RobotSource = field(default_factory=RobotSource)

    def overrides(self) -> dict[str, object]:
        """Every parameter the run sets, by dotted name."""
        values = {**dict(self.fixed), **dict(self.parameters), "scenario.seed": self.seed}
        if self.speed is not None:
            values["scenario.speed"] = self.speed
        return values

    def key(self, code: str) -> str:
        """16 hex digits of SHA-256 over the run's content and ``code``."""
        content = {
            "terrain": self.terrain.spec,
            "controller": self.controller,
            "overrides": sorted((name, repr(value)) for name, value in self.overrides().items()),
            "robot": _robot_content(self.robot),
            "code": code,
        }
        text = json.dumps(content, sort_keys=True, default=repr)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def _robot_content(robot: RobotSource) -> list[str]:
    """The robot's files by content (None: the shipped DIABLO, part of the code)."""
    return [
        hashlib.sha256(Path(path).read_bytes()).hexdigest() if path else ""
        for path in (robot.urdf, robot.description)
    ]


def code_version(root: Path | None = None) -> str:
    """SHA-256 of what a run executes, taken once, on the study's driver.

    The sources (:func:`~.source_closure.run_sources`), the shipped robots' files and the
    physics packages' versions. ``root``: the folder holding the packages (default: this
    checkout's or installation's).
    """
    root = root or Path(wbr_dyn.__file__).parents[1]
    digest = hashlib.sha256()
    for path in run_sources(root):
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    robots = [root / "urdf", root / "wbr_dyn" / "urdf"]  # a checkout's, a wheel's
    for folder in (folder for folder in robots if folder.is_dir()):
        for path in sorted(folder.rglob("*")):
            if path.suffix in _ROBOT_SUFFIXES:
                digest.update(str(path.relative_to(root)).encode())
                digest.update(path.read_bytes())
    for name, number in package_versions(PHYSICS_PACKAGES).items():
        digest.update(f"{name}={number}".encode())
    return digest.hexdigest()[:16]
