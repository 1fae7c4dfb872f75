"""Our vibration models against equations of motion derived by Kane's method (sympy).

Two checks (issue 5): algebraic, on small pods whose every parameter is a symbol, against the
assembly's formula (MODEL.md §1/§7's rows ``K = sum k J^T J``, ``C = sum c J^T J`` plus the
geometric stiffness of the static forces); numerical, on both presets and both views, against
the matrices podsim assembles, and their modes.
"""

from __future__ import annotations

import numpy as np
import pytest
from presets import CASES, equilibrium

from podsim.analysis.modal import modes
from podsim.core.linalg import pair_modes, undamped_modes
from podsim.equilibrium import Equilibrium
from podsim.models.views import build
from podsim.verify.pod import describe

sympy = pytest.importorskip("sympy", reason="sympy is the 'verify' extra (podsim[verify])")

from podsim.verify import symbolic  # noqa: E402  (needs sympy)
from podsim.verify.compare import FREQ_TOL_SYMBOLIC, MAC_MIN  # noqa: E402


def zero(matrix: object) -> bool:
    m = sympy.Matrix(matrix).applyfunc(sympy.simplify)
    return bool(m.is_zero_matrix)


def test_generic_3dof_is_the_assembly_formula() -> None:
    """A rigid pod with two cushions at (x_i, y_i, z_i) and two modules (point masses
    m_j at (x_j, y_j, z_j), each with a magnet element there), every stiffness, damping,
    preload, mass, position and the body's full inertia tensor a symbol. Kane's linearised
    equations equal, as algebra:
    K = sum k J^T J + sum P z (e_pitch e_pitch^T + e_roll e_roll^T) with MODEL.md §7's
    J = [1, -x, y] (the second term: the vertical preloads below the CG turning with the
    body, podsim.models.kinematics.geometric_stiffness); C = sum c J^T J;
    M = [[m, 0, 0], [0, I_yy, I_xy], [0, I_xy, I_xx]] of the whole pod about its CG; and
    b = [0, sum s_j m f_j, 0] (the drive at the modules' array-track interface, height f_j
    from the CG, not at the modules' own height z_j)."""
    lay = symbolic.generic("3dof", cushions=2, modules=2)
    model = symbolic.derive(lay)
    k_f = sympy.zeros(3, 3)
    c_f = sympy.zeros(3, 3)
    for el in lay.elements:
        x, y, z = el.r_a
        row = sympy.Matrix([[1, -x, y]])
        k_f += el.k * row.T * row + el.P * z * sympy.diag(0, 1, 1)
        c_f += el.c * row.T * row
    assert zero(model.K - k_f)
    assert zero(model.C - c_f)
    body = lay.bodies[0]
    tensor = body.inertia + sum(
        (b.mass * (sympy.Matrix(b.offset).dot(sympy.Matrix(b.offset)) * sympy.eye(3)
                   - sympy.Matrix(b.offset) * sympy.Matrix(b.offset).T) for b in lay.bodies),
        sympy.zeros(3, 3))
    m_tot = sum((b.mass for b in lay.bodies), sympy.Integer(0))
    m_f = sympy.Matrix([[m_tot, 0, 0], [0, tensor[1, 1], tensor[1, 0]],
                        [0, tensor[0, 1], tensor[0, 0]]])
    assert zero(model.M - m_f)
    s1, s2, f1, f2 = sympy.symbols("s_1 s_2 f_1 f_2", real=True)
    b_f = sympy.Matrix([0, m_tot * (s1 * f1 + s2 * f2), 0])
    assert zero(model.b - b_f)


def test_generic_7dof_is_model_md_rows() -> None:
    """MODEL.md §7's half vehicle with symbols: cushion station J = [0, 1, -x_j, 0, 0, 0, 0],
    front vertical link [0, 1, -l_f, 0, -1, 0, 0], rear [0, 1, l_r, 0, 0, 0, -1], front
    longitudinal [1, 0, -h_f, -1, 0, 0, 0], rear [1, 0, -h_r, 0, 0, -1, 0], EDS [.., 1, ..]
    under each module; plus the geometric term of the body-side preloads, P z on the pitch
    diagonal (z_j for the cushions, -h for the links). M = diag(m_b, m_b, I_b, m_f, m_f,
    m_r, m_r); b: -m_i per surge, the drive s_i m_tot on each module and its couple about the
    attachment on the body pitch, -m_tot (s_f e_f + s_r e_r) for interfaces e_i below the
    attachments (a force along x at height z from the CG has the pitch lever z)."""
    lay = symbolic.generic("7dof", cushions=2)
    model = symbolic.derive(lay)
    s = sympy.symbols
    l_f, h_f, l_r, h_r = s("l_f h_f l_r h_r", real=True)
    rows = {"link-v-f": [0, 1, -l_f, 0, -1, 0, 0], "link-v-r": [0, 1, l_r, 0, 0, 0, -1],
            "link-x-f": [1, 0, -h_f, -1, 0, 0, 0], "link-x-r": [1, 0, -h_r, 0, 0, -1, 0],
            "eds-f": [0, 0, 0, 0, 1, 0, 0], "eds-r": [0, 0, 0, 0, 0, 0, 1]}
    k_f = sympy.zeros(7, 7)
    c_f = sympy.zeros(7, 7)
    pitch = sympy.zeros(7, 7)
    pitch[2, 2] = 1
    for el in lay.elements:
        if el.name.startswith("cushion"):
            x, _, z = el.r_a
            row = sympy.Matrix([[0, 1, -x, 0, 0, 0, 0]])
            k_f += el.P * z * pitch
        else:
            row = sympy.Matrix([rows[el.name]])
            if el.name.startswith("link-v"):
                k_f += el.P * el.r_a[2] * pitch
        k_f += el.k * row.T * row
        c_f += el.c * row.T * row
    assert zero(model.K - k_f)
    assert zero(model.C - c_f)
    m_b, m_f, m_r, i_b, s_f, s_r, e_f, e_r = s("m_b m_f m_r I_b s_f s_r e_f e_r", real=True)
    assert zero(model.M - sympy.diag(m_b, m_b, i_b, m_f, m_f, m_r, m_r))
    m_tot = m_b + m_f + m_r
    assert zero(model.b - sympy.Matrix([-m_b, 0, -m_tot * (s_f * e_f + s_r * e_r),
                                        s_f * m_tot - m_f, 0, s_r * m_tot - m_r, 0]))


