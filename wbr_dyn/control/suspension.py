"""An active suspension for the head: one leg-force law, two ways to choose its gains.

Vehicle active suspension's answer to the paper's problem: the head is the
sprung mass, the wheels the unsprung mass, the legs the actuator. For the
heave of the head (the common mode of the two legs) both legs together push
with

    u = m_g g - k d - k_i integral(d) - c_p Ld - c_sky v_hat,    d = L - L_0,

a spring k and a slow integral k_i that bring the leg back to its nominal
length L_0 (the integral takes the static load a feedforward error leaves),
a passive damper c_p on the leg's own rate, for the wheels' motion, and the
skyhook damper c_sky on the head's absolute vertical velocity, estimated by
:class:`~wbr_dyn.estimation.head_velocity_filter.HeadVelocityFilter`. Each leg carries
half. The difference of the legs (the body's roll) keeps the height
controller's stiff gains, or the soft legs let the body roll over. The
integral is clamped to +/- ``integral_force_limit`` (anti-windup; both in
:class:`SuspensionSettings`, which the skyhook and the LQR share).

The wheel motor's reaction acts on the shank and adds a force along each
leg at the axle, (J^T)^-1 (k1, k2) tau_wheel projected on the leg (eq. 6's
coupling, :func:`~wbr_dyn.estimation.contact_force_estimator.wheel_reaction_along_leg`):
DIABLO's stiff legs shrug it off, a soft suspension's legs do not, and the
balance loop's wheel torque then drives the head. The legs take out its
common mode (``wheel_reaction_compensation``), from the measured wheel
torques and the estimator's k1, k2; the difference (yaw's opposite wheel
torques) meets the stiff roll gains. Only the common mode: a stalled wheel
(a curb under one wheel) has a torque that, compensated on its own leg,
would drive that leg to its joint limit. ``wbr transmissibility`` measures
the whole robot against the law's response.

:mod:`~wbr_dyn.control.skyhook` picks the gains from a spring frequency and damping
ratio (Karnopp's skyhook), :mod:`~wbr_dyn.control.lqr_suspension` from an LQR on the
two-mass W-SDIP. Until ``start_delay`` (while the contacts settle) the legs keep
DIABLO's stiff gains and the integral takes over their static correction at
the switch; airborne, the legs are stiff and the integral holds its value
for the touchdown. Near the legs' end stops and after an impact,
:class:`~wbr_dyn.control.travel_guard.TravelGuard` blends the common mode
towards the stiff legs and back, the spring (beta_s) and the dampers
(beta_d) apart (self-protection; ``guard`` in :class:`SuspensionSettings`):

    u_common = (1 - beta_s) u_spring + beta_s u_spring,stiff
             + (1 - beta_d) u_dampers + beta_d u_damper,stiff.

Same sensors, torque limits and controller interface as the paper's
stabilizer; no knowledge of the terrain. The paper's estimator and detector
still run, so the logs carry the same signals.
"""

import math
from dataclasses import dataclass, field

import numpy as np

from ..estimation.contact_force_estimator import wheel_reaction_along_leg
from ..estimation.head_velocity_filter import HeadVelocityFilter
from ..model.leg_weight import LegWeight
from ..model.planar_leg import PlanarLeg
from ..model.robot_model import RobotModel
from ..validation import require_nonnegative, require_positive
from . import design_rules
from .head_stabilizer import (
    HeadStabilizerCommand,
    HeadStabilizerObservation,
    HeadStabilizerParameters,
)
from .height_controller import HeightController, HeightControllerParameters
from .travel_guard import TravelGuard, TravelGuardParameters


@dataclass(frozen=True)
class SuspensionSettings:
    """What every suspension law has besides its gains (ours)."""

    integral_force_limit: float = 120.0  # [N] both legs, anti-windup
    velocity_time_constant: float = 2.0  # [s] tau of the head velocity filter
    # Take out the common mode of the force along the legs that the wheel
    # motors' reaction adds (eq. 6's coupling, the estimator's k1, k2)
    wheel_reaction_compensation: bool = True
    # Stiff legs near the end stops and after impacts (travel_guard)
    guard: TravelGuardParameters = field(default_factory=TravelGuardParameters)

    def __post_init__(self) -> None:
        require_nonnegative("integral_force_limit", self.integral_force_limit)
        require_positive("velocity_time_constant", self.velocity_time_constant)

    @classmethod
    def for_robot(cls, robot: RobotModel) -> "SuspensionSettings":
        """The integral clamped at a share of the carried weight, and the guard scaled."""
        return cls(
            integral_force_limit=design_rules.INTEGRAL_FORCE_SHARE
            * design_rules.carried_weight(robot),
            guard=TravelGuardParameters.for_robot(robot),
        )


