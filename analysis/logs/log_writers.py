"""Logs written in the real robots' formats, from sensor readings: the import's fixtures.

:class:`SensorRecords` holds what a robot's sensors read at each stamp (the joints by
role, the IMU); the writers put it in each format as the robot writes it, so that an
import can be checked against known values:

- :func:`write_diablo_bag`: a rosbag2 (SQLite3 or MCAP) with DIABLO's SDK topics,
  ``diablo/sensor/Imu`` (``sensor_msgs/msg/Imu``) and ``diablo/sensor/Motors``
  (``motion_msgs/msg/LegMotors``, the currents ``torque / K_t``), through ``rosbags``;
- :func:`write_upkie_log`: Upkie's spine dictionaries through ``mpacklog``;
- :func:`write_table`: a CSV or Parquet file with the columns ``table.toml`` reads.
"""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wbr_dyn.exceptions import ParameterError

from .log_mapping import ROLES
from .log_readers import ros2_typestore


@dataclass(frozen=True)
class SensorRecords:
    """Per stamp [s] the joints' readings by role and the IMU's (its frame)."""

    stamps: np.ndarray  # (N,) [s] from the writers' EPOCH
    positions: dict[str, np.ndarray]  # role -> (N,) [rad]
    velocities: dict[str, np.ndarray]  # [rad/s]
    torques: dict[str, np.ndarray]  # [N m]
    orientation: np.ndarray  # (N, 4) x, y, z, w
    angular_velocity: np.ndarray  # (N, 3) [rad/s]
    specific_force: np.ndarray  # (N, 3) [m/s^2]

    def __post_init__(self) -> None:
        count = len(self.stamps)
        for name in ("positions", "velocities", "torques"):
            table = getattr(self, name)
            if set(table) != set(ROLES) or any(len(v) != count for v in table.values()):
                raise ParameterError(f"{name} needs {count} values for each of {ROLES}")
        for name, width in (("orientation", 4), ("angular_velocity", 3), ("specific_force", 3)):
            if np.shape(getattr(self, name)) != (count, width):
                raise ParameterError(f"{name} must be ({count}, {width})")


# [s] when the writers' clocks start (2026-01-01 UTC): a robot's stamps count from 1970
EPOCH = 1_767_225_600


def _nanoseconds(stamp: float) -> int:
    """A stamp [s] from :data:`EPOCH` as nanoseconds since 1970."""
    return EPOCH * 1_000_000_000 + round(stamp * 1e9)


def _time(nanoseconds: int, store: object) -> object:
    seconds, rest = divmod(nanoseconds, 1_000_000_000)
    return store.types["builtin_interfaces/msg/Time"](sec=seconds, nanosec=rest)  # type: ignore[attr-defined]


