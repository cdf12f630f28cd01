"""A controller of your own, in one file: DIABLO's baseline that crouches as it drives.

Run it with ``wbr --plugin examples/crouching_baseline.py run --controller
crouching-baseline`` (or set ``WBR_PLUGINS``); ``wbr controllers`` lists it.
Its parameter is set like any other: ``--set controller.crouch=0.04``.
"""

from dataclasses import dataclass, replace

from wbr_dyn import Command, Observation, RobotModel, make_controller, register_controller
from wbr_dyn.validation import require_nonnegative, require_positive


@dataclass(frozen=True)
class CrouchParameters:
    """How far the legs shorten, and at what speed fully."""

    crouch: float = 0.03  # [m] leg length taken off at full speed
    full_speed: float = 0.5  # [m/s] speed command at which the whole crouch applies

    def __post_init__(self) -> None:
        require_nonnegative("crouch", self.crouch)
        require_positive("full_speed", self.full_speed)


class CrouchingBaseline:
    """The shipped baseline, given a leg length that falls with the speed command."""

    def __init__(self, robot: RobotModel, parameters: CrouchParameters) -> None:
        self.parameters = parameters
        self.inner = make_controller("baseline", robot)
        # Our own channel first, then everything the baseline logs.
        self.log_channels = {"crouch": 1, **self.inner.log_channels}

    def reset(self) -> None:
        self.inner.reset()

    def step(self, observation: Observation, dt: float) -> Command:
        params = self.parameters
        share = min(abs(observation.speed_command) / params.full_speed, 1.0)
        crouch = params.crouch * share  # [m]
        lowered = replace(observation, leg_length_command=observation.leg_length_command - crouch)
        command = self.inner.step(lowered, dt)
        return Command(command.joint_torques, (crouch, *command.log))


register_controller(
    "crouching-baseline",
    CrouchingBaseline,
    lambda robot: CrouchParameters(),
    "example: the baseline, crouching as it drives (examples/)",
)
