"""Every generated block of the docs, by name: what it shows and which file it reads.

A block's name is ``group.table`` or ``group.table:argument`` (a terrain, a
controller, a file). Each renderer returns the block's Markdown; the
provenance line (the file it read, the command that wrote it) is added
after it. The tables come from the same functions as the reports' own.
"""

import json
import math
from collections.abc import Callable
from functools import cached_property
from pathlib import Path
from typing import TypeVar

from wbr_dyn.exceptions import ParameterError

from ..faults.fault_results import FAULT_HEADERS, FaultRecord, fault_rows, read_fault_records
from ..measure.metrics import improvement
from ..measure.references import PRIMARY_REFERENCE, REFERENCES
from ..model_checks.k_fit_results import PAIR_HEADERS, RUN_HEADERS, k_sentence, pair_rows, run_rows
from ..model_checks.transmissibility import (
    TRANSMISSIBILITY_HEADERS,
    TransmissibilityRecord,
    read_transmissibility,
    transmissibility_rows,
)
from ..model_checks.validation_report import (
    KINEMATICS_HEADERS,
    STATIC_HEADERS,
    kinematics_rows,
    static_rows,
)
from ..output.tables import table
from ..reproduction.controller_comparison import (
    BOUND_HEADERS,
    EFFORT_HEADERS,
    TARGET_HEADERS,
    bound_rows,
    controller_rows,
    controllers_of,
    effort_rows,
    memory_rows,
    target_rows,
    target_sentence,
)
from ..reproduction.paper_tables import EXPERIMENTS
from ..reproduction.reproduction_report import (
    CLAIM_HEADERS,
    CONTACT_HEADERS,
    PAPER_HEADERS,
    SWEEP_HEADERS,
    claim_rows,
    claims_sentence,
    contact_rows,
    excitation_sentence,
    gain_rows,
    paper_table,
    reference_rows,
    setup_sentence,
    sweep_rows,
    wsdip_rows,
)
from ..reproduction.reproduction_results import Reproduction

RESULTS = Path("docs") / "results"
T = TypeVar("T")
BENCHMARKS = Path("benchmarks") / "results.json"
REPRODUCTION = "`wbr reproduce` (`make results`)"


class Sources:
    """The result files under a checkout's root, each read once.

    The shipped robot's in ``docs/results/``, another robot's in ``docs/results/<name>/``
    (:meth:`robot`).
    """

    def __init__(self, root: Path, results: Path = RESULTS) -> None:
        self.root = Path(root)
        self.results = Path(results)
        self._robots: dict[str, Sources] = {}
        self._read: dict[tuple[str, ...], object] = {}

    def once(self, key: tuple[str, ...], read: Callable[[], T]) -> T:
        """``read()`` the first time ``key`` is asked for, its result after."""
        if key not in self._read:
            self._read[key] = read()
        return self._read[key]  # type: ignore[return-value]

    def robot(self, name: str) -> "Sources":
        """The result files of robot ``name`` (``make results`` writes them)."""
        if name not in self._robots:
            self._robots[name] = Sources(self.root, RESULTS / name)
        return self._robots[name]

    def engine(self, name: str) -> "Sources":
        """The shipped robot's result files from engine ``name`` other than PyBullet.

        They are in ``docs/results/<engine>/``.
        """
        return self.robot(name)

    def path(self, relative: Path | str) -> Path:
        """``root / relative``, refused with a one-line error when it does not exist."""
        path = self.root / relative
        if not path.exists():
            raise ParameterError(
                f"result file {relative} not found under {self.root}; `make results` writes it"
            )
        return path

    @cached_property
    def reproduction(self) -> Reproduction:
        """The PyBullet reproduction's result files."""
        return Reproduction.load(self.path(self.results / "reproduction"))

    @cached_property
    def transmissibility(self) -> list[TransmissibilityRecord]:
        """The transmissibility records."""
        return read_transmissibility(self.path(self.results / "transmissibility.csv"))

    @cached_property
    def faults(self) -> list[FaultRecord]:
        """Every controller's fault records."""
        records = []
        for path in sorted(self.path(self.results / "faults").glob("*.csv")):
            records += read_fault_records(path)
        return records

    @cached_property
    def validation(self) -> dict:
        """``validation.json``: the planar leg against Pinocchio."""
        return self._json("validation.json")

    @cached_property
    def closed_chain(self) -> list[dict]:
        """``closed_chain.json``: the serial legs against the parallelogram."""
        return self._json("closed_chain.json")

    @cached_property
    def engines(self) -> dict:
        """``engines.json``: the engine check."""
        return self._json("engines.json")

    @cached_property
    def k_fit(self) -> dict:
        """``k_fit.json``: k1, k2 fitted against full dynamics."""
        return self._json("k_fit.json")

    @cached_property
    def k_fit_leg_weight(self) -> dict:
        """``k_fit_leg_weight.json``: the same with the legs' weight subtracted."""
        return self._json("k_fit_leg_weight.json")

    def _json(self, name: str) -> dict:
        return json.loads(self.path(self.results / name).read_text(encoding="utf-8"))

    @cached_property
    def benchmarks(self) -> dict:
        """``benchmarks/results.json``."""
        return json.loads(self.path(BENCHMARKS).read_text(encoding="utf-8"))


