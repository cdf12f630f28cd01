"""The generated blocks of ``docs/testing.md``.

The mutation score of each module and the mutants that survived, from ``docs/results/mutation.json``
(``make mutate``).
"""

import json

from ..output.tables import table
from .blocks import RESULTS, Sources, block

MUTATION = "`docs/results/mutation.json`, `make mutate`"
TARGET = 0.9  # [-] the share of each module's mutants the tests must kill


def _record(sources: Sources) -> dict:
    return json.loads(sources.path(RESULTS / "mutation.json").read_text(encoding="utf-8"))


@block("testing.mutation", MUTATION)
def _scores(sources: Sources, _: str) -> str:
    record = _record(sources)
    rows = []
    for module, entry in record["modules"].items():
        score = entry["score"]
        rows.append(
            (
                f"`{module}`",
                str(entry["mutants"])
                + (f" ({entry['not checked']} not run)" if entry.get("not checked") else ""),
                str(entry["killed"] + entry["timeout"] + entry["caught by type check"]),
                str(entry["survived"]),
                str(entry["no tests"]),
                "" if score is None else f"{score:.0%}",
                "" if score is None else ("met" if score >= TARGET else "NOT met"),
                f"{entry['date'][:10]}, {entry['tool']}",
            )
        )
    headers = (
        "module",
        "mutants",
        "killed",
        "survived",
        "no test reaches it",
        "score",
        "90%",
        "run",
    )
    return table(rows, headers)


@block("testing.mutation_runs", MUTATION)
def _runs(sources: Sources, _: str) -> str:
    runs = _record(sources).get("runs", [])
    if not runs:
        return "No run is logged."
    rows = [
        (
            run["date"][:16].replace("T", " "),
            ", ".join(f"`{pattern}`" for pattern in run["patterns"]),
            str(run["workers"]),
            str(run["checked"]),
            f"{run['seconds'] / 60:.1f}",
            f"{run['checked'] / run['seconds'] * 60:.0f}" if run["seconds"] > 0 else "",
        )
        for run in runs
    ]
    headers = ("run (UTC)", "mutants", "workers", "checked", "minutes", "per minute")
    return table(rows, headers)


@block("testing.survivors", MUTATION)
def _survivors(sources: Sources, _: str) -> str:
    survivors = _record(sources)["survivors"]
    if not survivors:
        return "No mutant survived."
    rows = [
        (
            f"`{s['name']}`",
            "<br>".join(f"`{line}`" for line in s["change"].splitlines()),
            s["verdict"] or "not judged yet",
            s["why"],
        )
        for s in survivors
    ]
    return table(rows, ("mutant", "change", "verdict", "why"))
