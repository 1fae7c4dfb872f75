"""Cushion pressure states and mounted pads in the linear models, against independent references.

- The state-space realisation of the plenum law against ``PlenumCushion.dynamic_stiffness``
  (the resolvent ``-a (sE - G)^-1 (g_h - w s)`` evaluated directly).
- The assembled state matrix against the receptance ``(M s^2 + sum_e K_e(s) J_e^T J_e)^-1``
  built by hand from the pad laws' K(s) (no podsim assembly code): a whole pod, and a pad on
  its mount (the closed-form 2-DOF: body and pad masses, mount spring-damper, cushion K(s)).
- Eigenvalues: a mass on one cushion has the roots of ``m s^2 + K(s) = 0`` (Newton on the
  characteristic equation, K(s) from the law); quasi-static and dynamic agree to O((w tau)^2)
  where w tau is small and differ as K(i w) says where it is not.
- The exact solver with internal states against solve_ivp.
- quasi-static without mounts is the former model: the state matrix is exactly that of M, C, K.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from podsim.analysis.maneuvers import linear
from podsim.analysis.modal import compare, modes
from podsim.analysis.timeresponse import StateSpace, simulate
from podsim.api import size
from podsim.core import linalg
from podsim.core.constants import G0
from podsim.core.kinds import ElementKind
from podsim.design import Design, load
from podsim.design.schema import replaced
from podsim.equilibrium import Equilibrium, solve
from podsim.forces.gas import Ambient
from podsim.forces.plenum import PlenumCushion
from podsim.models.kinematics import Z_AXIS, Dof, RigidBody, SpringDamper
from podsim.models.linear import LinearModel, assemble
from podsim.models.views import build

AMB = Ambient(pressure=100.0, temperature=293.0)
#: A restrictive pad (60 mm inlet on the reference footprint): tau ~ 17 ms, c(0) < 0.
SLOW = PlenumCushion(body_radius=0.6, plate_radius=0.55, lateral_gap=0.003, inlet_diameter=0.06,
                     body_depth=0.01, cavity_depth=0.001)
#: The reference pad (120 mm inlet): tau ~ 1 ms.
FAST = PlenumCushion(body_radius=0.6, plate_radius=0.55, lateral_gap=0.003, inlet_diameter=0.12,
                     body_depth=0.01, cavity_depth=0.001)
MOUNT = {"mass": "30 kg", "stiffness": "2 MN/m", "damping": "40 kN s/m"}
#: Complex frequencies from 0.01 to 1e4 rad/s, on and off the imaginary axis.
S_GRID = np.concatenate([1j * np.logspace(-2, 4, 25), -3.0 + 1j * np.logspace(-1, 3, 9),
                         np.array([0.0, -0.5, 7.0])])


def _intent(changes: dict[str, object]) -> Design:
    intent = load("industrial-pod-v1")
    return size(replaced(intent, changes))


@pytest.fixture(scope="module")
def default_eq(design: Design) -> Equilibrium:
    return solve(design)


@pytest.fixture(scope="module")
def mounted_eq() -> Equilibrium:
    return solve(_intent({"cushions.pad.inlet_diameter": "60 mm", "cushions.pad.mount": MOUNT}))


@pytest.mark.parametrize("pad", [SLOW, FAST], ids=["60mm", "120mm"])
@pytest.mark.parametrize("ps, h", [(13.1e3, 0.95e-3), (9.6e3, 1.0e-3), (30e3, 0.5e-3)])
def test_pressure_states_reproduce_the_dynamic_stiffness(pad: PlenumCushion, ps: float,
                                                         h: float) -> None:
    """``C (sI - A)^-1 B + D`` equals the law's resolvent at every s to round-off: both are
    2 x 2 solves of the same matrices (the realisation only shifts a state), so the relative
    difference is a few ulp times the condition of (sE - G) (< 1e3 here): 1e-11."""
    dyn = pad.state_space(ps, h, AMB)
    want = pad.dynamic_stiffness(ps, h, AMB, S_GRID)
    got = dyn.stiffness(S_GRID)
    np.testing.assert_allclose(got, want, rtol=1e-11, atol=0.0)
    st = pad.evaluate(ps, h, AMB)
    assert got[S_GRID == 0.0][0].real == pytest.approx(float(st.stiffness), rel=1e-11)
    # frozen-flow limit: the isothermal stiffness of the trapped cavity, A_p p_c / (d_c + h)
    k_inf = pad.plate_area * float(st.pressures["cavity"]) / (pad.cavity_depth + h)
    assert dyn.D == pytest.approx(k_inf, rel=1e-12)


def _receptance_by_hand(model: LinearModel, eq: Equilibrium, s: complex) -> np.ndarray:
    """(M s^2 + sum over elements of K_e(s) J^T J + geometric)^-1: each cushion's K(s) from
    its law's dynamic_stiffness, every other element k + c s, the geometric stiffness as the
    difference K - sum k J^T J of the quasi-static model."""
    z = model.M * s**2
    k_geo = model.K - sum(el.stiffness * np.outer(r, r)
                          for el, r in zip(model.elements, model.rows, strict=True))
    z = z + k_geo
    by_name = {c.name: (c, r) for c, r in zip(eq.parts.cushions, eq.cushions, strict=True)}
    for el, row in zip(model.elements, model.rows, strict=True):
        if el.kind == ElementKind.CUSHION:
            c, r = by_name[el.name]
            k = complex(np.asarray(c.model.dynamic_stiffness(
                c.supply_pressure, r.gap, eq.parts.ambient, s)).reshape(-1)[0])
        else:
            k = el.stiffness + el.damping * s
        z = z + k * np.outer(row, row)
    return np.linalg.inv(z)


def _receptance_of_states(model: LinearModel, s: complex) -> np.ndarray:
    """[I 0 0] (sI - A)^-1 [0; M^-1; 0]: generalised force to displacement."""
    a, _ = model.state_space()
    n, big = model.size, model.state_size
    b = np.zeros((big, n))
    b[n:2 * n] = np.linalg.inv(model.M)
    return np.linalg.solve(s * np.eye(big) - a, b)[:n]


@pytest.mark.parametrize("which", ["default", "mounted"])
def test_state_matrix_is_the_receptance_of_the_pad_laws(which: str, default_eq: Equilibrium,
                                                        mounted_eq: Equilibrium) -> None:
    """The full pod (3-DOF; with 20 mounted pads: 23 DOFs and 40 pressure states) against the
    receptance assembled by hand from the laws' K(s). Tolerance 1e-7 relative to the largest
    entry: the two inverses differ by round-off times the condition of the impedance near the
    lightly damped modes (up to ~1e6 at s close to a pole)."""
    eq = default_eq if which == "default" else mounted_eq
    model = build(eq, "3dof")
    assert model.internal_size == 2 * len(eq.cushions)
    for s in [*(2j * math.pi * np.array([0.3, 3.0, 5.0, 12.0, 80.0, 400.0])).tolist(), -2 + 30j]:
        want = _receptance_by_hand(model, eq, s)
        got = _receptance_of_states(model, s)
        assert np.max(np.abs(got - want)) <= 1e-7 * np.max(np.abs(want))


def test_mounted_pad_is_the_closed_form_two_dof() -> None:
    """One body (heave) and one pad on its mount over one cushion: the receptance of the
    assembled state space equals the inverse of the closed-form 2 x 2 impedance
    ``[[m_b s^2 + c_s s + k_s, -(c_s s + k_s)], [-(c_s s + k_s), m_p s^2 + c_s s + k_s + K(s)]]``
    with K(s) from the law, to round-off (1e-9 relative: condition of the 2 x 2 and of the
    6-state solve)."""
    m_b, m_p, k_s, c_s = 1300.0, 30.0, 2e6, 4e4
    ps, h = 13.1e3, 0.95e-3
    st = SLOW.evaluate(ps, h, AMB)
    point = np.zeros(3)
    bodies = [RigidBody("body", m_b, np.array([0.0, 0.0, 1.0])), RigidBody("pad", m_p, point)]
    dofs = [Dof("body_heave", "body", "z"), Dof("c_pad_heave", "pad", "z")]
    els = [SpringDamper("c-mount", ElementKind.MOUNT, "body", point, Z_AXIS, k_s, c_s, "pad",
                        point, preload=float(st.lift) - m_p * G0),
           SpringDamper("c", ElementKind.CUSHION, "pad", point, Z_AXIS, float(st.stiffness),
                        float(st.damping), preload=float(st.lift), gap=h)]
    model = assemble("two", bodies, dofs, els, [], 0, {}, geometric=False,
                     dynamics={"c": SLOW.state_space(ps, h, AMB)}, attached=[("pad", "body")],
                     cushions="dynamic")
    for s in 1j * np.logspace(0, 3.5, 15):
        k = complex(np.asarray(SLOW.dynamic_stiffness(ps, h, AMB, s)).reshape(-1)[0])
        z = np.array([[m_b * s**2 + c_s * s + k_s, -(c_s * s + k_s)],
                      [-(c_s * s + k_s), m_p * s**2 + c_s * s + k_s + k]])
        np.testing.assert_allclose(_receptance_of_states(model, s), np.linalg.inv(z),
                                   rtol=1e-9, atol=1e-9 * np.max(np.abs(np.linalg.inv(z))))
    # its outputs: the gap is gap0 + z_p, the cushion force is -(C y + D z_p)
    out = model.outputs()
    x = np.array([0.1, 0.2, 0.0, 0.0, 3.0, 5.0])
    assert out.gap_map @ x == pytest.approx([0.2])
    dyn = model.dynamic[0].dynamics
    assert out.force_map[1] @ x == pytest.approx(-(dyn.C @ x[4:] + dyn.D * 0.2))


def _root(pad: PlenumCushion, m: float, ps: float, h: float, s0: complex) -> complex:
    """A root of m s^2 + K(s) = 0 by the secant method from s0."""
    def f(s: complex) -> complex:
        return m * s**2 + complex(np.asarray(pad.dynamic_stiffness(ps, h, AMB, s)).reshape(-1)[0])

    a, b = s0, s0 * (1 + 1e-3)
    for _ in range(100):
        fa, fb = f(a), f(b)
        if fb == fa:
            break
        a, b = b, b - fb * (b - a) / (fb - fa)
        if abs(b - a) <= 1e-13 * abs(b):
            break
    return b


@pytest.mark.parametrize("pad, ps, h", [(FAST, 9.6e3, 1.0e-3), (SLOW, 13.1e3, 0.95e-3)],
                         ids=["fast", "slow"])
def test_mass_on_a_cushion_has_the_roots_of_its_characteristic_equation(
        pad: PlenumCushion, ps: float, h: float) -> None:
    """A mass on one cushion (the pod's mass per cushion): the body eigenvalue of the
    dynamic model is the root of ``m s^2 + K(s) = 0`` (1e-8: secant converged to 1e-13,
    eigenvalue round-off ~1e-12 of the largest, 1/tau). The quasi-static model (k, c(0))
    agrees with it to O((w tau)^2) when w tau is small (reference pad, w tau ~ 0.03: within
    5 (w tau)^2 in |lambda| and in zeta) and not when it is large (60 mm inlet, w tau ~ 1:
    the quasi-static damping is far more negative than the dynamic one, which is what the
    low-frequency slope c(0) < 0 extrapolated to the body mode gives)."""
    m = 1300.0
    st = pad.evaluate(ps, h, AMB)
    tau = float(st.indicators["pressure_time_constant"])
    body = RigidBody("b", m, np.zeros(3))
    el = SpringDamper("c", ElementKind.CUSHION, "b", np.zeros(3), Z_AXIS, float(st.stiffness),
                      float(st.damping), gap=h)
    dofs = [Dof("heave", "b", "z")]
    dyn_model = assemble("one", [body], dofs, [el], [], 0, {}, dynamics={
        "c": pad.state_space(ps, h, AMB)}, cushions="dynamic")
    qs_model = assemble("one", [body], dofs, [el], [], 0, {})
    mode_qs = modes(qs_model).modes[0]
    mode_dyn = modes(dyn_model).modes[0]
    w_qs = 2 * math.pi * (mode_qs.damped_natural_frequency_hz or 0.0)
    lam_qs = w_qs * complex(-(mode_qs.damping_ratio or 0.0),
                            math.sqrt(1 - (mode_qs.damping_ratio or 0.0) ** 2))
    root = _root(pad, m, ps, h, lam_qs)
    w_dyn = 2 * math.pi * (mode_dyn.damped_natural_frequency_hz or 0.0)
    zeta = mode_dyn.damping_ratio or 0.0
    lam_dyn = w_dyn * complex(-zeta, math.sqrt(1 - zeta**2))
    assert abs(lam_dyn - root) <= 1e-8 * abs(root)
    wt = abs(root) * tau
    if wt < 0.1:
        assert abs(w_qs - w_dyn) <= 5 * wt**2 * w_dyn
        assert abs((mode_qs.damping_ratio or 0.0) - zeta) <= 5 * wt**2
    else:
        assert wt > 0.5
        assert (mode_qs.damping_ratio or 0.0) < zeta - 0.05
    # the internal modes: the pressure relaxation, real and stable
    internal = modes(dyn_model).internal_modes
    assert internal and all(im.damping_ratio > 0 for im in internal)


def test_dynamic_and_quasi_static_modes_of_the_reference_pod(default_eq: Equilibrium) -> None:
    """The reference pod's cushions relax in ~1 ms (w tau <= 0.03 at its body modes), so
    dynamic and quasi-static body modes agree to (w tau)^2 ~ 1e-3 in frequency and
    damping ratio (bound 5 (w tau)^2); the extra modes are the cushions' pressure relaxation,
    real and stable, two per cushion."""
    tau = max(c.indicators["pressure_time_constant"] for c in default_eq.cushions)
    for view in ("3dof", "7dof"):
        r = compare(build(default_eq, view), build(default_eq, view, cushions="quasi-static"))
        assert r.quasi_static is not None
        for a, b in zip(r.modes, r.quasi_static.modes, strict=True):
            if a.rigid:
                continue
            assert a.damped_natural_frequency_hz is not None
            assert b.damped_natural_frequency_hz is not None
            wt = 2 * math.pi * a.frequency_hz * tau
            bound = 5 * wt**2
            assert a.damped_natural_frequency_hz == pytest.approx(
                b.damped_natural_frequency_hz, rel=bound)
            assert a.damping_ratio == pytest.approx(b.damping_ratio, abs=bound)
        assert len(r.internal_modes) == 2 * len(default_eq.cushions)
        assert all(im.damped_frequency_hz == 0.0 and im.damping_ratio == 1.0
                   for im in r.internal_modes)
        assert not any("unstable" in w for w in r.warnings)


def test_mounted_pads_damp_the_restrictive_pod(mounted_eq: Equilibrium) -> None:
    """The 60 mm inlet pod is pneumatic-hammer unstable on rigid pads (see the report); on a
    30 kg, 2 MN/m, 40 kN s/m mount every body mode is positively damped in both options,
    the pads' bounce is labelled, and the pad masses still add up to the pod's mass."""
    model = build(mounted_eq, "3dof")
    r = modes(model)
    body = [m for m in r.modes if not m.description.startswith("pad bounce")]
    assert len(body) == 3
    assert all(m.damping_ratio is not None and m.damping_ratio > 0 for m in body)
    pads = [m for m in r.modes if m.description.startswith("pad bounce")]
    assert len(pads) == len(mounted_eq.cushions)
    # rigid vertical translation: every DOF's heave 1 (pads included) carries the whole mass
    up = np.array([1.0 if d.freedom == "z" else 0.0 for d in model.dofs])
    assert up @ model.M @ up == pytest.approx(mounted_eq.parts.mass.mass, rel=1e-12)
    assert model.total_mass == pytest.approx(mounted_eq.parts.mass.mass, rel=1e-12)
    # the gap of a mounted cushion is gap0 + z_p
    out = model.outputs()
    i = model.labels.index(f"{mounted_eq.cushions[0].name}_pad_heave")
    x = np.zeros(model.state_size)
    x[i] = 1e-4
    assert (out.gap_map @ x)[0] == pytest.approx(1e-4)


def test_exact_solver_with_pressure_states_matches_solve_ivp(mounted_eq: Equilibrium) -> None:
    """The exact path (expm, first-order hold) against Radau (rtol 1e-10) with the pressure
    and pad states: displacements within 1e-7 of their peak, forces within 1e-6 of theirs
    (the integrator's tolerance, amplified by the stiff pressure states)."""
    model = build(mounted_eq, "3dof")
    prof = linear(4.903325, 1.0)
    a = simulate(model, prof, t_end=0.6, dt=0.005)
    b = simulate(model, prof, t_end=0.6, dt=0.005, solver="ode")
    peak = float(np.abs(a.displacement).max())
    assert peak > 0
    assert float(np.abs(a.displacement - b.displacement).max()) <= 1e-7 * peak
    assert float(np.abs(a.force - b.force).max()) <= 1e-6 * float(np.abs(a.force).max())


@pytest.mark.parametrize("view", ["3dof", "4dof", "7dof"])
def test_quasi_static_without_mounts_is_the_former_model(default_eq: Equilibrium,
                                                         view: str) -> None:
    """With quasi-static cushions and rigid pads the model has no internal states and its
    state matrix is exactly (bit for bit) that of M, C, K; the mechanical matrices do not
    depend on the option, so neither do the undamped modes."""
    qs = build(default_eq, view, cushions="quasi-static")
    dyn = build(default_eq, view)
    assert qs.internal_size == 0 and qs.labels == dyn.labels
    ss = StateSpace.from_model(qs)
    assert np.array_equal(ss.A, linalg.state_matrix(qs.M, qs.C, qs.K))
    assert np.array_equal(ss.B, linalg.state_input(qs.M, qs.b))
    for name in ("M", "C", "K", "b"):
        assert np.array_equal(getattr(qs, name), getattr(dyn, name))


def test_static_response_of_the_dynamic_model_is_the_quasi_static_one(
        default_eq: Equilibrium) -> None:
    """At s = 0 the pressure states settle, so the dynamic model's steady deflection under
    b equals K^-1 b of the quasi-static model (3-DOF: no rigid modes; round-off 1e-9)."""
    model = build(default_eq, "3dof")
    a, b = model.state_space()
    x = np.linalg.solve(a, -b)
    np.testing.assert_allclose(x[:model.size], np.linalg.solve(model.K, model.b), rtol=1e-9,
                               atol=1e-12 * float(np.abs(np.linalg.solve(model.K, model.b)).max()))


def test_element_forces_from_the_states_balance_the_accelerations(
        mounted_eq: Equilibrium) -> None:
    """Without geometric stiffness, M q'' = b a + sum_e J_e^T f_e: the dataset's element forces
    (a cushion's from its pressure states) and accelerations are consistent with the state
    equations (1e-9 of the largest generalised force: round-off of the products)."""
    model = build(mounted_eq, "3dof", geometric=False)
    ds = simulate(model, linear(4.903325, 1.0), t_end=0.5, dt=0.002)
    lhs = ds["acceleration"].values @ model.M
    rhs = np.outer(ds["profile_accel"].values, model.b) + ds["force"].values @ model.rows
    np.testing.assert_allclose(lhs, rhs, rtol=0, atol=1e-9 * np.abs(rhs).max())
    # the symmetric pod's roll stays at round-off (the states are not bitwise symmetric)
    roll = model.labels.index("roll")
    assert np.abs(ds["displacement"].values[:, roll]).max() <= 1e-12 * np.abs(
        ds["displacement"].values).max()
