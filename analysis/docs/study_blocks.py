"""The generated blocks of ``docs/studies.md``.

Each shipped study's results, the engine's scaling, and the hybrid suspension's gains against the
search that chose them.
"""

import json
import math
from functools import partial

from wbr_dyn.control.shipped_controllers import RECOMMENDED
from wbr_dyn.control.skyhook import SkyhookParameters

from ..output.tables import table
from ..studies.robustness_cells import CELL_SUMMARY_HEADERS, cell_summary_rows, study_cells
from ..studies.robustness_envelope import (
    ENVELOPE_HEADERS,
    HARM_HEADERS,
    envelope_rows,
    envelope_sentence,
    harm_rows,
    harmful_cells,
)
from ..studies.robustness_summary import FAMILY_HEADERS, family_rows, stall_rows
from ..studies.study_claims import HEADERS as CLAIM_HEADERS
from ..studies.study_claims import claim_rows
from ..studies.study_report import (
    SUMMARY_HEADERS,
    best_trials,
    load_study_files,
    summary_rows,
    terrain_rows,
    top_rows,
)
from .blocks import BENCH, Sources, block

STUDIES = "docs/results/studies"
HYBRID = "hybrid_gains"
SOURCE = f"`{STUDIES}/<study>/`, `wbr study studies/<study>.toml` (`make results`)"


def _files(sources: Sources, name: str) -> tuple[dict, list[dict], list[dict]]:
    """(study.json, trials, table rows) of study ``name``, read once per build."""
    return sources.once(
        ("study", name), partial(load_study_files, sources.path(f"{STUDIES}/{name}"))
    )


@block("studies.summary", SOURCE)
def _summary(sources: Sources, name: str) -> str:
    meta, trials, _ = _files(sources, name)
    return (
        f"{meta['mode']} study, objective {meta['objective']} (lower is better): "
        f"{meta['runs']} runs ({meta['failed']} failed) on {meta['executor']} in "
        f"{meta['wall_time']:.0f} s.\n\n" + table(summary_rows(trials), SUMMARY_HEADERS)
    )


@block("studies.terrains", SOURCE)
def _terrains(sources: Sources, name: str) -> str:
    _, trials, rows = _files(sources, name)
    return table(terrain_rows(trials, rows), ("set", "controller", "run", "default", "best"))


@block("studies.top", SOURCE)
def _top(sources: Sources, name: str) -> str:
    _, trials, _ = _files(sources, name)
    return table(top_rows(trials)[:5], ("controller", "trial", "parameters", "objective"))


@block("studies.claims", SOURCE)
def _claims(sources: Sources, name: str) -> str:
    _, trials, rows = _files(sources, name)
    controller = next(t["controller"] for t in trials)
    found = claim_rows(trials, rows, controller)
    counts = []
    for label in dict.fromkeys(row[1] for row in found):
        mine = [row for row in found if row[1] == label]
        met = sum(row[-1] == "met" for row in mine)
        counts.append(f"{label} on {met} of {len(mine)}")
    return (
        table(found, CLAIM_HEADERS)
        + "\n\nThe paper's claims met (terrain and frame pairs, train and holdout): "
        + "; ".join(counts)
        + "."
    )


@block("studies.outcomes", SOURCE)
def _outcomes(sources: Sources, name: str) -> str:
    _, _, rows = _files(sources, name)
    return table(family_rows(rows), FAMILY_HEADERS)


@block("studies.stalls", SOURCE)
def _stalls(sources: Sources, name: str) -> str:
    _, _, rows = _files(sources, name)
    headers, found = stall_rows(rows)
    return table(found, headers) if found else "No run stalled."


@block("studies.cells", SOURCE)
def _cells(sources: Sources, name: str) -> str:
    _, _, rows = _files(sources, name)
    studied = [row for row in rows if row["role"] == "studied"]
    return table(cell_summary_rows(study_cells(studied)), CELL_SUMMARY_HEADERS)


def _all_cells(sources: Sources, name: str) -> list:
    """Every cell, the objective's reference runs (a baseline) among them."""
    _, _, rows = _files(sources, name)
    return sources.once(("cells", name), partial(study_cells, rows))


@block("studies.envelope", SOURCE)
def _envelope(sources: Sources, name: str) -> str:
    cells = _all_cells(sources, name)
    return envelope_sentence(cells) + "\n\n" + table(envelope_rows(cells), ENVELOPE_HEADERS)


@block("readme.envelope", SOURCE)
def _readme_envelope(sources: Sources, name: str) -> str:
    return envelope_sentence(_all_cells(sources, name))


@block("readme.robustness", SOURCE)
def _readme_robustness(sources: Sources, name: str) -> str:
    cells = _all_cells(sources, name)
    found = next(row for row in harm_rows(cells, RECOMMENDED) if row[1] == "(shipped)")
    row = dict(zip(HARM_HEADERS, found, strict=True))
    return (
        envelope_sentence(cells)
        + f" The recommended {RECOMMENDED}'s do-no-harm rule there (z RMSE within 10% "
        f"of the baseline's in every cell, v_z RMSE 25% better in 80% of them): "
        f"z within 10% in {row['z within 10%']}, v_z 25% better in "
        f"{row['v_z 25% better']}: {row['verdict']}."
    )


