"""The ROS 2 message types a robot's bag may hold beyond ROS's own, as ``.msg`` text.

DIABLO's SDK (DDTRobot/diablo_ros2, ``diablo_interfaces``) publishes two types of its
own: ``motion_msgs/msg/LegMotors`` on ``diablo/sensor/Motors`` (per motor the encoder's
revolutions, position [rad], velocity [rad/s] and q-axis current ``iq`` [A], then both
leg lengths [m]) and ``ception_msgs/msg/IMUEuler`` on ``diablo/sensor/ImuEuler`` (roll,
pitch, yaw [rad]); its IMU is ROS's ``sensor_msgs/msg/Imu``. The fields below are the
SDK's, in its order (a bag's serialized messages depend on it); ``rosbags`` registers
them from this text to read a bag, and to write one.
"""

_MOTOR = """int32 {side}_{joint}_enc_rev
float64 {side}_{joint}_pos
float64 {side}_{joint}_vel
float64 {side}_{joint}_iq
"""

# the SDK's six motors, in the message's order
DIABLO_MOTORS = tuple(
    (side, joint) for side in ("left", "right") for joint in ("hip", "knee", "wheel")
)

LEG_MOTORS = (
    "std_msgs/Header header\n"
    + "".join(_MOTOR.format(side=side, joint=joint) for side, joint in DIABLO_MOTORS)
    + "float64 left_leg_length\nfloat64 right_leg_length\n"
)

IMU_EULER = """std_msgs/Header header
float64 roll
float64 pitch
float64 yaw
"""

# type name -> definition
DIABLO_TYPES = {
    "motion_msgs/msg/LegMotors": LEG_MOTORS,
    "ception_msgs/msg/IMUEuler": IMU_EULER,
}
