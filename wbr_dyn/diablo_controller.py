"""The whole controller of the robot: balance plus the height channel.

Baseline (DIABLO's) = :class:`~wbr_dyn.balance_controller.BalanceController`
+ :class:`~wbr_dyn.head_stabilizer.HeadStabilizer` with the admittance off;
proposed (the paper's) = the same with the admittance on; ``skyhook`` and
``lqr-suspension`` replace the height channel with an active suspension
(:mod:`~wbr_dyn.suspension`); ``hybrid-suspension`` is the skyhook's law
with passive and skyhook damping mixed (:meth:`SkyhookParameters.hybrid`).
All use the same balance gains. Observations
and torques are in the URDF's joint order and signs; the controller converts
to the paper's convention inside.
"""

from dataclasses import dataclass, field

from .airborne import AirborneMonitor, AirborneParameters, hanging_torques
from .balance_controller import BalanceController, BalanceInput, BalanceOutput, BalanceParameters
from .exceptions import ParameterError
from .head_stabilizer import (
    HeadStabilizer,
    HeadStabilizerCommand,
    HeadStabilizerObservation,
    HeadStabilizerParameters,
    ImuReading,
    LegSensors,
)
from .lqr_suspension import LqrSuspensionParameters
from .robot_model import RobotModel
from .skyhook import SkyhookParameters
from .suspension import SuspensionLaw, SuspensionStabilizer
from .urdf_structure import LEG_SIDES

CONTROLLERS = ("baseline", "admittance", "skyhook", "lqr-suspension", "hybrid-suspension")
HEIGHT_CHANNELS = ("paper", "skyhook", "lqr-suspension")


@dataclass(slots=True)
class RobotObservation:
    """DIABLO's sensors and the operator's command at one step."""

    joint_positions: tuple[float, ...]  # [rad] URDF order and signs (6)
    joint_velocities: tuple[float, ...]  # [rad/s]
    joint_torques: tuple[float, ...]  # [N m] measured
    orientation: tuple[float, float, float, float]  # IMU: body in world, (x, y, z, w)
    angular_velocity: tuple[float, float, float]  # [rad/s] gyro, body frame
    linear_acceleration: tuple[
        float, float, float
    ]  # [m/s^2] accelerometer, body frame, +g up at rest
    speed_command: float = 0.0  # [m/s]
    yaw_rate_command: float = 0.0  # [rad/s]
    leg_length_command: float = 0.2  # [m] nominal desired leg length
    true_normal_force: tuple[float, float] | None = None  # [N] simulator only, for "oracle"


@dataclass(slots=True)
class RobotCommand:
    """Joint torques [N m] in URDF order and signs, and what produced them."""

    joint_torques: tuple[float, ...]
    height: HeadStabilizerCommand
    balance: BalanceOutput
    airborne: bool = False  # the airborne mode was on this step


@dataclass(frozen=True)
class DiabloControllerParameters:
    """Everything the controller needs, in one tree."""

    stabilizer: HeadStabilizerParameters
    balance: BalanceParameters = field(default_factory=BalanceParameters)
    skyhook: SkyhookParameters = field(default_factory=SkyhookParameters)
    lqr_suspension: LqrSuspensionParameters = field(default_factory=LqrSuspensionParameters)
    airborne: AirborneParameters = field(default_factory=AirborneParameters)
    # "paper" (HeadStabilizer) or a suspension law: "skyhook", "lqr-suspension"
    height_channel: str = "paper"

    def __post_init__(self) -> None:
        if self.height_channel not in HEIGHT_CHANNELS:
            raise ParameterError(
                f"height_channel must be one of {', '.join(HEIGHT_CHANNELS)}, "
                f"got {self.height_channel!r}"
            )

    @classmethod
    def for_robot(
        cls, robot: RobotModel, controller: str = "admittance"
    ) -> "DiabloControllerParameters":
        """Defaults for a controller of ``CONTROLLERS``."""
        if controller not in CONTROLLERS:
            raise ParameterError(
                f"unknown controller {controller!r}; allowed: {', '.join(CONTROLLERS)}"
            )
        stabilizer = HeadStabilizerParameters.for_robot(
            robot, admittance_enabled=controller == "admittance"
        )
        if controller == "hybrid-suspension":  # the skyhook's law with the hybrid gains
            return cls(
                stabilizer=stabilizer, skyhook=SkyhookParameters.hybrid(), height_channel="skyhook"
            )
        channel = controller if controller in HEIGHT_CHANNELS else "paper"
        return cls(stabilizer=stabilizer, height_channel=channel)

    def suspension_law(self, robot: RobotModel) -> SuspensionLaw:
        """The leg-force law of a suspension height channel (ParameterError for "paper")."""
        if self.height_channel == "skyhook":
            return self.skyhook.law(robot.parameters.supported_mass)
        if self.height_channel == "lqr-suspension":
            return self.lqr_suspension.law(robot.parameters)
        raise ParameterError("the paper's height channel has no suspension law")


