"""Upkie's published model (``upkie_description``) through the whole toolkit.

The references: Upkie's URDF read as XML (masses, the wheel's cylinder, the
joints' origins), Pinocchio's generalized gravity, PyBullet's ground truth.
"""

import json
import math
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
from click.testing import CliRunner

from sim.cli import main
from sim.runner import run
from wbr_dyn.estimation.contact_force_estimator import ForceEstimatorParameters, LegForceEstimator
from wbr_dyn.exceptions import ParameterError


def _xml(path):
    return ET.parse(path).getroot()


def _axis_distance(root, first: str, second: str) -> float:
    """[m] between the axes of two joints of one leg: the chain of joint origins from
    the first joint's child to the second joint, across its (parallel) axis."""
    joints = {joint.get("name"): joint for joint in root.findall("joint")}
    by_child = {joint.find("child").get("link"): joint for joint in joints.values()}
    start = joints[first].find("child").get("link")
    transform = np.eye(4)
    joint = joints[second]
    while True:
        origin = joint.find("origin")
        xyz = [float(v) for v in origin.get("xyz", "0 0 0").split()]
        rpy = [float(v) for v in origin.get("rpy", "0 0 0").split()]
        step = np.eye(4)
        step[:3, :3] = pin.rpy.rpyToMatrix(*rpy)
        step[:3, 3] = xyz
        transform = step @ transform
        parent = joint.find("parent").get("link")
        if parent == start:
            break
        joint = by_child[parent]
    axis = np.array([float(v) for v in joints[first].find("axis").get("xyz").split()])
    offset = transform[:3, 3]
    return float(np.linalg.norm(offset - np.dot(offset, axis) * axis))


def test_validate_passes_on_upkie_and_prints_its_figures_read_off_the_urdf(upkie_urdf):
    root = _xml(upkie_urdf)
    mass = sum(float(m.get("value")) for m in root.iter("mass"))
    tyre = next(link for link in root.findall("link") if link.get("name") == "left_wheel_tire")
    radius = float(tyre.find("collision/geometry/cylinder").get("radius"))
    thigh = _axis_distance(root, "left_hip", "left_knee")
    shank = _axis_distance(root, "left_knee", "left_wheel")
    result = CliRunner().invoke(main, ["validate", "--urdf", str(upkie_urdf)])
    assert result.exit_code == 0, result.output
    assert "all checks passed" in result.output
    assert "upkie (the kinematic tree)" in result.output
    assert f"{thigh:.4f} / {shank:.4f}" in result.output
    assert f"wheel radius                      {radius:.4f}" in result.output
    assert f"total mass                        {mass:.4f}" in result.output
    for side in ("left", "right"):
        errors = [
            float(line.split()[-3])
            for line in result.output.splitlines()
            if line.startswith(side) and ("wheel position" in line or "Jacobian" in line)
        ]
        assert len(errors) == 2 and max(errors) < 1e-9


def test_an_estimator_asked_for_the_leg_weight_needs_the_leg(upkie):
    with pytest.raises(ParameterError, match="no LegWeight"):
        LegForceEstimator(upkie.planar_leg, ForceEstimatorParameters(mass=1.0, leg_weight=True))


def test_upkie_stands_ten_seconds(upkie):
    log = run("flat", "baseline", {"scenario.speed": 0.0, "scenario.duration": 10.0}, upkie)
    assert log.status == "completed"
    assert log.time[-1] == pytest.approx(10.0, abs=2e-3)
    wheels = log["wheel_position"]
    assert np.ptp(wheels[:, 0]) < 0.02  # [m] it stays where it stood
    assert np.max(np.abs(log["pitch"])) < 0.05


@pytest.mark.parametrize("terrain", ["flat", "rugged"])
@pytest.mark.parametrize("controller", ["baseline", "admittance", "hybrid-suspension"])
def test_upkie_crosses_the_scaled_terrain(upkie, terrain, controller):
    """The paper's terrain scaled to Upkie's wheels, at the scaled speed, to its end."""
    log = run(terrain, controller, {}, upkie)
    assert log.status == "completed"
    speed = log.metadata["parameters"]["scenario"]["speed"]
    assert speed == pytest.approx(0.5 * math.sqrt(0.05 / 0.0935))  # Froude: v ~ sqrt(r)


