"""The floating base's state from the robot's own sensors: ``measured_states(...)``.

Full rigid-body dynamics needs (q, v, a) of the whole robot, base included, where a
real robot measures only its joints and an IMU. The toolkit's IMU is the base link's
frame at its origin (the simulator's sensor model, ``sim.sensors``): orientation R,
gyro omega and specific force f = R^T (p'' - g), both in that frame. From them and the
encoders, per sample, in Pinocchio's convention (the free flyer's velocity and
acceleration in the base frame):

- q: the joints, the base's orientation R; its position 0 (the dynamics do not depend
  on it);
- v: the joints' velocities, omega, and the base's linear velocity from leg odometry:
  the one that leaves both wheels' ground contacts at rest, J_c v = 0, in the least-
  squares sense (the contact straight below each wheel's centre, on ground the wheels
  roll on without slipping);
- a: the joints' accelerations and omega' as Savitzky-Golay derivatives (a quadratic
  over ``window`` seconds, at least 5 samples, at the log's median period), and the
  base's linear acceleration from the accelerometer itself, R^T p'' - omega x v =
  f + R^T g - omega x v (Pinocchio's spatial acceleration: no differentiation).

numpy, scipy and Pinocchio only.
"""

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy import signal

from ..exceptions import ParameterError
from ..model.orientation import rotations_from_quaternions
from ..model.robot_model import RobotModel
from ..model.urdf_structure import LEG_SIDES
from ..validation import require_positive

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@dataclass(frozen=True)
class FloatingBaseStateParameters:
    """How the accelerations are differentiated."""

    window: float = 0.03  # [s] the Savitzky-Golay derivative's span
    polynomial_order: int = 2  # of its local fit
    gravity: float = 9.81  # [m/s^2]

    def __post_init__(self) -> None:
        require_positive("window", self.window)
        require_positive("gravity", self.gravity)
        if self.polynomial_order not in (1, 2, 3):
            raise ParameterError(
                f"polynomial_order must be 1, 2 or 3, got {self.polynomial_order!r}"
            )


@dataclass(frozen=True)
class MeasuredStates:
    """Pinocchio's (q, v, a) per sample, (N, nq), (N, nv), (N, nv), and the contacts."""

    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    contact_points: np.ndarray  # (N, 2, 3) [m] below each wheel's centre (left, right), at q
    window_samples: int  # the derivative's span, in samples


def _skew(vector: np.ndarray) -> np.ndarray:
    x, y, z = vector
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def velocity_columns(robot: RobotModel) -> np.ndarray:
    """Each joint's column of Pinocchio's v, in the robot's joint order (after the base's 6)."""
    model = robot.model
    return np.array([model.joints[model.getJointId(name)].idx_v for name in robot.joint_names()])


def window_samples(rate: float, params: FloatingBaseStateParameters) -> int:
    """The derivative's span in samples at ``rate`` [Hz]: odd, at least 5."""
    count = max(5, round(params.window * rate))
    return count if count % 2 else count + 1


def measured_states(
    robot: RobotModel,
    time: np.ndarray,
    joint_positions: np.ndarray,
    joint_velocities: np.ndarray,
    orientation: np.ndarray,
    gyro: np.ndarray,
    specific_force: np.ndarray,
    params: FloatingBaseStateParameters | None = None,
) -> MeasuredStates:
    """(q, v, a) of every sample from the sensors (the module doc).

    Args:
        robot: the model.
        time: (N,) [s], increasing.
        joint_positions: (N, n) [rad], the robot's joint order.
        joint_velocities: (N, n) [rad/s].
        orientation: (N, 4) the base's (x, y, z, w) in the world.
        gyro: (N, 3) [rad/s], base frame.
        specific_force: (N, 3) [m/s^2], base frame (gravity included, as an accelerometer).
        params: the derivatives' settings.

    Returns:
        The states, and the derivative's span in samples.
    """
    params = params or FloatingBaseStateParameters()
    model, data = robot.model, robot.model.createData()
    count = len(time)
    span = window_samples(1.0 / float(np.median(np.diff(time))), params)
    if count < span:
        raise ParameterError(f"{count} samples; the derivatives need at least {span}")
    dt = float(np.median(np.diff(time)))
    q = np.tile(pin.neutral(model), (count, 1))
    v = np.zeros((count, model.nv))
    a = np.zeros((count, model.nv))
    q[:, 3:7] = orientation
    v[:, 3:6] = gyro
    for column, name in enumerate(robot.joint_names()):
        joint = model.joints[model.getJointId(name)]
        angle = joint_positions[:, column]
        if joint.nq == 2:  # a continuous joint: (cos, sin)
            q[:, joint.idx_q], q[:, joint.idx_q + 1] = np.cos(angle), np.sin(angle)
        else:
            q[:, joint.idx_q] = angle
        v[:, joint.idx_v] = joint_velocities[:, column]
    frames = [robot.legs[side].wheel_frame_id for side in LEG_SIDES]
    down = np.array([0.0, 0.0, -robot.parameters.wheel_radius])
    points = np.zeros((count, 2, 3))
    for k in range(count):
        pin.computeJointJacobians(model, data, q[k])
        pin.updateFramePlacements(model, data)
        rows = []
        for side, frame in enumerate(frames):
            points[k, side] = data.oMf[frame].translation + down
            jacobian = pin.getFrameJacobian(model, data, frame, _LWA)
            rows.append(jacobian[:3] - _skew(down) @ jacobian[3:])
        contact = np.vstack(rows)  # (6, nv): the contacts' world velocities
        rest = contact[:, 3:] @ v[k, 3:]
        v[k, :3], *_ = np.linalg.lstsq(contact[:, :3], -rest, rcond=None)
    derivative = signal.savgol_filter(
        v[:, 3:], span, params.polynomial_order, deriv=1, delta=dt, axis=0
    )
    a[:, 3:] = derivative
    rotations = rotations_from_quaternions(orientation)
    gravity_body = np.einsum("nji,j->ni", rotations, np.array([0.0, 0.0, -params.gravity]))
    a[:, :3] = specific_force + gravity_body - np.cross(v[:, 3:6], v[:, :3])
    return MeasuredStates(q, v, a, points, span)
