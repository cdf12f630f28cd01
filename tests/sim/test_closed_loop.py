"""Closed-loop runs in PyBullet: standing, the paper's terrains, determinism.

The short form (seed 0) runs in CI; ``make test-slow`` runs seeds 0-4.
"""

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pinocchio as pin
import pytest

from sim.run_status import body_down
from sim.runner import Simulation, run
from sim.scenario import prepare_run
from wbr_dyn.control.controller import Command
from wbr_dyn.control.registry import controller_names, register_controller
from wbr_dyn.exceptions import ParameterError
from wbr_dyn.terrain.files import load_terrain

pytestmark = pytest.mark.simulation

PAPER_TERRAINS = ["slope", "rugged", "sine"]
CONTROLLERS = [
    "baseline",
    "admittance",
    "skyhook",
    "lqr-suspension",
    "hybrid-suspension",
    "wiener-target",
    "wiener-hold",
]


def _check_crossing(log, name):
    """The run crossed terrain ``name``: completed, its wheel axle past the terrain's end,
    upright, with the legs in range and the balance's push idle."""
    assert log.status == "completed", (name, log.status, log.time[-1])
    wheels = log["wheel_position"][-1]
    assert 0.5 * (wheels[0] + wheels[3]) > load_terrain(name).length, (name, wheels)
    assert np.max(np.abs(log["pitch"])) < 0.2
    lengths = log["leg_length"]
    assert lengths.min() > 0.12 and lengths.max() < 0.27
    assert np.all(np.isfinite(log["joint_torques"]))
    # the wheels never stop behind their reference: the balance's push never acts, and
    # the paper's experiments are the LQR's alone
    assert log["push_torque"].max() == 0.0


def test_the_crossing_tests_cover_every_shipped_controller():
    assert tuple(CONTROLLERS) == controller_names()


def test_stands_for_ten_seconds_on_flat_ground():
    log = run("flat", "admittance", {"scenario.speed": 0.0, "scenario.stand_time": 0.5})
    assert log.status == "completed"
    assert log.time[-1] == pytest.approx(10.5, abs=1e-6)
    position = log["head_position"]
    assert np.ptp(position[1000:, 0]) < 0.02  # stays in place
    assert np.ptp(position[1000:, 2]) < 0.02
    assert np.max(np.abs(log["pitch"])) < 0.05
    # Standing on both wheels the whole time, as PyBullet sees it.
    assert log["contact_true"][100:].min() == 1.0


@pytest.mark.parametrize("terrain", PAPER_TERRAINS)
@pytest.mark.parametrize("controller", CONTROLLERS)
def test_crosses_the_paper_terrains_seed_0(terrain, controller):
    _check_crossing(run(terrain, controller, {"scenario.seed": 0}), terrain)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2, 3, 4])
@pytest.mark.parametrize("terrain", PAPER_TERRAINS)
@pytest.mark.parametrize("controller", CONTROLLERS)
def test_crosses_the_paper_terrains_all_seeds(terrain, controller, seed):
    _check_crossing(run(terrain, controller, {"scenario.seed": seed}), terrain)


def test_a_run_that_stops_short_of_the_terrains_end_is_not_a_crossing():
    """0.1 m/s for the sine's 5 m takes 50 s; in 12 s the axle gets about 1 m."""
    log = run("sine", "baseline", {"scenario.speed": 0.1, "scenario.duration": 12.0})
    assert log.status == "stopped-short"
    with pytest.raises(AssertionError, match="stopped-short"):
        _check_crossing(log, "sine")


def test_terrain_the_wheels_cannot_climb_stalls_the_run(tmp_path):
    """Rugged ground of 0.5 m bumps, five times the wheel's radius: the robot pushes
    against the first bump until its time is up, and the run says it stalled."""
    path = tmp_path / "wall.toml"
    path.write_text('kind = "rugged"\nbump_height = 0.5\n')
    log = run(load_terrain(path), "baseline")
    assert log.status == "stalled"
    wheels = log["wheel_position"][-1]
    assert 0.5 * (wheels[0] + wheels[3]) < load_terrain(path).length


def test_reaches_the_commanded_speed():
    log = run("flat", "baseline", {"scenario.duration": 6.5})
    settled = log.time > 4.5
    assert np.mean(log["head_velocity"][settled, 0]) == pytest.approx(0.5, abs=0.03)
    assert np.mean(log["speed"][settled]) == pytest.approx(0.5, abs=0.03)


def test_same_seed_same_run_other_seed_other_noise():
    overrides = {"scenario.duration": 1.5, "scenario.seed": 7}
    a = run("rugged", "admittance", overrides)
    b = run("rugged", "admittance", overrides)
    c = run("rugged", "admittance", {**overrides, "scenario.seed": 8})
    for name in a.channels:
        np.testing.assert_array_equal(a[name], b[name])
    assert not np.array_equal(a["joint_torques"], c["joint_torques"])


def test_a_fall_ends_the_run_and_keeps_the_log():
    # A 400 N shove sideways for 0.3 s throws the robot over.
    shove = {"scenario.push_force": "0,400,0", "scenario.push_start": 1.0}
    log = run(
        "flat", "baseline", {"scenario.duration": 5.0, "scenario.push_duration": 0.3, **shove}
    )
    assert log.status == "fell"
    assert 0.0 < log.time[-1] < 5.0
    assert len(log["pitch"]) == len(log)


