"""The time solvers against closed forms, each other, and conservation laws.

Tolerances: the exact solver's only error is the round-off of expm and of ~10^4 matrix-vector
steps (~1e-13 relative), so closed forms are held to 1e-9 of the response's scale. The ODE
path (Radau, rtol 1e-10) is held to 1e-7 of the peak: its global error grows with the number
of periods integrated and was measured at ~1e-11 over ~600 periods of the 40 Hz mode (the
comparison here integrates ~120).
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from podsim.analysis import maneuvers as mv
from podsim.analysis.measures import measures
from podsim.analysis.simulation import run, touchdown_free_scale
from podsim.analysis.timeresponse import default_dt, simulate
from podsim.design import Design
from podsim.equilibrium import solve
from podsim.models.kinematics import X_AXIS, Dof, RigidBody, SpringDamper
from podsim.models.linear import LinearModel, assemble
from podsim.models.views import build

G = 9.80665
A = 0.5 * G


def sdof(m: float = 1000.0, k: float = 4e5, c: float = 2e3) -> LinearModel:
    """A body on one longitudinal spring to the guideway: m x'' + c x' + k x = -m a(t)."""
    body = RigidBody("b", m, np.zeros(3), np.diag([1.0, 1.0, 1.0]))
    spring = SpringDamper("s", "drive", "b", np.zeros(3), X_AXIS, k, c)
    return assemble("sdof", [body], [Dof("surge", "b", "x")], [spring], [], 0, {})


def constants(model: LinearModel) -> tuple[float, float, float]:
    m, k, c = model.M[0, 0], model.K[0, 0], model.C[0, 0]
    w = math.sqrt(k / m)
    zeta = c / (2 * math.sqrt(k * m))
    return w, zeta, w * math.sqrt(1 - zeta**2)


def test_single_dof_step_response_is_the_closed_form() -> None:
    model = sdof()
    w, z, wd = constants(model)
    ds = simulate(model, mv.constant(A, 2.0), t_end=3.0, dt=1e-3)
    t = ds["time"].values
    x = ds["displacement"].values[:, 0]
    static = -model.M[0, 0] * A / model.K[0, 0]
    on = t < 2.0
    expect = static * (1 - np.exp(-z * w * t) * (np.cos(wd * t) + z * w / wd * np.sin(wd * t)))
    np.testing.assert_allclose(x[on], expect[on], rtol=0, atol=1e-9 * abs(static))
    # The quasi-static part is the static deflection of the load; the dynamic part the rest.
    np.testing.assert_allclose(ds["quasi_static"].values[on, 0], static, rtol=1e-12)
    # ... and after the step off at 2 s the motion is the superposed negative step.
    t2 = t[~on] - 2.0
    off = expect[~on] - static * (1 - np.exp(-z * w * t2) * (np.cos(wd * t2)
                                                               + z * w / wd * np.sin(wd * t2)))
    np.testing.assert_allclose(x[~on], off, rtol=0, atol=1e-9 * abs(static))


def test_single_dof_ramp_response_is_the_closed_form(tmp_path: Path) -> None:
    model = sdof()
    w, z, wd = constants(model)
    slope, length = 0.8, 4.0  # a(t) = slope t [m/s^3] on [0, length)
    f = tmp_path / "ramp.csv"
    f.write_text(f"t [s], a [m/s^2]\n0, 0\n{length}, {slope * length}\n")
    ds = simulate(model, mv.table(f), t_end=length, dt=2e-3)
    t = ds["time"].values
    force = -model.M[0, 0] * slope / model.K[0, 0]  # x_p = F (t - 2 zeta / w)
    a0 = force * 2 * z / w
    b0 = (z * w * a0 - force) / wd
    expect = force * (t - 2 * z / w) + np.exp(-z * w * t) * (a0 * np.cos(wd * t)
                                                               + b0 * np.sin(wd * t))
    scale = abs(force * length)
    np.testing.assert_allclose(ds["displacement"].values[:-1, 0], expect[:-1], rtol=0,
                               atol=1e-9 * scale)
    # Velocity too: d/dt of the closed form.
    vel = force + np.exp(-z * w * t) * ((b0 * wd - z * w * a0) * np.cos(wd * t)
                                        - (a0 * wd + z * w * b0) * np.sin(wd * t))
    np.testing.assert_allclose(ds["velocity"].values[:-1, 0], vel[:-1], rtol=0,
                               atol=1e-9 * abs(force))


@pytest.fixture(scope="module")
def pod(design: Design) -> dict[str, LinearModel]:
    # The M, C, K model (quasi-static cushions): these checks are of the solvers on it; the
    # pressure-state model is checked in test_dynamic_cushions.py.
    eq = solve(design)
    return {v: build(eq, v, cushions="quasi-static") for v in ("3dof", "7dof")}


