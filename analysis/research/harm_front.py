"""The do-no-harm rule against the target stabilizer's design family, from its model.

The rule of :mod:`.robustness_envelope` asks two things of one controller:
a head z no worse than the baseline's (within ``HARM_MARGIN``) in every cell
of the envelope, and a v_z at least 25% better in most of them. For the
target stabilizer (:mod:`wbr_dyn.control.wiener_target`) both follow from
its design: its spectrum's waviness w (how much of the terrain is slow),
the grade G_g of its persisting ramps, and its velocity weight lambda (how
much the head's velocity counts against its height). This module asks
where the whole family stands.

A study of the baseline with its logs kept (``studies/robustness_logs.toml``)
gives each cell's wheel path and its measured window. The design's model
(:func:`~analysis.bounds.target_prediction.predicted_head`: the washouts, the
filter, the leg servo; Delta L inside the travel margin) gives the head
each design of ``design_family`` would give there, with no simulator, and
the same model with Delta L held at zero gives the baseline's rigid legs
(``MODEL_BASELINE``). Their z and v_z RMSE (primary reference) make the
cell's ratios, model against model, and the rule's shares come from the
same code as the simulated controllers' (:func:`harm_shares`). The model
leaves out what :mod:`.target_prediction` names (the sensors' noise, the
pitch and balance loop, the wheel's contact, the returns of Delta L at
impacts and near the end stops): on the head's z it predicts the
simulator's share of harmless cells closely; its v_z shares are optimistic,
most on slow terrain and at curbs, where most of the simulated baseline's
v_z error is the robot's own motion rather than the terrain's. The stress
matrix of ``studies/robustness_target.toml`` measures the shipped design in
PyBullet.
"""

from dataclasses import dataclass
from pathlib import Path

from wbr_dyn.control.head_stabilizer import HeadStabilizerParameters
from wbr_dyn.control.target_stabilizer import TargetParameters
from wbr_dyn.control.wiener_target import TargetDesign
from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.run_log import RunLog

from ..bounds.target_prediction import head_rmse, travel_around
from ..measure.metrics import logged_window
from ..measure.references import PRIMARY_REFERENCE
from ..studies.robustness_cells import Cell, study_cells
from ..studies.robustness_envelope import harm_met, harm_shares
from ..studies.robustness_summary import runs_by_key
from ..studies.study_table import TABLE, read_study_table
from .design_family import design_family

BASELINE = "baseline"
MODEL_BASELINE = "baseline (model)"  # the model's rigid legs: Delta L = 0
RUNS = "runs"  # the study's folder of logs (sim.study.run_task)


@dataclass(frozen=True)
class FrontPoint:
    """One design's do-no-harm shares over the envelope's cells, from the model."""

    label: str
    waviness: float  # [-]
    grade: float  # [m^3]
    velocity_weight: float  # lambda [s]
    shipped: bool  # the design TargetParameters ships
    cells: int  # envelope cells with a ratio
    harmless: float  # [-] share with z within HARM_MARGIN
    better: float  # [-] share with v_z at most BETTER_RATIO
    met: bool


def _model_rmse(
    log: RunLog, robot: RobotModel, designs: dict[str, TargetDesign]
) -> dict[str, tuple[float, float]] | None:
    """Per design and ``MODEL_BASELINE``.

    The model's (z, v_z) RMSE on the run's wheel path, primary reference; None when the run never
    reached its terrain.
    """
    found = logged_window(log, robot.parameters.wheel_radius, ("terrain", PRIMARY_REFERENCE))
    if found is None:
        return None
    window, paths = found
    parameters = TargetParameters.for_robot(robot)
    servo = parameters.servo(HeadStabilizerParameters.for_robot(robot))
    travel = travel_around(log, robot, parameters.travel_margin)
    found = {}
    for label, design in {**designs, MODEL_BASELINE: parameters.design}.items():
        limits = (0.0, 0.0) if label == MODEL_BASELINE else travel
        found[label] = head_rmse(design, servo, log.time, paths, PRIMARY_REFERENCE, window, limits)
    return found