@block("studies.no_harm", SOURCE)
def _no_harm(sources: Sources, name: str) -> str:
    cells = _all_cells(sources, name)
    others = [c for c in dict.fromkeys(cell.controller for cell in cells) if c != "baseline"]
    first = [RECOMMENDED] if RECOMMENDED in others else []
    order = [*first, *sorted(c for c in others if c != RECOMMENDED)]
    text = table([row for c in order for row in harm_rows(cells, c)], HARM_HEADERS)
    harmful = harmful_cells(cells, RECOMMENDED) if first else []
    if harmful:
        text += (
            f"\n\nThe envelope's cells where {RECOMMENDED}'s z RMSE is more than 10% above "
            "the baseline's, the worst first (at most ten):\n\n"
            + table(harmful, ("family", "cell", "z / baseline", "z excess [mm]", "v_z / baseline"))
        )
    return text


def hybrid_best_against_shipped(trials: list[dict]) -> list[tuple[str, object, object, bool]]:
    """Each searched parameter.

    The search's best proposal (the default trial aside, which ties with it when they are the same
    gains), ``SkyhookParameters.hybrid()``'s, equal?
    """
    best = best_trials([trial for trial in trials if trial["parameters"]])["hybrid-suspension"]
    shipped = SkyhookParameters.hybrid()
    rows = []
    for name, value in best["parameters"].items():
        field = name.removeprefix("controller.skyhook.")
        own = getattr(shipped, field)
        rows.append((field, value, own, math.isclose(float(value), float(own))))
    return rows


@block("studies.hybrid_defaults", f"`{STUDIES}/{HYBRID}/trials.json` (`make results`)")
def _hybrid_defaults(sources: Sources, _: str) -> str:
    _, trials, _ = _files(sources, HYBRID)
    rows = [
        (field, f"{best:g}", f"{own:g}", "yes" if equal else "NO")
        for field, best, own, equal in hybrid_best_against_shipped(trials)
    ]
    return table(rows, ("parameter", "the search's best", "shipped default", "equal"))


@block("studies.scaling", BENCH)
def _scaling(sources: Sources, _: str) -> str:
    bench = sources.benchmarks.get("study")
    if not bench or "report_seconds" not in bench["serial"]:
        return "`make bench` has not measured the study engine yet."
    rows = [
        (
            label,
            str(entry["runs"]),
            f"{entry['cluster_start_seconds']:.1f}",
            f"{entry['wall_seconds']:.1f}",
            f"{entry['report_seconds']:.1f}",
            f"{entry['runs_per_second']:.2f}",
            f"{entry['simulation_seconds_per_run']:.2f}",
            f"{1000 * entry['rows_seconds_per_run']:.0f}",
            f"{1000 * entry['log_writing_seconds_per_run']:.0f}",
            f"{100 * entry['overhead_share']:.1f}%",
        )
        for label, entry in (
            ("serial", bench["serial"]),
            ("Dask, 1 worker", bench["dask_1_worker"]),
            ("Dask, 2 workers", bench["dask_2_workers"]),
        )
    ]
    headers = (
        "executor",
        "runs",
        "cluster start [s]",
        "runs [s]",
        "report [s]",
        "runs/s",
        "simulation [s/run]",
        "rows [ms/run]",
        "log writing [ms/run]",
        "overhead",
    )
    target = bench["target_scaling"]
    one, serial = bench["scaling_2_workers_vs_1"], bench["scaling_2_workers_vs_serial"]
    overhead, bound = bench["overhead_share_1_worker"], bench["target_overhead_share"]
    return (
        table(rows, headers)
        + f"\n\nOn `{bench['study']}`. Scaling, 2 Dask workers against 2 x one Dask "
        f"worker: {one:.2f} (target {target:g}: {'met' if one >= target else 'NOT met'}); "
        f"against 2 x serial: {serial:.2f} ({'met' if serial >= target else 'NOT met'}). "
        f"Overhead per run on one worker: {100 * overhead:.1f}% of its simulation (target "
        f"at most {100 * bound:g}%: {'met' if overhead <= bound else 'NOT met'})."
    )


PROVENANCE_HEADERS = ("study", "commit", "code version", "runs", "ran", "found done")


@block("studies.provenance", f"`{STUDIES}/*/study.json`, `wbr study studies/<study>.toml`")
def _provenance(sources: Sources, _: str) -> str:
    """Each committed study's commit and code version (the run code's hash), by name.

    A study whose code version is not the newest ran on other code: its numbers hold for that
    commit until ``make studies`` runs it again.
    """
    rows = []
    for meta_path in sorted(sources.path(STUDIES).glob("*/study.json")):
        meta = json.loads(meta_path.read_text(encoding="utf-8"))
        commit = str(meta.get("git_revision", ""))[:7] or "-"
        rows.append(
            (meta["name"], commit, meta["code_version"], meta["runs"], meta["ran"], meta["cached"])
        )
    return table(rows, PROVENANCE_HEADERS)
