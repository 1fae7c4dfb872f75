"""The decoupled exact path (podsim.analysis.lti) against the step-by-step first-order hold,
closed forms, profiles with jumps and off-grid knots, and rigid (defective) modes.

Tolerances: both the decoupled path and the step-by-step recursion are exact for
piecewise-linear inputs, so they differ only by round-off: measured ~1e-11 of each DOF's
peak on the 7-DOF pod (the eigenvector round-off, kappa eps with kappa <= 1e2 after
balancing, over 1.5e4 steps); they are held to 1e-9. Closed forms are held to 1e-10 of the
response's scale (the same round-off and the closed form's own, ~1e-13).
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sla

from podsim.analysis import lti
from podsim.analysis import maneuvers as mv
from podsim.analysis.timeresponse import ExactSolver, StateSpace, simulate
from podsim.design import Design
from podsim.equilibrium import solve
from podsim.models.kinematics import X_AXIS, Dof, RigidBody, SpringDamper
from podsim.models.linear import LinearModel, assemble
from podsim.models.views import build

A = 0.5 * 9.80665


def step_by_step(system: StateSpace, profile: mv.Profile, times: np.ndarray,
                 x0: np.ndarray) -> np.ndarray:
    """The exact path as it was: expm first-order hold on the grid with the knots added, one
    matrix-vector step per grid step (the independent reference here)."""
    knots = profile.breakpoints()
    grid = np.union1d(times, knots[(knots > times[0]) & (knots < times[-1])])
    keep = np.searchsorted(grid, times)
    a0 = profile.accel(grid[:-1], side="right")
    a1 = profile.accel(grid[1:], side="left")
    n2 = system.A.shape[0]
    out = np.empty((grid.size, n2))
    out[0] = x = x0
    for i, h in enumerate(np.diff(grid)):
        z = np.zeros((n2 + 2, n2 + 2))
        z[:n2, :n2], z[:n2, n2], z[n2, n2 + 1] = system.A, system.B, 1.0
        e = sla.expm(z * h)
        x = e[:n2, :n2] @ x + e[:n2, n2] * a0[i] + e[:n2, n2 + 1] * (a1[i] - a0[i]) / h
        out[i + 1] = x
    return out[keep]


def relative(new: np.ndarray, ref: np.ndarray, n: int) -> float:
    """Largest difference per state over its own peak, for the states that move (> 1e-9 of
    the largest DOF peak; the rest are round-off in both)."""
    scale = np.abs(ref).max(axis=0)
    moving = scale > 1e-9 * scale[:n].max()
    return float((np.abs(new - ref)[:, moving].max(axis=0) / scale[moving]).max())


@pytest.fixture(scope="module")
def pod(design: Design) -> dict[str, LinearModel]:
    eq = solve(design)
    return {"7dof": build(eq, "7dof"), "7dof-qs": build(eq, "7dof", cushions="quasi-static"),
            "3dof": build(eq, "3dof")}


@pytest.mark.parametrize("name", ["7dof", "7dof-qs", "3dof"])
@pytest.mark.parametrize("kind", ["constant", "linear", "scurve"])
def test_decoupled_path_equals_the_step_by_step_hold(pod: dict[str, LinearModel], name: str,
                                                     kind: str) -> None:
    """Constant and linear profiles jump (at 0 and T); the S-curve's inner knots fall between
    grid times (t_j = a_p / J), so those steps are split into exact pieces."""
    model = pod[name]
    ss = StateSpace.from_model(model)
    p = mv.standard(kind, A, 2.0, braking=kind == "linear", jerk=12.5)
    times = np.linspace(0.0, 3.0, 1501)
    x0 = np.zeros(model.state_size)
    new = ExactSolver().solve(ss, p, times, x0)[0]
    assert relative(new, step_by_step(ss, p, times, x0), model.size) < 1e-9


def test_knots_on_grid_times_inside_steps_and_two_in_one_step(tmp_path: Path,
                                                              pod: dict[str, LinearModel]) -> None:
    f = tmp_path / "p.csv"
    # 0.2 is a grid time; 0.2013 and 0.2017 share one 2 ms step; 0.5 jumps.
    f.write_text("t [s], a [m/s^2]\n0, 0\n0.2, 2\n0.2013, -1\n0.2017, 3\n0.5, 3\n0.5, -2\n"
                 "0.9, 0\n")
    p = mv.table(f)
    model = pod["7dof"]
    ss = StateSpace.from_model(model)
    times = np.linspace(0.0, 1.2, 601)
    x0 = np.zeros(model.state_size)
    new = ExactSolver().solve(ss, p, times, x0)[0]
    assert relative(new, step_by_step(ss, p, times, x0), model.size) < 1e-9


def test_a_non_uniform_grid_is_run_in_uniform_stretches(pod: dict[str, LinearModel]) -> None:
    model = pod["3dof"]
    ss = StateSpace.from_model(model)
    p = mv.scurve(A, 1.0, jerk=25.0)
    times = np.concatenate([np.linspace(0.0, 0.5, 251), np.linspace(0.5, 1.5, 201)[1:]])
    x0 = np.zeros(model.state_size)
    x0[0] = 1e-4  # from a displaced start, which the decoupled path carries as z0
    new = ExactSolver().solve(ss, p, times, x0)[0]
    assert relative(new, step_by_step(ss, p, times, x0), model.size) < 1e-9


def two_masses(m1: float = 800.0, m2: float = 200.0, k: float = 3e5, c: float = 0.0,
               anchored: bool = False) -> LinearModel:
    """Two bodies on a longitudinal spring; the load pushes body 1 only (b = [-m1, 0] per unit
    a). Free (no anchor): a rigid mode, lambda = 0 double, a Jordan block."""
    bodies = [RigidBody("one", m1, np.zeros(3), np.eye(3)),
              RigidBody("two", m2, np.array([1.0, 0.0, 0.0]), np.eye(3))]
    els = [SpringDamper("link", "drive", "two", np.array([1.0, 0.0, 0.0]), X_AXIS, k, c,
                        body_b="one", point_b=np.zeros(3))]
    if anchored:
        els.append(SpringDamper("ground", "drive", "one", np.zeros(3), X_AXIS, 2 * k, c))
    dofs = [Dof("one_surge", "one", "x"), Dof("two_surge", "two", "x")]
    return assemble("two", bodies, dofs, els, [], 1 - int(anchored), {})


def test_rigid_jordan_block_gives_the_closed_form() -> None:
    """Free-free pair under a force on body 1 only: the centre of mass moves as F t^2 / (2 m)
    and the stretch oscillates about its static value (closed form below). The rigid pair of
    eigenvalues is defective (one eigenvector), so it runs as a coupled block."""
    model = two_masses()
    m1, m2, k = 800.0, 200.0, 3e5
    force = -m1 * A  # b a(t) with b = -m1 on body 1 and no drive
    model = replace(model, b=np.array([-m1, 0.0]))
    ss = StateSpace.from_model(model)
    prop = lti.Propagator.of(ss.A, ss.B)
    assert prop.method == "modal+blocks"
    ds = simulate(model, mv.constant(A, 10.0), t_end=1.0, dt=1e-3)
    t = ds["time"].values
    q = ds["displacement"].values
    mu = m1 * m2 / (m1 + m2)
    w = math.sqrt(k / mu)
    cm = force * t**2 / (2 * (m1 + m2))
    # stretch s = x2 - x1: mu s'' + k s = -mu F / m1, from rest
    stretch = -(mu * force / m1) / k * (1 - np.cos(w * t))
    x1 = cm - m2 / (m1 + m2) * stretch
    x2 = cm + m1 / (m1 + m2) * stretch
    scale = np.abs(x1).max()
    np.testing.assert_allclose(q[:, 0], x1, rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(q[:, 1], x2, rtol=0, atol=1e-10 * scale)


def test_damped_two_dof_step_is_the_modal_closed_form() -> None:
    """Anchored pair with proportional damping (C = alpha K): each mode a damped oscillator;
    the step response is the sum of the modes' closed forms."""
    model = two_masses(k=3e5, c=0.0, anchored=True)
    alpha = 2e-3
    model = replace(model, C=alpha * model.K, b=np.array([-800.0, 0.0]))
    ds = simulate(model, mv.constant(A, 10.0), t_end=0.5, dt=5e-4)
    t = ds["time"].values
    w2, phi = sla.eigh(model.K, model.M)  # mass-normalised
    expect = np.zeros((t.size, 2))
    for i in range(2):
        w = math.sqrt(w2[i])
        z = alpha * w / 2
        wd = w * math.sqrt(1 - z * z)
        f = phi[:, i] @ model.b * A
        resp = f / w2[i] * (1 - np.exp(-z * w * t) * (np.cos(wd * t) + z * w / wd
                                                     * np.sin(wd * t)))
        expect += np.outer(resp, phi[:, i])
    scale = np.abs(expect).max()
    np.testing.assert_allclose(ds["displacement"].values, expect, rtol=0, atol=1e-10 * scale)