@dataclass(frozen=True)
class SuspensionLaw:
    """Gains of the module's law, both legs together, and its settings."""

    spring: float  # k [N/m]
    integral: float  # k_i [N/(m s)]
    passive_damping: float  # c_p [N s/m]
    sky_damping: float  # c_sky [N s/m]
    settings: SuspensionSettings = field(default_factory=SuspensionSettings)

    def __post_init__(self) -> None:
        require_positive("spring", self.spring)
        require_nonnegative("integral", self.integral)
        require_nonnegative("passive_damping", self.passive_damping)
        require_nonnegative("sky_damping", self.sky_damping)


def suspension_transfer_function(
    law: SuspensionLaw,
    sprung_mass: float,
    unsprung_mass: float = 0.0,
    tyre_stiffness: float = math.inf,
) -> tuple[np.ndarray, np.ndarray]:
    """Numerator and denominator of Z_s / Z_g, highest power of s first.

    With P = k + k_i / s + c_p s, Q = c_sky s, LP = 1 / (tau s + 1):

        m_s s^2 Z_s = -P (Z_s - Z_u) - Q (Z_s - LP Z_u)
        m_u s^2 Z_u =  P (Z_s - Z_u) + Q (Z_s - LP Z_u) + k_t (Z_g - Z_u)

    so Z_s / Z_g = k_t (P + Q LP) / ((m_s s^2 + P + Q)(m_u s^2 + P + Q LP + k_t)
    - (P + Q LP)(P + Q)), and for rigid tyres (k_t infinite) Z_u = Z_g:
    Z_s / Z_g = (P + Q LP) / (m_s s^2 + P + Q). Polynomials are multiplied by
    s (tau s + 1) to clear the integral and the filter.
    """
    tau = law.settings.velocity_time_constant
    filter_ = np.array([tau, 1.0])  # (tau s + 1)
    # s P and s Q as polynomials; (tau s + 1) times them clears LP.
    s_p = np.array([law.passive_damping, law.spring, law.integral])
    s_q = np.array([law.sky_damping, 0.0, 0.0])
    coupled = np.polyadd(np.polymul(s_p, filter_), s_q)  # s (tau s + 1) (P + Q LP)
    direct = np.polymul(np.polyadd(s_p, s_q), filter_)  # s (tau s + 1) (P + Q)
    sprung = np.polyadd(np.polymul([sprung_mass, 0.0, 0.0, 0.0], filter_), direct)
    if math.isinf(tyre_stiffness):
        return coupled, sprung
    unsprung = np.polyadd(
        np.polymul([unsprung_mass, 0.0, tyre_stiffness, 0.0], filter_), coupled
    )  # s (tau s + 1) (m_u s^2 + k_t) + s (tau s + 1) (P + Q LP)
    denominator: np.ndarray = np.polysub(np.polymul(sprung, unsprung), np.polymul(coupled, direct))
    # Both sides carry s (tau s + 1) twice; the numerator gets it once more.
    numerator = tyre_stiffness * np.polymul(coupled, np.polymul([1.0, 0.0], filter_))
    return numerator, denominator


def suspension_response(
    law: SuspensionLaw,
    sprung_mass: float,
    frequencies: "np.ndarray | list[float]",
    unsprung_mass: float = 0.0,
    tyre_stiffness: float = math.inf,
) -> np.ndarray:
    """Terrain-to-head Z_s / Z_g of the law at ``frequencies`` [Hz], complex.

    From :func:`suspension_transfer_function`.
    """
    from scipy import signal  # a second to import: not on a run's way to its first step

    omega = 2.0 * math.pi * np.atleast_1d(np.asarray(frequencies, dtype=float))
    system = suspension_transfer_function(law, sprung_mass, unsprung_mass, tyre_stiffness)
    return signal.freqs(*system, worN=omega)[1]


