"""``wbr transmissibility``: sinusoidal terrains over a range of frequencies.

Writes the Bode plot and ``transmissibility.csv`` (a row per controller and
frequency: measured ratio, model, status) to the output folder.
"""

from functools import partial
from pathlib import Path

import numpy as np

from analysis.model_checks.transmissibility import (
    TRANSMISSIBILITY_HEADERS,
    TransmissibilityPoint,
    TransmissibilityRecord,
    measured_ratio,
    plot_transmissibility,
    transmissibility_rows,
    write_transmissibility,
)
from analysis.output.tables import table
from wbr_dyn.control.diablo_controller import DiabloControllerParameters
from wbr_dyn.control.registry import default_parameters
from wbr_dyn.control.suspension import suspension_response
from wbr_dyn.control.target_stabilizer import head_response
from wbr_dyn.model.robot_source import RobotSource
from wbr_dyn.model.wsdip import WsdipModel
from wbr_dyn.terrain.kinds import SineTerrain

from .experiments import Experiment, run_experiments

CYCLES_SECONDS = 6.0  # [s] of terrain per frequency (at least 4 cycles)
MAX_SLOPE = 0.2  # [-] short wavelengths get a smaller amplitude, so the terrain stays drivable


def _terrain(frequency: float, speed: float, amplitude: float) -> SineTerrain:
    """A sine at f = speed / wavelength; its peak slope pi A / lambda capped at MAX_SLOPE."""
    wavelength = speed / frequency
    cycles = max(4, int(np.ceil(CYCLES_SECONDS * frequency)))
    capped = min(amplitude, MAX_SLOPE * wavelength / np.pi)
    return SineTerrain(amplitude=capped, wavelength=wavelength, cycles=cycles)


def transmissibility(
    controllers: tuple[str, ...],
    frequencies: tuple[float, ...],
    speed: float,
    amplitude: float,
    out: Path,
    workers: int | None = None,
    show_progress: bool = True,
    robot_source: RobotSource | None = None,
    overrides: dict[str, object] | None = None,
    scheduler: str | None = None,
) -> tuple[Path, str]:
    """Run every controller over every frequency (``overrides`` on every run).

    The Bode plot and a table.
    """
    robot_source = robot_source or RobotSource()
    robot = robot_source.load()
    terrains = {f: _terrain(f, speed, amplitude) for f in frequencies}
    experiments = [
        Experiment(
            terrains[f],
            controller,
            {**(overrides or {}), "scenario.speed": speed},
            f"f={f:g}",
            robot_source,
        )
        for f in frequencies
        for controller in controllers
    ]
    logs = run_experiments(experiments, workers, show_progress, scheduler=scheduler)
    radius = robot.parameters.wheel_radius
    points = []
    for experiment in experiments:
        log = logs[experiment.key]
        frequency = float(experiment.variant.split("=")[1])
        ratio = measured_ratio(log, terrains[frequency], radius)
        points.append(TransmissibilityPoint(experiment.controller, frequency, ratio, log.status))
    carried = robot.parameters.supported_mass
    grid = np.logspace(np.log10(min(frequencies) / 2), np.log10(max(frequencies) * 2), 200)
    responses = {}
    for controller in controllers:
        params = default_parameters(controller, robot)
        if not isinstance(params, DiabloControllerParameters):
            continue  # a controller of its own: no model to draw
        if params.height_channel == "paper":
            model = WsdipModel.for_stabilizer(params.stabilizer, carried)
            responses[controller] = model.frequency_response
        elif params.height_channel == "target":
            responses[controller] = partial(head_response, params.target, params.stabilizer)
        else:  # the model's wheels are rigid
            law = params.suspension_law(robot)
            responses[controller] = partial(suspension_response, law, carried)
    models = {name: (grid, np.abs(response(grid))) for name, response in responses.items()}
    figure = plot_transmissibility(
        points,
        models,
        out / "transmissibility.png",
        f"terrain to head at {speed:g} m/s, {1000 * amplitude:g} mm p2p",
        next(iter(logs.values())).engine,
    )
    records = [
        TransmissibilityRecord(
            point.controller,
            point.frequency,
            speed,
            terrains[point.frequency].amplitude,
            point.status,
            point.ratio,
            (
                float(np.abs(responses[point.controller](np.array([point.frequency]))[0]))
                if point.controller in responses
                else float("nan")
            ),
        )
        for point in points
    ]
    write_transmissibility(records, out / "transmissibility.csv")
    return figure, table(transmissibility_rows(records), TRANSMISSIBILITY_HEADERS, "simple")
