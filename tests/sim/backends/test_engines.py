"""PyBullet and MuJoCo behind one interface: each against Pinocchio and the
terrain's height function, and the two against each other."""

import itertools
import re
from importlib import metadata

import numpy as np
import pinocchio as pin
import pytest
from click.testing import CliRunner

from analysis.engines.engine_comparison import coast_summary, difference, drop_summary
from analysis.model_checks.full_model_comparison import configurations
from sim.backends.ground import build_ground
from sim.backends.mujoco_backend import MujocoBackend, ground_error
from sim.cli import main
from sim.engine_check import ENGINE_RUNS, engine_runs, stance_check, stance_leg_lengths
from sim.runner import Simulation, run
from sim.scenario import prepare_run
from sim.world_parameters import SIMULATORS, WorldParameters
from wbr_dyn.control.controller import Command
from wbr_dyn.control.registry import register_controller
from wbr_dyn.exceptions import ParameterError, WbrDynError
from wbr_dyn.model.actuators import ActuatorParameters, actuator_model
from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.files import load_terrain
from wbr_dyn.terrain.kinds import GridTerrain


@pytest.mark.parametrize("fraction", [0, 1, 2])
@pytest.mark.parametrize("simulator", SIMULATORS)
def test_wheel_forces_match_pinocchios_static_stance_within_half_a_newton(
    any_robot, simulator, fraction
):
    """At three leg lengths, DIABLO and Upkie: the engine's ground-on-wheel forces,
    averaged once the tyre has settled, against the contact forces of Pinocchio's static
    stance."""
    length = stance_leg_lengths(any_robot)[fraction]
    check = stance_check(any_robot, simulator, length)
    assert check.error < 0.5
    assert sum(check.measured[2::3]) == pytest.approx(any_robot.parameters.weight, abs=1.0)


def _momentum(log: RunLog, robot, sample: int) -> np.ndarray:
    """[kg m/s] the robot's linear momentum at ``sample``, from Pinocchio's centre of mass
    velocity on the logged true state."""
    q, v = configurations(log, robot)
    data = robot.model.createData()
    pin.centerOfMass(robot.model, data, q[sample], v[sample])
    return robot.parameters.total_mass * data.vcom[0]


@pytest.mark.parametrize("simulator", SIMULATORS)
@pytest.mark.parametrize(
    ("name", "shape"), [("flat", "plane"), ("slope", "boxes"), ("slope", "heightfield")]
)
def test_logged_contact_forces_balance_the_robots_momentum(robot, simulator, name, shape):
    """Newton: the mean logged ground force over a drive = dp/dt + m g, on every ground.

    Row k holds the state at the start of step k and the contact forces during it, so
    the forces of rows s..e-1 change the momentum from row s's state to row e's.
    """
    overrides = {"scenario.duration": 6.0, "world.simulator": simulator}
    if shape != "plane":  # flat ground is always a plane
        overrides["world.ground_shape"] = shape
    log = run(name, "baseline", overrides)
    assert log.metadata["simulator"]["ground"] == shape
    start, end = 1500, len(log) - 1  # standing still, then the drive over the ramp
    elapsed = (end - start) * log.metadata["simulator"]["time_step"]
    needed = (_momentum(log, robot, end) - _momentum(log, robot, start)) / elapsed
    needed[2] += robot.parameters.weight
    forces = log["contact_force_vector_true"][start:end].reshape(-1, 2, 3).sum(axis=1)
    np.testing.assert_allclose(forces.mean(axis=0), needed, atol=0.5)
    assert abs(needed[0]) > 1.0  # the drive accelerates: friction carries a force


@pytest.mark.parametrize("shape", ["boxes", "heightfield"])
@pytest.mark.parametrize("name", ["slope", "rugged", "sine", "step"])
def test_mujoco_ground_matches_the_height_function(robot, name, shape):
    """Rays cast down onto MuJoCo's ground against the exact heights: the boxes are the
    polyline (the sine within box_tolerance of its samples, plus the chord error
    A (pi dx / wavelength)^2 / 2 = 15 um), as is the height field at its 1 cm spacing."""
    terrain = load_terrain(name)
    params = WorldParameters(simulator="mujoco", ground_shape=shape)
    backend = MujocoBackend(robot, terrain, params)
    assert backend.ground_kind == shape
    x = np.linspace(0.3, terrain.length + 1.0, 300)
    bound = (params.box_tolerance if shape == "boxes" else 0.0) + 3e-5
    assert ground_error(backend, terrain, x, np.full_like(x, 0.1)) < (
        bound if name == "sine" else 1e-8
    )


def test_mujoco_height_field_of_a_grid_at_its_samples(robot):
    """A terrain that varies across y: at the height field's own samples (random ones,
    every row but the edges), MuJoCo's ground is the grid's height, so its rows run along
    y and its columns along x."""
    rng = np.random.default_rng(0)
    heights = tuple(tuple(row) for row in rng.uniform(0.0, 0.03, (5, 8)))
    terrain = GridTerrain(start=0.5, heights=heights, spacing=(0.1, 0.1), origin=(0.5, -0.2))
    params = WorldParameters(simulator="mujoco")
    backend = MujocoBackend(robot, terrain, params)
    field = build_ground(terrain, params).field
    columns = rng.integers(0, len(field.x), 300)
    rows = rng.integers(1, len(field.y) - 1, 300)
    assert ground_error(backend, terrain, field.x[columns], field.y[rows]) < 1e-8


