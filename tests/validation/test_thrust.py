"""The thrust line: the drive/brake force acts at the array-track interface (MODEL.md §12).

Hand balances of the quasi-static pitch under a constant acceleration, written out from the
design and the equilibrium's per-element results (not from podsim's assembly), against the
3-DOF and 7-DOF views; the generalised force per newton at each interface against the views'
maneuver input b; and MuJoCo's b (its own kinematics, forces and torques at the bodies' CGs)
against ours, with a negative control that puts the thrust line back at the attachment.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from presets import equilibrium

from podsim.core.constants import G0
from podsim.design.schema import Module
from podsim.equilibrium import Equilibrium, solve
from podsim.models.views import build, interface_rows

A = 0.5 * G0  # [m/s^2] the study's constant acceleration
#: The hand balances place every lever arm at the trim as the views do (the rigid motion
#: r' = r + omega x r about the CG, written out in _placed), so only round-off in sums of
#: ~25 terms separates them (measured <= 1e-12). Without that placement the trim (pitch
#: 2.8e-5 rad on the industrial pod) moves a cushion arm by 0.9 m x 2.8e-5 = 2.5e-5 m, 3.5e-5
#: of the weak heave-pitch coupling; a thrust line at the link attachment instead of the
#: interface is off by 0.5 (the first test shows it).
REL = 1e-9


def _placed(eq: Equilibrium, r: np.ndarray) -> np.ndarray:
    """A lever arm r from the CG (design frame) at the trim: r + (roll, pitch, 0) x r."""
    return np.asarray(r + np.cross(np.array([eq.roll, eq.pitch, 0.0]), r))


def _pod_cg(eq: Equilibrium) -> np.ndarray:
    """Whole-pod CG by hand: the body and each module's mass at its link attachment."""
    d = eq.design
    body = np.array([d.body.cg.x, d.body.cg.y, d.body.cg.z])
    moment = d.body.mass * body
    for m in d.modules:
        ys = [g.y for g in d.magnets if g.module == m.name]
        moment = moment + m.mass * np.array([m.x, np.mean(ys), m.z])
    return np.asarray(moment / d.total_mass)


def _shares(eq: Equilibrium) -> dict[str, float]:
    d = eq.design
    assert d.drive is not None
    front, rear = sorted(d.modules, key=lambda m: m.x, reverse=True)
    return {front.name: d.drive.front_share, rear.name: 1.0 - d.drive.front_share}


def _hand_moment(eq: Equilibrium, at_attachment: bool = False) -> float:
    """Pitch moment about the pod CG per unit acceleration [N m per m/s^2]: the drive
    s_i m_tot along x at height z_i from the CG has the lever z_i (a force along +x below
    the CG pitches the nose up, negative pitch); the inertial loads -m_j a at the masses sum
    to zero moment about their own CG."""
    d = eq.design
    shares = _shares(eq)
    return sum(shares[m.name] * d.total_mass * _lever(eq, m, at_attachment)
               for m in d.modules)


def _lever(eq: Equilibrium, module: Module, at_attachment: bool = False) -> float:
    """Height of a module's interface (or attachment) above the pod CG at the trim [m]."""
    ys = [g.y for g in eq.design.magnets if g.module == module.name]
    z = module.z if at_attachment else module.interface_z
    r = np.array([module.x, np.mean(ys), z]) - _pod_cg(eq)
    return float(_placed(eq, r)[2])


def _hand_stiffness(eq: Equilibrium) -> tuple[float, float, float]:
    """(K_zz, K_z,theta, K_theta,theta) of the rigid pod at its CG, without geometric terms:
    every cushion a vertical spring k at x from the CG (row [1, -x]), every array its EDS
    spring k_m in series with its share k_l of the module's vertical link."""
    cg = _pod_cg(eq)
    rows: list[tuple[float, float]] = [
        (c.stiffness, float(_placed(eq, np.array([c.x, c.y, -cg[2]]))[0])) for c in eq.cushions]
    mods = {m.name: m for m in eq.design.modules}
    for res in eq.magnets:
        n = sum(1 for g in eq.design.magnets if g.module == res.module)
        k_l = mods[res.module].links.vertical_stiffness / n
        r = np.array([res.x, res.y, mods[res.module].z - cg[2]])
        rows.append((res.stiffness * k_l / (res.stiffness + k_l), float(_placed(eq, r)[0])))
    k_zz = sum(k for k, _ in rows)
    k_zt = -sum(k * x for k, x in rows)
    k_tt = sum(k * x * x for k, x in rows)
    return k_zz, k_zt, k_tt


