"""Closed-loop runs: a scenario in, a :class:`~wbr_dyn.run_log.RunLog` out.

A run: the robot starts in its balanced stance at x = 0 (Pinocchio's static
solution), stands for ``stand_time`` (the shipped stabilizers switch on
after their ``start_delay``, so their static adjustment is done before the
head height is taken as a reference), then the speed command ramps up
smoothly (a half cosine, peak acceleration ``acceleration``) and holds
until the robot should be ``run_out`` past the end of the terrain (with
``scenario.extra_time`` > 0, up to that much longer, ending on arrival there).

Its status (``completed``, ``stalled``, ``stopped-short``, ``fell``,
``diverged``, ``interrupted``) is defined in :mod:`sim.run_status`; the body
box is checked against the terrain every ``FALL_CHECK_PERIOD`` steps. The
log is kept whatever the status. Runs are deterministic for a seed.

The log's channels: the simulator's truth (``TRUTH``, the ground-truth side
that never reaches the controller), then the channels the controller
declares (its ``log_channels``), then those derived after the run
(``DERIVED``). The rows are kept in one flat float64 buffer, whose size a
run cannot exceed (``log.max_bytes``, checked before the first step).
"""

import dataclasses
import math
import platform
from array import array
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, cast

import numpy as np
import pinocchio as pin

from wbr_dyn.control.controller import Controller
from wbr_dyn.control.registry import make_controller
from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model.actuators import actuator_model
from wbr_dyn.model.orientation import rotation_from_quaternion
from wbr_dyn.model.robot_description import TREE
from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.model.static_stance import balanced_stance
from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.kinds import Terrain

from .backends import SimulatorBackend, create_backend
from .backends.ground import check_ground_size, highest_ground
from .provenance import LOGGED_PACKAGES, git_revision, package_versions
from .run_status import body_down, drive_status, pitched_over
from .scenario import RunParameters, ScenarioParameters, prepare_run
from .sensors import Sensors

if TYPE_CHECKING:  # numba's import only when a run asks for the compiled step
    from .compiled.compiled_controller import CompiledController
    from .compiled.mujoco_loop import MujocoLoop

# The body box is checked against the terrain every this many steps [-].
FALL_CHECK_PERIOD = 10

# The simulator's truth, recorded at every step, with its width (1 = a plain
# series; "joints" = one column per actuated joint), in the order of a row.
TRUTH = {
    "time": 1,  # [s]
    "speed_command": 1,  # [m/s] the operator's
    "head_position": 3,  # world, body frame origin [m]
    "head_velocity": 3,  # world [m/s]
    "head_orientation": 4,  # (x, y, z, w)
    "head_angular_velocity": 3,  # world [rad/s]
    "pitch": 1,  # [rad] about +y
    "contact_force_true": 2,  # the engine's wheel-ground normal force [N]
    "contact_true": 2,  # 1 when the engine reports wheel-ground contact
    "joint_positions": "joints",  # [rad] model order and signs, true
    "joint_velocities": "joints",  # [rad/s]
    "joint_torques": "joints",  # applied [N m]
    "wheel_position": 6,  # world position of each wheel centre (left xyz, right xyz)
    "contact_force_vector_true": 6,  # the engine's ground-on-wheel force, world (left, right)
}
# Channels derived after the run from the recorded ones.
DERIVED = {
    "leg_length": 2,  # [m] actual, from the true knee angles
    "terrain_height": 2,  # [m] under each wheel centre
}


def truth_widths(joints: int) -> dict[str, int]:
    """``TRUTH`` with the joint channels' width resolved."""
    return {
        name: joints if width == "joints" else cast(int, width) for name, width in TRUTH.items()
    }


def log_widths(joints: int, controller_channels: dict[str, int]) -> dict[str, int]:
    """Every recorded channel's width, in row order: truth, then the controller's.

    A controller channel with a truth channel's name, or a width that is not a
    positive integer, is refused.
    """
    widths = truth_widths(joints)
    for name, width in controller_channels.items():
        if name in widths or name in DERIVED:
            raise ParameterError(
                f"the controller declares log channel {name!r}, which the runner records "
                f"itself; allowed: any name but {', '.join([*widths, *DERIVED])}"
            )
        if not isinstance(width, int) or isinstance(width, bool) or width < 1:
            raise ParameterError(
                f"log channel {name!r} must have an integer width >= 1, got {width!r}"
            )
        widths[name] = width
    return widths