Renderer = Callable[[Sources, str], str]
BLOCKS: dict[str, tuple[Renderer, str]] = {}  # name -> (renderer, where its numbers come from)


def block(name: str, source: str) -> Callable[[Renderer], Renderer]:
    """Register a renderer as the generated block ``name``, its numbers from ``source``."""

    def register(function: Renderer) -> Renderer:
        BLOCKS[name] = (function, source)
        return function

    return register


def render(sources: Sources, name: str) -> str:
    """The Markdown of block ``name``, its provenance line after it."""
    group, _, argument = name.partition(":")
    if group not in BLOCKS:
        raise ParameterError(f"unknown generated block {name!r}; known: {', '.join(BLOCKS)}")
    function, source = BLOCKS[group]
    body = function(sources, argument).strip("\n")
    return f"{body}\n\n<sub>Generated by `make docs` from {source}.</sub>"


def _result(sources: Sources, terrain: str):
    try:
        return sources.reproduction.experiments[terrain]
    except KeyError:
        raise ParameterError(f"the reproduction results have no terrain {terrain!r}") from None


# -- reproduction -------------------------------------------------------------------------


@block("reproduction.setup", f"`docs/results/reproduction/job.json`, {REPRODUCTION}")
def _setup(sources: Sources, _: str) -> str:
    return setup_sentence(sources.reproduction.job)


@block("reproduction.gains", f"`docs/results/reproduction/job.json`, {REPRODUCTION}")
def _gains(sources: Sources, _: str) -> str:
    return table(gain_rows(sources.reproduction.job), ("parameter", "value"))


@block("reproduction.paper", f"`docs/results/reproduction/metrics.csv`, {REPRODUCTION}")
def _paper(sources: Sources, terrain: str) -> str:
    title = EXPERIMENTS.get(terrain, f"Terrain {terrain}")
    rows = paper_table(_result(sources, terrain))
    return f"{title}, primary reference (`{PRIMARY_REFERENCE}`):\n\n" + table(rows, PAPER_HEADERS)


@block("reproduction.references", f"`docs/results/reproduction/metrics.csv`, {REPRODUCTION}")
def _references(sources: Sources, terrain: str) -> str:
    rows = reference_rows(_result(sources, terrain))
    return table(rows, ("metric", *REFERENCES))


@block("reproduction.claims", f"`docs/results/reproduction/metrics.csv`, {REPRODUCTION}")
def _claims(sources: Sources, _: str) -> str:
    rows = claim_rows(sources.reproduction.experiments)
    met = sum(row[-1] == "met" for row in rows)
    return (
        f"{claims_sentence()} Met in {met} of {len(rows)} terrain and reference pairs:\n\n"
        + table(rows, CLAIM_HEADERS)
    )