def _hand_pitch(eq: Equilibrium) -> tuple[float, float]:
    """Quasi-static (heave, pitch) under A: K_zz z + K_zt theta = 0 and
    K_zt z + K_tt theta = M A, so theta = M A / (K_tt - K_zt^2 / K_zz), z = -K_zt theta / K_zz
    (a laterally symmetric pod: roll does not couple)."""
    k_zz, k_zt, k_tt = _hand_stiffness(eq)
    theta = _hand_moment(eq) * A / (k_tt - k_zt**2 / k_zz)
    return -k_zt * theta / k_zz, theta


def test_3dof_pitch_moment_is_the_thrust_line_at_the_interface() -> None:
    """Industrial pod: m_tot = 26 t, CG 0.9 m above the cushion faces, the array faces in
    that plane: M = -26,000 x 0.9 = -23,400 N m per m/s^2 (-229.5 kN m per g), 1.5 times the
    -15,600 N m of a thrust line at the 0.3 m link attachment."""
    eq = equilibrium("industrial-pod-v1")
    model = build(eq, "3dof", geometric=False)
    moment = _hand_moment(eq)
    assert model.b[model.index("pitch")] == pytest.approx(moment, rel=REL)
    # The round numbers hold to the trim's 3e-6 (see REL).
    assert moment == pytest.approx(-26000.0 * 0.9, rel=1e-5)
    old = _hand_moment(eq, at_attachment=True)
    assert moment / old == pytest.approx(1.5, rel=1e-5)
    assert abs(model.b[model.index("pitch")] / old - 1.0) > 0.4  # not the old thrust line


def test_3dof_quasi_static_pitch_is_the_hand_balance() -> None:
    """theta = M a / K_pitch with K_pitch = K_tt - K_zt^2 / K_zz, all written out; the view's
    K q = b a gives the same heave and pitch (measured -1.28e-4 rad at 0.5 g: the nose
    cushions, 9.6 m ahead, close by 1.2 mm, more than their 1 mm gap)."""
    eq = equilibrium("industrial-pod-v1")
    model = build(eq, "3dof", geometric=False)
    q = np.linalg.solve(model.K, model.b * A)
    z, theta = _hand_pitch(eq)
    assert q[model.index("pitch")] == pytest.approx(theta, rel=REL)
    assert q[model.index("heave")] == pytest.approx(z, rel=REL)
    assert abs(q[model.index("roll")]) <= 1e-12 * abs(theta)
    assert theta < 0  # accelerating pitches the nose up


def test_7dof_quasi_static_body_pitch_through_the_links() -> None:
    """In the half vehicle the drive acts on the modules (point masses); its couple about the
    attachment reaches the body through the (pitch-rigid) links and the net module forces
    through the longitudinal links at the attachment height. Statically that is the 3-DOF
    balance: the same body pitch, and each module sinks by its link's share of the
    attachment's motion, z_m = k_l dz_att / (k_l + sum k_m) (link and EDS springs in series).
    The surge is the rigid mode (b has no component along it): least squares fixes it."""
    eq = equilibrium("industrial-pod-v1")
    model = build(eq, "7dof", geometric=False)
    q = np.linalg.lstsq(model.K, model.b * A, rcond=None)[0]
    z, theta = _hand_pitch(eq)
    assert q[model.index("body_pitch")] == pytest.approx(theta, rel=REL)
    for m, role in zip(sorted(eq.design.modules, key=lambda m: -m.x), ("front", "rear"),
                       strict=True):
        k_m = sum(r.stiffness for r in eq.magnets if r.module == m.name)
        k_l = m.links.vertical_stiffness
        r = np.array([m.x, 0.0, m.z]) - _pod_cg(eq)
        dz_att = z - float(_placed(eq, r)[0]) * theta
        assert q[model.index(f"{role}_heave")] == pytest.approx(k_l * dz_att / (k_l + k_m),
                                                                rel=REL)
    # The body's own b entry is the couple of the drive about the attachments:
    # sum_i s_i m_tot (z_interface - z_attachment) = 26,000 x (0 - 0.3).
    assert model.b[model.index("body_pitch")] == pytest.approx(-26000.0 * 0.3, rel=1e-9)


