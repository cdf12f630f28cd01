"""Terrain-to-head amplitude ratio measured in runs, beside the models' prediction.

A run over a sinusoidal terrain of wavelength lambda at speed v excites the
suspension at f = v / lambda. The ratio is the head height's amplitude at f
over that of the wheel's path (the wheel's envelope of the terrain, not the
raw profile, which a 93.5 mm wheel cannot follow at short wavelengths), each
the magnitude of a least-squares sinusoid at f fitted in the space domain
over the terrain's inner cycles.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.kinds import SineTerrain

from ..measure.references import axle_position, wheel_envelope
from ..output.figures import COLOURS, save_figure
from ..output.result_files import read_records, write_records


@dataclass(frozen=True)
class TransmissibilityPoint:
    """One run's measured ratio."""

    controller: str
    frequency: float  # [Hz]
    ratio: float  # [-] head amplitude / wheel-path amplitude
    status: str


@dataclass(frozen=True)
class TransmissibilityRecord:
    """One controller at one frequency, as ``transmissibility.csv`` holds it."""

    controller: str
    frequency: float  # [Hz]
    speed: float  # [m/s]
    amplitude: float  # [m] peak to peak of the run's sine
    status: str
    measured: float  # [-] head / wheel-path amplitude in the simulator
    model: float  # [-] the controller's model (NaN: it has none)


TRANSMISSIBILITY_HEADERS = ("controller", "f [Hz]", "status", "simulated", "model")


def transmissibility_rows(records: list[TransmissibilityRecord]) -> list[tuple[str, ...]]:
    """Measured ratio beside the model's, a row per controller and frequency."""
    return [
        (
            r.controller,
            f"{r.frequency:g}",
            r.status,
            f"{r.measured:.3f}",
            "-" if r.model != r.model else f"{r.model:.3f}",
        )
        for r in records
    ]


def write_transmissibility(records: list[TransmissibilityRecord], path: Path) -> Path:
    """``records`` as CSV (floats at full precision)."""
    return write_records(path, records, TransmissibilityRecord)


def read_transmissibility(path: Path) -> list[TransmissibilityRecord]:
    """What :func:`write_transmissibility` wrote."""
    return read_records(path, TransmissibilityRecord)


def _amplitude(x: np.ndarray, values: np.ndarray, wavelength: float) -> float:
    phase = 2.0 * np.pi * x / wavelength
    basis = np.column_stack([np.sin(phase), np.cos(phase), np.ones_like(x), x])
    coefficients, *_ = np.linalg.lstsq(basis, values, rcond=None)
    return float(np.hypot(coefficients[0], coefficients[1]))


def measured_ratio(log: RunLog, terrain: SineTerrain, radius: float) -> float:
    """Head amplitude over wheel-path amplitude at the terrain's wavelength."""
    x = axle_position(log)
    inside = (x > terrain.start + terrain.wavelength) & (x < terrain.length - terrain.wavelength)
    if inside.sum() < 10:
        return float("nan")
    head = _amplitude(x[inside], log["head_position"][inside, 2], terrain.wavelength)
    path = _amplitude(x[inside], wheel_envelope(terrain, x[inside], radius), terrain.wavelength)
    return head / path


def plot_transmissibility(
    points: list[TransmissibilityPoint],
    models: dict[str, tuple[np.ndarray, np.ndarray]],
    path: Path,
    title: str,
    engine: str = "simulator",
) -> Path:
    """Model lines (|H| against f) and the ``engine``'s markers, per controller."""
    figure = Figure(figsize=(7.5, 4.5), layout="constrained")
    axes = figure.subplots()
    for controller, (frequencies, gains) in models.items():
        axes.loglog(frequencies, gains, color=COLOURS.get(controller), label=f"{controller}: model")
    for controller in dict.fromkeys(point.controller for point in points):
        mine = [p for p in points if p.controller == controller and np.isfinite(p.ratio)]
        axes.loglog(
            [p.frequency for p in mine],
            [p.ratio for p in mine],
            "o",
            color=COLOURS.get(controller),
            label=f"{controller}: {engine}",
        )
    axes.axhline(1.0, color="0.6", linewidth=0.8, linestyle="--")
    axes.set_xlabel("excitation frequency v / wavelength [Hz]")
    axes.set_ylabel("head / wheel-path amplitude [-]")
    axes.set_title(title)
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(fontsize=7)
    return save_figure(figure, path)