def _channels(
    robot: RobotModel, terrain: Terrain, rows: np.ndarray, widths: dict[str, int]
) -> dict[str, np.ndarray]:
    """Split the recorded rows into channels and add the derived ones."""
    channels = {}
    column = 0
    for name, width in widths.items():
        block = rows[:, column : column + width]
        channels[name] = block[:, 0].copy() if width == 1 else block.copy()
        column += width
    knees = robot.knee_angles(channels["joint_positions"])
    channels["leg_length"] = np.fromiter(
        map(robot.planar_leg.leg_length, knees.ravel()), float, knees.size
    ).reshape(knees.shape)
    wheels = channels["wheel_position"]
    channels["terrain_height"] = (
        np.column_stack(
            [terrain.height(wheels[:, 0], wheels[:, 1]), terrain.height(wheels[:, 3], wheels[:, 4])]
        )
        if len(wheels)
        else np.zeros((0, 2))
    )
    return channels


class Simulation:
    """One world, one controller, stepped at the control rate."""

    def __init__(
        self,
        robot: RobotModel,
        terrain: Terrain,
        params: RunParameters,
        controller: str,
        gui: bool = False,
    ) -> None:
        """``controller``: a registered controller's name, built with ``params.controller``."""
        self.robot = robot
        self.terrain = terrain
        self.parameters = params
        self.controller_name = controller
        self.controller: Controller = make_controller(controller, robot, params.controller)
        # "" when the step runs compiled, else why it runs on the Python path
        self.python_path_reason = "world.compiled is false"
        self._compiled: CompiledController | None = None
        if params.world.compiled:  # numba's import and the kernels' load only when asked
            from .compiled import compiled_controller

            self.python_path_reason = compiled_controller.unsupported(self.controller)
            if not self.python_path_reason:
                compiled = compiled_controller.CompiledController(self.controller)
                self.controller = self._compiled = compiled
        declared = dict(self.controller.log_channels)
        self.widths = log_widths(len(robot.joint_names()), declared)
        self.row_width = sum(self.widths.values())
        self._controller_width = sum(declared.values())
        self.backend: SimulatorBackend = create_backend(robot, terrain, params.world, gui=gui)
        self.sensors = Sensors(params.sensors, params.scenario.seed, len(robot.joint_names()))
        self._gravity = params.world.gravity
        self._dt = params.world.time_step
        self._applied = (0.0,) * len(robot.joint_names())
        # The motors as the run's actuator parameters say: no engine applies more.
        self._motors = actuator_model(robot, params.actuators)
        scenario = params.scenario
        self._disturbed = scenario.push_duration > 0.0 or scenario.lift_height > 0.0
        self._corners = robot.body_corners()
        self._corner_list = [tuple(map(float, corner)) for corner in self._corners]
        self._ground_top = highest_ground(terrain, params.world.heightfield_width)
        self._previous_velocity: tuple[float, float, float] | None = None
        self._place_robot()
        self.time = 0.0
        self.steps = 0
        self.status = "completed"
        # [m] the axle's x that ends the run on arrival (scenario.extra_time), or inf
        self._arrival_x = scenario.arrival_x(terrain) if scenario.ends_on_arrival() else math.inf
        self.arrived = False
        # "" when the steps run in the compiled loop, else why they run one by one from Python
        self.python_loop_reason = self.python_path_reason or "world.compiled is false"
        self._loop: MujocoLoop | None = None
        if self._compiled is not None:
            from .compiled import mujoco_loop

            self.python_loop_reason = mujoco_loop.unsupported(self.controller, self.backend)
            if not self.python_loop_reason:
                run = mujoco_loop.LoopRun(
                    params=params,
                    motors=self._motors,
                    corners=tuple(cast(tuple[float, float, float], c) for c in self._corner_list),
                    ground_top=self._ground_top,
                    arrival_x=self._arrival_x,
                    fall_check_period=FALL_CHECK_PERIOD,
                    disturbed=self._disturbed,
                    row_width=self.row_width,
                    columns=self.columns,
                    body_down=self._body_below_ground,
                )
                loop = mujoco_loop.MujocoLoop(self.controller, self.backend, self.sensors, run)
                self._loop = loop

    @property
    def physics_seconds(self) -> float:
        """Wall time [s] spent inside the engine's step."""
        return self.backend.physics_seconds

    def columns(self, channel: str) -> slice:
        """Where ``channel`` sits in a row that :meth:`step` returns."""
        start = 0
        for name, width in self.widths.items():
            if name == channel:
                return slice(start, start + width)
            start += width
        raise ParameterError(f"no recorded channel {channel!r}; recorded: {', '.join(self.widths)}")

    def _place_robot(self) -> None:
        robot, scenario = self.robot, self.parameters.scenario
        stance = balanced_stance(robot, scenario.leg_length)
        model, data = robot.model, robot.model.createData()
        pin.framesForwardKinematics(model, data, stance.q)
        axle_x = np.mean(
            [data.oMf[leg.wheel_center_frame_id].translation[0] for leg in robot.legs.values()]
        )
        position = stance.q[:3] - np.array([axle_x, 0.0, -scenario.drop_height])
        wheels = {leg.wheel_joint_id for leg in robot.legs.values()}
        angles = []
        for name in robot.joint_names():
            joint_id = model.getJointId(name)
            wheel = joint_id in wheels
            angles.append(0.0 if wheel else float(stance.q[model.joints[joint_id].idx_q]))
        self.backend.place(tuple(position), tuple(stance.q[3:7]), angles)
        self.controller.reset()

    def close(self) -> None:
        """Close the engine."""
        self.backend.close()

    def step(self) -> tuple[float, ...] | None:
        """Sense, control, actuate, step the physics.

        Returns this step's row of the recorded channels (``self.widths``'
        order), or None when the run must end (``self.status`` says why).
        """
        backend = self.backend
        dt = self._dt
        scenario = self.parameters.scenario
        positions, velocities, head_position, head_orientation, velocity, angular = backend.state()
        r = rotation_from_quaternion(head_orientation)
        wx, wy, wz = angular
        previous = self._previous_velocity
        if previous is None:
            ax = ay = 0.0
            az = self._gravity
        else:
            ax = (velocity[0] - previous[0]) / dt
            ay = (velocity[1] - previous[1]) / dt
            az = (velocity[2] - previous[2]) / dt + self._gravity
        self._previous_velocity = velocity
        # World vectors into the body frame: R^T v, R row-major.
        specific_force = (
            r[0] * ax + r[3] * ay + r[6] * az,
            r[1] * ax + r[4] * ay + r[7] * az,
            r[2] * ax + r[5] * ay + r[8] * az,
        )
        gyro = (
            r[0] * wx + r[3] * wy + r[6] * wz,
            r[1] * wx + r[4] * wy + r[7] * wz,
            r[2] * wx + r[5] * wy + r[8] * wz,
        )
        speed_command = scenario.speed_command(self.time)
        if self._compiled is None:
            observation = self.sensors.read(
                positions,
                velocities,
                self._applied,
                head_orientation,
                gyro,
                specific_force,
                speed_command,
                scenario.leg_length,
            )
            command = self.controller.step(observation, dt)
        else:  # the sensor model and the controller in one compiled call
            command = self._compiled.sense_and_step(
                self.sensors,
                (
                    *positions,
                    *velocities,
                    *self._applied,
                    *head_orientation,
                    *gyro,
                    *specific_force,
                ),
                speed_command,
                scenario.leg_length,
                dt,
            )
        torques, log = command.joint_torques, command.log
        if len(log) != self._controller_width or len(torques) != len(positions):
            raise ParameterError(
                f"controller {self.controller_name!r} returned {len(torques)} joint torques "
                f"and {len(log)} log values; the robot has {len(positions)} joints and its "
                f"log_channels declare {self._controller_width} values"
            )
        torques = self._motors.clip(torques, velocities)
        self._applied = torques
        if self._disturbed:
            self._disturb(scenario)
        backend.step(torques)
        normal, touch, vector, _ = backend.contacts()
        left_centre, right_centre = backend.wheel_centres()
        self.time += dt
        self.steps += 1
        if not math.isfinite(sum(positions) + sum(velocity)):
            self.status = "diverged"
            return None
        pitch = math.atan2(-r[6], r[8])
        if pitched_over(pitch, scenario.max_pitch) or (
            self.steps % FALL_CHECK_PERIOD == 0
            and self._body_below_ground(head_position, r, left_centre, right_centre)
        ):
            self.status = "fell"
        elif 0.5 * (left_centre[0] + right_centre[0]) > self._arrival_x:
            self.arrived = True
        return (
            self.time,
            speed_command,
            *head_position,
            *velocity,
            *head_orientation,
            *angular,
            pitch,
            *normal,
            *touch,
            *positions,
            *velocities,
            *torques,
            *left_centre,
            *right_centre,
            *vector,
            *log,
        )

    def run_steps(
        self, steps: int, progress: Callable[[int, int], None] | None = None
    ) -> np.ndarray:
        """Up to ``steps`` steps, until the run ends; the recorded rows (one per step).

        In the compiled loop when there is one (``python_loop_reason`` is ""), else
        :meth:`step` by step. Ctrl-C ends the run with status ``interrupted``, its rows kept.
        """
        if self._loop is not None:
            recorded, end = self._loop.run(steps, progress)
            self.status, self.arrived, self.time, self.steps = (
                end.status, end.arrived, end.time, end.steps,
            )  # fmt: skip
            return recorded
        rows = array("d")
        try:
            for k in range(steps):
                row = self.step()
                if row is not None:
                    rows.extend(row)
                if self.status != "completed" or self.arrived:
                    break
                if progress is not None and k % 100 == 0:
                    progress(k, steps)
        except KeyboardInterrupt:  # Ctrl-C: keep what was run, say so in the status
            self.status = "interrupted"
        return np.frombuffer(rows, dtype=np.float64).reshape(-1, self.row_width)

    def _disturb(self, scenario: ScenarioParameters) -> None:
        """Set the scenario's push and the lifting hand for the coming step."""
        push = scenario.push_at(self.time)
        if push is not None:
            self.backend.push(push)
        held = scenario.lift_at(self.time)
        if held is None:
            self.backend.release()
        else:
            self.backend.hold(*held)

    def _body_below_ground(
        self,
        position: tuple[float, ...],
        rotation: tuple[float, ...],
        left_wheel: tuple[float, ...],
        right_wheel: tuple[float, ...],
    ) -> bool:
        """The body box down on the terrain (``run_status.body_down``).

        The corners' heights in plain floats first: while the lowest is above
        the highest ground anywhere (nearly always), the terrain is not asked.
        """
        z, r6, r7, r8 = position[2], rotation[6], rotation[7], rotation[8]
        lowest = min(z + r6 * cx + r7 * cy + r8 * cz for cx, cy, cz in self._corner_list)
        if lowest > self._ground_top:
            return False
        matrix = np.asarray(rotation).reshape(3, 3)
        corners = np.asarray(position) + self._corners @ matrix.T
        terrain = self.terrain
        wheels = terrain.height(
            np.array([left_wheel[0], right_wheel[0]]), np.array([left_wheel[1], right_wheel[1]])
        )
        return body_down(
            corners[:, 2],
            terrain.height(corners[:, 0], corners[:, 1]),
            float(np.max(wheels)),
            math.acos(min(max(r8, -1.0), 1.0)),
        )


