"""A study file (TOML): what varies, on which terrains, and what is best.

::

    name = "smoke"                    # default: the file's stem
    description = "..."
    mode = "grid"                     # grid | random | optimize
    controllers = ["hybrid-suspension"]
    speeds = [0.5]                    # [m/s]; default: the scenario's, scaled to the robot
    seeds = [0]                       # sensor-noise seeds
    keep_logs = true                  # false: result rows only (large studies)
    robot = "urdf/upkie.urdf"         # optional, relative to the study file, or
                                      # "python:upkie_description": a description
                                      # package's URDF_PATH
    simulator = "pybullet"            # optional: world.simulator

    [fixed]                           # set on every run, by --set name
    "scenario.run_out" = 0.3

    [parameters]                      # varied on the studied controllers (parameter_space)
    "controller.skyhook.passive_damping" = [150.0, 300.0]

    [terrains]                        # terrain_cases; holdout: run with the best only
    train = ["flat", { kind = "rugged", seed = [0, 1] }]
    holdout = [{ kind = "rugged", seed = [5, 6] }]

    [objective]                       # objective.py
    quantity = "z"                    # or a list: ["z", "v_z"], the mean of both
    metric = "RMSE"
    reference = "lowpass"
    relative_to = "baseline"
    aggregate = "mean"

    [search]                          # random and optimize
    trials = 50
    sampler = "tpe"
    seed = 0
"""

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from wbr_dyn.control.registry import controller_spec
from wbr_dyn.exceptions import ParameterError, UrdfError
from wbr_dyn.model.robot_source import PYTHON_ROBOT, RobotSource

from ..world_parameters import SIMULATORS
from .limits import MAX_RUNS
from .objective import Objective, objective_from
from .parameter_space import ParameterSpec, parameter_spec
from .terrain_cases import TerrainCase, terrain_cases

MODES = ("grid", "random", "optimize")
SAMPLERS = ("tpe", "random", "qmc")
_KEYS = {
    "name",
    "description",
    "mode",
    "controllers",
    "speeds",
    "seeds",
    "keep_logs",
    "robot",
    "simulator",
    "fixed",
    "parameters",
    "terrains",
    "objective",
    "search",
}


@dataclass(frozen=True)
class SearchSettings:
    """How many trials a random or optimize study runs, and how it samples."""

    trials: int = 20
    sampler: str = "tpe"  # Optuna's TPESampler, RandomSampler, QMCSampler
    seed: int = 0  # the sampler's (and the random mode's) seed

    def __post_init__(self) -> None:
        if not isinstance(self.trials, int) or isinstance(self.trials, bool) or self.trials < 1:
            raise ParameterError(f"search.trials must be an integer >= 1, got {self.trials!r}")
        if self.trials > MAX_RUNS:
            raise ParameterError(
                f"search.trials = {self.trials} is more than a study's MAX_RUNS = {MAX_RUNS} runs"
            )
        if self.sampler not in SAMPLERS:
            raise ParameterError(
                f"search.sampler {self.sampler!r} is unknown; allowed: {', '.join(SAMPLERS)}"
            )
        if not isinstance(self.seed, int) or isinstance(self.seed, bool) or self.seed < 0:
            raise ParameterError(f"search.seed must be an integer >= 0, got {self.seed!r}")


@dataclass(frozen=True)
class Study:
    """A parsed, checked study file."""

    name: str
    path: Path
    description: str
    mode: str
    controllers: tuple[str, ...]
    speeds: tuple[float | None, ...]
    seeds: tuple[int, ...]
    fixed: tuple[tuple[str, object], ...]
    parameters: tuple[ParameterSpec, ...]
    train: tuple[TerrainCase, ...]
    holdout: tuple[TerrainCase, ...]
    objective: Objective
    search: SearchSettings
    keep_logs: bool
    robot: RobotSource


