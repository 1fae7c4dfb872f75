"""The vectorised force laws of the nonlinear model against the per-element evaluation they
replace (each force law called element by element and instant by instant, the magnet chains
balanced by the bracketed Newton of the statics), and the analytic Jacobian against central
differences at the trim and at strained states, in skid contact included."""

from __future__ import annotations

import numpy as np
import pytest
from presets import equilibrium

from podsim.analysis import maneuvers as mv
from podsim.api import size
from podsim.assembly.statics import array_static
from podsim.core.constants import G0
from podsim.forces import inductrack
from podsim.models.nonlinear import CLAMP_GAP, NonlinearModel, NonlinearSystem, build_nonlinear
from podsim.models.nonlinear_rhs import SpeedCurve

SKIDS = {"protrusion": "0.5 mm", "stiffness": 7e8, "exponent": 1.0, "restitution": 0.8,
         "impact_speed": 0.01, "friction": 0.15, "slip_speed": 0.01}
MOUNT = {"mass": 40.0, "stiffness": 2e7, "damping": 2e4}


def reference_forces(model: NonlinearModel, q: np.ndarray, speed: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray]:
    """F_e per element (NaN off the gap elements) and D per array, one law call per element
    and (for the chains) per instant."""
    lin = model.linear
    delta = q @ lin.rows.T
    gap0 = np.array([el.gap if el.gap is not None else np.nan for el in lin.elements])
    force = np.full_like(delta, np.nan)
    for pad, idx in model._cushions.items():
        for i, c in idx:
            gap = np.maximum(gap0[i] + delta[:, i], CLAMP_GAP)
            if pad in model._tables:
                force[:, i] = model._tables[pad][0](np.log(gap))
            else:
                force[:, i] = c.model.evaluate(c.supply_pressure, gap, model._ambient).lift
    drag = np.zeros((q.shape[0], len(model._arrays)))
    for n, (i, el, _) in enumerate(model._arrays):
        gap = np.maximum(gap0[i] + delta[:, i], CLAMP_GAP)
        state = inductrack.evaluate(el.array, el.circuit, el.length, gap, speed)
        force[:, i], drag[:, n] = state.lift, state.drag
    for i, el, dz0 in model._chains:
        for t in range(q.shape[0]):
            force[t, i] = array_static(el, dz0 + delta[t, i], float(speed[t]))[1].lift
    return force, drag


def reference_internal(model: NonlinearModel, q: np.ndarray, v: np.ndarray,
                       speed: np.ndarray) -> np.ndarray:
    """The generalised force assembled term by term (module docstring of the model)."""
    lin = model.linear
    force, drag = reference_forces(model, q, speed)
    f0, d0 = reference_forces(model, np.zeros((1, lin.size)), np.array([model.trim_speed]))
    g = model.gap_index
    f = -q @ model.K_rest - v @ lin.C + (force - f0)[:, g] @ lin.rows[g]
    dd = drag - d0
    for n, (row, _) in enumerate(model._drag_rows):
        if row is not None:
            f[:, row] -= dd[:, n] - model._drag_share[n] * dd.sum(axis=1)
    for s in model.skids:
        gap = s.clearance + q @ s.row
        normal = s.law.normal_force(gap, v @ s.row)
        friction = s.law.friction_force(normal, speed + v @ s.surge_row)
        f += np.outer(normal, s.row) + np.outer(friction, s.surge_row)
        if model._drive_unit is not None:
            f -= np.outer(friction, model._drive_unit)
    return np.asarray(f)


