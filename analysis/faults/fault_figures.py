"""A figure per fault run: contact forces, contact verdicts, wheel speed, head height."""

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from wbr_dyn.run_log import RunLog

from ..output.figures import save_figure


def plot_fault_run(log: RunLog, path: Path, title: str, wheel_columns: tuple[int, int]) -> Path:
    """The left leg's forces and verdicts against the engine's truth, both wheels' speeds.

    ``wheel_columns``: the wheels' indices in the joint channels (URDF order).
    """
    figure = Figure(figsize=(8.0, 8.5), layout="constrained")
    force_axes, flag_axes, wheel_axes, z_axes = figure.subplots(4, 1, sharex=True)
    time = log.time
    force_axes.plot(time, log["contact_force_true"][:, 0], color="0.5", lw=0.8, label=log.engine)
    if "normal_force_estimate" in log.channels:
        force_axes.plot(time, log["normal_force_estimate"][:, 0], color="tab:red", lw=0.9,
                        label="estimate (leg + wheel inertia)")  # fmt: skip
    force_axes.set_ylabel("left wheel normal force [N]")
    force_axes.set_ylim(-50.0, 400.0)
    flag_axes.step(time, log["contact_true"][:, 0] + 2.0, where="post", color="0.5", label="true")
    flag_axes.step(time, log["contact_estimated"][:, 0], where="post", color="tab:red",
                   label="detected")  # fmt: skip
    if "airborne" in log.channels:
        flag_axes.fill_between(time, -0.2, 3.2, where=log["airborne"] > 0.5, color="tab:blue",
                               alpha=0.15, label="airborne mode")  # fmt: skip
    flag_axes.set_yticks([0, 1, 2, 3], ["off", "on", "off", "on"])
    flag_axes.set_ylabel("left contact\n(detected, true)")
    velocities = log["joint_velocities"][:, list(wheel_columns)]
    wheel_axes.plot(time, velocities[:, 0], label="left")
    wheel_axes.plot(time, velocities[:, 1], label="right")
    wheel_axes.set_ylabel("wheel speed [rad/s]")
    z_axes.plot(time, log["head_position"][:, 2], color="tab:purple")
    z_axes.set_ylabel("head height [m]")
    z_axes.set_xlabel("time [s]")
    force_axes.set_title(
        f"{title} ({log.status}, max |pitch| {np.max(np.abs(log['pitch'])):.2f} rad)"
    )
    for axes in (force_axes, flag_axes, wheel_axes, z_axes):
        axes.grid(True, alpha=0.3)
    for axes in (force_axes, flag_axes, wheel_axes):
        axes.legend(fontsize=7, loc="upper right")
    return save_figure(figure, path, dpi=100)
