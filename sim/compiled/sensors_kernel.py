"""The sensor model (``sim.sensors.Sensors.read``) as a compiled function.

The true readings plus this step's row of noise (drawn by the Python
:class:`~sim.sensors.Sensors`, so both paths read the same generator), the
orientation turned by its small rotation, and a delay of whole periods kept in a ring
of the last ``delay_steps + 1`` readings; :mod:`sim.sensors` gives the model.
"""

import math

import numpy as np

from .numerics import kernel

# ring_state's slots: the next row to write, and how many rows hold a reading
RING_HEAD, RING_COUNT = 0, 1


@kernel
def _perturb(
    x: float, y: float, z: float, w: float, rx: float, ry: float, rz: float, out: np.ndarray
) -> None:
    """``sensors._perturb``: (x, y, z, w) turned by the body-frame rotation vector ``r``."""
    angle = math.sqrt(rx**2 + ry**2 + rz**2)
    if angle == 0.0:
        out[0], out[1], out[2], out[3] = x, y, z, w
        return
    scale = math.sin(0.5 * angle) / angle
    dx, dy, dz = rx * scale, ry * scale, rz * scale
    dw = math.cos(0.5 * angle)
    out[0] = w * dx + x * dw + y * dz - z * dy
    out[1] = w * dy - x * dz + y * dw + z * dx
    out[2] = w * dz + x * dy - y * dx + z * dw
    out[3] = w * dw - x * dx - y * dy - z * dz


@kernel
def sensors_read(
    ring: np.ndarray, ring_state: np.ndarray, noise: np.ndarray, true: np.ndarray, out: np.ndarray
) -> None:
    """``Sensors.read``: the reading ``delay_steps`` periods old into ``out``.

    ``true`` and ``out``: the joints' positions, velocities and torques (n each), the
    orientation (x, y, z, w), the gyro and the accelerometer; ``noise``: this step's row.
    """
    n = (len(true) - 10) // 3
    depth = ring.shape[0]
    head = ring_state[RING_HEAD]
    row = ring[head]
    for j in range(3 * n):
        row[j] = true[j] + noise[j]
    for k in range(3):
        row[3 * n + 4 + k] = true[3 * n + 4 + k] + noise[3 * n + k]  # gyro
        row[3 * n + 7 + k] = true[3 * n + 7 + k] + noise[3 * n + 3 + k]  # accelerometer
    q, r = 3 * n, 3 * n + 6
    _perturb(
        true[q], true[q + 1], true[q + 2], true[q + 3], noise[r], noise[r + 1], noise[r + 2],
        row[q : q + 4],
    )  # fmt: skip
    ring_state[RING_COUNT] = min(ring_state[RING_COUNT] + 1, depth)
    ring_state[RING_HEAD] = (head + 1) % depth
    oldest = (ring_state[RING_HEAD] - ring_state[RING_COUNT]) % depth
    out[:] = ring[oldest]
