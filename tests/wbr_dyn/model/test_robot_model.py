"""The URDF in Pinocchio against DIABLO's published figures."""

import math
import re
from pathlib import Path

import numpy as np
import pinocchio as pin
import published_figures as pub
import pytest

from wbr_dyn import ParameterError, load_robot_model
from wbr_dyn.model.urdf_structure import LEG_SIDES


def test_free_flyer_dimensions(robot):
    assert (robot.model.nq, robot.model.nv) == (15, 12)
    assert robot.joint_names() == [
        f"{side}_{part}_joint" for side in LEG_SIDES for part in ("hip", "knee", "wheel")
    ]


def test_parameters_read_off_the_model(robot):
    params = robot.parameters
    assert params.thigh_length == pytest.approx(pub.LINK_LENGTH, abs=1e-12)
    assert params.shank_length == pytest.approx(pub.LINK_LENGTH, abs=1e-12)
    assert params.wheel_radius == pytest.approx(pub.WHEEL_RADIUS, abs=1e-12)
    assert params.hip_lateral_offset == pytest.approx(pub.HIP_LATERAL_OFFSET, abs=1e-12)
    assert params.wheel_lateral_offset == pytest.approx(pub.WHEEL_LATERAL_OFFSET, abs=1e-12)
    assert params.head_mass == pytest.approx(pub.BODY[0] + 4 * pub.CASTER_MASS, abs=1e-9)
    legs = pub.HIP_HOUSING[0] + pub.LINK_1[0] + pub.LINK_2[0] + pub.LINK_3[0]
    assert params.leg_mass == pytest.approx(legs, abs=1e-9)
    assert params.wheel_mass == pytest.approx(pub.WHEEL_MASS, abs=1e-12)
    assert params.wheel_axial_inertia == pytest.approx(pub.WHEEL_AXIAL_INERTIA, abs=1e-12)
    assert params.total_mass == pytest.approx(pub.TOTAL_MASS_WITH_CASTERS, abs=0.1)
    assert params.gravity == pytest.approx(9.81)


def test_actuator_limits_from_published_figures(robot):
    params = robot.parameters
    assert params.hip_effort_limit == params.knee_effort_limit == pub.PEAK_TORQUE_HIP_KNEE
    assert params.wheel_effort_limit == pub.PEAK_TORQUE_WHEEL
    rpm = 2 * math.pi / 60
    assert params.hip_velocity_limit == pytest.approx(pub.MAX_SPEED_HIP_KNEE_RPM * rpm, rel=1e-5)
    assert params.wheel_velocity_limit == pytest.approx(pub.MAX_SPEED_WHEEL_RPM * rpm, rel=1e-5)


def test_knee_range_stays_away_from_singularities(robot):
    params = robot.parameters
    assert 0.0 < params.knee_lower < params.knee_upper < math.pi
    leg = robot.planar_leg
    for q2 in (params.knee_lower, params.knee_upper):
        assert leg.singularity_measure(q2) > 0.25


def _link_inertia(figures):
    """Published (m, Ixx, Iyy, Izz) with x along the link -> ours, z along the link."""
    _, ixx, iyy, izz = figures
    return np.diag([iyy, izz, ixx])


def _point_inertia(mass, offset):
    offset = np.asarray(offset, dtype=float)
    return mass * (offset @ offset * np.eye(3) - np.outer(offset, offset))


