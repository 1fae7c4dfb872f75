"""A sweep point's measures are the same numbers the single-design commands give.

The sweep computes each point through its own path (a changed design, sized, trimmed, then
the groups it needs); here each group is compared with the public function that computes the
same thing for one design: ``podsim.check`` (the trim criteria), ``podsim.modes``,
``podsim.simulate`` with the fitness module's gap reduction. Equality is exact (the same
arithmetic in the same order), except where noted.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

import podsim
from podsim.sweep.evaluate import evaluate_point, point_inputs
from podsim.sweep.spec import sweep_spec

DESIGN = "industrial-pod-v1"  # rigid pads: the cheapest of the presets to measure


def _spec(**extra: Any) -> Any:
    data: dict[str, Any] = {
        "design": DESIGN,
        "measures": ["trim", "modes", "maneuver"],
        "constraints": ["load_reserve", "stiffness_ratio", "cushion_gap"],
        "sample": {"method": "list"},
        "parameter": [{"path": "cushions.pad.inlet_diameter", "values": ["100 mm"]},
                      {"path": "maneuver.mean_accel", "values": ["0.4 g"]}],
        "maneuver": {"profile": "scurve", "braking": True, "model": "linear", "t_end": 12},
    }
    data.update(extra)
    return sweep_spec(data)


@pytest.fixture(scope="module")
def point() -> tuple[Any, dict[str, Any]]:
    s = _spec()
    return s, evaluate_point(s, [0.1, 0.4 * 9.80665])


def test_the_point_names_the_changed_design_and_maneuver(point: Any) -> None:
    s, _out = point
    design, maneuver, spectrum, seed = point_inputs(s, [0.1, 0.4 * 9.80665])
    assert design.cushions.pad.inlet_diameter == 0.1
    assert maneuver.mean_accel == 0.4 * 9.80665 and maneuver.braking
    assert (spectrum, seed) == ("german-low", 1)


def test_trim_measures_equal_the_checks_values(point: Any) -> None:
    s, out = point
    design, *_ = point_inputs(s, [0.1, 0.4 * 9.80665])
    off = {n: {"on": False} for n in ("cushion_gap", "magnet_gap", "comfort_vertical",
                                       "comfort_total", "comfort_nmv", "guideway_gap",
                                       "guideway_comfort", "modal_damping")}
    verdict = podsim.check(design, off)
    for c in verdict.checks:
        assert out[c.criterion] == c.value, c.criterion
    eq = podsim.solve_equilibrium(design)
    assert out["air_flow"] == eq.air_mass_flow
    assert out["eds_share"] == eq.eds_load_share


def test_modes_equal_podsim_modes(point: Any) -> None:
    s, out = point
    design, *_ = point_inputs(s, [0.1, 0.4 * 9.80665])
    result = podsim.modes(design, "7dof")
    flexible = [m for m in result.modes if not m.rigid][:6]
    assert np.array_equal(out["frequency"], [m.frequency_hz for m in flexible])


def test_linear_maneuver_equals_simulate(point: Any) -> None:
    from podsim.analysis.passengers import cabin_points
    from podsim.fitness.measure import maneuver_gaps

    s, out = point
    design, *_ = point_inputs(s, [0.1, 0.4 * 9.80665])
    explicit = podsim.explicit(design)[0]
    ds = podsim.simulate(explicit, podsim.maneuvers.scurve(0.4 * 9.80665, 10.0, braking=True),
                         t_end=12.0, passengers=cabin_points(explicit))
    gaps = maneuver_gaps("x", ds)
    assert out["cushion_gap"] == gaps.cushion_ratio
    assert out["min_cushion_gap"] == gaps.cushion_gap
    # the margins: (value - limit) / limit of each constraint, the smallest, feasibility
    assert out["margin_cushion_gap"] == pytest.approx((gaps.cushion_ratio - 0.4) / 0.4,
                                                      rel=1e-12)
    heave = ds["displacement"].sel(dof="body_heave").values
    assert out["peak_heave"] == np.max(np.abs(heave - heave[0]))
    accel = ds["acceleration"].sel(dof="body_pitch").values
    assert out["peak_pitch_accel"] == np.max(np.abs(accel))
    margins = [out[f"margin_{c}"] for c in ("load_reserve", "stiffness_ratio", "cushion_gap")]
    assert out["margin"] == min(margins)
    assert out["feasible"] == float(min(margins) >= 0)


def test_a_design_that_cannot_be_built_raises_for_the_sweep_to_record() -> None:
    s = _spec(parameter=[{"path": "magnets.eds_share", "values": [0.95]}])
    with pytest.raises(podsim.DesignError):
        evaluate_point(s, [0.95])


def test_only_the_groups_asked_for_are_measured() -> None:
    s = _spec(measures=["trim"], constraints=[])
    out = evaluate_point(s, [0.1, 0.4 * 9.80665])
    assert "cushion_gap" not in out and "margin" not in out
    assert not math.isnan(out["trim_magnet_gap"])


@pytest.mark.slow
def test_the_checks_maneuvers_give_the_checks_gap_and_comfort_values() -> None:
    """With the [maneuver] defaults (the check's eight maneuvers, nonlinear) the sweep's gap
    and comfort measures are podsim check's values: the worst over its maneuvers."""
    s = _spec(parameter=[{"path": "cushions.pad.inlet_diameter", "values": ["100 mm"]}],
              measures=["maneuver"], maneuver={}, constraints=["cushion_gap"])
    out = evaluate_point(s, [0.1])
    design, *_ = point_inputs(s, [0.1])
    keep = ("cushion_gap", "magnet_gap", "comfort_vertical", "comfort_total", "comfort_nmv")
    from podsim.fitness.criteria import SPECS

    verdict = podsim.check(design, {n: {"on": n in keep} for n in SPECS})
    for name in keep:
        found = [c.value for c in verdict.checks if c.criterion == name]
        assert len(found) == 8, name
        values = [v for v in found if v is not None]  # unmeasured: left out of the worst
        worst = min(values) if SPECS[name].sense == "min" else max(values)
        assert out[name] == worst, name
