"""One leg's and the head IMU's readings, in the form the estimators use them.

The controller converts the robot's raw sensor values (URDF joint order and
signs, the IMU's body-frame vectors) into these once per step; every
estimator and height channel then reads the same values.
"""

from dataclasses import dataclass


@dataclass(slots=True)
class LegSensors:
    """One leg's encoders and torque sensors, in the paper's convention."""

    hip_angle: float  # q1 [rad]
    knee_angle: float  # q2 [rad]
    hip_velocity: float  # [rad/s]
    knee_velocity: float  # [rad/s]
    hip_torque: float  # [N m]
    knee_torque: float  # [N m]
    wheel_torque: float  # [N m] about the URDF wheel axis


@dataclass(slots=True)
class ImuReading:
    """The head IMU, as the estimator and detector use it."""

    vertical_specific_force: float  # [m/s^2] accelerometer along world z, +g at rest
    body_x_axis_z: float = 0.0  # [-] world-z component of the body x axis
    body_z_axis_z: float = 1.0  # [-] world-z component of the body z axis
