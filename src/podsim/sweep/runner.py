"""Run a sweep: compute the store's pending points on an executor, writing each block as it
completes.

A run computes only what is pending (and the failed points when asked), so a sweep that was
killed or interrupted resumes where it stopped, and a finished point is never computed again.
Each run is recorded in the store (its executor, workers, times and how it ended).
"""

from __future__ import annotations

import pickle
import time
from typing import Any

import numpy as np

from podsim.core.errors import ArgumentError, Problem
from podsim.core.progress import Progress, ProgressCallback, report
from podsim.sweep.executors import Executor, PointFunction
from podsim.sweep.store import Status, Store, utc_now


def _blocks(store: Store, todo: np.ndarray) -> list[np.ndarray]:
    """The pending points grouped by the block they belong to, in order."""
    if todo.size == 0:
        return []
    number = todo // store.block
    cuts = np.flatnonzero(np.diff(number)) + 1
    return list(np.split(todo, cuts))


def run(store: Store, func: PointFunction, executor: Executor[Any], *,
        retry_failed: bool = False, progress: ProgressCallback | None = None) -> Status:
    """Compute the pending points of ``store`` with ``func`` on ``executor``.

    Parameters
    ----------
    store : Store
        The sweep (new or opened to resume).
    func : callable
        The point function: ``func(x)`` with ``x`` the point's parameters (P,) in the layout's
        order returns ``{measure: float or array}``; picklable (a module-level function or a
        functools.partial of one). A measure it leaves out stays NaN; one it cannot give
        should raise, which fails that point only.
    executor : LocalExecutor or DaskExecutor
        Where the points run; started here unless already open (then left open).
    retry_failed : bool
        Compute the failed points again too.
    progress : callable, optional
        Called with a :class:`~podsim.core.progress.Progress` at the start and after each
        block: ``index`` the points finished (done or failed) of ``total``, ``detail`` the
        failures and the rate.

    Returns
    -------
    Status
        The store's state at the end.

    Raises
    ------
    ArgumentError
        When ``func`` cannot be sent to worker processes, or another process is computing
        this store.
    KeyboardInterrupt
        Re-raised after the workers are stopped; every block written so far stays.
    """
    if not callable(func):
        raise ArgumentError(Problem("func", type(func).__name__, "must be a callable"))
    try:
        pickle.dumps(func)
    except Exception as exc:
        raise ArgumentError(Problem("func", repr(func), "must be picklable to reach the "
                                    "worker processes (a module-level function or a "
                                    f"functools.partial of one): {exc}")) from None
    with store.lock():
        for i, earlier in enumerate(store.runs()):
            if earlier.get("outcome") == "running":  # we hold the lock: that run was killed
                store.record_run({**earlier, "outcome": "killed (no end recorded)"}, i)
        todo = store.pending(retry_failed)
        blocks = _blocks(store, todo)
        if not blocks:
            return store.status()
        X = store.parameters()
        before = store.status()
        finished = before.total - before.pending - (before.failed if retry_failed else 0)
        failed = 0 if retry_failed else before.failed
        entry: dict[str, Any] = {**executor.describe(), "started": utc_now(),
                                 "points": int(todo.size), "retry_failed": retry_failed}
        index = store.record_run({**entry, "outcome": "running"})
        t0 = time.perf_counter()
        computed = 0

        def tell() -> None:
            rate = computed / max(time.perf_counter() - t0, 1e-9)
            report(progress, Progress("sweep", finished, store.size,
                                      f"{failed} failed, {rate:.3g} points/s"))

        outcome = "interrupted"
        try:
            tell()
            opened = not executor.open
            with _opened(executor, opened):
                work = ((k, X[idx]) for k, idx in enumerate(blocks))
                for k, results in executor.map_blocks(func, work):
                    ok, bad = store.write_block(blocks[k], results)
                    finished += ok + bad
                    failed += bad
                    computed += ok + bad
                    tell()
            outcome = "finished"
        except KeyboardInterrupt:
            raise
        except BaseException as exc:
            outcome = f"error: {type(exc).__name__}: {exc}"
            raise
        finally:
            try:
                store.record_run({**entry, "ended": utc_now(), "outcome": outcome,
                                  "computed": computed}, index)
            except OSError:  # the disk that failed a block may fail this too: keep its error
                pass
        return store.status()


class _opened:
    """``with executor`` when ``opened``, else nothing (a caller's open executor stays open)."""

    def __init__(self, executor: Executor[Any], opened: bool) -> None:
        self.executor, self.opened = executor, opened

    def __enter__(self) -> None:
        if self.opened:
            self.executor.__enter__()

    def __exit__(self, kind: type[BaseException] | None, *rest: object) -> None:
        if self.opened:
            self.executor.close(abort=kind is not None)