@block("reproduction.sweep", f"`docs/results/reproduction/metrics.csv`, {REPRODUCTION}")
def _sweep(sources: Sources, _: str) -> str:
    return table(sweep_rows(sources.reproduction.experiments), SWEEP_HEADERS)


@block("reproduction.contacts", f"`docs/results/reproduction/runs.csv`, {REPRODUCTION}")
def _contacts(sources: Sources, _: str) -> str:
    runs = [run for run in sources.reproduction.runs if run.controller == "admittance"]
    return table(contact_rows(runs), CONTACT_HEADERS)


@block(
    "reproduction.closed_chain",
    "`docs/results/closed_chain.json`, `wbr closed-chain` (`make results`)",
)
def _closed_chain(sources: Sources, _: str) -> str:
    rows = sources.closed_chain
    by_joint: dict[str, list[dict]] = {}
    for row in rows:
        by_joint.setdefault(row["joint"], []).append(row)

    def span(runs: list[dict], key: str, scale: float, digits: int) -> str:
        values = [scale * r[key] for r in runs]
        return f"{min(values):.{digits}f} - {max(values):.{digits}f}"

    table_rows = [
        (
            joint,
            span(runs, "difference_rms", 1.0, 3),
            f"{max(r['difference_max'] for r in runs):.3f}",
            span(runs, "applied_rms", 1.0, 2),
            span(runs, "relative", 100.0, 1) + "%",
        )
        for joint, runs in by_joint.items()
    ]
    runs = sorted({row["run"] for row in rows})
    headers = (
        "joint (both legs)",
        "difference RMS [N m]",
        "largest [N m]",
        "applied RMS [N m]",
        "difference / applied",
    )
    within = all(row["relative"] <= 0.01 for row in rows)
    return (
        f"Over {len(runs)} runs ({', '.join(runs)}), the parallelogram's joint torques "
        f"{'are' if within else 'are not'} within 1% of the serial URDF's:\n\n"
        + table(table_rows, headers)
    )


@block("reproduction.wsdip", f"`docs/results/reproduction/wsdip.csv`, {REPRODUCTION}")
def _wsdip(sources: Sources, _: str) -> str:
    rows, headers = wsdip_rows(sources.reproduction)
    return excitation_sentence(sources.reproduction.job) + "\n\n" + table(rows, headers)


@block("readme.headline", f"`docs/results/reproduction/metrics.csv`, {REPRODUCTION}")
def _headline(sources: Sources, _: str) -> str:
    """Per terrain: the admittance against the baseline and the claims, the best controller."""
    rows = []
    claims = {(row[0], row[1]): row[-1] for row in claim_rows(sources.reproduction.experiments)}
    for terrain, result in sources.reproduction.experiments.items():
        base = result.metrics[f"{terrain}/baseline"][PRIMARY_REFERENCE]
        gains = {}
        for name in controllers_of(result):
            ours = result.metrics[f"{terrain}/{name}"][PRIMARY_REFERENCE]
            gains[name] = tuple(
                improvement(base.value(q, "RMSE"), ours.value(q, "RMSE")) for q in ("z", "v_z")
            )
        best_z = max((n for n in gains if n != "baseline"), key=lambda n: gains[n][0])
        best_v = max((n for n in gains if n != "baseline"), key=lambda n: gains[n][1])
        met = sum(claims[terrain, reference] == "met" for reference in REFERENCES)
        rows.append(
            (
                terrain,
                f"{gains['admittance'][0]:+.0f}% / {gains['admittance'][1]:+.0f}%",
                f"{met} of {len(REFERENCES)}",
                f"{best_z} ({gains[best_z][0]:+.0f}%)",
                f"{best_v} ({gains[best_v][1]:+.0f}%)",
            )
        )
    headers = (
        "terrain",
        "admittance: z / v_z RMSE vs baseline",
        "paper's claims met (references)",
        "best other controller, z RMSE",
        "best other controller, v_z RMSE",
    )
    total = sum(claim == "met" for claim in claims.values())
    return (
        table(rows, headers)
        + f"\n\nThe paper's claims hold on {total} of {len(claims)} terrain and reference pairs."
    )