def test_thigh_and_shank_inertias_follow_the_documented_lumping(robot):
    half = np.array([0.0, 0.0, -pub.LINK_LENGTH / 2])
    housing_mass, link2_mass = pub.HIP_HOUSING[0], pub.LINK_2[0]
    thigh_mass = housing_mass + link2_mass
    thigh_com = link2_mass * half / thigh_mass
    thigh_inertia = (
        np.diag(pub.HIP_HOUSING[1:])
        + _point_inertia(housing_mass, -thigh_com)
        + _link_inertia(pub.LINK_2)
        + _point_inertia(link2_mass, half - thigh_com)
    )
    shank_inertia = _link_inertia(pub.LINK_1) + _link_inertia(pub.LINK_3)
    for leg in robot.legs.values():
        thigh = robot.model.inertias[leg.hip_joint_id]
        shank = robot.model.inertias[leg.knee_joint_id]
        assert thigh.mass == pytest.approx(thigh_mass, abs=1e-9)
        np.testing.assert_allclose(thigh.lever, thigh_com, atol=1e-8)
        np.testing.assert_allclose(thigh.inertia, thigh_inertia, atol=1e-8)
        assert shank.mass == pytest.approx(pub.LINK_1[0] + pub.LINK_3[0], abs=1e-9)
        np.testing.assert_allclose(shank.lever, half, atol=1e-12)
        np.testing.assert_allclose(shank.inertia, shank_inertia, atol=1e-8)


def test_body_inertia_as_published(robot):
    body = robot.model.inertias[1]
    np.testing.assert_allclose(body.lever, pub.BODY_COM, atol=1e-12)
    expected = np.diag(pub.BODY[1:])
    expected[0, 2] = expected[2, 0] = pub.BODY_IXZ
    np.testing.assert_allclose(body.inertia, expected, atol=1e-12)


def _direction(angle):
    return np.array([math.sin(angle), 0.0, -math.cos(angle)])


def test_lumping_displaces_the_com_as_documented(robot):
    """Serial twins vs the real parallelogram: the CoM shift is the hand-derived one.

    Real link CoMs (mid-length, housing on the hip axis): OB at L/2 d(q1+q2),
    BC at L d(q1+q2) + L/2 d(q1), DE at c d(q1) + L/2 d(q1+q2) with the crank
    c. The twins move OB by +L d(q1), DE by +(L - c) d(q1), BC by -L d(q1+q2).
    """
    model, data = robot.model, robot.model.createData()
    length, crank = pub.LINK_LENGTH, pub.CRANK_LENGTH
    m_ob, m_bc, m_de = pub.LINK_1[0], pub.LINK_2[0], pub.LINK_3[0]
    total = robot.parameters.total_mass
    rng = np.random.default_rng(5)
    worst = 0.0
    for _ in range(200):
        q = pin.neutral(model)
        predicted_shift = np.zeros(3)
        real_moment = np.zeros(3)
        for side in LEG_SIDES:
            q1 = rng.uniform(robot.parameters.hip_lower, robot.parameters.hip_upper)
            q2 = rng.uniform(robot.parameters.knee_lower, robot.parameters.knee_upper)
            robot.set_leg_configuration(q, side, q1, q2)
            d1, d12 = _direction(q1), _direction(q1 + q2)
            hip = model.frames[robot.legs[side].hip_frame_id].placement.translation
            wheel = hip + length * (d1 + d12)
            wheel[1] += (1 if side == "left" else -1) * pub.WHEEL_LATERAL_OFFSET
            real_moment += (
                pub.HIP_HOUSING[0] * hip
                + m_ob * (hip + length / 2 * d12)
                + m_bc * (hip + length * d12 + length / 2 * d1)
                + m_de * (hip + crank * d1 + length / 2 * d12)
                + pub.WHEEL_MASS * wheel
            )
            predicted_shift += (m_ob * length + m_de * (length - crank)) * d1 - m_bc * length * d12
        real_moment += robot.parameters.head_mass * np.array(pub.BODY_COM)
        com = pin.centerOfMass(model, data, q)
        real_com = real_moment / total
        # atol: the URDF writes the lumped CoMs to 1e-8 m.
        np.testing.assert_allclose(com - real_com, predicted_shift / total, atol=1e-8)
        worst = max(worst, float(np.linalg.norm(com - real_com)))
    # The bound stated in urdf/README.md: 2 (m_OB L + m_DE (L - c) + m_BC L) / M.
    bound = 2 * (m_ob * length + m_de * (length - crank) + m_bc * length) / total
    assert worst <= bound
    assert bound == pytest.approx(4.1e-3, abs=0.05e-3)


