"""Where chunks run: in this process, or as tasks on a Dask cluster.

Both give ``map_unordered(fn, items)``, an iterator over ``fn(item)`` in the
order they finish; the sweep code uses only that, so it does not know whether
the cluster is local (``--workers N``: a ``LocalCluster`` of N processes) or
remote (``--scheduler tcp://HOST:8786``).
"""

from __future__ import annotations

import contextlib
import numbers
import os
import signal
from collections.abc import Callable, Iterable, Iterator
from typing import Any

from auvtrack.errors import ConfigError
from auvtrack.simulation import interrupts

__all__ = ["InProcess", "DaskExecutor", "executor_for", "MAX_WORKERS_PER_CORE"]

#: Seconds between two looks at a pending signal while the chunks run on a cluster.
POLL_S = 0.2
#: ``--workers`` may start at most this many local processes per core (each one a Python with NumPy and the kernel).
MAX_WORKERS_PER_CORE = 4


class InProcess:
    """Run each item here, one after the other (a compiled kernel's runs on every core: ``threads`` None)."""

    workers = 1
    threads: int | None = None

    def map_unordered(self, fn: Callable[[Any], Any], items: Iterable[Any]) -> Iterator[Any]:
        for item in items:
            yield fn(item)

    def close(self) -> None:
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class DaskExecutor:
    """Items as tasks of a ``dask.distributed`` client.

    Parameters
    ----------
    client : distributed.Client
    cluster : optional
        A cluster this executor started and closes (``LocalCluster``).
    """

    #: Kernel threads in a task: one, as each worker is a single-threaded process.
    threads: int | None = 1

    def __init__(self, client, cluster=None):
        self.client = client
        self.cluster = cluster
        #: Tasks were left running (Ctrl-C, SIGTERM): a local cluster's workers are stopped at once on closing.
        self.abandoned = False

    @classmethod
    def local(cls, workers: int) -> DaskExecutor:
        """Start a ``LocalCluster`` of ``workers`` processes with one thread each."""
        from distributed import Client, LocalCluster

        try:
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
        except (OSError, RuntimeError, TimeoutError) as exc:
            raise ConfigError("--workers", f"could not start a local Dask cluster of {workers} processes: "
                              f"{str(exc).strip() or type(exc).__name__}") from None
        return cls(Client(cluster), cluster)

    @classmethod
    def connect(cls, address: str, timeout: float = 10.0) -> DaskExecutor:
        """Use the running scheduler at ``address`` (``tcp://HOST:8786``)."""
        from distributed import Client

        try:
            client = Client(address, timeout=timeout)
        except ValueError as exc:  # distributed's parse of the address
            raise ConfigError("--scheduler", f"not a scheduler address ({exc}): expected tcp://HOST:PORT") from None
        except (OSError, TimeoutError) as exc:
            raise ConfigError("--scheduler", f"cannot reach the Dask scheduler at {address}: {exc}") from None
        return cls(client)

    @property
    def workers(self) -> int:
        return max(1, len(self.client.scheduler_info().get("workers", {})))

    def map_unordered(self, fn: Callable[[Any], Any], items: Iterable[Any]) -> Iterator[Any]:
        """Submit every item; yield results as they finish, acting on Ctrl-C or SIGTERM within :data:`POLL_S`."""
        from distributed import wait

        futures = self.client.map(fn, list(items), pure=False)
        waiting = set(futures)
        try:
            while waiting:
                interrupts.checkpoint()
                try:
                    finished, _ = wait(list(waiting), timeout=POLL_S, return_when="FIRST_COMPLETED")
                except TimeoutError:
                    continue
                for future in finished:
                    waiting.discard(future)
                    yield future.result()
        finally:
            self.client.cancel(futures)
            self.abandoned = self.abandoned or bool(waiting)

    def close(self) -> None:
        """Close the client, and the local cluster this executor started.

        When tasks were abandoned, the cluster's worker processes (started
        here) are killed first: a running task cannot be cancelled, and the
        nanny would otherwise wait seconds for it before killing its process.
        """
        if self.cluster is not None and self.abandoned:
            for nanny in list(getattr(self.cluster, "workers", {}).values()):
                pid = getattr(getattr(getattr(nanny, "process", None), "process", None), "pid", None)
                if isinstance(pid, int) and pid > 0:
                    with contextlib.suppress(OSError):
                        os.kill(pid, signal.SIGKILL)
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def executor_for(workers: int | None = None, scheduler: str | None = None):
    """The executor for ``--workers N`` / ``--scheduler ADDRESS``, in-process when neither is given."""
    if workers is not None and scheduler is not None:
        raise ConfigError("workers", "give workers (--workers) or scheduler (--scheduler), not both")
    if workers is not None and (not isinstance(workers, numbers.Integral) or isinstance(workers, bool)):
        raise ConfigError("workers", f"must be a whole number >= 1 (local processes), got {workers!r}")
    workers = None if workers is None else int(workers)
    if scheduler is not None and (not isinstance(scheduler, str) or not scheduler.strip()):
        raise ConfigError("scheduler", f"must be a scheduler address such as 'tcp://HOST:8786', got {scheduler!r}")
    if scheduler is not None:
        return DaskExecutor.connect(scheduler)
    if workers is not None:
        if workers < 1:
            raise ConfigError("workers", f"must be a whole number >= 1 (local processes), got {workers!r}")
        cap = MAX_WORKERS_PER_CORE * (os.cpu_count() or 1)
        if workers > cap:
            raise ConfigError("--workers", f"{workers} local processes on {os.cpu_count()} cores: at most {cap} "
                              f"({MAX_WORKERS_PER_CORE} per core); for more, use a cluster (--scheduler)")
        return DaskExecutor.local(workers)
    return InProcess()