# -- suspensions --------------------------------------------------------------------------


@block("suspensions.controllers", f"`docs/results/reproduction/metrics.csv`, {REPRODUCTION}")
def _controllers(sources: Sources, argument: str) -> str:
    terrain, _, reference = argument.partition("@")
    result = _result(sources, terrain)
    reference = reference or PRIMARY_REFERENCE
    headers = ("metric", "unit", *controllers_of(result))
    return f"{terrain}, `{reference}` reference:\n\n" + table(
        controller_rows(result, reference), headers
    )


@block("suspensions.targets", f"`docs/results/reproduction/metrics.csv`, {REPRODUCTION}")
def _targets(sources: Sources, _: str) -> str:
    rows = target_rows(sources.reproduction.experiments, sources.reproduction.runs)
    return target_sentence() + "\n\n" + table(rows, TARGET_HEADERS)


@block("suspensions.effort", f"`docs/results/reproduction/runs.csv`, {REPRODUCTION}")
def _effort(sources: Sources, _: str) -> str:
    return table(effort_rows(sources.reproduction.runs), EFFORT_HEADERS)


@block("suspensions.bound", f"`docs/results/reproduction/bounds.csv`, {REPRODUCTION}")
def _bound(sources: Sources, _: str) -> str:
    return table(bound_rows(sources.reproduction.bounds), BOUND_HEADERS)


@block("suspensions.bound_memory", f"`docs/results/reproduction/bounds.csv`, {REPRODUCTION}")
def _bound_memory(sources: Sources, _: str) -> str:
    rows, headers = memory_rows(sources.reproduction.bounds)
    return table(rows, headers)


TRANSMISSIBILITY = "`docs/results/transmissibility.csv`, `wbr transmissibility` (`make results`)"


@block("suspensions.transmissibility", TRANSMISSIBILITY)
def _transmissibility(sources: Sources, _: str) -> str:
    records = sources.transmissibility
    first = records[0]
    worst: dict[str, float] = {}
    for r in records:
        if not math.isnan(r.model):
            worst[r.controller] = max(worst.get(r.controller, 0.0), abs(r.measured - r.model))
    summary = "; ".join(f"{name} {gap:.3f}" for name, gap in worst.items())
    return (
        f"At {first.speed:g} m/s over sines of {1000 * first.amplitude:g} mm peak to peak "
        "(less where the slope would pass 0.2). Largest difference between the simulated "
        f"ratio and the model's, per controller: {summary}.\n\n"
        + table(transmissibility_rows(records), TRANSMISSIBILITY_HEADERS)
    )


# -- the force model ----------------------------------------------------------------------

VALIDATION = "`docs/results/validation.json`, `wbr validate --out` (`make results`)"
K_FIT = "`docs/results/k_fit.json`, `wbr tune-k` (`make results`)"


@block("force_model.kinematics", VALIDATION)
def _kinematics(sources: Sources, _: str) -> str:
    document = sources.validation
    return (
        f"`{document['urdf']}`, {document['samples']} random configurations per leg "
        f"(seed {document['seed']}):\n\n" + table(kinematics_rows(document), KINEMATICS_HEADERS)
    )


@block("force_model.static", VALIDATION)
def _static(sources: Sources, _: str) -> str:
    return table(static_rows(sources.validation), STATIC_HEADERS)


@block("force_model.k_fit", K_FIT)
def _k_fit(sources: Sources, _: str) -> str:
    document = sources.k_fit
    return (
        k_sentence(document)
        + "\n\n"
        + table(run_rows(document), RUN_HEADERS)
        + "\n\n"
        + table(pair_rows(document), PAIR_HEADERS)
    )


# -- faults -------------------------------------------------------------------------------

FAULTS = "`docs/results/faults/*.csv`, `wbr faults --controller NAME` (`make results`)"


@block("faults.catalogue", FAULTS)
def _catalogue(sources: Sources, _: str) -> str:
    seen = dict.fromkeys((r.scenario, r.description) for r in sources.faults)
    return "\n".join(f"- `{scenario}`: {description}" for scenario, description in seen)


