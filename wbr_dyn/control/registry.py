"""Controllers by name: the shipped ones, those of installed packages, and a user's.

A controller is registered with a name, a function that builds it for a
robot from its parameters, and a function giving its default parameters
(a frozen dataclass tree, which ``--set controller.NAME=VALUE`` and config
files override field by field)::

    from wbr_dyn.control.registry import register_controller

    register_controller("mine", MyController, MyParameters.for_robot, "what it does")

The shipped controllers (:mod:`~wbr_dyn.control.shipped_controllers`) are
registered on first use. A package adds its own through the entry-point
group ``wbr_dyn.controllers`` (each entry a module that registers when
imported); a single file or module is loaded with :func:`load_plugin`
(``wbr --plugin FILE``).
"""

import importlib
import importlib.util
import sys
from collections.abc import Callable
from dataclasses import dataclass, is_dataclass
from importlib import metadata
from pathlib import Path
from typing import Any

from ..exceptions import ParameterError
from ..model.robot_model import RobotModel
from .controller import Controller

ENTRY_POINT_GROUP = "wbr_dyn.controllers"


@dataclass(frozen=True)
class NoParameters:
    """The parameter tree of a controller that has none."""


@dataclass(frozen=True)
class ControllerSpec:
    """How to make one controller."""

    name: str
    build: Callable[[RobotModel, Any], Controller]  # (robot, parameters) -> controller
    default_parameters: Callable[[RobotModel], Any]  # robot -> frozen dataclass tree
    description: str = ""


_REGISTRY: dict[str, ControllerSpec] = {}
_PLUGINS: list[str] = []
_discovered = False


def register_controller(
    name: str,
    build: Callable[[RobotModel, Any], Controller],
    default_parameters: Callable[[RobotModel], Any] | None = None,
    description: str = "",
) -> None:
    """Make ``name`` available to every command (``--controller NAME``).

    Registering a name again replaces its entry, so a plugin reloaded in a
    worker process is harmless.
    """
    _discover()  # the shipped controllers first, whoever registers first
    if not isinstance(name, str) or not name or any(c.isspace() or c in ",/" for c in name):
        raise ParameterError(
            f"controller name must be a non-empty word without spaces, ',' or '/', got {name!r}"
        )
    if not callable(build):
        raise ParameterError(f"controller {name!r}: build must be callable, got {build!r}")
    _REGISTRY[name] = ControllerSpec(
        name, build, default_parameters or (lambda robot: NoParameters()), description
    )


def _discover() -> None:
    """Register the shipped controllers and those of installed packages, once."""
    global _discovered
    if _discovered:
        return
    _discovered = True  # before the imports: they register, which comes back here
    from .shipped_controllers import SHIPPED

    for name, build, defaults, description in SHIPPED:
        register_controller(name, build, defaults, description)

    for entry in metadata.entry_points(group=ENTRY_POINT_GROUP):
        try:
            entry.load()
        except Exception as exc:  # a broken plugin must not take the toolkit down
            raise ParameterError(
                f"controller plugin {entry.name!r} ({entry.value}) failed to load: {exc}"
            ) from None


def controller_names() -> tuple[str, ...]:
    """Every registered controller, shipped ones first."""
    _discover()
    return tuple(_REGISTRY)


def controller_spec(name: str) -> ControllerSpec:
    """The entry of ``name``, or a :class:`ParameterError` listing the allowed names."""
    _discover()
    try:
        return _REGISTRY[name]
    except KeyError:
        raise ParameterError(
            f"unknown controller {name!r}; allowed: {', '.join(_REGISTRY)}"
        ) from None


def default_parameters(name: str, robot: RobotModel) -> Any:
    """The default parameter tree of controller ``name`` for ``robot``."""
    parameters = controller_spec(name).default_parameters(robot)
    if not is_dataclass(parameters):
        raise ParameterError(
            f"controller {name!r}: default_parameters must return a dataclass, "
            f"got {type(parameters).__name__}"
        )
    return parameters


def make_controller(name: str, robot: RobotModel, parameters: Any = None) -> Controller:
    """Controller ``name`` for ``robot`` (its defaults when ``parameters`` is None)."""
    spec = controller_spec(name)
    if parameters is None:
        parameters = default_parameters(name, robot)
    controller = spec.build(robot, parameters)
    if not isinstance(controller, Controller):
        raise ParameterError(
            f"controller {name!r} built a {type(controller).__name__}, which lacks "
            "log_channels, reset() or step(observation, dt)"
        )
    return controller


def load_plugin(source: str) -> None:
    """Import a module (dotted name) or a Python file that registers controllers."""
    if source in _PLUGINS:
        return
    path = Path(source)
    try:
        if path.suffix == ".py":
            if not path.is_file():
                raise ParameterError(f"plugin file not found: {path}")
            module_name = f"wbr_dyn_plugin_{path.stem}"
            spec = importlib.util.spec_from_file_location(module_name, path)
            if spec is None or spec.loader is None:
                raise ParameterError(f"cannot import plugin file {path}")
            module = importlib.util.module_from_spec(spec)
            sys.modules[module_name] = module
            spec.loader.exec_module(module)
        else:
            importlib.import_module(source)
    except ParameterError:
        raise
    except SystemExit as exc:  # a plugin's sys.exit() must not end the command quietly
        raise ParameterError(
            f"plugin {source!r} called sys.exit({exc.code!r}) while loading; a plugin "
            "registers controllers and returns"
        ) from None
    except Exception as exc:
        raise ParameterError(
            f"plugin {source!r} failed to load: {type(exc).__name__}: {exc}"
        ) from None
    _PLUGINS.append(source)


def loaded_plugins() -> tuple[str, ...]:
    """The plugins loaded so far, in order (for worker processes to load them too)."""
    return tuple(_PLUGINS)
