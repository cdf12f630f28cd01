"""DIABLO's whole controller: balance plus a height channel, as one :class:`Controller`.

Baseline (DIABLO's) = :class:`~wbr_dyn.control.balance_controller.BalanceController`
+ :class:`~wbr_dyn.control.head_stabilizer.HeadStabilizer` with the admittance
off; the paper's method = the same with the admittance on; the active
suspensions replace the height channel with a leg-force law
(:mod:`~wbr_dyn.control.suspension`), and the target stabilizer sets the
legs' reference from a filter of the wheels' path
(:mod:`~wbr_dyn.control.target_stabilizer`). All share the balance gains and the
airborne mode. :mod:`~wbr_dyn.control.shipped_controllers` registers each
combination under its name. Observations and torques are in the model's
joint order and signs; the controller converts to the paper's convention
inside (``LegIndices``' signs and offsets; wheels positive forward).
"""

from dataclasses import dataclass, field

from ..estimation.readings import ImuReading, LegSensors
from ..exceptions import ParameterError
from ..model.actuators import ActuatorParameters, actuator_model
from ..model.leg_weight import LegWeight
from ..model.orientation import rotation_from_quaternion
from ..model.robot_model import RobotModel
from ..model.standing_range import standing_leg_range
from ..model.urdf_structure import LEG_SIDES
from . import design_rules
from .airborne import AirborneMonitor, AirborneParameters, hanging_torques
from .balance_controller import BalanceController, BalanceInput, BalanceParameters
from .controller import Command, Observation
from .head_stabilizer import (
    HeadStabilizer,
    HeadStabilizerObservation,
    HeadStabilizerParameters,
)
from .lqr_suspension import LqrSuspensionParameters
from .skyhook import SkyhookParameters
from .suspension import SuspensionLaw, SuspensionSettings, SuspensionStabilizer
from .target_stabilizer import TargetParameters, TargetStabilizer

HEIGHT_CHANNELS = ("paper", "skyhook", "lqr-suspension", "target")

# What the controller reports each step (Command.log), name -> width.
LOG_CHANNELS = {
    "lean": 1,  # [rad] the WIP's theta, as the controller estimates it
    "speed": 1,  # [m/s] wheel odometry
    "leg_length_command": 2,  # [m] nominal + roll offset, per leg
    "leg_length_reference": 2,  # [m] given to the height controller (admittance-adjusted)
    "contact_force_estimate": 2,  # F_z of eq. (9) [N]
    "support_force_estimate": 2,  # ground support through the leg [N]
    "contact_estimated": 2,  # 1 on the ground, as the height channel's detector says
    "normal_force_estimate": 2,  # [N] ground on wheel, from the leg and the wheel's inertia
    "airborne": 1,  # 1 while the airborne mode is on
    "stiff_blend": 1,  # [-] a suspension's blend towards stiff legs (travel_guard)
    "push_torque": 1,  # [N m] the balance's push through an obstacle (curb_push), both wheels
    "push_refusal": 1,  # why the push refused (curb_push.REFUSALS), 0 while it has not
    "resistance_torque": 1,  # [N m] the ground's resistance to rolling (ground_resistance)
}


@dataclass(frozen=True)
class DiabloControllerParameters:
    """Everything the controller needs, in one tree."""

    stabilizer: HeadStabilizerParameters
    balance: BalanceParameters = field(default_factory=BalanceParameters)
    skyhook: SkyhookParameters = field(default_factory=SkyhookParameters)
    lqr_suspension: LqrSuspensionParameters = field(default_factory=LqrSuspensionParameters)
    airborne: AirborneParameters = field(default_factory=AirborneParameters)
    target: TargetParameters = field(default_factory=TargetParameters)
    # "paper" (HeadStabilizer), a suspension law ("skyhook", "lqr-suspension") or
    # "target" (TargetStabilizer)
    height_channel: str = "paper"

    def __post_init__(self) -> None:
        if self.height_channel not in HEIGHT_CHANNELS:
            raise ParameterError(
                f"height_channel must be one of {', '.join(HEIGHT_CHANNELS)}, "
                f"got {self.height_channel!r}"
            )

    @classmethod
    def for_robot(
        cls,
        robot: RobotModel,
        height_channel: str = "paper",
        admittance_enabled: bool = False,
        **fields: object,
    ) -> "DiabloControllerParameters":
        """Defaults read off ``robot`` (:mod:`~wbr_dyn.control.design_rules`).

        Keyword arguments replace fields.
        """
        defaults: dict[str, object] = {
            "stabilizer": HeadStabilizerParameters.for_robot(
                robot, admittance_enabled=admittance_enabled
            ),
            "balance": BalanceParameters.for_robot(robot),
            "skyhook": SkyhookParameters(settings=SuspensionSettings.for_robot(robot)),
            "lqr_suspension": LqrSuspensionParameters.for_robot(robot),
            "airborne": AirborneParameters(wheel_damping=design_rules.brake_damping(robot)),
            "target": TargetParameters.for_robot(robot),
        }
        defaults.update(fields)
        return cls(height_channel=height_channel, **defaults)  # type: ignore[arg-type]

    def suspension_law(self, robot: RobotModel) -> SuspensionLaw:
        """The leg-force law of a suspension height channel (ParameterError otherwise)."""
        if self.height_channel == "skyhook":
            return self.skyhook.law(robot.parameters.supported_mass)
        if self.height_channel == "lqr-suspension":
            return self.lqr_suspension.law(robot.parameters)
        raise ParameterError(f"the {self.height_channel!r} height channel has no suspension law")