def log_bytes(params: RunParameters, terrain: Terrain, row_width: int) -> int:
    """[B] the log of a run of ``params`` on ``terrain`` will hold."""
    steps = round(params.scenario.duration_for(terrain) / params.world.time_step)
    return steps * row_width * 8


def check_log_size(params: RunParameters, terrain: Terrain, row_width: int) -> None:
    """A :class:`ParameterError` for a run whose log would exceed ``log.max_bytes``."""
    needed = log_bytes(params, terrain, row_width)
    limit = params.log.max_bytes
    if needed > limit:
        rate = 1.0 / params.world.time_step
        longest = limit / (row_width * 8 * rate)
        duration = params.scenario.duration_for(terrain)
        raise ParameterError(
            f"a run of {duration:g} s logs {needed / 2**20:.0f} MiB ({row_width} values a step "
            f"at {rate:g} Hz); the log holds at most log.max_bytes = {limit / 2**20:.0f} MiB, "
            f"about {longest:.0f} s: shorten the run or raise log.max_bytes"
        )


def check_run(robot: RobotModel, terrain: Terrain, params: RunParameters, controller: str) -> None:
    """What can be known before the engine starts.

    The controller builds, its log channels are valid, the log fits ``log.max_bytes`` and the ground
    ``world.max_ground_samples``.
    """
    built = make_controller(controller, robot, params.controller)
    widths = log_widths(len(robot.joint_names()), dict(built.log_channels))
    check_log_size(params, terrain, sum(widths.values()))
    check_ground_size(terrain, params.world)


