"""Simplified (eqs. 5-9) against full-model and the engine's contact forces, from a log.

Signals, per wheel and sample, all vertical (world z) components in [N]:

- ``estimate``: the planar estimator's support force through the leg,
  recomputed from the logged (true) joint angles and applied torques, with
  given k1, k2 (linear in them: ``estimate_terms``);
- ``pinocchio``: the contact force that full rigid-body dynamics demands
  (``wbr_dyn.model.full_model_forces``), with accelerations from the logged
  velocities: a zero-phase low-pass (``ACCELERATION_CUTOFF``) then central
  differences;
- ``simulator``: the engine's ground-on-wheel force (normal plus friction),
  raw, and through a zero-phase low-pass (``FORCE_CUTOFF``): a simulated
  contact is noisy far above anything a leg can follow;
- ``*_through_leg``: a contact force minus the wheel's weight and inertial
  force, m_w (g + zdd_wheel): the force the leg carries, which is what the
  massless planar leg can see.
"""

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy import signal
from scipy.spatial.transform import Rotation

from wbr_dyn.model.full_model_forces import ContactForceSolver
from wbr_dyn.model.leg_weight import LegWeight
from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.model.urdf_structure import LEG_SIDES
from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.kinds import Terrain

from ..measure.references import wheel_contact

ACCELERATION_CUTOFF = 40.0  # [Hz] on velocities before differentiating
FORCE_CUTOFF = 20.0  # [Hz] on the engine's contact force
MAX_LAG = 0.05  # [s] searched for the lag between two signals


def lowpass(values: np.ndarray, cutoff: float, rate: float) -> np.ndarray:
    """``values`` through a zero-phase 2nd-order Butterworth at ``cutoff`` [Hz], ``rate`` [Hz]."""
    sos = signal.butter(2, cutoff, fs=rate, output="sos")
    return signal.sosfiltfilt(sos, values, axis=0)


def _rate(log: RunLog) -> float:
    return 1.0 / float(np.median(np.diff(log.time)))


def _rotations(log: RunLog) -> np.ndarray:
    """(n, 3, 3) body-to-world rotations from the logged quaternions (x, y, z, w)."""
    return Rotation.from_quat(log["head_orientation"]).as_matrix()


def estimate_terms(log: RunLog, robot: RobotModel, leg_weight: bool = False) -> np.ndarray:
    """(n, 2, 3): per leg, the estimate's parts e0, e1, e2 with estimate = e0 + k1 e1 + k2 e2.

    Vertical support through the leg: -(R_zx f_x + R_zz f_z), f = (J^T)^-1 tau;
    with ``leg_weight`` the torques that hold the leg's links are subtracted
    first (``wbr_dyn.model.leg_weight``), as the estimator does when asked.
    """
    positions, torques = log["joint_positions"], log["joint_torques"]
    rotations = _rotations(log)
    r_zx, r_zz = rotations[:, 2, 0], rotations[:, 2, 2]
    thigh, shank = robot.parameters.thigh_length, robot.parameters.shank_length
    terms = np.zeros((len(log), 2, 3))
    for i, side in enumerate(LEG_SIDES):
        leg = robot.legs[side]
        hip, knee, wheel = robot.columns(side)
        q1 = leg.hip_sign * positions[:, hip] + leg.hip_offset
        q2 = leg.knee_sign * positions[:, knee] + leg.knee_offset
        c1, s1, c12, s12 = np.cos(q1), np.sin(q1), np.cos(q1 + q2), np.sin(q1 + q2)
        j12, j22 = shank * c12, shank * s12
        jacobian = (thigh * c1 + j12, j12, thigh * s1 + j22, j22)
        tau_hip, tau_knee = leg.hip_sign * torques[:, hip], leg.knee_sign * torques[:, knee]
        if leg_weight:
            hold_hip, hold_knee = LegWeight(robot, side).torques_at(jacobian, r_zx, r_zz)
            tau_hip, tau_knee = tau_hip - hold_hip, tau_knee - hold_knee
        tau_wheel = leg.wheel_sign * torques[:, wheel]  # positive forward
        zero = np.zeros(len(log))
        terms[:, i, 0] = _support(jacobian, r_zx, r_zz, tau_hip, tau_knee)
        terms[:, i, 1] = _support(jacobian, r_zx, r_zz, tau_wheel, zero)
        terms[:, i, 2] = _support(jacobian, r_zx, r_zz, zero, tau_wheel)
    return terms


def _support(
    jacobian: tuple[np.ndarray, ...],
    r_zx: np.ndarray,
    r_zz: np.ndarray,
    tau1: np.ndarray,
    tau2: np.ndarray,
) -> np.ndarray:
    """Vertical support through the leg, -(R_zx f_x + R_zz f_z), f = (J^T)^-1 tau."""
    j11, j12, j21, j22 = jacobian
    det = j11 * j22 - j12 * j21
    f_x = (j22 * tau1 - j21 * tau2) / det
    f_z = (j11 * tau2 - j12 * tau1) / det
    return -(r_zx * f_x + r_zz * f_z)


