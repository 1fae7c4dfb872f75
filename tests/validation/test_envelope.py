"""The speed envelope: the bisection brackets the lift-off where the smallest cushion gap
crosses the stated clearance, a design that cannot levitate says so, bad arguments are
named."""

from __future__ import annotations

import math

import pytest

from podsim.analysis.envelope import speed_envelope, trim_at
from podsim.api import size
from podsim.core.errors import ArgumentError


@pytest.fixture(scope="module")
def design():  # type: ignore[no-untyped-def]
    return size("industrial-pod-v1")


@pytest.fixture(scope="module")
def envelope(design):  # type: ignore[no-untyped-def]
    return speed_envelope(design, samples=5, tol=0.1)


def test_liftoff_is_where_the_cushion_gap_reaches_the_clearance(design, envelope) -> None:  # type: ignore[no-untyped-def]
    """Just above the lift-off the pod levitates, one tolerance below it does not, and the
    smallest cushion gap there is the 0.5 mm clearance: the gap rises by ~15 um per m/s near
    the lift-off (measured), so within 0.1 m/s of it the gap is within 5 um of 0.5 mm."""
    v = envelope.liftoff_speed
    assert envelope.levitates and 20.0 < v < 40.0
    above, below = trim_at(design, v), trim_at(design, v - envelope.tolerance)
    assert above.levitates and not below.levitates
    assert above.min_cushion_gap == pytest.approx(0.5e-3, abs=5e-6)
    assert envelope.limiting == "cushion gap"
    assert envelope.range_low == v
    assert envelope.range_high == pytest.approx(1.2 * design.operating.speed)
    assert envelope.gaps_in_range == []


def test_curves_against_the_eds_speed_law(envelope) -> None:  # type: ignore[no-untyped-def]
    """Above the lift-off the arrays' gap hardly moves (< 1 mm), so the EDS share follows
    v^2 / (v^2 + v_t^2) of its high-speed value within the exp(-2 k dy) of that gap change
    (a few %); the drag is lift x v_t / v (MODEL.md §4) to the same accuracy, so
    drag x v / share is constant within it."""
    pts = [p for p in envelope.points if p.levitates]
    top = pts[-1]
    v_t = 13.687  # the preset's transition speed at its trim [m/s] (equilibrium)
    for p in pts:
        law = (p.speed**2 / (p.speed**2 + v_t**2)) / (top.speed**2 / (top.speed**2 + v_t**2))
        assert p.eds_share / top.eds_share == pytest.approx(law, rel=0.05)
        assert p.eds_drag * p.speed / p.eds_share == pytest.approx(
            top.eds_drag * top.speed / top.eds_share, rel=0.01)
    assert not envelope.points[0].levitates and envelope.points[0].message  # at rest


def test_a_design_that_never_levitates(design) -> None:  # type: ignore[no-untyped-def]
    """With half the supply pressure the cushions cannot carry their share at any speed."""
    weak = design.replace({"pads.main.supply_pressure": 0.5 * design.pads["main"].supply_pressure})
    env = speed_envelope(weak, samples=2, tol=1.0)
    assert env.liftoff_speed is None and not env.levitates
    assert env.range_low is None and env.range_high is None
    assert all(not p.levitates for p in env.points)
    assert env.to_dict()["liftoff_speed"] is None


@pytest.mark.parametrize(("name", "kwargs"), [
    ("cushion_gap", {"cushion_gap": 0.0}), ("magnet_gap", {"magnet_gap": -1.0}),
    ("max_speed", {"max_speed": math.inf}), ("tol", {"tol": 0.0}),
    ("samples", {"samples": 1})])
def test_bad_arguments_are_named(design, name: str, kwargs: dict) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ArgumentError) as info:
        speed_envelope(design, **kwargs)
    assert info.value.problems[0].field == name
