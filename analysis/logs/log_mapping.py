"""How a real robot's log maps onto the robot's sensors: a TOML file, ``LogMapping``.

A log holds records (a bag's messages on a topic, an mpacklog dictionary per cycle, a
table's rows) whose fields carry the sensors' readings under the robot's own names. A
mapping says where each reading is, in the toolkit's units and conventions:

.. code-block:: toml

    format = "ros2"          # "ros2" (rosbag2: SQLite3 or MCAP), "mpacklog" or "table"
    time = "header.stamp"    # the record's time: a field [s], or "header.stamp" (ROS's
                             # sec and nanosec), or "received" (the bag's receive time)

    [imu]
    source = "diablo/sensor/Imu"  # the topic (ros2); "" for mpacklog and table records
    orientation = ["orientation.x", "orientation.y", "orientation.z", "orientation.w"]
    angular_velocity = ["angular_velocity.x", "angular_velocity.y", "angular_velocity.z"]
    specific_force = ["linear_acceleration.x", "linear_acceleration.y", "linear_acceleration.z"]

    [joints]
    source = "diablo/sensor/Motors"
    torque_constants = "stated"   # where the currents' torque constants come from

    [joints.left_hip]        # a role: left_ / right_ then hip, knee, wheel
    position = "left_hip_pos"     # [rad]
    velocity = "left_hip_vel"     # [rad/s]
    current = "left_hip_iq"       # [A], times torque_constant; or torque = "..." [N m]
    torque_constant = 1.0         # [N m/A]
    sign = 1.0                    # the model's angle = sign * the log's + offset
    offset = 0.0                  # [rad]

Fields are dotted paths into a record (``observation.servo.left_hip.position``). The
orientation is (x, y, z, w) in the order listed: a log that writes (w, x, y, z) lists
its fields in the order x, y, z, w. The accelerometer is the specific force (gravity
included, as an accelerometer reads it). The shipped mappings are in ``mappings/``.
"""

import tomllib
from dataclasses import dataclass
from pathlib import Path

from wbr_dyn.exceptions import ParameterError

FORMATS = ("ros2", "mpacklog", "table")
ROLES = tuple(f"{side}_{joint}" for side in ("left", "right") for joint in ("hip", "knee", "wheel"))
TORQUE_CONSTANT_SOURCES = ("stated", "identified")
SHIPPED = Path(__file__).with_name("mappings")
_IMU_FIELDS = {"orientation": 4, "angular_velocity": 3, "specific_force": 3}


@dataclass(frozen=True)
class JointFields:
    """Where one joint's readings are, and how they become the model's."""

    position: str
    velocity: str
    torque: str = ""  # [N m] a field, or "" when the log has the current
    current: str = ""  # [A]
    torque_constant: float = 0.0  # [N m/A] for the current
    sign: float = 1.0
    offset: float = 0.0  # [rad]


@dataclass(frozen=True)
class LogMapping:
    """A log's format and where its sensors' readings are (the module doc)."""

    name: str
    format: str
    time: str
    imu_source: str
    orientation: tuple[str, str, str, str]
    angular_velocity: tuple[str, str, str]
    specific_force: tuple[str, str, str]
    joints_source: str
    joints: dict[str, JointFields]  # by role (ROLES)
    torque_constants: str = "stated"


def load_mapping(name_or_path: str | Path) -> LogMapping:
    """A shipped mapping by name (``diablo-sdk``, ``upkie``) or a TOML file's."""
    path = Path(name_or_path)
    if not path.suffix:
        path = SHIPPED / f"{name_or_path}.toml"
        if not path.is_file():
            shipped = ", ".join(sorted(p.stem for p in SHIPPED.glob("*.toml")))
            raise ParameterError(
                f"no shipped log mapping {str(name_or_path)!r}; shipped: {shipped}, or a .toml file"
            )
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise ParameterError(f"cannot read log mapping {path}: {exc}") from None
    return _mapping(path, data)


