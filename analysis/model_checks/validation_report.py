"""Text report of ``wbr validate``: the model summary and the leg checks."""

from dataclasses import fields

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
        ("robot (roles from)", f"{robot.name} ({robot.description.source})", ""),
        ("thigh L1 / shank L2", f"{params.thigh_length:.4f} / {params.shank_length:.4f}", "m"),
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


def validation_document(
    robot: RobotModel,
    results: list[LegValidationResult],
    tolerances: LegValidationTolerances,
    stances: list[StaticForceComparison],
    samples: int,
    seed: int,
) -> dict[str, object]:
    """Everything ``wbr validate`` checked, as plain data (its ``--out`` JSON file)."""
    params = robot.parameters
    return {
        "robot": robot.name,
        "urdf": robot.urdf_path.name,
        "nq": robot.model.nq,
        "nv": robot.model.nv,
        "joints": robot.joint_names(),
        "parameters": {item.name: getattr(params, item.name) for item in fields(params)},
        "samples": samples,
        "seed": seed,
        "kinematics": [
            {"leg": result.side, "check": name, "unit": unit, "error": error, "tolerance": tol}
            for result in results
            for name, unit, error, tol in result.checks(tolerances)
        ],
        "static": [
            {
                **{item.name: getattr(row, item.name) for item in fields(row)},
                "error": row.error,
                "uncoupled_error": row.uncoupled_error,
                "leg_weight_error": row.leg_weight_error,
                "passed": bool(row.passed),
            }
            for row in stances
        ],
    }


def passed(document: dict) -> bool:
    """Every kinematic error and every static estimate within its tolerance (NaN fails)."""
    kinematics = all(row["error"] <= row["tolerance"] for row in document["kinematics"])
    return kinematics and all(row["passed"] for row in document["static"])


KINEMATICS_HEADERS = (
    "leg",
    "planar model vs Pinocchio",
    "unit",
    "max error",
    "tolerance",
    "result",
)


def kinematics_rows(document: dict) -> list[tuple[str, ...]]:
    """One row per leg and check: max error, tolerance, pass/fail."""
    return [
        (
            row["leg"],
            row["check"],
            row["unit"],
            f"{row['error']:.3e}",
            f"{row['tolerance']:.0e}",
            "pass" if row["error"] <= row["tolerance"] else "FAIL",
        )
        for row in document["kinematics"]
    ]


STATIC_HEADERS = (
    "leg [m]",
    "push [N]",
    "tau_wheel [N m]",
    "contact F_z [N]",
    "through leg [N]",
    "estimate [N]",
    "error [N]",
    "error k=0 [N]",
    "tolerance [N]",
    "error, leg weight [N]",
    "result",
)


def static_rows(document: dict) -> list[tuple[str, ...]]:
    """The planar estimate against Pinocchio's static contact force, per stance."""
    return [
        (
            f"{row['leg_length']:.2f}",
            f"{row['horizontal_push']:g}",
            f"{round(row['wheel_torque'], 3) + 0.0:.3f}",
            f"{row['contact_force_z']:.2f}",
            f"{row['through_leg_force_z']:.2f}",
            f"{row['estimate_z']:.2f}",
            f"{row['error']:+.3f}",
            f"{row['uncoupled_error']:+.3f}",
            f"{row['tolerance']:.1f}",
            f"{row['leg_weight_error']:+.1e}",
            "pass" if row["passed"] else "FAIL",
        )
        for row in document["static"]
    ]
