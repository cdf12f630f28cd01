"""The reproduction report: the paper's tables beside ours, figures, the sweep.

Everything here is computed from run logs (and the W-SDIP model for the
explanation); the only fixed numbers are the paper's own, in
``paper_tables``.
"""

import csv
import dataclasses
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wbr_dyn.control.head_stabilizer import HeadStabilizerParameters
from wbr_dyn.exceptions import RunLogError
from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.model.wsdip import WsdipModel
from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.files import terrain_from_record

from .controller_comparison import suspension_section
from .figures import plot_experiment, plot_terrain_path
from .metrics import (
    METRICS,
    QUANTITIES,
    WINDOW_MARGIN,
    HeadMetrics,
    head_metrics,
    improvement,
    measured_window,
)
from .paper_tables import EXPERIMENTS, PAPER
from .references import DEFAULT_CUTOFF, PRIMARY_REFERENCE, REFERENCES
from .replay import ReplayOptions, write_html
from .tables import table

# The paper's claim (abstract, Section IV): position MAE and RMSE at least
# 49% better and P2P at least 35% better than the baseline, on every terrain.
CLAIMS = {("z", "MAE"): 49.0, ("z", "RMSE"): 49.0, ("z", "P2P"): 35.0}


@dataclass(frozen=True)
class ExperimentResult:
    """Metrics of one terrain: per run key and reference."""

    terrain: str
    metrics: dict[str, dict[str, HeadMetrics]]  # run key -> reference -> metrics
    statuses: dict[str, str]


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


def evaluate(logs: dict[str, RunLog], radius: float) -> dict[str, ExperimentResult]:
    """Metrics of every run against every reference, grouped by terrain."""
    grouped: dict[str, dict[str, RunLog]] = {}
    for key, log in logs.items():
        grouped.setdefault(key.split("/")[0], {})[key] = log
    results = {}
    for terrain_name, runs in grouped.items():
        metrics: dict[str, dict[str, HeadMetrics]] = {}
        for key, log in runs.items():
            terrain = terrain_from_record(log.metadata["terrain"])
            metrics[key] = {ref: head_metrics(log, terrain, radius, ref) for ref in REFERENCES}
        results[terrain_name] = ExperimentResult(
            terrain_name, metrics, {k: v.status for k, v in runs.items()}
        )
    return results


def paper_table(
    result: ExperimentResult, reference: str = PRIMARY_REFERENCE
) -> list[tuple[str, ...]]:
    """Rows of the paper's layout, ours beside the paper's."""
    baseline = result.metrics[f"{result.terrain}/baseline"][reference]
    proposed = result.metrics[f"{result.terrain}/admittance"][reference]
    paper = PAPER.get(result.terrain, {})
    rows = []
    for quantity, unit in QUANTITIES.items():
        for metric in METRICS:
            ours_b, ours_p = baseline.value(quantity, metric), proposed.value(quantity, metric)
            theirs = paper.get((quantity, metric))
            rows.append(
                (
                    f"{quantity} {metric}",
                    unit,
                    f"{ours_b:.4f}",
                    f"{ours_p:.4f}",
                    f"{improvement(ours_b, ours_p):+.1f}%",
                    f"{theirs[0]:.4f}" if theirs else "",
                    f"{theirs[1]:.4f}" if theirs else "",
                    f"{theirs[2]:+.1f}%" if theirs else "",
                )
            )
    return rows


PAPER_HEADERS = (
    "metric",
    "unit",
    "baseline",
    "proposed",
    "improvement",
    "paper baseline",
    "paper proposed",
    "paper improvement",
)


def reference_rows(result: ExperimentResult) -> list[tuple[str, ...]]:
    """Improvement of the admittance over the baseline for every metric and reference."""
    rows = []
    for quantity in QUANTITIES:
        for metric in METRICS:
            cells = []
            for reference in REFERENCES:
                baseline = result.metrics[f"{result.terrain}/baseline"][reference].value(
                    quantity, metric
                )
                proposed = result.metrics[f"{result.terrain}/admittance"][reference].value(
                    quantity, metric
                )
                cells.append(
                    f"{baseline:.4f} -> {proposed:.4f} ({improvement(baseline, proposed):+.1f}%)"
                )
            rows.append((f"{quantity} {metric}", *cells))
    return rows


