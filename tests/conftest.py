"""Shared fixtures: the shipped robot, Upkie's published model, modified copies of
the shipped URDF."""

import json
import os
from collections.abc import Callable
from functools import cache
from pathlib import Path

import pytest

from wbr_dyn import RobotModel, controller_names, default_urdf_path, load_robot_model
from wbr_dyn.control import registry


@cache
def _mapped_durations(stats: Path) -> dict[str, float]:
    """[s] each test's time in mutmut's mapping pass (``mutmut-stats.json``)."""
    return json.loads(stats.read_text())["duration_by_test"]


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Under ``make mutate``, a mutant's tests run fastest first, by mutmut's own timing of
    each: mutmut stops at the first failure, so a killed mutant is killed soonest. The
    verdict does not depend on the order; a survivor runs them all."""
    stats = config.rootpath / "mutmut-stats.json"
    if os.environ.get("MUTANT_UNDER_TEST", "") in ("", "stats") or not stats.is_file():
        return
    durations = _mapped_durations(stats)
    items.sort(key=lambda item: durations.get(item.nodeid, 0.0))


@pytest.fixture(scope="session")
def robot() -> RobotModel:
    """The shipped DIABLO model."""
    return load_robot_model()


@pytest.fixture(scope="session")
def upkie_urdf() -> Path:
    """Upkie's URDF from the ``upkie_description`` package (a test dependency)."""
    import upkie_description

    return Path(upkie_description.URDF_PATH)


@pytest.fixture(scope="session")
def upkie(upkie_urdf: Path) -> RobotModel:
    """Upkie's published model, its roles found from its kinematic tree."""
    return load_robot_model(upkie_urdf)


@pytest.fixture(scope="session", params=["diablo", "upkie"])
def any_robot(request: pytest.FixtureRequest) -> RobotModel:
    """Each of the two robots the tests cover: the shipped DIABLO, then Upkie."""
    return request.getfixturevalue("robot" if request.param == "diablo" else "upkie")


@pytest.fixture
def modified_urdf(tmp_path: Path) -> Callable[..., Path]:
    """Write a copy of the shipped URDF with text replacements applied.

    Each replacement (old, new) must match at least once, so a test cannot
    pass by silently modifying nothing.
    """

    def make(*replacements: tuple[str, str], count: int = -1) -> Path:
        text = default_urdf_path().read_text()
        for old, new in replacements:
            assert old in text, f"replacement target not in URDF: {old!r}"
            text = text.replace(old, new, count)
        path = tmp_path / "modified.urdf"
        path.write_text(text)
        return path

    return make


@pytest.fixture
def head_pan_urdf(modified_urdf: Callable[..., Path]) -> Path:
    """The shipped URDF with a head that pans about z on the body, its joint the tree's
    first movable one (ahead of the legs): a movable joint that is no leg's."""
    head = (
        '  <link name="head"><inertial><mass value="0.1"/>'
        '<inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>'
        "</link>\n"
        '  <joint name="head_pan" type="revolute"><parent link="body"/><child link="head"/>'
        '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>\n'
    )
    anchor = "  <!-- ===================== left leg"
    return modified_urdf((anchor, head + anchor))


@pytest.fixture(autouse=True)
def registered_controllers():
    """Each test starts with the shipped controllers only: plugins a test loads are
    taken out after it."""
    controller_names()  # the shipped ones registered
    shipped, plugins = dict(registry._REGISTRY), list(registry._PLUGINS)
    yield
    registry._REGISTRY.clear()
    registry._REGISTRY.update(shipped)
    registry._PLUGINS[:] = plugins
