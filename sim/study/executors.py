"""Where tasks run.

Dask (a LocalCluster on this machine's cores, or a scheduler's cluster by its address), or serially
in this process.

Both give the same three calls: :meth:`submit` a task under a tag,
:meth:`next_done` for the next finished one (its tag, its value or the
exception it raised), and :meth:`close`; :class:`Retrying` wraps either so
that a task that raises is tried once more. The LocalCluster's workers are
processes of one thread each (a run's simulator is not shared), and they
end with the driver: a driver killed mid-study leaves no worker behind.
Each worker imports what a run needs as the executor starts
(:func:`warm_up`), a cost of the cluster's start, not of its first run.
"""

import logging
import os
from collections import deque
from collections.abc import Callable

from wbr_dyn.exceptions import ParameterError


class SerialExecutor:
    """Each task in this process, one after the other, when its result is asked for."""

    description = "serial (this process)"

    def __init__(self) -> None:
        self._queue: deque[tuple[str, Callable, tuple]] = deque()

    @property
    def workers(self) -> int:
        """How many tasks run at once."""
        return 1

    def submit(self, tag: str, function: Callable, *args: object) -> None:
        """Queue ``function(*args)`` under ``tag``."""
        self._queue.append((tag, function, args))

    def next_done(self) -> tuple[str, object, BaseException | None]:
        """(tag, result, error) of a task that has finished: its result, or what it raised."""
        tag, function, args = self._queue.popleft()
        try:
            return tag, function(*args), None
        except Exception as exc:
            return tag, None, exc

    def close(self) -> None:
        """Drop the tasks not run and release the workers."""
        self._queue.clear()


def warm_up() -> None:
    """On each worker as the executor starts.

    Import what a run's task needs (the runner, the engines, the metrics), once per worker rather
    than in its first run.
    """
    import sim.runner  # noqa: F401


class DaskExecutor:
    """Tasks on a Dask cluster: ``scheduler`` by address, or a LocalCluster of ``workers``."""

    def __init__(self, scheduler: str | None = None, workers: int | None = None) -> None:
        from distributed import Client, LocalCluster, as_completed

        self._cluster = None
        try:
            if scheduler:
                self._client = Client(scheduler, timeout="10s")
                found = self._client.scheduler_info(n_workers=-1).get("workers", {})
                self.workers = max(1, len(found))
                self.description = f"Dask scheduler {scheduler}, {len(found)} workers"
            else:
                count = workers or os.cpu_count() or 1
                self._cluster = LocalCluster(
                    n_workers=count,
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=":0",
                    silence_logs=logging.CRITICAL,
                )
                self._client = Client(self._cluster)
                self.workers = count
                self.description = f"Dask LocalCluster, {count} workers"
        except OSError as exc:
            raise ParameterError(
                f"cannot reach the Dask scheduler {scheduler!r}: {exc}; start one with "
                "`dask scheduler` or leave --scheduler out for a LocalCluster"
            ) from None
        self._client.run(warm_up)
        self._done = as_completed()
        self._tags: dict[object, str] = {}

    def submit(self, tag: str, function: Callable, *args: object) -> None:
        """Queue ``function(*args)`` under ``tag``."""
        future = self._client.submit(function, *args, pure=False)
        self._tags[future.key] = tag
        self._done.add(future)

    def next_done(self) -> tuple[str, object, BaseException | None]:
        """(tag, result, error) of a task that has finished: its result, or what it raised."""
        future = next(self._done)
        tag = self._tags.pop(future.key)
        try:
            return tag, future.result(), None
        except Exception as exc:  # the task's own error, or a worker lost (KilledWorker)
            return tag, None, exc
        finally:
            future.release()

    def close(self) -> None:
        """Drop the tasks not run and release the workers."""
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()


ATTEMPTS = 2  # a task's first try and its one retry


class Retrying:
    """An executor whose tasks are each submitted once more when they raise.

    Or when their worker dies; :meth:`next_done` gives a task's second error as its result.
    """

    def __init__(self, executor: "SerialExecutor | DaskExecutor") -> None:
        self.executor = executor
        self.workers = executor.workers
        self.description = executor.description
        self.retried = 0
        self._tasks: dict[str, tuple[Callable, tuple]] = {}
        self._attempts: dict[str, int] = {}

    def submit(self, tag: str, function: Callable, *args: object) -> None:
        """Queue ``function(*args)`` under ``tag``."""
        self._tasks[tag] = (function, args)
        self._attempts[tag] = 1
        self.executor.submit(tag, function, *args)

    def next_done(self) -> tuple[str, object, BaseException | None]:
        """(tag, result, error) of a task that has finished: its result, or what it raised."""
        while True:
            tag, value, error = self.executor.next_done()
            if error is not None and self._attempts[tag] < ATTEMPTS:
                self._attempts[tag] += 1
                self.retried += 1
                function, args = self._tasks[tag]
                self.executor.submit(tag, function, *args)
                continue
            del self._tasks[tag], self._attempts[tag]
            return tag, value, error

    def close(self) -> None:
        """Drop the tasks not run and release the workers."""
        self.executor.close()


def map_tasks(executor: Retrying, function: Callable, tasks: list[tuple]) -> list:
    """``function(*task)`` for each task on ``executor``, side by side.

    The values in the tasks' order; a task's second error is raised once every task has ended.
    """
    for index, task in enumerate(tasks):
        executor.submit(f"map {index}", function, *task)
    values, errors = {}, []
    for _ in tasks:
        tag, value, error = executor.next_done()
        values[tag] = value
        if error is not None:
            errors.append(error)
    if errors:
        raise errors[0]
    return [values[f"map {index}"] for index in range(len(tasks))]


def make_executor(scheduler: str | None, workers: int | None) -> "SerialExecutor | DaskExecutor":
    """Serial for one local worker (``--workers 1``), Dask otherwise."""
    if scheduler is None and workers == 1:
        return SerialExecutor()
    return DaskExecutor(scheduler, workers)