@block("faults.survival", FAULTS)
def _survival(sources: Sources, _: str) -> str:
    """Scenario by controller: survived with Table I / with the force detector."""
    records = sources.faults
    controllers = list(dict.fromkeys(r.controller for r in records))
    scenarios = list(dict.fromkeys(r.scenario for r in records))
    found = {(r.scenario, r.controller, r.detector): r for r in records}

    def cell(scenario: str, controller: str) -> str:
        marks = []
        for detector in ("table-i", "force"):
            record = found.get((scenario, controller, detector))
            marks.append("-" if record is None else ("yes" if record.survived else record.status))
        return " / ".join(marks)

    rows = [(s, *(cell(s, c) for c in controllers)) for s in scenarios]
    survived = sum(r.survived for r in records)
    text = f"Survived (Table I / force detector): {survived} of {len(records)} runs."
    inert = _inert_faults(records)
    if inert:
        text += (
            " Scenarios whose every run equals a plain drive's in every figure (their fault "
            "did not change the run, so they test nothing): "
            + ", ".join(f"`{fault}` (as `{drive}`)" for fault, drive in inert.items())
            + "."
        )
    return text + "\n\n" + table(rows, ("scenario", *controllers))


def _inert_faults(records: list[FaultRecord]) -> dict[str, str]:
    """Fault scenarios whose records equal a ``drive-*`` scenario's, run for run."""

    def figures(scenario: str) -> list[tuple]:
        mine = sorted(
            (r for r in records if r.scenario == scenario), key=lambda r: (r.controller, r.detector)
        )
        return [(r.controller, r.detector, r.status, r.max_pitch, r.accuracy, r.false_off)
                for r in mine]  # fmt: skip

    scenarios = list(dict.fromkeys(r.scenario for r in records))
    drives = [s for s in scenarios if s.startswith("drive-")]
    return {
        scenario: drive
        for scenario in scenarios
        if scenario not in drives
        for drive in drives
        if figures(scenario) == figures(drive)
    }


@block("faults.detection", FAULTS)
def _detection(sources: Sources, _: str) -> str:
    """Per detector and scenario, over every controller.

    The worst accuracy, latency and false lift-offs.
    """
    records = sources.faults
    rows = []
    for detector in ("table-i", "force"):
        for scenario in dict.fromkeys(r.scenario for r in records):
            mine = [r for r in records if r.detector == detector and r.scenario == scenario]
            if not mine:
                continue
            latencies = [r.latency for r in mine if not math.isnan(r.latency)]
            rows.append(
                (
                    detector,
                    scenario,
                    f"{100 * min(r.accuracy for r in mine):.1f}%",
                    f"{1000 * max(latencies):.0f}" if latencies else "-",
                    f"{min(r.false_off for r in mine)} - {max(r.false_off for r in mine)}",
                )
            )
    controllers = ", ".join(dict.fromkeys(r.controller for r in records))
    headers = (
        "detector",
        "scenario",
        "worst accuracy",
        "worst latency [ms]",
        "false off [samples]",
    )
    return f"Over every controller ({controllers}):\n\n" + table(rows, headers)


@block("faults.table", FAULTS)
def _fault_table(sources: Sources, controller: str) -> str:
    mine = [r for r in sources.faults if r.controller == controller]
    if not mine:
        raise ParameterError(f"no fault results for controller {controller!r}")
    return table(fault_rows(mine), FAULT_HEADERS)


# -- performance --------------------------------------------------------------------------

BENCH = "`benchmarks/results.json`, `make bench`"


@block("performance.machine", BENCH)
def _machine(sources: Sources, _: str) -> str:
    bench = sources.benchmarks
    machine = bench["machine"]
    dates = bench.get("dates", {})
    parts = ", ".join(f"{name.replace('_', ' ')} {dates[name]}" for name in sorted(dates))
    return (
        f"{machine['cpu_count']} cores, Python {machine['python']}, numpy {machine['numpy']}, "
        f"Pinocchio {machine['pinocchio']}. Measured: {parts or machine['date'][:10]}."
    )


