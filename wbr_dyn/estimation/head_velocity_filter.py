"""The head's absolute vertical velocity from the IMU and the leg encoders.

No sensor measures it. A complementary filter with time constant tau: the
IMU's vertical specific force minus g through a leaky integrator,
v_hp' = (s_z - g) - v_hp / tau (high frequencies), plus the legs' vertical
rate (the head's velocity relative to the wheel axles, from the encoders and
the planar leg) through a first-order low-pass, v_lp' = (v_rel - v_lp) / tau
(low frequencies). The sum is

    v_hat = v_head - LP(v_axle),   LP = 1 / (tau s + 1),

the head's absolute velocity above 1 / (2 pi tau) Hz and its velocity
relative to the ground below. **Drift:** an accelerometer bias b gives a
bounded offset b tau, never a drift; slow terrain is not seen as head
motion. A larger tau reaches lower frequencies and takes a larger bias
offset. A non-finite sample leaves the part it would feed unchanged.
"""

import math

from ..model.planar_leg import PlanarLeg
from .readings import ImuReading, LegSensors


def relative_vertical_velocity(
    leg: PlanarLeg, legs: tuple[LegSensors, LegSensors], imu: ImuReading
) -> float:
    """[m/s] the head's vertical velocity relative to the wheel axles, both legs' mean.

    -(x_B . e_z v_x + z_B . e_z v_z) / 2 per leg, with (v_x, v_z) the axle's
    velocity in the body frame from the encoders and the planar leg; a leg
    with a non-finite sample adds nothing.
    """
    relative = 0.0
    for sensors in legs:
        q1, q2 = sensors.hip_angle, sensors.knee_angle
        if math.isfinite(q1 + q2 + sensors.hip_velocity + sensors.knee_velocity):
            v_x, v_z = leg.wheel_velocity(q1, q2, sensors.hip_velocity, sensors.knee_velocity)
            relative -= 0.5 * (imu.body_x_axis_z * v_x + imu.body_z_axis_z * v_z)
    return relative


class HeadVelocityFilter:
    """reset() and update(legs, imu, dt) -> v_hat [m/s]."""

    __slots__ = ("_gravity", "_high", "_leg", "_low", "_tau", "velocity")

    def __init__(self, leg: PlanarLeg, time_constant: float, gravity: float) -> None:
        self._leg = leg
        self._tau = time_constant  # [s]
        self._gravity = gravity  # [m/s^2]
        self.reset()

    def reset(self) -> None:
        """Head at rest."""
        self._high = 0.0  # [m/s] leaky integral of s_z - g
        self._low = 0.0  # [m/s] low-passed vertical leg rate
        self.velocity = 0.0  # [m/s] v_hat

    def update(
        self,
        legs: tuple[LegSensors, LegSensors],
        imu: ImuReading,
        dt: float,
        airborne: bool = False,
    ) -> float:
        """v_hat [m/s] after one sample of ``dt`` [s] of both legs and the IMU."""
        tau = self._tau
        specific = imu.vertical_specific_force
        if math.isfinite(specific):
            leak = 0.0 if airborne else self._high / tau
            self._high += dt * ((specific - self._gravity) - leak)
        if airborne:
            self.velocity = self._high + self._low
            return self.velocity
        relative = relative_vertical_velocity(self._leg, legs, imu)
        if math.isfinite(relative):
            self._low += dt / tau * (relative - self._low)
        self.velocity = self._high + self._low
        return self.velocity
