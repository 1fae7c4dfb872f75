"""The plenum cushions' pressure states in the nonlinear model: the nonlinear volume dynamics
against their own linearisation (the law's E, G, g_h, w), the nonlinear model's tangent against
the dynamic linear view (a different realisation of the same K(s)), and what the states change
on a pad on a mount."""

from __future__ import annotations

import numpy as np
import pytest
from presets import equilibrium

from podsim.analysis import maneuvers as mv
from podsim.analysis.timeresponse import simulate
from podsim.equilibrium import Equilibrium
from podsim.forces.plenum import PlenumCushion
from podsim.models.nonlinear import NonlinearSystem, build_nonlinear
from podsim.models.views import build

G = 9.80665


@pytest.fixture(scope="module", params=["industrial-pod-v1", "industrial-pod"])
def eq(request: pytest.FixtureRequest) -> Equilibrium:
    return equilibrium(request.param)


def fd_jacobian(f, x0: np.ndarray, steps: np.ndarray) -> np.ndarray:  # type: ignore[no-untyped-def]
    cols = []
    for j, h in enumerate(steps):
        e = np.zeros_like(x0)
        e[j] = h
        cols.append((f(x0 + e) - f(x0 - e)) / (2 * h))
    return np.column_stack(cols)


def test_pressure_rates_vanish_at_the_trim_and_linearise_to_the_law(eq: Equilibrium) -> None:
    """At the steady pressures the rates are zero (to the root solver's 1e-12 relative
    residual, times p/tau ~ 1e7 Pa/s: < 1e-3 Pa/s); their central differences equal
    E^-1 G, E^-1 g_h and -E^-1 w of the law (the linear K(s) behind every linear view). The
    rates are smooth at the trim (every orifice flows one way); steps of 1e-6 of each
    variable's scale give ~1e-10 truncation, so 1e-6 relative is a tight check."""
    c = eq.parts.cushions[0]
    law = c.model
    assert isinstance(law, PlenumCushion)
    amb, ps, h = eq.parts.ambient, c.supply_pressure, eq.cushions[0].gap
    pb, pc = (float(p) for p in law.trim_pressures(ps, h, amb))
    rates = np.ravel(law.pressure_rates(ps, pb, pc, h, 0.0, amb))
    assert np.abs(rates).max() < 1e-3

    def f(x: np.ndarray) -> np.ndarray:
        return np.ravel(law.pressure_rates(ps, x[0], x[1], x[2], x[3], amb))

    jac = fd_jacobian(f, np.array([pb, pc, h, 0.0]), np.array([1e-2, 1e-2, 1e-9, 1e-6]))
    sol = law._solve(np.array([ps]), np.array([h]), amb)
    e, w, _ = law._matrices(sol, amb)
    np.testing.assert_allclose(jac[:, :2], sol.jac[0] / e[0][:, None], rtol=1e-6)
    np.testing.assert_allclose(jac[:, 2], sol.g_h[0] / e[0], rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(jac[:, 3], -w[0] / e[0], rtol=1e-6, atol=1e-12)
    assert float(law.lift_at(pb, pc, amb)) == pytest.approx(eq.cushions[0].force, rel=1e-9)


def test_pressure_jacobian_is_the_slope_of_the_rates_away_from_the_trim(eq: Equilibrium
                                                                         ) -> None:
    """At a strained state (pressures off their steady values, the gap at 60 %, the gap
    closing at 1 mm/s) the law's analytic slopes equal central differences of its rates
    (the stiff solver's Jacobian; 1e-6 relative, as above)."""
    c = eq.parts.cushions[0]
    law = c.model
    assert isinstance(law, PlenumCushion)
    amb, ps, h = eq.parts.ambient, c.supply_pressure, eq.cushions[0].gap
    pb, pc = (float(p) for p in law.trim_pressures(ps, h, amb))
    x1 = np.array([1.02 * pb, 0.97 * pc, 0.6 * h, -1e-3])

    def f(x: np.ndarray) -> np.ndarray:
        return np.ravel(law.pressure_rates(ps, x[0], x[1], x[2], x[3], amb))

    jac = fd_jacobian(f, x1, np.array([1e-2, 1e-2, 1e-10, 1e-6]))
    bb, bc, cb, cc, ch, cr = (float(a) for a in law.pressure_jacobian(ps, *x1, amb))
    np.testing.assert_allclose(jac, [[bb, bc, 0.0, 0.0], [cb, cc, ch, cr]], rtol=1e-6,
                               atol=1e-9)


def test_reverse_flow_through_the_slot_and_the_inlet() -> None:
    """A cavity pushed above the body pressure sends air back through the slot (the rate of
    p_b rises, that of p_c falls), and a body above the supply back out of the inlet: the
    two-way orifice law, antisymmetric in its two pressures."""
    law = PlenumCushion(body_radius=0.6, plate_radius=0.55, lateral_gap=3e-3,
                        inlet_diameter=0.05, body_depth=0.01, cavity_depth=1e-3)
    from podsim.forces.gas import Ambient

    amb = Ambient(pressure=100.0, temperature=293.15)
    ps = 10_000.0
    up, _ = law.pressure_rates(ps, 9_000.0, 9_500.0, 1e-3, 0.0, amb)
    down, _ = law.pressure_rates(ps, 9_000.0, 8_500.0, 1e-3, 0.0, amb)
    assert float(up) > float(down)
    back, _ = law.pressure_rates(ps, 11_000.0, 10_000.0, 1e-3, 0.0, amb)
    assert float(back) < 0.0


@pytest.mark.parametrize("view", ["3dof", "7dof"])
def test_tangent_has_the_eigenvalues_of_the_dynamic_view(eq: Equilibrium, view: str) -> None:
    """The nonlinear model with pressure states, linearised at the trim by central
    differences, has the eigenvalues of the dynamic linear view, which realises the same
    K(s) in shifted pressure coordinates (PlenumCushion.state_space). Its analytic tangent
    (NonlinearSystem.jacobian at the trim, given to the stiff solver) equals the differences.
    Tolerance
    1e-5 of the largest eigenvalue: the differences of the gap laws carry ~1e-8 relative
    error, the eigen-solve amplifies it by the eigenvector condition (~1e2)."""
    model = build_nonlinear(eq, view, drag=False, tabulated=False)
    assert model.pressures is not None
    n, size = model.linear.size, model.state_size
    system = NonlinearSystem(model, mv.cruise(1.0))
    scale = np.concatenate([np.full(2 * n, 1e-9), np.full(size - 2 * n, 1e-8)])
    jac = fd_jacobian(lambda x: system.derivative(0.0, x, 0.0), np.zeros(size), scale)
    lam = np.linalg.eigvals(jac)
    ref = np.linalg.eigvals(build(eq, view).state_space()[0])
    top = np.abs(ref).max()
    assert lam.size == ref.size
    for x in ref:
        assert np.abs(lam - x).min() < 1e-5 * top
    np.testing.assert_allclose(system.jacobian(0.0, np.zeros(size)), jac, rtol=0,
                               atol=1e-5 * np.abs(jac).max())


def test_the_trim_is_a_rest_point_with_the_pressures() -> None:
    """A cruise run with pressure states stays at rest: the trim pressures balance the flows
    and the forces (to the equilibrium's tolerance: under 1 nm over 1 s)."""
    model = build_nonlinear(equilibrium("industrial-pod"), "7dof")
    ds = simulate(model, mv.cruise(1.0), t_end=1.0, dt=1e-2)
    assert np.abs(ds["displacement"].values).max() < 1e-9


def test_the_pressure_states_damp_the_mounted_pad_that_c0_would_excite() -> None:
    """The reference pod's restrictive plenum has c(0) < 0 (pneumatic hammer at low
    frequency), yet its pads on their mounts are damped: at the pad's bounce (~20 Hz with the
    cavity's frozen-flow stiffness) the pressures lag so that K(i omega) dissipates. The
    quasi-static nonlinear model, which carries c(0) at every frequency, lets the pads ring
    up within a few tens of milliseconds; with the pressure states a 0.5 g braking step
    leaves every gap open. Both on the same design, so the difference is the cushion model."""
    eq = equilibrium("industrial-pod")
    assert min(c.damping for c in eq.cushions) < 0.0
    brake = mv.constant(0.5 * G, 10.0, braking=True)
    quasi = simulate(build_nonlinear(eq, "7dof", cushions="quasi-static"), brake,
                     t_end=0.1, dt=1e-3)
    assert np.isfinite(quasi.attrs["touchdown_time_s"])
    dyn = simulate(build_nonlinear(eq, "7dof"), brake, t_end=0.1, dt=1e-3)
    assert not np.isfinite(dyn.attrs["touchdown_time_s"])
    gap = dyn["gap"].values
    assert np.nanmin(gap / gap[0]) > 0.5
