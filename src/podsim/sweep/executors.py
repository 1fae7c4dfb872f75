"""Where a sweep's points are computed: a local process pool or a Dask cluster.

Both executors take the point function and blocks of points and yield each block's results as
it completes. Every block is computed by :func:`compute_block` in a worker process with one
BLAS thread, so the results do not depend on the executor or the number of workers.

A point whose function raises is a failed point (its exception's type and message); the rest
of its block goes on. A worker process that dies (``os._exit``, a signal, a crash in compiled
code) is handled the same way by both executors: every block that was in flight when it died
is run again alone; a block that kills its worker again is run point by point, each alone, and
a point that kills its worker is recorded failed ("the worker process died while computing this
point (...)"). Every other point is computed normally.

- :class:`LocalExecutor`: a ``concurrent.futures`` process pool ("spawn" context: fresh
  interpreters, whatever threads the parent runs). A dead worker breaks the pool: the pool is
  started again and the blocks in flight are isolated as above.
- :class:`DaskExecutor`: ``distributed``; its scheduler runs a task again on another worker
  when a worker dies, until ``distributed.scheduler.allowed-failures`` deaths, then reports
  ``KilledWorker``: the block is isolated as above. A cluster of its own (no address) allows
  :data:`ALLOWED_FAILURES` deaths per task, so a point that kills every worker it meets is
  found after a few seconds instead of minutes.
"""

from __future__ import annotations

import abc
import math
import os
import signal
import time
from collections import deque
from collections.abc import Callable, Iterable, Iterator, Mapping
from typing import Any, Generic, TypeVar

import numpy as np

from podsim.core.errors import ArgumentError, MissingDependency, Problem
from podsim.sweep.store import PointResult

#: A point function: one point's parameters (P,) -> its measures by name.
PointFunction = Callable[[np.ndarray], Mapping[str, Any]]

K = TypeVar("K")

#: Worker deaths a task may cause on a Dask cluster this executor starts before it counts as
#: killing workers (the scheduler's retry on another worker covers a worker lost by chance).
ALLOWED_FAILURES = 1

#: The thread-count variables of the BLAS and OpenMP libraries a worker may load later.
_THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                     "BLIS_NUM_THREADS", "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")

DIED = "the worker process died while computing this point"


def _values(found: object) -> dict[str, np.ndarray]:
    """The point function's return as float64 arrays by name (raises TypeError/ValueError
    saying what is wrong)."""
    if not isinstance(found, Mapping):
        raise TypeError(f"the point function returned {type(found).__name__}, not a mapping "
                        "of measure names to numbers")
    out = {}
    for name, value in found.items():
        if not isinstance(name, str):
            raise TypeError(f"the point function returned the key {name!r}, not a measure name")
        try:
            out[name] = np.array(value, dtype=np.float64)
        except (TypeError, ValueError):
            shown = repr(value)
            shown = shown if len(shown) <= 80 else shown[:77] + "..."
            raise TypeError(f"the point function returned {name!r} = {shown}, which is not a "
                            "number or an array of numbers") from None
    return out


def compute_block(func: PointFunction, X: np.ndarray) -> list[PointResult]:
    """Compute the points of one block, one after the other, with one BLAS thread.

    Parameters
    ----------
    func : callable
        The point function (``func(x) -> {measure: value}``).
    X : ndarray, shape (n, P)
        The block's points.

    Returns
    -------
    list of PointResult
        One per row: its values and compute time, or ``"<ExceptionType>: message"``.
    """
    from threadpoolctl import threadpool_limits

    out = []
    with threadpool_limits(limits=1):
        for row in np.asarray(X, dtype=np.float64):
            t0 = time.perf_counter()
            try:
                values = _values(func(row.copy()))
            except Exception as exc:
                out.append(PointResult.failed(f"{type(exc).__name__}: {exc}",
                                              time.perf_counter() - t0))
            else:
                out.append(PointResult.done(values, time.perf_counter() - t0))
    return out


def _start_worker() -> None:
    """A local worker: one thread in every BLAS (those loaded now and those loaded later),
    and Ctrl-C left to the parent, which stops the workers itself."""
    from threadpoolctl import threadpool_limits

    for name in _THREAD_VARIABLES:
        os.environ[name] = "1"
    threadpool_limits(limits=1)
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _check_workers(workers: object) -> int:
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ArgumentError(Problem("workers", workers, "must be a whole number >= 1"))
    return workers


