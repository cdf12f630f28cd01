"""MuJoCo's wheel contacts (``MujocoBackend._read_contacts``) as a compiled function.

The same sums in the same order as the Python method, over MuJoCo's contact arrays, for
the contacts whose constraint forces are the contact forces themselves (an elliptic
cone, or the normal alone); :mod:`sim.backends.mujoco_backend` gives the conventions.
"""

import numpy as np

from .numerics import kernel


@kernel
def wheel_contacts(
    geoms: np.ndarray,
    frames: np.ndarray,
    positions: np.ndarray,
    addresses: np.ndarray,
    efc_force: np.ndarray,
    side_of: np.ndarray,
    ground: np.ndarray,
    normal_only: bool,
    out: np.ndarray,
) -> None:
    """Per wheel its normal force, contact flag, force vector and point, into ``out``.

    ``out``: normal (2) [N], touch (2), force (left x, y, z, right x, y, z) [N], point (6)
    [m]. ``side_of``: per geom 0 (left wheel), 1 (right wheel) or -1; ``ground``: per geom
    1 for the ground's.
    """
    out[:] = 0.0
    for index in range(geoms.shape[0]):
        geom1, geom2 = geoms[index, 0], geoms[index, 1]
        if ground[geom1]:
            side, sign = side_of[geom2], 1.0
        elif ground[geom2]:
            side, sign = side_of[geom1], -1.0
        else:
            continue
        address = addresses[index]
        if side < 0 or address < 0:
            continue
        n = efc_force[address]
        f1 = 0.0 if normal_only else efc_force[address + 1]
        f2 = 0.0 if normal_only else efc_force[address + 2]
        out[side] += n
        out[2 + side] = 1.0
        base = 4 + 3 * side
        n, f1, f2 = sign * n, sign * f1, sign * f2
        frame = frames[index]
        out[base] += n * frame[0] + f1 * frame[3] + f2 * frame[6]
        out[base + 1] += n * frame[1] + f1 * frame[4] + f2 * frame[7]
        out[base + 2] += n * frame[2] + f1 * frame[5] + f2 * frame[8]
        weight = abs(n)
        point = 10 + 3 * side
        out[point] += weight * positions[index, 0]
        out[point + 1] += weight * positions[index, 1]
        out[point + 2] += weight * positions[index, 2]
    for side in range(2):
        total = out[side]
        if total > 0.0:
            point = 10 + 3 * side
            out[point] /= total
            out[point + 1] /= total
            out[point + 2] /= total
