"""What the controller does while the robot is off the ground.

Lifted, set down or dropped, a balance controller that keeps balancing
spins the wheels up (the lean it sees does not respond to wheel torque) and
the robot lands on spinning wheels. While airborne:

- **wheels**: a brake, tau = -c_w omega per wheel (``wheel_damping``), so the
  wheel speed decays instead of running away;
- **hips**: each leg held under its hip, the wheel straight below the hip
  in the body frame (the leg angle zero: q1 = -q2 / 2 for equal links), with
  the balance controller's split gains;
- **height channel**: the nominal leg length, admittance reset (the paper's
  rule), suspensions on their stiff gains; the legs hold the wheels' weight
  instead of carrying the body's (no gravity compensation), so they hang at
  the nominal length and do not kick the wheels down at lift-off;
- **touchdown**: the balance controller restarts from the state it lands in
  (odometry origin and heading reset), so there is no jump of its references;
  its ground-speed estimate carries on (a wheel that spun in the air would
  make a fresh one from odometry wrong).

Airborne is entered when the force detector of ``leg_sensing`` has said both
wheels are off the ground for ``lift_off_time``, and left as soon as either
touches down again. The wait tells a flight from an unloading: wheels braked
hard against a curb's edge unload for a few milliseconds, and a balance
handed to the brake there lets the body fall; a fall of 1 cm lasts
sqrt(2 h / g) = 45 ms, so a real flight is caught within its first 30 ms.
"""

from dataclasses import dataclass

from ..estimation.readings import LegSensors
from ..model.planar_leg import PlanarLeg
from ..validation import require_nonnegative
from .balance_controller import BalanceOutput


@dataclass(frozen=True)
class AirborneParameters:
    """The airborne mode's switch and brake."""

    enabled: bool = True
    wheel_damping: float = 0.3  # [N m s/rad] per wheel
    lift_off_time: float = 0.03  # [s] both wheels off this long: a flight (module doc)

    def __post_init__(self) -> None:
        require_nonnegative("wheel_damping", self.wheel_damping)
        require_nonnegative("lift_off_time", self.lift_off_time)


class AirborneMonitor:
    """update(force_on_ground, dt) -> "lift-off", "touchdown" or "" for one step."""

    __slots__ = ("_off_time", "airborne", "enabled", "lift_off_time")

    def __init__(self, parameters: AirborneParameters) -> None:
        self.enabled = parameters.enabled
        self.lift_off_time = parameters.lift_off_time
        self.reset()

    def reset(self) -> None:
        """On the ground."""
        self.airborne = False
        self._off_time = 0.0  # [s] both wheels off, on the ground still

    def update(self, force_on_ground: tuple[bool, bool], dt: float) -> str:
        """The event this step's verdicts cause, ``dt`` [s] after the last."""
        if not self.enabled:
            return ""
        left, right = force_on_ground
        if not self.airborne:
            if left or right:
                self._off_time = 0.0
                return ""
            self._off_time += dt
            if self._off_time < self.lift_off_time - 1e-12:
                return ""
            self.airborne, self._off_time = True, 0.0
            return "lift-off"
        if left or right:
            self.airborne = False
            return "touchdown"
        return ""


def hanging_torques(
    parameters: AirborneParameters,
    planar_leg: PlanarLeg,
    legs: tuple[LegSensors, LegSensors],
    wheel_velocities: tuple[float, float],
    split_gains: tuple[float, float],
    last: BalanceOutput,
) -> BalanceOutput:
    """The balance channels' torques while airborne (module doc), per leg.

    Wheel velocities [rad/s] positive forward.
    """
    stiffness, damping = split_gains
    hips = tuple(
        -stiffness * planar_leg.leg_angle(leg.hip_angle, leg.knee_angle)
        - damping * leg.hip_velocity
        for leg in legs
    )
    brake = parameters.wheel_damping
    return BalanceOutput(
        hip_torque=(hips[0], hips[1]),
        wheel_torque=(-brake * wheel_velocities[0], -brake * wheel_velocities[1]),
        leg_length_offset=(0.0, 0.0),
        lean=last.lean,
        pitch=last.pitch,
        speed=last.speed,
        position=last.position,
        speed_command=last.speed_command,
        lean_rate=last.lean_rate,
    )
