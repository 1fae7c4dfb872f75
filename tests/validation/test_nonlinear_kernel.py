"""The one-state right-hand side of the nonlinear runs (StateRates, PressureRates) against
the vectorised laws it folds together (GapForces, the plenum law itself), and the LSODA
driver (ODEPACK's odeint) against solve_ivp's LSODA and the exact linear path."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from presets import equilibrium

from podsim.analysis import maneuvers as mv
from podsim.analysis.lsoda import LsodaSolver
from podsim.analysis.simulation import simulate_nonlinear
from podsim.analysis.timeresponse import SOLVERS, StateSpace, simulate
from podsim.core.constants import G0
from podsim.core.errors import SolverError
from podsim.models.nonlinear import NonlinearModel, NonlinearSystem, build_nonlinear
from podsim.models.views import build

CASES = [("industrial-pod-v1", {"cushions": "quasi-static"}), ("industrial-pod", {}),
         ("industrial-pod", {"speed": "fixed"}),
         ("industrial-pod", {"eds_damping": "speed", "start_speed": 150.0}),
         ("asymmetric-pod", {})]


def general(system: NonlinearSystem, t: float, x: np.ndarray, a: float) -> np.ndarray:
    """x' from the model's own vectorised evaluation: internal force (GapForces), the
    pressures' lift and rates (the plenum law, cushion by cushion group)."""
    model = system.model
    n = model.linear.size
    sp = np.array([system.speed(t)])
    m_inv = np.linalg.inv(model.linear.M)
    q, v, y = x[None, :n], x[None, n:2 * n], x[None, 2 * n:]
    if model.pressures is None:
        f = model.internal_force(q, v, sp)[0]
        return np.concatenate([x[n:], m_inv @ (f + model.linear.b * a)])
    f = model.internal_force(q, v, sp, y)[0]
    return np.concatenate([x[n:2 * n], m_inv @ (f + model.linear.b * a),
                           model.pressure_rates(q, v, y)[0]])


def strained(model: NonlinearModel, rng: np.random.Generator) -> np.ndarray:
    """A state whose gaps move by up to ~40 % of the smallest trim gap, with velocities and
    pressure states off the trim."""
    lin = model.linear
    n = lin.size
    gap0 = min(lin.elements[i].gap for i in model.gap_index)
    reach = np.abs(lin.rows[model.gap_index]).max(axis=0)
    unit = 0.4 * gap0 / np.where(reach > 0, reach, 1.0) / np.sqrt(n)
    x = np.zeros(model.state_size)
    x[:n] = rng.uniform(-1, 1, n) * unit
    x[n:2 * n] = rng.uniform(-1, 1, n) * unit * 20.0
    x[2 * n:] = rng.normal(size=model.state_size - 2 * n) * 0.02
    return x


@pytest.mark.parametrize(("preset", "options"), CASES)
def test_one_state_rates_are_the_vectorised_laws(preset: str, options: dict) -> None:
    """On 20 strained states and times the folded right-hand side equals the general one to
    1e-12 of its largest entry (the same expressions, summed in another order: round-off
    ~1e-15; the spline's interval found by arithmetic instead of a search gives the same
    cubic, C2 at the knots), and so does its Jacobian; ``derivative_event`` adds the
    touchdown function of the same state."""
    model = build_nonlinear(equilibrium(preset), "7dof", **options)
    system = NonlinearSystem(model, mv.scurve(0.4 * G0, 10.0, braking=True))
    assert system._rates is not None
    searched = dataclasses.replace(system._rates, lookup=())
    rng = np.random.default_rng(7)
    for _ in range(20):
        x, t, a = strained(model, rng), float(rng.uniform(0, 12)), float(rng.normal() * 3)
        want = general(system, t, x, a)
        got, event = system.derivative_event(t, x, a)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * np.abs(want).max())
        np.testing.assert_allclose(searched(x, a, system.speed(t)), want, rtol=0,
                                   atol=1e-12 * np.abs(want).max())
        assert event == pytest.approx(system.touchdown(t, x), rel=0, abs=1e-15)
        jac = system.jacobian(t, x)
        saved = system._rates
        object.__setattr__(system, "_rates", None)  # the general Jacobian of the same laws
        try:
            ref = system.jacobian(t, x)
        finally:
            object.__setattr__(system, "_rates", saved)
        np.testing.assert_allclose(jac, ref, rtol=0, atol=1e-12 * np.abs(ref).max())