def test_defective_non_rigid_block_and_the_matrix_fallback(monkeypatch: pytest.MonkeyPatch
                                                           ) -> None:
    """A Jordan block at lambda = -3 (not rigid) and a distinct mode: exact against expm. With
    the rebuild check made impossible, the whole system runs as one coupled block, and still
    agrees."""
    a = np.array([[-3.0, 1.0, 0.0], [0.0, -3.0, 0.5], [0.0, 0.0, -20.0]])
    b = np.array([0.0, 1.0, 2.0])
    system = StateSpace(a, b)
    p = mv.scurve(1.0, 1.0, jerk=5.0)
    times = np.linspace(0.0, 2.0, 801)
    x0 = np.zeros(3)
    ref = step_by_step(system, p, times, x0)
    got = ExactSolver().solve(system, p, times, x0)[0]
    assert lti.Propagator.of(a, b).method == "modal+blocks"
    assert relative(got, ref, 3) < 1e-10
    monkeypatch.setattr(lti, "REBUILD_TOL", -1.0)
    assert lti.Propagator.of(a, b).method == "matrix"
    assert relative(ExactSolver().solve(system, p, times, x0)[0], ref, 3) < 1e-10


def test_unreached_states_are_exact_zeros() -> None:
    """A state that neither B nor x0 reaches through A's pattern stays exactly 0."""
    a = np.array([[-1.0, 0.0], [0.0, -2.0]])
    b = np.array([1.0, 0.0])
    out = ExactSolver().solve(StateSpace(a, b), mv.constant(1.0, 1.0),
                              np.linspace(0.0, 2.0, 201), np.zeros(2))[0]
    assert np.all(out[:, 1] == 0.0) and np.abs(out[:, 0]).max() > 0.1


