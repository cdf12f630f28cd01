"""One leg's contact detection and force estimation, as every height channel uses them.

Per sample: the wheel's acceleration a of eq. (4) in {O} (the joint
accelerations are backward differences of the joint velocities; a
non-finite sample gives a_z = NaN, which Table I's detector ignores), Table
I's verdict, the force estimate of eqs. (5)-(9), and the ground's normal
force on the wheel from the wheel's own Newton equation,

    N = P + m_w (s_z + a_z,world),

with P the support through the leg (the estimator's ``support_force_z``,
or ``links_support_force_z`` with the leg's links given: their weight on
the knee is not the ground's),
m_w the wheel's mass, s_z the head's vertical specific force and a_z,world
the wheel's acceleration relative to the hip along the world vertical
(body rotation rates neglected). On the ground N is the wheel's share of
the weight; in the air it is zero whatever the leg commands, because the
leg's force then only accelerates the wheel. The force detector
(``force_contact_detection``) works on N and always runs: it gates the
admittance instead of Table I when asked to (``use_force_detector``), and
the controller uses it to tell when the robot is airborne.
"""

import math

from ..model.leg_weight import LegWeight
from ..model.planar_leg import PlanarLeg
from .contact_detection import ContactDetectionParameters, ContactDetector
from .contact_force_estimator import ForceEstimatorParameters, LegForceEstimator
from .force_contact_detection import ForceContactDetector, ForceContactParameters
from .readings import ImuReading, LegSensors


class LegSensing:
    """sense(sensors, imu, dt) -> (on the ground for the admittance, a_z)."""

    __slots__ = (
        "_leg",
        "_use_force",
        "_wheel_mass",
        "detector",
        "estimator",
        "force_detector",
        "force_on_ground",
        "normal_force_z",
        "previous_velocity",
    )

    def __init__(
        self,
        leg: PlanarLeg,
        estimator: ForceEstimatorParameters,
        contact: ContactDetectionParameters,
        force_contact: ForceContactParameters,
        use_force_detector: bool = False,
        leg_weight: LegWeight | None = None,
    ) -> None:
        """``use_force_detector``.

        The force detector's verdict gates the admittance instead of Table I's; ``leg_weight``: this
        leg's links, for the ground's normal force N and an estimator that subtracts their weight.
        """
        self._leg = leg
        self.detector = ContactDetector(contact)
        self.force_detector = ForceContactDetector(force_contact)
        self._use_force = use_force_detector
        self._wheel_mass = force_contact.wheel_mass
        self.estimator = LegForceEstimator(leg, estimator, leg_weight)
        self.reset()

    def reset(self) -> None:
        """On the ground, with no force estimate and no previous sample."""
        self.detector.reset()
        self.force_detector.reset()
        self.estimator.reset()
        self.previous_velocity: tuple[float, float] | None = None
        self.normal_force_z = 0.0  # [N] N of the module doc
        self.force_on_ground = True

    def sense(self, sensors: LegSensors, imu: ImuReading, dt: float) -> tuple[bool, float]:
        """(on the ground, a_z [m/s^2], 0 when unknown) for one sample."""
        q1, q2 = sensors.hip_angle, sensors.knee_angle
        dq1, dq2 = sensors.hip_velocity, sensors.knee_velocity
        previous = self.previous_velocity
        if previous is None:
            ddq1 = ddq2 = 0.0
        else:
            ddq1 = (dq1 - previous[0]) / dt
            ddq2 = (dq2 - previous[1]) / dt
        self.previous_velocity = (dq1, dq2)
        if math.isfinite(q1 + q2 + dq1 + dq2 + ddq1 + ddq2):
            a_x, a_z = self._leg.wheel_acceleration(q1, q2, dq1, dq2, ddq1, ddq2)
        else:
            a_x = a_z = math.nan
        specific = imu.vertical_specific_force
        on_ground = self.detector.step(specific, a_z, dt)
        estimator = self.estimator
        estimator.step(
            q1,
            q2,
            sensors.hip_torque,
            sensors.knee_torque,
            sensors.wheel_torque,
            imu.body_x_axis_z,
            imu.body_z_axis_z,
            specific,
        )
        vertical = imu.body_x_axis_z * a_x + imu.body_z_axis_z * a_z
        normal = estimator.links_support_force_z + self._wheel_mass * (specific + vertical)
        if estimator.valid and math.isfinite(normal):
            self.normal_force_z = normal
            self.force_on_ground = self.force_detector.step(normal, dt)
        if self._use_force:
            on_ground = self.force_on_ground
        return on_ground, (a_z if math.isfinite(a_z) else 0.0)
