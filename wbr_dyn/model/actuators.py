"""The robot's motors: limits in their own coordinates, and so on the serial joints.

Each motor is limited as DIABLO's own controller code limits its motors
(DDTRobot's ``diablo-sim-env``, ``webots_handler.cpp: setMotorTorqueConstraint``,
then ``webots_interface.cpp``'s cap): a torque-speed line that falls from the
peak torque at standstill to zero at the no-load speed omega_0 in the
direction the motor turns, the full peak against it (braking), then a
continuous cap on either side. For a motor turning at omega [rad/s]:

    high = clip(tau_peak (1 - omega / omega_0), 0, tau_peak)
    low  = clip(-tau_peak (1 + omega / omega_0), -tau_peak, 0)
    tau in [max(low, -tau_cont), min(high, tau_cont)].

The peak torque and the no-load speed are each joint's URDF ``effort`` and
``velocity`` limits (DIABLO's: 90 N m and 180 rpm for hips and knees, 20 N m
and 1000 rpm for the wheels); the continuous torques and whether the
torque-speed line applies are :class:`ActuatorParameters`, whose defaults
come from the robot description's ``[actuators]`` table
(``wbr_dyn.model.robot_description``; DIABLO's 53 and 10 N m in
``urdf/diablo.toml``). Without it, a joint's limit is its URDF effort at
every speed.

How the motors drive the serial joints depends on the leg. On DIABLO's
parallelogram the hip motor (DDT's j4) turns the hip housing, whose crank
stays parallel to link 2, the link that carries the wheel: the serial thigh
of ``urdf/diablo.urdf`` has the housing's orientation q1. The knee motor
(j1), carried by the housing, turns link 1, whose orientation is the serial
shank's q1 + q2, relative to it by q2. The wheel motor (j3) sits on link 2,
which turns with the thigh, not on the serial shank the URDF hangs the wheel
from (``wheel_stator = "thigh"``): its angle is the serial wheel angle plus
c q2, c = a_wheel . a_knee the two axes' dot product (-1 on DIABLO). By
virtual work (the motors' power tau_4 q1' + tau_1 q2' + tau_3 (qw' + c q2')
is the serial joints'):

    tau_hip = tau_4,  tau_knee = tau_1 + c tau_3,  tau_wheel = tau_3,

and the motors turn at (q1', q2', qw' + c q2'). The hip's limits are its
motor's; the knee's move with the wheel's torque: the limits are a
parallelogram in (tau_knee, tau_wheel). A serial leg, its wheel motor on the
shank (``wheel_stator = "shank"``, the default), has c = 0: every joint its
own motor's box. (Had the serial thigh been link 1, the hip and knee would
couple instead: tau_knee = tau_4 - tau_1.) :func:`serial_torques` and
:func:`motor_torques` are the map; ``tests/wbr_dyn/model/test_actuators.py`` checks it on a
closed-chain Pinocchio model of the leg.
"""

import math
from dataclasses import dataclass
from operator import le

import pinocchio as pin

from ..exceptions import ParameterError
from ..validation import require_nonnegative, require_positive
from .robot_description import joint_axis
from .robot_model import RobotModel


@dataclass(frozen=True)
class MotorLimits:
    """One motor.

    Peak torque [N m] at standstill, continuous torque [N m], no-load speed [rad/s] (infinite: no
    torque-speed line).
    """

    peak_torque: float
    continuous_torque: float
    no_load_speed: float = math.inf

    def __post_init__(self) -> None:
        require_positive("peak_torque", self.peak_torque)
        require_positive("continuous_torque", self.continuous_torque)
        if self.continuous_torque > self.peak_torque:
            raise ParameterError(
                f"continuous_torque must be at most the peak torque, {self.peak_torque!r} N m, "
                f"got {self.continuous_torque!r} N m"
            )
        if not (isinstance(self.no_load_speed, int | float) and self.no_load_speed > 0.0):
            raise ParameterError(
                f"no_load_speed must be > 0 rad/s (inf: no torque-speed line), "
                f"got {self.no_load_speed!r}"
            )

    def bounds(self, speed: float) -> tuple[float, float]:
        """(lowest, highest) torque [N m] at ``speed`` [rad/s] (see the module doc)."""
        return _bounds(self.peak_torque, self.continuous_torque, 1.0 / self.no_load_speed, speed)


