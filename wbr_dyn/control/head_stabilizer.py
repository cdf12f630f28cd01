"""The paper's height channel as one controller (Fig. 2).

Per step: contact detection (Table I) and force estimation (eqs. 5-9) per
leg -> one admittance (eqs. 10-15) on the pair's F_z -> the height controller
(eqs. 16-17) per leg, both legs tracking the nominal length plus the same
Delta L. With the admittance switched off it is DIABLO's baseline height
controller, which holds the nominal leg length; the estimator and detector
still run, so both controllers log the same signals.

**One admittance for the head, not one per leg.** The W-SDIP is one mass on
the legs, and the head's F_z is the pair's. Per-leg admittances are unstable
here: eq. (16)'s feedforward m_ff Ldd'_d contains k_ad F_z / M directly, and
for the difference between the legs (which does not accelerate the head, so
nothing in F_z cancels it) the leg force feeds back into its own F_z with
gain one: a loop of gain m_ff k_ad / M per step (1.9 with the defaults),
which the simulator shows as the legs fighting each other within 20 ms. For
the common mode the loop gain is m_ff k_ad (1 - m / m_true) / M, well below
one.

Off the ground (either leg, as detected, or the whole robot, as the caller
says with ``airborne``), the admittance is reset and the height controller
gets the nominal reference, as the paper prescribes; airborne, the legs hold
the wheels' weight instead of carrying the body's. A NaN or infinite
sensor value never reaches the output: the detector and estimator hold their
last state, and the height controller its last torques (see their modules).
The wheel acceleration a_z of eq. (4) needs the joint accelerations, taken
as backward differences of the joint velocities (the detector's low-pass
filters the result).

The controller sees only what DIABLO measures: joint angles, velocities and
torques, and the head IMU. It returns the leg-length torques; the balance
controller adds its own hip and wheel torques.
"""

import math
from dataclasses import dataclass, field

from ..estimation.contact_detection import ContactDetectionParameters
from ..estimation.contact_force_estimator import ForceEstimatorParameters, analytic_wheel_coupling
from ..estimation.force_contact_detection import ForceContactParameters
from ..estimation.leg_sensing import LegSensing
from ..estimation.readings import ImuReading, LegSensors
from ..exceptions import ParameterError
from ..model.actuators import ActuatorParameters, motor_limits
from ..model.leg_weight import LegWeight
from ..model.planar_leg import PlanarLeg
from ..model.robot_model import RobotModel
from ..model.standing_range import standing_leg_range
from ..validation import require_nonnegative
from . import design_rules
from .admittance import AdmittanceParameters, DiscreteAdmittance
from .height_controller import HeightController, HeightControllerParameters

# What drives the admittance (``HeadStabilizerParameters.force_source``).
FORCE_SOURCES = ("estimate", "ground")

# A step's dt may differ from the admittance's sampling time T by this
# fraction; eq. (14) is derived for a fixed T.
SAMPLING_TIME_TOLERANCE = 0.01


@dataclass(slots=True)
class HeadStabilizerObservation:
    """What the height channel sees at one step."""

    legs: tuple[LegSensors, LegSensors]  # left, right
    imu: ImuReading
    leg_length_command: float  # L_d [m], the nominal desired leg length
    leg_length_command_rate: float = 0.0  # [m/s]
    leg_length_command_acceleration: float = 0.0  # [m/s^2]
    leg_length_offset: tuple[float, float] = (0.0, 0.0)  # [m] per leg, e.g. roll levelling
    airborne: bool = False  # the robot is off the ground (the caller's verdict): legs nominal
    # the robot stands still as it has since reset (no motion commanded yet; the caller's
    # verdict): a stabilizer may calibrate its sensors
    standing: bool = False


