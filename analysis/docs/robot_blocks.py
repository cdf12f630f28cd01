"""The generated blocks of ``docs/robots.md``: another wheeled biped beside DIABLO.

A block's argument names the other robot, whose result files ``make results``
writes under ``docs/results/<name>/``; the shipped DIABLO's are those of the
other pages.
"""

from wbr_dyn.terrain.scaling import scale_for, scaled_speed

from ..measure.metrics import improvement
from ..measure.references import PRIMARY_REFERENCE
from ..model_checks.k_fit_results import k_sentence
from ..model_checks.validation_report import (
    KINEMATICS_HEADERS,
    STATIC_HEADERS,
    kinematics_rows,
    static_rows,
)
from ..output.tables import table
from ..reproduction.reproduction_report import CLAIM_HEADERS, claim_rows
from .blocks import REPRODUCTION, Sources, block

VALIDATION = "`docs/results/<robot>/validation.json`, `wbr validate --out` (`make results`)"
K_FITS = "`docs/results/<robot>/k_fit*.json`, `wbr tune-k [--leg-weight]` (`make results`)"
RUNS = f"`docs/results/<robot>/reproduction/`, {REPRODUCTION}"

# (label, unit, parameter key) of the figures compared side by side.
FIGURES = (
    ("thigh L1", "m", "thigh_length"),
    ("shank L2", "m", "shank_length"),
    ("wheel radius r", "m", "wheel_radius"),
    ("body (head) mass", "kg", "head_mass"),
    ("leg mass (thigh + shank), each", "kg", "leg_mass"),
    ("wheel mass, each", "kg", "wheel_mass"),
    ("total mass", "kg", "total_mass"),
    ("wheel axial inertia", "kg m^2", "wheel_axial_inertia"),
    ("wheel effort limit", "N m", "wheel_effort_limit"),
    ("knee effort limit", "N m", "knee_effort_limit"),
)


def _pair(sources: Sources, other: str) -> tuple[tuple[str, Sources], tuple[str, Sources]]:
    """The shipped robot's and ``other``'s results, each labelled by its robot's name.

    A folder without a validation (the shipped robot run another way) by its own name.
    """
    mine = sources.robot(other)
    validated = (mine.root / mine.results / "validation.json").is_file()
    return (
        (sources.validation.get("robot", "diablo"), sources),
        (mine.validation.get("robot", other) if validated else other, mine),
    )


@block("robots.figures", VALIDATION)
def _figures(sources: Sources, other: str) -> str:
    robots = _pair(sources, other)
    rows = [
        (label, unit, *(f"{s.validation['parameters'][key]:.4g}" for _, s in robots))
        for label, unit, key in FIGURES
    ]
    derived = []
    for _, s in robots:
        p = s.validation["parameters"]
        scale = scale_for(p["wheel_radius"])
        load = 0.5 * p["total_mass"]  # [kg] a wheel's static load
        derived.append((scale, scaled_speed(0.5, scale), 100 * p["leg_mass"] / load))
    rows += [
        ("scale s = r / r_DIABLO", "-", *(f"{d[0]:.3f}" for d in derived)),
        ("the paper's 0.5 m/s, scaled: 0.5 sqrt(s)", "m/s", *(f"{d[1]:.3f}" for d in derived)),
        ("a leg's links over a wheel's load", "%", *(f"{d[2]:.0f}" for d in derived)),
    ]
    return table(rows, ("figure", "unit", *(name for name, _ in robots)))


@block("robots.kinematics", VALIDATION)
def _kinematics(sources: Sources, other: str) -> str:
    document = sources.robot(other).validation
    return (
        f"`{document['urdf']}`, {document['samples']} random configurations per leg "
        f"(seed {document['seed']}):\n\n" + table(kinematics_rows(document), KINEMATICS_HEADERS)
    )


@block("robots.static", VALIDATION)
def _static(sources: Sources, other: str) -> str:
    return table(static_rows(sources.robot(other).validation), STATIC_HEADERS)


