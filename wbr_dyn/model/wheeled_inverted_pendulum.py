"""The wheeled inverted pendulum of the balance controller, from the full model.

DIABLO's balance model (its reference [liu2024]) is a planar wheeled inverted
pendulum: the wheels (mass m_w, axial inertia I_w, radius r, both wheels
together) under a rigid pendulum, everything the legs carry (mass M, CoM at
distance l from the axle, pitch inertia I_p about its CoM). State
[x, theta, xd, thetad]: axle position, lean of the axle-to-CoM line from the
vertical (positive forward, about +y), and rates; input the total wheel
torque tau about +y, which acts on the wheels and back on the pendulum.
Linearised about the upright:

    (m_w + I_w / r^2 + M) xdd + M l thetadd = tau / r
    M l xdd + (M l^2 + I_p) thetadd - M g l theta = -tau

M, l and I_p are read off the Pinocchio model at the balanced stance of each
leg length (``static_stance``). The body is held level by the hip loop, so
it translates with the pendulum but does not turn with it: its own rotational
inertia about its CoM is left out of I_p.

The balance controller's LQR (:func:`~wbr_dyn.control.lqr.lqr_gain`) is
designed on :meth:`PendulumParameters.linear_model`.
"""

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..validation import require_positive
from .carried_com import carried_inertia
from .robot_model import RobotModel
from .static_stance import balanced_stance


@dataclass(frozen=True)
class PendulumParameters:
    """The WIP's physical parameters at one leg length."""

    leg_length: float  # [m]
    pendulum_mass: float  # M [kg]
    com_height: float  # l [m] axle to CoM
    pendulum_inertia: float  # I_p [kg m^2] about the CoM, pitch
    wheel_mass: float  # m_w [kg] both wheels
    wheel_inertia: float  # I_w [kg m^2] both wheels, axial
    wheel_radius: float  # r [m]
    gravity: float  # [m/s^2]

    def __post_init__(self) -> None:
        for name in (
            "pendulum_mass",
            "com_height",
            "pendulum_inertia",
            "wheel_mass",
            "wheel_radius",
        ):
            require_positive(name, getattr(self, name))

    def linear_model(self) -> tuple[np.ndarray, np.ndarray]:
        """(A, B) of xd = A x + B tau, x = [x, theta, xd, thetad] (module doc)."""
        m, height, i_p = self.pendulum_mass, self.com_height, self.pendulum_inertia
        r, g = self.wheel_radius, self.gravity
        mass_matrix = np.array(
            [
                [self.wheel_mass + self.wheel_inertia / r**2 + m, m * height],
                [m * height, m * height * height + i_p],
            ]
        )
        stiffness = np.array([[0.0, 0.0], [0.0, -m * g * height]])
        inverse = np.linalg.inv(mass_matrix)
        a = np.zeros((4, 4))
        a[0, 2] = a[1, 3] = 1.0
        a[2:, :2] = -inverse @ stiffness
        b = np.zeros((4, 1))
        b[2:, 0] = inverse @ np.array([1.0 / r, -1.0])
        return a, b


def pendulum_parameters(robot: RobotModel, leg_length: float) -> PendulumParameters:
    """The WIP of ``robot`` balanced at ``leg_length`` [m], from Pinocchio."""
    model, data = robot.model, robot.model.createData()
    stance = balanced_stance(robot, leg_length)
    pin.forwardKinematics(model, data, stance.q)
    pin.updateFramePlacements(model, data)
    carried = carried_inertia(robot, data)
    axle = np.mean(
        [data.oMf[leg.wheel_center_frame_id].translation for leg in robot.legs.values()], axis=0
    )
    com = carried.lever
    body_rotation = data.oMi[1].rotation @ model.inertias[1].inertia @ data.oMi[1].rotation.T
    inertia_about_com = carried.inertia[1, 1] - body_rotation[1, 1]
    params = robot.parameters
    return PendulumParameters(
        leg_length=leg_length,
        pendulum_mass=float(carried.mass),
        com_height=float(np.linalg.norm((com - axle)[[0, 2]])),
        pendulum_inertia=float(inertia_about_com),
        wheel_mass=2.0 * params.wheel_mass,
        wheel_inertia=2.0 * params.wheel_axial_inertia,
        wheel_radius=params.wheel_radius,
        gravity=params.gravity,
    )
