"""A study's report from its files: ``report.md`` and the figures beside it.

Read from ``study.json``, ``trials.json`` and the table (no simulator), so
that ``make docs`` renders the same tables from the same files:

- what ran (runs, found done, failed, workers, wall time, code version);
- best against default, on the training terrains and on the holdout;
- per terrain, the best's and the default's values;
- the best trials, and every failed run with its error;
- figures: each parameter's effect on the objective, the optimisation
  history, and each run's z against its v_z error.
"""

import json
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from ..output.tables import table
from .robustness_cells import CELL_SUMMARY_HEADERS, cell_summary_rows, study_cells
from .robustness_maps import plot_family_maps
from .robustness_summary import FAMILY_HEADERS, family_rows
from .study_table import read_study_table

TOP_TRIALS = 10
SUMMARY_HEADERS = ("controller", "trial", "train objective", "holdout objective")


def load_study_files(folder: Path) -> tuple[dict, list[dict], list[dict]]:
    """(study.json, trials, table rows) of a study's folder."""
    folder = Path(folder)
    meta = json.loads((folder / "study.json").read_text(encoding="utf-8"))
    trials = json.loads((folder / "trials.json").read_text(encoding="utf-8"))["trials"]
    for trial in trials:
        trial["objective"] = _number(trial, "objective")
        for run in trial["runs"]:
            run["value"] = _number(run, "value")
    return meta, trials, read_study_table(folder)


def _number(record: dict, name: str) -> float:
    """A number of trials.json: inf when infinite.

    Standard JSON writes a non-finite number as null with a ``NAME_status`` saying why
    (``sim.study.trials.json_value``).
    """
    value = record.get(name)
    if value is not None:
        return float(value)
    status = str(record.get(f"{name}_status", "undefined"))
    return math.inf if status.startswith("infinite") else math.nan


def best_trials(trials: list[dict]) -> dict[str, dict]:
    """Each controller's best training trial (the lowest objective, the first of ties)."""
    best: dict[str, dict] = {}
    for trial in trials:
        if trial["set"] != "train":
            continue
        current = best.get(trial["controller"])
        if current is None or _rank(trial["objective"]) < _rank(current["objective"]):
            best[trial["controller"]] = trial
    return best


def summary_rows(trials: list[dict]) -> list[tuple[str, ...]]:
    """Per controller: default and best, their training and holdout objectives."""
    rows = []
    for controller, best in best_trials(trials).items():
        held = {
            t["label"]: t["objective"]
            for t in trials
            if t["set"] == "holdout" and t["controller"] == controller
        }
        default = next(
            t
            for t in trials
            if t["set"] == "train" and t["controller"] == controller and t["label"] == "default"
        )
        rows.append(
            (controller, "default", _fmt(default["objective"]), _fmt(held.get("default", math.nan)))
        )
        if best["label"] != "default":
            name = f"best ({best['label']})"
            rows.append((controller, name, _fmt(best["objective"]), _fmt(held.get(name, math.nan))))
    return rows


def terrain_rows(trials: list[dict], rows: list[dict]) -> list[tuple[str, ...]]:
    """Per controller, terrain set and run: the default's and the best's values."""
    where = {row["key"]: (row["terrain"], row["seed"], row["speed"]) for row in rows}
    found = []
    best = best_trials(trials)
    for terrain_set in ("train", "holdout"):
        for controller, chosen in best.items():
            own = [t for t in trials if t["set"] == terrain_set and t["controller"] == controller]
            default = next((t for t in own if t["label"] == "default"), None)
            top = next(
                (t for t in own if t["label"] in (chosen["label"], f"best ({chosen['label']})")),
                None,
            )
            if default is None:
                continue
            tops = {} if top is None else {_case(where, r["key"]): r["value"] for r in top["runs"]}
            for run in default["runs"]:
                case = _case(where, run["key"])
                found.append(
                    (
                        terrain_set,
                        controller,
                        case,
                        _fmt(run["value"]),
                        _fmt(tops.get(case, math.nan)),
                    )
                )
    return found


def _case(where: dict, key: str) -> str:
    terrain, seed, speed = where.get(key, ("?", 0, math.nan))
    speed_text = "" if speed is None or math.isnan(speed) else f", {speed:g} m/s"
    return f"{terrain} (seed {seed}{speed_text})"


def top_rows(trials: list[dict]) -> list[tuple[str, ...]]:
    """The best training trials, their parameters and objective."""
    train = sorted(
        (t for t in trials if t["set"] == "train"),
        key=lambda t: (_rank(t["objective"]), t["number"]),
    )
    return [
        (
            t["controller"],
            t["label"],
            ", ".join(f"{k.rsplit('.', 1)[-1]}={_value(v)}" for k, v in t["parameters"].items())
            or "(shipped)",
            _fmt(t["objective"]),
        )
        for t in train[:TOP_TRIALS]
    ]


def failure_rows(rows: list[dict]) -> list[tuple[str, ...]]:
    """Every failed run: terrain, controller, seed, error."""
    return [
        (row["terrain"], row["controller"], str(row["seed"]), row["error"])
        for row in rows
        if row["outcome"] == "failed"
    ]


