"""A head stabilizer whose leg lengths follow a target designed from the limit.

The head is the wheels' path w plus the leg length L. Over the wheels' path
the robot has measured (:class:`~wbr_dyn.estimation.wheel_path_velocity.WheelPathVelocity`,
V_hat = E v_w), the stabilizer sets the leg-length reference

    L_d = L_0 + Delta L,   Delta L = G V_hat,

and DIABLO's height controller (eqs. 16-17, its stiff gains) makes the legs
follow it, with Delta L's rate as feedforward. Two intents (``intent``):

- ``follow``: G is the causal filter of :mod:`~wbr_dyn.control.wiener_target`,
  designed for a terrain spectrum against the primary reference (the
  low-passed terrain), the leg servo and the estimator included: the head
  follows slow terrain and rides over fast terrain as well as a causal
  filter can for that spectrum;
- ``hold``: the head keeps its world height, G = -T_h / (T_h s + 1): the legs
  take up the wheels' rise and give the travel back with the hold time T_h
  (the ground's level has changed for good), a leaky integral of -V_hat.

Either way Delta L stays ``travel_margin`` inside the knees' end stops (the
hold's integral is clamped there, so it gives the travel back as it runs
out), and where a leg itself comes near an end stop (the roll levelling's
offset and the terrain on top of Delta L; the margin looked ahead at the
leg's rate by :class:`~wbr_dyn.control.travel_guard.TravelGuard`) Delta L
returns towards zero, the faster the nearer the stop (``follow`` scales the
filter's output, which keeps running, so Delta L rejoins it continuously as
the guard releases; ``hold`` shrinks its integral). Until ``start_delay``,
and for as long after it as the robot stands
still as it has since reset (the observation's ``standing``), the legs hold
L_0 while the accelerometer's bias is calibrated (from ``calibration_start``);
in the air Delta L is held. At an impact (the force detector's estimate of a
wheel's normal force far above its static load: a curb's edge, a landing)
the path's estimate is not to be trusted (the wheel's path jumps, the IMU
spikes): Delta L returns to zero and the estimate restarts from rest, the
legs stiff, as DIABLO's, while the wheel climbs. The paper's estimator and
detectors run as in the baseline, so the logs carry the same signals.
"""

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..estimation.wheel_path_velocity import WheelPathVelocity
from ..exceptions import ParameterError
from ..model.leg_weight import LegWeight
from ..model.planar_leg import PlanarLeg
from ..model.robot_model import RobotModel
from ..validation import require_nonnegative, require_positive
from . import design_rules
from .head_stabilizer import (
    SAMPLING_TIME_TOLERANCE,
    HeadStabilizer,
    HeadStabilizerCommand,
    HeadStabilizerObservation,
    HeadStabilizerParameters,
)
from .travel_guard import TravelGuard, TravelGuardParameters
from .wiener_target import LegServo, TargetDesign, TerrainSpectrum, design_taps, target_response

INTENTS = ("follow", "hold")