def test_exact_solver_is_step_size_independent(pod: dict[str, LinearModel]) -> None:
    """First-order hold is exact for piecewise-linear a(t): a coarse grid (10 ms, 4 steps per
    40 Hz period) lands on the same states as a fine one. Measured difference ~1e-9 of each
    DOF's peak (expm round-off with ||A h|| ~ 1e3, scaled and squared, over 10^4 steps); an
    inexact hold (zero-order) would be off by ~J h / (2 a_peak) ~ 2e-3."""
    p = mv.scurve(A, 10.0, braking=True)
    fine = simulate(pod["7dof"], p, t_end=12.0, dt=1e-3)
    coarse = simulate(pod["7dof"], p, t_end=12.0, dt=1e-2)
    q_f = fine["displacement"].values[::10]
    scale = np.abs(q_f).max(axis=0)
    np.testing.assert_allclose(coarse["displacement"].values / scale, q_f / scale, rtol=0,
                               atol=1e-8)


#: The ODE reference runs short maneuvers (T = 2 s): Radau at rtol 1e-10 costs time in
#: proportion to the span, and what is compared does not need the 10 s ones: the exact
#: solver's states across every kind of knot (a step on and off, a ramp, jerk segments) and
#: the free decay after the maneuver (1 s: ~40 periods of the 40 Hz mode; 2 s for the slower
#: 3-DOF view). A jerk of 20 m/s^3 keeps the 2 s S-curve a trapezoid (J >= 4 a_mean / T).
@pytest.mark.parametrize(("view", "kind", "braking"), [("7dof", "constant", False),
                                                       ("3dof", "linear", True),
                                                       ("3dof", "scurve", False)])
def test_exact_solver_agrees_with_solve_ivp(pod: dict[str, LinearModel], view: str, kind: str,
                                            braking: bool) -> None:
    p = mv.standard(kind, A, 2.0, braking, jerk=20.0)
    t_end = 3.0 if view == "7dof" else 4.0
    exact = simulate(pod[view], p, t_end=t_end)
    ode = simulate(pod[view], p, t_end=t_end, solver="ode")
    for var in ("displacement", "velocity"):
        x, y = exact[var].values, ode[var].values
        scale = np.abs(x).max(axis=0)
        moving = scale > 0
        # Regression: the symmetric pod's roll is exactly 0 in both solvers with some numpy
        # builds, and 0/0 made the relative check fail; a quiet DOF must stay exactly quiet.
        assert np.abs(y[:, ~moving]).max(initial=0.0) == 0.0, var
        rel = np.abs(x - y)[:, moving].max(axis=0) / scale[moving]
        assert rel == pytest.approx(0, abs=1e-7), var
    assert ode.attrs["solver"] == "ode" and exact.attrs["solver"] == "exact"


def test_braking_is_exactly_the_negative_of_accelerating(pod: dict[str, LinearModel]) -> None:
    for kind in ("constant", "linear", "scurve"):
        acc = simulate(pod["7dof"], mv.standard(kind, A, 10.0))
        brk = simulate(pod["7dof"], mv.standard(kind, A, 10.0, braking=True))
        for var in ("displacement", "velocity", "acceleration", "dynamic", "force"):
            # IEEE arithmetic is symmetric under negation, so this is exact, not approximate.
            assert np.array_equal(brk[var].values, -acc[var].values), (kind, var)


def test_undamped_free_vibration_conserves_energy(pod: dict[str, LinearModel]) -> None:
    for model in pod.values():
        free = replace(model, C=np.zeros_like(model.C))
        x0 = np.concatenate([np.linspace(1e-4, 2e-4, model.size), np.zeros(model.size)])
        ds = simulate(free, mv.cruise(10.0), t_end=15.0, x0=x0)
        q, v = ds["displacement"].values, ds["velocity"].values
        energy = 0.5 * np.einsum("ti,ij,tj->t", v, free.M, v) + \
            0.5 * np.einsum("ti,ij,tj->t", q, free.K, q)
        # expm of a skew-energy system is orthogonal in the energy norm up to round-off.
        assert np.ptp(energy) / energy[0] < 1e-10


def test_cruise_from_equilibrium_does_not_move(pod: dict[str, LinearModel]) -> None:
    ds = simulate(pod["7dof"], mv.cruise(10.0))
    for var in ("displacement", "velocity", "acceleration", "force"):
        assert not np.any(ds[var].values), var