def claim_rows(results: dict[str, ExperimentResult]) -> list[tuple[str, ...]]:
    """Does the measurement meet the paper's claims, per terrain and reference?"""
    rows = []
    for terrain, result in results.items():
        for reference in REFERENCES:
            baseline = result.metrics[f"{terrain}/baseline"][reference]
            proposed = result.metrics[f"{terrain}/admittance"][reference]
            cells = []
            met = True
            for (quantity, metric), threshold in CLAIMS.items():
                gain = improvement(
                    baseline.value(quantity, metric), proposed.value(quantity, metric)
                )
                met &= gain >= threshold
                cells.append(f"{gain:+.1f}% (>= {threshold:g}%)")
            rows.append((terrain, reference, *cells, "met" if met else "NOT met"))
    return rows


def sweep_rows(results: dict[str, ExperimentResult]) -> list[tuple[str, ...]]:
    """Improvement of every admittance variant over the baseline (primary reference)."""
    rows = []
    for terrain, result in results.items():
        baseline = result.metrics[f"{terrain}/baseline"][PRIMARY_REFERENCE]
        for key, by_reference in result.metrics.items():
            if "admittance" not in key:
                continue
            variant = key.split("/", 2)[2] if key.count("/") == 2 else "default"
            metrics = by_reference[PRIMARY_REFERENCE]
            rows.append(
                (
                    terrain,
                    variant,
                    result.statuses[key],
                    f"{metrics.z['RMSE']:.4f}",
                    f"{improvement(baseline.z['RMSE'], metrics.z['RMSE']):+.1f}%",
                    f"{metrics.v_z['RMSE']:.4f}",
                    f"{improvement(baseline.v_z['RMSE'], metrics.v_z['RMSE']):+.1f}%",
                )
            )
    return rows


def contact_rows(logs: dict[str, RunLog]) -> list[tuple[str, ...]]:
    """How often Table I's rules said "off the ground", against PyBullet's truth."""
    rows = []
    for key, log in logs.items():
        terrain = terrain_from_record(log.metadata["terrain"])
        mask = measured_window(log, terrain)
        estimated = log["contact_estimated"][mask].min(axis=1)  # both legs on the ground
        true = log["contact_true"][mask].min(axis=1)
        resets = int(np.count_nonzero(np.diff(estimated) < 0))
        rows.append(
            (
                key,
                f"{100 * np.mean(estimated):.1f}%",
                f"{100 * np.mean(true):.1f}%",
                f"{100 * np.mean(estimated == true):.1f}%",
                str(resets),
            )
        )
    return rows


def wsdip_rows(robot: RobotModel, frequencies: tuple[float, ...]) -> list[tuple[str, ...]]:
    """Terrain-to-head gain of the W-SDIP for the baseline and the admittance's m."""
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
        models[f"admittance, m/m_true = {ratio:.2f} ({label})"] = WsdipModel.for_stabilizer(
            dataclasses.replace(defaults, estimator=estimator), carried
        )
    probe = np.array(frequencies)
    return [
        (label, *(f"{g:.3f}" for g in np.abs(model.frequency_response(probe))))
        for label, model in models.items()
    ]


