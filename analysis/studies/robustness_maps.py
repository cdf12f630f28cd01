"""Maps of a stress-matrix study: per terrain family, severity against speed.

One figure per family: a column per controller, a row for the head's z and
one for its v_z RMSE relative to the baseline's (:mod:`.robustness_cells`),
coloured on a log scale around 1 (blue: better than the baseline, red:
worse); a cell where any run fell is black with a cross, one with no
defined ratio (the baseline fell or stopped short) grey. Only the cells of
the controllers' shipped parameters are drawn (a study's other trials, a
payload or a bias, are in its tables).
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import LogNorm

from .robustness_cells import Cell
from .robustness_summary import SEVERITY, label_fields

RATIO_RANGE = (0.25, 4.0)  # [-] the colour scale's ends


def _slug(family: str) -> str:
    return family.replace(", ", "_").replace(" ", "_").replace("-", "_")


def plot_family_maps(cells: list[Cell], folder: Path) -> list[Path]:
    """A PNG per family in ``folder`` (``map_<family>.png``); their paths."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    cells = [cell for cell in cells if not cell.parameters]
    paths = []
    for family in dict.fromkeys(cell.family for cell in cells):
        members = [cell for cell in cells if cell.family == family]
        controllers = list(dict.fromkeys(cell.controller for cell in members))
        terrains = sorted(
            dict.fromkeys(cell.terrain for cell in members),
            key=lambda t: (next(c.severity for c in members if c.terrain == t), t),
        )
        speeds = sorted(dict.fromkeys(cell.speed for cell in members))
        figure, axes = plt.subplots(
            2,
            len(controllers),
            figsize=(2.0 * len(controllers) + 2.0, 0.3 * len(terrains) * 2 + 2.2),
            squeeze=False,
            sharey=True,
            layout="constrained",
        )
        norm = LogNorm(*RATIO_RANGE)
        image = None
        for column, controller in enumerate(controllers):
            found = {(c.terrain, c.speed): c for c in members if c.controller == controller}
            for row, (quantity, attribute) in enumerate((("z", "z_ratio"), ("v_z", "v_z_ratio"))):
                axis = axes[row][column]
                values = np.full((len(terrains), len(speeds)), np.nan)
                for i, terrain in enumerate(terrains):
                    for j, speed in enumerate(speeds):
                        cell = found.get((terrain, speed))
                        if cell is not None and not cell.fell:
                            values[i, j] = getattr(cell, attribute)
                axis.set_facecolor("0.8")
                image = axis.imshow(
                    np.clip(values, *RATIO_RANGE), cmap="RdBu_r", norm=norm, aspect="auto"
                )
                for i, terrain in enumerate(terrains):
                    for j, speed in enumerate(speeds):
                        cell = found.get((terrain, speed))
                        if cell is not None and cell.fell:
                            axis.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, color="k"))
                            axis.plot(j, i, marker="x", color="w", markersize=6)
                axis.set_xticks(range(len(speeds)), [f"{s:g}" for s in speeds], fontsize=7)
                axis.set_yticks(range(len(terrains)), [_short(t) for t in terrains], fontsize=6)
                axis.set_title(f"{controller}: {quantity}", fontsize=8)
                if row == 1:
                    axis.set_xlabel("speed [m/s]", fontsize=7)
        for row in axes:
            row[0].set_ylabel(_axis_name(terrains[0]), fontsize=7)
        figure.suptitle(f"{family}: RMSE / baseline's (black x: fell)", fontsize=9)
        if image is not None:
            figure.colorbar(image, ax=axes, shrink=0.6, label="ratio to the baseline")
        path = folder / f"map_{_slug(family)}.png"
        figure.savefig(path, dpi=90)
        plt.close(figure)
        paths.append(path)
    return paths


def _shown(terrain: str) -> tuple[str, list[str], dict[str, str]]:
    """(kind, the names a map shows, severity first, without side or cycles, fields)."""
    kind, fields = label_fields(terrain)
    names = [name for name in fields if name not in ("side", "cycles")]
    severity = SEVERITY.get(kind)
    if severity in names:
        names.remove(severity)
        names.insert(0, severity)
    return kind, names, fields


def _short(terrain: str) -> str:
    """A terrain label's numbers, for a map's axis."""
    _, names, fields = _shown(terrain)
    return ", ".join(fields[name] for name in names) or terrain


def _axis_name(terrain: str) -> str:
    """The names of the numbers :func:`_short` shows."""
    kind, names, _ = _shown(terrain)
    return ", ".join(names) + " [m, rad]" if names else kind
