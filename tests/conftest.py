"""Shared fixtures: the shipped robot and modified copies of its URDF."""

from collections.abc import Callable
from pathlib import Path

import pytest

from wbr_dyn import RobotModel, controller_names, default_urdf_path, load_robot_model
from wbr_dyn.control import registry


@pytest.fixture(scope="session")
def robot() -> RobotModel:
    """The shipped DIABLO model."""
    return load_robot_model()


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
