"""DIABLO's balance: LQR on the wheeled inverted pendulum, plus pitch, yaw, split, roll.

After DIABLO's own controller (the paper's reference [liu2024]):

- **LQR** (wheel torque, both wheels): state [x - x_ref, theta - theta_ref,
  xd - v_ref, thetad] of ``wheeled_inverted_pendulum``, the gain scheduled
  over leg length (linear interpolation on a grid of balanced stances).
  Weights by Bryson's rule: the largest acceptable excursion of each state
  and of the torque. The reference follows the speed command: its
  acceleration a_ref (the command's change per period) asks for the lean
  and torque that hold it in the linear model, A[2:, 1] theta_ref +
  B[2:] tau_ref = (a_ref, 0), the lean clipped to ``max_lean``, so the
  robot leans into a speed change instead of lagging until the position
  error builds it.
- **Push** (wheels, common mode): where the wheels stop behind their
  reference (a curb, a ramp's foot), integral action that climbs it or
  refuses it (``curb_push``); once free, it lets go down to the torque the
  ground still resists with (a grade: ``estimation.ground_resistance``), not
  below. On open ground the LQR alone.
- **Body pitch** (hips, common mode): PD holding the body level, with the
  body's gravity torque as feedforward. The gains place the body's pitch mode
  (its inertia about the hip axis, from the model) at ``pitch_bandwidth``.
- **Split** (hips, differential): PD keeping both hip angles together, its
  mode (a leg's inertia about the hip at the nominal length) at
  ``split_bandwidth``.
- **Yaw** (wheels, differential): PD on heading and yaw rate, its mode at
  ``yaw_bandwidth``. A differential torque Y (+Y/2 right, -Y/2 left) turns
  the robot through the ground forces, (b / r) Y = I_eff psi'', with b the
  half track, r the wheel radius and I_eff = I_z + 2 J (b / r)^2 the
  robot's centroidal yaw inertia plus its wheels' spin inertia J (from the
  model at the nominal stance): k_psi = (r / b) I_eff w^2, k_r = (r / b)
  I_eff 2 zeta w. Strong enough that a curb under one wheel, which stalls
  it, does not turn the robot off its course.
- **Roll** (leg lengths, differential): a leg-length offset that levels the
  body, ``roll_gain`` times the geometric correction (track / 2) sin(roll).
- **Speed** (what the LQR and the push read): the wheels' odometry, or while
  they slip the IMU's (``estimation.ground_speed``: the accelerometer beside the
  odometry), so a wheel that spins free at an edge is not taken for the robot's
  speed; the odometry's run ahead in a slip is taken off the position.

A NaN or infinite input holds the last output. Inputs are the robot's own
sensors: joint encoders (the paper's angle convention for hips and knees,
the URDF's for wheels), the IMU orientation, gyro and accelerometer. The lean theta is the
angle of the line from the axle to the
carried mass's CoM; that CoM's place in the body frame follows the legs'
measured angles (``carried_com``: a heavy leg's swing moves it), the axle
from the planar leg model.
"""

import math
from dataclasses import dataclass, field, replace

import numpy as np
import pinocchio as pin

from ..estimation.ground_resistance import GroundResistance, GroundResistanceParameters
from ..estimation.ground_speed import GroundSpeed, GroundSpeedParameters
from ..model.carried_com import CarriedCom
from ..model.orientation import Rotation
from ..model.planar_leg import PlanarLeg
from ..model.robot_model import RobotModel
from ..model.static_stance import balanced_stance
from ..model.wheeled_inverted_pendulum import pendulum_parameters
from ..validation import require_positive
from . import design_rules
from .curb_push import REFUSALS, CurbPush, PushParameters, blocked_gains, blocked_torque
from .lqr import lqr_gain


