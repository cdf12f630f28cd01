"""Log mappings: the shipped ones against the messages they read, and bad mappings refused."""

import pytest

from analysis.logs.log_mapping import ROLES, SHIPPED, load_mapping
from analysis.logs.log_readers import ros2_typestore
from analysis.logs.ros2_messages import DIABLO_MOTORS, LEG_MOTORS
from wbr_dyn.exceptions import ParameterError


def _fields(message_type: str) -> dict[str, str]:
    """A registered type's fields: name -> its type's name (nested types by their own)."""
    store = ros2_typestore()
    fields = {}
    for name, description in store.fielddefs[message_type][1]:  # type: ignore[attr-defined]
        _, detail = description
        fields[name] = detail if isinstance(detail, str) else str(detail[0])
    return fields


def test_the_sdk_s_leg_motors_message_is_its_six_motors_then_both_leg_lengths():
    """The .msg text as DIABLO's SDK declares it (diablo_interfaces/motion_msgs)."""
    lines = [line.split() for line in LEG_MOTORS.strip().splitlines()]
    assert lines[0] == ["std_msgs/Header", "header"]
    expected = []
    for side, joint in DIABLO_MOTORS:
        prefix = f"{side}_{joint}"
        expected += [
            ["int32", f"{prefix}_enc_rev"],
            ["float64", f"{prefix}_pos"],
            ["float64", f"{prefix}_vel"],
            ["float64", f"{prefix}_iq"],
        ]
    assert lines[1:] == [*expected, ["float64", "left_leg_length"], ["float64", "right_leg_length"]]
    assert [f"{side}_{joint}" for side, joint in DIABLO_MOTORS] == list(ROLES)


def test_the_diablo_mapping_reads_fields_the_sdk_s_messages_have():
    mapping = load_mapping("diablo-sdk")
    motors = _fields("motion_msgs/msg/LegMotors")
    for role in ROLES:
        fields = mapping.joints[role]
        for name in (fields.position, fields.velocity, fields.current):
            assert name in motors, name
        assert not fields.torque  # the SDK publishes currents, not torques
    imu = _fields("sensor_msgs/msg/Imu")
    for path in (*mapping.orientation, *mapping.angular_velocity, *mapping.specific_force):
        assert path.split(".")[0] in imu, path
    assert (mapping.imu_source, mapping.joints_source) == (
        "diablo/sensor/Imu",
        "diablo/sensor/Motors",
    )
    assert mapping.torque_constants == "stated"


def test_every_shipped_mapping_loads_with_every_role():
    names = sorted(path.stem for path in SHIPPED.glob("*.toml"))
    assert names == ["diablo-sdk", "table", "upkie"]
    for name in names:
        assert set(load_mapping(name).joints) == set(ROLES)


def _write(tmp_path, text):
    path = tmp_path / "mine.toml"
    path.write_text(text, encoding="utf-8")
    return path


_IMU = """
[imu]
orientation = ["a", "b", "c", "d"]
angular_velocity = ["e", "f", "g"]
specific_force = ["h", "i", "j"]
"""


def _joints(extra=""):
    text = "[joints]\n"
    for role in ROLES:
        text += f'[joints.{role}]\nposition = "p"\nvelocity = "v"\ntorque = "t"\n{extra}'
    return text


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('format = "rosbag"\ntime = "t"\n' + _IMU + _joints(), r"format 'rosbag' is unknown"),
        (
            'format = "table"\ntime = "t"\ncolour = 1\n' + _IMU + _joints(),
            r"unknown key\(s\) colour",
        ),
        ('format = "table"\ntime = "t"\n' + _joints(), r"needs a \[imu\] table"),
        (
            'format = "table"\ntime = "t"\n' + _IMU.replace('"g"]', "]") + _joints(),
            r"angular_velocity must list 3 field names",
        ),
        (
            'format = "table"\ntime = "t"\n'
            + _IMU
            + _joints().replace("[joints.right_wheel]", "[joints.tail]"),
            r"missing \['right_wheel'\], unknown \['tail'\]",
        ),
        (
            'format = "table"\ntime = "t"\n' + _IMU + _joints('current = "i"\n'),
            r"give torque or current",
        ),
        (
            'format = "table"\ntime = "t"\n'
            + _IMU
            + _joints().replace('torque = "t"', 'current = "i"'),
            r"a current needs torque_constant > 0",
        ),
        ('format = "table"\ntime = "t"\n' + _IMU + _joints("sign = 2\n"), r"sign must be 1 or -1"),
    ],
    ids=[
        "format",
        "unknown-key",
        "no-imu",
        "short-field-list",
        "missing-role",
        "both",
        "no-kt",
        "sign",
    ],
)
def test_a_bad_mapping_is_refused_with_what_is_wrong(tmp_path, text, message):
    with pytest.raises(ParameterError, match=message):
        load_mapping(_write(tmp_path, text))


def test_an_unknown_shipped_name_lists_the_shipped_ones():
    with pytest.raises(ParameterError, match=r"shipped: diablo-sdk, table, upkie"):
        load_mapping("diablo")
