"""Body-to-world rotations of the IMU's quaternions: plain floats for the 1 kHz step, or numpy."""

import numpy as np

Rotation = tuple[float, float, float, float, float, float, float, float, float]


def rotation_from_quaternion(quaternion: tuple[float, float, float, float]) -> Rotation:
    """Row-major R (r00, r01, ..., r22) of the unit quaternion (x, y, z, w).

    R = I + 2 w [v]x + 2 [v]x^2 with v = (x, y, z); v_world = R v_body.
    """
    x, y, z, w = quaternion
    return (
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - z * w),
        2.0 * (x * z + y * w),
        2.0 * (x * y + z * w),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - x * w),
        2.0 * (x * z - y * w),
        2.0 * (y * z + x * w),
        1.0 - 2.0 * (x * x + y * y),
    )


def rotations_from_quaternions(quaternions: np.ndarray) -> np.ndarray:
    """(N, 3, 3) body-to-world rotations of (N, 4) unit quaternions (x, y, z, w).

    :func:`rotation_from_quaternion` for many at once.
    """
    x, y, z, w = np.asarray(quaternions, dtype=float).T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=1,
    )
