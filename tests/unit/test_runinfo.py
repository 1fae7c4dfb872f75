"""A run's size before it starts (checked against the real output), its record after, and
the one-line scope of each view."""

from __future__ import annotations

import pytest

from podsim import api
from podsim.analysis import maneuvers as mv
from podsim.analysis import runinfo
from podsim.analysis.simulation import entry
from podsim.core.errors import ArgumentError
from podsim.models.linear import LinearModel
from podsim.models.scope import scope


@pytest.fixture(scope="module")
def models() -> dict[str, LinearModel]:
    eq = api.solve_equilibrium("industrial-pod-v1")
    return {view: api.linear_model(eq, view) for view in ("3dof", "4dof", "7dof")}


@pytest.mark.parametrize("view", ["3dof", "7dof"])
def test_estimate_counts_what_the_run_returns(models: dict[str, LinearModel],
                                              view: str) -> None:
    """The estimate is exact: samples and signals of the dataset simulate returns (defaults for
    t_end and dt, so the estimate must follow simulate's own defaults)."""
    profile = mv.constant(1.0, 2.0)
    est = runinfo.output_estimate(models[view], profile)
    ds = api.simulate(models[view], profile)
    assert est.samples == ds.sizes["time"]
    per_time = sum(var.size // ds.sizes["time"] for var in ds.data_vars.values()
                   if "time" in var.dims) + 1  # + the time coordinate
    assert est.signals == per_time
    assert est.bytes == est.samples * est.signals * 8


def test_large_runs_are_announced_and_huge_ones_refused(models: dict[str, LinearModel]) -> None:
    lm = models["7dof"]
    small = runinfo.output_estimate(lm, mv.constant(1.0, 10.0))
    assert runinfo.check_output_size(small) is None
    # Hours written in a minutes column: 120 "min" -> 7200 s, 1.5 x at 1 ms.
    hours = runinfo.output_estimate(lm, mv.constant(1.0, 7200.0))
    assert hours.bytes > runinfo.LIMIT_BYTES
    with pytest.raises(ArgumentError) as info:
        runinfo.check_output_size(hours)
    problem = info.value.problems[0]
    assert problem.field == "t_end/dt" and "GB" in problem.rule and "time unit" in problem.rule
    large = runinfo.output_estimate(lm, mv.constant(1.0, 10.0), t_end=600.0)
    assert runinfo.WARN_BYTES < large.bytes <= runinfo.LIMIT_BYTES
    note = runinfo.check_output_size(large)
    assert note is not None and "MB" in note and "600 s" in note


def test_bad_times_estimate_nothing(models: dict[str, LinearModel]) -> None:
    assert runinfo.output_estimate(models["3dof"], mv.cruise(1.0), dt=0.0).samples == 0


def test_run_record_carries_provenance(models: dict[str, LinearModel]) -> None:
    profile = mv.constant(1.0, 1.0)
    ds = api.simulate(models["3dof"], profile, dt=0.01)
    data = runinfo.run_record(ds, entry(ds, profile))
    assert data["design"]["name"] == "industrial-pod-v1" and len(data["design"]["sha256"]) == 64
    assert data["podsim_version"] and data["settings"]["solver"] == "exact"
    assert data["maneuver"]["name"] == "accelerating-constant"
    assert isinstance(data["warnings"], list)


def test_each_view_says_what_it_leaves_out(models: dict[str, LinearModel]) -> None:
    four = scope(models["4dof"])
    assert four.startswith("4dof view (OrcaPod form): body heave/pitch, front heave")
    assert "no cushions" in four and "no longitudinal freedoms" in four
    assert "no cushions" not in scope(models["7dof"])
    assert "no longitudinal freedoms" not in scope(models["7dof"])
    assert "20 cushions" in scope(models["3dof"])
    assert "MODEL.md" not in four + scope(models["3dof"]) + scope(models["7dof"])