def configurations(log: RunLog, robot: RobotModel) -> tuple[np.ndarray, np.ndarray]:
    """Pinocchio (q, v) of every sample (free-flyer velocity in the base frame)."""
    model = robot.model
    names = robot.joint_names()
    rotations = _rotations(log)
    count = len(log)
    q = np.tile(pin.neutral(model), (count, 1))
    v = np.zeros((count, model.nv))
    q[:, :3] = log["head_position"]
    q[:, 3:7] = log["head_orientation"]
    v[:, :3] = np.einsum("nji,nj->ni", rotations, log["head_velocity"])
    v[:, 3:6] = np.einsum("nji,nj->ni", rotations, log["head_angular_velocity"])
    for column, name in enumerate(names):
        joint = model.joints[model.getJointId(name)]
        angle = log["joint_positions"][:, column]
        if joint.nq == 2:
            q[:, joint.idx_q] = np.cos(angle)
            q[:, joint.idx_q + 1] = np.sin(angle)
        else:
            q[:, joint.idx_q] = angle
        v[:, joint.idx_v] = log["joint_velocities"][:, column]
    return q, v


@dataclass(frozen=True)
class ForceSignals:
    """Vertical force signals [N] of one run, shape (n, 2) for (left, right)."""

    time: np.ndarray
    pinocchio: np.ndarray
    pinocchio_through_leg: np.ndarray
    simulator: np.ndarray
    simulator_filtered: np.ndarray
    simulator_through_leg: np.ndarray
    terms: np.ndarray  # (n, 2, 3), see estimate_terms
    residual: np.ndarray  # (n,) of the full-model solve
    wheel_weight: float  # [N] one wheel

    def estimate(self, k1: float, k2: float) -> np.ndarray:
        """The planar estimate of the support through the leg, (n, 2)."""
        return self.terms[:, :, 0] + k1 * self.terms[:, :, 1] + k2 * self.terms[:, :, 2]


def force_signals(
    log: RunLog, robot: RobotModel, terrain: Terrain, stride: int = 1, leg_weight: bool = False
) -> ForceSignals:
    """All signals of the module doc.

    The full-model solve on every ``stride``-th sample; ``leg_weight``: the estimate's terms with
    the leg links' weight subtracted.
    """
    rate = _rate(log)
    params = robot.parameters
    q, v = configurations(log, robot)
    a = np.gradient(lowpass(v, ACCELERATION_CUTOFF, rate), log.time, axis=0)
    wheels = log["wheel_position"].reshape(-1, 2, 3)
    wheel_acceleration = np.gradient(
        np.gradient(lowpass(wheels[:, :, 2], ACCELERATION_CUTOFF, rate), log.time, axis=0),
        log.time,
        axis=0,
    )
    solver = ContactForceSolver(robot)
    samples = np.arange(0, len(log), stride)
    forces = np.zeros((len(samples), 2, 3))
    residual = np.zeros(len(samples))
    offsets = np.stack(
        [
            wheel_contact(
                terrain,
                wheels[samples, i, 0],
                params.wheel_radius,
                float(np.median(wheels[samples, i, 1])),  # the wheel's side, for one-side steps
            )
            for i in range(2)
        ],
        1,
    )
    for row, k in enumerate(samples):
        points = wheels[k].copy()
        points[:, 0] += offsets[row]
        points[:, 2] = terrain.height(points[:, 0], points[:, 1])
        solution = solver.solve(q[k], v[k], a[k], log["joint_torques"][k], points)
        forces[row], residual[row] = solution.forces, solution.residual
    inertial = params.wheel_mass * (params.gravity + wheel_acceleration[samples])
    vector = log["contact_force_vector_true"].reshape(-1, 2, 3)[samples, :, 2]
    filtered = lowpass(
        log["contact_force_vector_true"].reshape(-1, 2, 3)[:, :, 2], FORCE_CUTOFF, rate
    )[samples]
    return ForceSignals(
        time=log.time[samples],
        pinocchio=forces[:, :, 2],
        pinocchio_through_leg=forces[:, :, 2] - inertial,
        simulator=vector,
        simulator_filtered=filtered,
        simulator_through_leg=filtered - inertial,
        terms=estimate_terms(log, robot, leg_weight)[samples],
        residual=residual,
        wheel_weight=params.wheel_mass * params.gravity,
    )


@dataclass(frozen=True)
class PairStatistics:
    """How one force signal compares with another (both (n, 2), pooled)."""

    rmse: float  # [N]
    bias: float  # [N] mean of first minus second
    correlation: float  # [-]
    lag: float  # [s] the first lags the second by this (negative: leads)


def compare(first: np.ndarray, second: np.ndarray, time: np.ndarray) -> PairStatistics:
    """RMSE, bias, correlation and lag of two signals sampled at ``time``."""
    difference = first - second
    a = (first - first.mean(axis=0)).ravel(order="F")
    b = (second - second.mean(axis=0)).ravel(order="F")
    correlation = float(np.dot(a, b) / np.sqrt(np.dot(a, a) * np.dot(b, b)))
    step = float(np.median(np.diff(time)))
    lags = int(MAX_LAG / step)
    x, y = first[:, 0] - first[:, 0].mean(), second[:, 0] - second[:, 0].mean()
    scores = [
        np.dot(x[max(0, lag) : len(x) + min(0, lag)], y[max(0, -lag) : len(y) - max(0, lag)])
        for lag in range(-lags, lags + 1)
    ]
    return PairStatistics(
        rmse=float(np.sqrt(np.mean(difference**2))),
        bias=float(np.mean(difference)),
        correlation=correlation,
        lag=(int(np.argmax(scores)) - lags) * step,
    )
