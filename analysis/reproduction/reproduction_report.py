"""The reproduction report: the paper's tables beside ours, figures, the sweep.

:func:`write_report` saves the logs, measures them (:mod:`.reproduction_results`),
draws the figures and replays, saves the result files and renders the report
from them. The table functions here take the result files' contents, so the
docs (``make docs``) render the same tables from the same files. The only
fixed numbers are the paper's own (:mod:`.paper_tables`) and its claims.
"""

import time
from pathlib import Path

from wbr_dyn.exceptions import RunLogError
from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.run_log import RunLog, log_file_name

from ..measure.metrics import METRICS, QUANTITIES, WINDOW_MARGIN, HeadMetrics, improvement
from ..measure.references import DEFAULT_CUTOFF, PRIMARY_REFERENCE, REFERENCES
from ..output.tables import table
from .controller_comparison import suspension_section
from .paper_tables import CLAIMS, EXPERIMENTS, PAPER
from .reproduction_figures import Mapper, serial_map, terrain_figures
from .reproduction_results import (
    ExperimentResult,
    Reproduction,
    RunRecord,
    describe_job,
    measure,
    split_measurable,
)
from .target_report import target_section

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
CLAIM_HEADERS = ("terrain", "reference", *(f"{q} {m}" for q, m in CLAIMS), "claim")
SWEEP_HEADERS = (
    "terrain",
    "admittance variant",
    "status",
    "z RMSE [m]",
    "vs baseline",
    "v_z RMSE [m/s]",
    "vs baseline",
)
CONTACT_HEADERS = ("run", "detected on ground", "true contact", "agreement", "off-ground events")


def claims_sentence() -> str:
    """The paper's claim, from ``CLAIMS``."""
    parts = [
        f"{quantity} {metric} at least {threshold:g}%"
        for (quantity, metric), threshold in CLAIMS.items()
    ]
    return (
        "The paper claims the head's " + ", ".join(parts[:-1]) + f" and {parts[-1]} better "
        "than the baseline, on every terrain."
    )


def setup_sentence(job: dict) -> str:
    """What the job ran: robot, speeds, leg lengths, simulator, seeds, wall time."""
    robot, simulator = job["robot"], job["simulator"]
    rate = 1.0 / simulator["time_step"] if simulator.get("time_step") else float("nan")
    speeds = ", ".join(f"{speed:g}" for speed in job["speeds"])
    lengths = ", ".join(f"{length:g}" for length in job["leg_lengths"])
    seeds = ", ".join(str(seed) for seed in job["seeds"])
    sensors = job.get("sensors") or {}
    noises = [value for name, value in sensors.items() if name.endswith("_noise")]
    noise = "noise-free sensors" if noises and not any(noises) else f"sensor noise seed {seeds}"
    text = (
        f"Robot: `{robot['urdf']}`, {robot['total_mass']:.2f} kg. {job['runs']} runs at "
        f"{speeds} m/s, constant desired leg length {lengths} m, in {simulator['engine']} "
        f"{simulator['version']} at {rate:g} Hz, {noise}."
    )
    if job.get("overrides"):
        text += (
            " Parameters set: "
            + ", ".join(f"`{name}={value}`" for name, value in job["overrides"].items())
            + "."
        )
    if "wall_time" in job:
        text += f" Wall time of the whole job, from the command's start: {job['wall_time']:.1f} s."
    return text


def reference_paragraph(job: dict) -> str:
    """What the errors are measured against, and why (with the job's own terrains)."""
    slope = next((t for t in job["terrains"].values() if t["kind"] == "slope"), None)
    because = (
        f"a world-constant reference mostly measures the terrain on the slope (its top stays "
        f"{1000 * slope['rise']:.0f} mm up), and "
        if slope
        else ""
    )
    return (
        f"**Primary reference: `{PRIMARY_REFERENCE}`** - the head of a rigid robot rolling over "
        f"the terrain (the wheel's envelope), low-passed at {DEFAULT_CUTOFF:g} Hz with zero phase: "
        f"the head should follow slow terrain and reject fast terrain. Chosen before looking at "
        f"results: {because}following the terrain rigidly is what the baseline already does. "
        "`world` (settled initial head height) and `terrain` (unfiltered) are reported too. "
        f"Measured window: from the axle {WINDOW_MARGIN} m before the terrain's first feature to "
        f"{WINDOW_MARGIN} m past its end."
    )


