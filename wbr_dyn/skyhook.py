"""Skyhook head stabilizer: damp the head's absolute vertical velocity (Karnopp).

Vehicle active suspension's classic answer to the paper's problem. The head
is the sprung mass, the wheel the unsprung mass, the leg the actuator. Per
leg, the force the leg pushes with along its length is

    F = m_g g + k_s (L_0 - L) + k_i integral(L_0 - L) - c_p Ld - c_sky v_head,

with m_g g the carried weight, a soft spring k_s and a slow integral
k_i = k_s / T_i that bring the leg back to its nominal length L_0 over
seconds (the integral takes the static load the feedforward misses: with a
soft spring alone, 1 N of error sags the leg by 1 N / k_s, centimetres).
The suspension is soft for the head's heave only, the common mode of the
two legs: their difference (the body's roll) keeps the height controller's
stiff gains, or the soft legs let the body roll over, a small passive damper c_p on the leg's
own rate (for the wheel's motion, which a skyhook alone leaves undamped),
and the skyhook damper c_sky on the head's absolute vertical velocity. For a
rigid tyre the terrain-to-head response is then

    Z_h / Z_g = (c_p s + k_s) / (m s^2 + (c_p + c_sky) s + k_s),

low-pass with corner sqrt(k_s / m): the head follows terrain slower than
that and rides over faster terrain. Gains from the carried mass m (per leg):
k_s = m (2 pi f_s)^2, c_sky = 2 zeta_sky m (2 pi f_s).

**Head velocity estimate.** No sensor measures it. A complementary filter
with time constant tau (``velocity_time_constant``): the IMU's vertical
specific force minus g through a leaky integrator, v_hp' = (s_z - g) -
v_hp / tau (high frequencies), plus the leg's own vertical rate (the head's
velocity relative to the wheel axles, from the encoders and the planar leg)
through a first-order low-pass, v_lp' = (Ld_vertical - v_lp) / tau (low
frequencies). The sum is v_head - LP(v_axle): the head's absolute velocity
above 1 / (2 pi tau) Hz, its velocity relative to the ground below. An
accelerometer bias b gives a bounded offset b tau, not a drift; slow terrain
the head should follow is not damped. A larger tau attenuates lower
frequencies and takes a larger bias offset.

Until ``start_delay`` (the run's settling), the legs keep DIABLO's stiff
gains and the integral takes over their static correction at the switch.
Same sensors, same torque limits and the same controller interface as the
paper's stabilizer; no knowledge of the terrain. The estimator and detector
still run, so the logs carry the same signals.
"""

import math
from dataclasses import dataclass

from .head_stabilizer import (
    HeadStabilizerCommand,
    HeadStabilizerObservation,
    HeadStabilizerParameters,
    LegSensing,
)
from .height_controller import HeightController, HeightControllerParameters
from .planar_leg import PlanarLeg
from .validation import require_nonnegative, require_positive


@dataclass(frozen=True)
class SkyhookParameters:
    """Design of the skyhook suspension (ours; see the module doc)."""

    spring_frequency: float = 1.0  # [Hz] f_s of the soft leg spring
    integral_time: float = 0.5  # [s] T_i of the leg-length integral
    integral_force_limit: float = 60.0  # [N] per leg, anti-windup
    sky_damping_ratio: float = 1.0  # [-] zeta_sky of the skyhook damper
    passive_damping: float = 15.0  # [N s/m] c_p, per leg
    velocity_time_constant: float = 2.0  # [s] tau of the complementary velocity filter

    def __post_init__(self) -> None:
        require_positive("spring_frequency", self.spring_frequency)
        require_positive("integral_time", self.integral_time)
        require_nonnegative("integral_force_limit", self.integral_force_limit)
        require_nonnegative("sky_damping_ratio", self.sky_damping_ratio)
        require_nonnegative("passive_damping", self.passive_damping)
        require_positive("velocity_time_constant", self.velocity_time_constant)


