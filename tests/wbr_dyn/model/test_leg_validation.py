"""The planar model against Pinocchio, and the check's power to fail."""

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

from wbr_dyn import ParameterError, default_urdf_path, load_robot_model
from wbr_dyn.model.leg_validation import (
    LegValidationResult,
    LegValidationTolerances,
    planar_jacobian_from_pinocchio,
    random_configuration,
    random_state,
    validate_planar_leg,
    wheel_in_hip_frame,
)

TOLERANCES = LegValidationTolerances()


def test_planar_model_matches_pinocchio(robot):
    results = validate_planar_leg(robot, samples=300, seed=1)
    assert [r.side for r in results] == ["left", "right"]
    for result in results:
        assert result.passed(TOLERANCES), result
        assert result.position_error < 1e-12
        assert result.jacobian_error < 1e-12


def test_configurations_respect_joint_limits(robot):
    rng = np.random.default_rng(0)
    model = robot.model
    for _ in range(100):
        q = random_configuration(robot, rng)
        assert np.all(q[7:] >= model.lowerPositionLimit[7:] - 1e-12)
        assert np.all(q[7:] <= model.upperPositionLimit[7:] + 1e-12)
        assert np.linalg.norm(q[3:7]) == pytest.approx(1.0)


def test_flipped_joint_axes_are_mapped_by_the_sign_convention(modified_urdf):
    """A URDF with +y pitch axes: URDF angle = -paper angle, and still agrees."""
    path = modified_urdf(('<axis xyz="0 -1 0"/>', '<axis xyz="0 1 0"/>'))
    flipped = load_robot_model(path)
    assert all(leg.hip_sign == leg.knee_sign == -1.0 for leg in flipped.legs.values())
    assert flipped.parameters.knee_lower == pytest.approx(-2.7)
    results = validate_planar_leg(flipped, samples=100)
    assert all(result.passed(TOLERANCES) for result in results)


def test_a_hip_mounted_at_an_angle_is_a_zero_offset_the_model_reads(modified_urdf):
    """The left hip joint turned 0.01 rad about y in its parent: at the URDF's zero the
    left leg no longer hangs straight down, and the paper's q1 = URDF angle - 0.01."""
    path = modified_urdf(
        (
            '<joint name="left_hip_joint" type="revolute">\n    <parent link="left_hip"/>\n'
            '    <child link="left_thigh"/>\n    <origin xyz="0 0 0" rpy="0 0 0"/>',
            '<joint name="left_hip_joint" type="revolute">\n    <parent link="left_hip"/>\n'
            '    <child link="left_thigh"/>\n    <origin xyz="0 0 0" rpy="0 0.01 0"/>',
        )
    )
    robot = load_robot_model(path)
    assert abs(robot.legs["left"].hip_offset) == pytest.approx(0.01, abs=1e-12)
    assert robot.legs["right"].hip_offset == 0.0
    results = validate_planar_leg(robot, samples=50)
    assert all(result.passed(TOLERANCES) for result in results)


def test_a_description_that_swaps_the_legs_fails_the_check(tmp_path):
    """Roles given wrong on purpose: the 'left' leg is the one at negative y, so its
    wheel sits on the wrong side of its hip, which the lateral check finds."""
    urdf = tmp_path / "swapped.urdf"
    urdf.write_text(default_urdf_path().read_text())
    urdf.with_suffix(".toml").write_text(
        'name = "swapped"\nimu = "imu"\n'
        '[left]\nhip = "right_hip_joint"\nknee = "right_knee_joint"\nwheel = "right_wheel_joint"\n'
        '[right]\nhip = "left_hip_joint"\nknee = "left_knee_joint"\nwheel = "left_wheel_joint"\n'
    )
    robot = load_robot_model(urdf)
    assert robot.description.source == str(urdf.with_suffix(".toml"))
    left, right = validate_planar_leg(robot, samples=20)
    assert not left.passed(TOLERANCES) and not right.passed(TOLERANCES)
    assert left.lateral_offset_error > 0.1 and left.position_error < 1e-9


