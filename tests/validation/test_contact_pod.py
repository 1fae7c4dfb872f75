"""Skids on the reference pod: resting on them below the lift-off speed (the weight balance
by hand), a rest that stays at rest, the run that continues through touchdown, and the
design rules of the skids section."""

from __future__ import annotations

import numpy as np
import pytest

from podsim.analysis import maneuvers as mv
from podsim.analysis.contact_measures import contact_measures, with_contact
from podsim.analysis.timeresponse import simulate
from podsim.api import size
from podsim.core.constants import G0
from podsim.core.errors import DesignError, SolverError
from podsim.models.nonlinear import build_nonlinear

SKIDS = {"protrusion": "0.5 mm", "stiffness": 7e8, "exponent": 1.0, "restitution": 0.8,
         "impact_speed": 0.01, "friction": 0.15, "slip_speed": 0.01}


@pytest.fixture(scope="module")
def design():  # type: ignore[no-untyped-def]
    return size("industrial-pod-v1").replace({"skids": SKIDS})


@pytest.mark.slow
def test_at_low_speed_the_skids_carry_what_the_cushions_cannot(design) -> None:  # type: ignore[no-untyped-def]
    """At 5 m/s (below the ~28 m/s lift-off) the static state rests on skids: cushion lifts
    at their gaps, EDS lifts and skid forces add up to the weight (to the iteration's 1e-10
    x the force scale), and the skids carry a sizeable part (the EDS share falls from 20 %
    to ~2.5 %)."""
    model = build_nonlinear(design, "3dof", start_speed=5.0)
    x0 = model.rest_state()
    n = model.linear.size
    q = x0[:n]
    dforce, _ = model.element_forces(q, model.speed)
    lifts = (dforce + model._f0)[0, model.gap_index]
    normal, friction, gap, _ = model.contact_forces(q, np.zeros(n), model.speed)
    weight = model.linear.total_mass * G0
    assert lifts.sum() + normal.sum() == pytest.approx(weight, rel=1e-8)
    assert normal.sum() > 0.05 * weight
    assert (gap < 0).any() and np.all(friction <= 0.0)
    # ... and from there the pod stays at rest while the speed holds (cruise).
    ds = simulate(model, mv.cruise(0.2), t_end=0.2, dt=0.01, x0=x0)
    drift = np.abs(ds["displacement"].values - q).max()
    assert drift < 1e-9  # static balance within ~1e-10 of the force scale, over ~1e8 N/m


@pytest.mark.slow
def test_braking_continues_through_touchdown(design) -> None:  # type: ignore[no-untyped-def]
    """0.5 g braking on the 3-DOF model: without skids the run stops at a touchdown; with
    them it runs to the end, a skid takes load, and its impact speed and sliding distance
    are measured (the sliding distance is at most the distance the pod travels). 0.1 s holds
    the first touchdown (~0.05 s) and the first impacts; the contact makes the stiff solver
    slow, so the run is no longer than that."""
    brake = mv.constant(0.5 * G0, 10.0, braking=True)
    bare = simulate(build_nonlinear(size("industrial-pod-v1"), "3dof"), brake, t_end=0.1, dt=1e-3)
    assert np.isfinite(bare.attrs["touchdown_time_s"])
    model = build_nonlinear(design, "3dof")
    ds = with_contact(simulate(model, brake, t_end=0.1, dt=1e-3), model)
    assert not np.isfinite(ds.attrs["touchdown_time_s"])
    assert not np.isnan(ds["displacement"].values).any()
    found = contact_measures(ds)
    assert found.peak_force > 0.0 and found.first_contact is not None
    assert found.impact_speed is not None and 0.0 < found.impact_speed < 0.1
    travelled = float(np.sum(model.speed + ds["profile_speed"].values) * 1e-3)
    for s in found.skids:
        assert s.sliding_distance <= travelled * (1 + 1e-9)
        if s.contact_duration > 0.0:  # work = mu N v: positive where it slides under load
            assert s.friction_work > 0.0


def test_skid_rules(design) -> None:  # type: ignore[no-untyped-def]
    """Both layouts or neither, and a skid that touches at the trim, are design errors; a
    design without skids loads as before."""
    with pytest.raises(DesignError):
        design.replace({"skids.positions": [{"x": 0.0, "y": 0.0, "clearance": "0.2 mm"}]})
    with pytest.raises(DesignError):
        design.replace({"skids.protrusion": None})
    deep = design.replace({"skids.protrusion": "0.9 mm"})  # below the 0.74 mm trim gap
    with pytest.raises(DesignError) as info:
        build_nonlinear(deep, "3dof")
    assert "at the trim" in str(info.value)
    assert size("industrial-pod-v1").skids is None


def test_without_skids_a_low_start_speed_has_no_rest(design) -> None:  # type: ignore[no-untyped-def]
    bare = size("industrial-pod-v1")
    with pytest.raises(SolverError):
        build_nonlinear(bare, "3dof", start_speed=5.0).rest_state()
