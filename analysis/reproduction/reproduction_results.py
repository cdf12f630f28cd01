"""What a reproduction measured, as small tables: written beside the report, read by the docs.

``wbr reproduce`` and ``wbr compare`` turn their run logs into a
:class:`Reproduction` (:func:`measure`), save it as a handful of small files
(``FILES``: CSV and JSON, every float at full precision) and render the
report from the copy read back, so the report and the docs, which read the
same files, show the same numbers.

- ``metrics.csv``: every metric of every measured run against every reference;
- ``runs.csv``: per run, its status, contact detection and what it asked of
  the legs in the measured window;
- ``bounds.csv``: the causal bound per terrain, quantity and memory;
- ``wsdip.csv``: the W-SDIP model's terrain-to-head gain for the gains used;
- ``predictions.csv``: the target stabilizer's own model of its head per terrain
  (:mod:`.target_prediction`), and its design family's (:mod:`.target_family`),
  where it ran;
- ``job.json``: what the job did (robot, simulator, speeds, terrains, gains,
  wall time, versions).
"""

import dataclasses
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from wbr_dyn.control.head_stabilizer import HeadStabilizerParameters
from wbr_dyn.exceptions import ParameterError, RunLogError
from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.model.wsdip import WsdipModel
from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.files import terrain_from_record
from wbr_dyn.terrain.kinds import Terrain

from ..bounds.causal_bound import DEFAULT_MEMORY, BoundSignals, CausalBound, causal_bounds
from ..bounds.target_prediction import CONTROLLER as TARGET_CONTROLLER
from ..bounds.target_prediction import PredictionInputs, PredictionRecord, prediction_records
from ..measure.metrics import METRICS, QUANTITIES, HeadMetrics, measured_window, metrics_against
from ..measure.references import PRIMARY_REFERENCE, HeadReference, head_references
from ..model_checks.full_model_comparison import FORCE_CUTOFF, lowpass
from ..output.result_files import read_csv, read_records, write_atomically, write_csv, write_records

FILES = ("metrics.csv", "runs.csv", "bounds.csv", "wsdip.csv", "predictions.csv", "job.json")
MEMORIES = (0.5, 1.0, 2.0, 4.0)  # [s] the bound's sensitivity to the filter's memory
WSDIP_FREQUENCIES = (0.25, 0.5, 1.0, 2.0, 3.3, 5.0, 10.0)  # [Hz]


@dataclass(frozen=True)
class ExperimentResult:
    """Metrics of one terrain: per run key and reference."""

    terrain: str
    metrics: dict[str, dict[str, HeadMetrics]]  # run key -> reference -> metrics
    statuses: dict[str, str]


@dataclass(frozen=True)
class RunRecord:
    """One run of the job: its status and what it did in the measured window.

    Contact figures are NaN for a run that was not measured or whose
    controller logs no contact detection; the leg figures for a run not
    measured.
    """

    key: str  # terrain/controller[/variant]
    status: str
    ended_at: float  # [s]
    measured: bool
    detected_on_ground: float  # [-] samples with both legs on the ground, as detected
    true_contact: float  # [-] samples with both wheels touching, as the simulator says
    agreement: float  # [-] samples where the two agree
    off_events: float  # detected lift-offs (a count; NaN when not known)
    leg_length_min: float  # [m] either leg
    leg_length_max: float  # [m]
    travel: float  # [m] peak-to-peak of the legs' mean length
    peak_knee_torque: float  # [N m] either knee
    rms_knee_torque: float  # [N m]
    # [N] per wheel, RMS of the estimator's F_z + the wheel's weight against the
    # engine's normal force, both low-passed at FORCE_CUTOFF; NaN without an estimate
    force_error_rms: float
    # [N] per wheel, RMS of the engine's normal force above FORCE_CUTOFF (raw less
    # low-passed): how rough the simulated contact is
    contact_noise_rms: float
    # [m] where the axle's midpoint ended (world x): where a stall stopped; NaN in files
    # written before it was recorded
    axle_x_end: float = math.nan

    @property
    def terrain(self) -> str:
        """The run's terrain, from its key."""
        return self.key.split("/")[0]

    @property
    def controller(self) -> str:
        """The run's controller, from its key."""
        return self.key.split("/")[1]

    @property
    def variant(self) -> str:
        """The run's variant ("m=0.5"), "" for none."""
        return self.key.split("/", 2)[2] if self.key.count("/") == 2 else ""


