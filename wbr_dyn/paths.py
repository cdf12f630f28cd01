"""Where the robot description ships."""

from pathlib import Path

_PACKAGE_DIR = Path(__file__).resolve().parent

# A wheel carries the URDF inside the package (pyproject's force-include);
# a source checkout or editable install finds it in the top-level urdf/.
_CANDIDATES = (
    _PACKAGE_DIR / "urdf" / "diablo.urdf",
    _PACKAGE_DIR.parent / "urdf" / "diablo.urdf",
)


def default_urdf_path() -> Path:
    """Path of the DIABLO URDF that ships with wbr-dyn."""
    for candidate in _CANDIDATES:
        if candidate.is_file():
            return candidate
    return _CANDIDATES[-1]