@block("performance.closed_loop", BENCH)
def _closed_loop(sources: Sources, _: str) -> str:
    loop = sources.benchmarks["closed_loop"]
    rows = []
    for name, entry in loop.items():
        if not isinstance(entry, dict) or "pybullet" not in entry:
            continue
        for engine in ("pybullet", "mujoco"):
            mine = entry[engine]
            split = mine["instrumented_pass"]
            rows.append(
                (
                    name,
                    engine,
                    mine["ground_shape"],
                    f"{mine['closed_loop_steps_per_second']:.0f}",
                    f"{mine['real_time_factor']:.1f}x ({mine['median_real_time_factor']:.1f}x)",
                    f"{split['step_us']:.0f}",
                    f"{split['physics_us']:.0f}",
                    f"{split['api_us']:.0f} ({100 * split['api_share']:.0f}%)",
                    f"{split['controller_us']:.0f}",
                    f"{split['sensors_us']:.0f}",
                    f"{split['rest_us']:.0f}",
                )
            )
    headers = (
        "terrain",
        "engine",
        "ground",
        "steps/s",
        "real time, best (median)",
        "step [us]",
        "physics [us]",
        "API calls [us] (share)",
        "controller [us]",
        "sensors [us]",
        "rest [us]",
    )
    return table(rows, headers)


@block("performance.compiled", BENCH)
def _compiled(sources: Sources, _: str) -> str:
    loop = sources.benchmarks["closed_loop"]
    if "compile" not in loop:
        return "`make bench` has not measured the compiled step yet."
    targets = loop["targets"]["compiled_real_time_factor"]
    rows = []
    for name, entry in loop.items():
        if not isinstance(entry, dict) or "pybullet" not in entry:
            continue
        for engine in ("pybullet", "mujoco"):
            python, compiled = entry[engine], entry[engine]["compiled"]
            split = compiled["instrumented_pass"]
            factor = compiled["real_time_factor"]
            stepped = compiled.get("loop", "python") == "python"
            rows.append(
                (
                    name,
                    engine,
                    f"{python['real_time_factor']:.1f}x",
                    f"{factor:.1f}x ({compiled['median_real_time_factor']:.1f}x)",
                    f"{entry[engine]['compiled_over_python']:.2f}",
                    "per step" if stepped else "compiled",
                    f"{split['step_us']:.1f}",
                    f"{split['physics_us']:.1f}",
                    f"{split['api_us']:.1f}" if stepped else "-",
                    f"{split['controller_us'] + split['sensors_us']:.1f}",
                    f"{split['rest_us']:.1f}" if stepped else "-",
                    f"{targets[engine]:g}x: " + ("met" if factor >= targets[engine] else "NOT met"),
                )
            )
    headers = (
        "terrain",
        "engine",
        "Python path",
        "compiled, best (median)",
        "compiled / Python",
        "loop",
        "step [us]",
        "physics [us]",
        "API calls [us]",
        "kernels [us]",
        "Python glue [us]",
        "target",
    )
    times = loop["compile"]
    start = (
        "\n\nA MuJoCo run's start to the end of its first step took "
        f"{times['first_compile_s']:.1f} s compiled with a fresh cache (numba's import and "
        "the kernels' compile included), "
        f"{times['cached_s']:.1f} s compiled from the cache"
    )
    if "python_s" in times:
        start += f", and {times['python_s']:.1f} s on the Python path"
    return table(rows, headers) + _engine_caps(loop) + start + "."


def _engine_caps(loop: dict) -> str:
    """The real-time factor the engine's own share of a compiled step allows, per engine."""
    caps: dict[str, list[float]] = {"pybullet": [], "mujoco": []}
    for entry in loop.values():
        if not isinstance(entry, dict) or "pybullet" not in entry:
            continue
        for engine, factors in caps.items():
            compiled = entry[engine]["compiled"]
            split = compiled["instrumented_pass"]
            dt = compiled["real_time_factor"] / compiled["closed_loop_steps_per_second"]  # [s]
            factors.append(1e6 * dt / (split["physics_us"] + split["api_us"]))
    if not caps["mujoco"]:
        return ""
    spans = {engine: f"{min(f):.0f}-{max(f):.0f}x" for engine, f in caps.items()}
    return (
        "\n\nThe engine's own share of a step (its physics and, per step, its API calls) "
        f"alone would allow PyBullet {spans['pybullet']} and MuJoCo {spans['mujoco']} on "
        "these terrains, whatever the controller and the loop cost."
    )