@dataclass(frozen=True)
class BoundRecord(CausalBound):
    """The causal bound on one terrain (``name``), for one quantity and filter memory."""

    quantity: str = "z"  # "z" [m] or "v_z" [m/s]
    memory: float = DEFAULT_MEMORY  # [s]


@dataclass
class Reproduction:
    """Everything a reproduction report shows, without the logs."""

    experiments: dict[str, ExperimentResult]
    runs: list[RunRecord]
    bounds: list[BoundRecord]
    wsdip: list[tuple[str, float, float]]  # (model, frequency [Hz], |Z_h / Z_g|)
    job: dict[str, object] = field(default_factory=dict)
    predictions: list[PredictionRecord] = field(default_factory=list)

    def bounds_at(self, memory: float) -> dict[tuple[str, str], BoundRecord]:
        """The causal bound of filter memory ``memory`` [s] by (terrain, quantity)."""
        return {(b.name, b.quantity): b for b in self.bounds if b.memory == memory}

    def save(self, folder: Path) -> Path:
        """Write ``FILES`` to ``folder``, each atomically."""
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        metric_rows = [
            (terrain, key, result.statuses[key], reference, quantity, metric,
             metrics.value(quantity, metric), unit, metrics.window[0], metrics.window[1])
            for terrain, result in self.experiments.items()
            for key, by_reference in result.metrics.items()
            for reference, metrics in by_reference.items()
            for quantity, unit in QUANTITIES.items()
            for metric in METRICS
        ]  # fmt: skip
        metric_header = ("terrain", "run", "status", "reference", "quantity", "metric",
                         "value", "unit", "window_start_s", "window_end_s")  # fmt: skip
        write_csv(folder / "metrics.csv", metric_header, metric_rows)
        write_records(folder / "runs.csv", self.runs, RunRecord)
        write_records(folder / "bounds.csv", self.bounds, BoundRecord)
        write_csv(folder / "wsdip.csv", ("model", "frequency_hz", "gain"), self.wsdip)
        write_records(folder / "predictions.csv", self.predictions, PredictionRecord)
        document = json.dumps(self.job, indent=1, sort_keys=True) + "\n"
        write_atomically(folder / "job.json", lambda handle: handle.write(document))
        return folder

    @classmethod
    def load(cls, folder: Path) -> "Reproduction":
        """Read what :meth:`save` wrote; a clear error for a missing or foreign file."""
        folder = Path(folder)
        try:
            metrics = read_csv(folder / "metrics.csv")
            runs = read_records(folder / "runs.csv", RunRecord)
            bounds = read_records(folder / "bounds.csv", BoundRecord)
            wsdip = [
                (row["model"], float(row["frequency_hz"]), float(row["gain"]))
                for row in read_csv(folder / "wsdip.csv")
            ]
            job = json.loads((folder / "job.json").read_text(encoding="utf-8"))
            predictions = read_records(folder / "predictions.csv", PredictionRecord)
        except (OSError, KeyError, ValueError) as exc:
            raise RunLogError(f"cannot read the reproduction results in {folder}: {exc}") from None
        return cls(_experiments(metrics), runs, bounds, wsdip, job, predictions)


def split_measurable(
    logs: dict[str, RunLog],
) -> tuple[dict[str, RunLog], dict[str, RunLog]]:
    """(runs that can be measured, runs that cannot).

    A run is measurable when it reached its terrain (the measured window is
    not empty); a terrain is reported when its baseline and admittance runs
    both are, and its other runs go with them.
    """
    reached, skipped = {}, {}
    for key, log in logs.items():
        try:
            measured_window(log, terrain_from_record(log.metadata["terrain"]))
        except RunLogError:
            skipped[key] = log
        else:
            reached[key] = log
    complete = {
        key.split("/")[0]
        for key in reached
        if f"{key.split('/')[0]}/baseline" in reached
        and f"{key.split('/')[0]}/admittance" in reached
    }
    measured = {key: log for key, log in reached.items() if key.split("/")[0] in complete}
    skipped.update({key: log for key, log in reached.items() if key not in measured})
    return measured, skipped


