"""The vertical velocity of the wheels' path, from the IMU and the leg encoders.

The wheels' path w (the axles' height) rises and falls with the terrain;
no sensor measures it. The head's vertical velocity minus its velocity
relative to the axles is the axles' velocity, v_w = v_head - v_rel. As in
:class:`~wbr_dyn.estimation.head_velocity_filter.HeadVelocityFilter`, the
head's part comes from the IMU's vertical specific force through a leaky
integrator and the relative part from the encoders, complemented below
1 / (2 pi tau); a second washout with the same tau follows:

    V_hat = E(s) v_w,   E = (tau s / (tau s + 1))^2.

**Bias and drift:** an accelerometer bias b enters as b tau / (tau s + 1)
after the first washout and the second takes it out, so V_hat has no
offset from it, and neither has a filter of V_hat with a bounded DC gain.
The bias is also estimated while the robot stands (:meth:`calibrate`) and
subtracted, which keeps the washouts' transient small too; what is left of
it (the calibration's error delta b) still moves the legs by about
delta b tau^2 over a washout's time, which limits how long a filter of V_hat
can hold the head in the world. Slow terrain (below the washouts) is not seen; ramps show as
velocity that decays with tau. In the air the integrator does not leak
(the free fall) and the relative part still runs: the axles fall with the
head and the legs' own motion.
"""

import math

from ..model.planar_leg import PlanarLeg
from .head_velocity_filter import relative_vertical_velocity
from .readings import ImuReading, LegSensors


def _sum(sensors: LegSensors) -> float:
    """The leg's angles and rates summed: finite when all four are."""
    return sensors.hip_angle + sensors.knee_angle + sensors.hip_velocity + sensors.knee_velocity


class WheelPathVelocity:
    """reset(), restart(), calibrate(legs, imu, dt), update(legs, imu, dt, airborne) -> V_hat."""

    __slots__ = (
        "_clock",
        "_gravity",
        "_high",
        "_integral",
        "_leg",
        "_low",
        "_previous",
        "_sums",
        "_tau",
        "bias",
        "velocity",
    )

    def __init__(self, leg: PlanarLeg, washout_time: float, gravity: float) -> None:
        self._leg = leg
        self._tau = washout_time  # [s]
        self._gravity = gravity  # [m/s^2]
        self.reset()

    def reset(self) -> None:
        """At rest, no bias known."""
        self.restart()
        self._integral = 0.0  # [m/s] of s_z - g over the calibration
        self._clock = 0.0  # [s] into the calibration
        self._sums = [0.0] * 5  # n, sum t, sum t^2, sum y, sum t y
        self.bias = 0.0  # [m/s^2] the accelerometer's, as calibrated

    def restart(self) -> None:
        """The filters at rest, the calibrated bias kept."""
        self._high = 0.0  # [m/s] leaky integral of s_z - g - bias
        self._low = 0.0  # [m/s] low-passed relative velocity
        self._previous = 0.0  # [m/s] the first washout's last output
        self.velocity = 0.0  # [m/s] V_hat

    def calibrate(self, legs: tuple[LegSensors, LegSensors], imu: ImuReading, dt: float) -> float:
        """One standstill sample: the bias [m/s^2] as calibrated so far.

        Standing, the wheels are still and the head moves at the legs' relative
        velocity v_rel, so y(t) = integral (s_z - g) dt - v_rel(t) = b t + const:
        the bias is y's least-squares slope over the samples, whatever the head
        still does as it settles.
        """
        specific = imu.vertical_specific_force
        if not (math.isfinite(specific) and all(math.isfinite(_sum(s)) for s in legs)):
            return self.bias
        relative = relative_vertical_velocity(self._leg, legs, imu)
        self._integral += (specific - self._gravity) * dt
        self._clock += dt
        y, t = self._integral - relative, self._clock
        sums = self._sums
        sums[0] += 1.0
        sums[1] += t
        sums[2] += t * t
        sums[3] += y
        sums[4] += t * y
        count, s_t, s_tt, s_y, s_ty = sums
        spread = count * s_tt - s_t * s_t
        if count > 2 and spread > 0.0:
            self.bias = (count * s_ty - s_t * s_y) / spread
        return self.bias

    def update(
        self,
        legs: tuple[LegSensors, LegSensors],
        imu: ImuReading,
        dt: float,
        airborne: bool = False,
    ) -> float:
        """V_hat [m/s] after one sample of ``dt`` [s].

        A non-finite IMU sample leaves the integrator as it is, a non-finite leg
        sample (either leg) the relative part and both washouts.
        """
        tau = self._tau
        specific = imu.vertical_specific_force
        if math.isfinite(specific):
            leak = 0.0 if airborne else self._high / tau
            self._high += dt * ((specific - self._gravity - self.bias) - leak)
        if all(math.isfinite(_sum(sensors)) for sensors in legs):
            relative = relative_vertical_velocity(self._leg, legs, imu)
            self._low += dt / tau * (relative - self._low)
            first = self._high + self._low - relative  # tau s / (tau s + 1) v_w
            self.velocity += (first - self._previous) - dt / tau * self.velocity
            self._previous = first
        return self.velocity
