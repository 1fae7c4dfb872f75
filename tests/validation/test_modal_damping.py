"""Damped modes against closed forms: the damped natural frequency |λ|/2π, the damped
oscillation frequency Im λ/2π and the damping ratio.

With proportional damping (C = αM + βK) the modes of the damped system are the undamped ones,
λ = −ζω ± iω√(1 − ζ²) with ζ = α/(2ω) + βω/2, so |λ| = ω exactly and f_d = f√(1 − ζ²). The
eigenvalues of these small dense problems are accurate to ~1e-14 relative; 1e-12 leaves room
for the conditioning of the first-order form without hiding a wrong formula (every wrong one is
off by O(ζ²) ≥ 1e-4 here).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from podsim.analysis.modal import modes
from podsim.core.kinds import ElementKind
from podsim.design import Design
from podsim.equilibrium import solve
from podsim.models.kinematics import Z_AXIS, Dof, RigidBody, SpringDamper
from podsim.models.linear import assemble
from podsim.models.views import build

CUSHION = ElementKind.CUSHION
RTOL = 1e-12


def test_single_dof_matches_the_closed_form() -> None:
    m, k, c = 500.0, 2e5, 1500.0
    model = assemble("t", [RigidBody("b", m, np.zeros(3))], [Dof("z", "b", "z")],
                     [SpringDamper("s", CUSHION, "b", np.zeros(3), Z_AXIS, k, c)], [], 0, {})
    md = modes(model).modes[0]
    w = math.sqrt(k / m)
    zeta = c / (2 * math.sqrt(k * m))
    assert md.frequency_hz == pytest.approx(w / (2 * math.pi), rel=RTOL)
    assert md.damping_ratio == pytest.approx(zeta, rel=RTOL)
    # proportional (one DOF always is): |lambda| is the undamped omega ...
    assert md.damped_natural_frequency_hz == pytest.approx(md.frequency_hz, rel=RTOL)
    # ... and Im(lambda) is omega_d = omega sqrt(1 - zeta^2)
    assert md.damped_frequency_hz == pytest.approx(
        w * math.sqrt(1 - zeta**2) / (2 * math.pi), rel=RTOL)


def test_rayleigh_damped_two_dof_body_matches_the_closed_form() -> None:
    """A heave-pitch body on two springs, C = alpha M + beta K: springs damped by beta k, and
    two pure dampers of alpha m / 2 at +-sqrt(Iyy / m), which add alpha diag(m, Iyy)."""
    m, iyy, k1, k2, a, b = 1200.0, 2500.0, 3e5, 1.2e5, 1.4, 1.9
    alpha, beta = 0.8, 4e-4
    body = RigidBody("b", m, np.zeros(3), np.diag([300.0, iyy, 2600.0]))
    dofs = [Dof("heave", "b", "z"), Dof("pitch", "b", "ry")]
    r = math.sqrt(iyy / m)
    els = [SpringDamper("front", CUSHION, "b", np.array([a, 0.0, 0.0]), Z_AXIS, k1, beta * k1),
           SpringDamper("rear", CUSHION, "b", np.array([-b, 0.0, 0.0]), Z_AXIS, k2, beta * k2),
           SpringDamper("d1", CUSHION, "b", np.array([r, 0.0, 0.0]), Z_AXIS, 0.0, alpha * m / 2),
           SpringDamper("d2", CUSHION, "b", np.array([-r, 0.0, 0.0]), Z_AXIS, 0.0, alpha * m / 2)]
    model = assemble("t", [body], dofs, els, [], 0, {})
    np.testing.assert_allclose(model.C, alpha * model.M + beta * model.K, rtol=1e-13,
                               atol=1e-12 * np.abs(model.C).max())
    result = modes(model)
    assert len(result.modes) == 2
    for md in result.modes:
        w = 2 * math.pi * md.frequency_hz
        zeta = alpha / (2 * w) + beta * w / 2
        assert md.damping_ratio == pytest.approx(zeta, rel=RTOL)
        assert md.damped_natural_frequency_hz == pytest.approx(md.frequency_hz, rel=RTOL)
        assert md.damped_frequency_hz == pytest.approx(
            md.frequency_hz * math.sqrt(1 - zeta**2), rel=RTOL)


def test_default_design_damped_frequencies_are_consistent(design: Design) -> None:
    """podsim's C is not proportional, so |lambda| differs from the undamped omega; what always
    holds is f_d = f_n,damped sqrt(1 - zeta^2) <= f_n,damped (the identity of the definitions:
    round-off only). Regression: the table used to show f_d next to the undamped f alone, where
    f_d > f looked like an error (the 4-DOF body heave: 1.5665 Hz against 1.5657 Hz)."""
    eq = solve(design)
    for view in ("3dof", "4dof", "7dof"):
        for md in modes(build(eq, view)).modes:
            if md.rigid:
                assert md.damped_natural_frequency_hz == md.damped_frequency_hz == 0.0
                continue
            fn, fd, zeta = md.damped_natural_frequency_hz, md.damped_frequency_hz, \
                md.damping_ratio
            assert fn is not None and fd is not None and zeta is not None
            assert fd == pytest.approx(fn * math.sqrt(1 - zeta**2), rel=RTOL)
            assert fd <= fn
            # the coupling moves |lambda| by well under 1 % on this design
            assert fn == pytest.approx(md.frequency_hz, rel=1e-2)
    heave = modes(build(eq, "4dof")).modes[0]
    assert heave.description == "pure body heave"
    assert heave.damped_frequency_hz is not None and heave.damped_natural_frequency_hz is not None
    assert heave.damped_frequency_hz > heave.frequency_hz  # the coupling, not a bug
    assert heave.damped_natural_frequency_hz > heave.damped_frequency_hz