@dataclass(frozen=True)
class TargetParameters:
    """The target stabilizer's design and intent (module doc)."""

    intent: str = "follow"
    design: TargetDesign = field(default_factory=TargetDesign.balanced)
    # T_h [s] of the ``hold`` intent: the best of studies/hold_time.toml (DIABLO's sensors)
    # and of studies/hold_time_ideal_imu.toml (noise-free), on the paper's terrains
    hold_time: float = 32.0
    travel_margin: float = 0.02  # [m] Delta L keeps this far from each end stop
    # [s] the bias's calibration starts then and runs while the robot stands (the
    # shipped robot's head moves by under 2 mm/s from 0.2 s on; the calibration's
    # regression allows for what is left of its settling)
    calibration_start: float = 0.2
    # An impact (a wheel's estimated normal force above ``impact_share`` times its static
    # load: a curb's edge, a landing) makes the path's estimate unreliable: for
    # ``impact_time`` Delta L returns to zero with ``return_time`` and the estimate
    # restarts from rest (0: never); the share is the travel guard's
    impact_share: float = 6.0  # [-]
    impact_time: float = 0.5  # [s]
    return_time: float = 0.1  # [s]
    # Near a knee's end stop (the travel guard's blend beta, its margins looked ahead at
    # the leg's rate) Delta L returns towards zero at beta / return_time, and back after
    guard: TravelGuardParameters = field(default_factory=TravelGuardParameters)

    def __post_init__(self) -> None:
        if self.intent not in INTENTS:
            raise ParameterError(f"intent must be one of {', '.join(INTENTS)}, got {self.intent!r}")
        require_positive("hold_time", self.hold_time)
        require_nonnegative("travel_margin", self.travel_margin)
        require_nonnegative("calibration_start", self.calibration_start)
        require_nonnegative("impact_share", self.impact_share)
        require_nonnegative("impact_time", self.impact_time)
        require_positive("return_time", self.return_time)

    @classmethod
    def for_robot(cls, robot: RobotModel, **fields: object) -> "TargetParameters":
        """The defaults for ``robot``.

        The design's speeds scaled with sqrt(s), the travel margin with s and the travel
        guard as :meth:`TravelGuardParameters.for_robot`, s = r / r_DIABLO
        (:mod:`~wbr_dyn.control.design_rules`).
        """
        scale = design_rules.length_scale(robot)
        spectrum = TerrainSpectrum()
        speeds = tuple(math.sqrt(scale) * u for u in spectrum.speeds)
        spectrum = replace(spectrum, speeds=speeds)
        defaults: dict[str, object] = {
            "design": TargetDesign.balanced(spectrum),
            "travel_margin": scale * cls.travel_margin,
            "guard": TravelGuardParameters.for_robot(robot),
        }
        defaults.update(fields)
        return cls(**defaults)  # type: ignore[arg-type]

    def servo(self, paper: HeadStabilizerParameters) -> LegServo:
        """The leg servo the design assumes: the height controller's gains and mass."""
        height = paper.height
        return LegServo(height.feedforward_mass, height.stiffness, height.damping)


def head_response(
    parameters: TargetParameters, paper: HeadStabilizerParameters, frequency: np.ndarray
) -> np.ndarray:
    """The model's head over terrain Z / W at ``frequency`` [Hz], complex, travel unbounded.

    ``follow``: T (1 + j omega E G) of :func:`~wbr_dyn.control.wiener_target.target_response`;
    ``hold``: the same with G = -T_h / (T_h s + 1) and E two washouts of T_h.
    """
    servo = parameters.servo(paper)
    if parameters.intent == "follow":
        taps = design_taps(parameters.design, servo)
        return target_response(parameters.design, servo, taps, frequency)
    s = 2j * math.pi * np.asarray(frequency, dtype=float)
    hold = parameters.hold_time
    washouts = (hold * s / (hold * s + 1.0)) ** 2
    return servo.response(frequency) * (1.0 - s * washouts * hold / (hold * s + 1.0))


