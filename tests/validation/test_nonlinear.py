"""The nonlinear (gap-force-law) model against the linear view, finite differences, the
force laws themselves, and its own small-amplitude limit."""

from __future__ import annotations

import math

import numpy as np
import pytest
from presets import equilibrium

from podsim.analysis import maneuvers as mv
from podsim.analysis.measures import measures
from podsim.analysis.timeresponse import simulate
from podsim.core.errors import ArgumentError
from podsim.equilibrium import Equilibrium
from podsim.models.nonlinear import TOUCHDOWN_GAP, NonlinearModel, build_nonlinear
from podsim.models.views import build

G = 9.80665


@pytest.fixture(scope="module", params=["industrial-pod-v1", "asymmetric-pod"])
def eq(request: pytest.FixtureRequest) -> Equilibrium:
    return equilibrium(request.param)


def jacobian(model: NonlinearModel, n: int, h: float = 1e-8) -> np.ndarray:
    """Central differences of the internal force in q at the trim, at cruise speed."""
    out = np.zeros((n, n))
    zero = np.zeros(n)
    for j in range(n):
        e = np.zeros(n)
        e[j] = h
        f_plus = model.internal_force(e, zero, model.speed)[0]
        f_minus = model.internal_force(-e, zero, model.speed)[0]
        out[:, j] = (f_plus - f_minus) / (2 * h)
    return out


@pytest.mark.parametrize("view", ["3dof", "7dof"])
def test_linearisation_is_the_linear_view(eq: Equilibrium, view: str) -> None:
    """d(internal force)/dq at the trim is -K of the linear view. With the laws themselves
    (tabulated=False) the only error is the central difference's: h^2 f''' / 6 with h = 10 nm
    on gaps of ~1 mm, ~1e-9 relative; 1e-6 leaves room and still catches any wrong term
    (the smallest element's k J J^T is ~1e-2 of K's largest entry)."""
    model = build_nonlinear(eq, view, drag=False, tabulated=False)
    k = model.linear.K
    np.testing.assert_allclose(-jacobian(model, k.shape[0]), k, rtol=0,
                               atol=1e-6 * np.abs(k).max())


def test_the_drag_adds_only_the_gap_drag_coupling(eq: Equilibrium) -> None:
    """With the drag, the extra terms are dD/dgap couplings of the module heave into the surge
    rows, absent from the linear view (which has no drag); nothing else changes."""
    with_drag = build_nonlinear(eq, "7dof", tabulated=False)
    without = build_nonlinear(eq, "7dof", drag=False, tabulated=False)
    n = with_drag.linear.size
    extra = jacobian(with_drag, n) - jacobian(without, n)
    labels = with_drag.linear.labels
    surge = [labels.index(x) for x in ("front_surge", "rear_surge")]
    others = [i for i in range(n) if i not in surge]
    assert np.abs(extra[others]).max() <= 1e-9 * np.abs(with_drag.linear.K).max()
    assert np.abs(extra[surge]).max() > 0.0  # the coupling is there
    assert np.abs(extra).max() < 1e-3 * np.abs(with_drag.linear.K).max()


def test_cushion_table_matches_the_law(eq: Equilibrium) -> None:
    """The spline (2,000 points in log gap) against the plenum law: lift within 1e-6 and
    stiffness -dF/dh within 1e-3 over 0.5 um to 5 mm (measured 5e-8 and 2e-5)."""
    model = build_nonlinear(eq, "7dof")
    for pad, (spline, _top) in model._tables.items():
        c0 = model._cushions[pad][0][1]
        gaps = np.geomspace(5e-7, 5e-3, 3001)
        state = c0.model.evaluate(c0.supply_pressure, gaps, model._ambient)
        np.testing.assert_allclose(spline(np.log(gaps)), state.lift, rtol=1e-6)
        np.testing.assert_allclose(-spline(np.log(gaps), 1) / gaps, state.stiffness, rtol=1e-3)


def test_plenum_cushion_softens_as_the_gap_closes(eq: Equilibrium) -> None:
    """Why the nonlinear model touches down where the linear one does not: the lift of the
    paper's plenum cushion saturates at the supply pressure as the gap closes (no flow, no
    lip loss), so its stiffness falls from ~0.8 MN/m at the trim to ~0.1 MN/m at 0.1 mm."""
    c = eq.parts.cushions[0]
    state = c.model.evaluate(c.supply_pressure, np.array([1e-4, 1e-3]), eq.parts.ambient)
    assert state.stiffness[0] < 0.3 * state.stiffness[1]


@pytest.mark.parametrize("cushions", ["quasi-static", "dynamic"])
def test_small_maneuvers_converge_to_the_linear_response(eq: Equilibrium, cushions: str
                                                         ) -> None:
    """The nonlinear minus the linear response shrinks in proportion to the amplitude (the
    first neglected term is quadratic in q, so relative to q it is linear in a): 10 times
    smaller a gives 10 times smaller relative difference, within 20 %. Each cushion form
    against the linear view of the same form (the static law with c(0), or the pressure
    states)."""
    model = build_nonlinear(eq, "7dof", drag=False, cushions=cushions)
    lin = build(eq, "7dof", cushions=cushions)
    rel = []
    for a in (0.01 * G, 0.001 * G):
        p = mv.constant(a, 1.0)
        q_nl = simulate(model, p, t_end=1.5, dt=1e-3)["displacement"].values
        q_l = simulate(lin, p, t_end=1.5, dt=1e-3)["displacement"].values
        rel.append(float(np.max(np.abs(q_nl - q_l)) / np.max(np.abs(q_l))))
    assert rel[1] < 0.01
    assert rel[0] / rel[1] == pytest.approx(10.0, rel=0.2)


