"""The controller registry: names, specs, defaults, building, and plugin files."""

from dataclasses import dataclass
from typing import ClassVar

import pytest

from wbr_dyn import ParameterError
from wbr_dyn.control import registry
from wbr_dyn.control.controller import Command
from wbr_dyn.control.registry import (
    NoParameters,
    controller_names,
    controller_spec,
    default_parameters,
    load_plugin,
    loaded_plugins,
    make_controller,
    register_controller,
)


@dataclass(frozen=True)
class Gains:
    gain: float = 1.0  # [N m]


class Recorder:
    """A controller that keeps what it was built with."""

    log_channels: ClassVar[dict[str, int]] = {}

    def __init__(self, robot, parameters) -> None:
        self.robot, self.parameters = robot, parameters

    def reset(self) -> None:
        pass

    def step(self, observation, dt: float) -> Command:
        return Command(())


@pytest.mark.parametrize("name", ["", "two words", "a,b", "a/b", "tab\there", 5, None])
def test_a_name_that_is_not_one_word_is_refused(name):
    with pytest.raises(ParameterError, match="non-empty word without spaces, ',' or '/'"):
        register_controller(name, Recorder)


@pytest.mark.parametrize("name", ["X", "lqr-suspension_2", "v1.0", "ünï"])
def test_any_word_without_a_comma_or_a_slash_is_a_name(name):
    register_controller(name, Recorder)
    assert controller_spec(name).name == name


def test_a_build_that_cannot_be_called_is_refused():
    with pytest.raises(ParameterError, match="'mine': build must be callable, got 3"):
        register_controller("mine", 3)


def test_a_registered_controller_keeps_its_name_description_and_defaults(robot):
    """Without default parameters it has none (NoParameters), without a description an
    empty one; it is listed after the shipped controllers."""
    shipped = controller_names()
    register_controller("bare", Recorder)
    register_controller("tuned", Recorder, lambda robot: Gains(2.0), "a tuned one")
    assert controller_names() == (*shipped, "bare", "tuned")
    bare, tuned = controller_spec("bare"), controller_spec("tuned")
    assert (bare.name, bare.description) == ("bare", "")
    assert (tuned.name, tuned.description) == ("tuned", "a tuned one")
    assert default_parameters("bare", robot) == NoParameters()
    assert default_parameters("tuned", robot) == Gains(2.0)


def test_a_controller_is_built_with_the_parameters_given_else_its_defaults(robot):
    """The defaults are the robot's (here its wheel radius as the gain)."""
    register_controller("tuned", Recorder, lambda robot: Gains(robot.parameters.wheel_radius))
    built = make_controller("tuned", robot)
    assert built.robot is robot
    assert built.parameters == Gains(robot.parameters.wheel_radius)
    assert make_controller("tuned", robot, Gains(5.0)).parameters == Gains(5.0)


def test_defaults_that_are_not_a_dataclass_and_a_build_that_is_no_controller_are_refused(
    robot,
):
    register_controller("loose", Recorder, lambda robot: {"gain": 1.0})
    with pytest.raises(
        ParameterError, match="'loose': default_parameters must return a dataclass, got dict"
    ):
        default_parameters("loose", robot)
    register_controller("odd", lambda robot, parameters: object())
    with pytest.raises(ParameterError, match="'odd' built a object, which lacks"):
        make_controller("odd", robot)


def test_an_unknown_name_is_refused_with_the_allowed_ones():
    with pytest.raises(ParameterError, match=r"unknown controller 'nope'; allowed: baseline, "):
        controller_spec("nope")


def test_a_plugin_file_registers_once_and_is_remembered(tmp_path):
    """Loading it twice imports it once (the second load is a no-op), and the loaded
    plugins list it for worker processes."""
    count = tmp_path / "count.txt"
    plugin = tmp_path / "counted.py"
    plugin.write_text(
        "from pathlib import Path\n"
        "from wbr_dyn.control.registry import register_controller\n"
        f"path = Path({str(count)!r})\n"
        "path.write_text(str(int(path.read_text() or 0) + 1) if path.exists() else '1')\n"
        "register_controller('counted', lambda robot, parameters: None)\n"
    )
    load_plugin(str(plugin))
    load_plugin(str(plugin))
    assert count.read_text() == "1"
    assert "counted" in controller_names()
    assert loaded_plugins()[-1] == str(plugin)


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("raise RuntimeError('boom')", "failed to load: RuntimeError: boom"),
        ("import sys\nsys.exit(3)", r"called sys.exit\(3\) while loading"),
    ],
)
def test_a_plugin_that_fails_or_exits_while_loading_is_refused_by_name(tmp_path, body, message):
    plugin = tmp_path / "broken.py"
    plugin.write_text(body + "\n")
    with pytest.raises(ParameterError, match=message):
        load_plugin(str(plugin))
    assert str(plugin) not in registry.loaded_plugins()


def test_a_module_by_its_dotted_name_is_imported_and_remembered():
    load_plugin("json")
    assert loaded_plugins()[-1] == "json"


def test_a_missing_module_is_refused_by_name():
    with pytest.raises(ParameterError, match="plugin 'no_such_module_here' failed to load"):
        load_plugin("no_such_module_here")


def test_discovery_registers_the_shipped_controllers_then_the_installed_plugins(monkeypatch):
    """In a fresh registry (as a new process has it) the first lookup registers each
    shipped controller with its build, defaults and description, in their order, then
    loads the entry points of the group ``wbr_dyn.controllers``, whose plugin registers
    itself; a second lookup discovers nothing again."""
    from wbr_dyn.control.shipped_controllers import SHIPPED

    asked, loaded = [], []

    class EntryPoint:
        name, value = "recorder", "tests:Recorder"

        def load(self):
            loaded.append(self.name)
            register_controller("recorder", Recorder, description="from an entry point")

    def entry_points(group):
        asked.append(group)
        return [EntryPoint()] if group == "wbr_dyn.controllers" else []

    monkeypatch.setattr(registry, "_REGISTRY", {})
    monkeypatch.setattr(registry, "_discovered", False)
    monkeypatch.setattr(registry.metadata, "entry_points", entry_points)
    names = controller_names()
    assert names == (*(entry[0] for entry in SHIPPED), "recorder")
    for name, build, defaults, description in SHIPPED:
        spec = controller_spec(name)
        assert (spec.name, spec.build, spec.default_parameters, spec.description) == (
            name,
            build,
            defaults,
            description,
        )
    assert controller_spec("recorder").description == "from an entry point"
    assert controller_names() == names
    assert asked == ["wbr_dyn.controllers"] and loaded == ["recorder"]