def test_wheel_columns_name_the_wheel_joints(robot):
    names = robot.joint_names()
    left, right = robot.wheel_columns()
    assert names[left] == "left_wheel_joint" and names[right] == "right_wheel_joint"
    # The same columns as Pinocchio's velocity indices past the free flyer's six.
    assert (left, right) == tuple(robot.legs[side].wheel_v_index - 6 for side in ("left", "right"))


REFERENCE_FILE = Path(__file__).resolve().parents[4] / "shared" / "reference" / "diablo.md"


@pytest.mark.skipif(not REFERENCE_FILE.is_file(), reason="no ../shared/reference/diablo.md here")
def test_published_figures_match_the_reference_file():
    """Every figure of ``published_figures`` stands in the reference, as written there."""
    written = {
        float(n) for n in re.findall(r"[-+]?\d+\.?\d*(?:e[-+]?\d+)?", REFERENCE_FILE.read_text())
    }
    figures = {name: value for name, value in vars(pub).items() if name.isupper()}
    assert len(figures) > 15
    for name, value in figures.items():
        for number in value if isinstance(value, tuple) else (value,):
            assert any(math.isclose(abs(number), abs(w), rel_tol=1e-9) for w in written) or (
                number == 0.0
            ), (name, number)


def _box_corners(center, half):
    signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    return np.asarray(center) + signs * np.asarray(half)


def _same_points(got, expected):
    """The same set of points, to 1e-12 m (sorted on their values rounded to 1e-9 m)."""

    def ordered(points):
        points = np.asarray(points)
        return points[np.lexsort(np.round(points, 9).T)]

    np.testing.assert_allclose(ordered(got), ordered(expected), atol=1e-12)


def test_the_body_corners_are_the_urdfs_collision_box_by_hand(robot):
    """DIABLO's body box: origin (0.01, 0, 0.03) m, size 0.24 x 0.30 x 0.14 m."""
    _same_points(robot.body_corners(), _box_corners((0.01, 0.0, 0.03), (0.12, 0.15, 0.07)))


def test_the_body_corners_take_every_shape_fixed_to_the_body_and_no_other(modified_urdf):
    """A cover fixed to the body (named to come after the legs in Pinocchio's order of
    shapes), turned 90 deg about z at
    (0.05, 0, 0.2) m: its box (0.10 x 0.04 x 0.02 m, so +-0.02 in x and +-0.05 in y once
    turned), its cylinder (r 0.03 m, length 0.08 m) and its sphere (r 0.02 m) add their
    bounding boxes' corners; the legs' boxes add none."""
    from wbr_dyn.model.robot_model import load_robot_model

    cover = """
  <link name="z_cover">
    <collision><geometry><box size="0.10 0.04 0.02"/></geometry></collision>
    <collision><geometry><cylinder radius="0.03" length="0.08"/></geometry></collision>
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <joint name="z_cover_joint" type="fixed">
    <parent link="body"/>
    <child link="z_cover"/>
    <origin xyz="0.05 0 0.2" rpy="0 0 1.5707963267948966"/>
  </joint>
</robot>"""
    robot = load_robot_model(modified_urdf(("</robot>", cover)))
    center = (0.05, 0.0, 0.2)
    expected = np.vstack(
        [
            _box_corners((0.01, 0.0, 0.03), (0.12, 0.15, 0.07)),
            _box_corners(center, (0.02, 0.05, 0.01)),
            _box_corners(center, (0.03, 0.03, 0.04)),
            _box_corners(center, (0.02, 0.02, 0.02)),
        ]
    )
    _same_points(robot.body_corners(), expected)


def test_each_legs_columns_are_its_joints_in_the_actuated_order(any_robot):
    """The columns of the logs' joint channels: each names the joint its role says."""
    robot = any_robot
    names = robot.joint_names()
    for side, roles in robot.description.legs.items():
        assert [names[c] for c in robot.columns(side)] == [roles.hip, roles.knee, roles.wheel]
    wheels = [robot.description.legs[side].wheel for side in ("left", "right")]
    assert [names[c] for c in robot.wheel_columns()] == wheels


