"""The sweep's executors: a real Dask cluster (two worker processes on loopback), the local
process pool and a plain loop give bit-identical points; a point that raises or kills its
worker fails alone, on both."""

from __future__ import annotations

import functools
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
import sweep_points
from sweep_points import LAYOUT, MEASURES, assert_points_equal, reference

from podsim.core.errors import ArgumentError
from podsim.sweep.executors import DIED, DaskExecutor, LocalExecutor
from podsim.sweep.runner import run
from podsim.sweep.store import Store, create_store


def _sample(n: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).random((n, 3))


@pytest.fixture(scope="module")
def dask() -> Iterator[DaskExecutor]:
    """One two-worker cluster for the module (its start-up costs seconds)."""
    with DaskExecutor(workers=2) as executor:
        yield executor


def test_dask_local_and_plain_loop_are_bit_identical(tmp_path: Path,
                                                     dask: DaskExecutor) -> None:
    X = _sample(24, seed=11)
    X[3, 0] = 0.9  # at least one point without "settle"
    expected = reference(X)
    assert np.isnan(expected["settle"]).any() and not np.isnan(expected["peak"]).any()
    everything = np.arange(24)
    for name, executor in (("dask", dask), ("local", LocalExecutor(2))):
        store = create_store(tmp_path / name, X, LAYOUT, {"method": "random"}, block=4)
        status = run(store, sweep_points.physics, executor)
        assert (status.done, status.failed, status.pending) == (24, 0, 0) and status.finished
        assert_points_equal(store, expected, everything)
        assert status.runs[0]["executor"] == name and status.runs[0]["outcome"] == "finished"
    assert dask.open  # a caller's executor stays open


def test_a_second_cluster_beside_the_first_starts_quietly(tmp_path: Path,
                                                         dask: DaskExecutor) -> None:
    """Two sweeps at once: the scheduler's HTTP server took port 8787 even without a
    dashboard, so the second cluster warned of a port clash (an error under this suite's
    warning filter). Each now takes a free loopback port."""
    X = _sample(4, seed=3)
    assert dask.open
    with DaskExecutor(workers=1) as second:
        store = create_store(tmp_path / "second", X, LAYOUT, {"method": "random"}, block=2)
        status = run(store, sweep_points.physics, second)
    assert status.done == 4
    assert_points_equal(store, reference(X), np.arange(4))


def _faulty_sample() -> np.ndarray:
    X = _sample(16, seed=5)
    X[5, 0], X[10, 0] = 0.5, 0.25  # 5 raises, 10 kills its worker
    return X


def _check_failures(store: Store, message: str) -> None:
    X = _faulty_sample()
    ds = store.dataset()
    status = ds["status"].values
    assert status[5] == 2 and ds["error"].values[5] == "ValueError: " + message
    assert status[10] == 2 and ds["error"].values[10].startswith(DIED + " (")
    others = np.setdiff1d(np.arange(16), [5, 10])
    assert (status[others] == 1).all() and set(ds["error"].values[others].tolist()) == {""}
    assert_points_equal(store, reference(X), others)
    for name in MEASURES:
        assert np.isnan(ds[name].values[[5, 10]]).all()


@pytest.mark.slow
def test_local_pool_isolates_a_point_that_kills_its_worker(tmp_path: Path) -> None:
    store = create_store(tmp_path / "s", _faulty_sample(), LAYOUT, {}, block=4)
    func = functools.partial(sweep_points.faulty, raise_at=0.5, die_at=0.25, how="kill",
                             message_length=2000)
    status = run(store, func, LocalExecutor(2))
    message = ("bad point " + "x" * 2000)[:2000]
    _check_failures(store, message)
    assert (status.done, status.failed) == (14, 2)
    assert "BrokenProcessPool" in store.dataset()["error"].values[10]


@pytest.mark.slow
def test_dask_isolates_a_point_that_kills_its_worker(tmp_path: Path,
                                                     dask: DaskExecutor) -> None:
    store = create_store(tmp_path / "s", _faulty_sample(), LAYOUT, {}, block=4)
    func = functools.partial(sweep_points.faulty, raise_at=0.5, die_at=0.25, how="exit",
                             message_length=60)
    status = run(store, func, dask)
    _check_failures(store, ("bad point " + "x" * 60)[:60])
    assert (status.done, status.failed) == (14, 2)
    assert "KilledWorker" in store.dataset()["error"].values[10]


def test_a_function_that_cannot_reach_the_workers_is_refused(tmp_path: Path) -> None:
    store = create_store(tmp_path / "s", _sample(4, seed=1), LAYOUT, {}, block=4)
    with pytest.raises(ArgumentError) as caught:
        run(store, lambda x: {"peak": 1.0}, LocalExecutor(1))
    assert caught.value.problems[0].field == "func" and "picklable" in str(caught.value)
    assert store.status().pending == 4 and store.runs() == []


def test_bad_returns_fail_their_point_with_a_clear_message(tmp_path: Path,
                                                          dask: DaskExecutor) -> None:
    X = _sample(4, seed=1)
    X[:, 0] = [0.1, 0.2, 0.3, 0.4]
    store = create_store(tmp_path / "s", X, LAYOUT, {}, block=4)
    status = run(store, sweep_points.misbehaving, dask)
    assert (status.done, status.failed) == (1, 3)
    errors = store.dataset()["error"].values
    assert errors[0] == ("TypeError: the point function returned list, not a mapping of "
                         "measure names to numbers")
    assert "'peak' = 'high', which is not a number" in errors[1]
    assert "'eig_real' with shape (2,); this sweep stores shape (4,)" in errors[2]
    assert errors[3] == ""


def test_workers_must_be_a_whole_number() -> None:
    for bad in (0, 1.5, True):
        with pytest.raises(ArgumentError, match="workers"):
            LocalExecutor(bad)  # type: ignore[arg-type]