@dataclass(frozen=True)
class _TiltParameters:
    hip_torque: float = 0.0  # [N m] on each hip


class _Tilt:
    """Every joint limp but the hips, at a constant torque: the body pitches over."""

    log_channels: ClassVar[dict[str, int]] = {}

    def __init__(self, robot, params: _TiltParameters) -> None:
        self._hips = [robot.columns(side)[0] for side in ("left", "right")]
        self._joints = len(robot.joint_names())
        self._torque = params.hip_torque

    def reset(self) -> None:
        pass

    def step(self, observation, dt):
        torques = [0.0] * self._joints
        for column in self._hips:
            torques[column] = self._torque
        return Command(tuple(torques))


@pytest.mark.parametrize("hip_torque", [3.0, -3.0])
def test_a_pitch_past_max_pitch_ends_the_run_that_step_forward_or_backward(hip_torque):
    """The hips' torque pitches the limp robot over, one way or the other: the run ends
    as a fall on the step its pitch passes max_pitch, before the body reaches the
    ground."""
    register_controller("tilt", _Tilt, lambda robot: _TiltParameters(hip_torque))
    log = run("flat", "tilt", {"scenario.duration": 3.0, "scenario.max_pitch": 0.3})
    pitch = log["pitch"].ravel()
    assert log.status == "fell"
    assert math.copysign(1.0, pitch[-1]) == math.copysign(1.0, hip_torque)
    assert abs(pitch[-1]) > 0.3 >= abs(pitch[-2])


def test_logs_ground_truth_beside_the_estimates(robot):
    log = run("slope", "admittance", {"scenario.duration": 3.0})
    weight = robot.parameters.weight
    standing = (log.time > 0.5) & (log.time < 1.0)
    total = log["contact_force_true"][standing].sum(axis=1).mean()
    assert total == pytest.approx(weight, rel=0.02)
    wheel = log["wheel_position"][:, :3]
    np.testing.assert_allclose(
        log["terrain_height"][:, 0], load_terrain("slope").height(wheel[:, 0])
    )
    # The wheel centre rides a wheel radius above the ground, within the tyre's squeeze.
    clearance = wheel[:, 2] - log["terrain_height"][:, 0]
    assert np.all(np.abs(clearance[standing] - 0.0935) < 0.003)
    assert set(log.metadata) >= {"parameters", "seed", "versions", "git_revision", "terrain"}


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"scenario.speed": 3.0}, "speed must be within"),
        ({"scenario.spede": 0.3}, "unknown parameter 'scenario.spede'"),
        ({"controller.stabilizer.admittance.stiffness": "-5"}, "stiffness K must be > 0"),
        ({"world.wheel_shape": "square"}, "wheel_shape"),
    ],
)
def test_bad_parameters_fail_before_the_run(overrides, message):
    with pytest.raises(ParameterError, match=message):
        run("flat", "baseline", overrides)


def test_body_below_ground_against_the_terrain_at_every_corner():
    """The cheap corner check agrees with ``body_down`` on the corners of the box against
    h(x, y), the wheels under the body."""
    robot, terrain, params = prepare_run("slope", "baseline", {})
    simulation = Simulation(robot, terrain, params, "baseline")
    try:
        top = terrain.ramp_length * math.tan(terrain.angle)  # the slope's plateau
        assert simulation._ground_top == pytest.approx(top + 0.01, abs=1e-9)
        rng = np.random.default_rng(3)
        corners = simulation._corners
        verdicts = []
        for _ in range(300):
            rotation = pin.exp3(rng.normal(0.0, 0.6, 3))
            position = (rng.uniform(0.0, 3.0), rng.uniform(-0.2, 0.2), rng.uniform(-0.1, 0.4))
            world = np.asarray(position) + corners @ rotation.T
            wheels = ((position[0], 0.2, 0.0), (position[0] + 0.05, -0.2, 0.0))
            ground = terrain.height(world[:, 0], world[:, 1])
            wheel_ground = float(np.max(terrain.height([w[0] for w in wheels], [0.2, -0.2])))
            tilt = math.acos(min(max(rotation[2, 2], -1.0), 1.0))
            expected = body_down(world[:, 2], ground, wheel_ground, tilt)
            found = simulation._body_below_ground(position, tuple(rotation.ravel()), *wheels)
            assert found == expected
            verdicts.append(expected)
        assert 30 < sum(verdicts) < 270  # both answers are checked
    finally:
        simulation.close()


def test_ground_truth_counts_every_ground_body(robot):
    """The sine's boxes are 9 bodies of 16: the wheels touch them all, in turn."""
    log = run("sine", "baseline")
    terrain = load_terrain("sine")
    x = log["wheel_position"][:, 0]
    on_sine = (x > terrain.start) & (x < terrain.length)
    assert on_sine.sum() > 5000
    assert log["contact_true"][on_sine].min() == 1.0
    vertical = log["contact_force_vector_true"][on_sine][:, [2, 5]].sum(axis=1)
    # Driving at a steady speed, the ground carries the weight on average.
    assert vertical.mean() == pytest.approx(robot.parameters.weight, rel=0.01)
