"""The model tests' robots, built per test in mutmut's pass that maps each test to the
functions it calls (``MUTANT_UNDER_TEST=stats``, ``make mutate``), shared elsewhere.

That pass credits what a fixture calls to the test that first builds it: a model shared
by the model tests would map the functions that build it (URDF parsing, the roles, the
parameters) to one test, and their mutants would run against that test alone. Built
per model test there, those functions map to every model test. The other packages'
tests share one model in every pass: the model tests are the ones that judge how it
is built, and crediting every test of the suite with it would run each surviving
model mutant against all of them.
"""

import os
from pathlib import Path

import pytest

from wbr_dyn import RobotModel, default_urdf_path, load_robot_model


def per_test_when_mapping(fixture_name: str, config: pytest.Config) -> str:
    """``function`` in mutmut's mapping pass, ``session`` otherwise."""
    del fixture_name, config
    return "function" if os.environ.get("MUTANT_UNDER_TEST") == "stats" else "session"


@pytest.fixture(scope=per_test_when_mapping)
def robot() -> RobotModel:
    """The shipped DIABLO model."""
    return load_robot_model()


@pytest.fixture(scope=per_test_when_mapping)
def upkie(upkie_urdf: Path) -> RobotModel:
    """Upkie's published model."""
    return load_robot_model(upkie_urdf)


@pytest.fixture(scope=per_test_when_mapping, params=["diablo", "upkie"])
def any_robot(request: pytest.FixtureRequest) -> RobotModel:
    """Each of the two robots: the shipped DIABLO, then Upkie."""
    return request.getfixturevalue("robot" if request.param == "diablo" else "upkie")


@pytest.fixture(scope=per_test_when_mapping)
def offset_links(tmp_path_factory: pytest.TempPathFactory) -> RobotModel:
    """DIABLO with its thighs' and shanks' centres of mass off the legs' axes (20 mm and
    15 mm ahead, the shanks' 10 mm higher), so that every term of the carried CoM and of
    the legs' weight is nonzero; the shipped models keep their links on the axes."""
    text = default_urdf_path().read_text()
    for old, new in (
        ('<origin xyz="0 0 -0.00814405" rpy="0 0 0"/>', '<origin xyz="0.02 0 -0.00814405"/>'),
        (
            '<origin xyz="0 0 -0.07" rpy="0 0 0"/>\n      <mass value="0.174923"/>',
            '<origin xyz="0.015 0 -0.06"/>\n      <mass value="0.174923"/>',
        ),
    ):
        assert text.count(old) == 2, old  # both legs
        text = text.replace(old, new)
    path = tmp_path_factory.mktemp("offset_links") / "offset_links.urdf"
    path.write_text(text)
    return load_robot_model(path)


@pytest.fixture(params=["diablo", "upkie", "offset_links"])
def robot_layout(request: pytest.FixtureRequest) -> RobotModel:
    """The two robots, and DIABLO with its leg links' masses off the legs' axes."""
    fixture = {"diablo": "robot", "upkie": "upkie"}.get(request.param, request.param)
    return request.getfixturevalue(fixture)