def test_jacobian_helper_matches_finite_differences_of_pinocchio(robot):
    """The projection used by the check, against Pinocchio's kinematics alone."""
    model, data = robot.model, robot.model.createData()
    rng = np.random.default_rng(2)
    q = random_configuration(robot, rng)
    leg = robot.legs["right"]
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    jacobian = planar_jacobian_from_pinocchio(robot, data, leg)
    h = 1e-7
    for column, index in enumerate((leg.hip_v_index, leg.knee_v_index)):
        dv = np.zeros(model.nv)
        dv[index] = h * (leg.hip_sign, leg.knee_sign)[column]
        positions = []
        for shifted in (pin.integrate(model, q, dv), pin.integrate(model, q, -dv)):
            pin.framesForwardKinematics(model, data, shifted)
            positions.append(wheel_in_hip_frame(data, leg)[[0, 2]])
        np.testing.assert_allclose(
            jacobian[:, column], (positions[0] - positions[1]) / (2 * h), atol=1e-7
        )


def test_configurations_span_the_whole_sampled_ranges(robot):
    """Over 2000 samples each sampled quantity reaches within 5% of both ends of its
    range: the base within +-1 m, the legs' (q1, q2) within the joints' limits, the
    wheels' angle within +-pi (a sampler that covered less would validate less)."""
    rng = np.random.default_rng(0)
    params = robot.parameters
    samples = [random_configuration(robot, rng) for _ in range(2000)]
    ranges = {"base": (-1.0, 1.0), "wheel": (-np.pi, np.pi)}
    ranges |= {"q1": (params.hip_lower, params.hip_upper)}
    ranges |= {"q2": (params.knee_lower, params.knee_upper)}
    values = {name: [] for name in ranges}
    for q in samples:
        values["base"] += list(q[:3])
        for side, leg in robot.legs.items():
            q1, q2 = robot.leg_configuration(q, side)
            values["q1"].append(q1)
            values["q2"].append(q2)
            cos, sin = q[leg.wheel_q_index : leg.wheel_q_index + 2]
            values["wheel"].append(np.arctan2(sin, cos))
    for name, (low, high) in ranges.items():
        margin = 0.05 * (high - low)
        assert low <= min(values[name]) < low + margin, name
        assert high - margin < max(values[name]) <= high, name
    assert all(len(set(q[:3])) == 3 for q in samples)  # x, y and z drawn each on its own


def test_states_span_the_velocity_limits_and_the_sampled_accelerations(robot):
    """Over 2000 states each leg's hip and knee rates reach within 5% of both velocity
    limits and their accelerations within 5% of +-100 rad/s^2, each joint drawn on its
    own; the base and the wheels rest, and the configuration is random_configuration's
    from the same draws."""
    rng, again = np.random.default_rng(3), np.random.default_rng(3)
    params = robot.parameters
    limits = {"hip": params.hip_velocity_limit, "knee": params.knee_velocity_limit}
    rates = {joint: [] for joint in limits}
    accelerations = {joint: [] for joint in limits}
    for _ in range(2000):
        q, v, a = random_state(robot, rng)
        np.testing.assert_array_equal(q, random_configuration(robot, again))
        again.uniform(size=8)  # the draws random_state made after the configuration
        for side in robot.legs:
            for values, vector, scale in ((rates, v, limits), (accelerations, a, None)):
                hip, knee = robot.leg_velocity(vector, side)
                if scale:
                    assert hip / scale["hip"] != knee / scale["knee"]  # each its own draw
                else:
                    assert hip != knee
                values["hip"].append(hip)
                values["knee"].append(knee)
            moving = [robot.legs[s].hip_v_index for s in robot.legs]
            moving += [robot.legs[s].knee_v_index for s in robot.legs]
            assert not np.delete(v, moving).any() and not np.delete(a, moving).any()
    for joint, limit in limits.items():
        for values, bound in ((rates, limit), (accelerations, 100.0)):
            assert -bound <= min(values[joint]) < -0.95 * bound, joint
            assert 0.95 * bound < max(values[joint]) <= bound, joint