@block("performance.engines", BENCH)
def _engines(sources: Sources, _: str) -> str:
    loop = sources.benchmarks["closed_loop"]
    target = loop["targets"]["mujoco_over_pybullet"]
    rows = [
        (
            name,
            f"{entry['mujoco_over_pybullet']:.2f}",
            f"{entry['bare_ratio']:.2f}",
            "met" if entry["mujoco_over_pybullet"] >= target else "NOT met",
        )
        for name, entry in loop.items()
        if isinstance(entry, dict) and "pybullet" in entry
    ]
    headers = (
        "terrain",
        "MuJoCo / PyBullet, closed loop",
        "physics and API calls alone",
        f"target {target:g}x",
    )
    entries = [e for e in loop.values() if isinstance(e, dict) and "pybullet" in e]
    shares = []
    for engine, name in (("pybullet", "PyBullet"), ("mujoco", "MuJoCo")):
        values = [100 * e[engine]["instrumented_pass"]["api_share"] for e in entries]
        shares.append(f"{name} {min(values):.0f}-{max(values):.0f}%")
    api_target = 100 * loop["targets"]["api_share"]
    return (
        table(rows, headers)
        + f"\n\nThe engine's API calls take {', '.join(shares)} of a step (target: at most "
        f"{api_target:.0f}%; the instrumented pass's timers, about half a microsecond per "
        "call, are counted in them)."
    )


@block("performance.parts", BENCH)
def _parts(sources: Sources, _: str) -> str:
    bench = sources.benchmarks
    rows = []
    for name, entry in bench["head_stabilizer"].items():
        if isinstance(entry, dict):
            rows.append(
                (
                    f"height channel, both legs ({name})",
                    f"{entry['median_us']:.1f}",
                    f"{entry['p99_us']:.1f}",
                )
            )
    for name, entry in bench["planar_leg"].items():
        if isinstance(entry, dict) and "median_us" in entry:
            rows.append((f"planar leg: {name.replace('_', ' ')}", f"{entry['median_us']:.2f}", "-"))
    text = table(rows, ("part", "median [us]", "p99 [us]"))
    target = bench["head_stabilizer"].get("target_median_us")
    if target is None:
        return text
    channels = {
        name: entry["median_us"]
        for name, entry in bench["head_stabilizer"].items()
        if isinstance(entry, dict)
    }
    over = [name for name, median in channels.items() if median > target]
    verdict = f"NOT met by {', '.join(over)}" if over else "met by every channel"
    return f"{text}\n\nThe height channel's target, a median of {target:g} us: {verdict}."


@block("performance.reproduce", BENCH)
def _reproduce(sources: Sources, _: str) -> str:
    entry = sources.benchmarks["reproduce"]
    text = (
        f"`wbr reproduce` (its sweep included): {entry['wall_seconds']:.0f} s on "
        f"{entry['cpu_count']} cores."
    )
    if "no_sweep_scaling" in entry:
        scaling, target = entry["no_sweep_scaling"], entry["target_scaling"]
        text += (
            f" Without the sweep: {entry['no_sweep_1_worker_seconds']:.1f} s on one worker, "
            f"{entry['no_sweep_2_workers_seconds']:.1f} s on two, {scaling:.2f} of linear "
            f"scaling (target {target:g}: {'met' if scaling >= target else 'NOT met'})."
        )
    compiled = entry.get("compiled")
    if compiled:
        target = compiled["target_seconds"]
        verdicts = [
            "met" if compiled[key] <= target else "NOT met"
            for key in ("default_engine_seconds", "mujoco_seconds")
        ]
        text += (
            f"\n\nOn the compiled path (`--set world.compiled=true`): "
            f"{compiled['default_engine_seconds']:.1f} s in PyBullet (target {target:g} s: "
            f"{verdicts[0]}), {compiled['mujoco_seconds']:.1f} s in MuJoCo ({verdicts[1]}), "
            f"where the Python path takes {compiled['mujoco_python_path_seconds']:.1f} s."
        )
    return text