class DiabloController:
    """reset() and step(observation, dt) -> Command (``LOG_CHANNELS`` in its log)."""

    log_channels = LOG_CHANNELS

    def __init__(self, robot: RobotModel, parameters: DiabloControllerParameters) -> None:
        self.parameters = parameters
        self.balance = BalanceController(robot, parameters.balance)
        channel = parameters.height_channel
        self.stabilizer: HeadStabilizer | SuspensionStabilizer | TargetStabilizer
        carried = self.balance.carried_com
        weights = (LegWeight(robot, "left", carried), LegWeight(robot, "right", carried))
        if channel == "paper":
            self.stabilizer = HeadStabilizer(robot.planar_leg, parameters.stabilizer, weights)
        elif channel == "target":
            self.stabilizer = TargetStabilizer(
                robot.planar_leg,
                parameters.target,
                parameters.stabilizer,
                standing_leg_range(robot),
                design_rules.wheel_static_load(robot),
                weights,
            )
        else:
            law = parameters.suspension_law(robot)
            self.stabilizer = SuspensionStabilizer(
                robot.planar_leg, law, parameters.stabilizer, weights, standing_leg_range(robot)
            )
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
                    leg.hip_offset,
                    leg.knee_offset,
                    leg.wheel_sign,
                )
            )
        self._size = robot.model.nv - offset
        # The robot's motors (its description's): the command saturates as they do, at the
        # joints' sensed speeds, so what it logs is what they can give.
        self._motors = actuator_model(robot, ActuatorParameters.of(robot))
        self.airborne = AirborneMonitor(parameters.airborne)
        self._standing = True

    def reset(self) -> None:
        """Back to the initial state."""
        self.balance.reset()
        self.stabilizer.reset()
        self.airborne.reset()
        self._standing = True  # no motion commanded since reset

    def step(self, observation: Observation, dt: float) -> Command:
        """One control period of ``dt`` [s]."""
        positions, velocities, torques = (
            observation.joint_positions,
            observation.joint_velocities,
            observation.joint_torques,
        )
        left_slots, right_slots = self._slots
        lh, lk, lw, lh_sign, lk_sign, lh_offset, lk_offset, lw_sign = left_slots
        rh, rk, rw, rh_sign, rk_sign, rh_offset, rk_offset, rw_sign = right_slots
        left = LegSensors(
            lh_sign * positions[lh] + lh_offset,
            lk_sign * positions[lk] + lk_offset,
            lh_sign * velocities[lh],
            lk_sign * velocities[lk],
            lh_sign * torques[lh],
            lk_sign * torques[lk],
            lw_sign * torques[lw],
        )
        right = LegSensors(
            rh_sign * positions[rh] + rh_offset,
            rk_sign * positions[rk] + rk_offset,
            rh_sign * velocities[rh],
            rk_sign * velocities[rk],
            rh_sign * torques[rh],
            rk_sign * torques[rk],
            rw_sign * torques[rw],
        )
        rotation = rotation_from_quaternion(observation.orientation)
        balance = self.balance.step(
            BalanceInput(
                hip_angles=(left.hip_angle, right.hip_angle),
                knee_angles=(left.knee_angle, right.knee_angle),
                hip_velocities=(left.hip_velocity, right.hip_velocity),
                knee_velocities=(left.knee_velocity, right.knee_velocity),
                wheel_angles=(lw_sign * positions[lw], rw_sign * positions[rw]),
                wheel_velocities=(lw_sign * velocities[lw], rw_sign * velocities[rw]),
                rotation=rotation,
                angular_velocity=observation.angular_velocity,
                linear_acceleration=observation.linear_acceleration,
                speed_command=observation.speed_command,
                yaw_rate_command=observation.yaw_rate_command,
            ),
            dt,
        )
        airborne = self.airborne.airborne  # the verdict of the last step
        if airborne:
            balance = hanging_torques(
                self.parameters.airborne,
                self.balance.leg,
                (left, right),
                (lw_sign * velocities[lw], rw_sign * velocities[rw]),
                self.balance.split_gains,
                balance,
            )
        r20, r21, r22 = rotation[6], rotation[7], rotation[8]
        a_x, a_y, a_z = observation.linear_acceleration
        imu = ImuReading(r20 * a_x + r21 * a_y + r22 * a_z, r20, r22)
        nominal = observation.leg_length_command
        offsets = balance.leg_length_offset
        if observation.speed_command != 0.0 or observation.yaw_rate_command != 0.0:
            self._standing = False
        height = self.stabilizer.step(
            HeadStabilizerObservation(
                (left, right),
                imu,
                nominal,
                leg_length_offset=offsets,
                airborne=airborne,
                standing=self._standing,
            ),
            dt,
        )
        if self.airborne.update(height.force_on_ground, dt) == "touchdown":
            self.balance.reset(keep_speed=True)
        hip_torque, knee_torque, wheel_torque = (
            height.hip_torque,
            height.knee_torque,
            balance.wheel_torque,
        )
        output = [0.0] * self._size
        output[lh] = lh_sign * (hip_torque[0] + balance.hip_torque[0])
        output[rh] = rh_sign * (hip_torque[1] + balance.hip_torque[1])
        output[lk] = lk_sign * knee_torque[0]
        output[rk] = rk_sign * knee_torque[1]
        output[lw] = lw_sign * wheel_torque[0]
        output[rw] = rw_sign * wheel_torque[1]
        on_left, on_right = height.on_ground
        return Command(
            self._motors.clip(tuple(output), velocities),
            (
                balance.lean,
                balance.speed,
                nominal + offsets[0],
                nominal + offsets[1],
                *height.leg_length_reference,
                *height.contact_force_z,
                *height.support_force_z,
                1.0 if on_left else 0.0,
                1.0 if on_right else 0.0,
                *height.normal_force_z,
                1.0 if airborne else 0.0,
                height.stiff_blend,
                balance.push_torque,
                balance.refusal,
                balance.resistance_torque,
            ),
        )