def test_a_knee_that_bends_the_other_way_takes_the_other_branch(modified_urdf):
    """Both knees' limits mirrored (-2.7 to -0.3 rad): the planar leg takes the negative
    branch (the knee range's sign, no description needed), still matches Pinocchio, and
    its inverse kinematics land inside that range."""
    from wbr_dyn.model.leg_validation import LegValidationTolerances, validate_planar_leg

    limits = '<limit lower="0.3" upper="2.7"'
    robot = load_robot_model(modified_urdf((limits, '<limit lower="-2.7" upper="-0.3"')))
    assert robot.planar_leg.knee_sign == -1
    assert all(r.passed(LegValidationTolerances()) for r in validate_planar_leg(robot, 100))
    _, q2 = robot.planar_leg.inverse_kinematics(robot.nominal_leg_length(), 0.0)
    assert -2.7 < q2 < -0.3
    assert robot.planar_leg.leg_length(q2) == pytest.approx(robot.nominal_leg_length())


def _with_knee(robot, lower, upper, knee_sign=1):
    """The robot with its knee's joint range [lower, upper] rad on the given branch."""
    import dataclasses

    params = dataclasses.replace(robot.parameters, knee_lower=lower, knee_upper=upper)
    leg = dataclasses.replace(robot.planar_leg, knee_sign=knee_sign)
    return dataclasses.replace(robot, parameters=params, planar_leg=leg)


def test_a_knee_range_reaching_both_singularities_is_held_0_3_rad_from_each():
    """A joint range past the straight and the folded leg on either branch: the working
    range is (0.3, pi - 0.3) rad on the + branch and (0.3 - pi, -0.3) rad on the - one."""
    robot = load_robot_model()
    margin = 0.3  # [rad] KNEE_MARGIN
    assert _with_knee(robot, -4.0, 4.0).knee_range() == (margin, math.pi - margin)
    assert _with_knee(robot, -4.0, 4.0, -1).knee_range() == (margin - math.pi, -margin)


@pytest.mark.parametrize(("knee_sign", "lower", "upper"), [(1, 0.1, 0.3), (-1, -0.3, -0.1)])
def test_a_knee_range_meeting_the_working_range_at_one_angle_is_refused(knee_sign, lower, upper):
    """A joint range whose end is the 0.3 rad margin from the straight leg leaves a working
    range of zero width, [0.3, 0.3] (or [-0.3, -0.3]) rad: nothing to stand on."""
    robot = load_robot_model()
    with pytest.raises(ParameterError, match="leaves no working range"):
        _with_knee(robot, lower, upper, knee_sign).knee_range()


def test_hips_moved_off_the_base_origin_leave_the_legs_angles_and_links(modified_urdf):
    """Both hips 30 mm forward of and 10 mm above the base frame's origin: each leg's
    angle offsets and sign conventions, and the planar leg's links, are the shipped
    robot's (the thigh is measured from its own hip)."""
    path = modified_urdf(
        (
            '<origin xyz="0 0.18755 0" rpy="0 0 0"/>',
            '<origin xyz="0.03 0.18755 0.01" rpy="0 0 0"/>',
        ),
        (
            '<origin xyz="0 -0.18755 0" rpy="0 0 0"/>',
            '<origin xyz="0.03 -0.18755 0.01" rpy="0 0 0"/>',
        ),
    )
    moved, shipped = load_robot_model(path), load_robot_model()
    for side in LEG_SIDES:
        a, b = moved.legs[side], shipped.legs[side]
        assert (a.hip_offset, a.knee_offset) == pytest.approx(
            (b.hip_offset, b.knee_offset), abs=1e-12
        )
        assert (a.hip_sign, a.knee_sign, a.wheel_sign) == (b.hip_sign, b.knee_sign, b.wheel_sign)
    assert moved.planar_leg == shipped.planar_leg