def write_study_report(folder: Path) -> Path:
    """``report.md`` and ``figures/`` in the study's ``folder``."""
    folder = Path(folder)
    meta, trials, rows = load_study_files(folder)
    figures = folder / "figures"
    figures.mkdir(exist_ok=True)
    drawn = [
        _parameter_effects(trials, meta, figures / "parameters.png"),
        _history(trials, meta, figures / "history.png"),
        _z_against_vz(rows, figures / "z_vs_vz.png"),
    ]
    lines = [
        f"# Study `{meta['name']}`",
        "",
        f"{meta['mode']} study; objective: {meta['objective']} (lower is better). "
        f"{meta['runs']} runs: {meta['ran']} run now, {meta['cached']} found done, "
        f"{meta['failed']} failed ({meta['retried']} retried); {meta['executor']}; "
        f"wall time {meta['wall_time']:.1f} s; code version {meta['code_version']}.",
        "",
        "## Best against default",
        "",
        table(summary_rows(trials), SUMMARY_HEADERS),
        "",
        "## Per terrain",
        "",
        table(terrain_rows(trials, rows), ("set", "controller", "run", "default", "best")),
        "",
        f"## The best {TOP_TRIALS} training trials",
        "",
        table(top_rows(trials), ("controller", "trial", "parameters", "objective")),
        "",
    ]
    failures = failure_rows(rows)
    lines += ["## Failed runs", ""]
    lines += (
        [table(failures, ("terrain", "controller", "seed", "error")), ""]
        if failures
        else [
            "None.",
            "",
        ]
    )
    lines += [f"![{path.stem}](figures/{path.name})\n" for path in drawn if path is not None]
    lines += robustness_section(rows, figures)
    report = folder / "report.md"
    report.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return report


def robustness_section(rows: list[dict], figures: Path) -> list[str]:
    """With the baseline among the studied controllers.

    How the runs ended, each cell against the baseline (:mod:`.robustness_cells`), and the maps per
    family.
    """
    if not any(row["controller"] == "baseline" and row["role"] == "studied" for row in rows):
        return []
    studied = [row for row in rows if row["role"] == "studied"]
    cells = study_cells(studied)
    maps = plot_family_maps(cells, figures)
    return [
        "## Robustness: how the runs ended",
        "",
        table(family_rows(studied), FAMILY_HEADERS),
        "",
        "## Robustness: each cell against the baseline",
        "",
        table(cell_summary_rows(cells), CELL_SUMMARY_HEADERS),
        "",
        *(f"![{path.stem}](figures/{path.name})\n" for path in maps),
    ]


def _parameter_effects(trials: list[dict], meta: dict, path: Path) -> Path | None:
    train = [t for t in trials if t["set"] == "train" and t["parameters"]]
    names = list(dict.fromkeys(name for t in train for name in t["parameters"]))
    if not names:
        return None
    figure, axes = plt.subplots(1, len(names), figsize=(3.2 * len(names), 3.0), squeeze=False)
    for axis, name in zip(axes[0], names, strict=True):
        points = [
            (t["parameters"][name], t["objective"])
            for t in train
            if name in t["parameters"] and math.isfinite(t["objective"])
        ]
        labels = [str(value) for value, _ in points]
        numeric = all(isinstance(value, int | float) for value, _ in points)
        axis.scatter(
            [value for value, _ in points] if numeric else labels,
            [objective for _, objective in points],
            s=12,
        )
        for default in (t for t in trials if t["label"] == "default" and t["set"] == "train"):
            if math.isfinite(default["objective"]):
                axis.axhline(default["objective"], color="gray", linestyle="--", linewidth=1)
        axis.set_xlabel(name.rsplit(".", 1)[-1])
    axes[0][0].set_ylabel(meta["objective"])
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)
    return path


def _history(trials: list[dict], meta: dict, path: Path) -> Path:
    train = [t for t in trials if t["set"] == "train" and t["label"] != "default"]
    figure, axis = plt.subplots(figsize=(6.0, 3.0))
    numbers = [t["number"] for t in train if math.isfinite(t["objective"])]
    values = [t["objective"] for t in train if math.isfinite(t["objective"])]
    axis.scatter(numbers, values, s=10, label="trial")
    best, running = [], math.inf
    for value in values:
        running = min(running, value)
        best.append(running)
    axis.step(numbers, best, where="post", color="C1", label="best so far")
    axis.set_xlabel("trial")
    axis.set_ylabel(meta["objective"])
    axis.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)
    return path


def _z_against_vz(rows: list[dict], path: Path) -> Path:
    runs: dict[str, dict[str, float]] = {}
    meta: dict[str, tuple[str, str]] = {}
    for row in rows:
        if row["reference"] == "lowpass" and row["metric"] == "RMSE":
            runs.setdefault(row["key"], {})[row["quantity"]] = row["value"]
            meta[row["key"]] = (row["set"], row["role"])
    figure, axis = plt.subplots(figsize=(5.0, 4.0))
    for (terrain_set, role), colour in {
        ("train", "studied"): "C0",
        ("holdout", "studied"): "C2",
        ("train", "reference"): "gray",
        ("holdout", "reference"): "black",
    }.items():
        points = [v for k, v in runs.items() if meta[k] == (terrain_set, role) and len(v) == 2]
        if points:
            axis.scatter(
                [p["z"] * 1000 for p in points],
                [p["v_z"] for p in points],
                s=10,
                color=colour,
                label=f"{terrain_set}, {role}",
            )
    axis.set_xlabel("z RMSE (lowpass) [mm]")
    axis.set_ylabel("v_z RMSE (lowpass) [m/s]")
    axis.legend(fontsize="small")
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)
    return path


def _rank(value: float) -> float:
    return value if not math.isnan(value) else math.inf


def _fmt(value: float) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    if math.isinf(value):
        return "inf (a run did not complete)"
    return f"{value:.4g}"


def _value(value: object) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)
