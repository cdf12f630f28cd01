"""Where a robot comes from (``robot_source``): shipped names and description packages."""

from pathlib import Path

import pytest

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
        ("moon", "unknown robot 'moon'; shipped: diablo"),
        ("python:no_such_description", "no Python package 'no_such_description'"),
        ("python:json", "no URDF_PATH naming a file, got None"),
    ],
)
def test_an_unknown_robot_is_refused_with_what_is_allowed(name, message):
    with pytest.raises(UrdfError, match=message):
        RobotSource.named(name)
