"""Figures of a reproduction: the paper's Figs. 5-7 and the robot's path."""

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.kinds import Terrain

from ..measure.metrics import measured_window
from ..measure.references import (
    PRIMARY_REFERENCE,
    axle_position,
    head_reference,
    settled_head_height,
    wheel_envelope,
)

COLOURS = {
    "baseline": "tab:blue",
    "admittance": "tab:orange",
    "skyhook": "tab:green",
    "lqr-suspension": "tab:red",
    "hybrid-suspension": "tab:brown",
}


def save_figure(figure: Figure, path: Path, dpi: int = 110) -> Path:
    """Write ``figure`` to ``path`` (its folder made if missing); the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=dpi)
    return path


def plot_experiment(
    logs: dict[str, RunLog],
    terrain: Terrain,
    radius: float,
    wheel_weight: float,
    path: Path,
    title: str,
) -> Path:
    """Head z, head v_z and the contact force against time, per controller.

    The estimate of the contact force is the support through both legs plus
    the wheels' weight (what the planar leg cannot see at rest); the engine's
    is the wheels' normal force. The dashed line is the primary reference.
    """
    figure = Figure(figsize=(8.0, 8.0), layout="constrained")
    z_axes, v_axes, f_axes = figure.subplots(3, 1, sharex=True)
    for label, log in logs.items():
        colour = COLOURS.get(label)
        mask = measured_window(log, terrain)
        time = log.time[mask]
        reference = head_reference(log, terrain, radius, PRIMARY_REFERENCE)
        z_axes.plot(time, log["head_position"][mask, 2], color=colour, label=label)
        z_axes.plot(
            time,
            reference.height[mask],
            "--",
            color=colour,
            linewidth=0.9,
            label=f"{label}: reference",
        )
        v_axes.plot(time, log["head_velocity"][mask, 2], color=colour, label=label)
        true = log["contact_force_true"][mask].sum(axis=1)
        f_axes.plot(
            time, true, color=colour, alpha=0.35, linewidth=0.7, label=f"{label}: {log.engine}"
        )
        if "support_force_estimate" in log.channels:  # a controller that estimates it
            estimate = log["support_force_estimate"][mask].sum(axis=1) + wheel_weight
            f_axes.plot(
                time,
                estimate,
                color=colour,
                linewidth=1.2,
                label=f"{label}: estimate + wheel weight",
            )
    z_axes.set_ylabel("head height z [m]")
    v_axes.set_ylabel("head vertical velocity v_z [m/s]")
    f_axes.set_ylabel("total contact force [N]")
    f_axes.set_xlabel("time [s]")
    z_axes.set_title(title)
    for axes in (z_axes, v_axes, f_axes):
        axes.grid(True, alpha=0.3)
        axes.legend(fontsize=7, loc="best")
    return save_figure(figure, path)


def plot_controllers(
    logs: dict[str, RunLog], terrain: Terrain, radius: float, path: Path, title: str
) -> Path:
    """Head z, head v_z and the mean leg length of every controller on one terrain.

    One reference (dashed, the primary, from the first run's path: the runs'
    paths differ by millimetres). Each run is measured against its own
    settled height, so each head height is drawn shifted by the difference
    of its settled height from the first run's (the admittance settles lower).
    """
    figure = Figure(figsize=(8.0, 8.0), layout="constrained")
    z_axes, v_axes, leg_axes = figure.subplots(3, 1, sharex=True)
    first = next(iter(logs.values()))
    mask = measured_window(first, terrain)
    reference = head_reference(first, terrain, radius, PRIMARY_REFERENCE)
    z_axes.plot(first.time[mask], reference.height[mask], "k--", linewidth=0.9, label="reference")
    v_axes.plot(first.time[mask], reference.velocity[mask], "k--", linewidth=0.9)
    settled = settled_head_height(first)
    for label, log in logs.items():
        colour = COLOURS.get(label)
        mask = measured_window(log, terrain)
        time = log.time[mask]
        shift = settled - settled_head_height(log)
        z_axes.plot(time, log["head_position"][mask, 2] + shift, color=colour, label=label)
        v_axes.plot(time, log["head_velocity"][mask, 2], color=colour, linewidth=0.9)
        leg_axes.plot(time, log["leg_length"][mask].mean(axis=1), color=colour)
    z_axes.set_ylabel("head z [m], settled aligned")
    v_axes.set_ylabel("head v_z [m/s]")
    leg_axes.set_ylabel("mean leg length [m]")
    leg_axes.set_xlabel("time [s]")
    z_axes.set_title(title)
    z_axes.legend(fontsize=7, loc="best")
    for axes in (z_axes, v_axes, leg_axes):
        axes.grid(True, alpha=0.3)
    return save_figure(figure, path)


def plot_terrain_path(log: RunLog, terrain: Terrain, radius: float, path: Path, title: str) -> Path:
    """The terrain, the wheel's envelope, and the wheel-centre and head paths."""
    figure = Figure(figsize=(8.0, 3.6), layout="constrained")
    axes = figure.subplots()
    x_axle = axle_position(log)
    x = np.linspace(min(-0.5, x_axle.min()), max(terrain.length + 1.0, x_axle.max()), 2000)
    axes.fill_between(
        x, terrain.height(x), terrain.height(x).min() - 0.05, color="0.85", label="terrain"
    )
    axes.plot(
        x, wheel_envelope(terrain, x, radius), color="0.4", linewidth=0.8, label="wheel envelope"
    )
    wheels = log["wheel_position"]
    axes.plot(x_axle, 0.5 * (wheels[:, 2] + wheels[:, 5]), color="tab:green", label="wheel centre")
    axes.plot(
        log["head_position"][:, 0], log["head_position"][:, 2], color="tab:purple", label="head"
    )
    axes.set_xlabel("forward position x [m]")
    axes.set_ylabel("height [m]")
    axes.set_title(title)
    axes.set_aspect("equal", adjustable="datalim")
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize=7, loc="upper right")
    return save_figure(figure, path)