class Executor(abc.ABC, Generic[K]):
    """What both executors share: a context manager that starts and stops the workers, and
    :meth:`map_blocks`, which keeps blocks in flight and isolates a worker's death.

    Subclasses provide the abstract ``_start``, ``_stop``, ``_submit``, ``_wait`` and
    ``_outcome``."""

    name = ""

    def __init__(self, workers: int) -> None:
        self.workers = _check_workers(workers)
        self.open = False

    # What each executor provides.
    @abc.abstractmethod
    def _start(self) -> None:
        """Start the workers."""

    @abc.abstractmethod
    def _stop(self, abort: bool) -> None:
        """Stop the workers; ``abort``: without waiting for the blocks in flight."""

    @abc.abstractmethod
    def _submit(self, func: PointFunction, X: np.ndarray) -> Any:
        """A future of ``func`` run on the block ``X`` in a worker."""

    @abc.abstractmethod
    def _wait(self, futures: list[Any]) -> list[Any]:
        """The futures of ``futures`` that are done (at least one)."""

    @abc.abstractmethod
    def _outcome(self, future: Any) -> tuple[list[PointResult] | None, BaseException | None]:
        """(results, None), or (None, why) when a worker died running it; other errors
        raise."""

    def _after_death(self) -> None:
        """Make the executor usable again after a worker died."""

    def _in_flight(self) -> int:
        return 2 * self.workers

    def describe(self) -> dict[str, Any]:
        """What the run record says about this executor."""
        return {"executor": self.name, "workers": self.workers}

    def __enter__(self) -> Executor[K]:
        if not self.open:
            self._start()
            self.open = True
        return self

    def __exit__(self, kind: type[BaseException] | None, *rest: object) -> None:
        self.close(abort=kind is not None)

    def close(self, abort: bool = False) -> None:
        """Stop the workers this executor started; ``abort`` stops them mid-block."""
        if self.open:
            self.open = False
            self._stop(abort)

    def map_blocks(self, func: PointFunction,
                   blocks: Iterable[tuple[K, np.ndarray]]) -> Iterator[tuple[K, list[PointResult]]]:
        """Compute ``blocks`` and yield ``(key, results)`` as each completes (in any order).

        Parameters
        ----------
        func : callable
            A picklable point function (module level, or a functools.partial of one).
        blocks : iterable of (key, ndarray (n, P))
            The blocks; ``key`` comes back with the block's results.

        Yields
        ------
        (key, list of PointResult)
            One result per row of the block, in its order.
        """
        if not self.open:
            raise RuntimeError("use the executor in a with statement")
        source = iter(blocks)
        flight: dict[Any, tuple[K, np.ndarray]] = {}
        suspects: deque[tuple[K, np.ndarray]] = deque()
        exhausted = False
        while True:
            if suspects and not flight:
                key, X = suspects.popleft()
                yield key, self._isolated(func, X)
                continue
            while not suspects and not exhausted and len(flight) < self._in_flight():
                item = next(source, None)
                if item is None:
                    exhausted = True
                else:
                    flight[self._submit(func, item[1])] = item
            if not flight:
                if exhausted and not suspects:
                    return
                continue
            died = False
            for future in self._wait(list(flight)):
                key, X = flight.pop(future)
                results, _ = self._outcome(future)
                if results is None:
                    suspects.append((key, X))
                    died = True
                else:
                    yield key, results
            if died:
                self._after_death()

    def _alone(self, func: PointFunction, X: np.ndarray
               ) -> tuple[list[PointResult] | None, BaseException | None]:
        future = self._submit(func, X)
        self._wait([future])
        results, death = self._outcome(future)
        if results is None:
            self._after_death()
        return results, death

    def _isolated(self, func: PointFunction, X: np.ndarray) -> list[PointResult]:
        """A block that was in flight when a worker died: alone, then point by point."""
        results, _ = self._alone(func, X)
        if results is not None:
            return results
        out = []
        for i in range(X.shape[0]):
            one, death = self._alone(func, X[i:i + 1])
            if one is None:
                out.append(PointResult.failed(f"{DIED} ({type(death).__name__}: {death})",
                                              math.nan))
            else:
                out.extend(one)
        return out