class SkyhookStabilizer:
    """reset() and step(observation, dt) -> HeadStabilizerCommand, like HeadStabilizer."""

    def __init__(
        self, leg: PlanarLeg, parameters: SkyhookParameters, paper: HeadStabilizerParameters
    ) -> None:
        """``paper``: the paper's stabilizer parameters, for the height gains, mass,
        limits, sensing, and the start delay (its ``admittance_delay``)."""
        height = paper.height
        self.parameters = parameters
        self.start_delay = paper.admittance_delay  # [s] stiff (DIABLO's) legs until then
        self.leg = leg
        mass = height.gravity_compensation_mass  # carried per leg
        omega = 2.0 * math.pi * parameters.spring_frequency
        self.spring = mass * omega * omega  # [N/m] per leg
        self.sky_damping = 2.0 * parameters.sky_damping_ratio * mass * omega  # [N s/m] per leg
        suspension = HeightControllerParameters(
            feedforward_mass=0.0,
            gravity_compensation_mass=mass,
            stiffness=self.spring,
            damping=parameters.passive_damping,
            hip_effort_limit=height.hip_effort_limit,
            knee_effort_limit=height.knee_effort_limit,
            gravity=height.gravity,
        )
        self._gravity = height.gravity
        self._stiffness_difference = height.stiffness - self.spring  # [N/m] differential mode
        self._damping_difference = height.damping - parameters.passive_damping
        self._legs = [HeightController(leg, suspension) for _ in range(2)]
        self._sensing = [LegSensing(leg, paper) for _ in range(2)]
        self.reset()

    def reset(self) -> None:
        """Head at rest, filters empty."""
        for part in (*self._legs, *self._sensing):
            part.reset()
        self.head_velocity = 0.0  # [m/s] the complementary estimate
        self._high = 0.0  # [m/s] leaky integral of s_z - g
        self._low = 0.0  # [m/s] low-passed vertical leg rate
        self._integral = 0.0  # [N] k_i times the integrated common length error
        self.time = 0.0  # [s] since reset

    def step(self, observation: HeadStabilizerObservation, dt: float) -> HeadStabilizerCommand:
        """One control period of ``dt`` [s]."""
        require_positive("dt", dt)
        imu = observation.imu
        specific = imu.vertical_specific_force
        tau = self.parameters.velocity_time_constant
        if math.isfinite(specific):
            self._high += dt * ((specific - self._gravity) - self._high / tau)
        vertical_rate = 0.0  # the head's vertical velocity relative to the axles, both legs
        for sensors in observation.legs:
            q1, q2 = sensors.hip_angle, sensors.knee_angle
            if math.isfinite(q1 + q2 + sensors.hip_velocity + sensors.knee_velocity):
                v_x, v_z = self.leg.wheel_velocity(
                    q1, q2, sensors.hip_velocity, sensors.knee_velocity
                )
                vertical_rate -= 0.5 * (imu.body_x_axis_z * v_x + imu.body_z_axis_z * v_z)
        if math.isfinite(vertical_rate):
            self._low += dt / tau * (vertical_rate - self._low)
        self.head_velocity = self._high + self._low
        sky_force = -self.sky_damping * self.head_velocity
        torques, references, on_ground, accelerations = [], [], [], []
        sensed = []
        for i, sensors in enumerate(observation.legs):
            on, a_z = self._sensing[i].sense(sensors, imu, dt)
            q2, dq2 = sensors.knee_angle, sensors.knee_velocity
            finite = math.isfinite(sensors.hip_angle + q2 + sensors.hip_velocity + dq2)
            reference = observation.leg_length_command + observation.leg_length_offset[i]
            error = reference - self.leg.leg_length(q2) if finite else 0.0
            rate = self.leg.leg_length_rate(q2, dq2) if finite else 0.0
            sensed.append((error, rate))
            references.append(reference)
            on_ground.append(on)
            accelerations.append(a_z)
        common_error = 0.5 * (sensed[0][0] + sensed[1][0])
        common_rate = 0.5 * (sensed[0][1] + sensed[1][1])
        params = self.parameters
        limit = params.integral_force_limit
        self.time += dt
        if self.time <= self.start_delay:
            # Settling: the stiff height controller's gains for the common mode too,
            # and the integral tracks its static correction, so that the switch to
            # the soft suspension is bumpless.
            sky_force = -self._damping_difference * common_rate
            self._integral = min(max(self._stiffness_difference * common_error, -limit), limit)
        else:
            gain = self.spring / params.integral_time
            self._integral = min(max(self._integral + gain * common_error * dt, -limit), limit)
        for i, sensors in enumerate(observation.legs):
            error, rate = sensed[i]
            differential = self._stiffness_difference * (
                error - common_error
            ) - self._damping_difference * (rate - common_rate)
            force = sky_force + self._integral + differential
            torques.append(
                self._legs[i].step(
                    sensors.hip_angle,
                    sensors.knee_angle,
                    sensors.hip_velocity,
                    sensors.knee_velocity,
                    references[i],
                    0.0,
                    0.0,
                    force,
                )
            )
        left, right = (sensing.estimator for sensing in self._sensing)
        return HeadStabilizerCommand(
            hip_torque=(torques[0][0], torques[1][0]),
            knee_torque=(torques[0][1], torques[1][1]),
            leg_length_reference=(references[0], references[1]),
            contact_force_z=(left.contact_force_z, right.contact_force_z),
            support_force_z=(left.support_force_z, right.support_force_z),
            on_ground=(on_ground[0], on_ground[1]),
            estimate_valid=(on_ground[0] and left.valid, on_ground[1] and right.valid),
            wheel_acceleration_z=(accelerations[0], accelerations[1]),
            length_adjustment=0.0,
        )


def skyhook_response(
    parameters: SkyhookParameters, carried_mass: float, frequencies: "list[float]"
) -> list[complex]:
    """Terrain-to-head response of the law above for a point mass on rigid tyres.

    Both legs together, with the complementary velocity estimate
    (v_head - LP(v_ground)) and the integral:
    (k + k_i / s + c_p s + c_sky s LP) / (m s^2 + (c_p + c_sky) s + k + k_i / s).
    """
    omega = 2.0 * math.pi * parameters.spring_frequency
    spring = carried_mass * omega * omega
    sky = 2.0 * parameters.sky_damping_ratio * carried_mass * omega
    integral = spring / parameters.integral_time
    damping = 2.0 * parameters.passive_damping
    out = []
    for frequency in frequencies:
        s = 2j * math.pi * frequency
        low = 1.0 / (parameters.velocity_time_constant * s + 1.0)
        numerator = spring + integral / s + damping * s + sky * s * low
        denominator = carried_mass * s * s + (damping + sky) * s + spring + integral / s
        out.append(numerator / denominator)
    return out
