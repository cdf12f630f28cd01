"""The robot's forward speed over the ground, from wheel odometry and the IMU, slip-aware.

Wheel odometry gives the axle's speed while the wheels roll without slipping;
a wheel that spins (unloaded at an edge, or on the edge of a curb it cannot
climb) reads a speed the robot does not have. The IMU's accelerometer gives
the true acceleration but drifts when integrated. A complementary filter
takes each where it is good, for the speed v_hat of one point (the IMU's):

    v_hat' = a + (v_odo - v_hat) / tau,

with a the point's forward acceleration (the accelerometer in the world's
horizontal plane, gravity removed by the IMU's orientation) and v_odo its
speed from the wheels' odometry and the legs' kinematics. Odometry's pull
(time constant ``time_constant``) removes the drift; a fast change of v_odo
that the accelerometer does not see is the wheels', not the robot's.

The wheels **slip** while they read ``slip_speed`` or more off the estimate:
the filter then stops trusting them (it integrates a alone) until they agree
within half of it again, or for ``max_slip_time`` at most (past which the
disagreement is the accelerometer's drift and odometry is taken again).
"""

from dataclasses import dataclass

from ..validation import require_positive


@dataclass(frozen=True)
class GroundSpeedParameters:
    """The filter's time constant and slip thresholds (``controller.balance.ground_speed.*``)."""

    time_constant: float = 0.2  # [s] tau: odometry's pull on the estimate
    slip_speed: float = 0.5  # [m/s] the wheels' odometry this far off: they slip
    max_slip_time: float = 1.0  # [s] the longest the filter runs on the accelerometer alone

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            require_positive(name, value)


class GroundSpeed:
    """reset() and step(odometry_speed, acceleration, dt) -> speed [m/s].

    See the module doc.
    """

    def __init__(self, params: GroundSpeedParameters | None = None) -> None:
        self.parameters = params or GroundSpeedParameters()
        self.reset()

    def reset(self) -> None:
        """No estimate yet: the next step starts from odometry."""
        self.speed: float | None = None  # [m/s] v_hat
        self.slipping = False  # the wheels read off the estimate (see the module doc)
        self._slip_time = 0.0  # [s] in the present slip
        self._slip = 0.0  # [m/s] v_odo - v_hat at the last step

    @property
    def slip(self) -> float:
        """[m/s] the wheels' odometry minus the estimate at the last step (0 before it)."""
        return self._slip

    def step(self, odometry_speed: float, acceleration: float, dt: float) -> float:
        """One period of ``dt`` [s].

        Args:
            odometry_speed: v_odo [m/s], the point's forward speed from the wheels.
            acceleration: a [m/s^2], the point's forward acceleration from the IMU.
            dt: the period [s].

        Returns:
            The estimate v_hat [m/s] after this step.
        """
        params = self.parameters
        speed = self.speed
        if speed is None:
            self.speed, self._slip = odometry_speed, 0.0
            return odometry_speed
        speed += acceleration * dt
        slip = odometry_speed - speed
        magnitude = abs(slip)
        if self.slipping:
            self._slip_time += dt
            self.slipping = magnitude > 0.5 * params.slip_speed
            if self._slip_time >= params.max_slip_time:  # the accelerometer's drift
                self.slipping, speed = False, odometry_speed
        else:
            self.slipping = magnitude > params.slip_speed
            self._slip_time = 0.0
        if not self.slipping:
            speed += min(dt / params.time_constant, 1.0) * (odometry_speed - speed)
        self.speed, self._slip = speed, slip
        return speed