def run_metrics(log: RunLog, radius: float) -> dict[str, HeadMetrics]:
    """One run's metrics against every reference (what a run's task measures)."""
    terrain = terrain_from_record(log.metadata["terrain"])
    mask = measured_window(log, terrain)
    references = head_references(log, terrain, radius)
    return {name: metrics_against(log, mask, reference) for name, reference in references.items()}


def evaluate(
    logs: dict[str, RunLog],
    radius: float,
    known: dict[str, dict[str, HeadMetrics]] | None = None,
) -> dict[str, ExperimentResult]:
    """Metrics of every run against every reference, grouped by terrain.

    A run's ``known`` metrics (measured by its task) are taken as they are.
    """
    known = known or {}
    grouped: dict[str, dict[str, RunLog]] = {}
    for key, log in logs.items():
        grouped.setdefault(key.split("/")[0], {})[key] = log
    results = {}
    for terrain_name, runs in grouped.items():
        metrics = {
            key: known[key] if key in known else run_metrics(log, radius)
            for key, log in runs.items()
        }
        results[terrain_name] = ExperimentResult(
            terrain_name, metrics, {k: v.status for k, v in runs.items()}
        )
    return results


def measure(
    logs: dict[str, RunLog],
    robot: RobotModel,
    job: dict[str, object] | None = None,
    known: dict[str, dict[str, HeadMetrics]] | None = None,
    research: bool = False,
) -> Reproduction:
    """The job's tables from its logs (the measurable ones are measured.

    ``known``: the metrics the runs' tasks measured, by run key; ``research``: the target design's
    family too, :mod:`.target_family`).
    """
    measured, _ = split_measurable(logs)
    if not measured:
        raise RunLogError(
            "no terrain has a baseline and an admittance run that reached it: "
            + ", ".join(
                f"{key} ({log.status} at {log.time[-1]:.2f} s)" if len(log) else key
                for key, log in logs.items()
            )
        )
    radius = robot.parameters.wheel_radius
    terrains = {
        key.split("/")[0]: terrain_from_record(log.metadata["terrain"])
        for key, log in measured.items()
    }
    knees = [robot.columns(side)[1] for side in ("left", "right")]
    wheel_weight = robot.parameters.wheel_mass * robot.parameters.gravity
    runs = [
        _run(key, log, key in measured, terrains, knees, wheel_weight) for key, log in logs.items()
    ]
    paths = {
        name: head_references(
            measured[f"{name}/baseline"], terrain, radius, ("terrain", PRIMARY_REFERENCE)
        )
        for name, terrain in terrains.items()
    }
    bounds = []
    for quantity in QUANTITIES:
        memories = MEMORIES if quantity == "z" else (DEFAULT_MEMORY,)
        for memory in memories:
            bounds += bound_records(measured, terrains, paths, quantity, memory)
    predictions = []
    for name, terrain in terrains.items():
        if f"{name}/{TARGET_CONTROLLER}" in measured:
            baseline = measured[f"{name}/baseline"]
            inputs = PredictionInputs(
                measured[f"{name}/{TARGET_CONTROLLER}"],
                baseline,
                paths[name],
                measured_window(baseline, terrain),
                robot,
                PRIMARY_REFERENCE,
            )
            predictions += prediction_records(name, inputs)
            if research:  # the research room, imported only when asked for
                from ..research.target_family import family_records

                predictions += family_records(name, inputs)
    results = evaluate(measured, radius, known)
    return Reproduction(results, runs, bounds, wsdip_gains(robot), job or {}, predictions)


def wsdip_gains(robot: RobotModel) -> list[tuple[str, float, float]]:
    """Terrain-to-head gain of the W-SDIP for the baseline and three values of eq. (9)'s m."""
    carried = robot.parameters.supported_mass
    defaults = HeadStabilizerParameters.for_robot(robot)
    models = {
        "baseline": WsdipModel.for_stabilizer(
            dataclasses.replace(defaults, admittance_enabled=False), carried
        )
    }
    ratios = {"head link": defaults.estimator.mass / carried, "0.5": 0.5, "1.0": 1.0}
    for label, ratio in ratios.items():
        estimator = dataclasses.replace(defaults.estimator, mass=ratio * carried)
        enabled = dataclasses.replace(defaults, estimator=estimator, admittance_enabled=True)
        name = f"admittance, m/m_true = {ratio:.2f} ({label})"
        models[name] = WsdipModel.for_stabilizer(enabled, carried)
    probe = np.array(WSDIP_FREQUENCIES)
    return [
        (label, float(f), float(g))
        for label, model in models.items()
        for f, g in zip(probe, np.abs(model.frequency_response(probe)), strict=True)
    ]