class DiabloController:
    """reset() and step(observation, dt) -> RobotCommand."""

    def __init__(self, robot: RobotModel, parameters: DiabloControllerParameters) -> None:
        self.parameters = parameters
        self.balance = BalanceController(robot, parameters.balance)
        channel = parameters.height_channel
        self.stabilizer: HeadStabilizer | SuspensionStabilizer
        if channel == "paper":
            self.stabilizer = HeadStabilizer(robot.planar_leg, parameters.stabilizer)
        else:
            law = parameters.suspension_law(robot)
            self.stabilizer = SuspensionStabilizer(robot.planar_leg, law, parameters.stabilizer)
        offset = 6  # joint torques and sensors skip the free flyer's velocity block
        self._slots = []
        for side in LEG_SIDES:
            leg = robot.legs[side]
            self._slots.append(
                (
                    leg.hip_v_index - offset,
                    leg.knee_v_index - offset,
                    leg.wheel_v_index - offset,
                    leg.hip_sign,
                    leg.knee_sign,
                )
            )
        params = robot.parameters
        self._limits = (
            params.hip_effort_limit,
            params.knee_effort_limit,
            params.wheel_effort_limit,
        )
        self._size = robot.model.nv - offset
        self.airborne = AirborneMonitor(parameters.airborne)

    def reset(self) -> None:
        """Back to the initial state."""
        self.balance.reset()
        self.stabilizer.reset()
        self.airborne.reset()

    def step(self, observation: RobotObservation, dt: float) -> RobotCommand:
        """One control period of ``dt`` [s]."""
        positions, velocities, torques = (
            observation.joint_positions,
            observation.joint_velocities,
            observation.joint_torques,
        )
        (lh, lk, lw, lh_sign, lk_sign), (rh, rk, rw, rh_sign, rk_sign) = self._slots
        left = LegSensors(
            lh_sign * positions[lh],
            lk_sign * positions[lk],
            lh_sign * velocities[lh],
            lk_sign * velocities[lk],
            lh_sign * torques[lh],
            lk_sign * torques[lk],
            torques[lw],
        )
        right = LegSensors(
            rh_sign * positions[rh],
            rk_sign * positions[rk],
            rh_sign * velocities[rh],
            rk_sign * velocities[rk],
            rh_sign * torques[rh],
            rk_sign * torques[rk],
            torques[rw],
        )
        balance = self.balance.step(
            BalanceInput(
                hip_angles=(left.hip_angle, right.hip_angle),
                knee_angles=(left.knee_angle, right.knee_angle),
                hip_velocities=(left.hip_velocity, right.hip_velocity),
                knee_velocities=(left.knee_velocity, right.knee_velocity),
                wheel_angles=(positions[lw], positions[rw]),
                wheel_velocities=(velocities[lw], velocities[rw]),
                orientation=observation.orientation,
                angular_velocity=observation.angular_velocity,
                speed_command=observation.speed_command,
                yaw_rate_command=observation.yaw_rate_command,
            ),
            dt,
        )
        airborne = self.airborne.airborne  # the verdict of the last step
        if airborne:
            balance = hanging_torques(
                self.parameters.airborne,
                (left, right),
                (velocities[lw], velocities[rw]),
                self.balance.split_gains,
                balance,
            )
        x, y, z, w = observation.orientation
        r20 = 2.0 * (x * z - y * w)
        r21 = 2.0 * (y * z + x * w)
        r22 = 1.0 - 2.0 * (x * x + y * y)
        a_x, a_y, a_z = observation.linear_acceleration
        imu = ImuReading(r20 * a_x + r21 * a_y + r22 * a_z, r20, r22)
        height = self.stabilizer.step(
            HeadStabilizerObservation(
                (left, right),
                imu,
                observation.leg_length_command,
                leg_length_offset=balance.leg_length_offset,
                airborne=airborne,
                true_normal_force=observation.true_normal_force,
            ),
            dt,
        )
        if self.airborne.update(height.force_on_ground) == "touchdown":
            self.balance.reset()
        hip_limit, knee_limit, wheel_limit = self._limits
        hip_torque, knee_torque, wheel_torque = (
            height.hip_torque,
            height.knee_torque,
            balance.wheel_torque,
        )
        output = [0.0] * self._size
        tau = hip_torque[0] + balance.hip_torque[0]
        output[lh] = lh_sign * min(max(tau, -hip_limit), hip_limit)
        tau = hip_torque[1] + balance.hip_torque[1]
        output[rh] = rh_sign * min(max(tau, -hip_limit), hip_limit)
        output[lk] = lk_sign * min(max(knee_torque[0], -knee_limit), knee_limit)
        output[rk] = rk_sign * min(max(knee_torque[1], -knee_limit), knee_limit)
        output[lw] = min(max(wheel_torque[0], -wheel_limit), wheel_limit)
        output[rw] = min(max(wheel_torque[1], -wheel_limit), wheel_limit)
        return RobotCommand(tuple(output), height, balance, airborne)
