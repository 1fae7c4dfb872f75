"""Results files: what each ``keep`` holds, bit-for-bit round trips, per-run attributes, strict
JSON, CSV choices and size estimates."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import xarray as xr

from podsim.analysis import maneuvers as mv
from podsim.analysis.export import (
    CSV_BYTES_PER_VALUE,
    CSV_MAX_BYTES_PER_VALUE,
    DEFAULT_SIGNALS,
    JSON_ATTRS,
    TRACES,
    columns,
    csv_text,
    estimate_bytes,
    write_results,
)
from podsim.analysis.measures import measures
from podsim.analysis.timeresponse import simulate
from podsim.api import solve_equilibrium
from podsim.core.errors import ArgumentError
from podsim.models.nonlinear import TOUCHDOWN_GAP, build_nonlinear
from podsim.models.views import build

G = 9.80665


@pytest.fixture(scope="module")
def runs() -> dict[str, xr.Dataset]:
    """A linear run and a nonlinear one that touches down (NaN rows after it), on one grid:
    1 s at 10 ms of the 7-DOF model braking at a constant 0.5 g, and an accelerating S-curve."""
    eq = solve_equilibrium("industrial-pod-v1")
    lin = build(eq, "7dof")
    brake = mv.constant(0.5 * G, 10.0, braking=True)
    return {
        "linear-brake": simulate(lin, brake, t_end=1.0, dt=0.01),
        "nonlinear-brake": simulate(build_nonlinear(eq, "7dof"), brake, t_end=1.0, dt=0.01),
        "linear-scurve": simulate(lin, mv.scurve(0.5 * G, 10.0), t_end=1.0, dt=0.01),
    }


def _raise(name: str) -> Any:
    raise ValueError(f"{name} in JSON")


def _same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal, float64 compared as their bit patterns (NaN included)."""
    if a.dtype.kind == "f":
        return a.shape == b.shape and bool(np.array_equal(a.view(np.uint64), b.view(np.uint64)))
    return a.shape == b.shape and [str(x) for x in a.ravel()] == [str(x) for x in b.ravel()]


def test_full_round_trips_bit_for_bit(runs: dict[str, xr.Dataset], tmp_path: Path) -> None:
    ds = runs["nonlinear-brake"]
    assert np.isnan(ds["displacement"].values[-1]).all()  # the NaN rows are part of the test
    path = write_results(ds, tmp_path / "one.nc", keep="full")
    with xr.open_dataset(path) as back:
        for name, var in ds.variables.items():
            assert _same_bits(var.values, back[name].values), name
        for name, value in ds.attrs.items():
            got = back.attrs[name]
            assert got == value or (isinstance(value, float) and math.isnan(value)
                                    and math.isnan(got)), name


def test_combined_runs_round_trip_per_run(runs: dict[str, xr.Dataset], tmp_path: Path) -> None:
    path = write_results(runs, tmp_path / "all.nc", keep="full")
    with xr.open_dataset(path) as back:
        assert list(back["maneuver"].values) == list(runs)
        for name, ds in runs.items():
            run = back.sel(maneuver=name)
            for var in TRACES:
                assert _same_bits(ds[var].values, run[var].values), (name, var)


def test_each_run_keeps_its_own_attributes(runs: dict[str, xr.Dataset], tmp_path: Path) -> None:
    # Regression: combining used to give every run the first run's touchdown, solver and flag.
    path = write_results(runs, tmp_path / "all.nc")
    with xr.open_dataset(path) as back:
        for name, ds in runs.items():
            run = back.sel(maneuver=name)
            for attr in ("solver", "touchdown_element", "profile", "direction",
                         "profile_knots"):
                assert str(run[attr].values) == ds.attrs[attr], (name, attr)
            assert int(run["nonlinear"]) == ds.attrs["nonlinear"]
            assert json.loads(str(run["settings"].values)) == json.loads(ds.attrs["settings"])
            hit = float(run["touchdown_time_s"])
            assert hit == ds.attrs["touchdown_time_s"] or (math.isnan(hit) and math.isnan(
                ds.attrs["touchdown_time_s"]))
        assert str(back.sel(maneuver="nonlinear-brake")["touchdown_element"].values) == "c01"
        assert math.isnan(float(back.sel(maneuver="linear-brake")["touchdown_time_s"]))
        assert "solver" not in back.attrs and "touchdown_time_s" not in back.attrs