def excitation(terrain: Terrain, speed: float) -> float | None:
    """[Hz] the frequency a terrain's features pass under the wheel at ``speed``, if it has one.

    A sine's wavelength, rugged ground's knot spacing.
    """
    if terrain.kind == "sine":
        return speed / terrain.wavelength
    if terrain.kind == "rugged":
        return speed / terrain.spacing
    return None


def describe_job(logs: dict[str, RunLog], robot: RobotModel, command: str) -> dict[str, object]:
    """What the job did, from its logs' metadata: no fixed figure of the defaults."""
    first = next(iter(logs.values())).metadata
    scenarios = [log.metadata["parameters"]["scenario"] for log in logs.values()]
    speeds = sorted({float(s["speed"]) for s in scenarios})
    terrains: dict[str, dict[str, object]] = {}
    for key, log in logs.items():
        name = key.split("/")[0]
        if name in terrains:
            continue
        terrain = terrain_from_record(log.metadata["terrain"])
        record = {"kind": terrain.kind, "length": terrain.length}
        if terrain.kind == "slope":
            record["rise"] = terrain.rise
        speed = float(log.metadata["parameters"]["scenario"]["speed"])
        record["excitation_hz"] = excitation(terrain, speed)
        terrains[name] = record
    admittance = next(
        (log for key, log in logs.items() if key.split("/")[1:] == ["admittance"]), None
    )
    simulator = first.get("simulator", {})
    return {
        "command": command,
        "robot": {
            "urdf": robot.urdf_path.name,
            "total_mass": robot.parameters.total_mass,
            "carried_mass": robot.parameters.supported_mass,
        },
        "simulator": {
            "engine": simulator.get("engine", "unknown"),
            "version": first.get("versions", {}).get(simulator.get("engine", ""), "unknown"),
            "time_step": simulator.get("time_step"),
        },
        "speeds": speeds,
        "leg_lengths": sorted({float(s["leg_length"]) for s in scenarios}),
        "seeds": sorted({int(log.metadata["seed"]) for log in logs.values()}),
        "terrains": terrains,
        "controllers": list(dict.fromkeys(key.split("/")[1] for key in logs)),
        "runs": len(logs),
        "gains": _gains(admittance) if admittance else None,
        "sensors": first.get("parameters", {}).get("sensors"),
        "overrides": first.get("overrides", {}),
        "versions": first.get("versions", {}),
        "git_revision": first.get("git_revision", "unknown"),
    }


def _gains(log: RunLog) -> dict[str, float]:
    """The admittance run's open quantities (the paper gives none of them)."""
    stabilizer = log.metadata["parameters"]["controller"]["stabilizer"]
    admittance, estimator = stabilizer["admittance"], stabilizer["estimator"]
    height, contact = stabilizer["height"], stabilizer["contact"]
    return {
        "admittance_stiffness": admittance["stiffness"],  # [N/m]
        "admittance_damping": admittance["damping"],  # [N s/m]
        "admittance_inertia": admittance["inertia"],  # [kg]
        "admittance_gain": admittance["gain"],  # [-]
        "sampling_time": admittance["sampling_time"],  # [s]
        "estimator_mass": estimator["mass"],  # [kg]
        "k1": estimator["k1"],
        "k2": estimator["k2"],
        "height_stiffness": height["stiffness"],  # [N/m] per leg
        "height_damping": height["damping"],  # [N s/m] per leg
        "contact_band": contact["head_acceleration_band"],  # [m/s^2]
        "contact_filter": contact["filter_cutoff"],  # [Hz]
    }


def force_error(log: RunLog, mask: np.ndarray, wheel_weight: float) -> float:
    """[N] per wheel, RMS of what the estimate misses of the contact force over ``mask``.

    The estimator's F_z + ``wheel_weight`` against the engine's normal force, both through
    the same zero-phase low-pass (FORCE_CUTOFF): not the contact's own noise.
    """
    if "support_force_estimate" not in log.channels:
        return math.nan
    rate = 1.0 / float(np.median(np.diff(log.time)))
    estimate = lowpass(log["support_force_estimate"] + wheel_weight, FORCE_CUTOFF, rate)
    truth = lowpass(log["contact_force_true"], FORCE_CUTOFF, rate)
    return float(np.sqrt(np.mean((estimate[mask] - truth[mask]) ** 2)))


