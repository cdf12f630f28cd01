"""``wbr study``: a study's trials on the training terrains, its best on the holdout, the table.

1. Train: the ``default`` trial of each controller (its shipped parameters)
   and every trial the search proposes, on ``terrains.train``.
2. Holdout: each controller's default and its best training trial, on
   ``terrains.holdout`` (their runs never seen by the search).
3. Files in the study's folder: ``runs/`` (a log and a result per run, as
   each finishes), ``trials.json``, ``table.parquet`` and ``table.csv`` (a
   row per run and metric), ``study.json`` (what ran, with which code), and
   the report (:mod:`analysis.studies.study_report`).
"""

import platform
import time
from pathlib import Path
from typing import cast

from analysis.studies.study_report import best_trials, write_study_report
from analysis.studies.study_table import write_study_table
from wbr_dyn.control.registry import loaded_plugins

from ..provenance import git_revision, package_versions
from ..scenario import prepare_run
from .executors import DaskExecutor, SerialExecutor, make_executor
from .run_pool import RunPool
from .run_spec import STUDY_PACKAGES, code_version
from .run_task import write_result
from .search import make_search
from .study_file import Study
from .trials import DEFAULT, Trial, json_trial, trial_specs


def check_study(study: Study) -> None:
    """Before any run starts.

    Every controller with the fixed parameters (and the reference), and every varied parameter at
    each of its choices or range ends.
    """
    robot = study.robot.load()
    case = study.train[0]
    checks: list[tuple[str, dict[str, object]]] = [(c, {}) for c in study.controllers]
    for spec in study.parameters:
        if spec.kind == "choices":
            values = spec.choices
        elif spec.kind == "normal":
            values = (spec.mean,)
        else:
            values = (spec.low, spec.high)
        for value in values:
            if spec.integer:
                value = round(cast(float, value))
            checks += [(controller, {spec.name: value}) for controller in study.controllers]
    if study.objective.relative_to:
        checks.append((study.objective.relative_to, {}))
    for controller, parameters in checks:
        run = trial_specs(study, controller, parameters, (case,))[0]
        prepare_run(case.resolve(), controller, run.overrides(), robot)
    if study.mode == "grid":
        for spec in study.parameters:
            spec.grid_values()


def run_study(
    study: Study,
    out: Path,
    scheduler: str | None = None,
    workers: int | None = None,
    show_progress: bool = True,
    executor: "SerialExecutor | DaskExecutor | None" = None,
) -> tuple[Path, dict[str, object]]:
    """Run the study into ``out`` (on ``executor``, default.

    :func:`make_executor`'s for ``scheduler`` and ``workers``, closed at the end); the report's path
    and the counts.
    """
    check_study(study)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    code = code_version()
    meta: dict[str, object] = {
        "name": study.name,
        "study_file": study.path.name,
        "study_text": study.path.read_text(encoding="utf-8"),
        "code_version": code,
        "git_revision": git_revision(),
        "packages": package_versions(STUDY_PACKAGES),
        "python": platform.python_version(),
        "objective": study.objective.label,
        "mode": study.mode,
    }
    plugins = tuple(str(Path(p).resolve()) if p.endswith(".py") else p for p in loaded_plugins())
    executor = executor or make_executor(scheduler, workers)
    meta["executor"] = executor.description
    pool = RunPool(executor, out, code, study.keep_logs, plugins, show_progress)
    try:
        train = _evaluate_train(study, pool, out, executor.workers)
        holdout = _evaluate_holdout(study, pool, train) if study.holdout else []
    finally:
        pool.close()
        executor.close()
    trials = train + holdout
    wall = time.perf_counter() - started
    counts = pool.counts
    meta.update(
        {
            "wall_time": wall,
            "workers": executor.workers,
            "runs": len(pool.results),
            "ran": counts.ran,
            "cached": counts.cached,
            "failed": counts.failed,
            "retried": pool.retried,
            # found done, but their logs were not the ones written: run again, and why
            "corrupt": counts.corrupt,
        }
    )
    records = [trial.record() for trial in trials]
    write_result(out / "trials.json", {"trials": [json_trial(record) for record in records]})
    write_result(out / "study.json", meta)
    write_study_table(out, study.name, list(pool.results.values()), records)
    report = write_study_report(out)
    written = time.perf_counter() - started - wall
    return report, {**meta, "keys_ran": counts.keys_ran, "report_time": written}


def _evaluate_train(study: Study, pool: RunPool, out: Path, workers: int) -> list[Trial]:
    """Defaults and the search's proposals, on the training terrains."""
    per_trial = len(study.train) * len(study.speeds) * len(study.seeds)
    search = make_search(study, out, per_trial, workers)
    trials: list[Trial] = []
    waiting: list[Trial] = []

    def start(label: str, controller: str, parameters: dict[str, object]) -> None:
        trial = Trial(len(trials), label, controller, parameters, "train")
        trial.request(study, pool)
        trials.append(trial)
        waiting.append(trial)

    for controller in study.controllers:
        start(DEFAULT, controller, {})
    told = {DEFAULT}
    for label, parameters in search.told():  # a resumed study's trials: their runs are done
        start(label, study.controllers[0], parameters)
        told.add(label)
    for label, parameters in search.proposals():
        for controller in study.controllers:
            start(label, controller, parameters)
    while waiting:
        for _ in pool.completed():
            if any(trial.ready(pool) for trial in waiting):
                break
        for trial in [trial for trial in waiting if trial.ready(pool)]:
            waiting.remove(trial)
            objective = trial.finish(study.objective, pool)
            if trial.label not in told:
                search.tell(trial.label, objective)
        if not search.finished:
            for label, parameters in search.proposals():
                start(label, study.controllers[0], parameters)
    return trials


def _evaluate_holdout(study: Study, pool: RunPool, train: list[Trial]) -> list[Trial]:
    """Each controller's default and best training trial on the holdout terrains."""
    trials: list[Trial] = []
    best = best_trials([trial.record() for trial in train])
    for controller in study.controllers:
        top = best[controller]
        chosen: list[tuple[str, dict[str, object]]] = [(DEFAULT, {})]
        if top["label"] != DEFAULT:
            chosen.append((f"best ({top['label']})", top["parameters"]))
        for label, parameters in chosen:
            trial = Trial(len(train) + len(trials), label, controller, parameters, "holdout")
            trial.request(study, pool)
            trials.append(trial)
    for _ in pool.completed():
        pass
    for trial in trials:
        trial.finish(study.objective, pool)
    return trials
