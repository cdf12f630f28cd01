"""Ground contact force estimation on the planar leg (Section III-A-2, eqs. 5-9).

Per leg and step:

1. tau = [tau_hip + k1 tau_wheel, tau_knee + k2 tau_wheel]          (eq. 6)
   (minus tau_g, the torques holding the leg's own links, with
   ``leg_weight``: beyond the paper, whose legs are massless; see
   ``model.leg_weight``)
2. f = (J(q)^T)^-1 tau, in the leg's base frame {O}                 (eq. 8)
3. F_z = f_z + m_leg s_z                                            (eq. 9)

Signs and quantities, stated exactly (the paper is loose here):

- Joint angles and torques are the paper's (positive about -y, see
  ``planar_leg``). tau_wheel is the wheel motor's torque, positive when it
  drives the robot forward (about +y, whatever the URDF's axis). Its
  reaction acts on the shank, whose angle is q1 + q2, so it enters both
  joints equally: the exact projection is k1 = k2 = 1
  (:func:`analytic_wheel_coupling`).
- f = (J^T)^-1 tau is the force the massless leg exerts on the wheel axle
  (virtual work, eq. 5 with eq. 7); in stance it points down, about minus the
  weight the leg carries. ``support_force_z`` = -f_z (world) is the ground's
  support as seen through the leg, positive up: the contact force minus the
  wheel's weight and inertial force, which the planar model cannot see.
- f_z is the world-vertical component of f, rotated through the head's
  orientation: f_z = R_zx f_x + R_zz f_z({O}), with R_zx, R_zz the world-z
  components of the body's x and z axes (from the IMU). {O} is fixed to the
  body, so this is exact for any pitch and roll.
- s_z is the head accelerometer's reading along the world vertical, a
  specific force that reads +g at rest. m is the mass of eq. (9), "the mass of
  the robot head involved in the acceleration motion", split equally between
  the legs (m_leg = m / 2). The sign of the m term is the one under which the
  static load cancels: F_z = 0 at rest when m is the mass the legs carry
  (Newton's law for the head), F_z < 0 when the terrain pushes the wheel up
  harder than the head's motion needs (a bump), F_z > 0 when it gives way. With
  a positive k_ad, eq. (10) then shortens the leg on a bump, as the paper says
  of k_ad. With m below the true carried mass, F_z keeps a part
  -(m_true - m) s_z: a feedback of the head's acceleration.

Near a singular J (|sin q2| below ``min_singularity_measure``), or with a NaN
or infinite input, the estimate is flagged invalid and the last valid one is
held (zero before the first). F_z and the support force are clipped to
+/- ``max_force``; the estimator never returns NaN or inf.

Given the leg's links (a ``LegWeight``), the estimator also gives
``links_support_force_z``: the support through the leg with the links'
weight taken off whatever ``leg_weight`` says, -f_z + g_z with
g = (J^T)^-1 tau_g (the solve is linear in tau). The paper's F_z stays as
configured; the ground's normal force of ``leg_sensing`` reads this one,
since a leg's links weigh on the knee whatever the paper's model assumes.
"""

import math
from dataclasses import dataclass

from ..exceptions import ParameterError, SingularLegError
from ..model.leg_weight import LegWeight
from ..model.planar_leg import DEFAULT_MIN_SINGULARITY_MEASURE, PlanarLeg
from ..model.robot_model import RobotModel
from ..validation import require_finite, require_positive


@dataclass(frozen=True)
class ForceEstimatorParameters:
    """Open quantities of eqs. (6) and (9)."""

    mass: float  # [kg] m of eq. (9), for the pair of legs
    k1: float = 1.0  # [-] wheel torque onto the hip, eq. (6)
    k2: float = 1.0  # [-] wheel torque onto the knee, eq. (6)
    min_singularity_measure: float = DEFAULT_MIN_SINGULARITY_MEASURE  # [-] |sin q2|
    max_force: float = 2000.0  # [N] bound on |F_z| and the support force
    # Subtract the torques that hold the thigh's and shank's own weight (the
    # paper's legs are massless: False).
    leg_weight: bool = False

    def __post_init__(self) -> None:
        require_positive("mass", self.mass)
        require_finite("k1", self.k1)
        require_finite("k2", self.k2)
        require_positive("min_singularity_measure", self.min_singularity_measure)
        require_positive("max_force", self.max_force)


def analytic_wheel_coupling(robot: RobotModel) -> tuple[float, float]:
    """(k1, k2) that project the wheel motor's reaction exactly onto hip and knee: (1, 1).

    The wheel torque is measured positive when it drives the robot forward,
    i.e. about +y (``LegIndices.wheel_sign`` turns the URDF's sign into
    that); its reaction on the shank is then tau_wheel about -y, the paper's
    positive axis, and the shank's angle is q1 + q2, so its generalised force
    is tau_wheel on both joints, whatever the link lengths.
    """
    del robot  # the same for every robot in this convention
    return (1.0, 1.0)