def load_study(path: Path) -> Study:
    """Parse and check ``path``; every error names the file and the field."""
    path = Path(path)
    where = str(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ParameterError(f"study file not found: {path}") from None
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise ParameterError(f"{where}: not a readable TOML file: {exc}") from None
    unknown = set(data) - _KEYS
    if unknown:
        raise ParameterError(
            f"{where}: unknown keys {sorted(unknown)}; allowed: {', '.join(sorted(_KEYS))}"
        )
    folder = path.resolve().parent
    mode = data.get("mode", "grid")
    if mode not in MODES:
        raise ParameterError(f"{where}: mode {mode!r} is unknown; allowed: {', '.join(MODES)}")
    controllers = tuple(_list(data, "controllers", str, where) or ())
    if not controllers:
        raise ParameterError(f"{where}: controllers must name at least one controller")
    for name in controllers:
        controller_spec(name)  # unknown: a ParameterError listing the registered ones
    speeds = tuple(_list(data, "speeds", float, where) or (None,))
    seeds = tuple(_list(data, "seeds", int, where) or (0,))
    if any(seed < 0 for seed in seeds):
        raise ParameterError(f"{where}: seeds must be >= 0, got {list(seeds)}")
    fixed = dict(_table(data, "fixed", where))
    if "simulator" in data:
        if data["simulator"] not in SIMULATORS:
            raise ParameterError(
                f"{where}: simulator {data['simulator']!r} is unknown; allowed: "
                f"{', '.join(SIMULATORS)}"
            )
        fixed["world.simulator"] = data["simulator"]
    parameters = tuple(
        parameter_spec(name, value, where) for name, value in _table(data, "parameters", where)
    )
    if mode == "optimize" and len(controllers) != 1:
        raise ParameterError(
            f"{where}: an optimize study tunes one controller, got {list(controllers)}"
        )
    if mode != "grid" and not parameters:
        raise ParameterError(f"{where}: a {mode} study needs [parameters] to vary")
    terrains = dict(_table(data, "terrains", where))
    unknown = set(terrains) - {"train", "holdout"}
    if unknown or "train" not in terrains:
        raise ParameterError(
            f"{where}: [terrains] needs train (and may have holdout), got {sorted(terrains)}"
        )
    train = terrain_cases(terrains["train"], folder, f"{where} terrains.train")
    holdout = terrain_cases(terrains.get("holdout", []), folder, f"{where} terrains.holdout")
    keep_logs = data.get("keep_logs", True)
    if not isinstance(keep_logs, bool):
        raise ParameterError(f"{where}: keep_logs must be true or false, got {keep_logs!r}")
    robot = _robot(data["robot"], folder, where) if "robot" in data else RobotSource()
    objective = objective_from(dict(_table(data, "objective", where)), where)
    if objective.relative_to and objective.relative_to in controllers:
        raise ParameterError(
            f"{where}: objective.relative_to {objective.relative_to!r} is also studied; "
            "the reference runs with the study's fixed parameters only"
        )
    if objective.relative_to:
        controller_spec(objective.relative_to)
    search: dict[str, Any] = dict(_table(data, "search", where))
    try:
        settings = SearchSettings(**search)
    except TypeError:
        raise ParameterError(
            f"{where}: [search] takes trials, sampler, seed; got {sorted(search)}"
        ) from None
    _check_size(where, mode, controllers, speeds, seeds, parameters, train, holdout, settings)
    return Study(
        name=str(data.get("name", path.stem)),
        path=path.resolve(),
        description=str(data.get("description", "")),
        mode=mode,
        controllers=controllers,
        speeds=speeds,
        seeds=seeds,
        fixed=tuple(sorted(fixed.items())),
        parameters=parameters,
        train=train,
        holdout=holdout,
        objective=objective,
        search=settings,
        keep_logs=keep_logs,
        robot=robot,
    )


def _list(data: dict, key: str, kind: type, where: str) -> list | None:
    values = data.get(key)
    if values is None:
        return None
    if not isinstance(values, list) or not values:
        raise ParameterError(f"{where}: {key} must be a non-empty list, got {values!r}")
    checked = []
    for value in values:
        if kind is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not isinstance(value, kind) or isinstance(value, bool):
            raise ParameterError(f"{where}: {key} holds {kind.__name__} values, got {value!r}")
        if isinstance(value, float) and not math.isfinite(value):
            raise ParameterError(f"{where}: {key} holds finite numbers, got {value!r}")
        checked.append(value)
    return checked


def _table(data: dict, key: str, where: str) -> list[tuple[str, object]]:
    table = data.get(key, {})
    if not isinstance(table, dict):
        raise ParameterError(f"{where}: [{key}] must be a table, got {table!r}")
    return list(table.items())


def _robot(value: object, folder: Path, where: str) -> RobotSource:
    """A study's ``robot``.

    A URDF path relative to the study file, or ``python:MODULE``
    (:meth:`~wbr_dyn.model.robot_source.RobotSource.named`).
    """
    if not isinstance(value, str) or not value:
        raise ParameterError(f"{where}: robot must be a URDF path or python:MODULE, got {value!r}")
    if not value.startswith(PYTHON_ROBOT):
        return RobotSource(str((folder / value).resolve()))
    try:
        return RobotSource.named(value)
    except UrdfError as error:
        raise ParameterError(f"{where}: {error}") from None


def recorded_robot(study_text: str) -> RobotSource | None:
    """The robot a study ran, from its file's text as ``study.json`` records it.

    The shipped DIABLO, a ``python:MODULE`` package's, or None for a URDF path (relative to a study
    file that is no longer known).
    """
    value = tomllib.loads(study_text).get("robot")
    if value is None:
        return RobotSource()
    if isinstance(value, str) and value.startswith(PYTHON_ROBOT):
        return _robot(value, Path("."), "the study's robot")
    return None


def _check_size(
    where: str,
    mode: str,
    controllers: tuple,
    speeds: tuple,
    seeds: tuple,
    parameters: tuple,
    train: tuple,
    holdout: tuple,
    search: "SearchSettings",
) -> None:
    """Refuse a study of more than ``MAX_RUNS`` runs, counted before any is expanded.

    Each trial (a grid point, or a draw, and the defaults) runs every training terrain
    at every speed and seed, for each controller.

    Raises:
        ParameterError: the study holds more runs than that.
    """
    if mode == "grid":
        trials = math.prod(len(spec.grid_values()) for spec in parameters) if parameters else 1
    else:
        trials = search.trials + 1
    runs = len(controllers) * len(speeds) * len(seeds) * (trials * len(train) + 2 * len(holdout))
    if runs > MAX_RUNS:
        raise ParameterError(
            f"{where}: the study asks for {runs} runs; a study may have at most MAX_RUNS = "
            f"{MAX_RUNS} (sim.study.limits): split it"
        )
