"""Imports against files the project wrote with known values, in every format.

Each writer (:mod:`analysis.logs.log_writers`) puts known readings in a real robot's
format; the import must give them back in the robot model's joints and units, with
the conventions and faults the mapping and the stamps describe.
"""

import dataclasses

import numpy as np
import pytest
from click.testing import CliRunner

from analysis.logs.log_mapping import ROLES, load_mapping
from analysis.logs.log_writers import SensorRecords, write_diablo_bag, write_table, write_upkie_log
from analysis.logs.measured_log import import_log, role_joints
from sim.cli import main
from wbr_dyn.exceptions import RunLogError
from wbr_dyn.run_log import RunLog


def _records(count=120, period=0.02, seed=0):
    rng = np.random.default_rng(seed)
    quaternions = rng.normal(size=(count, 4))
    quaternions /= np.linalg.norm(quaternions, axis=1)[:, None]
    return SensorRecords(
        stamps=period * np.arange(count),
        positions={role: rng.uniform(-2.0, 2.0, count) for role in ROLES},
        velocities={role: rng.normal(size=count) for role in ROLES},
        torques={role: rng.normal(scale=5.0, size=count) for role in ROLES},
        orientation=quaternions,
        angular_velocity=rng.normal(size=(count, 3)),
        specific_force=rng.normal(size=(count, 3)) + np.array([0.0, 0.0, 9.81]),
    )


def _column(robot, log, channel, role):
    return log[channel][:, robot.joint_names().index(role_joints(robot)[role])]


def _assert_imported(robot, log, records, torque_scale=None, clock=1e-9):
    """``clock`` [s]: the format's stamps' resolution (a float's since 1970: 0.24 us)."""
    for role in ROLES:
        np.testing.assert_array_equal(
            _column(robot, log, "joint_positions", role), records.positions[role]
        )
        np.testing.assert_array_equal(
            _column(robot, log, "joint_velocities", role), records.velocities[role]
        )
        scale = 1.0 if torque_scale is None else torque_scale[role]
        np.testing.assert_allclose(
            _column(robot, log, "joint_torques", role), scale * records.torques[role], rtol=1e-12
        )
    np.testing.assert_allclose(log["imu_orientation"], records.orientation, atol=1e-15)
    np.testing.assert_array_equal(log["imu_angular_velocity"], records.angular_velocity)
    np.testing.assert_array_equal(log["imu_specific_force"], records.specific_force)
    np.testing.assert_allclose(log.time, records.stamps - records.stamps[0], atol=clock)
    assert log.status == "measured"


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_a_diablo_sdk_bag_gives_back_its_readings_torques_by_the_mapping_s_constants(
    tmp_path, robot, storage
):
    """The bag holds iq = tau / K_t for K_t of 0.5 to 1.0 N m/A; the shipped mapping
    states 1 N m/A, so it reads K_t tau... and a mapping with the true K_t reads tau."""
    records = _records()
    constants = {role: 0.5 + 0.1 * index for index, role in enumerate(ROLES)}
    bag = write_diablo_bag(records, tmp_path / "bag", constants, storage=storage)
    stated = import_log(bag, load_mapping("diablo-sdk"), robot)
    _assert_imported(robot, stated, records, {r: 1.0 / k for r, k in constants.items()})
    assert stated.metadata["measured"]["torques"]["torque_constants"] == "stated"
    mapping = load_mapping("diablo-sdk")
    joints = {
        r: dataclasses.replace(f, torque_constant=constants[r]) for r, f in mapping.joints.items()
    }
    exact = import_log(bag, dataclasses.replace(mapping, joints=joints), robot)
    _assert_imported(robot, exact, records)
    assert exact.metadata["measured"]["rate"] == pytest.approx(50.0, rel=1e-6)


def test_an_upkie_mpacklog_gives_back_its_readings(tmp_path, robot):
    records = _records(period=0.001)
    log = import_log(
        write_upkie_log(records, tmp_path / "spine.mpack"), load_mapping("upkie"), robot
    )
    _assert_imported(robot, log, records, clock=5e-7)
    assert log.metadata["measured"]["rate"] == pytest.approx(1000.0, rel=1e-3)


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_a_table_in_the_documented_schema_gives_back_its_readings(tmp_path, robot, suffix):
    records = _records()
    log = import_log(write_table(records, tmp_path / f"log{suffix}"), load_mapping("table"), robot)
    _assert_imported(robot, log, records)


