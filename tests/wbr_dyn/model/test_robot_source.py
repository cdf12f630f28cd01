"""Where a robot comes from (``robot_source``): shipped names and description packages."""

from pathlib import Path

import pytest

from wbr_dyn import default_urdf_path
from wbr_dyn.exceptions import UrdfError
from wbr_dyn.model.robot_source import RobotSource
from wbr_dyn.paths import shipped_robots


def test_a_shipped_name_is_its_urdf_in_the_urdf_folder():
    for name, urdf in shipped_robots().items():
        assert RobotSource.named(name) == RobotSource(str(urdf))


def test_python_module_is_the_packages_urdf_path():
    upkie_description = pytest.importorskip("upkie_description")
    source = RobotSource.named("python:upkie_description")
    assert Path(source.urdf) == Path(upkie_description.URDF_PATH).resolve()
    assert source.load().parameters.wheel_radius == pytest.approx(0.06, abs=0.01)


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("moon", "unknown robot 'moon'; shipped: diablo, diablo_webots, "),
        ("python:no_such_description", "no Python package 'no_such_description'"),
        ("python:json", "no URDF_PATH naming a file, got None"),
    ],
)
def test_an_unknown_robot_is_refused_with_what_is_allowed(name, message):
    with pytest.raises(UrdfError, match=message):
        RobotSource.named(name)


def test_a_source_loads_its_own_description(tmp_path):
    """The description a source names is the one read, not the one beside the URDF."""
    text = default_urdf_path().with_suffix(".toml").read_text()
    named = tmp_path / "named.toml"
    named.write_text(text.replace('name = "diablo"', 'name = "named"'))
    assert RobotSource(str(default_urdf_path()), str(named)).load().description.name == "named"
    assert RobotSource(str(default_urdf_path())).load().description.name == "diablo"
