"""The package layering: wbr_dyn imports neither sim nor analysis; analysis never PyBullet."""

import subprocess
import sys

import pytest

CHECK = """
import sys
import {module}
bad = sorted(name for name in sys.modules if name.split('.')[0] in {forbidden!r})
print(','.join(bad))
"""


@pytest.mark.parametrize(
    ("module", "forbidden"),
    [
        ("wbr_dyn", ("sim", "analysis", "pybullet")),
        ("wbr_dyn.head_stabilizer", ("sim", "analysis", "pybullet", "scipy")),
        ("wbr_dyn.diablo_controller", ("sim", "analysis", "pybullet", "scipy")),
        ("analysis.reproduction_report", ("pybullet", "sim")),
        ("analysis.cli", ("pybullet", "sim")),
    ],
)
def test_imports_point_one_way(module, forbidden):
    completed = subprocess.run(
        [sys.executable, "-c", CHECK.format(module=module, forbidden=set(forbidden))],
        capture_output=True,
        text=True,
        check=True,
    )
    assert completed.stdout.strip() == "", f"{module} pulls in {completed.stdout.strip()}"
