"""What a run asks of the robot, and every parameter of a run in one tree.

No PyBullet here: the CLI checks a user's parameters before the simulator
starts.
"""

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from wbr_dyn.control.registry import default_parameters
from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model.actuators import ActuatorParameters
from wbr_dyn.model.robot_model import RobotModel, load_robot_model
from wbr_dyn.overrides import apply_overrides
from wbr_dyn.paths import default_urdf_path
from wbr_dyn.terrain.files import load_terrain, terrain_names
from wbr_dyn.terrain.kinds import Terrain
from wbr_dyn.terrain.scaling import scale_for, scaled_speed, scaled_terrain
from wbr_dyn.validation import require_nonnegative, require_positive

from .sensors import SensorParameters
from .world_parameters import WorldParameters


@dataclass(frozen=True)
class ScenarioParameters:
    """What the run asks of the robot."""

    speed: float = 0.5  # [m/s] commanded forward speed
    # [m] nominal desired leg length; 0: the robot's own (a right-angle knee)
    leg_length: float = 0.0
    # [s] standing before the drive starts; the shipped stabilizers switch on after
    # their own start_delay (0.5 s), so they settle before the drive
    stand_time: float = 1.5
    acceleration: float = 0.5  # [m/s^2] peak of the speed ramp
    # [s] from then the speed command ramps back down to zero (the same half cosine,
    # from wherever the ramp up is); 0: never. A run that stops needs a duration.
    stop_time: float = 0.0
    run_out: float = 0.5  # [m] driven past the terrain's end
    duration: float = 0.0  # [s] 0: until the run-out is reached
    # [s] time a drive may take beyond its time at the commanded speed, to push over or
    # out of an obstacle or climb slower than commanded; with it (> 0) the drive ends on
    # arrival, once the wheel axle is run_out past the terrain's end, so it never drives
    # further than one without it; 0: the drive lasts its time at the commanded speed.
    # A run of a given duration lasts that duration.
    extra_time: float = 0.0
    max_pitch: float = 1.0  # [rad] past it the robot has fallen
    seed: int = 0
    # Disturbances (fault scenarios): a push on the body's CoM, in the world frame,
    push_force: tuple[float, float, float] = (0.0, 0.0, 0.0)  # [N]
    push_start: float = 0.0  # [s]
    push_duration: float = 0.0  # [s]
    # a hand that lifts the body by lift_height, carries it lift_forward while
    # holding it, and sets it down at lift_set_down_height (a platform's),
    lift_height: float = 0.0  # [m] 0: no lift
    lift_start: float = 2.0  # [s]
    lift_rise_time: float = 0.5  # [s] up, and again down
    lift_hold_time: float = 1.0  # [s] held up
    lift_forward: float = 0.0  # [m] carried forward during the hold
    lift_set_down_height: float = 0.0  # [m] above the start, where the hand lets go
    # and a start this high above the ground (a drop).
    drop_height: float = 0.0  # [m]

    def __post_init__(self) -> None:
        if (
            not (isinstance(self.speed, float | int) and math.isfinite(self.speed))
            or not 0.0 <= self.speed <= 1.6
        ):
            raise ParameterError(
                f"speed must be within [0, 1.6] m/s (DIABLO's range), got {self.speed!r}"
            )
        require_nonnegative("leg_length", self.leg_length)
        require_nonnegative("stand_time", self.stand_time)
        if not isinstance(self.seed, int) or isinstance(self.seed, bool) or self.seed < 0:
            raise ParameterError(f"seed must be an integer >= 0, got {self.seed!r}")
        require_positive("acceleration", self.acceleration)
        require_nonnegative("stop_time", self.stop_time)
        require_nonnegative("run_out", self.run_out)
        require_nonnegative("duration", self.duration)
        require_nonnegative("extra_time", self.extra_time)
        require_positive("max_pitch", self.max_pitch)
        if len(self.push_force) != 3 or not all(math.isfinite(f) for f in self.push_force):
            raise ParameterError(
                f"push_force needs three finite values [N], got {self.push_force!r}"
            )
        for name in (
            "push_start",
            "push_duration",
            "lift_height",
            "lift_start",
            "lift_hold_time",
            "lift_forward",
            "lift_set_down_height",
            "drop_height",
        ):
            require_nonnegative(name, getattr(self, name))
        require_positive("lift_rise_time", self.lift_rise_time)
        if self.lift_set_down_height > self.lift_height:
            raise ParameterError(
                f"lift_set_down_height ({self.lift_set_down_height} m) must not exceed "
                f"lift_height ({self.lift_height} m)"
            )

    def push_at(self, time: float) -> tuple[float, float, float] | None:
        """The push [N] acting at ``time`` [s], or None."""
        if (
            self.push_duration > 0.0
            and self.push_start <= time < self.push_start + self.push_duration
        ):
            return self.push_force
        return None

    def lift_at(self, time: float) -> tuple[float, float] | None:
        """Where the hand holds the body at ``time`` [s], or None when it lets go.

        (forward, up) [m] from where it took hold, each a half-cosine between
        its waypoints: up by lift_height, forward by lift_forward while
        holding, down to lift_set_down_height.
        """
        if self.lift_height <= 0.0:
            return None
        t = time - self.lift_start
        rise, hold = self.lift_rise_time, self.lift_hold_time
        if t < 0.0 or t > 2.0 * rise + hold:
            return None
        if t < rise:
            return 0.0, self.lift_height * _smooth(t / rise)
        if t < rise + hold:
            return self.lift_forward * _smooth((t - rise) / hold), self.lift_height
        lowered = _smooth((t - rise - hold) / rise)
        height = self.lift_height + (self.lift_set_down_height - self.lift_height) * lowered
        return self.lift_forward, height

    @property
    def drive_time(self) -> float:
        """[s] from the start to the first non-zero speed command."""
        return self.stand_time

    def ramp_time(self) -> float:
        """[s] of the half-cosine ramp to ``speed``."""
        return math.pi * self.speed / (2.0 * self.acceleration)

    def speed_command(self, time: float) -> float:
        """[m/s] at ``time`` [s] from the start."""
        ramp = self.ramp_time()
        t = time - self.drive_time
        if t <= 0.0 or self.speed == 0.0:
            return 0.0
        command = self.speed if t >= ramp else self.speed * _smooth(t / ramp)
        if self.stop_time > 0.0 and time > self.stop_time:
            command *= 1.0 - _smooth(min((time - self.stop_time) / ramp, 1.0))
        return command

    def duration_for(self, terrain: Terrain) -> float:
        """[s] the run lasts at most on ``terrain``.

        ``duration``, or the drive to :meth:`arrival_x` at the commanded speed plus ``extra_time``.
        """
        if self.duration > 0.0:
            return self.duration
        if self.speed == 0.0:
            return self.drive_time + 10.0
        ramp = self.ramp_time()
        ramp_distance = 0.5 * self.speed * ramp
        drive = max(self.arrival_x(terrain) - ramp_distance, 0.0) / self.speed
        return self.drive_time + ramp + drive + self.extra_time

    def arrival_x(self, terrain: Terrain) -> float:
        """[m] the axle's x past which the drive has arrived: ``run_out`` past the end."""
        return terrain.length + self.run_out

    def ends_on_arrival(self) -> bool:
        """True if the run ends once the axle passes :meth:`arrival_x`.

        A drive with ``extra_time`` > 0 and no given ``duration``.
        """
        return self.extra_time > 0.0 and self.speed > 0.0 and self.duration == 0.0


