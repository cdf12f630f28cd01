"""Wheel-ground contact forces that full rigid-body dynamics demands.

For a state (q, v), an acceleration a and the joint torques tau, the
equations of motion of the floating-base robot with both wheels in contact,

    M(q) a + h(q, v) = S^T tau + J_c(q)^T lambda,

are solved for the contact forces lambda (3 per wheel, world frame) in the
least-squares sense: J_c^T lambda = rnea(q, v, a) - S^T tau. J_c stacks, per
wheel, the world-aligned Jacobian of the wheel's material point at the ground
contact, so rolling enters through the wheel joint. The one internal force
the equations cannot see (the wheels squeezing each other across y) comes
out as zero, the minimum-norm solution. numpy and Pinocchio only.
"""

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .robot_model import RobotModel
from .urdf_structure import LEG_SIDES

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@dataclass(frozen=True)
class ContactSolution:
    """Contact forces of one sample and how well they explain the dynamics."""

    forces: np.ndarray  # (2, 3) [N] ground on wheel, world frame, (left, right)
    residual: float  # [N, N m] norm of what lambda cannot explain


def _skew(vector: np.ndarray) -> np.ndarray:
    x, y, z = vector
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


class ContactForceSolver:
    """Solves the equations of motion for the wheel contact forces."""

    def __init__(self, robot: RobotModel) -> None:
        self.model = robot.model
        self.data = robot.model.createData()
        self._wheel_frames = [robot.legs[side].wheel_frame_id for side in LEG_SIDES]

    def solve(
        self,
        q: np.ndarray,
        v: np.ndarray,
        a: np.ndarray,
        joint_torques: np.ndarray,
        contact_points: np.ndarray,
    ) -> ContactSolution:
        """lambda for one sample.

        ``q``, ``v``, ``a``: Pinocchio's configuration, velocity and
        acceleration (free-flyer velocity in the base frame); ``joint_torques``
        in the order of v's joints; ``contact_points``: (2, 3) world positions
        of the two wheels' ground contacts.
        """
        model, data = self.model, self.data
        generalized = pin.rnea(model, data, q, v, a).copy()
        generalized[6:] -= joint_torques  # the joints after the free flyer's 6 velocities
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        columns = []
        for frame, point in zip(self._wheel_frames, contact_points, strict=True):
            jacobian = pin.getFrameJacobian(model, data, frame, _LWA)
            lever = np.asarray(point) - data.oMf[frame].translation
            columns.append(jacobian[:3] - _skew(lever) @ jacobian[3:])
        contact_jacobian = np.vstack(columns)  # (6, nv)
        forces, *_ = np.linalg.lstsq(contact_jacobian.T, generalized, rcond=None)
        residual = float(np.linalg.norm(contact_jacobian.T @ forces - generalized))
        return ContactSolution(forces.reshape(2, 3), residual)