def random_states(model: NonlinearModel, count: int, scale: float, seed: int
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Displacements that move the gaps by up to ~``scale`` x their trim value, velocities of
    ~0.1 m/s, speeds within +-30 % of the trim's."""
    rng = np.random.default_rng(seed)
    lin = model.linear
    rows = lin.rows[model.gap_index]
    gap0 = np.array([lin.elements[i].gap for i in model.gap_index])
    # q along each DOF so that the largest gap change of that DOF alone is scale x gap0.min
    reach = np.abs(rows).max(axis=0)
    unit = scale * gap0.min() / np.where(reach > 0, reach, 1.0) / np.sqrt(lin.size)
    q = rng.uniform(-1, 1, (count, lin.size)) * unit
    v = rng.uniform(-1, 1, (count, lin.size)) * 0.1 * unit / gap0.min()
    speed = model.trim_speed * rng.uniform(0.7, 1.3, count)
    return q, v, speed


CASES = [("industrial-pod", "7dof", True), ("industrial-pod", "3dof", True),
         ("asymmetric-pod", "7dof", True), ("industrial-pod", "7dof", False),
         ("industrial-pod", "3dof", False)]


@pytest.mark.parametrize(("preset", "view", "tabulated"), CASES)
def test_vectorised_forces_match_the_per_element_laws(preset: str, view: str,
                                                      tabulated: bool) -> None:
    """On 40 random states the force changes agree to 1e-9 of the largest trim force: the
    spline is the same cubic (Horner against scipy's power sum, ~1e-16), the EDS law the
    same expression, and the chain balance in closed form against a Newton converged to
    1e-14 in the link deflection (a lift error of ~2k x 1e-14 x e, far below 1e-12)."""
    model = build_nonlinear(equilibrium(preset), view, tabulated=tabulated)
    q, v, speed = random_states(model, 40, 0.5, seed=1)
    got, got_drag = model.element_forces(q, speed)
    force, drag = reference_forces(model, q, speed)
    f0, d0 = reference_forces(model, np.zeros((1, model.linear.size)), np.array([model.speed]))
    g = model.gap_index
    scale = np.abs(f0[0, g]).max()
    np.testing.assert_allclose(got[:, g], (force - f0)[:, g], rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(got_drag, drag - d0, rtol=0, atol=1e-9 * scale)
    off = np.setdiff1d(np.arange(len(model.linear.elements)), g)
    assert np.all(got[:, off] == 0.0)
    f = model.internal_force(q, v, speed)
    np.testing.assert_allclose(f, reference_internal(model, q, v, speed), rtol=0,
                               atol=1e-9 * scale * np.abs(model.linear.rows).max())


def test_vectorised_forces_in_skid_contact_and_on_mounted_pads() -> None:
    """The same comparison with skids (states deep enough that some skids are in contact,
    some cushions clamped) and with mounted pads (their own heave freedoms)."""
    design = size("industrial-pod")
    for model in (build_nonlinear(design.replace({"skids": SKIDS}), "3dof"),
                  build_nonlinear(design.replace({"skids": SKIDS}), "7dof", start_speed=5.0),
                  build_nonlinear(design.replace({"pads.main.mount": MOUNT}), "7dof")):
        q, v, speed = random_states(model, 30, 1.5 if model.skids else 0.5, seed=2)
        if model.skids:
            normal = model.contact_forces(q, v, speed)[0]
            assert (normal > 0).any() and (normal == 0).any()
        f = model.internal_force(q, v, speed)
        scale = np.abs(model._f0).max() * np.abs(model.linear.rows).max()
        np.testing.assert_allclose(f, reference_internal(model, q, v, speed), rtol=0,
                                   atol=1e-9 * scale)


def central_jacobian(system: NonlinearSystem, t: float, x: np.ndarray, h: np.ndarray
                     ) -> np.ndarray:
    out = np.zeros((x.size, x.size))
    for j in range(x.size):
        e = np.zeros_like(x)
        e[j] = h[j]
        out[:, j] = (system.derivative(t, x + e, 0.0) - system.derivative(t, x - e, 0.0)) \
            / (2 * h[j])
    return out


def check_jacobian(system: NonlinearSystem, t: float, x: np.ndarray) -> float:
    """Largest difference of the analytic and the central-difference Jacobian, relative to
    the largest entry of each block row (positions and velocities are on scales ~1e-4 m and
    ~1e-3 m/s here; steps of 1e-9 m and 1e-8 m/s)."""
    n = system.model.linear.size
    h = np.concatenate([np.full(n, 1e-9), np.full(n, 1e-8)])
    num = central_jacobian(system, t, x, h)
    ana = system.jacobian(t, x)
    lower = np.abs(ana[n:]).max()
    np.testing.assert_allclose(ana[:n], num[:n], rtol=0, atol=1e-9)  # [0, I]: round-off only
    return float(np.abs(ana[n:] - num[n:]).max() / lower)


@pytest.mark.parametrize(("view", "tabulated"), [("7dof", True), ("3dof", True),
                                                 ("7dof", False)])
def test_jacobian_matches_central_differences(view: str, tabulated: bool) -> None:
    """At the trim and at a strained state (gaps moved by up to 40 %, 0.3 g of speed change):
    the central difference's error is h^2 f''' / 6 ~ 1e-12 relative for h = 1 nm on gaps of
    ~0.1-1 mm, plus the round-off eps |f| / h ~ 1e-8 of the force scale; 1e-6 of the largest
    entry holds both and still catches a missing term (the smallest element's entry is ~1e-3
    of the largest). Negative control: the linear view's constant Jacobian misses the
    strained state by much more than that."""
    # the gap laws' Jacobian (the pressure states' own: test_nonlinear_pressures.py)
    model = build_nonlinear(equilibrium("industrial-pod-v1"), view, tabulated=tabulated,
                            cushions="quasi-static")
    system = NonlinearSystem(model, mv.scurve(0.3 * G0, 10.0))
    n = model.linear.size
    assert check_jacobian(system, 0.0, np.zeros(2 * n)) < 1e-6
    q, v, _ = random_states(model, 1, 0.4, seed=3)
    x = np.concatenate([q[0], v[0]])
    assert check_jacobian(system, 4.0, x) < 1e-6
    lin = model.linear
    linear = -np.linalg.solve(lin.M, lin.K)
    exact = system.jacobian(4.0, x)[n:, :n]
    assert np.abs(linear - exact).max() > 1e-3 * np.abs(exact).max()


def test_jacobian_with_mounted_pads() -> None:
    """Mounted pads (the cushion law on the pad's own heave freedom): the same bound at a
    strained state."""
    model = build_nonlinear(size("industrial-pod-v1").replace({"pads.main.mount": MOUNT}), "3dof",
                            cushions="quasi-static")
    system = NonlinearSystem(model, mv.scurve(0.3 * G0, 10.0))
    q, v, _ = random_states(model, 1, 0.4, seed=4)
    assert check_jacobian(system, 2.0, np.concatenate([q[0], v[0]])) < 1e-6


def test_jacobian_in_skid_contact() -> None:
    """Resting on the skids below the lift-off speed (contact stiffness 7e8 N/m, damping and
    friction active) and sliding into them: the same bound as above; the states keep every
    skid at least 1 um from the kink at first contact (the steps are 1 nm)."""
    model = build_nonlinear(size("industrial-pod-v1").replace({"skids": SKIDS}), "3dof",
                            start_speed=5.0, cushions="quasi-static")
    x = model.rest_state()
    n = model.linear.size
    system = NonlinearSystem(model, mv.constant(0.5 * G0, 10.0, braking=True))
    gaps = model.contact_forces(x[:n], x[n:], model.speed)[2]
    assert (gaps < -1e-6).any() and np.abs(gaps).min() > 1e-6
    assert check_jacobian(system, 0.0, x) < 1e-6
    x2 = x.copy()
    x2[n:] = [-2e-3, 1e-4, -1e-4]  # going down into the skids, pitching and rolling
    assert check_jacobian(system, 0.5, x2) < 1e-6


@pytest.mark.parametrize("profile", [mv.scurve(0.4 * G0, 10.0), mv.constant(0.5 * G0, 10.0),
                                     mv.linear(0.3 * G0, 8.0),
                                     mv.scurve(0.2 * G0, 5.0, braking=True)])
def test_speed_curve_is_the_profile_speed(profile: mv.Profile) -> None:
    """Bit for bit: the same formula term for term, at knots, between them and beyond."""
    curve = SpeedCurve.of(profile)
    times = np.concatenate([np.linspace(-1.0, 16.0, 1701), profile.times])
    want = profile.speed(times)
    got = np.array([curve(float(t)) for t in times])
    np.testing.assert_array_equal(got, want)
