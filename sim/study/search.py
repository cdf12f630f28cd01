"""Where a study's trials come from: a grid, random draws, or Optuna's ask and tell.

A :class:`Search` proposes parameter values and is told each trial's
objective. ``grid`` and ``random`` propose everything at once; ``optimize``
asks Optuna for a trial only when one finishes (a few in flight, so the
workers stay busy), and tells it the result on the driver. The sampler's
seed is the search's plus the trials the journal already holds, so a resumed
study draws new values, and the same ones each time it is resumed alike. Optuna's trials
live in a journal file in the study's folder, so a killed driver resumes:
trials it asked for but never told are evaluated again (their finished runs
come from disk) and told.
"""

import itertools
import math
from pathlib import Path

import numpy as np
from typing_extensions import override

from .study_file import Study

OPTUNA_JOURNAL = "optuna.journal"


class Search:
    """Proposals of parameter values, told their objectives."""

    def __init__(self, study: Study) -> None:
        self.study = study

    def proposals(self) -> list[tuple[str, dict[str, object]]]:
        """(label, parameters) available now; empty when none is, for now or for good."""
        raise NotImplementedError

    def tell(self, label: str, objective: float) -> None:
        """The objective of a proposal."""

    def told(self) -> list[tuple[str, dict[str, object]]]:
        """(label, parameters) of the trials an earlier invocation proposed and told."""
        return []

    @property
    def finished(self) -> bool:
        """True when the search will propose nothing more."""
        return True


class GridSearch(Search):
    """Every combination of the parameters' grid values."""

    @override
    def proposals(self) -> list[tuple[str, dict[str, object]]]:
        specs = self.study.parameters
        if not specs:
            return []
        grids = [spec.grid_values() for spec in specs]
        return [
            (f"grid {index}", dict(zip((spec.name for spec in specs), point, strict=True)))
            for index, point in enumerate(itertools.product(*grids))
        ]


class RandomSearch(Search):
    """``search.trials`` independent draws (seeded: the same draws every invocation)."""

    @override
    def proposals(self) -> list[tuple[str, dict[str, object]]]:
        rng = np.random.default_rng(self.study.search.seed)
        return [
            (f"random {index}", {spec.name: spec.sample(rng) for spec in self.study.parameters})
            for index in range(self.study.search.trials)
        ]


class OptunaSearch(Search):
    """Optuna's ask and tell, ``search.trials`` completed trials, a journal file."""

    def __init__(self, study: Study, folder: Path, in_flight: int) -> None:
        import optuna
        from optuna.storages import JournalStorage
        from optuna.storages.journal import JournalFileBackend

        super().__init__(study)
        optuna.logging.set_verbosity(optuna.logging.WARNING)
        samplers = {
            "tpe": optuna.samplers.TPESampler,
            "random": optuna.samplers.RandomSampler,
            "qmc": optuna.samplers.QMCSampler,
        }
        storage = JournalStorage(JournalFileBackend(str(Path(folder) / OPTUNA_JOURNAL)))
        self.optuna = optuna.create_study(
            study_name=study.name, storage=storage, direction="minimize", load_if_exists=True
        )
        # a resumed study's sampler continues from a seed of its own: the search's seed
        # again would draw the first trials' values again
        known = len(self.optuna.get_trials(deepcopy=False))
        self.optuna.sampler = samplers[study.search.sampler](seed=study.search.seed + known)
        self.in_flight = in_flight
        self._asked: dict[str, int] = {}
        trials = self.optuna.get_trials(deepcopy=False)
        running, complete = optuna.trial.TrialState.RUNNING, optuna.trial.TrialState.COMPLETE
        self._stale = [trial for trial in trials if trial.state == running]
        self._told = [
            (f"optuna {trial.number}", dict(trial.params))
            for trial in trials
            if trial.state == complete
        ]

    @override
    def told(self) -> list[tuple[str, dict[str, object]]]:
        return list(self._told)

    def _complete(self) -> int:
        import optuna

        states = (optuna.trial.TrialState.COMPLETE,)
        return len(self.optuna.get_trials(deepcopy=False, states=states))

    @override
    def proposals(self) -> list[tuple[str, dict[str, object]]]:
        found = []
        while self._stale:  # asked by a driver that was killed before it told
            trial = self._stale.pop(0)
            label = f"optuna {trial.number}"
            self._asked[label] = trial.number
            found.append((label, dict(trial.params)))
        wanted = self.study.search.trials - self._complete() - len(self._asked)
        for _ in range(max(0, min(wanted, self.in_flight - len(self._asked)))):
            asked = self.optuna.ask()
            values = {spec.name: spec.suggest(asked) for spec in self.study.parameters}
            label = f"optuna {asked.number}"
            self._asked[label] = asked.number
            found.append((label, values))
        return found

    @override
    def tell(self, label: str, objective: float) -> None:
        number = self._asked.pop(label)
        self.optuna.tell(number, objective if not math.isnan(objective) else math.inf)

    @property
    @override
    def finished(self) -> bool:
        return not self._asked and self._complete() >= self.study.search.trials


def make_search(study: Study, folder: Path, runs_per_trial: int, workers: int) -> Search:
    """The study's search; ``optimize`` keeps enough trials in flight for the workers."""
    if study.mode == "grid":
        return GridSearch(study)
    if study.mode == "random":
        return RandomSearch(study)
    in_flight = math.ceil(workers / max(runs_per_trial, 1)) + 1
    return OptunaSearch(study, folder, in_flight)