def write_diablo_bag(
    records: SensorRecords,
    path: Path,
    torque_constants: dict[str, float],
    storage: str = "mcap",
    imu_delay: float = 0.0,
) -> Path:
    """A rosbag2 folder at ``path`` with DIABLO's SDK topics (the module doc).

    ``torque_constants``: K_t [N m/A] per role, the current written is ``torque / K_t``;
    ``storage``: ``mcap`` or ``sqlite3``; ``imu_delay`` [s]: the IMU's stamps after the
    motors' (the SDK's two timers are not in step).
    """
    from rosbags.rosbag2 import StoragePlugin, Writer

    store = ros2_typestore()
    types = store.types  # type: ignore[attr-defined]
    plugin = {"mcap": StoragePlugin.MCAP, "sqlite3": StoragePlugin.SQLITE3}[storage]
    header = types["std_msgs/msg/Header"]
    vector = types["geometry_msgs/msg/Vector3"]
    quaternion = types["geometry_msgs/msg/Quaternion"]
    imu_type, motors_type = types["sensor_msgs/msg/Imu"], types["motion_msgs/msg/LegMotors"]
    covariance = np.zeros(9)
    with Writer(path, version=8, storage_plugin=plugin) as writer:
        imu = writer.add_connection("/diablo/sensor/Imu", imu_type.__msgtype__, typestore=store)  # type: ignore[arg-type]
        motors = writer.add_connection(
            "/diablo/sensor/Motors", motors_type.__msgtype__, typestore=store
        )  # type: ignore[arg-type]
        for k, stamp in enumerate(records.stamps):
            fields: dict[str, object] = {}
            for role in ROLES:
                fields[f"{role}_enc_rev"] = int(records.positions[role][k] // math.tau)
                fields[f"{role}_pos"] = float(records.positions[role][k])
                fields[f"{role}_vel"] = float(records.velocities[role][k])
                fields[f"{role}_iq"] = float(records.torques[role][k] / torque_constants[role])
            message = motors_type(
                header=header(stamp=_time(_nanoseconds(stamp), store), frame_id="diablo_robot"),
                left_leg_length=0.0,
                right_leg_length=0.0,
                **fields,
            )
            writer.write(
                motors, _nanoseconds(stamp), store.serialize_cdr(message, motors_type.__msgtype__)
            )  # type: ignore[attr-defined]
            x, y, z, w = map(float, records.orientation[k])
            reading = imu_type(
                header=header(
                    stamp=_time(_nanoseconds(stamp + imu_delay), store), frame_id="diablo_robot"
                ),
                orientation=quaternion(x=x, y=y, z=z, w=w),
                orientation_covariance=covariance,
                angular_velocity=vector(*map(float, records.angular_velocity[k])),
                angular_velocity_covariance=covariance,
                linear_acceleration=vector(*map(float, records.specific_force[k])),
                linear_acceleration_covariance=covariance,
            )
            writer.write(
                imu,
                _nanoseconds(stamp + imu_delay),
                store.serialize_cdr(reading, imu_type.__msgtype__),
            )  # type: ignore[attr-defined]
    return path


def write_upkie_log(records: SensorRecords, path: Path) -> Path:
    """Upkie's spine dictionaries, one per stamp, as an mpacklog file at ``path``."""
    import mpacklog

    logger = mpacklog.SyncLogger(str(path))
    for k, stamp in enumerate(records.stamps):
        x, y, z, w = map(float, records.orientation[k])
        servo = {
            role: {
                "position": float(records.positions[role][k]),
                "velocity": float(records.velocities[role][k]),
                "torque": float(records.torques[role][k]),
            }
            for role in ROLES
        }
        imu = {
            "orientation": [w, x, y, z],
            "angular_velocity": list(map(float, records.angular_velocity[k])),
            "raw_angular_velocity": list(map(float, records.angular_velocity[k])),
            "raw_linear_acceleration": list(map(float, records.specific_force[k])),
        }
        time = EPOCH + float(stamp)  # Upkie's: seconds since 1970, a float
        logger.put({"observation": {"time": time, "imu": imu, "servo": servo}})
    logger.write()
    return path


def table_columns(records: SensorRecords) -> dict[str, np.ndarray]:
    """The columns of the table schema (``mappings/table.toml``) and their values."""
    columns = {"time": records.stamps}
    for role in ROLES:
        columns[f"{role}.position"] = records.positions[role]
        columns[f"{role}.velocity"] = records.velocities[role]
        columns[f"{role}.torque"] = records.torques[role]
    for name, values in (
        ("imu.orientation", records.orientation),
        ("imu.angular_velocity", records.angular_velocity),
        ("imu.specific_force", records.specific_force),
    ):
        for axis, label in enumerate("xyzw"[: values.shape[1]]):
            columns[f"{name}.{label}"] = values[:, axis]
    return columns


def write_table(records: SensorRecords, path: Path) -> Path:
    """The table schema's columns as a ``.csv`` or ``.parquet`` file at ``path``."""
    import pyarrow as pa
    import pyarrow.csv
    import pyarrow.parquet

    table = pa.table(table_columns(records))
    if path.suffix == ".parquet":
        pyarrow.parquet.write_table(table, path)
    elif path.suffix == ".csv":
        pyarrow.csv.write_csv(table, path)
    else:
        raise ParameterError(f"a table log is a .csv or .parquet file, got {path}")
    return path