def gain_rows(job: dict) -> list[tuple[str, str]]:
    """The admittance run's open quantities."""
    g = job.get("gains")
    if not g:
        return []
    return [
        (
            "admittance K, B, M, k_ad",
            f"{g['admittance_stiffness']:g} N/m, {g['admittance_damping']:g} N s/m, "
            f"{g['admittance_inertia']:g} kg, {g['admittance_gain']:g}",
        ),
        ("sampling time T", f"{g['sampling_time']:g} s"),
        ("eq. (9) m", f"{g['estimator_mass']:.3f} kg"),
        ("k1, k2", f"{g['k1']:g}, {g['k2']:g}"),
        (
            "height kp, kd (per leg)",
            f"{g['height_stiffness']:g} N/m, {g['height_damping']:g} N s/m",
        ),
        ("contact bands, filter", f"+/-{g['contact_band']:g} m/s^2, {g['contact_filter']:g} Hz"),
    ]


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


def reference_rows(result: ExperimentResult) -> list[tuple[str, ...]]:
    """Improvement of the admittance over the baseline for every metric and reference."""
    rows = []
    for quantity in QUANTITIES:
        for metric in METRICS:
            cells = []
            for reference in REFERENCES:
                baseline = result.metrics[f"{result.terrain}/baseline"][reference]
                proposed = result.metrics[f"{result.terrain}/admittance"][reference]
                b, p = baseline.value(quantity, metric), proposed.value(quantity, metric)
                cells.append(f"{b:.4f} -> {p:.4f} ({improvement(b, p):+.1f}%)")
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
            if key.split("/")[1] != "admittance":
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


def contact_rows(runs: list[RunRecord]) -> list[tuple[str, ...]]:
    """How often the height channel's detector said "off the ground", against the truth."""

    def share(value: float) -> str:
        return "-" if value != value else f"{100 * value:.1f}%"

    return [
        (
            run.key,
            share(run.detected_on_ground),
            share(run.true_contact),
            share(run.agreement),
            "-" if run.off_events != run.off_events else f"{run.off_events:.0f}",
        )
        for run in runs
        if run.measured
    ]


def wsdip_rows(reproduction: Reproduction) -> tuple[list[tuple[str, ...]], tuple[str, ...]]:
    """(rows, headers): the W-SDIP's terrain-to-head gain, a column per frequency."""
    frequencies = list(dict.fromkeys(f for _, f, _ in reproduction.wsdip))
    models = list(dict.fromkeys(label for label, _, _ in reproduction.wsdip))
    gains = {(label, f): g for label, f, g in reproduction.wsdip}
    rows = [(label, *(f"{gains[label, f]:.3f}" for f in frequencies)) for label in models]
    return rows, ("model", *(f"{f:g} Hz" for f in frequencies))


def excitation_sentence(job: dict) -> str:
    """At what frequency the job's terrains excite the head, from their sizes and speed."""
    parts = [
        f"{name} {record['excitation_hz']:.2g} Hz"
        for name, record in job["terrains"].items()
        if record.get("excitation_hz")
    ]
    if not parts:
        return ""
    return "Under the wheels, the terrains' features pass at: " + ", ".join(parts) + "."


PHYSICS = (
    "With massless legs, eq. (9) gives F_z = f_z + m s_z = -(m_true - m) s_z: Newton's law for "
    "the head makes the support force equal m_true s_z, so what the admittance reacts to is the "
    "head's own acceleration, scaled by the mass left out of m. With m = m_true it vanishes (the "
    "admittance does nothing); below it, the admittance is an acceleration feedback of gain "
    "c = k_ad (m_true - m), a virtual mass on the suspension, plus a static shortening "
    "k_ad (m_true - m) g / K. The W-SDIP model (`wbr wsdip`) with the gains above predicts the "
    "terrain-to-head gain below: the acceleration feedback lowers the leg's resonance, so the "
    "head follows slow terrain slightly more and fast terrain less."
)


def write_report(
    logs: dict[str, RunLog],
    robot: RobotModel,
    out: Path,
    started: float | None = None,
    command: str = "reproduce",
    logs_saved: bool = False,
    known: dict[str, dict[str, HeadMetrics]] | None = None,
    mapper: Mapper = serial_map,
    research: bool = False,
) -> tuple[Path, str]:
    """Write ``report.md``, the result files, figures, replays and logs to ``out``.

    ``started``: the job's start on ``time.perf_counter``'s clock, for its wall
    time; ``logs_saved``: the runs saved their logs in ``out/logs`` as they
    ended; ``known``: the metrics the runs' tasks measured, by run key;
    ``mapper``: how the figures and replays are made, one task per terrain and
    part (:func:`terrain_output`; default: here, one after the other);
    ``research``: the research sections too (:func:`.reproduction_results.measure`).
    Returns the report's path and the console text.
    """
    out = Path(out)
    (out / "logs").mkdir(parents=True, exist_ok=True)
    if not logs_saved:  # first, so that no run is lost if the report fails
        for key, log in logs.items():
            log.save(out / "logs" / log_file_name(key))
    measured, _ = split_measurable(logs)
    if not measured:
        raise RunLogError(
            "no terrain has a baseline and an admittance run that reached it: "
            + ", ".join(
                f"{key} ({log.status} at {log.time[-1]:.2f} s)" for key, log in logs.items()
            )
            + f"; the logs are in {out / 'logs'}"
        )
    job = describe_job(logs, robot, command)
    figures = terrain_figures(measured, out, mapper)
    reproduction = measure(logs, robot, job, known, research=research)
    if started is not None:
        job["wall_time"] = time.perf_counter() - started
    reproduction.save(out)
    lines, console = render(Reproduction.load(out), figures)
    report = out / "report.md"
    report.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return report, "\n".join(console)


