"""The package layering: wbr_dyn imports neither sim nor analysis (nor a simulator or a
plotting library); analysis never imports a simulator; the library's layers point one way
(terrain and model below estimation, estimation below control)."""

import subprocess
import sys

import pytest

CHECK = """
import sys
import {module}
forbidden = {forbidden!r}
bad = sorted(
    name for name in sys.modules
    if any(name == f or name.startswith(f + '.') for f in forbidden)
)
print(','.join(bad))
"""
LIBRARY_FORBIDDEN = ("sim", "analysis", "pybullet", "mujoco", "matplotlib", "meshcat")


@pytest.mark.parametrize(
    ("module", "forbidden"),
    [
        ("wbr_dyn", LIBRARY_FORBIDDEN),
        ("wbr_dyn.control.registry", LIBRARY_FORBIDDEN),
        ("wbr_dyn.control.shipped_controllers", LIBRARY_FORBIDDEN),
        (
            "wbr_dyn.model.robot_model",
            (*LIBRARY_FORBIDDEN, "wbr_dyn.control", "wbr_dyn.estimation"),
        ),
        ("wbr_dyn.model.wsdip", (*LIBRARY_FORBIDDEN, "wbr_dyn.control", "wbr_dyn.estimation")),
        ("wbr_dyn.terrain.files", (*LIBRARY_FORBIDDEN, "wbr_dyn.control", "wbr_dyn.model")),
        ("wbr_dyn.estimation.leg_sensing", (*LIBRARY_FORBIDDEN, "wbr_dyn.control")),
        ("wbr_dyn.estimation.head_velocity_filter", (*LIBRARY_FORBIDDEN, "wbr_dyn.control")),
        ("analysis.reproduction.reproduction_report", ("pybullet", "mujoco", "sim")),
        ("analysis.cli", ("pybullet", "mujoco", "sim")),
        ("analysis.logs.measured_log", ("pybullet", "mujoco", "sim")),
        ("analysis.logs.simulated_records", ("pybullet", "mujoco", "sim")),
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
