"""Where points run: a local process pool (the default: all cores, nothing to set up) or a Dask
cluster (``dask.distributed``: a scheduler address or a ``Client``; raildyn installed on the
workers, the output folder visible to them at the same path).

Both give the runner the same few operations: how many points can run at once (`capacity`),
`submit`, `wait` for the first to finish, `cancel`, and `lost`: whether a finished future means
that its worker died (the point then runs again elsewhere).

The local pool uses the ``spawn`` start method: each worker is a fresh interpreter, so the C++
extension is never forked mid-run. When a worker process dies, ``concurrent.futures`` marks
the pool broken and fails every point in flight on it; the runner puts those points back in the
queue and :meth:`LocalExecutor.restart` starts a fresh pool. On Dask the scheduler itself moves
the tasks of a lost worker to another one (up to ``distributed.scheduler.allowed-failures``
times, then ``KilledWorker``).
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os

from raildyn.errors import ModelError
from raildyn.sweep.worker import ignore_interrupts


def available_cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


class LocalExecutor:
    """A pool of `workers` processes (default: every core this process may use)."""

    kind = "local"

    def __init__(self, workers: int | None = None):
        if workers is not None and not (1 <= int(workers) <= 1024):
            raise ModelError(f"sweep: field 'workers' = {workers!r}: expected 1 to 1024 processes")
        self.workers = int(workers) if workers is not None else available_cores()
        self._pool = self._new_pool()

    def _new_pool(self) -> cf.ProcessPoolExecutor:
        return cf.ProcessPoolExecutor(max_workers=self.workers, mp_context=multiprocessing.get_context("spawn"),
                                      initializer=ignore_interrupts)

    def describe(self) -> str:
        return f"{self.workers} local worker process{'es' if self.workers != 1 else ''}"

    def capacity(self) -> int:
        return self.workers

    def submit(self, fn, *args, name: str = ""):
        return self._pool.submit(fn, *args)

    def wait(self, futures, timeout: float) -> set:
        done, _ = cf.wait(list(futures), timeout=timeout, return_when=cf.FIRST_COMPLETED)
        return set(done)

    @staticmethod
    def lost(future) -> bool:
        from concurrent.futures.process import BrokenProcessPool

        return isinstance(future.exception(), BrokenProcessPool)

    @staticmethod
    def release(future) -> None:
        """Nothing to release: a local future holds its result in this process."""

    def restart(self) -> None:
        """A fresh pool after a worker died (the broken one has ended its processes)."""
        self._pool.shutdown(wait=False, cancel_futures=True)
        self._pool = self._new_pool()

    def cancel(self, futures) -> None:
        """Stops the points in flight: queued ones are dropped, running ones are ended with
        their worker processes (their temporary files stay until the next run removes them)."""
        for f in futures:
            f.cancel()
        processes = list(getattr(self._pool, "_processes", {}).values())  # the pool offers no public handle
        for p in processes:
            p.terminate()
        self._pool.shutdown(wait=True, cancel_futures=True)
        self._pool = self._new_pool()

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)


class DaskExecutor:
    """Points as tasks of a Dask cluster: `client` (a ``distributed.Client``) or a new client of
    the scheduler at `address` (``tcp://host:port``), closed again at the end."""

    kind = "dask"

    def __init__(self, address: str | None = None, client=None, timeout: float = 30.0):
        try:
            from distributed import Client
        except ImportError:
            raise ModelError("sweep: a Dask scheduler was given, but dask.distributed is not installed: expected "
                             "'pip install \"dask[distributed]\"'") from None
        if client is None:
            try:
                client = Client(address, timeout=timeout)
            except (OSError, TimeoutError) as err:
                raise ModelError(f"sweep: field 'scheduler' = {address!r}: cannot connect ({err}): expected the "
                                 "address of a running Dask scheduler, e.g. tcp://127.0.0.1:8786") from None
            self._own = True
        else:
            self._own = False
        self.client = client

    def describe(self) -> str:
        threads = self.client.nthreads()
        return (f"Dask cluster at {self.client.scheduler.address}: {len(threads)} workers, "
                f"{sum(threads.values())} threads")

    def capacity(self) -> int:
        return max(1, sum(self.client.nthreads().values()))

    def submit(self, fn, *args, name: str = ""):
        return self.client.submit(fn, *args, key=name or None, pure=False)

    def wait(self, futures, timeout: float) -> set:
        from distributed import wait

        futures = list(futures)
        try:
            done, _ = wait(futures, timeout=timeout, return_when="FIRST_COMPLETED")
        except TimeoutError:
            return set()
        return set(done)

    @staticmethod
    def release(future) -> None:
        """Lets the cluster forget a finished point's result: a future the client still holds makes
        the scheduler run its task again when the worker that keeps the result dies."""
        future.release()

    @staticmethod
    def lost(future) -> bool:
        from distributed.scheduler import KilledWorker

        return future.status == "error" and isinstance(future.exception(), KilledWorker)

    def cancel(self, futures) -> None:
        """Cancels the points in flight (a task already running on a worker finishes there; its
        result is written but not waited for)."""
        futures = list(futures)
        if futures:
            self.client.cancel(futures)

    def close(self) -> None:
        if self._own:
            self.client.close()


def make_executor(workers: int | None = None, scheduler: str | None = None, client=None):
    """A DaskExecutor when a scheduler address or a client is given, else a LocalExecutor."""
    if client is not None or scheduler is not None:
        if workers is not None:
            raise ModelError("sweep: field 'workers' is for the local pool: expected no 'workers' with a Dask "
                             "scheduler (the cluster has its own)")
        return DaskExecutor(scheduler, client)
    return LocalExecutor(workers)
