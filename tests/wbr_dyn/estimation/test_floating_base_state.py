"""The floating base's state from the sensors, against a hand-built static stance
(Pinocchio's balanced one) and against a simulator's ground truth (MuJoCo)."""

import math

import numpy as np
import pytest

from analysis.logs.simulated_records import run_records
from analysis.model_checks.full_model_comparison import lowpass
from sim.runner import run
from wbr_dyn.estimation.floating_base_state import (
    FloatingBaseStateParameters,
    measured_states,
    velocity_columns,
    window_samples,
)
from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model.full_model_forces import ContactForceSolver
from wbr_dyn.model.orientation import rotations_from_quaternions
from wbr_dyn.model.static_stance import balanced_stance


def _v_order(robot, joint_values):
    """(N, n) values in the robot's joint order as Pinocchio's v order after the base."""
    out = np.zeros((len(joint_values), robot.model.nv - 6))
    out[:, velocity_columns(robot) - 6] = joint_values
    return out


def test_the_balanced_stance_s_sensors_give_its_state_and_its_contact_forces(robot):
    """Standing still: encoders at the stance, gyro 0, the accelerometer reading g up
    in the body frame. The state is at rest, and full dynamics on it with the stance's
    torques gives back the stance's contact forces (Pinocchio's static solution)."""
    stance = balanced_stance(robot, robot.nominal_leg_length())
    model, count = robot.model, 12
    positions, torques = np.zeros((count, 6)), np.zeros((count, 6))
    for column, name in enumerate(robot.joint_names()):
        joint = model.joints[model.getJointId(name)]
        if joint.nq == 2:
            angle = math.atan2(stance.q[joint.idx_q + 1], stance.q[joint.idx_q])
        else:
            angle = stance.q[joint.idx_q]
        positions[:, column] = angle
    for side, leg in robot.legs.items():
        hip, knee, wheel = robot.columns(side)
        paper = stance.joint_torques[side]
        torques[:, hip], torques[:, knee] = leg.hip_sign * paper[0], leg.knee_sign * paper[1]
        torques[:, wheel] = leg.wheel_sign * paper[2]
    orientation = np.tile(stance.q[3:7], (count, 1))
    x, y, z, w = stance.q[3:7]
    up_in_body = 9.81 * np.array(
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]
    )
    states = measured_states(
        robot,
        0.02 * np.arange(count),
        positions,
        np.zeros((count, 6)),
        orientation,
        np.zeros((count, 3)),
        np.tile(up_in_body, (count, 1)),
    )
    np.testing.assert_allclose(states.v, 0.0, atol=1e-12)
    np.testing.assert_allclose(states.a, 0.0, atol=1e-12)
    solver = ContactForceSolver(robot)
    solution = solver.solve(
        states.q[0], states.v[0], states.a[0], _v_order(robot, torques)[0], states.contact_points[0]
    )
    for index, side in enumerate(("left", "right")):
        np.testing.assert_allclose(solution.forces[index], stance.contact_forces[side], atol=1e-6)


@pytest.fixture(scope="module")
def drive(robot):
    """5 s on flat ground in MuJoCo: standing, then driving off at 0.5 m/s."""
    settings = {"world.simulator": "mujoco", "world.compiled": True, "scenario.duration": 5.0}
    return run("flat", "baseline", settings, robot)


@pytest.mark.simulation
@pytest.mark.parametrize("stride", [1, 20], ids=["1-kHz", "50-Hz"])
def test_on_a_drive_leg_odometry_and_the_accelerometer_give_the_truth_s_state(robot, drive, stride):
    """The sensors as the sensor model reads them, without noise, every stride-th step:
    the leg odometry's base velocity within 1 mm/s RMS of the engine's (the wheels roll
    on flat ground), and full dynamics on the measured state within a tenth of the
    wheels' mean load (RMS) of the engine's contact force (through a 20 Hz low-pass,
    from 0.5 s on: the drop onto the ground before is no state a log starts in)."""
    records = run_records(drive, robot, stride=stride)
    keep = slice(None, None, stride)
    states = measured_states(
        robot,
        records.stamps,
        drive["joint_positions"][keep],
        drive["joint_velocities"][keep],
        records.orientation,
        records.angular_velocity,
        records.specific_force,
    )
    rotations = rotations_from_quaternions(drive["head_orientation"][keep])
    truth = np.einsum("nji,nj->ni", rotations, drive["head_velocity"][keep])
    assert np.sqrt(np.mean((states.v[:, :3] - truth) ** 2)) < 1e-3
    solver = ContactForceSolver(robot)
    torques = _v_order(robot, drive["joint_torques"][keep])
    forces = np.array(
        [
            solver.solve(
                states.q[k], states.v[k], states.a[k], torques[k], states.contact_points[k]
            ).forces[:, 2]
            for k in range(len(states.q))
        ]
    )
    engine = drive["contact_force_vector_true"].reshape(-1, 2, 3)[:, :, 2]
    engine = lowpass(engine, 20.0, 1000.0)[keep]
    later = records.stamps >= 0.5
    error = forces[later] - engine[later]
    assert np.sqrt(np.mean(error**2)) < 0.1 * np.mean(engine[later])


def test_the_derivative_s_span_is_odd_and_at_least_5_samples():
    params = FloatingBaseStateParameters(window=0.03)
    assert window_samples(1000.0, params) == 31
    assert window_samples(50.0, params) == 5
    assert window_samples(200.0, params) == 7  # 6 samples rounded up to odd


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        ({"window": 0.0}, r"window must be > 0, got 0.0"),
        ({"polynomial_order": 4}, r"polynomial_order must be 1, 2 or 3, got 4"),
    ],
)
def test_bad_parameters_are_refused(settings, message):
    with pytest.raises(ParameterError, match=message):
        FloatingBaseStateParameters(**settings)
