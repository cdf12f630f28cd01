"""The paper's estimator run offline on a log's sensors, against full dynamics and the engine.

A MuJoCo drive on flat ground, read by its sensors noise-free at 1 kHz and at DIABLO's
SDK rate (50 Hz): the ground's normal force the estimate implies, and the full-dynamics
reference on the measured motion, each within a tenth of the mean wheel load (RMS) of
the engine's contact force; both detectors find the wheels on the ground all along.
Written as the SDK's bag and imported, the same records give the same estimate.
"""

import numpy as np
import pytest
from click.testing import CliRunner

from analysis.logs.log_mapping import ROLES, load_mapping
from analysis.logs.log_writers import write_diablo_bag
from analysis.logs.measured_log import import_log
from analysis.logs.offline_estimation import errors, offline_estimate
from analysis.logs.simulated_records import run_records
from sim.cli import main
from sim.runner import run


@pytest.fixture(scope="module")
def drive(robot):
    """4 s on flat ground in MuJoCo: standing, then driving off at 0.5 m/s."""
    settings = {"world.simulator": "mujoco", "world.compiled": True, "scenario.duration": 4.0}
    return run("flat", "baseline", settings, robot)


@pytest.mark.parametrize("stride", [1, 20], ids=["1-kHz", "50-Hz"])
def test_the_estimate_and_the_reference_are_within_a_tenth_of_the_load_of_the_engine(
    robot, drive, stride
):
    result = errors(offline_estimate(drive, robot, stride))
    assert result["rate"] == pytest.approx(1000.0 / stride)
    tenth = 0.1 * min(result["reference_mean"])
    assert max(result["estimate_vs_truth"]["rms"]) < tenth
    assert max(result["reference_vs_truth"]["rms"]) < tenth
    assert result["table_i_on_ground_share"] == [1.0, 1.0]
    assert result["force_detector_on_ground_share"] == [1.0, 1.0]


def test_an_imported_bag_of_the_run_gives_the_run_s_estimate(robot, drive, tmp_path):
    """The bag holds the currents for K_t = 1 N m/A, the shipped mapping's."""
    bag = write_diablo_bag(
        run_records(drive, robot, stride=20), tmp_path / "bag", dict.fromkeys(ROLES, 1.0)
    )
    measured = offline_estimate(import_log(bag, load_mapping("diablo-sdk"), robot), robot)
    simulated = offline_estimate(drive, robot, stride=20)
    assert measured.truth is None
    np.testing.assert_allclose(measured.normal_force, simulated.normal_force, atol=1e-9)
    np.testing.assert_allclose(measured.reference, simulated.reference, atol=1e-9)


def test_the_wheel_coupling_enters_as_eq_6_says(robot, drive):
    """k1 = k2 = 0 leaves the wheel motor's reaction out: the estimate moves by it."""
    analytic = offline_estimate(drive, robot, stride=20)
    without = offline_estimate(drive, robot, stride=20, k=(0.0, 0.0))
    assert not np.allclose(analytic.paper_force, without.paper_force)
    np.testing.assert_array_equal(analytic.reference, without.reference)


def test_wbr_estimate_reports_and_writes_its_figures(robot, drive, tmp_path):
    path = drive.save(tmp_path / "drive.npz")
    out = tmp_path / "estimate.json"
    result = CliRunner().invoke(main, ["estimate", str(path), "--stride", "20", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "175 records at 50.0 Hz from 0.5 s" in result.output  # 4 s at 50 Hz, from 0.5 s
    assert "estimate - engine RMS [N]" in result.output
    assert out.is_file()
    bad = CliRunner().invoke(main, ["estimate", str(path), "--k1", "1"])
    assert bad.exit_code == 2