def test_each_check_names_its_quantity_equation_and_si_unit():
    """The rows ``wbr validate`` prints: quantity (with the paper's equation), unit,
    error and the tolerance it is held to, in the order of the result's fields."""
    result = LegValidationResult("left", 10, 1.0, 2.0, 3.0, 4.0, 5.0)
    tolerances = LegValidationTolerances(1e-3, 2e-3, 3e-3, 4e-3)
    assert result.checks(tolerances) == [
        ("wheel position", "m", 1.0, 1e-3),
        ("wheel lateral offset", "m", 2.0, 1e-3),
        ("Jacobian (eq. 3)", "m/rad", 3.0, 2e-3),
        ("Jd vs finite diff.", "m/(rad s)", 4.0, 3e-3),
        ("acceleration (eq. 4)", "m/s^2", 5.0, 4e-3),
    ]


def test_an_error_exactly_at_its_tolerance_passes_and_a_nan_fails():
    tolerances = LegValidationTolerances(1e-3, 2e-3, 3e-3, 4e-3)
    at = LegValidationResult("left", 1, 1e-3, 1e-3, 2e-3, 3e-3, 4e-3)
    assert at.passed(tolerances)
    assert not dataclasses.replace(at, acceleration_error=4.0000001e-3).passed(tolerances)
    assert not dataclasses.replace(at, lateral_offset_error=float("nan")).passed(tolerances)


def test_the_result_records_its_samples_and_the_seed_fixes_them(robot):
    """1000 samples from seed 0 by default (the documented defaults): the same as asked
    for explicitly, and other than seed 1's; a count below 1 is refused by name."""
    default = validate_planar_leg(robot)
    assert [r.samples for r in default] == [1000, 1000]
    assert default == validate_planar_leg(robot, samples=1000, seed=0)
    assert default != validate_planar_leg(robot, samples=1000, seed=1)
    assert [r.samples for r in validate_planar_leg(robot, samples=7)] == [7, 7]
    with pytest.raises(ParameterError, match=r"^samples must be > 0, got 0$"):
        validate_planar_leg(robot, samples=0)


def test_a_knee_mounted_at_an_angle_is_an_offset_the_model_reads_both_ways(modified_urdf):
    """The left knee turned 0.2 rad and the hip 0.1 rad about y in their parents: the
    offsets are read, the planar model still matches Pinocchio, and writing (q1, q2) into
    a configuration reads back the same angles."""
    path = modified_urdf(
        (
            '<child link="left_shank"/>\n    <origin xyz="0 0 -0.14" rpy="0 0 0"/>',
            '<child link="left_shank"/>\n    <origin xyz="0 0 -0.14" rpy="0 0.2 0"/>',
        ),
        (
            '<child link="left_thigh"/>\n    <origin xyz="0 0 0" rpy="0 0 0"/>',
            '<child link="left_thigh"/>\n    <origin xyz="0 0 0" rpy="0 0.1 0"/>',
        ),
    )
    robot = load_robot_model(path)
    assert abs(robot.legs["left"].hip_offset) == pytest.approx(0.1, abs=1e-12)
    assert abs(robot.legs["left"].knee_offset) == pytest.approx(0.2, abs=1e-12)
    results = validate_planar_leg(robot, samples=50)
    assert all(result.passed(TOLERANCES) for result in results)
    q = pin.neutral(robot.model)
    robot.set_leg_configuration(q, "left", 0.3, 1.1)
    assert robot.leg_configuration(q, "left") == pytest.approx((0.3, 1.1), abs=1e-12)
