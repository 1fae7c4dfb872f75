"""The vibration views of the default design against independent references.

- K from the nonlinear force laws: central finite differences of the generalised forces on the
  rigid pod under exact rotations (scipy Rotation) reproduce the assembled 3-DOF K.
- Hand assembly from the equilibrium report's numbers (no podsim assembly code).
- Limits between views: stiff links take the 7-DOF model to the 3-DOF one; dropping the
  longitudinal freedoms and the cushions from the 7-DOF assembly gives the 4-DOF one.
- Paper claim 3 (MODEL.md §10).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from podsim.analysis.modal import modes
from podsim.assembly.statics import array_static
from podsim.core.constants import G0
from podsim.design import Design, load
from podsim.equilibrium import Equilibrium, solve
from podsim.models.kinematics import geometric_stiffness
from podsim.models.views import VIEWS, build


@pytest.fixture(scope="module", params=["industrial-pod-v1", "asymmetric-pod"])
def eq(request: pytest.FixtureRequest, design: Design) -> Equilibrium:
    """Both presets: the asymmetric one (CG off-centre in x and y, unequal modules, uneven
    cushion spacing) makes sure agreement is not an accident of symmetry."""
    if request.param == "industrial-pod-v1":
        return solve(design)
    other = load(request.param)
    assert isinstance(other, Design)
    return solve(other)


@pytest.fixture(scope="module")
def default_eq(design: Design) -> Equilibrium:
    return solve(design)


@pytest.mark.parametrize("view", sorted(VIEWS))
def test_matrices_symmetric_and_k_has_exactly_the_declared_rigid_modes(eq: Equilibrium,
                                                                       view: str) -> None:
    model = build(eq, view)
    for mat in (model.M, model.C, model.K):
        np.testing.assert_array_equal(mat, mat.T)
    assert np.all(np.linalg.eigvalsh(model.M) > 0)
    # K is PSD up to round-off: eigenvalues of K scaled by M (generalised problem).
    w2 = np.linalg.eigvals(np.linalg.solve(model.M, model.K)).real
    top = np.max(w2)
    assert np.all(w2 > -1e-9 * top)
    assert int(np.sum(np.abs(w2) <= 1e-9 * top)) == model.rigid_modes
    assert all("omega tau" in w for w in modes(model).warnings)


def test_coupled_drive_removes_the_rigid_surge(default_eq: Equilibrium) -> None:
    """A synchronous-motor drive (a spring to the guideway) makes K positive definite, and the
    pod's surge on the drive spring is the lowest mode. Closed form: the whole pod on each
    module's drive share s_i k_d in series with its longitudinal link k_x,
    k_eff = sum s_i k_d k_x / (s_i k_d + k_x); the small surge-pitch coupling through the
    links' height below the body CG is what the 0.5 % tolerance leaves for."""
    d = default_eq.design.replace({"drive.mode": "coupled", "drive.stiffness": 5e6,
                                   "drive.damping": 1e5})
    model = build(d, "7dof")
    assert model.rigid_modes == 0 and not np.any(model.b[[0, 3, 5]] > 0)
    np.testing.assert_allclose(model.b, -np.diag(model.M) * [1, 0, 0, 1, 0, 1, 0])
    result = modes(model)
    first = result.modes[0]
    assert not first.rigid and first.energy["body_surge"] > 0.9
    k_eff = sum(0.5 * 5e6 * m.links.longitudinal_stiffness
                / (0.5 * 5e6 + m.links.longitudinal_stiffness) for m in d.modules)
    assert d.drive is not None and d.drive.front_share == 0.5
    f_closed = math.sqrt(k_eff / model.total_mass) / (2 * math.pi)
    assert first.frequency_hz == pytest.approx(f_closed, rel=5e-3)


def test_mass_and_cg_agree_between_views(eq: Equilibrium) -> None:
    ref = build(eq, "3dof")
    for view in ("4dof", "7dof"):
        other = build(eq, view)
        assert other.total_mass == pytest.approx(ref.total_mass, rel=1e-14)
        np.testing.assert_allclose(other.cg, ref.cg, rtol=0, atol=1e-12)
    total = eq.design.body.mass + sum(m.mass for m in eq.design.modules)
    assert ref.total_mass == pytest.approx(total, rel=1e-14)