@dataclass(frozen=True)
class BalanceParameters:
    """Design choices of the balance controller (ours; DIABLO's gains are not public)."""

    max_position_error: float = 0.2  # [m] Bryson weight of x - x_ref
    max_lean: float = 0.1  # [rad] Bryson weight of theta
    max_speed_error: float = 0.3  # [m/s] Bryson weight of xd - v_ref
    max_lean_rate: float = 1.0  # [rad/s] Bryson weight of thetad
    max_wheel_torque: float = 20.0  # [N m] Bryson weight of the total wheel torque
    position_error_limit: float = 0.3  # [m] |x - x_ref| is clipped to this
    pitch_bandwidth: float = 30.0  # [rad/s]
    pitch_damping_ratio: float = 0.7  # [-]
    split_bandwidth: float = 20.0  # [rad/s]
    split_damping_ratio: float = 0.7  # [-]
    yaw_bandwidth: float = 8.0  # [rad/s]
    yaw_damping_ratio: float = 0.7  # [-]
    roll_gain: float = 1.0  # [-]
    schedule_step: float = 0.01  # [m] leg-length grid of the LQR schedule
    push: PushParameters = field(default_factory=PushParameters)  # through obstacles
    # what the ground still resists with once the push is free (a grade): ground_resistance
    resistance: GroundResistanceParameters = field(default_factory=GroundResistanceParameters)
    # the speed the LQR and the push read: odometry, or the IMU's while the wheels slip
    ground_speed: GroundSpeedParameters = field(default_factory=GroundSpeedParameters)

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if name not in ("push", "resistance", "ground_speed"):
                require_positive(name, value)

    @classmethod
    def for_robot(cls, robot: RobotModel) -> "BalanceParameters":
        """The defaults for ``robot`` (:mod:`~wbr_dyn.control.design_rules`).

        The largest wheel torque its wheels' effort limit, position and speed errors scaled.
        """
        scale = design_rules.length_scale(robot)
        root = math.sqrt(scale)  # a speed's scale: a length over sqrt(scale) of the time
        written, push, ground = cls(), PushParameters(), GroundSpeedParameters()
        return cls(
            max_position_error=written.max_position_error * scale,
            max_speed_error=written.max_speed_error * root,
            max_wheel_torque=robot.parameters.wheel_effort_limit,
            position_error_limit=written.position_error_limit * scale,
            push=replace(
                push,
                threshold=push.threshold * scale,
                lag_threshold=push.lag_threshold * scale,
                stopped_speed=push.stopped_speed * root,
                slip_speed=push.slip_speed * root,
                blocked_frequency=push.blocked_frequency / root,
                rate=design_rules.push_rate(robot),
                max_torque=design_rules.PUSH_TORQUE_SHARE * design_rules.wheel_torque(robot),
            ),
            ground_speed=replace(ground, slip_speed=ground.slip_speed * root),
        )


@dataclass(slots=True)
class BalanceInput:
    """What the balance controller reads at one step."""

    hip_angles: tuple[float, float]  # q1 [rad], paper convention, (left, right)
    knee_angles: tuple[float, float]  # q2 [rad]
    hip_velocities: tuple[float, float]  # [rad/s]
    knee_velocities: tuple[float, float]  # [rad/s]
    wheel_angles: tuple[float, float]  # [rad] positive forward (the wheel sign applied)
    wheel_velocities: tuple[float, float]  # [rad/s]
    rotation: Rotation  # body to world, row-major (from the IMU's orientation)
    angular_velocity: tuple[float, float, float]  # [rad/s] gyro, body frame
    linear_acceleration: tuple[float, float, float]  # [m/s^2] accelerometer, body, +g up at rest
    speed_command: float = 0.0  # [m/s]
    yaw_rate_command: float = 0.0  # [rad/s]


@dataclass(slots=True)
class BalanceOutput:
    """Torques [N m] and leg-length offsets [m], (left, right)."""

    hip_torque: tuple[float, float]
    wheel_torque: tuple[float, float]
    leg_length_offset: tuple[float, float]
    lean: float  # [rad] theta, for logs
    pitch: float  # [rad] body pitch about +y
    speed: float  # [m/s] the axle's, as the LQR read it (odometry, the IMU's in a slip)
    lean_rate: float = 0.0  # [rad/s] thetad
    push_torque: float = 0.0  # [N m] tau_p of the push (curb_push), both wheels
    resistance_torque: float = 0.0  # [N m] r D_hat (estimation.ground_resistance)
    refusal: float = 0.0  # the push's refusal (curb_push.REFUSALS), 0 while it has not
    position: float = 0.0  # [m] the axle's travel: r times the wheels' ground angle, less slip
    speed_command: float = 0.0  # [m/s] the one the LQR follows (ramped down while held back)