@pytest.fixture(scope="module", params=CASES, ids=[f"{d}-{v}" for d, v in CASES])
def case(request: pytest.FixtureRequest) -> tuple[Equilibrium, str, tuple[np.ndarray, ...]]:
    eq = equilibrium(request.param[0])
    sym = symbolic.for_design(describe(eq, request.param[1]))
    return eq, request.param[1], sym.evaluate()


def test_design_matrices_are_ours_to_round_off(
        case: tuple[Equilibrium, str, tuple[np.ndarray, ...]]) -> None:
    """Kane's M, C, K, b for the design equal podsim's assembled ones: same linearisation
    point, same parameters, so only round-off in sums of ~30 terms differs (measured
    <= 2.3e-16 of the largest entry; 1e-12 leaves room for other platforms)."""
    eq, view, (m, c, k, b) = case
    ours = build(eq, view, geometric=True)
    for name, a, ref in (("M", m, ours.M), ("C", c, ours.C), ("K", k, ours.K), ("b", b, ours.b)):
        assert np.max(np.abs(a - ref)) <= 1e-12 * np.max(np.abs(ref)), name


def test_design_frequencies_and_shapes(case: tuple[Equilibrium, str, tuple[np.ndarray, ...]]
                                       ) -> None:
    """Issue 5: frequencies to 1e-9 relative (measured <= 4e-16), MAC >= 0.99 (measured 1 to
    round-off); the 7-DOF rigid surge is rigid in both."""
    eq, view, (m, _, k, _) = case
    ours_model = build(eq, view, geometric=True)
    ours = modes(ours_model)
    sym = undamped_modes(m, k)
    f_s = sym.frequencies_hz
    pair, macs = pair_modes(ours.vectors, sym.shapes, ours_model.M)
    for mode, j, mac_value in zip(ours.modes, pair, macs, strict=True):
        assert mac_value >= MAC_MIN
        assert mac_value >= 1 - 1e-9  # what round-off allows
        if mode.rigid:
            assert f_s[j] == 0.0
        else:
            assert f_s[j] == pytest.approx(mode.frequency_hz, rel=FREQ_TOL_SYMBOLIC)


def test_without_static_loads_it_is_the_plain_form() -> None:
    """With g = 0 and every preload 0 the derivation has no geometric stiffness: it equals
    ``build(..., geometric=False)`` (MODEL.md §7's plain sum k J^T J), and differs from the
    default by the 2.3 % of the roll stiffness the preloads take away."""
    eq = equilibrium("industrial-pod-v1")
    desc = describe(eq, "3dof")
    _, _, k_plain, _ = symbolic.for_design(desc, static_loads=False).evaluate()
    plain = build(eq, "3dof", geometric=False).K
    assert np.max(np.abs(k_plain - plain)) <= 1e-12 * np.max(np.abs(plain))
    loaded = build(eq, "3dof", geometric=True).K
    assert k_plain[2, 2] / loaded[2, 2] - 1 == pytest.approx(0.0235, abs=2e-3)


def test_latex_of_the_equations_of_motion() -> None:
    """One equation per DOF, in an align* block, with dotted coordinates and the maneuver."""
    text = symbolic.derive(symbolic.generic("3dof", cushions=2, modules=2)).latex()
    assert text.startswith("\\begin{align*}") and text.rstrip().endswith("\\end{align*}")
    rows = text.split("\\\\\n")
    assert len(rows) == 3
    assert "\\ddot{z}" in rows[0] and "\\ddot{\\theta}" in rows[1] and "\\ddot{\\phi}" in rows[2]
    assert "a" in rows[1].split("&=")[1]  # the drive's pitch moment
    assert rows[0].split("&=")[1].strip() == "0"  # no heave input