@dataclass(frozen=True)
class LogParameters:
    """What the run log may hold."""

    # [B] largest log a run may write; the runner refuses a longer run up front
    # (samples x channels x 8 bytes is known before it starts)
    max_bytes: int = 2**30

    def __post_init__(self) -> None:
        if not isinstance(self.max_bytes, int) or self.max_bytes < 1:
            raise ParameterError(f"max_bytes must be an integer >= 1, got {self.max_bytes!r}")


@dataclass(frozen=True)
class RunParameters:
    """Every parameter of a run, in one tree (``--set`` names its fields).

    ``controller`` is the chosen controller's own tree (its registry entry's
    default parameters), so ``controller.*`` names depend on the controller.
    """

    controller: Any
    # the motors the simulation applies; the robot's own by default, which the
    # controller knows (a change here is a fault it does not know of)
    actuators: ActuatorParameters = field(default_factory=ActuatorParameters)
    scenario: ScenarioParameters = field(default_factory=ScenarioParameters)
    world: WorldParameters = field(default_factory=WorldParameters)
    sensors: SensorParameters = field(default_factory=SensorParameters)
    log: LogParameters = field(default_factory=LogParameters)

    @classmethod
    def defaults(cls, robot: RobotModel, controller: str = "baseline") -> "RunParameters":
        """The defaults of a run of the registered ``controller``, with the robot's own motors."""
        return cls(
            controller=default_parameters(controller, robot),
            actuators=ActuatorParameters.of(robot),
        )


def prepare_run(
    terrain: Terrain | str | Path,
    controller: str,
    overrides: dict[str, object] | None = None,
    robot: RobotModel | None = None,
) -> tuple[RobotModel, Terrain, RunParameters]:
    """Resolve and check everything a run needs, before any simulation starts.

    The built-in terrains by name and the default speed are DIABLO-sized, and
    are scaled to the robot's wheels (``wbr_dyn.terrain.scaling``); a terrain
    object or file and a speed given explicitly are taken as they are. A leg
    length of 0 is the robot's nominal one.
    """
    robot = robot or load_robot_model(default_urdf_path())
    overrides = overrides or {}
    scale = scale_for(robot.parameters.wheel_radius)
    if isinstance(terrain, Terrain):
        resolved = terrain
    elif str(terrain) in terrain_names():
        resolved = scaled_terrain(load_terrain(terrain), scale)
    else:
        resolved = load_terrain(terrain)
    params = apply_overrides(RunParameters.defaults(robot, controller), overrides)
    scenario = params.scenario
    if scenario.stop_time > 0.0 and scenario.duration == 0.0:
        raise ParameterError(
            f"scenario.stop_time = {scenario.stop_time} s needs a scenario.duration > 0: "
            "a run that stops never reaches the end of its terrain"
        )
    if "scenario.speed" not in overrides:
        scenario = dataclasses.replace(scenario, speed=scaled_speed(scenario.speed, scale))
    if scenario.leg_length == 0.0:
        scenario = dataclasses.replace(scenario, leg_length=robot.nominal_leg_length())
    return robot, resolved, dataclasses.replace(params, scenario=scenario)


def _smooth(fraction: float) -> float:
    """A half-cosine from 0 to 1 over ``fraction`` in [0, 1]."""
    return 0.5 * (1.0 - math.cos(math.pi * fraction))
