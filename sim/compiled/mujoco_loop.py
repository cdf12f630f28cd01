"""A run's steps in MuJoCo as compiled chunks: ``MujocoLoop(simulation).run(steps)``.

The runner's per-step work (:meth:`~sim.runner.Simulation.step`: the state, the IMU,
the sensor model, the controller, the motors, the disturbances, the physics, the
contacts, the log row and the run's end) runs in :func:`.loop_kernel.run_loop`, which
calls MuJoCo's ``mj_step2`` and ``mj_step1`` itself: one Python call per chunk of
:data:`CHUNK` steps instead of a dozen per step. Python keeps what it alone can do:
each chunk's noise rows, speed commands and disturbances (the push, the lifting hand),
from the same generator and the same scenario as the per-step path; a wheel's contacts
when they overflow its contact sensor; the terrain's verdict when the body gets low;
the progress and Ctrl-C. :func:`unsupported` says why a run keeps the per-step loop.
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from wbr_dyn.control.controller import Controller
from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model.actuators import ActuatorModel

from ..backends.backend import SimulatorBackend
from ..backends.mujoco_backend import MujocoBackend
from ..backends.mujoco_model import contact_sensor
from ..scenario import RunParameters
from ..sensors import Sensors
from . import loop_kernel as lk
from .compiled_controller import CompiledController, bad_command
from .mujoco_calls import step_addresses
from .packing import motor_arrays

CHUNK = 250  # [steps] between the loop's returns to Python (progress, Ctrl-C)


Vector = tuple[float, ...]


@dataclass(frozen=True)
class LoopRun:
    """What the runner knows of a run that the loop needs (``sim.runner.Simulation``'s)."""

    params: RunParameters
    motors: ActuatorModel  # the run's motors, which no engine exceeds
    corners: tuple[tuple[float, float, float], ...]  # [m] the body box's, body frame
    ground_top: float  # [m] the highest ground anywhere
    arrival_x: float  # [m] the axle's x that ends the run on arrival, or inf
    fall_check_period: int  # [steps] between the body box's checks
    disturbed: bool  # the scenario pushes or lifts
    row_width: int
    columns: Callable[[str], slice]  # a channel's columns in a row
    # (head position, rotation row-major, left wheel, right wheel) -> the body is down
    body_down: Callable[[Vector, Vector, Vector, Vector], bool]


@dataclass(frozen=True)
class LoopEnd:
    """How the loop ended: the runner's status, arrival, time [s] and steps."""

    status: str
    arrived: bool
    time: float
    steps: int


def unsupported(controller: Controller, backend: SimulatorBackend) -> str:
    """Why a run of ``controller`` in ``backend`` keeps the per-step loop ("" if it need not)."""
    if not isinstance(controller, CompiledController):
        return "the controller's step is not compiled"
    if not isinstance(backend, MujocoBackend):
        return f"{backend.engine} is called from Python every step"
    if step_addresses() is None:
        return "MuJoCo's library was not found beside its Python bindings"
    return ""


class MujocoLoop:
    """The compiled loop of one run that :func:`unsupported` accepts."""

    def __init__(
        self, controller: Controller, backend: SimulatorBackend, sensors: Sensors, run: LoopRun
    ) -> None:
        reason = unsupported(controller, backend)
        if reason:
            raise ParameterError(f"no compiled loop: {reason}")
        assert isinstance(backend, MujocoBackend)  # unsupported() said so
        assert isinstance(controller, CompiledController)
        self._backend, self._sensors, self._run = backend, sensors, run
        model, data = backend.model, backend.data
        addresses = step_addresses()
        assert addresses is not None
        self._calls = np.array([*addresses, model._address, data._address], dtype=np.int64)
        # MuJoCo's arrays: views that live as long as the data
        self._views = (data.qpos, data.qvel, data.xmat, data.xpos, data.ctrl, data.sensordata)
        self._disturbances = (
            data.xquat, data.xfrc_applied, data.mocap_pos, data.mocap_quat, data.eq_active,
        )  # fmt: skip
        n = len(backend._qpos_joints)
        sensor_ids = [model.sensor(contact_sensor(side)).id for side in ("left", "right")]
        slots = int(model.sensor_dim[sensor_ids[0]]) // lk.SLOT_WIDTH
        self._links = np.array(
            [n, backend._base, *backend._wheel_bodies, *model.sensor_adr[sensor_ids], slots,
             backend._hand_mocap, 0, int(run.disturbed), *backend._qpos_joints,
             *backend._qvel_joints],
            dtype=np.int64,
        )  # fmt: skip
        params = run.params
        self._world = np.array(
            [
                params.world.time_step,
                params.world.gravity,
                params.scenario.leg_length,
                params.scenario.max_pitch,
                run.ground_top,
                run.arrival_x,
                float(run.fall_check_period),
                float(len(run.corners)),
                *(value for corner in run.corners for value in corner),
            ]
        )
        self._glue = np.zeros(lk.G_APPLIED + n)
        self._motors = motor_arrays(run.motors)
        (
            self._params, self._indices, self._state, self._ring, self._ring_state, self._true,
            self._observation, self._torques, self._log,
        ) = controller.loop_arrays(sensors, params.world.time_step)  # fmt: skip
        self._contacts = np.zeros(lk.CONTACTS_WIDTH)
        self._status, self._arrived = "completed", False

    def run(
        self, steps: int, progress: Callable[[int, int], None] | None = None
    ) -> tuple[np.ndarray, LoopEnd]:
        """Up to ``steps`` steps from the start, until the run ends: the recorded rows, the end.

        The end as the per-step loop would leave it; Ctrl-C ends the run as ``interrupted``.
        """
        rows = np.empty((steps, self._run.row_width))
        glue = self._glue
        try:
            while int(glue[lk.G_NEXT]) < steps and not self._chunk(rows, steps):
                if progress is not None:
                    progress(int(glue[lk.G_NEXT]), steps)
        except KeyboardInterrupt:
            self._status = "interrupted"
        end = LoopEnd(self._status, self._arrived, float(glue[lk.G_TIME]), int(glue[lk.G_STEPS]))
        return rows[: int(glue[lk.G_RECORDED])], end

    def _chunk(self, rows: np.ndarray, steps: int) -> bool:
        """The next chunk of steps; True when the run has ended."""
        glue = self._glue
        first = int(glue[lk.G_NEXT])
        end = min(first + CHUNK, steps)
        noise = self._sensors.rows(end - first)
        scenario, dt = self._run.params.scenario, self._run.params.world.time_step
        time = float(glue[lk.G_TIME])
        speeds = np.empty(end - first)
        pushes = np.zeros((end - first, lk.PUSH_WIDTH))
        lifts = np.zeros((end - first, lk.LIFT_WIDTH))
        for index in range(end - first):
            speeds[index] = scenario.speed_command(time)
            if self._run.disturbed:
                push, held = scenario.push_at(time), scenario.lift_at(time)
                if push is not None:
                    pushes[index] = (1.0, *push)
                if held is not None:
                    lifts[index] = (1.0, *held)
            time += dt
        qpos, qvel, xmat, xpos, ctrl, sensordata = self._views
        xquat, xfrc_applied, mocap_pos, mocap_quat, eq_active = self._disturbances
        motor_params, motor_indices = self._motors
        while True:
            code = lk.run_loop(
                self._calls, qpos, qvel, xmat, xpos, ctrl, sensordata, xquat, xfrc_applied,
                mocap_pos, mocap_quat, eq_active, self._links, self._world, glue, self._params,
                self._indices, self._state, self._ring, self._ring_state, noise, speeds, pushes,
                lifts, first, motor_params, motor_indices, self._true, self._observation,
                self._torques, self._log, self._contacts, rows, end,
            )  # fmt: skip
            if code == lk.OVERFLOW:
                normal, touch, force, point = self._backend._read_contacts()
                self._contacts[:] = (*normal, *touch, *force, *point)
            elif code == lk.GROUND_CHECK:
                if self._body_down(rows[int(glue[lk.G_NEXT]) - 1]):
                    self._status = "fell"
                    return True
                if glue[lk.G_ARRIVED]:
                    self._arrived = True
                    return True
            else:
                break
        if code == lk.BAD:
            raise bad_command(self._run.params.scenario.leg_length)
        if code == lk.FELL:
            self._status = "fell"
        elif code == lk.DIVERGED:
            self._status = "diverged"
        elif code == lk.ARRIVED:
            self._arrived = True
        return code != lk.CHUNK_DONE

    def _body_down(self, row: np.ndarray) -> bool:
        """The runner's terrain check of the body box, on a step's row."""
        columns = self._run.columns
        wheels = row[columns("wheel_position")].tolist()
        rotation = self._glue[lk.G_ROTATION : lk.G_ROTATION + 9]
        return self._run.body_down(
            tuple(row[columns("head_position")].tolist()),
            tuple(rotation.tolist()),
            tuple(wheels[:3]),
            tuple(wheels[3:]),
        )