def _generalised_forces(eq: Equilibrium, dq: np.ndarray) -> np.ndarray:
    """(F_z, M_y, M_x) on the rigid pod from the nonlinear force laws, with the pod moved from
    equilibrium by dq = (heave, pitch, roll) as an exact rotation vector (rx = roll, ry = pitch).

    Each cushion/array force is vertical, of the magnitude its law gives at the vertical
    displacement of its point; moments are taken about the moved CG.
    """
    parts = eq.parts
    cg = parts.mass.cg
    q0 = np.array([eq.heave, eq.pitch, eq.roll]) + dq
    rot = Rotation.from_rotvec([q0[2], q0[1], 0.0])
    total = np.zeros(3)
    points, forces = [], []
    for c in parts.cushions:
        r = np.array([c.x, c.y, -cg[2]])
        dz = q0[0] + (rot.apply(r) - r)[2]
        st = c.model.evaluate(c.supply_pressure, c.ref_gap + dz, parts.ambient)
        points.append(rot.apply(r))
        forces.append(float(np.asarray(st.lift).reshape(-1)[0]))
    mods = {m.name: m for m in eq.design.modules}
    for m in parts.magnets:
        r = np.array([m.x, m.y, mods[m.module].z - cg[2]])
        dz = q0[0] + (rot.apply(r) - r)[2]
        _, state = array_static(m, float(dz), parts.speed)
        points.append(rot.apply(r))
        forces.append(float(state.lift))
    for p, f in zip(points, forces, strict=True):
        moment = np.cross(p, [0.0, 0.0, f])
        total += np.array([f, moment[1], moment[0]])
    total[0] -= parts.mass.mass * G0
    return total


def test_3dof_stiffness_is_the_derivative_of_the_nonlinear_forces(eq: Equilibrium) -> None:
    """Central differences, steps 1e-7 m and 1e-8 rad: the force laws' curvature gives a
    truncation error ~ (h/gap)^2 ~ 1e-8, round-off ~ eps W / (k h) ~ 1e-9 (the result is the
    same to 5e-7 for steps 1e-6 to 1e-8). The equilibrium is solved with MODEL.md §1's
    small-angle gaps; the exact rotation used here moves each gap by a further
    -z (theta^2 + phi^2) / 2 (4e-8 m for the asymmetric pod's 2.9e-4 rad roll), which changes
    the stiffnesses by ~ dh/h ~ 4e-5. Measured worst column error: 2.3e-7 (default pod),
    2.1e-5 (asymmetric pod); tolerance 1e-4 of each column's largest entry. Lever arms taken
    in the reference instead of the equilibrium attitude would miss by 3.4e-5 and 2.4e-4, and
    without the geometric term the roll entry would be off by W z_face / K_roll ~ 2.3 %."""
    model = build(eq, "3dof")
    steps = np.array([1e-7, 1e-8, 1e-8])
    k_fd = np.zeros((3, 3))
    for j in range(3):
        e = np.zeros(3)
        e[j] = steps[j]
        k_fd[:, j] = -(_generalised_forces(eq, e) - _generalised_forces(eq, -e)) / (2 * steps[j])
    for j in range(3):
        scale = np.max(np.abs(model.K[:, j]))
        np.testing.assert_allclose(k_fd[:, j], model.K[:, j], rtol=0, atol=1e-4 * scale)
    no_geo = build(eq, "3dof", geometric=False)
    assert abs(no_geo.K[2, 2] / k_fd[2, 2] - 1) > 0.01


def test_3dof_frequencies_follow_from_the_equilibrium_report(eq: Equilibrium) -> None:
    """Hand assembly from `podsim equilibrium --json` numbers and the mass properties."""
    data = eq.to_dict()
    mp = eq.parts.mass
    heights = {m.name: m.z - mp.cg[2] for m in eq.design.modules}
    k = np.zeros((3, 3))
    for e in data["cushions"] + data["magnets"]:
        if e["kind"] == "cushion":
            kk, z = e["stiffness"], -mp.cg[2]
        else:
            kk, z = e["series_stiffness"], heights[e["module"]]
        # Lever arms in the equilibrium attitude: x + z theta, y - z phi (MODEL.md §1).
        x, y = e["x"] + z * data["pitch"], e["y"] - z * data["roll"]
        row = np.array([1.0, -x, y])
        k += kk * np.outer(row, row)
    # Kinetic energy 1/2 w^T I w with the tensor's own (already negative) products.
    inertia = mp.tensor
    m = np.array([[mp.mass, 0, 0], [0, inertia[1, 1], inertia[1, 0]],
                  [0, inertia[0, 1], inertia[0, 0]]])
    hand = np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(m, k)).real)) / (2 * math.pi)
    model = build(eq, "3dof", geometric=False)
    np.testing.assert_allclose(modes(model).frequencies_hz, hand, rtol=1e-10)


def _stiff_links(design: Design, factor: float) -> Design:
    changes: dict[str, object] = {}
    for i, mod in enumerate(design.modules):
        changes[f"modules[{i}].links.vertical_stiffness"] = mod.links.vertical_stiffness * factor
        changes[f"modules[{i}].links.longitudinal_stiffness"] = \
            mod.links.longitudinal_stiffness * factor
    return design.replace(changes)