@pytest.mark.parametrize("name", ["industrial-pod-v1", "asymmetric-pod"])
@pytest.mark.parametrize("view", ["3dof", "7dof"])
def test_b_is_the_inertial_loads_plus_the_drive_at_the_interfaces(name: str, view: str
                                                                   ) -> None:
    """b = (inertial -m_i on each surge freedom) + sum_i s_i m_tot rows_i, rows_i the
    generalised force per newton at module i's interface (also what the drag and the drive's
    take-up of it act through); 3-DOF rows: the pitch lever z_interface - z_cg."""
    eq = equilibrium(name)
    model = build(eq, view)
    rows = interface_rows(eq, model)
    shares = _shares(eq)
    drive = sum(shares[n] * eq.design.total_mass * r for n, r in rows.items())
    inertial = np.zeros(model.size)
    for dof in model.dofs:
        if dof.freedom == "x":
            inertial[model.index(dof.label)] = -model.bodies[dof.body].mass
    np.testing.assert_allclose(model.b, inertial + drive, rtol=0,
                               atol=1e-12 * np.max(np.abs(model.b)))
    if view == "3dof":
        for m in eq.design.modules:
            assert rows[m.name][model.index("pitch")] == pytest.approx(_lever(eq, m), rel=REL)


def test_raising_the_links_no_longer_removes_the_moment() -> None:
    """Raising both link attachments by 0.3 m changed the old 3-DOF moment by m_tot x 0.3;
    now only the CG moves (the modules' mass rises with the attachments):
    Delta b_pitch = -sum m_mod x 0.3 exactly, the interface stays where the arrays are."""
    eq = equilibrium("industrial-pod-v1")
    d = eq.design
    raised = d.replace({f"modules[{i}].z": m.z + 0.3 for i, m in enumerate(d.modules)})
    before = build(eq, "3dof").b[1]
    after = build(solve(raised), "3dof").b[1]
    expected = -sum(m.mass for m in d.modules) * 0.3
    assert after - before == pytest.approx(expected, rel=1e-3)
    assert abs(after - before) < 0.05 * d.total_mass * 0.3


@pytest.mark.parametrize("view", ["3dof", "7dof"])
def test_mujoco_b_carries_the_same_thrust_line(view: str) -> None:
    """MuJoCo's b (the change of its generalised force when the loads of 1 m/s^2 are applied
    as forces and torques at the bodies' CGs, posed by its own exact kinematics) equals ours
    on the asymmetric pod (unequal interface depths 0.300 m and 0.335 m below the
    attachments): measured <= 3.2e-7 of the largest entry (MuJoCo's balance shift). Negative
    control: our b with the thrust line at the attachments is >= 1e-2 away from MuJoCo's."""
    pytest.importorskip("mujoco", reason="MuJoCo is the 'verify' extra (podsim[verify])")
    from podsim.verify import mujoco_model as mm
    from podsim.verify.compare import B_TOL_MUJOCO, _mujoco_b
    from podsim.verify.pod import describe

    eq = equilibrium("asymmetric-pod")
    pod = mm.build(describe(eq, view))
    mj_b = _mujoco_b(pod)
    ours = build(eq, view).b
    scale = np.max(np.abs(ours))
    assert np.max(np.abs(mj_b - ours)) <= 1e-6 * scale
    d = eq.design
    old = d.replace({f"modules[{i}].face_z": m.z for i, m in enumerate(d.modules)})
    wrong = build(solve(old), view).b
    assert np.max(np.abs(mj_b - wrong)) >= 10 * B_TOL_MUJOCO * scale
    # The description's loads, stripped of the drive's couple, lose the body's pitch entry.
    if view == "7dof":
        desc = pod.description
        kept = tuple(ld for ld in desc.loads
                     if not (ld.body == "body" and not np.allclose(ld.point, _body_cg(eq))))
        bare = mm.build(dataclasses.replace(desc, loads=kept))
        i = desc.labels.index("body_pitch")
        assert abs(_mujoco_b(bare)[i] - ours[i]) >= 0.9 * abs(ours[i])


def _body_cg(eq: Equilibrium) -> np.ndarray:
    c = eq.design.body.cg
    return np.array([c.x, c.y, c.z])


def test_a_wrong_b_fails_the_verification_targets() -> None:
    """The b checks of ``podsim verify`` fail when an engine's b is off by more than its
    limit, and pass just inside it (frequencies, shapes and the response left out)."""
    from podsim.verify.compare import B_TOL_MUJOCO, B_TOL_SYMBOLIC, ModeRow, _checks

    row = ModeRow(1, False, "heave", 4.0, 4.0, 4.0, 0.0, 0.0, 1.0, 1.0, 1, 1)

    def b_checks(mj: float, sym: float) -> list[bool]:
        matrices = {"mujoco": {"b": mj}, "symbolic": {"b": sym}}
        return [c.passed for c in _checks([row], None, matrices)
                if c.name.startswith("maneuver input b")]

    assert b_checks(0.5 * B_TOL_MUJOCO, 0.5 * B_TOL_SYMBOLIC) == [True, True]
    assert b_checks(2 * B_TOL_MUJOCO, 0.0) == [False, True]
    assert b_checks(0.0, 2 * B_TOL_SYMBOLIC) == [True, False]