def render(
    reproduction: Reproduction, figures: dict[str, list[str]]
) -> tuple[list[str], list[str]]:
    """The report's Markdown lines and the console's, from the result files' contents."""
    job, results = reproduction.job, reproduction.experiments
    lines = [
        "# wbr-dyn: reproduction of the paper's evaluation",
        "",
        setup_sentence(job),
        "",
        reference_paragraph(job),
        "",
    ]
    gains = gain_rows(job)
    if gains:
        lines += ["One gain set for all terrains:", "", table(gains, ("parameter", "value")), ""]
    console = []
    for terrain, result in results.items():
        title = EXPERIMENTS.get(terrain, f"Terrain {terrain}")
        rows = paper_table(result)
        status = ", ".join(
            f"{k.split('/', 1)[1]}: {v}" for k, v in result.statuses.items() if k.count("/") == 1
        )
        console += [title, table(rows, PAPER_HEADERS, "simple"), ""]
        lines += [
            f"## {title}",
            "",
            f"Runs: {status}.",
            "",
            table(rows, PAPER_HEADERS),
            "",
            "All three references (baseline -> proposed, improvement):",
            "",
            table(reference_rows(result), ("metric", *REFERENCES)),
            "",
            *figures.get(terrain, []),
        ]
    claims = claim_rows(results)
    lines += [
        "## The paper's claims, measured",
        "",
        claims_sentence(),
        "",
        table(claims, CLAIM_HEADERS),
        "",
    ]
    console += ["The paper's claims:", table(claims, CLAIM_HEADERS, "simple"), ""]
    beyond, beyond_console = suspension_section(reproduction)
    lines += beyond
    console += beyond_console
    target, target_console = target_section(reproduction)
    lines += target
    console += target_console
    skipped = [run for run in reproduction.runs if not run.measured]
    if skipped:
        lines += [
            "## Runs not measured",
            "",
            "These runs never reached their terrain's measured window, or their terrain lacks a "
            "measured baseline or admittance run; their logs are in `logs/`.",
            "",
            table(
                [(run.key, run.status, f"{run.ended_at:.2f}") for run in skipped],
                ("run", "status", "ended at [s]"),
            ),
            "",
        ]
        console += [f"Not measured: {', '.join(run.key for run in skipped)}", ""]
    sweep = sweep_rows(results)
    if any(row[1] != "default" for row in sweep):
        lines += [
            "## How the result depends on m, on k1, k2 and on contact detection",
            "",
            "`m=r`: eq. (9)'s m set to r times the mass the legs carry; `k=0`: k1 = k2 = 0; "
            "`no-detection`: Table I's bands widened so that the robot never counts as off the "
            "ground; `force-detection`: the estimated normal force with hysteresis instead of "
            "Table I; `default`: m = the head link's mass, k1 = k2 = the analytic coupling.",
            "",
            table(sweep, SWEEP_HEADERS),
            "",
        ]
        console += ["Sweep (primary reference):", table(sweep, SWEEP_HEADERS, "simple"), ""]
    wsdip, wsdip_headers = wsdip_rows(reproduction)
    lines += [
        "## Contact detection in the runs",
        "",
        "Both legs on the ground, per sample of the measured window. Each detected lift-off "
        "resets the admittance and hands the height controller the nominal length (the paper's "
        "rule), a jump of the leg reference by the admittance's Delta L; `no-detection` in the "
        "sweep shows what this costs.",
        "",
        table(contact_rows(reproduction.runs), CONTACT_HEADERS),
        "",
        "## Why: the physics",
        "",
        PHYSICS + " " + excitation_sentence(job),
        "",
        table(wsdip, wsdip_headers),
        "",
        "Differences from the paper's numbers also come from what the paper leaves open: its "
        "terrains' sizes, its gains, its reference for the errors, and its simulator (Webots, "
        "DIABLO's real parallelogram legs).",
        "",
    ]
    return lines, console