@dataclass(slots=True)
class HeadStabilizerCommand:
    """Leg-length torques and what produced them, per leg (left, right)."""

    hip_torque: tuple[float, float]  # [N m]
    knee_torque: tuple[float, float]  # [N m]
    leg_length_reference: tuple[float, float]  # L'_d [m] given to the height controller
    contact_force_z: tuple[float, float]  # F_z of eq. (9) [N]
    support_force_z: tuple[float, float]  # ground support through the leg [N]
    on_ground: tuple[bool, bool]
    estimate_valid: tuple[bool, bool]
    wheel_acceleration_z: tuple[float, float]  # a_z of eq. (4) [m/s^2]
    force_on_ground: tuple[bool, bool]  # the force detector's verdict, whatever gates
    normal_force_z: tuple[float, float]  # [N] ground on wheel, estimated (leg_sensing)
    length_adjustment: float  # Delta L of eq. (13) [m], common to both legs
    # [-] a suspension's blend towards stiff legs (travel_guard); 0 for the paper's
    stiff_blend: float = 0.0


@dataclass(frozen=True)
class HeadStabilizerParameters:
    """Every parameter of the height channel, in one place."""

    estimator: ForceEstimatorParameters
    height: HeightControllerParameters
    admittance: AdmittanceParameters = field(default_factory=AdmittanceParameters)
    contact: ContactDetectionParameters = field(default_factory=ContactDetectionParameters)
    # "table-i" (the paper's rules) or "force" (the estimated support force with hysteresis)
    contact_method: str = "table-i"
    force_contact: ForceContactParameters = field(default_factory=ForceContactParameters)
    admittance_enabled: bool = True  # False: DIABLO's baseline
    # [s] after reset() the admittance, or a suspension (stiff legs until then), waits
    # this long while the contacts settle: F_z is large until then
    start_delay: float = 0.5
    # [s] after an airborne spell the admittance waits this long on the ground, so
    # the landing's bounces (not terrain) neither drive nor reset it
    touchdown_hold: float = 0.3
    # What drives the admittance: "estimate" (eqs. 5-9, the paper's) or "ground"
    # (the normal force at the ground, the wheel's inertia included, from the
    # same sensors: leg_sensing).
    force_source: str = "estimate"

    def __post_init__(self) -> None:
        require_nonnegative("start_delay", self.start_delay)
        require_nonnegative("touchdown_hold", self.touchdown_hold)
        if self.force_source not in FORCE_SOURCES:
            raise ParameterError(
                f"force_source must be one of {', '.join(FORCE_SOURCES)}, got {self.force_source!r}"
            )
        if self.contact_method not in ("table-i", "force"):
            raise ParameterError(
                f"contact_method must be 'table-i' or 'force', got {self.contact_method!r}"
            )

    @property
    def hanging_force(self) -> float:
        """[N] per leg along the leg in the air.

        Hold the wheel up instead of carrying the body, -(m_g + m_w) g (the gravity compensation
        taken back).
        """
        height = self.height
        return -(height.gravity_compensation_mass + self.force_contact.wheel_mass) * height.gravity

    @classmethod
    def for_robot(cls, robot: RobotModel, **overrides: object) -> "HeadStabilizerParameters":
        """Defaults read off a robot model; keyword arguments replace fields.

        - eq. (9)'s m: the head link's mass m_H (the paper's "mass of the robot
          head");
        - k1, k2: the analytic projection of the wheel motor's reaction;
        - eq. (16)-(17) masses: half the mass the legs carry, per leg;
        - the height and admittance gains and the force detector's thresholds
          by the rules of :mod:`~wbr_dyn.control.design_rules`;
        - the knee's torque limit its motor's continuous torque (the robot
          description's, else the URDF's effort); the admittance keeps L' in the
          knees' working range of leg lengths.
        """
        params = robot.parameters
        motors = motor_limits(robot, ActuatorParameters.of(robot))
        names = robot.joint_names()
        roles = robot.description.legs["left"]
        knee_limit = motors[names.index(roles.knee)].continuous_torque
        k1, k2 = analytic_wheel_coupling(robot)
        shortest, longest = standing_leg_range(robot)
        kp, kd = design_rules.height_gains(robot)
        stiffness, damping, inertia = design_rules.admittance_gains(robot)
        off_force, on_force = design_rules.contact_thresholds(robot)
        per_leg = design_rules.per_leg_mass(robot)
        defaults: dict[str, object] = {
            "estimator": ForceEstimatorParameters(mass=params.head_mass, k1=k1, k2=k2),
            "height": HeightControllerParameters(
                feedforward_mass=per_leg,
                gravity_compensation_mass=per_leg,
                stiffness=kp,
                damping=kd,
                knee_effort_limit=knee_limit,
                gravity=params.gravity,
            ),
            "admittance": AdmittanceParameters(
                stiffness=stiffness,
                damping=damping,
                inertia=inertia,
                min_leg_length=shortest,
                max_leg_length=longest,
            ),
            "contact": ContactDetectionParameters(gravity=params.gravity),
            "force_contact": ForceContactParameters(
                off_force=off_force, on_force=on_force, wheel_mass=params.wheel_mass
            ),
        }
        defaults.update(overrides)
        return cls(**defaults)  # type: ignore[arg-type]

    def leg_sensing(self, leg: PlanarLeg, leg_weight: LegWeight | None = None) -> LegSensing:
        """One leg's detectors and estimator with these parameters.

        ``leg_weight``: the leg's links, used when ``estimator.leg_weight``.
        """
        return LegSensing(
            leg,
            self.estimator,
            self.contact,
            self.force_contact,
            use_force_detector=self.contact_method == "force",
            leg_weight=leg_weight,
        )