def test_pressure_rates_and_slopes_are_the_plenum_law() -> None:
    """All cushions in one pass against the law's pressure_rates and pressure_jacobian
    (through CushionPressures, one call per law) on 200 random states: pressures off the
    trim by +-5 % of the supply (slot and inlet flowing either way), gaps from -20 % (the
    edge shut) to 200 % of the trim's, some pressures equal (the infinite slope taken as
    zero). The same formulas, so round-off only: 1e-13 of the largest entry."""
    model = build_nonlinear(equilibrium("industrial-pod"), "7dof")
    p = model.pressures
    assert p is not None
    k = len(p.names)
    gap0 = np.array([model.linear.elements[int(i)].gap for i in p.columns])
    rng = np.random.default_rng(3)
    for trial in range(200):
        y = rng.normal(size=2 * k) * 0.05
        gap = gap0 * rng.uniform(-0.2, 2.0, k)
        if trial % 4 == 0:
            y[1::2][:3] = y[0::2][:3]  # body and cavity pressures equal (p0 permitting)
            y[0] = 0.0
        rate = rng.normal(size=k) * 1e-2
        want = p.rates(y[None], gap[None], rate[None])[0]
        np.testing.assert_allclose(p.kernel(y, gap, rate), want, rtol=0,
                                   atol=1e-13 * np.abs(want).max())
        a_yy, a_yh, a_yr = p.state_jacobian(y, gap, rate)
        blocks, ch, cr = p.kernel.jacobian(y, gap, rate)
        got = np.zeros_like(a_yy)
        for j in range(k):
            got[2 * j:2 * j + 2, 2 * j:2 * j + 2] = blocks[j]
        np.testing.assert_allclose(got, a_yy, rtol=0, atol=1e-13 * np.abs(a_yy).max())
        np.testing.assert_allclose(ch, np.diag(a_yh[1::2]), rtol=0,
                                   atol=1e-13 * np.abs(a_yh).max())
        np.testing.assert_allclose(cr, np.diag(a_yr[1::2]), rtol=0,
                                   atol=1e-13 * np.abs(a_yr).max())
        assert not a_yh[0::2].any() and not a_yr[0::2].any()


def test_the_driver_against_the_exact_linear_path() -> None:
    """LSODA through ODEPACK's driver on the linear 7-DOF view (pressure states included)
    against the exact matrix exponential: an independent method. At rtol 1e-9 the global
    error is a few 1e-9 of the peak; 1e-7 holds it with margin and catches any output
    taken at the wrong time (one 0.5 ms sample off is ~1e-2 of the peak)."""
    lin = build(equilibrium("industrial-pod"), "7dof")
    profile = mv.scurve(0.5 * G0, 10.0, braking=True)
    times = np.linspace(0.0, 12.0, 24001)
    exact = simulate(lin, profile, t_end=12.0, dt=5e-4)["displacement"].values
    states, info = LsodaSolver().solve(StateSpace.from_model(lin), profile, times,
                                       np.zeros(lin.state_size))
    assert info == {}
    q = states[:, :lin.size]
    peak = np.abs(exact).max(axis=0)
    assert np.max(np.abs(q - exact) / peak) < 1e-7


@pytest.mark.parametrize(("preset", "profile"),
                         [("industrial-pod-v1", mv.scurve(0.5 * G0, 10.0)),
                          ("industrial-pod-v1", mv.constant(0.5 * G0, 10.0, braking=True)),
                          ("industrial-pod", mv.constant(0.5 * G0, 10.0, braking=True))])
def test_the_driver_stops_where_solve_ivp_does(preset: str, profile: mv.Profile) -> None:
    """The same LSODA through odeint and through solve_ivp, the touchdown located by the same
    solve_ivp event: the same touchdown element, its time within 1e-6 s (measured ~1e-11 s:
    both runs agree to ~1e-9 of the peak, the gap closes at ~mm/s) and the same samples cut
    (rows after it NaN); the states before it within 1e-7 of each DOF's peak (two runs at
    rtol 1e-9 on different step sequences). The quasi-static model without mounts touches
    down within 2 s at 0.5 g; the reference pod's dynamic model does not."""
    model = build_nonlinear(equilibrium(preset), "7dof",
                            cushions="quasi-static" if preset.endswith("v1") else "dynamic")
    system = NonlinearSystem(model, profile)
    times = np.linspace(0.0, 3.0, 3001)
    x0 = np.zeros(model.state_size)
    got, info = LsodaSolver().solve(system, profile, times, x0)
    want, ref = SOLVERS["lsoda"].solve(system, profile, times, x0)
    assert set(info) == set(ref)
    if ref:
        assert info["touchdown_element"] == ref["touchdown_element"]
        assert info["touchdown_time_s"] == pytest.approx(ref["touchdown_time_s"], abs=1e-6)
    np.testing.assert_array_equal(np.isnan(got[:, 0]), np.isnan(want[:, 0]))
    alive = ~np.isnan(want[:, 0])
    n = model.linear.size
    peak = np.abs(want[alive, :n]).max(axis=0)
    assert np.max(np.abs(got[alive, :n] - want[alive, :n]) / peak) < 1e-7