def test_7dof_with_stiff_links_tends_to_3dof_heave_and_pitch(design: Design) -> None:
    """Links 1e4 times stiffer: the module-on-link corrections are O(k_eds / k_link) ~ 1e-4,
    so the 7-DOF heave-pitch pair meets the 3-DOF pair within 1e-3; at the real links they
    differ by more (the test shows the convergence, not a coincidence)."""
    def pairs(d: Design) -> tuple[np.ndarray, np.ndarray]:
        three = [m.frequency_hz for m in modes(build(d, "3dof")).modes if m.energy["roll"] < 0.5]
        seven = [m.frequency_hz for m in modes(build(d, "7dof")).modes if not m.rigid][:2]
        return np.array(three), np.array(seven)

    f3, f7 = pairs(_stiff_links(design, 1e4))
    assert f3.size == f7.size == 2
    np.testing.assert_allclose(f7, f3, rtol=1e-3)
    f3_real, f7_real = pairs(design)
    assert np.max(np.abs(f7_real / f3_real - 1)) > 10 * np.max(np.abs(f7 / f3 - 1))


@pytest.mark.parametrize("geometric", [False, True])
def test_4dof_is_the_7dof_without_longitudinal_dofs_and_cushions(eq: Equilibrium,
                                                                 geometric: bool) -> None:
    """Paper claim 7: subtract the cushions' (and longitudinal elements') contributions from the
    7-DOF assembly, delete the surge rows and columns: exactly the 4-DOF matrices."""
    seven = build(eq, "7dof", geometric=geometric)
    four = build(eq, "4dof", geometric=geometric)
    dropped = {"cushion", "link-longitudinal", "drive"}
    k_drop, c_drop = seven.part(dropped)
    if geometric:
        for el in seven.elements:
            if el.kind in dropped and el.preload:
                k_drop = k_drop + geometric_stiffness(el, seven.bodies, seven.dofs)
    keep = [seven.index(label) for label in four.labels]
    sub = np.ix_(keep, keep)
    scale = np.max(np.abs(four.K))
    np.testing.assert_allclose((seven.K - k_drop)[sub], four.K, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose((seven.C - c_drop)[sub], four.C, rtol=0,
                               atol=1e-12 * np.max(np.abs(four.C)))
    np.testing.assert_array_equal(seven.M[sub], four.M)


def test_paper_claim_3_mode_order_on_the_default_design(default_eq: Equilibrium) -> None:
    """MODEL.md §10 claim 3. Found: mode 1 pure roll (3.28 Hz), mode 2 heave-pitch in the
    opposite sense (node behind the CG), mode 3 in the same sense (node far ahead). Roll is
    lowest because the cushions' lateral lever (+-0.625 m) is short against the roll inertia,
    while pitch has +-9.6 m levers; the nose-heavy CG couples heave and pitch."""
    result = modes(build(default_eq, "3dof"))
    m1, m2, m3 = result.modes
    assert m1.energy["roll"] > 0.999 and m1.description == "pure roll"
    assert m2.sense == "opposite" and m2.description.startswith("heave–pitch")
    assert m3.sense == "same" and m3.description.startswith("heave–pitch")
    assert m2.node_x_m is not None and m2.node_x_m < 0


def test_quasi_static_cushion_laws_hold_at_the_body_modes(default_eq: Equilibrium) -> None:
    """The linear models use each cushion's static stiffness and low-frequency damping. The
    plenum's pressure dynamics give the exact dynamic stiffness K(i omega) (validated against
    the nonlinear two-volume ODE in test_cushion_damping.py). Re-assembling the 3-DOF stiffness
    with Re K(i omega_n) at each mode's own frequency moves that mode by less than 1e-3
    (Re K / k - 1 is 5e-4 at 4 Hz, 1.2e-2 at 20 Hz), so no pressure states are needed for the
    body modes."""
    eq = default_eq
    model = build(eq, "3dof")
    result = modes(model)
    cushion_rows = [i for i, el in enumerate(model.elements) if el.kind == "cushion"]
    for mode in result.modes:
        s = 2j * math.pi * mode.frequency_hz
        k = model.K.copy()
        for i in cushion_rows:
            c = eq.parts.cushions[i]
            res = eq.cushions[i]
            dyn = complex(np.asarray(c.model.dynamic_stiffness(
                c.supply_pressure, res.gap, eq.parts.ambient, s)).reshape(-1)[0])
            row = model.rows[i]
            k += (dyn.real - res.stiffness) * np.outer(row, row)
        w2 = np.linalg.eigvals(np.linalg.solve(model.M, k)).real
        f_dyn = math.sqrt(w2[np.argmin(np.abs(w2 - (2 * math.pi * mode.frequency_hz) ** 2))])
        assert f_dyn / (2 * math.pi) == pytest.approx(mode.frequency_hz, rel=1e-3)
