"""The MJCF that podsim.verify writes: well-formed, and its bodies, masses, inertias, sites and
element laws are the design's (checked with MuJoCo's own compiled model, not podsim's M)."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest

from podsim.api import explicit as load_explicit
from podsim.assembly.massprops import mass_properties
from podsim.core.errors import DesignError
from podsim.equilibrium import Equilibrium, solve
from podsim.verify.pod import BODY, PodDescription, describe

mujoco = pytest.importorskip("mujoco", reason="MuJoCo is the 'verify' extra (podsim[verify])")

from podsim.verify import mujoco_model as mm  # noqa: E402  (needs mujoco)

DESIGNS = ["industrial-pod-v1", "asymmetric-pod"]


@pytest.fixture(scope="module", params=DESIGNS)
def eq(request: pytest.FixtureRequest) -> Equilibrium:
    return solve(load_explicit(request.param)[0])


@pytest.fixture(scope="module", params=["3dof", "7dof"])
def pod(request: pytest.FixtureRequest, eq: Equilibrium) -> mm.MujocoPod:
    return mm.build(describe(eq, request.param))


def test_mjcf_is_well_formed_and_names_every_dof_element_and_keyframe(pod: mm.MujocoPod
                                                                     ) -> None:
    root = ET.fromstring(pod.xml)
    assert root.tag == "mujoco"
    desc = pod.description
    joints = [j.get("name") for j in root.iter("joint")]
    assert joints == desc.labels
    actuators = root.find("actuator")
    assert actuators is not None
    assert [a.get("name") for a in actuators] == [e.name for e in desc.elements]
    assert {k.get("name") for k in root.iter("key")} == {"equilibrium", "podsim-trim"}
    # The text compiles on its own (nothing lives only in the compiled model).
    again = mujoco.MjModel.from_xml_string(pod.xml)
    assert again.nv == len(desc.dofs) and again.nu == len(desc.elements)


def test_masses_and_composite_inertia_are_the_designs(pod: mm.MujocoPod, eq: Equilibrium
                                                      ) -> None:
    """MuJoCo's compiled masses are the design's, and MuJoCo's own composition of them (its
    mass matrix at qpos = 0) is the whole-pod inertia of ``podsim.assembly.massprops`` for the rigid
    3-DOF pod, and the body's own for the 7-DOF body (whose frame carries the trim roll phi,
    so its pitch inertia is cos^2 phi I_yy + sin^2 phi I_zz). Round-off only (1e-12): the
    parallel-axis sums are of a few terms of up to 1e6 kg m^2."""
    m = pod.model
    design = eq.design
    masses = {m.body(i).name: float(m.body_mass[i]) for i in range(1, m.nbody)}
    expected = {BODY: design.body.mass, **{f"module-{x.name}": x.mass for x in design.modules}}
    assert masses == pytest.approx(expected, rel=1e-15)
    assert sum(masses.values()) == pytest.approx(design.total_mass, rel=1e-15)
    data = mujoco.MjData(m)
    mujoco.mj_forward(m, data)
    mass = mm._full_mass(mujoco, m, data)[np.ix_(pod.dof_index, pod.dof_index)]
    mp = mass_properties(design)
    if pod.description.view == "3dof":
        np.testing.assert_allclose(data.subtree_com[1], mp.cg, rtol=0, atol=1e-12)
        ours = np.array([[mp.mass, 0, 0], [0, mp.tensor[1, 1], mp.tensor[1, 0]],
                         [0, mp.tensor[0, 1], mp.tensor[0, 0]]])
    else:
        mods = sorted(design.modules, key=lambda x: -x.x)
        phi = pod.description.roll
        i_pitch = np.cos(phi) ** 2 * mp.body_inertia[1] + np.sin(phi) ** 2 * mp.body_inertia[2]
        ours = np.diag([mp.body_mass, mp.body_mass, i_pitch, mods[0].mass,
                        mods[0].mass, mods[1].mass, mods[1].mass])
    np.testing.assert_allclose(mass, ours, rtol=1e-12, atol=1e-12 * np.max(ours))


def test_sites_sit_at_the_design_points_and_pose_to_the_trim(pod: mm.MujocoPod) -> None:
    """At qpos = 0 every element's site is at its design point (the 7-DOF body, which has no
    roll freedom, turned by the trim roll about the pod CG); at the keyframe ``podsim-trim``
    a point of the pod body is where MODEL.md §1's small-angle trim motion puts it, to the
    second-order terms of the exact rotation, |omega|^2 |r| / 2 (~5e-7 m for the asymmetric
    pod's 2.9e-4 rad roll at 11 m), and a 7-DOF module sits at its link attachment."""
    m = pod.model
    desc = pod.description
    data = mujoco.MjData(m)
    mujoco.mj_kinematics(m, data)
    phi = desc.roll if desc.view == "7dof" else 0.0
    rolled = np.array([[1, 0, 0], [0, np.cos(phi), -np.sin(phi)], [0, np.sin(phi), np.cos(phi)]])
    for el in desc.elements:
        expected = el.point_a
        if el.body_a == BODY:
            expected = desc.pivot + rolled @ (el.point_a - desc.pivot)
        np.testing.assert_allclose(data.site_xpos[m.site(f"{el.name}:a").id], expected,
                                   rtol=0, atol=1e-12)
    data.qpos[:] = pod.qpos_trim
    mujoco.mj_kinematics(m, data)
    omega = np.array([desc.roll, desc.pitch, 0.0])
    for el in desc.elements:
        if el.body_a != BODY and desc.body(el.body_a).carrier is None:
            # A 7-DOF module only translates: it follows its link attachment in x and z.
            link = next(e for e in desc.elements
                        if e.kind == "link-vertical" and e.body_b == el.body_a)
            module = data.xpos[m.body(f"module-{el.body_a}").id]
            attach = data.site_xpos[m.site(f"{link.name}:a").id]
            np.testing.assert_allclose(module[[0, 2]], attach[[0, 2]], rtol=0, atol=1e-12)
            continue
        r = el.point_a - desc.pivot
        first_order = el.point_a + np.array([0, 0, desc.heave]) + np.cross(omega, r)
        bound = 0.5 * float(omega @ omega) * np.linalg.norm(r) + 1e-12
        got = data.site_xpos[m.site(f"{el.name}:a").id]
        assert np.linalg.norm(got - first_order) <= 1.01 * bound, el.name


def test_each_element_is_a_preloaded_spring_damper_along_its_direction(pod: mm.MujocoPod
                                                                       ) -> None:
    """At the trim every element carries its equilibrium force; moving the first body's
    point by dz (heave) changes a vertical element's force by -k dz, and a velocity by -c v
    (the affine bias of the actuator: F = P - k (L - L_eq) - c L')."""
    m = pod.model
    desc = pod.description
    data = mujoco.MjData(m)
    data.qpos[:] = pod.qpos_trim
    mujoco.mj_forward(m, data)
    forces = np.array(data.actuator_force)
    np.testing.assert_allclose(forces, [e.preload for e in desc.elements], rtol=1e-12,
                               atol=1e-9)
    heave = next(i for d, i in zip(desc.dofs, pod.dof_index, strict=True)
                 if d.body == BODY and d.freedom == "z")
    dz, vz = 1e-5, 1e-3
    data.qpos[heave] += dz
    data.qvel[heave] = vz
    mujoco.mj_forward(m, data)
    for i, el in enumerate(desc.elements):
        on_body = desc.body(el.body_a).carrier == BODY or el.body_a == BODY
        moves = dz * el.direction[2] if on_body else 0.0
        expected = el.preload - el.stiffness * moves - el.damping * moves / dz * vz
        assert data.actuator_force[i] == pytest.approx(expected, rel=1e-9,
                                                       abs=1e-9 * el.stiffness * dz), el.name


def test_without_static_loads_nothing_is_loaded_at_the_trim(eq: Equilibrium) -> None:
    pod = mm.build(describe(eq, "3dof"), mm.MujocoSettings(static_loads=False))
    assert float(pod.model.opt.gravity[2]) == 0.0
    data = pod.data_at_equilibrium()
    assert np.max(np.abs(data.actuator_force)) <= 1e-9
    np.testing.assert_array_equal(pod.qpos_eq, pod.qpos_trim)


def test_description_of_an_unknown_view_names_the_option(eq: Equilibrium) -> None:
    with pytest.raises(DesignError, match="model = '4dof'"):
        describe(eq, "4dof")


def test_the_3dof_magnet_is_the_link_and_eds_in_series(eq: Equilibrium) -> None:
    """The description reads k_m and the link from the equilibrium and the design, not from
    podsim.models: with k_l the module's vertical link per array, 1/k_s = 1/k_m + 1/k_l."""
    desc: PodDescription = describe(eq, "3dof")
    magnets = [e for e in desc.elements if e.kind == "magnet"]
    assert len(magnets) == len(eq.magnets)
    for el, res in zip(magnets, eq.magnets, strict=True):
        mod = next(x for x in eq.design.modules if x.name == res.module)
        n = sum(1 for g in eq.design.magnets if g.module == mod.name)
        k_l = mod.links.vertical_stiffness / n
        assert 1 / el.stiffness == pytest.approx(1 / res.stiffness + 1 / k_l, rel=1e-14)