def test_json_attributes_are_strict(runs: dict[str, xr.Dataset], tmp_path: Path) -> None:
    # A constant profile has an unbounded jerk: JSON has no Infinity, so it must be null.
    assert math.isinf(mv.constant(0.5 * G, 10.0).jerk)
    texts = [v for ds in runs.values() for k, v in ds.attrs.items() if k in JSON_ATTRS]
    for keep in ("summary", "full"):
        path = write_results(runs, tmp_path / f"{keep}.nc", keep=keep)
        with xr.open_dataset(path) as back:
            texts += [v for k, v in back.attrs.items() if k in JSON_ATTRS]
            texts += [str(v) for k in JSON_ATTRS if k in back for v in back[k].values]
    assert len(texts) > 10
    for text in texts:
        json.loads(text, parse_constant=_raise)
    jerk = json.loads(runs["linear-brake"].attrs["profile_settings"])["max_jerk_m_s3"]
    assert jerk is None


def test_summary_holds_the_measures_and_no_traces(runs: dict[str, xr.Dataset],
                                                  tmp_path: Path) -> None:
    path = write_results(runs, tmp_path / "summary.nc")
    with xr.open_dataset(path) as back:
        assert "time" not in back.dims and not set(TRACES) & set(back.variables)
        assert back.attrs["keep"] == "summary"
        for name, ds in runs.items():
            run = back.sel(maneuver=name)
            found = measures(ds)
            for i, dof in enumerate(ds["dof"].values):
                k = str(dof)
                assert float(run["peak"][i]) == found.peak[k]
                settle = found.settling_time[k]
                got = float(run["settling_time"][i])
                assert got == settle if settle is not None else math.isnan(got)
            for var, want in (("min_cushion_gap", found.min_cushion_gap),
                              ("min_magnet_gap", found.min_magnet_gap)):
                assert float(run[var]) == want
            assert bool(run["touchdown"]) == found.touchdown
            gap = ds["gap"].values
            ran = ~np.isnan(gap[:, 0])
            assert float(run["start_gap"][3]) == gap[0, 3]
            if name != "nonlinear-brake":
                np.testing.assert_array_equal(run["min_gap"].values, gap[ran].min(axis=0))
                np.testing.assert_array_equal(run["peak_force"].values,
                                              np.abs(ds["force"].values).max(axis=0))
        # The touching element's smallest gap is the touchdown gap, as in the measures.
        stopped = back.sel(maneuver="nonlinear-brake", gap_element="c01")
        assert float(stopped["min_gap"]) == TOUCHDOWN_GAP
        hit = runs["nonlinear-brake"]
        first_nan = hit["time"].values[np.argmax(np.isnan(hit["gap"].values[:, 0]))]
        assert float(stopped["min_gap_time"]) < hit.attrs["touchdown_time_s"] <= first_nan
        # The profile itself is kept exactly: its knots rebuild a(t).
        knots = json.loads(str(back.sel(maneuver="linear-scurve")["profile_knots"].values))
        p = mv.scurve(0.5 * G, 10.0)
        np.testing.assert_array_equal(knots["times_s"], p.times)
        np.testing.assert_array_equal(knots["after_m_s2"], p.after)


def test_signals_keep_only_what_was_asked(runs: dict[str, xr.Dataset], tmp_path: Path) -> None:
    path = write_results(runs, tmp_path / "default.nc", keep="signals")
    with xr.open_dataset(path) as back:
        assert set(TRACES) & set(back.data_vars) == set(DEFAULT_SIGNALS)
        assert "peak" in back and json.loads(back.attrs["signals"]) == list(DEFAULT_SIGNALS)
    path = write_results(runs, tmp_path / "vel.nc", keep="signals", signals=["velocity"])
    with xr.open_dataset(path) as back:
        assert set(TRACES) & set(back.data_vars) == {"velocity"}
        assert _same_bits(back.sel(maneuver="linear-brake")["velocity"].values,
                          runs["linear-brake"]["velocity"].values)


def test_sizes_shrink_with_what_is_kept(runs: dict[str, xr.Dataset], tmp_path: Path) -> None:
    sizes = {keep: write_results(runs, tmp_path / f"{keep}.nc", keep=keep).stat().st_size
             for keep in ("summary", "signals", "full")}
    raw = sum(ds.nbytes for ds in runs.values())
    assert sizes["summary"] < sizes["signals"] < sizes["full"] < raw