def contact_noise(log: RunLog, mask: np.ndarray) -> float:
    """[N] per wheel, RMS over ``mask`` of the contact's own noise.

    The engine's normal force less its zero-phase low-pass (FORCE_CUTOFF), far above what a
    leg follows.
    """
    rate = 1.0 / float(np.median(np.diff(log.time)))
    force = log["contact_force_true"]
    return float(np.sqrt(np.mean((force - lowpass(force, FORCE_CUTOFF, rate))[mask] ** 2)))


def _run(
    key: str,
    log: RunLog,
    measured: bool,
    terrains: dict[str, Terrain],
    knees: list[int],
    wheel_weight: float,
) -> RunRecord:
    nan = math.nan
    ended = float(log.time[-1]) if len(log) else 0.0
    wheels = log["wheel_position"]
    axle_x = float(0.5 * (wheels[-1, 0] + wheels[-1, 3])) if len(log) else nan
    if not measured:
        return RunRecord(key, log.status, ended, False, *([nan] * 11), axle_x)
    mask = measured_window(log, terrains[key.split("/")[0]])
    if "contact_estimated" in log.channels:
        estimated = log["contact_estimated"][mask].min(axis=1)  # both legs on the ground
        true = log["contact_true"][mask].min(axis=1)
        detection = (
            float(np.mean(estimated)),
            float(np.mean(true)),
            float(np.mean(estimated == true)),
            float(np.count_nonzero(np.diff(estimated) < 0)),
        )
    else:
        detection = (nan, float(np.mean(log["contact_true"][mask].min(axis=1))), nan, nan)
    length = log["leg_length"][mask]
    torques = np.abs(log["joint_torques"][mask][:, knees])
    return RunRecord(
        key,
        log.status,
        ended,
        True,
        *detection,
        float(length.min()),
        float(length.max()),
        float(np.ptp(length.mean(axis=1))),
        float(torques.max()),
        float(np.sqrt(np.mean(torques**2))),
        force_error(log, mask, wheel_weight),
        contact_noise(log, mask),
        axle_x,
    )


def bound_records(
    logs: dict[str, RunLog],
    terrains: dict[str, Terrain],
    paths: dict[str, dict[str, HeadReference]],
    quantity: str,
    memory: float,
) -> list[BoundRecord]:
    """The causal bound from each terrain's baseline run (``paths``.

    Its ``terrain`` and primary references); none where a window is too short.
    """
    signals = []
    for name, terrain in terrains.items():
        log = logs[f"{name}/baseline"]
        pair = []
        for reference in ("terrain", PRIMARY_REFERENCE):
            ref = paths[name][reference]
            pair.append(ref.height if quantity == "z" else ref.velocity)
        signals.append(BoundSignals(name, log.time, *pair, measured_window(log, terrain)))
    try:
        found = causal_bounds(signals, memory=memory)
    except ParameterError:  # a window shorter than the filter's memory
        return []
    return [
        BoundRecord(
            b.name, b.baseline_rmse, b.joint_rmse, b.own_rmse, b.held_out_rmse, quantity, memory
        )
        for b in found
    ]


def _experiments(rows: list[dict[str, str]]) -> dict[str, ExperimentResult]:
    collected: dict[str, dict[str, dict[str, dict]]] = {}
    statuses: dict[str, dict[str, str]] = {}
    for row in rows:
        entry = collected.setdefault(row["terrain"], {}).setdefault(row["run"], {})
        metrics = entry.setdefault(
            row["reference"],
            {"window": (float(row["window_start_s"]), float(row["window_end_s"]))},
        )
        metrics.setdefault(row["quantity"], {})[row["metric"]] = float(row["value"])
        statuses.setdefault(row["terrain"], {})[row["run"]] = row["status"]
    return {
        terrain: ExperimentResult(
            terrain,
            {
                key: {
                    reference: HeadMetrics(reference, values["window"], values["z"], values["v_z"])
                    for reference, values in by_reference.items()
                }
                for key, by_reference in runs.items()
            },
            statuses[terrain],
        )
        for terrain, runs in collected.items()
    }
