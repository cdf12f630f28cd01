"""The two engines against Pinocchio and against each other (``wbr engines``).

- Static stance: the robot placed in Pinocchio's balanced stance
  (``wbr_dyn.model.static_stance``) at three leg lengths, its joints given
  the stance's torques, the legs held there by a stiff joint-space PD (zero
  at the stance, so it adds nothing to the forces once settled), and the
  wheel contact forces averaged after the tyre has settled, against the
  stance's contact forces.
- A drop: the baseline standing, released 10 cm above the ground.
- A coast-down: the baseline driving to 0.5 m/s on flat ground, then
  commanded back to a stop.

The drop and the coast-down run in both engines; ``analysis.engines.engine_comparison``
compares their logs.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from analysis.engines.engine_comparison import (
    engine_check_results,
    plot_engine_runs,
    write_engine_check,
)
from analysis.output.tables import table
from wbr_dyn.model.robot_model import RobotModel, load_robot_model
from wbr_dyn.model.standing_range import standing_leg_range
from wbr_dyn.model.static_stance import balanced_stance
from wbr_dyn.paths import default_urdf_path
from wbr_dyn.run_log import RunLog

from .experiments import Experiment, run_experiments
from .runner import Simulation
from .scenario import prepare_run
from .world_parameters import SIMULATORS

STANCE_FRACTIONS = (0.75, 1.0, 1.25)  # of the nominal leg length, within reach
HOLD_STEPS = 400  # steps of each stance check
AVERAGE_FROM = 200  # the forces are averaged from this step on (the tyre has settled)
HOLD_STIFFNESS = 400.0  # [N m/rad] hips and knees held at the stance
HOLD_DAMPING = 8.0  # [N m s/rad]
# The runs both engines make: name -> overrides (the baseline on flat ground).
ENGINE_RUNS = {
    "drop": {"scenario.drop_height": 0.1, "scenario.speed": 0.0, "scenario.duration": 2.5},
    "coast": {"scenario.speed": 0.5, "scenario.stop_time": 5.0, "scenario.duration": 9.0},
}


@dataclass(frozen=True)
class StanceCheck:
    """One engine's wheel contact forces in the static stance, against Pinocchio's."""

    simulator: str
    leg_length: float  # [m]
    reference: tuple[float, ...]  # [N] ground on wheel, world (left xyz, right xyz)
    measured: tuple[float, ...]  # [N] the engine's, averaged
    error: float  # [N] largest |measured - reference| of any wheel and axis
    sink: float  # [m] mean axle height over the ground, less the wheel radius


def stance_leg_lengths(robot: RobotModel) -> tuple[float, ...]:
    """[m] the checked leg lengths: ``STANCE_FRACTIONS`` of the nominal, within reach."""
    low, high = standing_leg_range(robot)
    nominal = robot.nominal_leg_length()
    return tuple(float(np.clip(f * nominal, low, high)) for f in STANCE_FRACTIONS)


def stance_check(robot: RobotModel, simulator: str, leg_length: float) -> StanceCheck:
    """The static stance at ``leg_length`` [m] in ``simulator``."""
    overrides = {"world.simulator": simulator, "scenario.leg_length": leg_length}
    robot, terrain, params = prepare_run("flat", "baseline", overrides, robot)
    stance = balanced_stance(robot, leg_length)
    model = robot.model
    names = robot.joint_names()
    torque = np.zeros(model.nv)
    for side, leg in robot.legs.items():
        hip, knee, wheel = stance.joint_torques[side]
        torque[leg.hip_v_index] = leg.hip_sign * hip
        torque[leg.knee_v_index] = leg.knee_sign * knee
        torque[leg.wheel_v_index] = leg.wheel_sign * wheel
    feedforward = np.array([torque[model.joints[model.getJointId(n)].idx_v] for n in names])
    wheels = {model.names[leg.wheel_joint_id] for leg in robot.legs.values()}
    held = np.array([name not in wheels for name in names])
    simulation = Simulation(robot, terrain, params, "baseline")
    backend = simulation.backend
    try:
        target = np.array(backend.state().joint_positions)
        forces, heights = [], []
        for step in range(HOLD_STEPS):
            state = backend.state()
            hold = HOLD_STIFFNESS * (target - state.joint_positions) - HOLD_DAMPING * np.asarray(
                state.joint_velocities
            )
            backend.step(tuple((feedforward + np.where(held, hold, 0.0)).tolist()))
            if step >= AVERAGE_FROM:
                forces.append(backend.contacts().force)
                left, right = backend.wheel_centres()
                heights.append(0.5 * (left[2] + right[2]))
    finally:
        simulation.close()
    reference = np.concatenate([stance.contact_forces["left"], stance.contact_forces["right"]])
    measured = np.mean(forces, axis=0)
    return StanceCheck(
        simulator,
        leg_length,
        tuple(reference.tolist()),
        tuple(measured.tolist()),
        float(np.max(np.abs(measured - reference))),
        float(np.mean(heights)) - robot.parameters.wheel_radius,
    )


def stance_checks(robot: RobotModel) -> list[StanceCheck]:
    """Every engine at every checked leg length."""
    return [
        stance_check(robot, simulator, length)
        for simulator in SIMULATORS
        for length in stance_leg_lengths(robot)
    ]


def engine_runs(workers: int | None = None, show_progress: bool = True) -> dict[str, RunLog]:
    """``ENGINE_RUNS`` in every engine, keyed ``flat/baseline/<run>-<engine>``."""
    experiments = [
        Experiment(
            "flat", "baseline", {**overrides, "world.simulator": simulator}, f"{name}-{simulator}"
        )
        for name, overrides in ENGINE_RUNS.items()
        for simulator in SIMULATORS
    ]
    return run_experiments(experiments, workers, show_progress)


def engine_check(
    out: Path, workers: int | None = None, robot: RobotModel | None = None
) -> tuple[Path, str]:
    """Every check, written to ``out/engines.json`` and ``out/engines.png``.

    (the JSON's path, a console summary).
    """
    robot = robot or load_robot_model(default_urdf_path())
    stance = stance_checks(robot)
    logs = engine_runs(workers)
    runs = {
        name: {simulator: logs[f"flat/baseline/{name}-{simulator}"] for simulator in SIMULATORS}
        for name in ENGINE_RUNS
    }
    stop_time = float(ENGINE_RUNS["coast"]["scenario.stop_time"])
    results = engine_check_results(stance, runs, stop_time)
    out.mkdir(parents=True, exist_ok=True)
    path = write_engine_check(results, out / "engines.json")
    plot_engine_runs(runs, out / "engines.png")
    rows = [
        (c.simulator, f"{c.leg_length:.3f}", f"{c.error:.3f}", f"{1000 * c.sink:.2f}")
        for c in stance
    ]
    text = table(rows, ("engine", "leg length [m]", "force error [N]", "tyre sink [mm]"))
    for name, difference in results["differences"].items():
        text += (
            f"\n{name}: head z differs by {1000 * difference['head_z_rms_m']:.2f} mm RMS "
            f"({1000 * difference['head_z_max_m']:.2f} mm at most), forward speed by "
            f"{difference['head_speed_rms_mps']:.4f} m/s RMS"
        )
    return path, text