@pytest.fixture(scope="module")
def engine_logs():
    logs = engine_runs(workers=1, show_progress=False)
    return {
        name: {simulator: logs[f"flat/baseline/{name}-{simulator}"] for simulator in SIMULATORS}
        for name in ENGINE_RUNS
    }


def test_a_drop_lands_alike_in_both_engines(engine_logs):
    """Released 10 cm up: both land within 5 ms of each other and sink to within 1 mm of
    the same lowest head height; settled, the heads differ by the tyres' static sinks
    (PyBullet's 1e5 N/m spring against MuJoCo's harder soft constraint), within 0.2 mm."""
    pybullet, mujoco = engine_logs["drop"]["pybullet"], engine_logs["drop"]["mujoco"]
    a, b = drop_summary(pybullet), drop_summary(mujoco)
    assert pybullet.status == mujoco.status == "completed"
    assert abs(a["touchdown_s"] - b["touchdown_s"]) <= 0.005
    assert abs(a["lowest_head_z_m"] - b["lowest_head_z_m"]) < 1e-3
    sinks = [
        np.mean(log["wheel_position"][-500:, [2, 5]]) - log["terrain_height"][-500:].mean()
        for log in (pybullet, mujoco)
    ]
    assert (b["settled_head_z_m"] - a["settled_head_z_m"]) == pytest.approx(
        sinks[1] - sinks[0], abs=2e-4
    )


def test_a_drive_and_stop_runs_alike_in_both_engines(engine_logs):
    """To 0.5 m/s and back to a stop: the forward speeds differ by under 0.005 m/s RMS,
    the distances rolled after the stop by under 1 cm."""
    pybullet, mujoco = engine_logs["coast"]["pybullet"], engine_logs["coast"]["mujoco"]
    stop = ENGINE_RUNS["coast"]["scenario.stop_time"]
    a, b = coast_summary(pybullet, stop), coast_summary(mujoco, stop)
    assert difference(pybullet, mujoco)["head_speed_rms_mps"] < 0.005
    assert abs(a["stopping_distance_m"] - b["stopping_distance_m"]) < 0.01
    assert b["top_speed_mps"] == pytest.approx(0.5, abs=0.05)


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_the_log_names_its_engine_and_version(simulator):

    import pybullet  # noqa: F401  (its version is the package's)

    log = run("flat", "baseline", {"scenario.duration": 0.05, "world.simulator": simulator})
    engine = log.metadata["simulator"]
    assert engine["engine"] == simulator
    versions = {name: metadata.version(name) for name in SIMULATORS}
    assert engine["version"] == versions[simulator]
    assert log.engine == {"pybullet": "PyBullet", "mujoco": "MuJoCo"}[simulator]


def test_simulator_option_reaches_the_run(tmp_path):
    out = tmp_path / "run.npz"
    result = CliRunner().invoke(
        main,
        ["run", "--simulator", "mujoco", "--duration", "0.1", "--out", str(out)],
    )
    assert result.exit_code == 0, result.output
    assert RunLog.load(out).metadata["simulator"]["engine"] == "mujoco"
    bad = CliRunner().invoke(main, ["run", "--simulator", "ode", "--out", str(out)])
    assert bad.exit_code == 2 and "'ode' is not one of 'pybullet', 'mujoco'" in bad.output


def test_an_unknown_engine_or_engine_setting_is_refused():
    with pytest.raises(ParameterError, match="simulator must be one of 'pybullet', 'mujoco'"):
        prepare_run("flat", "baseline", {"world.simulator": "ode"})
    with pytest.raises(ParameterError, match="cone must be one of 'elliptic', 'pyramidal'"):
        prepare_run("flat", "baseline", {"world.mujoco.cone": "round"})
    with pytest.raises(ParameterError, match=re.escape("unknown parameter 'world.tyre_stiffness'")):
        prepare_run("flat", "baseline", {"world.tyre_stiffness": 1e5})


def test_wbr_replay_shows_a_mujoco_log_beside_a_pybullet_one(tmp_path):
    """The same drive in both engines, one scene: the replay reads only the log's
    channels, whichever engine wrote them."""
    paths = []
    for simulator in SIMULATORS:
        log = run("slope", "baseline", {"scenario.duration": 2.0, "world.simulator": simulator})
        paths.append(str(log.save(tmp_path / f"{simulator}.npz")))
    out = tmp_path / "engines.html"
    result = CliRunner().invoke(
        main, ["replay", paths[1], "--compare", paths[0], "--html", str(out)]
    )
    assert result.exit_code == 0, result.output
    assert out.stat().st_size > 100_000


class _CapturedError(WbrDynError):
    """Raised by the stand-in for ``run_experiments`` once it has the experiments."""