def write_csv(results: dict[str, ExperimentResult], path: Path) -> Path:
    """Every metric of every run against every reference."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(
            [
                "terrain",
                "run",
                "status",
                "reference",
                "quantity",
                "metric",
                "value",
                "unit",
                "window_start_s",
                "window_end_s",
            ]
        )
        for terrain, result in results.items():
            for key, by_reference in result.metrics.items():
                for reference, metrics in by_reference.items():
                    for quantity, unit in QUANTITIES.items():
                        for metric in METRICS:
                            writer.writerow(
                                [
                                    terrain,
                                    key,
                                    result.statuses[key],
                                    reference,
                                    quantity,
                                    metric,
                                    f"{metrics.value(quantity, metric):.6g}",
                                    unit,
                                    f"{metrics.window[0]:.3f}",
                                    f"{metrics.window[1]:.3f}",
                                ]
                            )
    return path


def _gains(log: RunLog) -> list[tuple[str, str]]:
    params = log.metadata["parameters"]["controller"]["stabilizer"]
    adm, est, height = params["admittance"], params["estimator"], params["height"]
    return [
        (
            "admittance K, B, M, k_ad",
            f"{adm['stiffness']:g} N/m, {adm['damping']:g} N s/m, {adm['inertia']:g} kg, {adm['gain']:g}",
        ),
        ("sampling time T", f"{adm['sampling_time']:g} s"),
        ("eq. (9) m", f"{est['mass']:.3f} kg"),
        ("k1, k2", f"{est['k1']:g}, {est['k2']:g}"),
        ("height kp, kd (per leg)", f"{height['stiffness']:g} N/m, {height['damping']:g} N s/m"),
        (
            "contact bands, filter",
            f"+/-{params['contact']['head_acceleration_band']:g} m/s^2, {params['contact']['filter_cutoff']:g} Hz",
        ),
    ]


def write_report(
    logs: dict[str, RunLog],
    robot: RobotModel,
    out: Path,
    started: float | None = None,
) -> tuple[Path, str]:
    """Write ``report.md``, ``metrics.csv``, figures and logs to ``out``.

    Returns the report's path and the console text (the paper-layout tables).
    """
    out = Path(out)
    (out / "figures").mkdir(parents=True, exist_ok=True)
    (out / "logs").mkdir(parents=True, exist_ok=True)
    params = robot.parameters
    radius = params.wheel_radius
    wheel_weight = 2.0 * params.wheel_mass * params.gravity
    for key, log in logs.items():  # first, so that no run is lost if the report fails
        log.save(out / "logs" / (key.replace("/", "__").replace("=", "") + ".npz"))
    every_run = logs
    logs, skipped = split_measurable(logs)
    if not logs:
        raise RunLogError(
            "no terrain has a baseline and an admittance run that reached it: "
            + ", ".join(
                f"{key} ({log.status} at {log.time[-1]:.2f} s)" for key, log in skipped.items()
            )
            + f"; the logs are in {out / 'logs'}"
        )
    results = evaluate(logs, radius)
    write_csv(results, out / "metrics.csv")
    console = []
    lines = ["# wbr-dyn: reproduction of the paper's evaluation", ""]
    first = next(iter(every_run.values()))
    speed = first.metadata["parameters"]["scenario"]["speed"]
    lines += [
        f"Robot: `{robot.urdf_path.name}`, {params.total_mass:.2f} kg. Speed {speed:g} m/s, constant desired leg length "
        f"{first.metadata['parameters']['scenario']['leg_length']:g} m. PyBullet at 1 kHz, sensor noise seed "
        f"{first.metadata['seed']}."
        + (
            f" Wall time of the whole job: {time.perf_counter() - started:.1f} s."
            if started
            else ""
        ),
        "",
        f"**Primary reference: `{PRIMARY_REFERENCE}`** - the head of a rigid robot rolling over the terrain (the wheel's "
        f"envelope), low-passed at {DEFAULT_CUTOFF:g} Hz with zero phase: the head should follow slow terrain and reject "
        "fast terrain. Chosen before looking at results: a world-constant reference mostly measures the terrain on the "
        "slope (its top stays 53 mm up), and following the terrain rigidly is what the baseline already does. "
        f"`world` (settled initial head height) and `terrain` (unfiltered) are reported too. Measured window: from the "
        f"axle {WINDOW_MARGIN} m before the terrain's first feature to {WINDOW_MARGIN} m past its end.",
        "",
        "One gain set for all three terrains:",
        "",
        table(_gains(first), ("parameter", "value")),
        "",
    ]
    for terrain, result in results.items():
        title = EXPERIMENTS.get(terrain, f"Terrain {terrain}")
        rows = paper_table(result)
        status = ", ".join(
            f"{k.split('/', 1)[1]}: {v}" for k, v in result.statuses.items() if k.count("/") == 1
        )
        console += [
            title,
            table(rows, PAPER_HEADERS, "simple"),
            "",
        ]
        sample = logs[f"{terrain}/baseline"]
        terrain_object = terrain_from_record(sample.metadata["terrain"])
        figure = plot_experiment(
            {"baseline": sample, "admittance": logs[f"{terrain}/admittance"]},
            terrain_object,
            radius,
            wheel_weight,
            out / "figures" / f"{terrain}.png",
            title,
        )
        animation = write_html(
            robot,
            {"baseline": sample, "admittance": logs[f"{terrain}/admittance"]},
            out / "replays" / f"{terrain}.html",
            ReplayOptions(),
        )
        path_figure = plot_terrain_path(
            sample,
            terrain_object,
            radius,
            out / "figures" / f"{terrain}_path.png",
            f"{title}: path (baseline)",
        )
        lines += [
            f"## {title}",
            "",
            f"Runs: {status}.",
            "",
            table(rows, PAPER_HEADERS),
            "",
            "All three references (baseline -> proposed, improvement):",
            "",
            table(
                reference_rows(result),
                ("metric", *REFERENCES),
            ),
            "",
            f"![{terrain}](figures/{figure.name})",
            "",
            f"![{terrain} path](figures/{path_figure.name})",
            "",
            f"3-D replay, baseline and (tinted) admittance: [replays/{animation.name}](replays/{animation.name})",
            "",
        ]
    terrains = {
        terrain: terrain_from_record(logs[f"{terrain}/baseline"].metadata["terrain"])
        for terrain in results
    }
    beyond, beyond_console = suspension_section(results, logs, terrains, radius, out / "figures")
    claims = claim_rows(results)
    claim_headers = ("terrain", "reference", "z MAE", "z RMSE", "z P2P", "claim")
    lines += [
        "## The paper's claims, measured",
        "",
        "The paper claims position MAE and RMSE at least 49% and P2P at least 35% better than the baseline on all "
        "three terrains.",
        "",
        table(claims, claim_headers),
        "",
    ]
    console += [
        "Paper's claims (z MAE/RMSE >= 49%, P2P >= 35%):",
        table(claims, claim_headers, "simple"),
        "",
    ]
    lines += beyond
    console += beyond_console
    if skipped:
        lines += [
            "## Runs not measured",
            "",
            "These runs never reached their terrain's measured window, or their terrain lacks a "
            "measured baseline or admittance run; their logs are in `logs/`.",
            "",
            table(
                [
                    (key, log.status, f"{log.time[-1]:.2f}" if len(log) else "-")
                    for key, log in skipped.items()
                ],
                ("run", "status", "ended at [s]"),
            ),
            "",
        ]
        console += [f"Not measured: {', '.join(skipped)}", ""]
    sweep = sweep_rows(results)
    if any(row[1] != "default" for row in sweep):
        sweep_headers = (
            "terrain",
            "admittance variant",
            "status",
            "z RMSE [m]",
            "vs baseline",
            "v_z RMSE [m/s]",
            "vs baseline",
        )
        lines += [
            "## How the result depends on m, on k1, k2 and on contact detection",
            "",
            "`m=r`: eq. (9)'s m set to r times the mass the legs carry; `k=0`: k1 = k2 = 0; `no-detection`: "
            "Table I's bands widened so that the robot never counts as off the ground; `force-detection`: the "
            "estimated normal force with hysteresis instead of Table I; "
            "`default`: m = the head "
            "link's mass, k1 = k2 = the analytic coupling.",
            "",
            table(sweep, sweep_headers),
            "",
        ]
        console += [
            "Sweep (primary reference):",
            table(sweep, sweep_headers, "simple"),
            "",
        ]
    contacts = contact_rows(logs)
    contact_headers = (
        "run",
        "detected on ground",
        "true contact",
        "agreement",
        "off-ground events",
    )
    lines += [
        "## Contact detection in the runs",
        "",
        "Both legs on the ground, per sample of the measured window. Each detected lift-off resets the admittance "
        "and hands the height controller the nominal length (the paper's rule), a jump of the leg reference by "
        "the admittance's Delta L; `no-detection` in the sweep shows what this costs.",
        "",
        table(contacts, contact_headers),
        "",
    ]
    frequencies = (0.25, 0.5, 1.0, 2.0, 3.3, 5.0, 10.0)
    lines += [
        "## Why: the physics",
        "",
        "With massless legs, eq. (9) gives F_z = f_z + m s_z = -(m_true - m) s_z: Newton's law for the head makes the "
        "support force equal m_true s_z, so what the admittance reacts to is the head's own acceleration, scaled by "
        "the mass left out of m. With m = m_true it vanishes (the admittance does nothing); below it, the admittance "
        "is an acceleration feedback of gain c = k_ad (m_true - m), a virtual mass on the suspension, plus a static "
        "shortening k_ad (m_true - m) g / K. The W-SDIP model (`wbr wsdip`) with the gains above predicts the "
        "terrain-to-head gain below: the acceleration feedback lowers the leg's resonance, so the head follows slow "
        "terrain slightly more and fast terrain less. At 0.5 m/s the sine's 1 m wavelength excites 0.5 Hz and the "
        "rugged ground's knots 3.3 Hz.",
        "",
        table(
            wsdip_rows(robot, frequencies),
            ("model", *(f"{f:g} Hz" for f in frequencies)),
        ),
        "",
        "Differences from the paper's numbers also come from what the paper leaves open: its terrains' sizes, "
        "its gains, its reference for the errors, and its simulator (Webots, DIABLO's real parallelogram legs).",
        "",
    ]
    report = out / "report.md"
    report.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return report, "\n".join(console)