class LocalExecutor(Executor[K]):
    """The points in a pool of local worker processes.

    Parameters
    ----------
    workers : int
        Worker processes (>= 1; one still computes in a worker, so that the results are those
        of any other executor).
    """

    name = "local"

    def __init__(self, workers: int = 2) -> None:
        super().__init__(workers)
        self._pool: Any = None

    def _new_pool(self) -> Any:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        return ProcessPoolExecutor(self.workers, multiprocessing.get_context("spawn"),
                                   initializer=_start_worker)

    def _start(self) -> None:
        self._pool = self._new_pool()

    def _stop(self, abort: bool) -> None:
        pool, self._pool = self._pool, None
        if abort:
            # Stop the blocks being computed now rather than wait for them: their results
            # would not be written. (ProcessPoolExecutor has no public way before 3.14.)
            terminate = getattr(pool, "terminate_workers", None)
            if terminate is not None:  # pragma: no cover - Python >= 3.14
                terminate()
            else:
                for process in list(getattr(pool, "_processes", {}).values()):
                    process.terminate()
        pool.shutdown(wait=True, cancel_futures=True)

    def _submit(self, func: PointFunction, X: np.ndarray) -> Any:
        return self._pool.submit(compute_block, func, X)

    def _wait(self, futures: list[Any]) -> list[Any]:
        from concurrent.futures import FIRST_COMPLETED, wait

        return list(wait(futures, return_when=FIRST_COMPLETED).done)

    def _outcome(self, future: Any) -> tuple[list[PointResult] | None, BaseException | None]:
        from concurrent.futures.process import BrokenProcessPool

        error = future.exception()
        if error is None:
            return future.result(), None
        if isinstance(error, BrokenProcessPool):
            return None, error
        raise error

    def _after_death(self) -> None:
        # A broken pool takes no more work: a fresh one (its dead worker already reaped).
        self._pool.shutdown(wait=True, cancel_futures=True)
        self._pool = self._new_pool()


class DaskExecutor(Executor[K]):
    """The points on a Dask distributed cluster.

    Parameters
    ----------
    address : str, optional
        The scheduler of a running cluster (``"tcp://host:8786"``); its workers must be able
        to import podsim and the point function's module. None starts a cluster of
        ``workers`` single-threaded worker processes on this machine (loopback only, no
        dashboard), closed with the executor.
    workers : int
        The worker processes of a cluster started here (>= 1); ignored with ``address``,
        where the cluster's threads count.
    """

    name = "dask"

    def __init__(self, address: str | None = None, workers: int = 2) -> None:
        super().__init__(workers)
        if address is not None and (not isinstance(address, str) or not address):
            raise ArgumentError(Problem("address", address, "must be a scheduler address "
                                        "such as tcp://host:8786"))
        self.address = address
        self._client: Any = None
        self._cluster: Any = None
        self._futures: set[Any] = set()

    def describe(self) -> dict[str, Any]:
        """What the run record says about this executor (with the scheduler's address)."""
        return {**super().describe(), "address": self.address or "local cluster"}

    def _start(self) -> None:
        try:
            import dask
            from distributed import Client, LocalCluster
        except ImportError:  # pragma: no cover - depends on the installation
            raise MissingDependency("the Dask executor needs dask and distributed: "
                                    "pip install 'podsim[sweep]'") from None
        if self.address is not None:
            self._client = Client(self.address)
            self.workers = max(1, sum(self._client.nthreads().values()))
            return
        # The scheduler runs in this process and reads its config when it starts.
        with dask.config.set({"distributed.scheduler.allowed-failures": ALLOWED_FAILURES}):
            # The scheduler's HTTP server (health, metrics) starts even without a
            # dashboard, on port 8787 unless told: a free loopback port lets two sweeps
            # (or a sweep beside another cluster) start without a port clash.
            self._cluster = LocalCluster(n_workers=self.workers, threads_per_worker=1,
                                         processes=True, host="127.0.0.1",
                                         dashboard_address=None,
                                         scheduler_kwargs={"dashboard": False,
                                                           "dashboard_address": "127.0.0.1:0"})
        try:
            self._client = Client(self._cluster)
        except BaseException:
            self._cluster.close()
            raise

    def _stop(self, abort: bool) -> None:
        client, cluster, self._client, self._cluster = self._client, self._cluster, None, None
        try:
            if self._futures:
                client.cancel(list(self._futures))
            self._futures.clear()
            client.close()
        finally:
            if cluster is not None:
                cluster.close()

    def _submit(self, func: PointFunction, X: np.ndarray) -> Any:
        future = self._client.submit(compute_block, func, X, pure=False)
        self._futures.add(future)
        return future

    def _wait(self, futures: list[Any]) -> list[Any]:
        from distributed import wait

        return list(wait(futures, return_when="FIRST_COMPLETED").done)

    def _outcome(self, future: Any) -> tuple[list[PointResult] | None, BaseException | None]:
        from distributed import KilledWorker

        self._futures.discard(future)
        if future.status == "finished":
            results = future.result()
            future.release()
            return results, None
        error = future.exception()
        future.release()
        if isinstance(error, KilledWorker):
            return None, error
        raise error
