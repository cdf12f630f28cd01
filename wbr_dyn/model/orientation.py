"""Body-to-world rotation from the IMU's quaternion, in plain floats for the 1 kHz step."""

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
