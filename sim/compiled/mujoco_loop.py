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

import numpy as np

from wbr_dyn.exceptions import ParameterError

from ..backends.mujoco_backend import MujocoBackend
from ..backends.mujoco_model import contact_sensor
from ..runner import FALL_CHECK_PERIOD, Simulation
from . import loop_kernel as lk
from .compiled_controller import CompiledController, bad_command
from .mujoco_calls import step_addresses
from .packing import motor_arrays

CHUNK = 250  # [steps] between the loop's returns to Python (progress, Ctrl-C)


def unsupported(simulation: Simulation) -> str:
    """Why ``simulation`` runs the per-step loop ("" when the compiled loop can run it)."""
    if not isinstance(simulation.controller, CompiledController):
        return "the controller's step is not compiled"
    if not isinstance(simulation.backend, MujocoBackend):
        return f"{simulation.backend.engine} is called from Python every step"
    if step_addresses() is None:
        return "MuJoCo's library was not found beside its Python bindings"
    return ""


class MujocoLoop:
    """The compiled loop of one :class:`~sim.runner.Simulation` that :func:`unsupported` accepts."""

    def __init__(self, simulation: Simulation) -> None:
        reason = unsupported(simulation)
        if reason:
            raise ParameterError(f"no compiled loop: {reason}")
        self._simulation = simulation
        backend = simulation.backend
        assert isinstance(backend, MujocoBackend)  # unsupported() said so
        controller = simulation.controller
        assert isinstance(controller, CompiledController)
        model, data = backend.model, backend.data
        addresses = step_addresses()
        assert addresses is not None
        self._calls = np.array([*addresses, model._address, data._address], dtype=np.int64)
        # MuJoCo's arrays: views that live as long as the data
        self._views = (data.qpos, data.qvel, data.xmat, data.xpos, data.ctrl, data.sensordata)
        self._disturbances = (
            data.xquat, data.xfrc_applied, data.mocap_pos, data.mocap_quat, data.eq_active,
        )  # fmt: skip
        n = len(simulation.robot.joint_names())
        sensors = [model.sensor(contact_sensor(side)).id for side in ("left", "right")]
        slots = int(model.sensor_dim[sensors[0]]) // lk.SLOT_WIDTH
        self._links = np.array(
            [n, backend._base, *backend._wheel_bodies, *model.sensor_adr[sensors], slots,
             backend._hand_mocap, 0, int(simulation._disturbed), *backend._qpos_joints,
             *backend._qvel_joints],
            dtype=np.int64,
        )  # fmt: skip
        params = simulation.parameters
        corners = [value for corner in simulation._corner_list for value in corner]
        self._world = np.array(
            [
                params.world.time_step,
                params.world.gravity,
                params.scenario.leg_length,
                params.scenario.max_pitch,
                simulation._ground_top,
                simulation._arrival_x,
                float(FALL_CHECK_PERIOD),
                float(len(simulation._corner_list)),
                *corners,
            ]
        )
        self._glue = np.zeros(lk.G_APPLIED + n)
        self._motors = motor_arrays(simulation._motors)
        (
            self._params, self._indices, self._state, self._ring, self._ring_state, self._true,
            self._observation, self._torques, self._log,
        ) = controller.loop_arrays(simulation.sensors, params.world.time_step)  # fmt: skip
        self._contacts = np.zeros(lk.CONTACTS_WIDTH)

    def run(self, steps: int, progress: Callable[[int, int], None] | None = None) -> np.ndarray:
        """Up to ``steps`` steps from the start, until the run ends; the recorded rows.

        Sets the simulation's ``status``, ``arrived``, ``time`` and ``steps`` as its
        per-step loop would; Ctrl-C ends the run with status ``interrupted``.
        """
        simulation = self._simulation
        rows = np.empty((steps, simulation.row_width))
        glue = self._glue
        try:
            while int(glue[lk.G_NEXT]) < steps and not self._chunk(rows, steps):
                if progress is not None:
                    progress(int(glue[lk.G_NEXT]), steps)
        except KeyboardInterrupt:
            simulation.status = "interrupted"
        simulation.time = float(glue[lk.G_TIME])
        simulation.steps = int(glue[lk.G_STEPS])
        return rows[: int(glue[lk.G_RECORDED])]

    def _chunk(self, rows: np.ndarray, steps: int) -> bool:
        """The next chunk of steps; True when the run has ended."""
        simulation = self._simulation
        glue = self._glue
        first = int(glue[lk.G_NEXT])
        end = min(first + CHUNK, steps)
        noise = simulation.sensors.rows(end - first)
        scenario, dt = simulation.parameters.scenario, simulation.parameters.world.time_step
        time = float(glue[lk.G_TIME])
        speeds = np.empty(end - first)
        pushes = np.zeros((end - first, lk.PUSH_WIDTH))
        lifts = np.zeros((end - first, lk.LIFT_WIDTH))
        for index in range(end - first):
            speeds[index] = scenario.speed_command(time)
            if simulation._disturbed:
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
                normal, touch, force, point = simulation.backend._read_contacts()  # type: ignore[attr-defined]
                self._contacts[:] = (*normal, *touch, *force, *point)
            elif code == lk.GROUND_CHECK:
                if self._body_down(rows[int(glue[lk.G_NEXT]) - 1]):
                    simulation.status = "fell"
                    return True
                if glue[lk.G_ARRIVED]:
                    simulation.arrived = True
                    return True
            else:
                break
        if code == lk.BAD:
            raise bad_command(simulation.parameters.scenario.leg_length)
        if code == lk.FELL:
            simulation.status = "fell"
        elif code == lk.DIVERGED:
            simulation.status = "diverged"
        elif code == lk.ARRIVED:
            simulation.arrived = True
        return code != lk.CHUNK_DONE

    def _body_down(self, row: np.ndarray) -> bool:
        """The runner's terrain check of the body box, on a step's row."""
        simulation = self._simulation
        wheels = row[simulation.columns("wheel_position")].tolist()
        rotation = self._glue[lk.G_ROTATION : lk.G_ROTATION + 9]
        return simulation._body_below_ground(
            tuple(row[simulation.columns("head_position")].tolist()),
            tuple(rotation.tolist()),
            tuple(wheels[:3]),
            tuple(wheels[3:]),
        )
