"""A real robot's log as a run log: ``import_log(path, mapping, robot)``.

The records of the log (:mod:`.log_readers`) are put in order (:mod:`.stamps`), their
fields read where the mapping (:mod:`.log_mapping`) says, and turned into the robot
model's joints, order, signs and units:

- q = sign q_log + offset [rad], qd = sign qd_log [rad/s], tau = sign tau_log [N m], or
  tau = sign K_t i_log for a motor current i [A] and its torque constant K_t [N m/A]
  (stated in the mapping, or identified);
- the joints' stamps are the log's time; an IMU on a stream of its own is sampled at
  them (unless its stamps are theirs), linearly between its records (the quaternions
  on one hemisphere, then normalized), held at its first and last readings outside its
  span.

The log keeps the log's own rate and stamps, with status ``measured`` and no simulator
truth. Its channels: ``time`` [s] from the first stamp, ``joint_positions``,
``joint_velocities``, ``joint_torques`` (the robot's joint order), ``imu_orientation``
(x, y, z, w), ``imu_angular_velocity`` [rad/s] and ``imu_specific_force`` [m/s^2] (the
IMU's frame). The metadata says where it came from, what the stamps held (out of order,
duplicates, gaps, jitter), how the torques were made, and the accelerometer's median
norm (about 9.81 m/s^2 for a log that stands, the check of its units).
"""

from pathlib import Path

import numpy as np

from wbr_dyn.exceptions import RunLogError
from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.run_log import RunLog

from .log_mapping import ROLES, LogMapping
from .log_readers import Stream, read_records
from .stamps import StampReport, clean_stamps

CHANNELS = {
    "joint_positions": "joints",  # [rad]
    "joint_velocities": "joints",  # [rad/s]
    "joint_torques": "joints",  # [N m]
    "imu_orientation": 4,  # (x, y, z, w)
    "imu_angular_velocity": 3,  # [rad/s]
    "imu_specific_force": 3,  # [m/s^2]
}


def role_joints(robot: RobotModel) -> dict[str, str]:
    """Each role (``left_hip``, ...) as the robot's joint name."""
    legs = robot.description.legs
    return {
        f"{side}_{joint}": getattr(legs[side], joint)
        for side in ("left", "right")
        for joint in ("hip", "knee", "wheel")
    }


def import_log(path: Path, mapping: LogMapping, robot: RobotModel) -> RunLog:
    """The log at ``path`` read with ``mapping`` for ``robot`` (the module doc)."""
    streams = read_records(path, mapping)
    joints = streams[mapping.joints_source]
    order, joint_report = clean_stamps(joints.stamps, mapping.joints_source or "records")
    stamps = joints.stamps[order]
    names = role_joints(robot)
    columns = {name: index for index, name in enumerate(robot.joint_names())}
    n = len(columns)
    positions, velocities, torques = (np.zeros((len(stamps), n)) for _ in range(3))
    for role in ROLES:
        fields, column = mapping.joints[role], columns[names[role]]
        positions[:, column] = fields.sign * _read(joints, fields.position, order) + fields.offset
        velocities[:, column] = fields.sign * _read(joints, fields.velocity, order)
        if fields.torque:
            torques[:, column] = fields.sign * _read(joints, fields.torque, order)
        else:
            current = _read(joints, fields.current, order)
            torques[:, column] = fields.sign * fields.torque_constant * current
    stamp_reports = {"joints": joint_report.as_dict()}
    imu = streams[mapping.imu_source]
    if mapping.imu_source == mapping.joints_source:
        imu_order, imu_stamps = order, stamps
    else:
        imu_order, imu_report = clean_stamps(imu.stamps, mapping.imu_source)
        imu_stamps = imu.stamps[imu_order]
        stamp_reports["imu"] = imu_report.as_dict()
    orientation = np.column_stack([_read(imu, f, imu_order) for f in mapping.orientation])
    gyro = np.column_stack([_read(imu, f, imu_order) for f in mapping.angular_velocity])
    force = np.column_stack([_read(imu, f, imu_order) for f in mapping.specific_force])
    orientation = _unit_quaternions(orientation, path)
    if not np.array_equal(imu_stamps, stamps):
        aligned = _one_hemisphere(orientation)
        orientation = _unit_quaternions(_sampled(imu_stamps, aligned, stamps), path)
        gyro, force = _sampled(imu_stamps, gyro, stamps), _sampled(imu_stamps, force, stamps)
    channels = {
        "time": stamps - stamps[0],
        "joint_positions": positions,
        "joint_velocities": velocities,
        "joint_torques": torques,
        "imu_orientation": orientation,
        "imu_angular_velocity": gyro,
        "imu_specific_force": force,
    }
    metadata = {
        "measured": {
            "file": str(path),
            "format": mapping.format,
            "mapping": mapping.name,
            "start_stamp": joints.origin + float(stamps[0]),  # [s] the log's clock
            "rate": 1.0 / joint_report.period,
            "stamps": stamp_reports,
            "torques": _torque_sources(mapping, names),
            "specific_force_median_norm": float(np.median(np.linalg.norm(force, axis=1))),
        },
        "robot": {"name": robot.name, "urdf": str(robot.urdf_path)},
        "channels": {name: (n if width == "joints" else width) for name, width in CHANNELS.items()},
    }
    return RunLog(channels, metadata, "measured")