class GainSchedule:
    """LQR gains and the acceleration feedforward on a uniform leg-length grid."""

    def __init__(self, robot: RobotModel, params: BalanceParameters) -> None:
        shortest, longest = robot.leg_length_range()
        count = max(2, math.ceil((longest - shortest) / params.schedule_step) + 1)
        self.lengths = np.linspace(shortest, longest, count)
        weights = np.diag(
            [
                params.max_position_error**-2,
                params.max_lean**-2,
                params.max_speed_error**-2,
                params.max_lean_rate**-2,
            ]
        )
        effort = np.array([[params.max_wheel_torque**-2]])
        gains, feedforwards, gravity_torques = [], [], []
        for length in self.lengths:
            pendulum = pendulum_parameters(robot, float(length))
            a, b = pendulum.linear_model()
            gravity_torques.append(pendulum.pendulum_mass * pendulum.gravity * pendulum.com_height)
            gains.append(lqr_gain(a, b, weights, effort)[0])
            steady = np.array([[a[2, 1], b[2, 0]], [a[3, 1], b[3, 0]]])
            feedforwards.append(np.linalg.solve(steady, [1.0, 0.0]))
        self.gains = np.array(gains)  # (n, 4)
        # (theta_ref [rad], tau_ref [N m]) per unit of the reference's acceleration
        self.feedforwards = np.array(feedforwards)  # (n, 2)
        self.gravity_torques = np.array(gravity_torques)  # M g l [N m], (n,)
        self._first = float(self.lengths[0])
        self._step = float(self.lengths[1] - self.lengths[0])
        self._last_index = len(self.lengths) - 2
        # Plain floats for the per-step interpolation.
        self._rows = [
            tuple(map(float, (*g, *w, m)))
            for g, w, m in zip(self.gains, self.feedforwards, self.gravity_torques, strict=True)
        ]

    def at(self, leg_length: float) -> tuple[tuple[float, ...], tuple[float, float], float]:
        """The gains at ``leg_length`` [m], interpolated and clamped to the grid.

        Returns:
            (K, (theta_ref [rad], tau_ref [N m]) per m/s^2, M g l [N m]).
        """
        u = (leg_length - self._first) / self._step
        index = min(max(int(u), 0), self._last_index)
        f = min(max(u - index, 0.0), 1.0)
        a0, a1, a2, a3, al, at, am = self._rows[index]
        b0, b1, b2, b3, bl, bt, bm = self._rows[index + 1]
        return (
            (a0 + f * (b0 - a0), a1 + f * (b1 - a1), a2 + f * (b2 - a2), a3 + f * (b3 - a3)),
            (al + f * (bl - al), at + f * (bt - at)),
            am + f * (bm - am),
        )