class TargetStabilizer:
    """reset() and step(observation, dt) -> HeadStabilizerCommand, like HeadStabilizer."""

    def __init__(
        self,
        leg: PlanarLeg,
        parameters: TargetParameters,
        paper: HeadStabilizerParameters,
        leg_length_range: tuple[float, float],
        wheel_load: float,
        leg_weights: tuple[LegWeight, LegWeight] | None = None,
    ) -> None:
        """``paper``.

        The baseline's parameters (height gains, sensing, ``start_delay``); ``leg_length_range``:
        (shortest, longest) leg [m] between the knee's end stops; ``wheel_load``: a wheel's static
        load [N], for the impacts.

        Raises:
            ParameterError: the design's sampling time is not the admittance's, at which the
                baseline's legs run.
        """
        design_period = parameters.design.sampling_time
        if design_period != paper.admittance.sampling_time:
            raise ParameterError(
                f"the target design's sampling_time must be the admittance's "
                f"({paper.admittance.sampling_time!r} s), got {design_period!r} s"
            )
        self.parameters = parameters
        self.start_delay = paper.start_delay
        self._baseline = HeadStabilizer(leg, replace(paper, admittance_enabled=False), leg_weights)
        washout = (
            parameters.design.washout_time
            if parameters.intent == "follow"
            else parameters.hold_time
        )
        self._wheels = WheelPathVelocity(leg, washout, paper.height.gravity)
        self._taps = design_taps(parameters.design, parameters.servo(paper))[::-1].copy()
        self._range = leg_length_range
        self._impact_force = parameters.impact_share * wheel_load  # [N]
        self._guard = TravelGuard(parameters.guard, leg_length_range, wheel_load)
        self._leg = leg
        self._sampling_time = parameters.design.sampling_time
        self.reset()

    def reset(self) -> None:
        """At rest: no adjustment, filters empty, bias unknown, clock at 0."""
        self._baseline.reset()
        self._wheels.reset()
        self._guard.reset()
        count = len(self._taps)
        self._history = np.zeros(2 * count)  # V_hat twice over, for a contiguous window
        self._index = 0
        self._output = 0.0  # [m] the follow filter's G V_hat
        self._share = 1.0  # [-] kappa, the share of it the travel guard leaves
        self.adjustment = 0.0  # Delta L [m]
        self._started = False  # the calibration is over
        self._since_impact = math.inf  # [s]
        self.time = 0.0  # [s] since reset

    def _bounds(self, nominal: float) -> tuple[float, float]:
        margin = self.parameters.travel_margin
        shortest, longest = self._range
        return shortest + margin - nominal, longest - margin - nominal

    def _guarded(self, observation: HeadStabilizerObservation, dt: float) -> float:
        """The travel guard's blend [-] after this period, from the legs' lengths and rates.

        A leg with a non-finite sample counts as far from its stops.
        """
        lengths, rates = [], []
        for sensors in observation.legs:
            q2, dq2 = sensors.knee_angle, sensors.knee_velocity
            if math.isfinite(q2 + dq2):
                length, rate = self._leg.leg_length_and_rate(q2, dq2)
                lengths.append(length)
                rates.append(rate)
        blend, _ = self._guard.update(lengths, rates, (), dt)
        return blend

    def _followed(
        self, velocity: float, blend: float, on_ground: bool, nominal: float, dt: float
    ) -> float:
        """The follow intent's Delta L [m] = kappa (G V_hat), clamped inside the margins.

        The filter's history runs on the ground whatever the guard does (in the
        air its output is held); the guard's share kappa falls at
        beta / ``return_time`` while it blends and returns to 1 at 1 / ``return_time``
        after, so Delta L leaves and rejoins the filter's output continuously.
        """
        rate = dt / self.parameters.return_time
        self._share = (
            self._share * (1.0 - blend * rate)
            if blend > 0.0
            else (self._share + (1.0 - self._share) * rate)
        )
        if on_ground:
            count = len(self._taps)
            self._index = (self._index + 1) % count
            self._history[self._index] = self._history[self._index + count] = velocity
            window = self._history[self._index + 1 : self._index + 1 + count]
            self._output = float(np.dot(self._taps, window))
        target = self._share * self._output
        lower, upper = self._bounds(nominal)
        return min(max(target, lower), upper)

    def step(self, observation: HeadStabilizerObservation, dt: float) -> HeadStabilizerCommand:
        """One control period of ``dt`` [s] (the design's sampling time, within 1%)."""
        period = self._sampling_time
        if not abs(dt - period) <= SAMPLING_TIME_TOLERANCE * period:
            raise ParameterError(
                f"dt = {dt!r} s differs from the target design's sampling time {period} s; "
                f"allowed within {SAMPLING_TIME_TOLERANCE:.0%}"
            )
        self.time += dt
        params = self.parameters
        previous = self.adjustment
        nominal = observation.leg_length_command
        if self.time <= self.start_delay or (observation.standing and not self._started):
            if self.time > params.calibration_start:
                self._wheels.calibrate(observation.legs, observation.imu, dt)
        else:
            self._started = True
            velocity = self._wheels.update(
                observation.legs, observation.imu, dt, observation.airborne
            )
            self._since_impact += dt
            blend = self._guarded(observation, dt)
            on_ground = not observation.airborne and math.isfinite(nominal)
            if self._since_impact <= params.impact_time:
                self._wheels.restart()
                self._history[:] = 0.0
                self._output = 0.0
                self.adjustment = previous * (1.0 - dt / params.return_time)
            elif params.intent == "follow":
                self.adjustment = self._followed(velocity, blend, on_ground, nominal, dt)
            elif blend > 0.0:
                self.adjustment = previous * (1.0 - blend * dt / params.return_time)
            elif on_ground:
                lower, upper = self._bounds(nominal)
                target = previous - dt * (velocity + previous / params.hold_time)
                self.adjustment = min(max(target, lower), upper)
        rate = (self.adjustment - previous) / dt
        command = self._baseline.track(
            observation,
            dt,
            nominal + self.adjustment,
            observation.leg_length_command_rate + rate,
        )
        command.length_adjustment = self.adjustment
        if self._impact_force > 0.0 and any(
            force > self._impact_force for force in command.normal_force_z if math.isfinite(force)
        ):
            self._since_impact = 0.0
        return command
