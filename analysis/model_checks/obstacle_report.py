"""The obstacle limits of ``wbr_dyn.model.obstacle_limits`` as tables and a JSON record."""

import math

from wbr_dyn.model.obstacle_limits import LIMITS, ObstacleLimits

SPEEDS = (0.1, 0.2, 0.5, 1.0)  # [m/s] the momentum bound's speeds
LIMIT_HEADERS = ("obstacle", "friction", "torque", "lean", "limit", "set by")
MOMENTUM_HEADERS = ("speed [m/s]", "curb, upper bound [cm]")


def limit_rows(limits: ObstacleLimits) -> list[tuple[str, ...]]:
    """The curb and the ramp each condition allows, and the least (``LIMIT_HEADERS``)."""
    curbs, angles = limits.curbs(), limits.angles()
    binding = limits.binding()
    return [
        (
            "two-wheel curb [cm]",
            *(f"{100.0 * curbs[name]:.2f}" for name in LIMITS),
            f"{100.0 * limits.curb():.2f}",
            binding,
        ),
        (
            "ramp [deg]",
            *(f"{math.degrees(angles[name]):.1f}" for name in LIMITS),
            f"{math.degrees(limits.ramp()):.1f}",
            binding,
        ),
    ]


def momentum_rows(limits: ObstacleLimits, speeds: tuple[float, ...] = SPEEDS) -> list[tuple]:
    """The momentum bound at each of ``speeds`` [m/s] (``MOMENTUM_HEADERS``)."""
    return [(f"{v:g}", f"{100.0 * limits.momentum_curb(v):.2f}") for v in speeds]


def limits_record(limits: ObstacleLimits, speeds: tuple[float, ...] = SPEEDS) -> dict:
    """Every figure of the limits, for a JSON file (SI units)."""
    height = limits.curb()
    return {
        "inputs": {
            "wheel_radius_m": limits.wheel_radius,
            "weight_N": limits.weight,
            "friction": limits.friction,
            "wheel_torque_Nm": limits.wheel_torque,
            "gravity_torque_Nm": limits.gravity_torque,
            "max_lean_rad": limits.max_lean,
        },
        "curb_m": height,
        "curb_by_condition_m": limits.curbs(),
        "binding": limits.binding(),
        "curb_torque_Nm": limits.curb_torque(height),
        "curb_lean_rad": limits.curb_lean(height),
        "ramp_rad": limits.ramp(),
        "ramp_by_condition_rad": limits.angles(),
        "momentum_curb_m": {f"{v:g}": limits.momentum_curb(v) for v in speeds},
        "impact_stop_speed_m_s": limits.impact_stop_speed(),
    }
