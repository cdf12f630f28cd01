"""The committed logs of ``examples/logs/`` import from a clean clone, as the runs wrote them.

Each was written by ``examples/write_robot_logs.py`` from a MuJoCo run that starts in
Pinocchio's balanced stance: the first record's legs must be that stance's angles
(``static_stance.balanced_stance`` at the nominal leg length), the wheels at 0.
"""

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from analysis.logs.log_mapping import load_mapping
from analysis.logs.measured_log import import_log
from sim.cli import main
from wbr_dyn.model.static_stance import balanced_stance
from wbr_dyn.run_log import RunLog

LOGS = Path(__file__).resolve().parents[3] / "examples" / "logs"


def _assert_starts_in_the_balanced_stance(log, robot):
    stance = balanced_stance(robot, robot.nominal_leg_length())
    model = robot.model
    wheels = {leg.wheel_joint_id for leg in robot.legs.values()}
    for column, name in enumerate(robot.joint_names()):
        joint = model.getJointId(name)
        expected = 0.0 if joint in wheels else stance.q[model.joints[joint].idx_q]
        assert log["joint_positions"][0, column] == pytest.approx(expected, abs=1e-12), name


@pytest.mark.parametrize(
    ("name", "mapping", "records", "rate"),
    [
        ("diablo_sdk_50hz", "diablo-sdk", 150, 50.0),
        ("diablo_table_100hz.csv", "table", 300, 100.0),
    ],
)
def test_diablo_s_logs_import_at_their_rate_from_the_balanced_stance(
    robot, name, mapping, records, rate
):
    log = import_log(LOGS / name, load_mapping(mapping), robot)
    assert len(log) == records
    report = log.metadata["measured"]["stamps"]["joints"]
    assert report["rate"] == pytest.approx(rate, rel=1e-6)
    assert (report["out_of_order"], report["duplicates"], report["gaps"]) == (0, 0, [])
    _assert_starts_in_the_balanced_stance(log, robot)
    assert log.metadata["measured"]["specific_force_median_norm"] == pytest.approx(9.81, abs=0.05)


def test_upkie_s_spine_log_imports_at_1_khz_from_the_balanced_stance(upkie):
    log = import_log(LOGS / "upkie_spine_1khz.mpack", load_mapping("upkie"), upkie)
    assert len(log) == 250
    assert log.metadata["measured"]["rate"] == pytest.approx(1000.0, rel=1e-3)
    _assert_starts_in_the_balanced_stance(log, upkie)


def test_wbr_import_reads_the_committed_bag(tmp_path):
    out = tmp_path / "diablo.npz"
    result = CliRunner().invoke(main, ["import", str(LOGS / "diablo_sdk_50hz"), "--out", str(out)])
    assert result.exit_code == 0, result.output
    log = RunLog.load(out)
    assert log.status == "measured"
    assert np.all(np.isfinite(log["joint_torques"]))
