"""DIABLO's legs as they are built: each a parallelogram, a closed chain, in Pinocchio.

The URDF's legs are a serial equivalent (``urdf/README.md``): the same
kinematics, the parts' masses lumped onto two links. Here each leg is its
real parts on a tree cut open at the parallelogram's fourth pivot E: the hip
housing (DDT's j4, on the hip axis), link 1 OB (j1, on the housing, by q2),
link 2 BC (j2 at B, by -q2: parallel to the housing again), the wheel on link
2 (j3 at C, by qw + c q2, its motor on link 2: ``wbr_dyn.model.actuators``),
and link 3 DE (j5 at D, a crank's length down the housing, by q2: parallel to
link 1). The loop closes for every serial configuration (:meth:`ClosedChain.
loop_gap` is zero), so the tree's configuration is a linear function of the
serial one, v_tree = G v_serial, and by virtual work the closed chain's
generalized forces in serial coordinates are

    tau_serial = G^T RNEA_tree(q_tree, G v, G a)

(the loop's constraint forces do no work along G). Set against the URDF's
RNEA at the same state, the difference is what the serial equivalent's mass
lumping changes in the joint torques; the contact forces act on the same
wheel in both and cancel out of it.

The parts' figures (``ParallelogramParts``) are DIABLO's published ones;
link centres of mass at mid-length, as the URDF's lumping assumes.
"""

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .actuators import ActuatorParameters, wheel_couplings
from .robot_model import RobotModel


@dataclass(frozen=True)
class Part:
    """A rigid part: mass [kg] and inertia about its CoM [kg m^2], x along the link."""

    mass: float
    inertia: tuple[float, float, float]


@dataclass(frozen=True)
class ParallelogramParts:
    """One leg's parts (DIABLO's published figures, ``urdf/README.md``)."""

    housing: Part = Part(1.3837, (0.00335, 0.00349, 0.00349))  # CoM on the hip axis
    link1: Part = Part(0.10382, (3.7e-5, 2.93e-4, 3.25e-4))  # OB, driven by the knee motor
    link2: Part = Part(0.18218, (4.1e-5, 4.82e-4, 5.04e-4))  # BC, carries the wheel
    link3: Part = Part(0.071103, (1.67e-5, 1.80e-4, 1.93e-4))  # DE, closes the loop
    crank: float = 0.09  # [m] OD along the housing


def _link(part: Part, length: float) -> pin.Inertia:
    """A link along -z of its joint frame, CoM at mid-length; published x -> our z."""
    ixx, iyy, izz = part.inertia
    return pin.Inertia(part.mass, np.array([0.0, 0.0, -0.5 * length]), np.diag([iyy, izz, ixx]))


def _down(distance: float) -> pin.SE3:
    return pin.SE3(np.eye(3), np.array([0.0, 0.0, -distance]))


class ClosedChain:
    """The robot with parallelogram legs: its tree model and the map from serial states."""

    def __init__(self, robot: RobotModel, parts: ParallelogramParts | None = None) -> None:
        parts = parts or ParallelogramParts()
        serial = robot.model
        self.robot = robot
        model = pin.Model()
        base = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "root_joint")
        model.appendBodyToJoint(base, serial.inertias[1], pin.SE3.Identity())
        couplings = wheel_couplings(robot, ActuatorParameters(wheel_stator="thigh"))
        rows = [np.eye(serial.nv)[:6]]
        self._legs = []
        self._ends = []
        for side, roles in robot.description.legs.items():
            hip, knee, wheel = (
                serial.getJointId(name) for name in (roles.hip, roles.knee, roles.wheel)
            )
            length = float(np.linalg.norm(serial.jointPlacements[knee].translation))
            knee_model = serial.joints[knee]
            j4 = model.addJoint(base, serial.joints[hip], serial.jointPlacements[hip], f"{side}_j4")
            model.appendBodyToJoint(
                j4,
                pin.Inertia(parts.housing.mass, np.zeros(3), np.diag(parts.housing.inertia)),
                pin.SE3.Identity(),
            )
            j1 = model.addJoint(j4, knee_model, pin.SE3.Identity(), f"{side}_j1")
            model.appendBodyToJoint(j1, _link(parts.link1, length), pin.SE3.Identity())
            j2 = model.addJoint(j1, knee_model, _down(length), f"{side}_j2")
            model.appendBodyToJoint(j2, _link(parts.link2, length), pin.SE3.Identity())
            j3 = model.addJoint(
                j2, serial.joints[wheel], serial.jointPlacements[wheel], f"{side}_j3"
            )
            model.appendBodyToJoint(j3, serial.inertias[wheel], pin.SE3.Identity())
            j5 = model.addJoint(j4, knee_model, _down(parts.crank), f"{side}_j5")
            model.appendBodyToJoint(j5, _link(parts.link3, length), pin.SE3.Identity())
            self._ends.append(
                tuple(
                    model.addFrame(
                        pin.Frame(f"{side}_E{k}", joint, _down(d), pin.FrameType.OP_FRAME)
                    )
                    for k, joint, d in ((2, j2, parts.crank), (3, j5, length))
                )
            )
            c = couplings[side]
            vh, vk, vw = (serial.joints[j].idx_v for j in (hip, knee, wheel))
            unit = np.eye(serial.nv)
            rows += [unit[vh], unit[vk], -unit[vk], unit[vw] + c * unit[vk], unit[vk]]
            self._legs.append((hip, knee, wheel, c, (j4, j1, j2, j3, j5)))
        self.model = model
        self.data = model.createData()
        self.velocity_map = np.vstack(rows)  # G: v_tree = G v_serial

    def configuration(self, q: np.ndarray) -> np.ndarray:
        """The tree's configuration for the serial configuration ``q``."""
        serial = self.robot.model
        tree = np.zeros(self.model.nq)
        tree[:7] = q[:7]
        for hip, knee, wheel, c, joints in self._legs:
            q1 = q[serial.joints[hip].idx_q]
            q2 = q[serial.joints[knee].idx_q]
            w = serial.joints[wheel]
            angle = np.arctan2(q[w.idx_q + 1], q[w.idx_q]) if w.nq == 2 else q[w.idx_q]
            j4, j1, j2, j3, j5 = (self.model.joints[j] for j in joints)
            tree[j4.idx_q] = q1
            tree[j1.idx_q] = q2
            tree[j2.idx_q] = -q2
            wheel_angle = angle + c * q2
            if j3.nq == 2:
                tree[j3.idx_q : j3.idx_q + 2] = (np.cos(wheel_angle), np.sin(wheel_angle))
            else:
                tree[j3.idx_q] = wheel_angle
            tree[j5.idx_q] = q2
        return tree

    def loop_gap(self, q: np.ndarray) -> float:
        """[m] the largest distance between the two halves of any leg's cut pivot E."""
        pin.framesForwardKinematics(self.model, self.data, self.configuration(q))
        return max(
            float(np.linalg.norm(self.data.oMf[a].translation - self.data.oMf[b].translation))
            for a, b in self._ends
        )

    def generalized_forces(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """tau_serial = G^T RNEA_tree: the closed chain's, in the serial coordinates."""
        g = self.velocity_map
        tau = pin.rnea(self.model, self.data, self.configuration(q), g @ v, g @ a)
        return g.T @ tau