WHEEL_STATORS = ("shank", "thigh")


@dataclass(frozen=True)
class ActuatorParameters:
    """The motors' settings beyond the URDF's limits (``actuators.*`` of a run)."""

    torque_speed: bool = False  # the torque falls to 0 at the URDF's velocity limit
    leg_continuous_torque: float = 0.0  # [N m] each hip and knee motor; 0: the URDF's effort
    wheel_continuous_torque: float = 0.0  # [N m] each wheel motor; 0: the URDF's effort
    # the link the wheel motor's housing turns with: "shank" (a serial leg), or "thigh"
    # (DIABLO's parallelogram: link 2, parallel to the hip housing)
    wheel_stator: str = "shank"

    def __post_init__(self) -> None:
        if not isinstance(self.torque_speed, bool):
            raise ParameterError(f"torque_speed must be true or false, got {self.torque_speed!r}")
        require_nonnegative("leg_continuous_torque", self.leg_continuous_torque)
        require_nonnegative("wheel_continuous_torque", self.wheel_continuous_torque)
        if self.wheel_stator not in WHEEL_STATORS:
            raise ParameterError(
                f"wheel_stator must be 'shank' or 'thigh', got {self.wheel_stator!r}"
            )

    @classmethod
    def of(cls, robot: RobotModel) -> "ActuatorParameters":
        """The robot's own, from its description's ``[actuators]`` table."""
        description = robot.description
        return cls(
            description.torque_speed,
            description.leg_continuous_torque,
            description.wheel_continuous_torque,
            description.wheel_stator,
        )


def wheel_couplings(robot: RobotModel, params: ActuatorParameters) -> dict[str, float]:
    """Per side, c of the module doc.

    The wheel and knee axes' dot product when the wheel motor turns with the thigh, 0 when with the
    shank.
    """
    if params.wheel_stator == "shank":
        return {side: 0.0 for side in robot.legs}
    model = robot.model
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    couplings = {}
    for side, leg in robot.legs.items():
        knee = joint_axis(model, data, model.getJointId(robot.description.legs[side].knee))
        wheel = joint_axis(model, data, leg.wheel_joint_id)
        couplings[side] = float(round(float(knee @ wheel), 12))
    return couplings


def serial_torques(
    motors: tuple[float, float, float], coupling: float
) -> tuple[float, float, float]:
    """(tau_hip, tau_knee, tau_wheel) [N m] of one leg's motors (tau_4, tau_1, tau_3)."""
    hip, knee, wheel = motors
    return hip, knee + coupling * wheel, wheel


def motor_torques(
    serial: tuple[float, float, float], coupling: float
) -> tuple[float, float, float]:
    """(tau_4, tau_1, tau_3) [N m] that give one leg's serial joint torques."""
    hip, knee, wheel = serial
    return hip, knee - coupling * wheel, wheel


def motor_limits(robot: RobotModel, params: ActuatorParameters) -> tuple[MotorLimits, ...]:
    """Each actuated joint's motor, in the robot's joint order.

    Peak torque the URDF's effort, no-load speed its velocity limit (with ``torque_speed``),
    continuous torque ``params``' for its kind (0: the effort).
    """
    model = robot.model
    wheels = {model.names[leg.wheel_joint_id] for leg in robot.legs.values()}
    motors = []
    for name in robot.joint_names():
        index = model.joints[model.getJointId(name)].idx_v
        effort = float(model.effortLimit[index])
        speed = float(model.velocityLimit[index]) if params.torque_speed else math.inf
        cap = params.wheel_continuous_torque if name in wheels else params.leg_continuous_torque
        motors.append(MotorLimits(effort, min(cap, effort) if cap > 0.0 else effort, speed))
    return tuple(motors)


