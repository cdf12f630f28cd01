"""What a result was made with: the checkout's git revision and packages' versions."""

import subprocess
from importlib import metadata
from pathlib import Path

# the packages a run log names
LOGGED_PACKAGES = ("wbr-dyn", "pin", "pybullet", "mujoco", "numpy")


def git_revision() -> str:
    """The checkout's HEAD, or ``unknown`` outside a git checkout."""
    try:
        return subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=Path(__file__).resolve().parent,
            capture_output=True,
            text=True,
            check=True,
            timeout=5,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def package_versions(names: tuple[str, ...]) -> dict[str, str]:
    """Installed versions (``unknown`` for a package that is not installed)."""
    found = {}
    for name in names:
        try:
            found[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            found[name] = "unknown"
    return found