class BalanceController:
    """The balance channels of DIABLO's controller; see the module doc."""

    def __init__(self, robot: RobotModel, params: BalanceParameters | None = None) -> None:
        self.parameters = params = params or BalanceParameters()
        self.leg: PlanarLeg = robot.planar_leg
        self.schedule = GainSchedule(robot, params)
        self.carried_com = CarriedCom(robot)
        model = robot.model
        body = model.inertias[1]
        hips = robot.hips_in_body()
        self._body_mass = float(body.mass)
        # The body's CoM from the hips' axis, about which the hips hold it.
        self._body_com = (float(body.lever[0] - hips[0]), float(body.lever[2] - hips[2]))
        imu = model.frames[robot.imu_frame_id].placement.translation  # fixed to the body
        self._imu = (float(imu[0] - hips[0]), float(imu[2] - hips[2]))  # from the hips
        self.ground_speed = GroundSpeed(params.ground_speed)
        self._gravity = robot.parameters.gravity
        self._wheel_radius = robot.parameters.wheel_radius
        self._half_track = robot.parameters.half_track
        self.push = CurbPush(params.push, robot.parameters.weight, self._wheel_radius)
        rolling_mass = (
            robot.parameters.total_mass
            + 2.0 * robot.parameters.wheel_axial_inertia / self._wheel_radius**2
        )
        self.resistance = GroundResistance(params.resistance, rolling_mass, self._wheel_radius)
        nominal = pendulum_parameters(robot, robot.nominal_leg_length())
        inertia = (
            nominal.pendulum_mass * nominal.com_height**2 + nominal.pendulum_inertia
        )  # [kg m^2] about the axle
        self._blocked_inertia = inertia
        c_x, c_z = self._body_com
        pitch_inertia = float(body.inertia[1, 1] + body.mass * (c_x * c_x + c_z * c_z))
        w, zeta = params.pitch_bandwidth, params.pitch_damping_ratio
        self.pitch_gains = (0.5 * pitch_inertia * w * w, pitch_inertia * zeta * w)  # per leg
        middle = 0.5 * (self.schedule.lengths[0] + self.schedule.lengths[-1])  # [m]
        leg_inertia = _leg_inertia_about_hip(robot, middle)
        w, zeta = params.split_bandwidth, params.split_damping_ratio
        self.split_gains = (0.5 * leg_inertia * w * w, leg_inertia * zeta * w)
        ratio = self._wheel_radius / self._half_track
        yaw_inertia = (
            _yaw_inertia(robot, middle) + 2.0 * robot.parameters.wheel_axial_inertia / ratio**2
        )
        w, zeta = params.yaw_bandwidth, params.yaw_damping_ratio
        self.yaw_gains = (ratio * yaw_inertia * w * w, ratio * yaw_inertia * 2.0 * zeta * w)
        self.reset()

    def reset(self, keep_speed: bool = False) -> None:
        """Forget the odometry origin, the references and the last output.

        And the ground-speed estimate unless ``keep_speed`` (a touchdown: ``airborne``).
        """
        self.last_output = BalanceOutput((0.0, 0.0), (0.0, 0.0), (0.0, 0.0), 0.0, 0.0, 0.0)
        self._x_origin: float | None = None
        self.position_reference = 0.0  # [m]
        self.heading_reference = 0.0  # [rad] set at the first step
        self._speed_command: float | None = None  # [m/s] the last period's
        self._followed_command = 0.0  # [m/s] the command the LQR follows
        self._catching_up = False  # ramping back to the operator's after a wait
        self._slip_distance = 0.0  # [m] the odometry's run ahead of the robot in slips
        self.push.reset()
        self.resistance.reset()
        if not keep_speed:
            self.ground_speed.reset()

    def step(self, sensed: BalanceInput, dt: float) -> BalanceOutput:
        """One control period of ``dt`` [s]."""
        require_positive("dt", dt)
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = sensed.rotation
        pitch = math.atan2(-r20, r22)
        roll = math.atan2(r21, r22)
        heading = math.atan2(r10, r00)
        gyro_x, gyro_y, gyro_z = sensed.angular_velocity
        pitch_rate = gyro_y
        yaw_rate = r20 * gyro_x + r21 * gyro_y + r22 * gyro_z
        left_q1, right_q1 = sensed.hip_angles
        left_q2, right_q2 = sensed.knee_angles
        left_dq1, right_dq1 = sensed.hip_velocities
        left_dq2, right_dq2 = sensed.knee_velocities
        left_wheel, right_wheel = sensed.wheel_angles
        left_spin, right_spin = sensed.wheel_velocities
        # One isfinite on the sum: NaN and inf propagate through addition.
        if not math.isfinite(
            pitch
            + roll
            + heading
            + yaw_rate
            + left_q1
            + right_q1
            + left_q2
            + right_q2
            + left_dq1
            + right_dq1
            + left_dq2
            + right_dq2
            + left_wheel
            + right_wheel
            + left_spin
            + right_spin
        ):
            return self.last_output  # a bad sample: hold the last command
        # The axle midpoint in {O}: each wheel at (x, z) = (j21, -j11) of its leg.
        leg = self.leg
        a11, a12, a21, a22 = leg.jacobian(left_q1, left_q2)
        b11, b12, b21, b22 = leg.jacobian(right_q1, right_q2)
        axle_x = 0.5 * (a21 + b21)
        axle_z = -0.5 * (a11 + b11)
        axle_vx = 0.5 * (a11 * left_dq1 + a12 * left_dq2 + b11 * right_dq1 + b12 * right_dq2)
        axle_vz = 0.5 * (a21 * left_dq1 + a22 * left_dq2 + b21 * right_dq1 + b22 * right_dq2)
        wheel_angle = 0.5 * (
            left_wheel + right_wheel + 2.0 * pitch - left_q1 - left_q2 - right_q1 - right_q2
        )
        wheel_rate = 0.5 * (
            left_spin + right_spin + 2.0 * pitch_rate - left_dq1 - left_dq2 - right_dq1 - right_dq2
        )
        leg_length = math.hypot(axle_x, axle_z)
        gains, (lean_per_acceleration, torque_per_acceleration), gravity_torque = self.schedule.at(
            leg_length
        )
        com_x, com_z, com_vx, com_vz = self.carried_com.from_jacobians(
            (a11, a12, a21, a22), (b11, b12, b21, b22), left_dq1, left_dq2, right_dq1, right_dq2
        )
        d_x, d_z = com_x - axle_x, com_z - axle_z
        lean = pitch + math.atan2(d_x, d_z)
        lean_rate = pitch_rate + ((com_vx - axle_vx) * d_z - d_x * (com_vz - axle_vz)) / (
            d_x * d_x + d_z * d_z
        )
        params = self.parameters
        odometry_speed = self._wheel_radius * wheel_rate
        speed = self._ground_speed(
            odometry_speed,
            (axle_x, axle_z, axle_vx, axle_vz),
            pitch,
            pitch_rate,
            (r00, r01, r02, r10, r11, r12),
            sensed.linear_acceleration,
            dt,
        )
        self._slip_distance += (odometry_speed - speed) * dt
        position = self._wheel_radius * wheel_angle - self._slip_distance
        if self._x_origin is None:
            self._x_origin = position
            self.heading_reference = heading
        push = self.push
        command = sensed.speed_command
        direction = float((command > 0.0) - (command < 0.0))
        error = position - self._x_origin - self.position_reference
        held = push.held(error, speed, direction)
        push.off_pace(error, speed, command)
        # Held back, the reference waits at the obstacle and the push climbs it; refused,
        # the robot stops. Either brings the command down to zero, and a release back up
        # to the operator's, at the push's stop_deceleration.
        push.slipped(self.ground_speed.slip, direction, dt)
        waiting = held or bool(push.refused)
        speed_command = self._followed(command, waiting, params.push.stop_deceleration * dt)
        if not held:
            self.position_reference += speed_command * dt
        error = position - self._x_origin - self.position_reference
        limit = params.position_error_limit
        error = min(max(error, -limit), limit)
        if push.refused:  # and let go of the error the obstacle held back
            error *= max(1.0 - dt / params.push.decay_time, 0.0)
        self.position_reference = position - self._x_origin - error
        previous = self._speed_command
        acceleration = 0.0 if previous is None else (speed_command - previous) / dt
        self._speed_command = speed_command
        lean_reference = lean_per_acceleration * acceleration
        max_lean = params.max_lean
        if abs(lean_reference) > max_lean:
            acceleration *= max_lean / abs(lean_reference)
            lean_reference = math.copysign(max_lean, lean_reference)
        applied_torque = sum(self.last_output.wheel_torque)
        needed = self.resistance.step(
            applied_torque, speed, lean_rate, gravity_torque / self._gravity, dt
        )
        push_torque, push_lean = push.step(
            held, direction, gravity_torque, (applied_torque, lean), needed, dt
        )
        lean_reference += push_lean
        k_x, k_lean, k_speed, k_rate = gains
        total = (
            push_torque
            + torque_per_acceleration * acceleration
            - (
                k_x * error
                + k_lean * (lean - lean_reference)
                + k_speed * (speed - speed_command)
                + k_rate * lean_rate
            )
        )
        if push.blocked:  # against the obstacle: hold the lean, read no wheel speed
            total = blocked_torque(
                push_torque,
                push_lean,
                lean,
                lean_rate,
                blocked_gains(
                    gravity_torque,
                    self._blocked_inertia,
                    params.push.blocked_frequency,
                    params.push.blocked_damping_ratio,
                ),
            )
        self.heading_reference += sensed.yaw_rate_command * dt
        heading_error = math.remainder(self.heading_reference - heading, math.tau)
        k_yaw, k_yaw_rate = self.yaw_gains
        yaw = k_yaw * heading_error + k_yaw_rate * (sensed.yaw_rate_command - yaw_rate)
        # Hips: level the body (common mode) and keep the legs together (split).
        c_x, c_z = self._body_com
        feedforward = (
            -0.5 * self._body_mass * self._gravity * (math.cos(pitch) * c_x + math.sin(pitch) * c_z)
        )
        kp, kd = self.pitch_gains
        common = feedforward - kp * pitch - kd * pitch_rate
        split = left_q1 - right_q1
        split_rate = left_dq1 - right_dq1
        ks, ds = self.split_gains
        differential = -ks * split - ds * split_rate
        offset = params.roll_gain * self._half_track * math.sin(roll)
        self.last_output = BalanceOutput(
            hip_torque=(common + differential, common - differential),
            wheel_torque=(0.5 * total - 0.5 * yaw, 0.5 * total + 0.5 * yaw),
            leg_length_offset=(-offset, offset),
            lean=lean,
            pitch=pitch,
            speed=speed,
            position=position,
            speed_command=speed_command,
            lean_rate=lean_rate,
            push_torque=push_torque,
            resistance_torque=needed,
            refusal=REFUSALS.get(push.refused, 0.0),
        )
        return self.last_output

    def _ground_speed(
        self,
        odometry_speed: float,
        axle: tuple[float, float, float, float],
        pitch: float,
        pitch_rate: float,
        rotation_rows: tuple[float, float, float, float, float, float],
        specific_force: tuple[float, float, float],
        dt: float,
    ) -> float:
        """[m/s] the axle's forward speed.

        ``odometry_speed``, or while the wheels slip the IMU's
        (:mod:`~wbr_dyn.estimation.ground_speed`), at the IMU and moved to the axle by the legs'
        kinematics: with d the axle from the IMU in the body (x, z), its world-x rate is cos(theta)
        (d_x' + theta' d_z) + sin(theta) (d_z' - theta' d_x).

        Args:
            odometry_speed: r times the wheels' rolling rate [m/s].
            axle: the axle (x, z) [m] and its rate [m/s] from the hips, body frame.
            pitch: theta [rad].
            pitch_rate: theta' [rad/s].
            rotation_rows: the IMU's orientation's first two rows (body to world).
            specific_force: the accelerometer [m/s^2], body frame.
            dt: the period [s].
        """
        axle_x, axle_z, axle_vx, axle_vz = axle
        d_x, d_z = axle_x - self._imu[0], axle_z - self._imu[1]
        cos_pitch, sin_pitch = math.cos(pitch), math.sin(pitch)
        relative = cos_pitch * (axle_vx + pitch_rate * d_z) + sin_pitch * (
            axle_vz - pitch_rate * d_x
        )
        r00, r01, r02, r10, r11, r12 = rotation_rows
        f_x, f_y, f_z = specific_force
        heading = math.hypot(r00, r10)  # the body x axis's horizontal part
        forward = (
            r00 * (r00 * f_x + r01 * f_y + r02 * f_z) + r10 * (r10 * f_x + r11 * f_y + r12 * f_z)
        ) / heading  # gravity is vertical: the horizontal specific force is acceleration
        estimate = self.ground_speed.step(odometry_speed - relative, forward, dt)
        if not self.ground_speed.slipping:
            return odometry_speed
        return estimate + relative

    def _followed(self, command: float, waiting: bool, change: float) -> float:
        """[m/s] the speed command the LQR follows.

        The operator's ``command``, or, while ``waiting`` and until caught up again after it, a ramp
        of ``change`` [m/s] a period towards zero and back.
        """
        followed = self._followed_command
        if waiting or self._catching_up:
            target = 0.0 if waiting else command
            step = min(max(target - followed, -change), change)
            followed += step
            self._catching_up = waiting or followed != command
        else:
            followed = command
        self._followed_command = followed
        return followed