@pytest.mark.parametrize(
    ("target", "arguments"),
    [
        ("sim.reproduce.run_on", ["reproduce", "--no-sweep"]),
        ("sim.reproduce.run_on", ["compare", "--terrain", "slope"]),
        ("sim.faults.run_experiments", ["faults", "--controller", "baseline"]),
        ("sim.transmissibility.run_experiments", ["transmissibility", "--controllers", "baseline"]),
        ("sim.tune_k.run_experiments", ["tune-k"]),
    ],
)
def test_simulator_option_reaches_every_run_of_a_command(monkeypatch, tmp_path, target, arguments):
    """Each command that simulates passes --simulator to every run it sets up."""
    captured = []

    def capture(*args, **kwargs):
        captured.extend(next(a for a in args if isinstance(a, list)))
        raise _CapturedError("captured")

    monkeypatch.setattr(target, capture)
    result = CliRunner().invoke(
        main, [*arguments, "--simulator", "mujoco", "--out", str(tmp_path / "out")]
    )
    assert "captured" in result.output, result.output
    assert captured
    assert all(e.overrides.get("world.simulator") == "mujoco" for e in captured)


def test_gui_with_mujoco_is_refused():
    with pytest.raises(ParameterError, match="MuJoCo runs without one"):
        run("flat", "baseline", {"world.simulator": "mujoco"}, gui=True)


class _Overdriven:
    """Asks every joint for 1000 N m, left legs forward, right legs back."""

    def __init__(self, robot, parameters):
        self.joints = len(robot.joint_names())
        self.log_channels: dict[str, int] = {}

    def reset(self):
        pass

    def step(self, observation, dt):
        half = self.joints // 2
        return Command((1000.0,) * half + (-1000.0,) * (self.joints - half))


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_no_engine_applies_more_than_the_motors_give(robot, simulator, monkeypatch):
    """A controller asking every joint for 1000 N m gets (and logs) what the actuator
    model gives at the joints' speeds, in either engine."""
    from wbr_dyn.control import registry

    registry.controller_names()  # the shipped ones discovered, then a copy for this test
    monkeypatch.setattr(registry, "_REGISTRY", dict(registry._REGISTRY))
    register_controller("overdriven", _Overdriven)
    log = run("flat", "overdriven", {"scenario.duration": 0.05, "world.simulator": simulator})
    motors = actuator_model(robot, ActuatorParameters.of(robot))
    asked = _Overdriven(robot, None).step(None, 0.001).joint_torques
    for torques, speeds in zip(log["joint_torques"], log["joint_velocities"], strict=True):
        expected = motors.clip(asked, tuple(speeds))
        assert tuple(torques) == pytest.approx(expected)
        assert all(abs(t) < 1000.0 for t in torques)


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_the_contact_point_is_on_the_ground_a_wheel_radius_from_the_axle(robot, simulator):
    """Over the slope, both wheels on the ground: each wheel's contact point lies on the
    terrain (its height at the point's x) and a wheel radius from the axle, within the
    tyre's squeeze (2 mm)."""
    model, terrain, params = prepare_run("slope", "baseline", {"world.simulator": simulator})
    simulation = Simulation(model, terrain, params, "baseline")
    radius = robot.parameters.wheel_radius
    checked = 0
    try:
        for step in range(8000):
            simulation.step()
            contacts = simulation.backend.contacts()
            if step % 50 or min(contacts.touch) < 1.0:
                continue
            for side, axle in enumerate(simulation.backend.wheel_centres()):
                point = np.asarray(contacts.point[3 * side : 3 * side + 3])
                assert abs(point[2] - float(terrain.height(point[0], point[1]))) < 2e-3
                assert abs(np.linalg.norm(point - np.asarray(axle)) - radius) < 2e-3
                checked += 1
    finally:
        simulation.close()
    assert checked > 200


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_the_logged_angular_velocity_is_the_orientations_rate(simulator):
    """World angular velocity against finite differences of the logged orientation,
    log(R_k+1 R_k^T) / dt, over a push that rocks the body (MuJoCo's is turned from its
    base frame into the world's). Both engines step semi-implicitly: the velocity first,
    then the pose with it, so the difference from row k to k+1 is row k+1's velocity."""
    push = {
        "scenario.speed": 0.0,
        "scenario.push_force": "0,60,0",
        "scenario.push_start": 0.5,
        "scenario.push_duration": 0.2,
        "scenario.duration": 1.5,
        "world.simulator": simulator,
    }
    log = run("flat", "baseline", push)
    dt = log.metadata["simulator"]["time_step"]
    x, y, z, w = log["head_orientation"].T
    rotations = [pin.Quaternion(*q).toRotationMatrix() for q in zip(w, x, y, z, strict=True)]
    rates = np.array([pin.log3(b @ a.T) / dt for a, b in itertools.pairwise(rotations)])
    logged = log["head_angular_velocity"][1:]
    assert np.abs(logged).max() > 0.05  # the push rocks the body
    np.testing.assert_allclose(rates, logged, atol=1e-4)  # base frame instead: up to 0.016 off