@pytest.mark.parametrize(("kwargs", "field"), [
    ({"keep": "everything"}, "keep"),
    ({"keep": "signals", "signals": ["speed"]}, "signals"),
    ({"keep": "signals", "signals": []}, "signals"),
    ({"keep": "signals", "signals": "gap"}, "signals"),
    ({"keep": "full", "signals": ["gap"]}, "signals"),
])
def test_bad_choices_name_the_argument(runs: dict[str, xr.Dataset], tmp_path: Path,
                                       kwargs: dict[str, Any], field: str) -> None:
    target = tmp_path / "x.nc"
    with pytest.raises(ArgumentError, match=field):
        write_results(runs, target, **kwargs)
    with pytest.raises(ArgumentError, match=field):
        csv_text(runs["linear-brake"], **kwargs)
    assert list(tmp_path.iterdir()) == []  # nothing left behind


def test_runs_of_other_grids_or_none_are_refused(runs: dict[str, xr.Dataset],
                                                 tmp_path: Path) -> None:
    other = simulate(build(solve_equilibrium("industrial-pod-v1"), "7dof"),
                     mv.constant(0.5 * G, 10.0), t_end=1.0, dt=0.02)
    with pytest.raises(ArgumentError, match="time grid"):
        write_results({"a": runs["linear-brake"], "b": other}, tmp_path / "x.nc", keep="full")
    with pytest.raises(ArgumentError, match="at least one run"):
        write_results({}, tmp_path / "x.nc")
    with pytest.raises(TypeError, match="Dataset"):
        write_results([runs["linear-brake"]], tmp_path / "x.nc")  # type: ignore[arg-type]
    assert list(tmp_path.iterdir()) == []


def test_csv_follows_keep(runs: dict[str, xr.Dataset]) -> None:
    ds = runs["linear-brake"]
    full = list(csv.reader(io.StringIO(csv_text(ds))))
    n_dof, n_gap, n_el = ds.sizes["dof"], ds.sizes["gap_element"], ds.sizes["element"]
    assert len(full[0]) == columns(list(TRACES), n_dof, n_gap, n_el) == 1 + 2 + 5 * n_dof \
        + n_gap + n_el
    assert full[0][:3] == ["time [s]", "profile_accel [m/s^2]", "profile_speed [m/s]"]
    table = np.array(full[1:], dtype=float)
    np.testing.assert_array_equal(table[:, full[0].index("body_heave_velocity [m/s]")],
                                  ds["velocity"].sel(dof="body_heave").values)
    sig = list(csv.reader(io.StringIO(csv_text(ds, keep="signals", signals=["gap"]))))
    assert sig[0] == ["time [s]"] + [f"gap_{g} [m]" for g in ds["gap_element"].values]
    np.testing.assert_array_equal(np.array(sig[1:], dtype=float)[:, 1:], ds["gap"].values)
    rows = list(csv.DictReader(io.StringIO(csv_text(ds, keep="summary"))))
    peak = {r["item"]: r for r in rows if r["quantity"] == "peak"}
    assert peak["body_pitch"]["unit"] == "rad"
    assert float(peak["body_heave"]["value"]) == measures(ds).peak["body_heave"]
    assert next(r for r in rows if r["item"] == "solver")["value"] == "exact"


def test_size_estimates(runs: dict[str, xr.Dataset], tmp_path: Path) -> None:
    ds = runs["linear-brake"]
    n = ds.sizes["time"]
    width = columns(list(TRACES), ds.sizes["dof"], ds.sizes["gap_element"],
                    ds.sizes["element"])
    text = csv_text(ds)
    # The typical figure is within 25 % on a run with real signals (exact zeros write "0.0",
    # full-precision values 20-24 characters); the worst case bounds every table.
    assert len(text) == pytest.approx(estimate_bytes(n, width, CSV_BYTES_PER_VALUE), rel=0.25)
    assert len(text) <= estimate_bytes(n + 1, width, CSV_MAX_BYTES_PER_VALUE)
    nc = write_results(ds, tmp_path / "x.nc", keep="full").stat().st_size
    assert nc < estimate_bytes(n, width) + 100_000  # + the HDF5 headers
    with pytest.raises(ArgumentError, match="n_samples"):
        estimate_bytes(-1, 3)