@block("robots.k_fit", K_FITS)
def _k_fit(sources: Sources, other: str) -> str:
    rows = []
    sentences = []
    for name, s in _pair(sources, other):
        for label, document in (
            ("massless legs (the paper's)", s.k_fit),
            ("legs' weight subtracted", s.k_fit_leg_weight),
        ):
            weight = document["weight"]
            fitted = [row["fitted"] for row in document["runs"]]
            analytic = [row["analytic"] for row in document["runs"]]
            (k1, k2), (e1, e2) = document["k"], document["jackknife_error"]
            rows.append(
                (
                    name,
                    label,
                    f"{k1:.2f} +/- {e1:.2f}",
                    f"{k2:.2f} +/- {e2:.2f}",
                    f"{100 * min(analytic) / weight:.1f} - {100 * max(analytic) / weight:.1f}",
                    f"{100 * min(fitted) / weight:.1f} - {100 * max(fitted) / weight:.1f}",
                )
            )
            sentences.append(f"- {name}, {label}: {k_sentence(document)}")
    headers = (
        "robot",
        "estimator",
        "k1 (jackknife)",
        "k2 (jackknife)",
        "RMSE, k = (1, 1) [% of weight]",
        "RMSE, fitted k [% of weight]",
    )
    return table(rows, headers) + "\n\n" + "\n".join(sentences)


@block("robots.controllers", RUNS)
def _controllers(sources: Sources, argument: str) -> str:
    """Per controller.

    Head z and v_z RMSE on one terrain, each robot, and the change from that robot's baseline.
    """
    other, _, terrain = argument.partition("@")
    robots = _pair(sources, other)
    rows = []
    names = None
    cells: dict[str, list[str]] = {}
    for _, s in robots:
        result = s.reproduction.experiments[terrain]
        base = result.metrics[f"{terrain}/baseline"][PRIMARY_REFERENCE]
        names = names or [key.split("/")[1] for key in result.metrics if key.count("/") == 1]
        for name in names:
            metrics = result.metrics[f"{terrain}/{name}"][PRIMARY_REFERENCE]
            status = result.statuses.get(f"{terrain}/{name}", "")
            for quantity in ("z", "v_z"):
                value = metrics.value(quantity, "RMSE")
                change = improvement(base.value(quantity, "RMSE"), value)
                text = f"{1000 * value:.1f}" + ("" if name == "baseline" else f" ({change:+.0f}%)")
                if status != "completed":
                    text += f" {status}"
                cells.setdefault(name, []).append(text)
    for name in names or []:
        rows.append((name, *cells[name]))
    headers = ["controller"]
    for robot, _ in robots:
        headers += [f"{robot} z RMSE [mm]", f"{robot} v_z RMSE [mm/s]"]
    return f"{terrain}, `{PRIMARY_REFERENCE}` reference:\n\n" + table(rows, tuple(headers))


@block("robots.claims", RUNS)
def _claims(sources: Sources, other: str) -> str:
    rows = claim_rows(sources.robot(other).reproduction.experiments)
    met = sum(row[-1] == "met" for row in rows)
    return f"Met in {met} of {len(rows)} terrain and reference pairs:\n\n" + table(
        rows, CLAIM_HEADERS
    )


@block("robots.setup", RUNS)
def _setup(sources: Sources, other: str) -> str:
    job = sources.robot(other).reproduction.job
    terrains = ", ".join(
        f"{name} ({entry['length']:.2f} m)" for name, entry in job["terrains"].items()
    )
    speeds = ", ".join(f"{speed:.3f}" for speed in job["speeds"])
    runs = sources.robot(other).reproduction.runs
    completed = sum(run.status == "completed" for run in runs)
    return (
        f"{job['robot']['urdf']}: {job['runs']} runs at {speeds} m/s on {terrains}; "
        f"{completed} of {len(runs)} completed; {job['simulator']['engine']} at "
        f"{1 / job['simulator']['time_step']:.0f} Hz."
    )


@block("robots.verdict", RUNS)
def _verdict(sources: Sources, other: str) -> str:
    """The admittance against each robot's baseline, and the paper's claims, side by side."""
    robots = _pair(sources, other)
    parts = []
    for terrain in sources.reproduction.experiments:
        changes = []
        for robot, s in robots:
            result = s.reproduction.experiments[terrain]
            base = result.metrics[f"{terrain}/baseline"][PRIMARY_REFERENCE]
            mine = result.metrics[f"{terrain}/admittance"][PRIMARY_REFERENCE]
            change = improvement(base.value("z", "RMSE"), mine.value("z", "RMSE"))
            changes.append(f"{change:+.1f}% ({robot})")
        parts.append(f"{terrain} {' vs '.join(changes)}")
    claims = []
    for robot, s in robots:
        rows = claim_rows(s.reproduction.experiments)
        claims.append(f"{sum(row[-1] == 'met' for row in rows)} of {len(rows)} ({robot})")
    return (
        "The admittance's head z RMSE against the baseline: "
        + "; ".join(parts)
        + ". The paper's claims are met in "
        + " and ".join(claims)
        + " terrain and reference pairs."
    )