def run(
    terrain: Terrain | str | Path = "flat",
    controller: str = "baseline",
    overrides: dict[str, object] | None = None,
    robot: RobotModel | None = None,
    progress: Callable[[int, int], None] | None = None,
    gui: bool = False,
) -> RunLog:
    """Run one scenario; ``overrides`` set parameters by dotted name (``RunParameters``).

    Ctrl-C ends the run early with status ``interrupted``; its log holds every
    step run so far.
    """
    robot, terrain, params = prepare_run(terrain, controller, overrides, robot)
    steps = round(params.scenario.duration_for(terrain) / params.world.time_step)
    simulation = Simulation(robot, terrain, params, controller, gui=gui)
    try:
        check_log_size(params, terrain, simulation.row_width)
        recorded = simulation.run_steps(steps, progress)
    finally:
        simulation.close()
    channels = _channels(robot, terrain, recorded, simulation.widths)
    status = simulation.status
    if status == "completed":
        wheels = channels["wheel_position"]
        status = drive_status(
            channels["time"],
            0.5 * (wheels[:, 0] + wheels[:, 3]),
            channels["speed_command"],
            terrain,
        )
    metadata = {
        "controller": controller,
        "controller_channels": dict(simulation.controller.log_channels),
        "terrain": {"kind": terrain.kind, **cast(dict, _plain(dataclasses.asdict(terrain)))},
        "parameters": _plain(dataclasses.asdict(params)),
        "overrides": {k: str(v) for k, v in (overrides or {}).items()},
        "seed": params.scenario.seed,
        "urdf": str(robot.urdf_path),
        "robot": {
            "name": robot.name,
            "urdf": str(robot.urdf_path),
            "description": None if robot.description.source == TREE else robot.description.source,
        },
        "simulator": {
            "engine": simulation.backend.engine,
            "version": simulation.backend.version,
            "ground": simulation.backend.ground_kind,
            "time_step": params.world.time_step,
        },
        # which path ran the controller's step: "compiled", or "python" and why
        "step": {
            "path": "python" if simulation.python_path_reason else "compiled",
            "python_path_reason": simulation.python_path_reason,
            # and the loop around it: "compiled" (one call per chunk of steps), or "python"
            "loop": "python" if simulation.python_loop_reason else "compiled",
            "python_loop_reason": simulation.python_loop_reason,
        },
        "versions": {"python": platform.python_version(), **package_versions(LOGGED_PACKAGES)},
        "git_revision": git_revision(),
        "channels": {
            **simulation.widths,
            **DERIVED,
        },
    }
    if progress is not None:
        progress(steps, steps)
    return RunLog(channels, metadata, status)


def _plain(value: object) -> object:
    """JSON-friendly copy of a parameter tree."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return value