def wheel_reaction_along_leg(
    leg: PlanarLeg, q1: float, q2: float, tau_wheel: float, k1: float, k2: float
) -> float:
    """[N] The force along the leg that the wheel motor's reaction adds at the axle.

    By eqs. (6)-(8) the axle feels f = (J^T)^-1 (tau + (k1, k2) tau_wheel):
    a leg commanding joint torques J^T f_cmd gets f_cmd plus
    (J^T)^-1 (k1, k2) tau_wheel. This returns that extra force's component
    along u = OC / |OC| (hip to wheel, positive pushing the wheel down), the
    part that changes the leg's length force; 0 for a singular or folded leg
    or a non-finite input.
    """
    if not math.isfinite(q1 + q2 + tau_wheel):
        return 0.0
    try:
        f_x, f_z = leg.solve_jacobian_transpose(q1, q2, k1 * tau_wheel, k2 * tau_wheel)
    except SingularLegError:
        return 0.0
    x, z = leg.wheel_position(q1, q2)
    return (x * f_x + z * f_z) / math.hypot(x, z)  # > 0: a folded leg is singular


class LegForceEstimator:
    """Eqs. (6)-(9) for one leg, in plain floats."""

    __slots__ = (
        "_half_mass",
        "_k1",
        "_k2",
        "_leg",
        "_leg_weight",
        "_links",
        "_max_force",
        "_min_measure",
        "axle_force_x",
        "axle_force_z",
        "contact_force_z",
        "links_support_force_z",
        "support_force_z",
        "valid",
    )

    def __init__(
        self,
        leg: PlanarLeg,
        parameters: ForceEstimatorParameters,
        leg_weight: LegWeight | None = None,
    ) -> None:
        """``leg_weight``: this leg's links, needed when ``parameters.leg_weight``.

        Given, they also give ``links_support_force_z`` (module doc).
        """
        if parameters.leg_weight and leg_weight is None:
            raise ParameterError(
                "the estimator's leg_weight is on but no LegWeight of the leg was given"
            )
        self._leg = leg
        self._leg_weight = leg_weight if parameters.leg_weight else None
        self._links = leg_weight
        self._half_mass = 0.5 * parameters.mass
        self._k1 = parameters.k1
        self._k2 = parameters.k2
        self._min_measure = parameters.min_singularity_measure
        self._max_force = parameters.max_force
        self.reset()

    def reset(self) -> None:
        """Forget the last valid estimate (hold zero until the next one)."""
        self.axle_force_x = 0.0  # [N] f in {O}
        self.axle_force_z = 0.0  # [N]
        self.support_force_z = 0.0  # [N] -f_z in the world, positive up
        self.links_support_force_z = 0.0  # [N] the same with the links' weight off
        self.contact_force_z = 0.0  # [N] F_z of eq. (9)
        self.valid = False

    def step(
        self,
        q1: float,
        q2: float,
        tau_hip: float,
        tau_knee: float,
        tau_wheel: float,
        body_x_axis_z: float,
        body_z_axis_z: float,
        specific_force_z: float,
    ) -> float:
        """F_z [N] of eq. (9) for one sample; see the module doc for every input."""
        tau1 = tau_hip + self._k1 * tau_wheel
        tau2 = tau_knee + self._k2 * tau_wheel
        # One isfinite on the sum: NaN and inf propagate through addition.
        total = q1 + q2 + tau1 + tau2 + body_x_axis_z + body_z_axis_z + specific_force_z
        if not math.isfinite(total):
            self.valid = False
            return self.contact_force_z
        leg, measure = self._leg, self._min_measure
        try:
            f_x, f_z = leg.solve_jacobian_transpose(q1, q2, tau1, tau2, measure)
            links = 0.0  # [N] g_z of the module doc
            if self._links is not None:
                hold_hip, hold_knee = self._links.torques(q1, q2, body_x_axis_z, body_z_axis_z)
                g_x, g_z = leg.solve_jacobian_transpose(q1, q2, hold_hip, hold_knee, measure)
                links = body_x_axis_z * g_x + body_z_axis_z * g_z
                if self._leg_weight is not None:
                    f_x -= g_x
                    f_z -= g_z
        except SingularLegError:  # straight or folded leg: hold the last estimate
            self.valid = False
            return self.contact_force_z
        limit = self._max_force
        vertical = body_x_axis_z * f_x + body_z_axis_z * f_z
        self.axle_force_x = f_x
        self.axle_force_z = f_z
        self.support_force_z = min(max(-vertical, -limit), limit)
        links_vertical = vertical if self._leg_weight is not None else vertical - links
        self.links_support_force_z = min(max(-links_vertical, -limit), limit)
        self.contact_force_z = min(
            max(vertical + self._half_mass * specific_force_z, -limit), limit
        )
        self.valid = True
        return self.contact_force_z
