"""A study's tidy table: a row per run and metric, a column per varied parameter.

Written as ``table.parquet`` (pyarrow) and ``table.csv`` beside it. Columns:
``study``, ``key`` (the run's hash), ``set`` (train or holdout), ``role``
(``studied``, or ``reference`` for the objective's reference runs),
``terrain``, ``controller``, ``seed``, ``speed`` [m/s] (NaN: the scenario's
default), ``outcome`` (ok or failed), ``status`` (completed, fell, ...),
``error``, ``quantity``, ``metric``, ``reference``, ``unit``, ``value``, and
one column per varied parameter by its dotted name (empty where a run keeps
the controller's default). A failed run has one row, with no metric, so
that it stays in the table.
"""

import math
from pathlib import Path

import pyarrow as pa
import pyarrow.csv
import pyarrow.parquet

TABLE = "table.parquet"
TABLE_CSV = "table.csv"


def study_rows(study: str, results: list[dict], trials: list[object]) -> list[dict[str, object]]:
    """The table's rows (see the module doc)."""
    roles: dict[str, tuple[str, str]] = {}
    names: dict[str, None] = {}
    for trial in trials:
        record = trial.record() if hasattr(trial, "record") else trial
        for run in record["runs"]:
            roles.setdefault(run["key"], (record["set"], "studied"))
            if run["reference"] is not None:
                roles.setdefault(run["reference"], (record["set"], "reference"))
        names.update(dict.fromkeys(record["parameters"]))
    rows = []
    for result in results:
        terrain_set, role = roles.get(result["key"], ("", ""))
        common = {
            "study": study,
            "key": result["key"],
            "set": terrain_set,
            "role": role,
            "terrain": result["terrain"],
            "controller": result["controller"],
            "seed": int(result["seed"]),
            "speed": math.nan if result["speed"] is None else float(result["speed"]),
            "outcome": result["outcome"],
            "status": result["status"],
            "error": result["error"],
        }
        parameters = {name: result["parameters"].get(name) for name in names}
        metric_rows = result["rows"] or [
            {"quantity": "", "metric": "", "reference": "", "unit": "", "value": math.nan}
        ]
        for row in metric_rows:
            rows.append({**common, **row, "value": float(row["value"]), **parameters})
    return rows


def write_study_table(folder: Path, study: str, results: list[dict], trials: list[dict]) -> Path:
    """``table.parquet`` and ``table.csv`` in ``folder``; the Parquet file's path."""
    rows = study_rows(study, results, trials)
    table = pa.Table.from_pylist(rows) if rows else pa.table({})
    path = Path(folder) / TABLE
    pyarrow.parquet.write_table(table, path)
    pyarrow.csv.write_csv(table, Path(folder) / TABLE_CSV)
    return path


def read_study_table(folder: Path) -> list[dict[str, object]]:
    """The rows of ``folder``'s table."""
    return pyarrow.parquet.read_table(Path(folder) / TABLE).to_pylist()