def _yaw_inertia(robot: RobotModel, leg_length: float) -> float:
    """Centroidal yaw inertia [kg m^2] of the whole robot, standing balanced."""
    stance = balanced_stance(robot, leg_length)
    data = robot.model.createData()
    pin.ccrba(robot.model, data, stance.q, np.zeros(robot.model.nv))
    return float(data.Ig.inertia[2, 2])


def _leg_inertia_about_hip(robot: RobotModel, leg_length: float) -> float:
    """Pitch inertia [kg m^2] of one leg (thigh, shank, wheel) about its hip axis."""
    model, data = robot.model, robot.model.createData()
    q = pin.neutral(model)
    q1, q2 = robot.planar_leg.inverse_kinematics(leg_length, 0.0)
    robot.set_leg_configuration(q, "left", q1, q2)
    pin.forwardKinematics(model, data, q)
    leg = robot.legs["left"]
    total = pin.Inertia.Zero()
    for joint in (leg.hip_joint_id, leg.knee_joint_id, leg.wheel_joint_id):
        total += data.oMi[joint].act(model.inertias[joint])
    hip = data.oMi[leg.hip_joint_id].translation
    return _about_axis(total, hip)


def _about_axis(inertia: pin.Inertia, point: np.ndarray) -> float:
    """Inertia about the y axis through ``point`` [kg m^2]."""
    offset = inertia.lever - point
    return float(inertia.inertia[1, 1] + inertia.mass * (offset[0] ** 2 + offset[2] ** 2))
