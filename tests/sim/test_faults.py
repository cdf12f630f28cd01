"""Fault scenarios: the catalogue, contact metrics, and wbr faults / run --scenario."""

import numpy as np
import pytest
from click.testing import CliRunner

from analysis.faults.fault_results import read_fault_records
from analysis.measure.contact_metrics import contact_metrics
from sim.cli import main
from sim.fault_scenarios import PUSH_SHARE, curb_under_one_wheel, fault_scenarios
from sim.runner import run
from sim.scenario import RunParameters
from wbr_dyn.model.robot_model import load_robot_model
from wbr_dyn.overrides import apply_overrides
from wbr_dyn.run_log import RunLog


def _log(truth, detected):
    truth, detected = np.asarray(truth, float), np.asarray(detected, float)
    return RunLog(
        {
            "time": np.arange(len(truth)) * 0.001,
            "contact_true": truth,
            "contact_estimated": detected,
        }
    )


def test_contact_metrics_of_a_hand_made_case():
    # Left leg lifts at sample 3 and is detected 2 samples later; one false off on the right.
    truth = [[1, 1], [1, 1], [1, 1], [0, 1], [0, 1], [0, 1], [0, 1], [1, 1]]
    detected = [[1, 1], [1, 1], [1, 0], [1, 1], [1, 1], [0, 1], [0, 1], [0, 1]]
    metrics = contact_metrics(_log(truth, detected))
    assert metrics.lift_offs == 1
    assert metrics.latency == pytest.approx(0.002)
    assert metrics.false_off == 2  # the right leg at sample 2, the left at sample 7
    assert metrics.recall == pytest.approx(2 / 4)
    assert metrics.precision == pytest.approx(2 / 4)
    assert metrics.accuracy == pytest.approx(12 / 16)


def test_the_curb_is_under_the_left_wheel_only():
    curb = curb_under_one_wheel(0.03)
    assert curb.height(1.5, 0.24) == pytest.approx(0.03)
    assert curb.height(1.5, -0.24) == pytest.approx(0.0)
    assert curb.varies_across_y


def test_every_scenario_has_a_description_and_valid_overrides(robot):
    for name, entry in fault_scenarios().items():
        assert entry.description, name
        apply_overrides(RunParameters.defaults(robot, "admittance"), entry.overrides)


def test_run_a_scenario_and_refuse_an_unknown_one(tmp_path):
    runner = CliRunner()
    out = tmp_path / "push.npz"
    result = runner.invoke(
        main, ["run", "--scenario", "push-forward", "--duration", "2.5", "--out", str(out)]
    )
    assert result.exit_code == 0, result.output
    push = RunLog.load(out).metadata["parameters"]["scenario"]["push_force"]
    weight = load_robot_model().parameters.weight
    assert push == pytest.approx([PUSH_SHARE * weight, 0.0, 0.0], rel=1e-5)
    result = runner.invoke(main, ["run", "--scenario", "meteor", "--out", str(tmp_path / "x.npz")])
    assert result.exit_code == 2 and "unknown scenario 'meteor'" in result.output
    assert not (tmp_path / "x.npz").exists()


@pytest.mark.slow  # the whole catalogue with both detectors, about 50 s; CI runs the
# scenarios' own tests above
def test_faults_table(tmp_path):
    result = CliRunner().invoke(main, ["faults", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    report = (tmp_path / "faults.md").read_text()
    names = [*fault_scenarios(), "drive-slope", "drive-rugged", "drive-sine"]
    for name in names:
        assert name in report
        assert (tmp_path / "figures" / f"{name}.png").is_file()
    assert len(list((tmp_path / "logs").glob("*.npz"))) == 2 * len(names)
    records = {(r.scenario, r.detector): r for r in read_fault_records(tmp_path / "faults.csv")}
    assert set(records) == {(name, d) for name in names for d in ("table-i", "force")}
    # Measured, not assumed: every scenario survives; the force detector meets the
    # targets (>= 98% accuracy, no false lift-off driving the paper's terrains,
    # lift-off found within 20 ms), where Table I cries lift-off hundreds of times.
    for name in names:
        force = records[name, "force"]
        assert force.survived and force.controller == "admittance", name
        assert force.accuracy >= 0.98, name
    for terrain in ("slope", "rugged"):
        assert records[f"drive-{terrain}", "force"].false_off == 0
        assert records[f"drive-{terrain}", "table-i"].false_off > 100
    for name in ("picked-up", "platform"):
        assert records[name, "force"].latency <= 0.020
    _each_fault_changed_its_run(tmp_path / "logs")


def _each_fault_changed_its_run(folder):
    """Every scenario's fault shows in its log: the rugged-ground faults against the plain
    rugged drive (same detector), the disturbances by what they do to the robot."""
    logs = {path.stem: RunLog.load(path) for path in folder.glob("*__force.npz")}
    plain = logs["drive-rugged__force"]
    for name in ("imu-bias", "sensor-noise", "mass-error", "torque-saturation"):
        faulty = logs[f"{name}__force"]
        n = min(len(faulty), len(plain))
        change = np.abs(faulty["joint_torques"][:n] - plain["joint_torques"][:n]).max()
        assert change > 0.1, f"{name}: the joint torques moved by {change} N m at most"
    in_air = {name: log["contact_true"].max(axis=1) == 0.0 for name, log in logs.items()}
    for name in ("picked-up", "platform", "dropped"):
        assert in_air[f"{name}__force"].any(), f"{name}: the wheels never left the ground"
    for name, axis in (("push-forward", 0), ("push-sideways", 1)):
        speed = np.abs(logs[f"{name}__force"]["head_velocity"][:, axis]).max()
        assert speed > 0.05, f"{name}: the head never moved faster than {speed} m/s"
    curb = logs["curb-one-wheel__force"]["wheel_position"]
    assert np.ptp(curb[:, 2] - curb[:, 5]) > 0.01  # one wheel rose over the other


def test_a_curb_under_one_wheel_does_not_turn_the_robot_off_course():
    """The stalled wheel yaws the robot; the model-derived yaw loop holds the heading."""
    entry = fault_scenarios()["curb-one-wheel"]
    log = run(entry.terrain, "baseline", entry.overrides)
    assert log.status == "completed"
    x, y, z, w = log["head_orientation"].T
    yaw = np.arctan2(2 * (x * y + z * w), 1 - 2 * (y * y + z * z))
    assert np.max(np.abs(yaw)) < 0.3
    assert abs(log["head_position"][-1, 1]) < 0.2  # stays on its line (the curb is 0.55 m wide)