class HeadStabilizer:
    """Contact detection -> estimator -> admittance -> height controller."""

    def __init__(
        self,
        leg: PlanarLeg,
        parameters: HeadStabilizerParameters,
        leg_weights: tuple[LegWeight, LegWeight] | None = None,
    ) -> None:
        """``leg_weights``: (left, right) links, for an estimator that subtracts them."""
        self.parameters = parameters
        left, right = leg_weights or (None, None)
        self._sensing = (parameters.leg_sensing(leg, left), parameters.leg_sensing(leg, right))
        self._heights = (
            HeightController(leg, parameters.height),
            HeightController(leg, parameters.height),
        )
        self.admittance = DiscreteAdmittance(parameters.admittance)
        self._hanging_force = parameters.hanging_force
        self.reset()

    def reset(self) -> None:
        """Back to the initial state: on the ground, no adjustment, clock at 0."""
        for part in (*self._sensing, *self._heights):
            part.reset()
        self.admittance.reset()
        self.time = 0.0  # [s] since reset
        self.since_touchdown = math.inf  # [s] on the ground since the last airborne spell

    def _ground_force(
        self, forces: tuple[float, float], observation: HeadStabilizerObservation
    ) -> float:
        """Eq. (9) for the pair from the normal forces N at the ground.

        Per leg -(N - m_w g) + m s_z / 2.

        N - m_w g is the support through the leg plus the wheel's inertial
        force m_w a_w, which eqs. (5)-(8) leave out: driven by the terrain, it
        is what the admittance can react to when m is the carried mass.
        """
        params = self.parameters
        wheel_weight = params.force_contact.wheel_mass * params.height.gravity
        head = 0.5 * params.estimator.mass * observation.imu.vertical_specific_force
        return sum(wheel_weight - force + head for force in forces)

    def _adjustment(
        self,
        observation: HeadStabilizerObservation,
        command_length: float,
        on_ground: bool,
        active: bool,
    ) -> tuple[float, float, float]:
        """(Delta L [m], its rate [m/s] and acceleration [m/s^2]) of eqs. (13)-(15).

        One admittance for the head, driven by the pair's F_z (each leg's share
        of m is m / 2, so the sum is eq. (9) for the whole head), while both legs
        are on the ground (``on_ground``) and the stabilizer is ``active``.
        """
        params = self.parameters
        admittance = self.admittance
        if not (on_ground and active and params.admittance_enabled):
            admittance.reset()
            return 0.0, 0.0, 0.0
        left_sensing, right_sensing = self._sensing
        source = params.force_source
        if source == "estimate":
            total_force = (
                left_sensing.estimator.contact_force_z + right_sensing.estimator.contact_force_z
            )
        else:
            forces = (left_sensing.normal_force_z, right_sensing.normal_force_z)
            total_force = self._ground_force(forces, observation)
        delta = admittance.step(total_force, command_length) - command_length
        return delta, admittance.rate, admittance.acceleration

    def step(self, observation: HeadStabilizerObservation, dt: float) -> HeadStabilizerCommand:
        """One control period of ``dt`` [s] (the admittance's T, within 1%)."""
        return self.track(
            observation, dt, observation.leg_length_command, observation.leg_length_command_rate
        )

    def track(
        self,
        observation: HeadStabilizerObservation,
        dt: float,
        command_length: float,
        command_rate: float,
    ) -> HeadStabilizerCommand:
        """:meth:`step` with the leg length command L_d [m] and its rate [m/s] given.

        They replace the observation's: for a stabilizer that sets its own target on top.
        """
        period = self.parameters.admittance.sampling_time
        if not abs(dt - period) <= SAMPLING_TIME_TOLERANCE * period:
            raise ParameterError(
                f"dt = {dt!r} s differs from the admittance sampling time T = {period} s; "
                f"allowed within {SAMPLING_TIME_TOLERANCE:.0%}"
            )
        if not math.isfinite(
            command_length
            + sum(observation.leg_length_offset)
            + command_rate
            + observation.leg_length_command_acceleration
        ):
            raise ParameterError(
                f"leg length command must be finite, got {command_length!r} m, "
                f"{command_rate!r} m/s, "
                f"{observation.leg_length_command_acceleration!r} m/s^2"
            )
        self.time += dt
        params = self.parameters
        if observation.airborne:
            self.since_touchdown = 0.0
        else:
            self.since_touchdown += dt
        active = self.time > params.start_delay and self.since_touchdown > params.touchdown_hold
        imu = observation.imu
        left_sensors, right_sensors = observation.legs
        left_sensing, right_sensing = self._sensing
        left_on, left_az = left_sensing.sense(left_sensors, imu, dt)
        right_on, right_az = right_sensing.sense(right_sensors, imu, dt)
        if observation.airborne:
            left_on = right_on = False
        left_estimate, right_estimate = left_sensing.estimator, right_sensing.estimator
        delta, rate, acceleration = self._adjustment(
            observation, command_length, left_on and right_on, active
        )
        rate += command_rate
        acceleration += observation.leg_length_command_acceleration
        hanging = self._hanging_force if observation.airborne else 0.0
        left_offset, right_offset = observation.leg_length_offset
        left_reference = command_length + left_offset + delta
        right_reference = command_length + right_offset + delta
        left_height, right_height = self._heights
        left_hip, left_knee = left_height.step(
            left_sensors.hip_angle,
            left_sensors.knee_angle,
            left_sensors.hip_velocity,
            left_sensors.knee_velocity,
            left_reference,
            rate,
            acceleration,
            hanging,
        )
        right_hip, right_knee = right_height.step(
            right_sensors.hip_angle,
            right_sensors.knee_angle,
            right_sensors.hip_velocity,
            right_sensors.knee_velocity,
            right_reference,
            rate,
            acceleration,
            hanging,
        )
        return HeadStabilizerCommand(
            hip_torque=(left_hip, right_hip),
            knee_torque=(left_knee, right_knee),
            leg_length_reference=(left_reference, right_reference),
            contact_force_z=(left_estimate.contact_force_z, right_estimate.contact_force_z),
            support_force_z=(left_estimate.support_force_z, right_estimate.support_force_z),
            on_ground=(left_on, right_on),
            estimate_valid=(left_on and left_estimate.valid, right_on and right_estimate.valid),
            wheel_acceleration_z=(left_az, right_az),
            length_adjustment=delta,
            force_on_ground=(left_sensing.force_on_ground, right_sensing.force_on_ground),
            normal_force_z=(left_sensing.normal_force_z, right_sensing.normal_force_z),
        )