def _mapping(path: Path, data: dict) -> LogMapping:
    where = str(path)
    known = {"format", "time", "imu", "joints"}
    _no_unknown(data, known, where)
    format_ = _text(data, "format", where)
    if format_ not in FORMATS:
        raise ParameterError(
            f"{where}: format {format_!r} is unknown; allowed: {', '.join(FORMATS)}"
        )
    imu = _table(data, "imu", where)
    _no_unknown(imu, {"source", *_IMU_FIELDS}, f"{where} [imu]")
    fields = {}
    for name, width in _IMU_FIELDS.items():
        value = imu.get(name)
        if (
            not isinstance(value, list)
            or len(value) != width
            or not all(isinstance(v, str) and v for v in value)
        ):
            raise ParameterError(
                f"{where} [imu]: {name} must list {width} field names, got {value!r}"
            )
        fields[name] = tuple(value)
    joints = _table(data, "joints", where)
    source = joints.get("source", "")
    constants = joints.get("torque_constants", "stated")
    if constants not in TORQUE_CONSTANT_SOURCES:
        raise ParameterError(
            f"{where} [joints]: torque_constants {constants!r} is unknown; allowed: "
            f"{', '.join(TORQUE_CONSTANT_SOURCES)}"
        )
    roles = {k: v for k, v in joints.items() if k not in ("source", "torque_constants")}
    unknown = sorted(set(roles) - set(ROLES))
    missing = [role for role in ROLES if role not in roles]
    if unknown or missing:
        raise ParameterError(
            f"{where} [joints]: needs one table per role ({', '.join(ROLES)}); "
            f"missing {missing or 'none'}, unknown {unknown or 'none'}"
        )
    return LogMapping(
        name=path.stem,
        format=format_,
        time=_text(data, "time", where),
        imu_source=str(imu.get("source", "")),
        orientation=fields["orientation"],  # type: ignore[arg-type]
        angular_velocity=fields["angular_velocity"],  # type: ignore[arg-type]
        specific_force=fields["specific_force"],  # type: ignore[arg-type]
        joints_source=str(source),
        joints={role: _joint(roles[role], f"{where} [joints.{role}]") for role in ROLES},
        torque_constants=constants,
    )


def _joint(table: object, where: str) -> JointFields:
    if not isinstance(table, dict):
        raise ParameterError(f"{where} must be a table, got {table!r}")
    allowed = {"position", "velocity", "torque", "current", "torque_constant", "sign", "offset"}
    _no_unknown(table, allowed, where)
    joint = JointFields(
        position=_text(table, "position", where),
        velocity=_text(table, "velocity", where),
        torque=str(table.get("torque", "")),
        current=str(table.get("current", "")),
        torque_constant=_number(table, "torque_constant", where, 0.0),
        sign=_number(table, "sign", where, 1.0),
        offset=_number(table, "offset", where, 0.0),
    )
    if bool(joint.torque) == bool(joint.current):
        raise ParameterError(f"{where}: give torque or current (with torque_constant), not both")
    if joint.current and not joint.torque_constant > 0.0:
        raise ParameterError(
            f"{where}: a current needs torque_constant > 0 [N m/A], got {joint.torque_constant!r}"
        )
    if joint.sign not in (1.0, -1.0):
        raise ParameterError(f"{where}: sign must be 1 or -1, got {joint.sign!r}")
    return joint


def _no_unknown(table: dict, allowed: set[str], where: str) -> None:
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise ParameterError(
            f"{where}: unknown key(s) {', '.join(unknown)}; allowed: {', '.join(sorted(allowed))}"
        )


def _table(data: dict, key: str, where: str) -> dict:
    value = data.get(key)
    if not isinstance(value, dict):
        raise ParameterError(f"{where}: needs a [{key}] table")
    return value


def _text(data: dict, key: str, where: str) -> str:
    value = data.get(key)
    if not isinstance(value, str) or not value:
        raise ParameterError(f"{where}: {key} must be a non-empty string, got {value!r}")
    return value


def _number(data: dict, key: str, where: str, default: float) -> float:
    value = data.get(key, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{where}: {key} must be a number, got {value!r}")
    return float(value)