def model_rows(
    rows: list[dict], folder: Path, robot: RobotModel, designs: dict[str, TargetDesign]
) -> list[dict]:
    """Table rows of each design and of ``MODEL_BASELINE`` as a controller named by its label.

    For every baseline run that completed and left a log: the run's z and v_z RMSE rows
    (primary reference) with the model's values, nothing else the model does not give.
    """
    runs = runs_by_key(rows)
    figures = {("z", "RMSE", PRIMARY_REFERENCE), ("v_z", "RMSE", PRIMARY_REFERENCE)}
    by_key: dict[str, list[dict]] = {}
    for row in rows:
        if (row["quantity"], row["metric"], row["reference"]) in figures:
            by_key.setdefault(row["key"], []).append(row)
    made = []
    for key, run in runs.items():
        path = Path(folder) / RUNS / f"{key}.npz"
        if run["controller"] != BASELINE or not run["completed"] or not path.is_file():
            continue
        found = _model_rmse(RunLog.load(path), robot, designs)
        if found is None:
            continue
        for label, (z, v_z) in found.items():
            values = {("z", "RMSE", PRIMARY_REFERENCE): z, ("v_z", "RMSE", PRIMARY_REFERENCE): v_z}
            for row in by_key[key]:
                value = values[row["quantity"], row["metric"], row["reference"]]
                made.append({**row, "key": f"{key}/{label}", "controller": label, "value": value})
    return made


def model_cells(folder: Path, robot: RobotModel, designs: dict[str, TargetDesign]) -> list[Cell]:
    """The stress-matrix cells of each of ``designs`` (and of ``MODEL_BASELINE``) from the model.

    On the baseline runs of the study in ``folder``, ratios model against model.
    """
    if not (Path(folder) / TABLE).is_file():
        raise ParameterError(
            f"{folder} holds no study table ({TABLE}); run `wbr study` with a baseline study "
            "whose keep_logs is true (studies/robustness_logs.toml) and give its folder"
        )
    rows = read_study_table(folder)
    return study_cells(model_rows(rows, folder, robot, designs), MODEL_BASELINE)


def harm_front(folder: Path, robot: RobotModel) -> list[FrontPoint]:
    """Every design of :func:`design_family`'s do-no-harm shares over the envelope.

    Of the baseline study in ``folder`` (its table and its logs).
    """
    shipped = TargetParameters.for_robot(robot).design
    designs = design_family(shipped)
    cells = model_cells(folder, robot, designs)
    points = []
    for label, design in designs.items():
        _, rated, harmless, better = harm_shares([c for c in cells if c.controller == label])
        points.append(
            FrontPoint(
                label,
                design.spectrum.waviness,
                design.spectrum.grade,
                design.velocity_weight,
                design == shipped,
                len(rated),
                harmless,
                better,
                bool(rated) and harm_met(harmless, better),
            )
        )
    return points


def front_figure(points: list[FrontPoint], path: Path, target: tuple[float, float]) -> Path:
    """Each design's shares (harmless against better) beside the rule's ``target`` corner."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot

    figure, axes = pyplot.subplots(figsize=(6.0, 4.5))
    for waviness, grade in dict.fromkeys((p.waviness, p.grade) for p in points):
        mine = [p for p in points if (p.waviness, p.grade) == (waviness, grade)]
        mine.sort(key=lambda p: p.velocity_weight)
        axes.plot(
            [100 * p.harmless for p in mine],
            [100 * p.better for p in mine],
            "o-" if grade == 0.0 else "s--",
            label=f"w = {waviness:g}" + (f", G_g = {grade:g}" if grade else ""),
        )
    for point in points:
        if point.shipped:
            axes.plot(
                100 * point.harmless, 100 * point.better, "k*", markersize=14, label="shipped"
            )
    axes.axvline(100 * target[0], color="grey", linestyle="--")
    axes.axhline(100 * target[1], color="grey", linestyle="--")
    axes.fill_between([100 * target[0], 101], 100 * target[1], 101, color="green", alpha=0.15)
    axes.set_xlim(0, 101)
    axes.set_ylim(0, 101)
    axes.set_xlabel("envelope cells with z within 10% of the baseline [%]")
    axes.set_ylabel("cells with v_z 25% better [%]")
    axes.set_title("Do-no-harm over the target design's family (model)")
    axes.legend(fontsize=7, loc="lower left", title="lambda rising along each", title_fontsize=7)
    figure.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=100)
    pyplot.close(figure)
    return path