def test_quasi_static_balances_the_load(eq: Equilibrium) -> None:
    model = build_nonlinear(eq, "7dof")
    # 0.2 g, not 0.3 g: with the drive at the array-track interface the asymmetric pod's
    # quasi-static gaps close at 0.3 g (0.23 mm left at 0.2 g).
    a = np.array([0.1 * G, 0.2 * G, -0.1 * G])
    v = np.full(3, model.speed)
    q = model.quasi_static(a, v)
    r = model.internal_force(q, np.zeros_like(q), v) + np.outer(a, model.linear.b)
    assert np.abs(r).max() < 1e-6 * np.abs(model.linear.b).max() * G
    # ... and tends to the linear static deflection as a -> 0: K^+ b a, O(a^2) off.
    small = model.quasi_static(np.array([1e-3 * G]), np.array([model.speed]))[0]
    expect = simulate(model.linear, mv.constant(1e-3 * G, 1.0), t_end=1.0,
                      dt=0.5)["quasi_static"]
    np.testing.assert_allclose(small, expect.values[0], rtol=0,
                               atol=2e-3 * np.abs(expect.values[0]).max())


def test_braking_touches_down_and_stops_there(eq: Equilibrium) -> None:
    model = build_nonlinear(eq, "7dof")
    ds = simulate(model, mv.constant(0.5 * G, 10.0, braking=True), t_end=15.0)
    hit = ds.attrs["touchdown_time_s"]
    assert math.isfinite(hit) and hit < 1.0
    t = ds["time"].values
    assert np.isnan(ds["displacement"].values[t > hit + 1e-3]).all()
    assert not np.isnan(ds["displacement"].values[t < hit]).any()
    found = measures(ds)
    assert found.touchdown is True and found.touchdown_time == hit
    assert found.min_cushion_gap == pytest.approx(TOUCHDOWN_GAP)
    assert all(v is None for v in found.settling_time.values() if v != 0.0)
    # The gaps just before the event approach the floor from above.
    alive = ~np.isnan(ds["gap"].values[:, 0])
    assert np.nanmin(ds["gap"].values[alive]) > TOUCHDOWN_GAP


def test_the_linear_model_is_optimistic_about_the_default_design() -> None:
    """The linear 7-DOF model keeps a 0.16 mm cushion margin through the 0.4 g accelerating
    S-curve; with the plenum law's softening the nonlinear model touches down (measured 1.83 s
    in), and the 0.4 g braking S-curve touches down about 1 s in (0.95 s). A finding,
    asserted as found. (It was shown at 0.5 g, 0.26 mm against 7 um, while the drive acted at
    the link attachment; with the drive at the array-track interface the linear model touches
    down at 0.5 g too, -0.24 mm.)"""
    model = build_nonlinear(equilibrium("industrial-pod-v1"), "7dof")
    lin_gap = float(simulate(model.linear, mv.scurve(0.4 * G, 10.0))["gap"].min())
    nl = simulate(model, mv.scurve(0.4 * G, 10.0), t_end=15.0)
    assert lin_gap > 1e-4
    assert 1.0 < nl.attrs["touchdown_time_s"] < 3.0
    brake = simulate(model, mv.scurve(0.4 * G, 10.0, braking=True), t_end=15.0)
    assert 0.5 < brake.attrs["touchdown_time_s"] < 3.0


def test_exact_solver_refuses_a_nonlinear_model(eq: Equilibrium) -> None:
    with pytest.raises(ArgumentError) as info:
        simulate(build_nonlinear(eq, "7dof"), mv.cruise(1.0), solver="exact")
    assert info.value.problems[0].field == "solver"


def test_cruise_stays_at_rest(eq: Equilibrium) -> None:
    """Exactly at rest with the quasi-static cushions (f(0) = 0 by construction); with the
    pressure states the trim pressures are the root solver's (relative residual ~1e-12), so
    their rates at the trim are ~1e-10 Pa/s, not zero, and the pod drifts by < 1e-12 m."""
    ds = simulate(build_nonlinear(eq, "7dof", cushions="quasi-static"), mv.cruise(2.0),
                  t_end=2.0)
    assert np.abs(ds["displacement"].values).max() == 0.0
    ds = simulate(build_nonlinear(eq, "7dof"), mv.cruise(2.0), t_end=2.0)
    assert np.abs(ds["displacement"].values).max() < 1e-12


def test_linear_path_unchanged_by_the_generalisation(eq: Equilibrium) -> None:
    """The nonlinear model's linear view runs on the exact path as before."""
    lin = build(eq, "7dof")
    ds = simulate(lin, mv.constant(0.5 * G, 10.0))
    assert ds.attrs["nonlinear"] == 0 and ds.attrs["solver"] == "exact"
