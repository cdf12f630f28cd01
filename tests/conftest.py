"""Shared fixtures: the shipped robot and modified copies of its URDF."""

from collections.abc import Callable
from pathlib import Path

import pytest

from wbr_dyn import RobotModel, default_urdf_path, load_robot_model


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
