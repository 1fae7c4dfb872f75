"""The sweep's result store: the layout on disk, refusals, failures stored whole, counts."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from podsim.core.errors import ArgumentError
from podsim.sweep import store as store_module
from podsim.sweep.store import (
    DATASET,
    Layout,
    PointResult,
    Variable,
    create_store,
    open_store,
)

LAYOUT = Layout(
    parameters=(Variable("gap", "m", "nominal cushion gap", "parameter",
                         attrs={"path": "cushion.gap"}),
                Variable("mass", "kg", "pod mass", "parameter")),
    measures=(Variable("peak", "m", "peak heave", "measure"),
              Variable("freq", "Hz", "natural frequencies", "measure", dims=("mode",))),
    coords={"mode": ["heave", "pitch", "roll"]})


def _sample(n: int = 10) -> np.ndarray:
    return np.random.default_rng(7).uniform([1e-3, 1e3], [3e-3, 3e3], size=(n, 2))


def _ok(i: float) -> PointResult:
    return PointResult.done({"peak": np.float64(i), "freq": np.array([i, 2 * i, 3 * i])}, 0.5)


def test_round_trip_layout_and_attributes_on_disk(tmp_path: Path) -> None:
    X = _sample()
    created = create_store(tmp_path / "s", X, LAYOUT, {"podsim": "0.1.0", "seed": 3},
                           block=4, files={"spec.toml": "[sweep]\n", "notes/a.bin": b"\x00"})
    assert (tmp_path / "s" / "spec.toml").read_text() == "[sweep]\n"
    assert (tmp_path / "s" / "notes" / "a.bin").read_bytes() == b"\x00"
    store = open_store(tmp_path / "s")
    assert store.layout == LAYOUT == created.layout
    assert store.block == 4 and store.size == 10
    ds = store.dataset()
    assert list(ds.data_vars) == ["gap", "mass", "peak", "freq", "status", "error", "seconds"]
    np.testing.assert_array_equal(ds["point"].values, np.arange(10))
    assert list(ds["mode"].values) == ["heave", "pitch", "roll"]
    np.testing.assert_array_equal(ds["gap"].values, X[:, 0])  # stored exactly (float64)
    np.testing.assert_array_equal(store.parameters(), X)
    assert ds["gap"].attrs == {"role": "parameter", "units": "m",
                               "description": "nominal cushion gap", "path": "cushion.gap"}
    assert ds["freq"].dims == ("point", "mode")
    assert ds["freq"].attrs["role"] == "measure" and ds["freq"].attrs["units"] == "Hz"
    assert ds["freq"].dtype == np.float64 and np.isnan(ds["freq"].values).all()
    assert ds["status"].dtype == np.int8 and not ds["status"].values.any()
    assert set(ds["error"].values.tolist()) == {""}
    for name in ("peak", "freq", "status", "error", "seconds"):
        assert ds[name].encoding["chunks"][0] == 4  # one chunk per block
    assert ds["gap"].encoding["chunks"] == (10,)  # written once: one chunk
    assert ds.attrs["podsim"] == "0.1.0" and ds.attrs["seed"] == 3
    assert ds.attrs["block"] == 4 and ds.attrs["sweep_format"] == 1
    assert ds.attrs["parameters"] == ["gap", "mass"]
    assert json.loads(ds.attrs["runs"]) == []
    assert "created" in ds.attrs
    assert not list(tmp_path.glob(".*"))  # no temporary folder left


def test_an_existing_empty_folder_is_taken(tmp_path: Path) -> None:
    (tmp_path / "s").mkdir()
    create_store(tmp_path / "s", _sample(), LAYOUT, {}, block=4)
    assert (tmp_path / "s" / DATASET / "zarr.json").is_file()


def test_a_folder_that_is_not_empty_is_refused_and_left_alone(tmp_path: Path) -> None:
    target = tmp_path / "s"
    target.mkdir()
    (target / "mine.txt").write_text("keep")
    with pytest.raises(ArgumentError) as caught:
        create_store(target, _sample(), LAYOUT, {}, block=4)
    text = str(caught.value)
    assert "--out" in text and str(target) in text and "not empty" in text
    assert sorted(p.name for p in target.iterdir()) == ["mine.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s"]


def test_a_failed_creation_leaves_nothing(tmp_path: Path,
                                          monkeypatch: pytest.MonkeyPatch) -> None:
    real = store_module._write_new

    def half(*args: object) -> None:
        real(*args)  # the whole dataset is written, then the disk "fills"
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(store_module, "_write_new", half)
    with pytest.raises(ArgumentError, match="No space left on device"):
        create_store(tmp_path / "s", _sample(), LAYOUT, {}, block=4)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(("change", "field"), [
    ({"X": np.zeros((10, 3))}, "X"),
    ({"X": np.full((10, 2), np.nan)}, "X"),
    ({"block": 0}, "block"),
    ({"attrs": {"runs": "x"}}, "attrs"),
    ({"attrs": {"bad": float("inf")}}, "attrs['bad']"),
    ({"layout": Layout((Variable("status", "1", "", "parameter"),), LAYOUT.measures,
                       LAYOUT.coords)}, "layout.parameters.name"),
    ({"layout": Layout(LAYOUT.parameters, (Variable("f", "Hz", "", "measure", ("axis",)),),
                       LAYOUT.coords)}, "layout.measures['f'].dims"),
    ({"layout": Layout(LAYOUT.parameters, (Variable("gap", "m", "", "measure"),))},
     "layout.measures.name"),
    ({"files": {"../x": "y"}}, "files"),
])
def test_bad_arguments_are_named_and_nothing_is_written(tmp_path: Path, change: dict,
                                                        field: str) -> None:
    args = {"X": _sample(), "layout": LAYOUT, "attrs": {}, "block": 4, "files": {}} | change
    with pytest.raises(ArgumentError) as caught:
        create_store(tmp_path / "s", args["X"], args["layout"], args["attrs"],
                     block=args["block"], files=args["files"])
    assert caught.value.problems[0].field == field
    assert list(tmp_path.iterdir()) == []


def test_open_refuses_a_folder_that_is_not_a_sweep(tmp_path: Path) -> None:
    with pytest.raises(ArgumentError) as caught:
        open_store(tmp_path)
    assert str(tmp_path) in str(caught.value) and "not a sweep folder" in str(caught.value)


def test_a_long_error_message_is_stored_whole(tmp_path: Path) -> None:
    store = create_store(tmp_path / "s", _sample(), LAYOUT, {}, block=4)
    message = "SolverError: " + "".join(f"step {i} did not converge; " for i in range(100))
    message = (message + "é→∞ " * 500)[:2000]
    assert len(message) == 2000
    store.write_block([4, 5, 6, 7], [_ok(1), PointResult.failed(message, 0.25), _ok(2), _ok(3)])
    ds = open_store(tmp_path / "s").dataset()
    assert ds["error"].values[5] == message
    assert store.status().errors == ((5, message),)


def test_status_counts_values_and_partial_rewrite(tmp_path: Path) -> None:
    store = create_store(tmp_path / "s", _sample(), LAYOUT, {}, block=4)
    assert store.write_block(range(4), [_ok(1), _ok(2), PointResult.failed("E: no", 1.0),
                                        _ok(4)]) == (3, 1)
    # The last block is short (points 8, 9); a missing measure stays NaN.
    assert store.write_block([8, 9], [PointResult.done({"peak": np.float64(9)}, 0.5),
                                      _ok(10)]) == (2, 0)
    status = store.status()
    assert (status.total, status.done, status.failed, status.pending) == (10, 5, 1, 4)
    assert status.errors == ((2, "E: no"),) and not status.finished
    assert status.seconds == pytest.approx(0.5 * 5 + 1.0)
    np.testing.assert_array_equal(store.pending(), [4, 5, 6, 7])
    np.testing.assert_array_equal(store.pending(retry_failed=True), [2, 4, 5, 6, 7])
    # Only the failed point of block 0 again: its neighbours keep their values.
    assert store.write_block([2], [_ok(3)]) == (1, 0)
    ds = store.dataset()
    np.testing.assert_array_equal(ds["peak"].values[:4], [1, 2, 3, 4])
    np.testing.assert_array_equal(ds["freq"].values[8], [np.nan] * 3)
    np.testing.assert_array_equal(ds["freq"].values[9], [10, 20, 30])
    assert ds["peak"].values[9] == 10 and ds["error"].values[2] == ""
    np.testing.assert_array_equal(ds["status"].values, [1, 1, 1, 1, 0, 0, 0, 0, 1, 1])
    assert store.status().failed == 0


def test_values_that_do_not_fit_fail_their_point_saying_why(tmp_path: Path) -> None:
    store = create_store(tmp_path / "s", _sample(), LAYOUT, {}, block=4)
    store.write_block(range(4), [
        PointResult.done({"peak": np.float64(1), "frequency": np.float64(2)}, 0.1),
        PointResult.done({"freq": np.zeros(2)}, 0.1), _ok(3), _ok(4)])
    ds = store.dataset()
    np.testing.assert_array_equal(ds["status"].values[:4], [2, 2, 1, 1])
    assert "'frequency', which is not a measure of this sweep" in ds["error"].values[0]
    assert "shape (2,)" in ds["error"].values[1] and "(3,)" in ds["error"].values[1]
    assert np.isnan(ds["peak"].values[0])  # a failed point keeps no value


def test_runs_are_recorded_and_the_lock_is_exclusive(tmp_path: Path) -> None:
    store = create_store(tmp_path / "s", _sample(), LAYOUT, {}, block=4)
    first = store.record_run({"executor": "local", "outcome": "running"})
    store.record_run({"executor": "local", "outcome": "finished"}, first)
    assert open_store(tmp_path / "s").runs() == [{"executor": "local", "outcome": "finished"}]
    leftover = store.path / "peak" / "c" / "0.abc.partial"
    leftover.parent.mkdir(parents=True)
    leftover.write_bytes(b"half")
    other = open_store(tmp_path / "s")
    with store.lock():
        assert not leftover.exists()  # what a killed chunk write left is cleared
        with pytest.raises(ArgumentError, match="another process"), other.lock():
            pass
    with other.lock():
        pass


def test_a_dataset_opened_lazily_reads_the_disk(tmp_path: Path) -> None:
    store = create_store(tmp_path / "s", _sample(), LAYOUT, {}, block=4)
    store.write_block(range(4, 8), [_ok(5), _ok(6), _ok(7), _ok(8)])
    ds = store.dataset(load=False)
    np.testing.assert_array_equal(ds["peak"].values[4:8], [5, 6, 7, 8])
    assert os.path.isdir(store.path / "peak" / "c")


def test_the_public_zarr_path_writes_what_the_concurrent_one_does(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The block writes go through zarr's asynchronous internals when they are there; the
    fallback for another zarr version stores the same values."""
    results = [_ok(1), PointResult.failed("E: " + "x" * 300, 1.0), _ok(3), _ok(4)]
    fast = create_store(tmp_path / "fast", _sample(), LAYOUT, {}, block=4)
    assert fast._concurrent()
    fast.write_block(range(4), results)
    fast.write_block([1], [_ok(2)])  # a partial rewrite reads the block back
    monkeypatch.setattr(store_module.Store, "_concurrent", lambda self: False)
    plain = create_store(tmp_path / "plain", _sample(), LAYOUT, {}, block=4)
    plain.write_block(range(4), results)
    plain.write_block([1], [_ok(2)])
    a, b = fast.dataset(), plain.dataset()
    for name in ("peak", "freq", "seconds", "status"):
        np.testing.assert_array_equal(a[name].values, b[name].values)
    assert list(a["error"].values) == list(b["error"].values)
