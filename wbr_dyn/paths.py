"""Where the robot descriptions that ship with wbr-dyn are, and a URDF's packages."""

from pathlib import Path

_PACKAGE_DIR = Path(__file__).resolve().parent

# A wheel carries the urdf/ folder inside the package (pyproject's force-include);
# a source checkout or editable install finds it at the top level.
_CANDIDATES = (_PACKAGE_DIR / "urdf", _PACKAGE_DIR.parent / "urdf")


def urdf_folder() -> Path:
    """The folder of the shipped URDFs."""
    for candidate in _CANDIDATES:
        if (candidate / "diablo.urdf").is_file():
            return candidate
    return _CANDIDATES[-1]


def default_urdf_path() -> Path:
    """Path of the DIABLO URDF that ships with wbr-dyn, the default robot."""
    return urdf_folder() / "diablo.urdf"


def shipped_robots() -> dict[str, Path]:
    """The robots that ship with wbr-dyn, by name (their URDF's stem)."""
    return {path.stem: path for path in sorted(urdf_folder().glob("*.urdf"))}


def package_folders(urdf_path: Path) -> list[Path]:
    """The folders a URDF's ``package://NAME/rest`` paths are looked up in, nearest first.

    Its parents, so that NAME/rest lies below one of them (a ROS package's layout,
    and a Python description package's).
    """
    return list(Path(urdf_path).resolve().parents)