@block("performance.stress", BENCH)
def _stress(sources: Sources, _: str) -> str:
    stress = sources.benchmarks.get("study", {}).get("stress")
    if not stress:
        return "`make bench` has not timed the stress matrix's sample yet."
    target = stress["target_compiled_over_python"]

    def verdict(engine: str) -> str:
        return "met" if stress[engine]["compiled_over_python"] >= target else "NOT met"

    rows = [
        (
            engine,
            str(stress[engine]["runs"]),
            f"{stress[engine]['python_seconds']:.1f} s",
            f"{stress[engine]['compiled_seconds']:.1f} s",
            f"{stress[engine]['compiled_over_python']:.2f}",
            f"{target:g}: {verdict(engine)}",
        )
        for engine in ("pybullet", "mujoco")
    ]
    return table(rows, ("engine", "runs", "Python path", "compiled", "compiled / Python", "target"))


@block("performance.cli", BENCH)
def _cli(sources: Sources, _: str) -> str:
    cli = sources.benchmarks.get("cli")
    if not cli:
        raise ParameterError("benchmarks/results.json has no 'cli' entry; `make bench` writes it")
    named = {
        "help": "`wbr --help`",
        "run_help": "`wbr run --help`",
        "run_compiled": "`wbr run --terrain rugged --simulator mujoco --set world.compiled=true`",
        "run_python": "`wbr run --terrain rugged --simulator mujoco`",
        "imports": "the libraries' imports alone (numpy, pinocchio, mujoco, scipy.optimize, numba)",
    }
    rows = [
        (
            name,
            f"{cli[key]['median_seconds']:.2f} s",
            f"{cli[key]['best_seconds']:.2f} s",
            f"{cli[key]['target_seconds']:g} s: {'met' if cli[key]['met'] else 'NOT met'}"
            if "target_seconds" in cli[key]
            else "-",
        )
        for key, name in named.items()
        if key in cli
    ]
    return table(rows, ("command", "median", "best", "target"))


@block("readme.setup", BENCH)
def _readme_setup(sources: Sources, _: str) -> str:
    setup = sources.benchmarks.get("setup")
    if not setup:
        raise ParameterError("benchmarks/results.json has no 'setup' entry; `make bench` writes it")
    return table(
        [
            (
                "`make reproduce`",
                f"{setup['install_seconds'] + setup['reproduce_seconds']:.0f} s "
                f"({setup['install_seconds']:.0f} s to install, "
                f"{setup['reproduce_seconds']:.0f} s to run)",
                f"{setup['venv_megabytes']:.0f} MB in `.venv`, "
                f"{setup['results_megabytes']:.0f} MB in `results/`",
            ),
            (
                "`make test`",
                f"{setup['test_seconds']:.0f} s once installed"
                + (
                    ""
                    if setup["test_exit_code"] == 0
                    else f", FAILED (exit {setup['test_exit_code']})"
                ),
                "nothing beyond `.venv`",
            ),
        ],
        ("command", "time on this machine", "disk"),
    ) + (
        f"\n\nMeasured with pip's download cache warm, on {setup['cpu_count']} cores; a first "
        "install also downloads the packages."
    )


# -- the custom controller example ---------------------------------------------------------


@block("example", "the file itself, which `tests/wbr_dyn/control/test_custom_controller.py` runs")
def _example(sources: Sources, relative: str) -> str:
    text = sources.path(relative).read_text(encoding="utf-8")
    return f"`{relative}`:\n\n```python\n{text.rstrip()}\n```"


def sorted_blocks() -> list[str]:
    """Every known block group."""
    return sorted(BLOCKS)
