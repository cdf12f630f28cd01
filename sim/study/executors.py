"""Where tasks run: Dask (a LocalCluster on this machine's cores, or a scheduler's
cluster by its address), or serially in this process.

Both give the same three calls: :meth:`submit` a task under a tag,
:meth:`next_done` for the next finished one (its tag, its value or the
exception it raised), and :meth:`close`. The LocalCluster's workers are
processes of one thread each (a run's simulator is not shared), and they
end with the driver: a driver killed mid-study leaves no worker behind.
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
        return 1

    def submit(self, tag: str, function: Callable, *args: object) -> None:
        self._queue.append((tag, function, args))

    def running(self) -> int:
        return min(len(self._queue), 1)

    def next_done(self) -> tuple[str, object, BaseException | None]:
        tag, function, args = self._queue.popleft()
        try:
            return tag, function(*args), None
        except Exception as exc:
            return tag, None, exc

    def close(self) -> None:
        self._queue.clear()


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
        self._done = as_completed()
        self._tags: dict[str, str] = {}

    def submit(self, tag: str, function: Callable, *args: object) -> None:
        future = self._client.submit(function, *args, pure=False)
        self._tags[future.key] = tag
        self._done.add(future)

    def running(self) -> int:
        return self._done.count()

    def next_done(self) -> tuple[str, object, BaseException | None]:
        future = next(self._done)
        tag = self._tags.pop(future.key)
        try:
            return tag, future.result(), None
        except Exception as exc:  # the task's own error, or a worker lost (KilledWorker)
            return tag, None, exc
        finally:
            future.release()

    def close(self) -> None:
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()


def make_executor(scheduler: str | None, workers: int | None) -> "SerialExecutor | DaskExecutor":
    """Serial for one local worker (``--workers 1``), Dask otherwise."""
    if scheduler is None and workers == 1:
        return SerialExecutor()
    return DaskExecutor(scheduler, workers)