def test_signs_and_offsets_turn_the_log_s_angles_into_the_model_s(tmp_path, robot):
    records = _records()
    mapping = load_mapping("table")
    knee = dataclasses.replace(mapping.joints["left_knee"], sign=-1.0, offset=0.3)
    turned = dataclasses.replace(mapping, joints={**mapping.joints, "left_knee": knee})
    log = import_log(write_table(records, tmp_path / "log.csv"), turned, robot)
    np.testing.assert_allclose(
        _column(robot, log, "joint_positions", "left_knee"),
        0.3 - records.positions["left_knee"],
        rtol=1e-15,
    )
    np.testing.assert_array_equal(
        _column(robot, log, "joint_torques", "left_knee"), -records.torques["left_knee"]
    )


def test_an_imu_on_its_own_stamps_is_sampled_linearly_at_the_joints_stamps(tmp_path, robot):
    """The IMU stamped 7 ms after the motors, its gyro linear in time: at the motors'
    stamps the import reads the line, and holds its first reading before it starts."""
    count, period, delay = 100, 0.02, 0.007
    records = _records(count=count, period=period)
    t = period * np.arange(count)
    line = np.column_stack([0.5 + 2.0 * t, -1.0 + 0.3 * t, 4.0 * t])
    bag = write_diablo_bag(
        dataclasses.replace(records, angular_velocity=line),
        tmp_path / "bag",
        dict.fromkeys(ROLES, 1.0),
        imu_delay=delay,
    )
    log = import_log(bag, load_mapping("diablo-sdk"), robot)
    gyro = log["imu_angular_velocity"]
    expected = np.column_stack(
        [0.5 + 2.0 * (t - delay), -1.0 + 0.3 * (t - delay), 4.0 * (t - delay)]
    )
    np.testing.assert_allclose(gyro[1:], expected[1:], atol=1e-12)
    np.testing.assert_array_equal(gyro[0], line[0])
    assert set(log.metadata["measured"]["stamps"]) == {"joints", "imu"}


def test_records_late_and_repeated_are_put_in_order_and_reported(tmp_path, robot):
    records = _records(count=60, period=0.001)
    order = np.arange(60)
    order[[10, 11]] = order[[11, 10]]  # one record late
    order = np.append(order, 30)  # one written twice
    shuffled = SensorRecords(
        stamps=records.stamps[order],
        positions={r: v[order] for r, v in records.positions.items()},
        velocities={r: v[order] for r, v in records.velocities.items()},
        torques={r: v[order] for r, v in records.torques.items()},
        orientation=records.orientation[order],
        angular_velocity=records.angular_velocity[order],
        specific_force=records.specific_force[order],
    )
    log = import_log(
        write_upkie_log(shuffled, tmp_path / "spine.mpack"), load_mapping("upkie"), robot
    )
    _assert_imported(robot, log, records, clock=5e-7)
    report = log.metadata["measured"]["stamps"]["joints"]
    assert (report["out_of_order"], report["duplicates"]) == (2, 1)


def test_a_field_the_log_lacks_and_an_orientation_not_unit_are_refused(tmp_path, robot):
    records = _records()
    path = write_table(records, tmp_path / "log.csv")
    mapping = load_mapping("table")
    knee = dataclasses.replace(mapping.joints["left_knee"], velocity="left_knee.speed")
    with pytest.raises(RunLogError, match=r"no column 'left_knee.speed'"):
        import_log(
            path, dataclasses.replace(mapping, joints={**mapping.joints, "left_knee": knee}), robot
        )
    scaled = dataclasses.replace(records, orientation=3.0 * records.orientation)
    with pytest.raises(RunLogError, match=r"norm 3; a unit quaternion's is 1"):
        import_log(write_table(scaled, tmp_path / "scaled.csv"), mapping, robot)


def test_wbr_import_writes_the_measured_log_and_says_what_the_stamps_held(tmp_path):
    bag = write_diablo_bag(_records(), tmp_path / "bag", dict.fromkeys(ROLES, 1.0))
    out = tmp_path / "imported.npz"
    result = CliRunner().invoke(main, ["import", str(bag), "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "joints: 120 records at 50.0 Hz" in result.output
    assert "stated torque constants" in result.output
    assert RunLog.load(out).status == "measured"
    wrong = CliRunner().invoke(main, ["import", str(bag), "--mapping", "upkie", "--out", str(out)])
    assert wrong.exit_code == 2
    assert len(wrong.output.strip().splitlines()) == 1


def test_a_bag_s_stamp_field_that_is_not_a_number_is_refused_not_read_as_0(tmp_path, robot):
    """A mapping whose time field is the header's frame_id (a text): no stamp at all."""
    bag = write_diablo_bag(_records(), tmp_path / "bag", dict.fromkeys(ROLES, 1.0))
    mapping = dataclasses.replace(load_mapping("diablo-sdk"), time="header.frame_id")
    with pytest.raises(RunLogError, match=r"120 stamps that are not finite numbers"):
        import_log(bag, mapping, robot)
