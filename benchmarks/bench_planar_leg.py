"""The leg Jacobian and force solve: plain floats vs numpy vs Pinocchio.

Each variant computes the 2x2 leg Jacobian at one configuration and solves
J^T f = tau for the wheel force f, the per-step work of eq. (8).
"""

import math

import numpy as np
import pinocchio as pin

from wbr_dyn import load_robot_model

from .timing import microseconds_per_call

Q1, Q2, TAU1, TAU2 = -0.7, 1.5, 3.0, -12.0


def run() -> dict[str, object]:
    robot = load_robot_model()
    leg = robot.planar_leg
    length = leg.thigh_length
    model, data = robot.model, robot.model.createData()
    indices = robot.legs["left"]
    q = pin.neutral(model)
    robot.set_leg_configuration(q, "left", Q1, Q2)
    tau = np.array([TAU1, TAU2])
    columns = [indices.hip_v_index, indices.knee_v_index]

    def plain_float() -> tuple[float, float]:
        return leg.solve_jacobian_transpose(Q1, Q2, TAU1, TAU2)

    def plain_float_jacobian() -> tuple[float, float, float, float]:
        return leg.jacobian(Q1, Q2)

    def numpy_solve() -> np.ndarray:
        c1, s1 = np.cos(Q1), np.sin(Q1)
        c12, s12 = np.cos(Q1 + Q2), np.sin(Q1 + Q2)
        jacobian = length * np.array([[c1 + c12, c12], [s1 + s12, s12]])
        return np.linalg.solve(jacobian.T, tau)

    def pinocchio_solve() -> np.ndarray:
        full = pin.computeFrameJacobian(
            model, data, q, indices.wheel_center_frame_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        )
        return np.linalg.solve(full[[0, 2]][:, columns].T, tau)

    reference = np.array(plain_float())
    for variant in (numpy_solve, pinocchio_solve):
        if not np.allclose(variant(), reference, atol=1e-9):
            raise AssertionError(f"{variant.__name__} disagrees with the plain-float solve")
    results = {
        "plain_float_jacobian": microseconds_per_call(plain_float_jacobian),
        "plain_float_jacobian_and_solve": microseconds_per_call(plain_float),
        "numpy_jacobian_and_solve": microseconds_per_call(numpy_solve),
        "pinocchio_frame_jacobian_and_solve": microseconds_per_call(pinocchio_solve),
    }
    base = results["plain_float_jacobian_and_solve"]["median_us"]
    for name in ("numpy_jacobian_and_solve", "pinocchio_frame_jacobian_and_solve"):
        results[name]["times_plain_float"] = results[name]["median_us"] / base
    results["configuration"] = {"q1_rad": Q1, "q2_rad": Q2, "sin_q2": math.sin(Q2)}
    return results