class _FalseAlarm:
    """A system whose event reads negative at one right-hand-side call only (a trial stage
    past the touchdown that the accepted solution never reaches)."""

    def __init__(self, inner: NonlinearSystem, at: int) -> None:
        self.inner, self.at, self.calls = inner, at, 0
        self.jacobian = inner.jacobian

    def derivative(self, t: float, x: np.ndarray, a: float) -> np.ndarray:
        return self.inner.derivative(t, x, a)

    def touchdown(self, t: float, x: np.ndarray) -> float:
        self.calls += 1
        return -1.0 if self.calls == self.at else 1.0

    def closest(self, x: np.ndarray) -> str:
        return self.inner.closest(x)


def test_a_false_alarm_costs_a_window_and_nothing_else() -> None:
    """After a call past the touchdown that the run never reaches, the run goes on: no
    touchdown, every sample, the same states as without the alarm to 1e-7 of the peak (the
    restart after the window is a second LSODA run at rtol 1e-9)."""
    model = build_nonlinear(equilibrium("industrial-pod"), "7dof")
    profile = mv.linear(0.3 * G0, 2.0)
    times = np.linspace(0.0, 2.0, 2001)
    x0 = np.zeros(model.state_size)
    clean, _ = LsodaSolver().solve(NonlinearSystem(model, profile), profile, times, x0)
    alarm = _FalseAlarm(NonlinearSystem(model, profile), at=300)
    got, info = LsodaSolver().solve(alarm, profile, times, x0)
    assert alarm.calls > 300 and info == {}
    assert np.isfinite(got).all()
    n = model.linear.size
    peak = np.abs(clean[:, :n]).max(axis=0)
    assert np.max(np.abs(got[:, :n] - clean[:, :n]) / peak) < 1e-7


class _Refusing:
    """A linear system whose right-hand side refuses states after ``t_stop``."""

    def __init__(self, system: StateSpace, t_stop: float) -> None:
        self.system, self.t_stop = system, t_stop
        self.jacobian = system.jacobian

    def derivative(self, t: float, x: np.ndarray, a: float) -> np.ndarray:
        if t > self.t_stop:
            raise SolverError("the state leaves the law's range")
        return self.system.derivative(t, x, a)


def test_a_law_that_refuses_a_state_ends_the_run_as_before() -> None:
    """A force law's error (e.g. a gap beyond its table) inside ODEPACK's loop is raised from
    the solve_ivp window, as the solve_ivp path raises it."""
    lin = build(equilibrium("industrial-pod-v1"), "7dof", cushions="quasi-static")
    system = _Refusing(StateSpace.from_model(lin), 0.5)
    profile = mv.constant(0.1 * G0, 1.0)
    times = np.linspace(0.0, 1.0, 1001)
    with pytest.raises(SolverError, match="leaves the law's range"):
        LsodaSolver().solve(system, profile, times, np.zeros(lin.state_size))


def test_a_nonlinear_run_is_the_solve_ivp_run() -> None:
    """podsim's nonlinear run (simulate_nonlinear: the odeint driver) gives the dataset of
    timeresponse.simulate's solve_ivp run: the same variables and attributes, every value
    within 1e-7 of its peak."""
    model = build_nonlinear(equilibrium("industrial-pod"), "7dof")
    profile = mv.linear(0.4 * G0, 1.0, braking=True)
    fast = simulate_nonlinear(model, profile, t_end=1.5, dt=1e-3)
    ref = simulate(model, profile, t_end=1.5, dt=1e-3)
    assert set(fast.data_vars) == set(ref.data_vars)
    assert fast.attrs["settings"] == ref.attrs["settings"]
    for name in ("displacement", "velocity", "acceleration", "gap", "force"):
        a, b = fast[name].values, ref[name].values
        scale = np.nanmax(np.abs(b - b[0]))
        assert np.nanmax(np.abs(a - b)) <= 1e-7 * scale, name