class SuspensionStabilizer:
    """reset() and step(observation, dt) -> HeadStabilizerCommand, like HeadStabilizer."""

    def __init__(
        self,
        leg: PlanarLeg,
        law: SuspensionLaw,
        paper: HeadStabilizerParameters,
        leg_weights: tuple[LegWeight, LegWeight] | None = None,
        leg_length_range: tuple[float, float] | None = None,
    ) -> None:
        """``paper``.

        The paper's stabilizer parameters, for the height gains, mass, limits, sensing, and the
        start delay (its ``start_delay``); ``leg_weights``: (left, right) links, for an estimator
        that subtracts them; ``leg_length_range``: (shortest, longest) leg [m] between the knee's
        end stops, for the travel guard (None: no guard).
        """
        height = paper.height
        self.law = law
        self.start_delay = paper.start_delay  # [s] stiff (DIABLO's) legs until then
        self.leg = leg
        spring, damping = 0.5 * law.spring, 0.5 * law.passive_damping  # per leg
        suspension = HeightControllerParameters(
            feedforward_mass=0.0,
            gravity_compensation_mass=height.gravity_compensation_mass,
            stiffness=spring,
            damping=damping,
            knee_effort_limit=height.knee_effort_limit,
            gravity=height.gravity,
        )
        self._stiffness_difference = height.stiffness - spring  # [N/m] per leg
        self._damping_difference = height.damping - damping  # [N s/m] per leg
        self._legs = [HeightController(leg, suspension) for _ in range(2)]
        self._sensing = [paper.leg_sensing(leg, weight) for weight in leg_weights or (None, None)]
        self._velocity = HeadVelocityFilter(
            leg, law.settings.velocity_time_constant, height.gravity
        )
        self._hanging_force = paper.hanging_force  # [N] per leg, in the air
        self._guard = (
            None
            if leg_length_range is None
            else TravelGuard(
                law.settings.guard,
                leg_length_range,
                # [N] a wheel's static load: what its leg carries, and itself
                (height.gravity_compensation_mass + paper.force_contact.wheel_mass)
                * height.gravity,
            )
        )
        self._coupling = (
            (paper.estimator.k1, paper.estimator.k2)
            if law.settings.wheel_reaction_compensation
            else None
        )
        self.reset()

    @property
    def head_velocity(self) -> float:
        """The filter's v_hat [m/s]."""
        return self._velocity.velocity

    def reset(self) -> None:
        """Head at rest, filters empty."""
        for leg in self._legs:
            leg.reset()
        for sensing in self._sensing:
            sensing.reset()
        self._velocity.reset()
        if self._guard is not None:
            self._guard.reset()
        self._integral = 0.0  # [N] per leg, k_i / 2 times the integrated common travel
        self.time = 0.0  # [s] since reset

    def step(self, observation: HeadStabilizerObservation, dt: float) -> HeadStabilizerCommand:
        """One control period of ``dt`` [s]."""
        require_positive("dt", dt)
        law = self.law
        sky_force = (
            -0.5
            * law.sky_damping
            * self._velocity.update(observation.legs, observation.imu, dt, observation.airborne)
        )
        imu = observation.imu
        references, on_ground, accelerations, sensed = [], [], [], []
        for i, sensors in enumerate(observation.legs):
            on, a_z = self._sensing[i].sense(sensors, imu, dt)
            q2, dq2 = sensors.knee_angle, sensors.knee_velocity
            finite = math.isfinite(sensors.hip_angle + q2 + sensors.hip_velocity + dq2)
            reference = observation.leg_length_command + observation.leg_length_offset[i]
            length = self.leg.leg_length(q2) if finite else reference
            rate = self.leg.leg_length_rate(q2, dq2) if finite else 0.0
            sensed.append((reference - length, rate, length))
            references.append(reference)
            on_ground.append(on)
            accelerations.append(a_z)
        blend = damping_blend = 0.0
        if self._guard is not None:
            blend, damping_blend = self._guard.update(
                (sensed[0][2], sensed[1][2]),
                (sensed[0][1], sensed[1][1]),
                (self._sensing[0].normal_force_z, self._sensing[1].normal_force_z),
                dt,
            )
        common_error = 0.5 * (sensed[0][0] + sensed[1][0])
        common_rate = 0.5 * (sensed[0][1] + sensed[1][1])
        limit = 0.5 * law.settings.integral_force_limit
        self.time += dt
        stiff = self._stiffness_difference * common_error  # [N] per leg, DIABLO's legs
        if self.time <= self.start_delay:
            # Settling: the stiff height controller's gains for the common mode
            # too, and the integral tracks their static correction, so that the
            # switch to the soft suspension is bumpless.
            self._integral = correction = min(max(stiff, -limit), limit)
            sky_force = -self._damping_difference * common_rate
        elif observation.airborne:
            # In the air: stiff legs, the integral held for the touchdown (the
            # hanging legs' stretch is no static load to learn).
            correction = stiff
            sky_force = -self._damping_difference * common_rate
        else:
            gain = 0.5 * law.integral
            self._integral = min(max(self._integral + gain * common_error * dt, -limit), limit)
            stiff_damping = -self._damping_difference * common_rate
            sky_force = (1.0 - damping_blend) * sky_force + damping_blend * stiff_damping
            correction = (1.0 - blend) * self._integral + blend * stiff
        hanging = self._hanging_force if observation.airborne else 0.0
        torques = []
        reaction = 0.0  # [N] per leg, the common mode of the wheels' reaction
        if self._coupling is not None:
            reaction = 0.5 * sum(
                wheel_reaction_along_leg(
                    self.leg, s.hip_angle, s.knee_angle, s.wheel_torque, *self._coupling
                )
                for s in observation.legs
            )
        for i, sensors in enumerate(observation.legs):
            error, rate, _ = sensed[i]
            differential = self._stiffness_difference * (
                error - common_error
            ) - self._damping_difference * (rate - common_rate)
            torques.append(
                self._legs[i].step(
                    sensors.hip_angle,
                    sensors.knee_angle,
                    sensors.hip_velocity,
                    sensors.knee_velocity,
                    references[i],
                    0.0,
                    0.0,
                    sky_force + correction + differential + hanging - reaction,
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
            stiff_blend=blend,
            force_on_ground=(self._sensing[0].force_on_ground, self._sensing[1].force_on_ground),
            normal_force_z=(self._sensing[0].normal_force_z, self._sensing[1].normal_force_z),
        )
