"""The ground's resistance to the wheels' rolling: a disturbance observer on the robot's momentum.

The first row of the balance's wheeled inverted pendulum
(``wheeled_inverted_pendulum``), with D the force the ground opposes to the
wheels' rolling beyond what their torque drives (a grade's weight W sin(alpha),
a curb's edge, drag; positive against forward motion):

    m_x xdd + M l thetadd = tau / r - D,   m_x = m_w + I_w / r^2 + M,

so D = tau / r - m_x xdd - M l thetadd. The observer filters this through a
first-order low-pass of time constant T, which needs no differentiated
signal: with y_f the low-pass of y, s / (T s + 1) y = (y - y_f) / T, so

    D_hat = (tau / r)_f - m_x (v - v_f) / T - M l (thetad - thetad_f) / T,

from the wheel torque tau the balance applied, the axle's speed v and the lean
rate thetad (backward Euler, as ``low_pass_filter``). At rest on a ramp of
angle alpha it settles at W sin(alpha); driving on flat ground at 0, whatever
the acceleration. :attr:`GroundResistance.torque` is r D_hat [N m], the torque
both wheels need to hold against it.
"""

from dataclasses import dataclass

from ..validation import require_positive


@dataclass(frozen=True)
class GroundResistanceParameters:
    """The observer's filter (``controller.balance.resistance.*``)."""

    time_constant: float = 0.2  # [s] T of the first-order low-pass

    def __post_init__(self) -> None:
        require_positive("time_constant", self.time_constant)


class GroundResistance:
    """reset() and step(torque, speed, lean_rate, coupling, dt) -> r D_hat [N m].

    See the module doc.
    """

    def __init__(
        self, params: GroundResistanceParameters, rolling_mass: float, wheel_radius: float
    ) -> None:
        """``rolling_mass``: m_x [kg] (module doc); ``wheel_radius``: r [m]."""
        require_positive("rolling_mass", rolling_mass)
        require_positive("wheel_radius", wheel_radius)
        self.parameters = params
        self._rolling_mass = rolling_mass
        self._wheel_radius = wheel_radius
        self.reset()

    def reset(self) -> None:
        """Forget the past: the next sample starts the filters (D_hat = 0, as at rest)."""
        self._force: float | None = None  # (tau / r)_f [N]
        self._speed = 0.0  # v_f [m/s]
        self._lean_rate = 0.0  # thetad_f [rad/s]
        self.torque = 0.0  # [N m] r D_hat

    def step(
        self, torque: float, speed: float, lean_rate: float, coupling: float, dt: float
    ) -> float:
        """One period of ``dt`` [s]: r D_hat [N m].

        Args:
            torque: tau [N m], both wheels' torque applied over the period.
            speed: v [m/s], the axle's forward speed.
            lean_rate: thetad [rad/s].
            coupling: M l [kg m] at the present leg length.
            dt: the period [s].
        """
        if self._force is None:  # the first sample starts the filters, D_hat = 0
            self._force, self._speed, self._lean_rate = 0.0, speed, lean_rate
            return self.torque
        force = torque / self._wheel_radius
        time_constant = self.parameters.time_constant
        alpha = dt / (time_constant + dt)
        self._force += alpha * (force - self._force)
        self._speed += alpha * (speed - self._speed)
        self._lean_rate += alpha * (lean_rate - self._lean_rate)
        resistance = (
            self._force
            - self._rolling_mass * (speed - self._speed) / time_constant
            - coupling * (lean_rate - self._lean_rate) / time_constant
        )
        self.torque = self._wheel_radius * resistance
        return self.torque