class ActuatorModel:
    """Every actuated joint's motor, in the robot's joint order, and each leg's coupling.

    :meth:`clip` is the step's: the serial torques the motors can give.
    """

    __slots__ = ("_legs", "_limits", "_safe_speeds", "_safe_torques", "motors")

    def __init__(
        self,
        motors: tuple[MotorLimits, ...],
        legs: tuple[tuple[int, int, float], ...] = (),
    ) -> None:
        """``motors``.

        One per actuated joint (:func:`motor_limits` gives a robot's); ``legs``: per leg (knee
        index, wheel index, coupling c) of the coupled ones (:func:`actuator_model` gives a
        robot's).
        """
        if not motors:
            raise ParameterError("an actuator model needs at least one motor")
        self.motors = motors
        self._legs = tuple(leg for leg in legs if leg[2] != 0.0)
        self._limits = [(m.peak_torque, m.continuous_torque, 1.0 / m.no_load_speed) for m in motors]
        # The step's fast path: with every joint's |torque| and |speed| within these, no
        # motor limits: each motor below half its no-load speed gives min(cap, peak / 2).
        # A coupled knee leaves its wheel's share of its motor's torque; a coupled
        # wheel's motor also turns at the knee's speed.
        torques = [min(m.continuous_torque, 0.5 * m.peak_torque) for m in motors]
        speeds = [0.5 * m.no_load_speed for m in motors]
        for knee, wheel, _ in self._legs:
            torques[knee] = max(torques[knee] - torques[wheel], 0.0)
            speeds[wheel] = max(speeds[wheel] - speeds[knee], 0.0)
        self._safe_torques = tuple(torques)  # [N m]
        self._safe_speeds = tuple(speeds)  # [rad/s]

    def clip(self, torques: tuple[float, ...], speeds: tuple[float, ...]) -> tuple[float, ...]:
        """The serial ``torques`` [N m] the motors give at the joints' ``speeds`` [rad/s].

        Each leg's wheel motor first, then its knee motor asked for the knee's torque
        less the wheel's share (module doc).
        """
        if all(map(le, map(abs, torques), self._safe_torques)) and all(
            map(le, map(abs, speeds), self._safe_speeds)
        ):
            return torques
        speed = list(speeds)
        for knee, wheel, coupling in self._legs:
            speed[wheel] += coupling * speeds[knee]  # the wheel motor turns with link 2
        clipped = [
            _within(torque, limits, omega)
            for torque, omega, limits in zip(torques, speed, self._limits, strict=True)
        ]
        for knee, wheel, coupling in self._legs:
            # the knee motor gives tau_1 = tau_knee - c tau_wheel, with the wheel's clipped
            # torque; the knee gets what it gives plus c times what the wheel gives
            motor = motor_torques((0.0, torques[knee], clipped[wheel]), coupling)[1]
            clipped[knee] = _within(motor, self._limits[knee], speed[knee])
            clipped[knee] = serial_torques((0.0, clipped[knee], clipped[wheel]), coupling)[1]
        return tuple(clipped)


def _bounds(peak: float, cap: float, inverse: float, omega: float) -> tuple[float, float]:
    """(low, high) [N m] of the module doc.

    Peak and continuous torque, 1 / no-load speed, the motor's speed.
    """
    ratio = omega * inverse
    high = min(max(peak * (1.0 - ratio), 0.0), peak, cap)
    low = max(min(-peak * (1.0 + ratio), 0.0), -peak, -cap)
    return low, high


def _within(torque: float, limits: tuple[float, float, float], omega: float) -> float:
    """``torque`` [N m] clipped to the bounds of a motor's (peak, cap, 1 / no-load speed)."""
    low, high = _bounds(*limits, omega)
    return low if torque < low else high if torque > high else torque


def actuator_model(robot: RobotModel, params: ActuatorParameters) -> ActuatorModel:
    """The robot's motors with ``params``, and its legs' wheel couplings."""
    couplings = wheel_couplings(robot, params)
    names = robot.joint_names()
    legs = tuple(
        (
            names.index(robot.description.legs[side].knee),
            names.index(robot.description.legs[side].wheel),
            couplings[side],
        )
        for side in robot.legs
    )
    return ActuatorModel(motor_limits(robot, params), legs)
