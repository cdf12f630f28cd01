"""Text report of ``wbr validate``: the model summary and the leg checks."""

from tabulate import tabulate

from wbr_dyn.model.leg_validation import LegValidationResult, LegValidationTolerances
from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.model.static_stance import StaticForceComparison


def model_summary(robot: RobotModel) -> str:
    """Masses, lengths, dimensions and joints read off the Pinocchio model."""
    params = robot.parameters
    model = robot.model
    rows = [
        ("URDF", str(robot.urdf_path), ""),
        ("nq / nv", f"{model.nq} / {model.nv}", ""),
        ("joints", ", ".join(robot.joint_names()), ""),
        ("link length L", f"{params.link_length:.4f}", "m"),
        ("wheel radius", f"{params.wheel_radius:.4f}", "m"),
        ("hip lateral offset", f"{params.hip_lateral_offset:.5f}", "m"),
        ("wheel lateral offset", f"{params.wheel_lateral_offset:.4f}", "m"),
        ("head (body) mass m_H", f"{params.head_mass:.4f}", "kg"),
        ("leg mass (thigh + shank, each)", f"{params.leg_mass:.4f}", "kg"),
        ("wheel mass (each)", f"{params.wheel_mass:.4f}", "kg"),
        ("wheel axial inertia", f"{params.wheel_axial_inertia:.5f}", "kg m^2"),
        ("total mass", f"{params.total_mass:.4f}", "kg"),
        ("hip range q1", f"[{params.hip_lower:.3f}, {params.hip_upper:.3f}]", "rad"),
        ("knee range q2", f"[{params.knee_lower:.3f}, {params.knee_upper:.3f}]", "rad"),
        (
            "effort limits hip / knee / wheel",
            f"{params.hip_effort_limit:g} / {params.knee_effort_limit:g} / "
            f"{params.wheel_effort_limit:g}",
            "N m",
        ),
    ]
    return tabulate(
        rows, headers=("model", "value", "unit"), tablefmt="simple", maxcolwidths=[None, 64, None]
    )


def validation_table(
    results: list[LegValidationResult], tolerances: LegValidationTolerances
) -> str:
    """One row per leg and check: max error, tolerance, pass/fail."""
    rows = [
        (
            result.side,
            name,
            unit,
            f"{error:.3e}",
            f"{tol:.0e}",
            "pass" if error <= tol else "FAIL",
        )
        for result in results
        for name, unit, error, tol in result.checks(tolerances)
    ]
    headers = ("leg", "planar model vs Pinocchio", "unit", "max error", "tolerance", "result")
    return tabulate(rows, headers=headers, tablefmt="simple")


def static_force_table(rows: list[StaticForceComparison]) -> str:
    """The planar estimate against Pinocchio's static contact force, per stance."""
    table = [
        (
            f"{row.leg_length:.2f}",
            f"{row.horizontal_push:g}",
            f"{round(row.wheel_torque, 3) + 0.0:.3f}",
            f"{row.contact_force_z:.2f}",
            f"{row.through_leg_force_z:.2f}",
            f"{row.estimate_z:.2f}",
            f"{row.error:+.3f}",
            f"{row.uncoupled_error:+.3f}",
            f"{row.tolerance:.1f}",
            "pass" if row.passed else "FAIL",
        )
        for row in rows
    ]
    headers = (
        "leg [m]",
        "push [N]",
        "tau_wheel [N m]",
        "contact F_z [N]",
        "through leg [N]",
        "estimate [N]",
        "error [N]",
        "error k=0 [N]",
        "tolerance [N]",
        "result",
    )
    return tabulate(
        table,
        headers=headers,
        tablefmt="simple",
        disable_numparse=True,
        colalign=("right",) * (len(headers) - 1) + ("left",),
    )
