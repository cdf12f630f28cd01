"""The controllers' plain-float rotation, and the vectorized one, against scipy's."""

import numpy as np
from scipy.spatial.transform import Rotation

from wbr_dyn.model.orientation import rotation_from_quaternion, rotations_from_quaternions


def test_rotation_from_quaternion_matches_scipy():
    quaternions = Rotation.random(200, random_state=5).as_quat()  # (x, y, z, w)
    for quaternion in quaternions:
        ours = np.array(rotation_from_quaternion(tuple(quaternion))).reshape(3, 3)
        np.testing.assert_allclose(ours, Rotation.from_quat(quaternion).as_matrix(), atol=1e-14)


def test_a_pitch_about_y_tilts_the_body_x_axis_down():
    """Hand-derived: +0.3 rad about +y sends the body's x axis to (cos, 0, -sin)."""
    half = 0.15
    r = rotation_from_quaternion((0.0, np.sin(half), 0.0, np.cos(half)))
    np.testing.assert_allclose((r[0], r[3], r[6]), (np.cos(0.3), 0.0, -np.sin(0.3)), atol=1e-15)


def test_many_rotations_at_once_are_scipy_s():
    rng = np.random.default_rng(5)
    quaternions = rng.normal(size=(50, 4))
    quaternions /= np.linalg.norm(quaternions, axis=1)[:, None]
    np.testing.assert_allclose(
        rotations_from_quaternions(quaternions),
        Rotation.from_quat(quaternions).as_matrix(),  # scipy's order is (x, y, z, w) too
        atol=1e-14,
    )