def test_a_propagator_is_decomposed_once_per_system() -> None:
    """The same A and B give the same (read-only) propagator; another B, start support or
    setting a new one."""
    a = np.array([[-3.0, 1.0, 0.0], [0.0, -3.0, 0.5], [0.0, 0.0, -20.0]])
    b = np.array([0.0, 1.0, 2.0])
    first = lti.Propagator.of(a, b)
    assert lti.Propagator.of(a.copy(), b.copy()) is first
    assert not first.blocks[0].X.flags.writeable and not first.betas[0].flags.writeable
    assert lti.Propagator.of(a, 2.0 * b) is not first
    assert lti.Propagator.of(a, b, np.array([1.0, 0.0, 0.0])) is not first


@pytest.mark.parametrize("name", ["7dof", "3dof"])
def test_simulate_outputs_equal_the_dataset_of_the_states(pod: dict[str, LinearModel],
                                                          name: str) -> None:
    """simulate forms its outputs straight from the block states (one product); the same
    run's states through :func:`dataset` (the maps applied to x) give the same Dataset: the
    same variables, coordinates and attributes, values to round-off (1e-12 of each
    variable's peak: two groupings of the same sums, measured ~1e-14)."""
    from podsim.analysis.timeresponse import dataset

    model = pod[name]
    p = mv.scurve(A, 1.0, jerk=25.0)
    x0 = np.zeros(model.state_size)
    x0[0] = 1e-4  # a displaced start too
    got = simulate(model, p, t_end=1.5, dt=1e-3, x0=x0)
    times = got["time"].values
    states = ExactSolver().solve(StateSpace.from_model(model), p, times, x0)[0]
    ref = dataset(model, p, times, states, json_settings(got))
    assert list(got.data_vars) == list(ref.data_vars)
    assert got.attrs.keys() == ref.attrs.keys()
    for key, value in ref.attrs.items():  # touchdown_time_s is NaN in both
        assert got.attrs[key] == value or (value != value and got.attrs[key] != got.attrs[key]), key
    for c in ref.coords:
        assert np.array_equal(got[c].values, ref[c].values), c
    for v in ref.data_vars:
        a, b = got[v].values, ref[v].values
        assert a.shape == b.shape, v
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * max(np.abs(b).max(), 1e-300),
                                   err_msg=v)


def json_settings(ds: object) -> dict[str, object]:
    import json

    return dict(json.loads(ds.attrs["settings"]))  # type: ignore[attr-defined]