def _read(stream: Stream, path: str, order: np.ndarray) -> np.ndarray:
    """A field's values in stamp order; an error if the log never has it."""
    values = stream.field(path)[order]
    if not np.any(np.isfinite(values)):
        raise RunLogError(f"the log has no values of field {path!r} (the mapping's)")
    missing = int(np.count_nonzero(~np.isfinite(values)))
    if missing:
        raise RunLogError(
            f"field {path!r} is missing or not a number in {missing} of {len(values)} records"
        )
    return values


def _unit_quaternions(quaternions: np.ndarray, path: Path) -> np.ndarray:
    """Normalized; an error for one far from unit (a mapping's wrong fields or order)."""
    norms = np.linalg.norm(quaternions, axis=1)
    if np.any(norms < 0.5) or np.any(norms > 1.5):
        worst = float(norms[np.argmax(np.abs(norms - 1.0))])
        raise RunLogError(
            f"{path}: an IMU orientation has norm {worst:g}; a unit quaternion's is 1 "
            "(check the mapping's orientation fields and their order x, y, z, w)"
        )
    return quaternions / norms[:, None]


def _one_hemisphere(unit: np.ndarray) -> np.ndarray:
    """Each quaternion on the hemisphere of the one before (q and -q are one rotation)."""
    flips = np.cumprod(np.where(np.sum(unit[1:] * unit[:-1], axis=1) < 0.0, -1.0, 1.0))
    aligned = unit.copy()
    aligned[1:] *= flips[:, None]
    return aligned


def _sampled(times: np.ndarray, values: np.ndarray, at: np.ndarray) -> np.ndarray:
    """``values`` at ``times`` linearly interpolated at ``at``, held beyond their ends."""
    return np.column_stack([np.interp(at, times, column) for column in values.T])


def _torque_sources(mapping: LogMapping, names: dict[str, str]) -> dict[str, object]:
    """Per joint how its torque was made: a torque field, or a current and K_t [N m/A]."""
    sources: dict[str, object] = {}
    for role in ROLES:
        fields = mapping.joints[role]
        sources[names[role]] = (
            "torque"
            if fields.torque
            else {"current": fields.current, "torque_constant": fields.torque_constant}
        )
    return {"joints": sources, "torque_constants": mapping.torque_constants}


def stamp_summary(report: StampReport) -> str:
    """One line of what the stamps held."""
    return (
        f"{report.kept} records at {1.0 / report.period:.1f} Hz (jitter {report.jitter:.1%}), "
        f"{report.out_of_order} out of order, {report.duplicates} duplicates, "
        f"{len(report.gaps)} gaps"
    )
