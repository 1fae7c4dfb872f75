"""Mounted pads in the nonlinear model: the extended linear view against the mount
convention written out by hand, the nonlinear model's tangent against it, and the stiff-mount
limit against the rigid-pad view."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla
from presets import equilibrium

from podsim.api import size
from podsim.core.kinds import ElementKind
from podsim.equilibrium import solve
from podsim.models.nonlinear import build_nonlinear

MOUNT = {"mass": 40.0, "stiffness": 2e7, "damping": 2e4}


def mounted(mount: dict) -> object:
    design = size("industrial-pod-v1").replace({"pads.main.mount": mount})
    return solve(design)


def test_the_nonlinear_model_linearises_about_the_quasi_static_mounted_view() -> None:
    """The nonlinear model replaces the quasi-static view, whose mounted pads have their own
    heave freedoms and mounts (its matrices are checked against the mount convention written
    out by hand in test_dynamic_cushions): the same M, C, K and b, bit for bit, one mount per
    pad, the pad freedoms after the pod's in cushion order."""
    from podsim.models.views import build

    eq = mounted(MOUNT)
    model = build_nonlinear(eq, "3dof", tabulated=False)
    view = build(eq, "3dof", cushions="quasi-static")
    lin = model.linear
    n, p = 3, len(model.pads)
    assert p == 20 and lin.size == n + p
    assert model.pads == [f"c{i + 1:02d}" for i in range(p)]
    assert lin.labels[n:] == [f"c{i + 1:02d}_pad_heave" for i in range(p)]
    for got, want in ((lin.M, view.M), (lin.K, view.K), (lin.C, view.C), (lin.b, view.b)):
        np.testing.assert_array_equal(got, want)
    assert sum(el.kind == ElementKind.MOUNT for el in lin.elements) == p
    # The pad masses are out of the body's vertical inertia and on the pads.
    assert lin.M[0, 0] == pytest.approx(eq.parts.mass.mass - p * MOUNT["mass"], rel=1e-12)
    np.testing.assert_allclose(np.diag(lin.M)[n:], MOUNT["mass"], rtol=1e-12)


@pytest.mark.parametrize("view", ["3dof", "7dof"])
def test_tangent_at_the_trim_is_the_extended_view(view: str) -> None:
    """Central differences (h = 10 nm, laws untabulated) of the internal force in q and q'
    give -K and -C of the extended view: the same 1e-6 bound as the rigid-pad test."""
    model = build_nonlinear(mounted(MOUNT), view, drag=False, tabulated=False)
    lin = model.linear
    n, h = lin.size, 1e-8
    zero = np.zeros(n)
    jk, jc = np.zeros((n, n)), np.zeros((n, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = h
        jk[:, j] = (model.internal_force(e, zero, model.speed)[0]
                    - model.internal_force(-e, zero, model.speed)[0]) / (2 * h)
        jc[:, j] = (model.internal_force(zero, e, model.speed)[0]
                    - model.internal_force(zero, -e, model.speed)[0]) / (2 * h)
    np.testing.assert_allclose(-jk, lin.K, rtol=0, atol=1e-6 * np.abs(lin.K).max())
    np.testing.assert_allclose(-jc, lin.C, rtol=0, atol=1e-6 * np.abs(lin.C).max())


def test_a_stiff_light_mount_is_the_rigid_pad() -> None:
    """k_s = 1e11 N/m and m_p = 1 kg: the body modes of the extended view are those of the
    rigid-pad view within the series softening k_c / k_s ~ 1e-4 (5e-4 allowed); the pad
    modes sit far above (> 1 kHz)."""
    model = build_nonlinear(mounted({"mass": 1.0, "stiffness": 1e11, "damping": 0.0}),
                            "3dof", tabulated=False)
    rigid = build_nonlinear(equilibrium("industrial-pod-v1"), "3dof", tabulated=False).linear
    f_ext = np.sqrt(sla.eigh(model.linear.K, model.linear.M, eigvals_only=True)) / (2 * np.pi)
    f_rig = np.sqrt(sla.eigh(rigid.K, rigid.M, eigvals_only=True)) / (2 * np.pi)
    np.testing.assert_allclose(f_ext[:3], f_rig, rtol=5e-4)
    assert f_ext[3:].min() > 1e3


def test_without_mounts_the_view_is_unchanged() -> None:
    eq = equilibrium("industrial-pod-v1")
    model = build_nonlinear(eq, "3dof")
    assert model.pads == [] and model.linear.labels == ["heave", "pitch", "roll"]
