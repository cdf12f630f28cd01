"""The two-mass W-SDIP: the robot as a quarter car, and its optimal suspension.

Vertically, the robot is vehicle suspension's quarter car: the sprung mass
m_s (everything the legs carry, at the hips), the unsprung mass m_u (the two
wheels), the legs an actuator pushing them apart with the force u, and the
tyres a spring k_t on the terrain z_g. Deviations from equilibrium, state

    x = [i, d, v_s, e, v_u]

with d = z_s - z_u - L_0 the leg travel, i its time integral, v_s and v_u the
head's and the wheels' vertical velocities, e = z_u - z_g - e_0 the tyres'
deflection (e < 0 compresses them), and the terrain's vertical velocity w as
the disturbance:

    i'   = d
    d'   = v_s - v_u
    v_s' = u / m_s
    e'   = v_u - w
    v_u' = (-u - k_t e) / m_u

The suspension minimises the integral of

    (a_s / a_max)^2 + (v_s / v_max)^2 + (d / d_max)^2 + (i / i_max)^2
    + (e / e_max)^2 + (u / u_max)^2

(Bryson's rule: each term is 1 at its largest acceptable value), with
a_s = u / m_s, so the acceleration term adds to the force's weight:
R = 1 / u_max^2 + 1 / (m_s a_max)^2. The LQR gain K gives u = -K x. The
integral state removes the static sag a feedforward error would leave.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..validation import require_positive
from .lqr import lqr_gain

STATES = ("travel_integral", "travel", "head_velocity", "tyre_deflection", "wheel_velocity")


@dataclass(frozen=True)
class QuarterCarModel:
    """Masses and tyre of the two-mass W-SDIP (both legs together)."""

    sprung_mass: float  # m_s [kg]
    unsprung_mass: float  # m_u [kg]
    tyre_stiffness: float  # k_t [N/m], both wheels

    def __post_init__(self) -> None:
        require_positive("sprung_mass", self.sprung_mass)
        require_positive("unsprung_mass", self.unsprung_mass)
        require_positive("tyre_stiffness", self.tyre_stiffness)

    def state_space(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(A, B, E) of x' = A x + B u + E w (module doc)."""
        m_s, m_u, k_t = self.sprung_mass, self.unsprung_mass, self.tyre_stiffness
        a = np.zeros((5, 5))
        a[0, 1] = 1.0
        a[1, 2], a[1, 4] = 1.0, -1.0
        a[3, 4] = 1.0
        a[4, 3] = -k_t / m_u
        b = np.array([[0.0], [0.0], [1.0 / m_s], [0.0], [-1.0 / m_u]])
        e = np.array([[0.0], [0.0], [0.0], [-1.0], [0.0]])
        return a, b, e


@dataclass(frozen=True)
class SuspensionWeights:
    """Largest acceptable values of the cost's terms (Bryson's rule; ours)."""

    head_acceleration: float = 1.0  # a_max [m/s^2]
    head_velocity: float = 0.05  # v_max [m/s]
    travel: float = 0.02  # d_max [m] of leg length
    travel_integral: float = 0.05  # i_max [m s]
    tyre_deflection: float = 0.002  # e_max [m]
    force: float = 100.0  # u_max [N], both legs

    def __post_init__(self) -> None:
        for name in (
            "head_acceleration",
            "head_velocity",
            "travel",
            "travel_integral",
            "tyre_deflection",
            "force",
        ):
            require_positive(name, getattr(self, name))


def suspension_gain(model: QuarterCarModel, weights: SuspensionWeights) -> np.ndarray:
    """LQR gain K (1 x 5, order of ``STATES``) of u = -K x minimising the module's cost."""
    a, b, _ = model.state_space()
    q = np.diag(
        [
            weights.travel_integral**-2,
            weights.travel**-2,
            weights.head_velocity**-2,
            weights.tyre_deflection**-2,
            0.0,
        ]
    )
    r = np.array([[weights.force**-2 + (model.sprung_mass * weights.head_acceleration) ** -2]])
    return lqr_gain(a, b, q, r)


def closed_loop(model: QuarterCarModel, gain: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(A - B K, E) of the suspended quarter car."""
    a, b, e = model.state_space()
    return a - b @ np.atleast_2d(gain), e


def head_response(
    model: QuarterCarModel, gain: np.ndarray, frequencies: "np.ndarray | list[float]"
) -> np.ndarray:
    """Terrain-to-head Z_s / Z_g at ``frequencies`` [Hz], complex.

    The head's height z_s = d + e + z_g (deviations), the disturbance
    w = s Z_g: Z_s / Z_g = 1 + s G(s), G = (C_d + C_e) (sI - A_cl)^-1 E.
    """
    a_cl, e = closed_loop(model, gain)
    pick = np.zeros(5)
    pick[1] = pick[3] = 1.0  # d + e
    omega = 2.0 * math.pi * np.atleast_1d(np.asarray(frequencies, dtype=float))
    identity = np.eye(len(pick))
    response = np.array([pick @ np.linalg.solve(1j * w * identity - a_cl, e[:, 0]) for w in omega])
    return 1.0 + 1j * omega * response
