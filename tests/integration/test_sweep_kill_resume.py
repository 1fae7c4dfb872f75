"""A sweep killed (SIGKILL of its whole process group) or interrupted (Ctrl-C) resumes: the
points it finished are never computed again, nothing is lost, and the result equals an
uninterrupted run point by point."""

from __future__ import annotations

import functools
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import sweep_points
from sweep_points import LAYOUT, assert_points_equal, reference

from podsim.core.progress import Progress
from podsim.sweep.executors import LocalExecutor
from podsim.sweep.runner import run
from podsim.sweep.store import DONE, create_store, open_store

HERE = Path(__file__).resolve().parent
SRC = HERE.parents[1] / "src"

#: The sweep as a separate program, as the command line runs it.
PROGRAM = """
import functools, sys
import sweep_points
from podsim.sweep.executors import LocalExecutor
from podsim.sweep.runner import run
from podsim.sweep.store import open_store

if __name__ == "__main__":
    func = functools.partial(sweep_points.logged, log=sys.argv[2], delay=0.03)
    run(open_store(sys.argv[1]), func, LocalExecutor(2))
"""


def _sample(n: int, seed: int) -> np.ndarray:
    X = np.random.default_rng(seed).random((n, 3))
    X[:, 0] = (np.arange(n) + 0.5) / n  # distinct: the call log names each point by x[0]
    return X


def _running_in_group(group: int) -> list[int]:
    """The processes of process group ``group`` that are not zombies (Linux /proc)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[2]) == group and fields[0] != "Z":
            found.append(int(entry.name))
    return found


def _indices(X: np.ndarray, calls: list[float]) -> list[int]:
    where = {float(v): i for i, v in enumerate(X[:, 0])}
    return [where[c] for c in calls]


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads processes from /proc")
def test_a_killed_sweep_resumes_without_recomputing_or_losing_points(tmp_path: Path) -> None:
    n = 80
    X = _sample(n, seed=21)
    store = create_store(tmp_path / "s", X, LAYOUT, {}, block=8)
    log = tmp_path / "calls.log"
    script = tmp_path / "sweep_program.py"
    script.write_text(PROGRAM)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(SRC), str(HERE)])}
    child = subprocess.Popen([sys.executable, str(script), str(store.directory), str(log)],
                             env=env, start_new_session=True, stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 120
        while True:
            done = store.status().done
            if done >= 2 * 8 or child.poll() is not None or time.monotonic() > deadline:
                break
            time.sleep(0.05)
        assert child.poll() is None, f"the sweep ended before the kill: {child.stderr}"
        os.killpg(child.pid, signal.SIGKILL)  # the parent and its workers at once
        child.wait(timeout=30)
    finally:
        if child.poll() is None:
            os.killpg(child.pid, signal.SIGKILL)
            child.wait(timeout=30)
        assert child.stderr is not None
        child.stderr.close()
    # The workers are the group's members, not our children: wait until none of them runs
    # (a zombie no one reaps can write nothing), so none appends to the call log any more.
    deadline = time.monotonic() + 30
    while _running_in_group(child.pid) and time.monotonic() < deadline:
        time.sleep(0.02)
    assert not _running_in_group(child.pid)

    killed = open_store(store.directory)
    status = killed.status()
    finished = np.flatnonzero(killed.dataset()["status"].values == DONE)
    assert 0 < status.done < n and status.failed == 0
    assert status.done == finished.size
    assert finished.size % 8 == 0  # whole blocks only
    before = len(sweep_points.calls(log))
    expected = reference(X)
    assert_points_equal(killed, expected, finished)  # what was written is complete

    resumed = run(killed, functools.partial(sweep_points.logged, log=str(log)),
                  LocalExecutor(2))
    assert (resumed.done, resumed.failed, resumed.pending) == (n, 0, 0)
    again = _indices(X, sweep_points.calls(log)[before:])
    assert not set(again) & set(finished.tolist())  # no finished point computed again
    assert sorted(again) == sorted(set(range(n)) - set(finished.tolist()))
    assert_points_equal(killed, expected, np.arange(n))  # nothing lost
    runs = resumed.runs
    assert [r["outcome"] for r in runs] == ["killed (no end recorded)", "finished"]
    assert runs[1]["points"] == n - finished.size


class _Stop:
    """A progress callback that presses Ctrl-C once ``after`` points are finished."""

    def __init__(self, after: int) -> None:
        self.after = after

    def __call__(self, event: Progress) -> None:
        if event.index >= self.after:
            raise KeyboardInterrupt


def test_ctrl_c_then_resume_then_retry(tmp_path: Path) -> None:
    """Ctrl-C stops the workers and keeps what was written; a resume computes only the pending
    points (one of them fails); a run with nothing pending computes nothing; a retry computes
    only the failed point."""
    n = 24
    X = _sample(n, seed=3)
    store = create_store(tmp_path / "s", X, LAYOUT, {}, block=4)
    log = tmp_path / "calls.log"
    func = functools.partial(sweep_points.logged, log=str(log), delay=0.02)
    with pytest.raises(KeyboardInterrupt):
        run(store, func, LocalExecutor(2), progress=_Stop(after=4))
    workers = {int(line.split()[1]) for line in log.read_text().splitlines()}
    assert workers  # one or both, as fast as they started
    for pid in workers:  # stopped and reaped
        with pytest.raises(ProcessLookupError):
            os.kill(pid, 0)
    status = store.status()
    finished = np.flatnonzero(store.dataset()["status"].values == DONE)
    assert 4 <= status.done == finished.size < n - 4
    expected = reference(X)
    assert_points_equal(store, expected, finished)
    assert status.runs[0]["outcome"] == "interrupted"

    pending = sorted(set(range(n)) - set(finished.tolist()))
    failing_point = pending[-1]
    with LocalExecutor(2) as executor:
        before = len(sweep_points.calls(log))
        failing = functools.partial(sweep_points.logged, log=str(log),
                                    raise_at=X[failing_point, 0])
        resumed = run(store, failing, executor)
        assert sorted(_indices(X, sweep_points.calls(log)[before:])) == pending
        assert (resumed.done, resumed.failed, resumed.pending) == (n - 1, 1, 0)
        assert resumed.errors[0][0] == failing_point and resumed.finished

        working = functools.partial(sweep_points.logged, log=str(log))
        before = len(sweep_points.calls(log))
        again = run(store, working, executor)  # nothing pending: nothing computed
        assert len(sweep_points.calls(log)) == before and len(again.runs) == 2

        retried = run(store, working, executor, retry_failed=True)
        assert _indices(X, sweep_points.calls(log)[before:]) == [failing_point]
        assert (retried.done, retried.failed, retried.pending) == (n, 0, 0)
    assert store.dataset()["error"].values[failing_point] == ""
    assert_points_equal(store, expected, np.arange(n))
    assert [r["retry_failed"] for r in retried.runs] == [False, False, True]
    assert [r["outcome"] for r in retried.runs] == ["interrupted", "finished", "finished"]