def test_quasi_static_part_is_the_static_deflection(pod: dict[str, LinearModel]) -> None:
    model = pod["7dof"]
    ds = simulate(model, mv.scurve(A, 10.0), t_end=10.0)
    qs = ds["quasi_static"].values
    a = ds["profile_accel"].values
    # K q_qs = b a(t): b has no component along the rigid surge mode (the drive balances the
    # inertia), so it lies in the range of K and the static problem is solvable exactly.
    np.testing.assert_allclose(qs @ model.K, np.outer(a, model.b), rtol=0,
                               atol=1e-9 * np.abs(model.b).max() * np.abs(a).max())
    # The rigid surge mode is not excited: the body and modules do not drift apart.
    rigid = ds["displacement"].values - qs - ds["dynamic"].values
    assert np.abs(rigid).max() < 1e-9 * np.abs(qs).max()


def test_element_forces_balance_the_elastic_restoring_force(design: Design) -> None:
    model = build(solve(design), "7dof", geometric=False, cushions="quasi-static")
    ds = simulate(model, mv.linear(A, 10.0))
    q, v = ds["displacement"].values, ds["velocity"].values
    # sum_i J_i^T f_i = -(K q + C q') when K has no geometric part: a check of the force
    # output against the assembled matrices (rows, k and c per element).
    np.testing.assert_allclose(ds["force"].values @ model.rows, -(q @ model.K + v @ model.C),
                               rtol=0, atol=1e-8 * np.abs(q @ model.K).max())


def test_gaps_start_at_the_equilibrium_gaps(design: Design) -> None:
    eq = solve(design)
    ds = simulate(build(eq, "7dof"), mv.constant(A, 10.0))
    want = {e.name: e.gap for e in eq.elements}
    for name, gap in zip(ds["gap_element"].values, ds["gap"].values[0], strict=True):
        assert gap == pytest.approx(want[str(name)], rel=1e-12)


def test_settling_time_matches_the_closed_form_envelope() -> None:
    model = sdof(c=6e3)
    w, z, wd = constants(model)
    ds = simulate(model, mv.constant(A, 30.0), t_end=20.0, dt=1e-4)
    found = measures(ds).settling_time["surge"]
    # Closed form of the dynamic part, on a 10x finer grid: the last time it is above 5 %
    # of its peak (the peak is at t = 0, where q = 0 and the static deflection is all dynamic).
    t = np.linspace(0.0, 20.0, 2_000_001)
    dyn = np.exp(-z * w * t) * (np.cos(wd * t) + z * w / wd * np.sin(wd * t))
    last = t[np.flatnonzero(np.abs(dyn) > 0.05 * np.abs(dyn).max())[-1]]
    assert found == pytest.approx(last, abs=1e-4)  # one output step


def test_unsettled_signal_reports_none() -> None:
    model = sdof(c=0.0)
    ds = simulate(model, mv.constant(A, 30.0), t_end=5.0)
    assert measures(ds).settling_time["surge"] is None


def test_touchdown_free_scale_brings_the_smallest_gap_to_zero(pod: dict[str, LinearModel]
                                                              ) -> None:
    p = mv.constant(A, 10.0, braking=True)
    ds, entry = run(pod["7dof"], p)
    scale, element = touchdown_free_scale(ds)
    assert scale is not None and element is not None
    assert entry.touchdown == (scale < 1.0)
    scaled, _ = run(pod["7dof"], mv.constant(A * scale, 10.0, braking=True))
    assert float(scaled["gap"].min()) == pytest.approx(0.0, abs=1e-12)
    assert entry.touchdown_free_mean_accel == pytest.approx(A * scale)


def test_default_step_resolves_the_highest_mode(pod: dict[str, LinearModel]) -> None:
    assert default_dt(pod["7dof"]) == pytest.approx(1e-3)  # 40 Hz -> 20 samples per period
    assert default_dt(pod["3dof"]) == pytest.approx(1e-2)  # capped at 10 ms


@pytest.mark.parametrize(("kwargs", "field"), [({"t_end": -1.0}, "t_end"), ({"dt": 0.0}, "dt"),
                                               ({"solver": "euler"}, "solver"),
                                               ({"x0": np.zeros(3)}, "x0"),
                                               ({"dt": 1e-9}, "dt")])
def test_bad_settings_name_the_field(pod: dict[str, LinearModel], kwargs: dict[str, object],
                                     field: str) -> None:
    from podsim.core.errors import ArgumentError

    with pytest.raises(ArgumentError) as info:
        simulate(pod["7dof"], mv.constant(A, 10.0), **kwargs)  # type: ignore[arg-type]
    assert info.value.problems[0].field == field
