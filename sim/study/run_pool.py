"""The runs of a study on an executor: each once, none lost, every failure recorded.

A run asked for is skipped when its result file says it finished (a run of an
earlier, perhaps killed, invocation), joined when it is already in flight
(trials share their reference runs), and submitted otherwise. A run that
raises, or whose worker dies, is submitted once more; if it fails again its
result file records ``outcome = "failed"`` and the error, and the study
goes on. Failed runs are tried again by the next invocation.
"""

import time
import traceback
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from tqdm import tqdm

from .executors import ATTEMPTS, Retrying
from .run_spec import RunSpec
from .run_task import RUNS, execute_run, log_problem, read_result, spec_record, write_result

if TYPE_CHECKING:
    from .executors import DaskExecutor, SerialExecutor


@dataclass
class PoolCounts:
    """What the pool has done so far."""

    cached: int = 0  # found finished on disk
    ran: int = 0  # finished by this invocation
    failed: int = 0  # failed twice
    # found finished on disk but with a log that is not the one written: run again
    corrupt: list[str] = field(default_factory=list)
    keys_ran: list[str] = field(default_factory=list)


class RunPool:
    """Runs keyed by hash, on an executor, results in ``folder/runs``."""

    def __init__(
        self,
        executor: "SerialExecutor | DaskExecutor",
        folder: Path,
        code: str,
        keep_logs: bool = True,
        plugins: tuple[str, ...] = (),
        show_progress: bool = True,
    ) -> None:
        self.executor = Retrying(executor)
        self.folder = Path(folder)
        (self.folder / RUNS).mkdir(parents=True, exist_ok=True)
        self.code = code
        self.keep_logs = keep_logs
        self.plugins = plugins
        self.counts = PoolCounts()
        self.results: dict[str, dict] = {}
        self._flight: dict[str, RunSpec] = {}
        self._ready: list[str] = []
        self._bar = tqdm(total=0, desc="runs", unit="run", disable=not show_progress)
        self.started = time.perf_counter()

    def request(self, spec: RunSpec) -> str:
        """The run's key; its result comes from disk, a run in flight, or a new task."""
        key = spec.key(self.code)
        if key in self.results or key in self._flight:
            return key
        stored = read_result(self.folder / RUNS / f"{key}.json")
        if stored is not None and stored.get("outcome") == "ok":
            problem = log_problem(self.folder, stored)
            if not problem:
                self.results[key] = stored
                self.counts.cached += 1
                self._ready.append(key)
                return key
            self.counts.corrupt.append(f"{key}: {problem}")
        self._flight[key] = spec
        folder = str(self.folder)
        self.executor.submit(key, execute_run, spec, key, folder, self.keep_logs, self.plugins)
        self._bar.total += 1
        self._bar.refresh()
        return key

    @property
    def retried(self) -> int:
        """Runs submitted a second time."""
        return self.executor.retried

    @property
    def pending(self) -> int:
        """Runs submitted and not finished."""
        return len(self._flight)

    def completed(self) -> Iterator[str]:
        """Keys as their results arrive (those found on disk first), until none is in flight."""
        while self._ready or self._flight:
            if self._ready:
                yield self._ready.pop(0)
                continue
            key, value, error = self.executor.next_done()
            spec = self._flight[key]
            if error is None:
                self.results[key] = value  # type: ignore[assignment]
                self.counts.ran += 1
                self.counts.keys_ran.append(key)
            else:
                self.results[key] = self._failure(key, spec, error)
                self.counts.failed += 1
            del self._flight[key]
            self._bar.update()
            self._bar.set_postfix(
                failed=self.counts.failed, running=min(self.pending, self.executor.workers)
            )
            yield key

    def _failure(self, key: str, spec: RunSpec, error: BaseException) -> dict:
        text = "".join(traceback.format_exception_only(type(error), error)).strip()
        result = {
            "key": key,
            **spec_record(spec),
            "outcome": "failed",
            "status": "failed",
            "error": text,
            "log": "",
            "rows": [],
            "attempts": ATTEMPTS,
        }
        write_result(self.folder / RUNS / f"{key}.json", result)
        return result

    def close(self) -> None:
        """Close the progress bar."""
        self._bar.close()
