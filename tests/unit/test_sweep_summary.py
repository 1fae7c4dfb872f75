"""A sweep's answer from its results: feasibility, the best points, the front, the indices.

The results here are synthetic (a dataset laid out as the store writes it), so each rule is
checked against a hand count."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import xarray as xr

from podsim.sweep.spec import sweep_spec
from podsim.sweep.summary import choose_best, feasible_mask, sensitivity, summarize


def _spec(objectives: list[dict[str, str]], method: str = "lhs", points: int = 8) -> Any:
    return sweep_spec({
        "design": "industrial-pod-v1", "measures": ["trim"],
        "constraints": ["load_reserve"], "objective": objectives,
        "sample": {"method": method, "points": points, "seed": 1},
        "parameter": [{"path": "cushions.pad.inlet_diameter", "low": "60 mm",
                       "high": "130 mm"},
                      {"path": "cushions.nominal_gap", "low": "0.7 mm", "high": "1.2 mm"}]})


def _results(x: np.ndarray, power: np.ndarray, air: np.ndarray, margin: np.ndarray,
             status: np.ndarray) -> xr.Dataset:
    p = {"role": "parameter"}
    m = {"role": "measure"}
    done = status == 1
    return xr.Dataset({
        "inlet_diameter": ("point", x[:, 0], {**p, "units": "m"}),
        "nominal_gap": ("point", x[:, 1], {**p, "units": "m"}),
        "compressor_power": ("point", np.where(done, power, np.nan), {**m, "units": "W"}),
        "air_flow": ("point", np.where(done, air, np.nan), {**m, "units": "kg/s"}),
        "margin_load_reserve": ("point", np.where(done, margin, np.nan), m),
        "margin": ("point", np.where(done, margin, np.nan), m),
        "feasible": ("point", np.where(done, (margin >= 0).astype(float), np.nan), m),
        "status": ("point", status.astype(np.int8)),
        "error": ("point", np.array(["" if s != 2 else "DesignError: no" for s in status],
                                    dtype=object)),
        "seconds": ("point", np.ones(len(status))),
    })


X8 = np.column_stack([np.linspace(0.06, 0.13, 8), np.linspace(0.0007, 0.0012, 8)])


def test_best_by_one_objective_among_the_feasible_only() -> None:
    power = np.array([5, 1, 3, 2, 4, 0.5, 6, 7.0])
    margin = np.array([0.1, -0.2, 0.3, 0.0, 0.2, 0.4, 0.1, 0.1])
    status = np.array([1, 1, 1, 1, 1, 2, 1, 1])  # the cheapest point failed
    ds = _results(X8, power, power, margin, status)
    spec = _spec([{"measure": "compressor_power", "sense": "min"}])
    assert list(feasible_mask(ds)) == [True, False, True, True, True, False, True, True]
    assert choose_best(ds, spec)[:3] == [3, 2, 4]  # 1 infeasible, 5 failed
    maxed = _spec([{"measure": "compressor_power", "sense": "max"}])
    assert choose_best(ds, maxed)[0] == 7
    none = _spec([])
    assert choose_best(ds, none)[0] == 2  # the largest margin


def test_pareto_front_of_two_objectives_in_the_first_ones_order() -> None:
    power = np.array([1, 2, 3, 4, 2.5, 1.5, 5, 3.0])
    air = np.array([5, 3, 2, 1, 3.5, 6, 0.5, 2.5])
    margin = np.ones(8)
    margin[6] = -1.0  # would be on the front, but infeasible
    ds = _results(X8, power, air, margin, np.ones(8, dtype=int))
    spec = _spec([{"measure": "compressor_power", "sense": "min"},
                  {"measure": "air_flow", "sense": "min"}])
    # dominated: 4 (by 1), 5 (by 0), 7 (by 2: same power, more air)
    assert choose_best(ds, spec) == [0, 1, 2, 3]


def test_summary_counts_binding_constraints_and_errors() -> None:
    margin = np.array([0.1, -0.2, 0.3, -0.1, 0.2, 0.4, 0.1, 0.1])
    status = np.array([1, 1, 1, 1, 2, 2, 1, 0])
    ds = _results(X8, np.arange(8.0), np.arange(8.0), margin, status)
    s = summarize(ds, _spec([{"measure": "compressor_power", "sense": "min"}]))
    assert (s.total, s.done, s.failed, s.feasible) == (8, 5, 2, 3)
    assert s.binding == {"load_reserve": 2}
    assert s.errors == {"DesignError: no": 2}
    assert [b.point for b in s.best] == [0, 2, 6]


def test_first_order_indices_find_the_parameter_that_drives_a_measure() -> None:
    spec = _spec([], points=400)
    from podsim.sweep.spec import sample

    x = sample(spec)
    rng = np.random.default_rng(0)
    u = (x[:, 0] - 0.06) / 0.07  # the measure follows the inlet, not the gap
    power = 1e5 * (1 + 3 * u) + rng.normal(0, 1e3, len(u))
    ds = _results(x, power, power, np.ones(len(u)), np.ones(len(u), dtype=int))
    rows, method = sensitivity(ds, spec)
    by = {(r.measure, r.parameter): r for r in rows}
    assert "RBD-FAST" in method
    assert by[("compressor_power", "inlet_diameter")].first_order > 0.9
    assert by[("compressor_power", "nominal_gap")].first_order < 0.05
    # the margin does not vary: no indices for it, rather than noise
    assert ("margin", "inlet_diameter") not in by


def test_too_few_points_for_indices_says_why() -> None:
    ds = _results(X8, np.arange(8.0), np.arange(8.0), np.ones(8), np.ones(8, dtype=int))
    rows, method = sensitivity(ds, _spec([]))
    assert rows == [] and method.startswith("none:") and "100" in method


@pytest.mark.parametrize("method", ["factorial", "list"])
def test_grids_get_no_indices(method: str) -> None:
    spec = sweep_spec({"design": "industrial-pod-v1", "sample": {"method": method},
                       "parameter": [{"path": "cushions.nominal_gap",
                                      "values": ["0.8 mm", "1 mm"]}]})
    x = np.array([[0.0008], [0.001]])
    ds = xr.Dataset({"nominal_gap": ("point", x[:, 0], {"role": "parameter"}),
                     "status": ("point", np.ones(2, dtype=np.int8))})
    assert sensitivity(ds, spec)[0] == []
