"""Bode magnitude of the W-SDIP's terrain-to-head response."""

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from wbr_dyn.model.wsdip import WsdipModel

from ..output.figures import save_figure


def plot_transmissibility(
    models: dict[str, WsdipModel],
    path: Path,
    frequencies: np.ndarray | None = None,
    title: str = "W-SDIP: terrain height to head height",
) -> Path:
    """Write |Z_h / Z_g| against frequency [Hz] for each model to a PNG."""
    frequencies = np.logspace(-1, 1.7, 400) if frequencies is None else frequencies
    figure = Figure(figsize=(7.0, 4.2), layout="constrained")
    axes = figure.add_subplot()
    styles = ("-", "--", ":", "-.")
    for index, (label, model) in enumerate(models.items()):
        response = np.abs(model.frequency_response(frequencies))
        axes.loglog(frequencies, response, styles[index % len(styles)], linewidth=1.8, label=label)
    axes.axhline(1.0, color="0.6", linewidth=0.8, linestyle="--")
    axes.set_xlabel("terrain frequency under the wheel [Hz]  (speed / wavelength)")
    axes.set_ylabel("head / terrain amplitude [-]")
    axes.set_title(title)
    axes.grid(True, which="both", alpha=0.3)
    axes.legend()
    return save_figure(figure, path, dpi=120)