def test_upkie_normal_force_estimate_with_the_leg_weight_against_pybullet(upkie):
    """On the rugged ground, mean over the drive, against PyBullet's contact force: the
    ground's normal force N (the force detector's) takes the legs' weight off whatever the
    paper's estimator is told; the estimator's support through the leg misses it unless
    told (``leg_weight``)."""
    overrides = {"controller.stabilizer.estimator.leg_weight": True}
    weight = upkie.parameters.weight
    wheel_weight = upkie.parameters.wheel_mass * upkie.parameters.gravity
    for leg_weight in (False, True):
        log = run("rugged", "admittance", overrides if leg_weight else {}, upkie)
        drive = log.time > 2.0
        truth = log["contact_force_true"][drive].mean()
        normal = log["normal_force_estimate"][drive].mean()
        assert abs(normal - truth) < 0.01 * weight, leg_weight
        support = log["support_force_estimate"][drive].mean() + wheel_weight
        if leg_weight:
            assert abs(support - truth) < 0.01 * weight
        else:
            assert truth - support > 0.1 * weight  # the massless legs miss their weight


@pytest.mark.slow  # about 25 s; CI runs tune-k's own tests (tests/sim/test_cli.py)
def test_tune_k_on_upkie_against_full_dynamics(tmp_path, upkie, upkie_urdf):
    """With the legs' weight subtracted the fit's RMSE through the leg is within 2%
    of the weight on every run and its k within three jackknife errors of (1, 1)."""

    runner = CliRunner()
    result = runner.invoke(
        main,
        [
            "tune-k",
            "--urdf",
            str(upkie_urdf),
            "--leg-weight",
            "--out",
            str(tmp_path / "k.toml"),
            "--report",
            str(tmp_path / "report"),
        ],
    )
    assert result.exit_code == 0, result.output
    document = json.loads((tmp_path / "report" / "k_fit.json").read_text())
    weight = document["weight"]
    assert document["leg_weight"] is True
    assert weight == pytest.approx(upkie.parameters.weight)
    for row in document["runs"]:
        assert row["fitted"] < 0.02 * weight
    for k, error in zip(document["k"], document["jackknife_error"], strict=True):
        assert abs(k - 1.0) < 3.0 * error
    assert "leg_weight = true" in (tmp_path / "k.toml").read_text()


@pytest.mark.slow  # about 18 s; CI runs its short form, three controllers crossing rugged ground
def test_reproduce_on_upkie_measures_every_controller(tmp_path, upkie_urdf):
    """The job's short form (one terrain, no sweep) on Upkie: every run completed and
    measured, the report names Upkie's URDF and the scaled speed."""
    import csv

    from sim.reproduce import reproduce
    from wbr_dyn.control.registry import controller_names
    from wbr_dyn.model.robot_source import RobotSource

    robot = RobotSource(urdf=str(upkie_urdf))
    report, _ = reproduce(
        tmp_path, terrains=("rugged",), sweep=False, workers=1, show_progress=False, robot=robot
    )
    with (tmp_path / "runs.csv").open() as handle:
        runs = list(csv.DictReader(handle))
    assert len(runs) == len(controller_names())
    assert all(row["status"] == "completed" and row["measured"] == "True" for row in runs)
    job = json.loads((tmp_path / "job.json").read_text())
    assert job["robot"]["urdf"] == "upkie.urdf"
    assert job["speeds"] == [pytest.approx(0.5 * math.sqrt(0.05 / 0.0935))]
    assert report.is_file()


def test_logged_leg_length_is_pybullets_hip_to_axle_distance(upkie):
    """The log's leg length (the planar model at the true knee angles) against the
    engine's own geometry: the axle's world position (PyBullet's link state) seen
    from the hip's {O} through the body's logged pose, in the legs' plane."""
    from scipy.spatial.transform import Rotation

    log = run("rugged", "hybrid-suspension", {"scenario.duration": 4.0}, upkie)
    rotations = Rotation.from_quat(log["head_orientation"]).as_matrix()
    for column, side in enumerate(("left", "right")):
        hip = upkie.model.frames[upkie.legs[side].hip_frame_id].placement.translation
        wheel = log["wheel_position"][:, 3 * column : 3 * column + 3]
        world_hip = log["head_position"] + rotations @ hip
        local = np.einsum("nji,nj->ni", rotations, wheel - world_hip)
        expected = np.hypot(local[:, 0], local[:, 2])
        # PyBullet's transforms are single precision (measured 3e-8 m).
        np.testing.assert_allclose(log["leg_length"][:, column], expected, atol=1e-6)
    assert np.ptp(log["leg_length"]) > 0.005  # the legs moved
