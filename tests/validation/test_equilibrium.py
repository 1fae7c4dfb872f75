"""Static equilibrium: balance, an independent second solve, and the sign of the trim."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import root

from podsim.assembly.statics import array_static
from podsim.core.constants import G0
from podsim.design import Design
from podsim.equilibrium import Equilibrium, solve
from podsim.forces import inductrack


@pytest.fixture(scope="module")
def eq(design: Design) -> Equilibrium:
    return solve(design)


def _resultants(data: dict) -> tuple[float, float, float]:
    """Force and moments from the exported equilibrium (what ``podsim equilibrium --json``
    prints), so the balance is checked on the numbers a user gets."""
    els = data["cushions"] + data["magnets"]
    f = sum(e["force"] for e in els)
    my = -sum(e["x"] * e["force"] for e in els)
    mx = sum(e["y"] * e["force"] for e in els)
    return f, my, mx


def test_forces_and_moments_balance(eq: Equilibrium) -> None:
    data = eq.to_dict()
    f, my, mx = _resultants(data)
    w = data["weight"]
    # The target: balance to 1e-9 of the weight (moments per metre of body length).
    length = eq.design.body.envelope.length
    assert abs(f - w) <= 1e-9 * w
    assert abs(my) <= 1e-9 * w * length
    assert abs(mx) <= 1e-9 * w * length
    assert data["mass"] == pytest.approx(26000.0, rel=1e-12)
    assert w == pytest.approx(26000.0 * G0, rel=1e-12)


def test_symmetric_design_does_not_roll(eq: Equilibrium) -> None:
    # Left/right mirror symmetry: roll is zero to round-off of the moment sum.
    assert abs(eq.roll) < 1e-12


def test_links_carry_lift_minus_array_weight(eq: Equilibrium) -> None:
    for res, el in zip(eq.magnets, eq.parts.magnets, strict=True):
        e = res.link_deflection
        assert el.link_stiffness * e == pytest.approx(res.force - el.mass * G0, rel=1e-10)
        # and the force at the reported gap is the Post lift there
        lift = float(inductrack.lift(el.array, el.circuit, el.length, res.gap, eq.parts.speed))
        assert res.force == pytest.approx(lift, rel=1e-12)


def test_independent_solver_agrees(eq: Equilibrium) -> None:
    """Second method: scipy's hybrid Powell with a finite-difference Jacobian, on residuals
    built here from the force laws directly (not from podsim's Newton iteration)."""
    parts = eq.parts
    weight = parts.mass.mass * G0

    def residual(q: np.ndarray) -> np.ndarray:
        total = np.zeros(3)
        for c in parts.cushions:
            row = np.array([1.0, -c.x, c.y])
            gap = c.ref_gap + row @ q
            f = float(c.model.evaluate(c.supply_pressure, gap, parts.ambient).lift)
            total += row * f
        for m in parts.magnets:
            row = np.array([1.0, -m.x, m.y])
            _, st = array_static(m, float(row @ q), parts.speed)
            total += row * float(st.lift)
        return (total - np.array([weight, 0.0, 0.0])) / weight

    sol = root(residual, np.zeros(3), method="hybr", options={"xtol": 1e-13})
    assert sol.success
    # Both solves converge to ~1e-13 of the displacements; 1e-7 relative leaves room for the
    # finite-difference Jacobian of hybr. Roll is zero by symmetry (round-off only).
    np.testing.assert_allclose(sol.x[:2], [eq.heave, eq.pitch], rtol=1e-7)
    assert abs(sol.x[2]) < 1e-12


def test_moving_the_cg_forward_sinks_the_nose(design: Design, eq: Equilibrium) -> None:
    forward = solve(design.replace({"body.cg.x": design.body.cg.x + 0.1}))
    # Pitch is + nose down (MODEL.md §1): more weight ahead -> larger pitch.
    assert forward.pitch > eq.pitch
    front = [c for c in forward.cushions if c.x > 0]
    rear = [c for c in forward.cushions if c.x < 0]
    assert max(c.gap for c in front) < min(c.gap for c in rear)
    f, my, _ = _resultants(forward.to_dict())
    w = forward.weight
    assert abs(f - w) <= 1e-9 * w
    assert abs(my) <= 1e-9 * w * design.body.envelope.length


def test_default_design_is_nose_heavy_as_intended(eq: Equilibrium) -> None:
    # MODEL.md §11: CG ahead of the cushion centroid -> the nose sits lower than the tail.
    assert eq.pitch > 0


def test_soft_links_with_far_arrays_converge(design: Design) -> None:
    """Regression: exp(-2ky) underflowed harmlessly in the link-deflection bracket of soft links
    and was treated as a floating-point error."""
    data_changes: dict[str, object] = {"pads.main.supply_pressure": 11.5e3}
    for i in range(len(design.modules)):
        data_changes[f"modules[{i}].links.vertical_stiffness"] = 4e4
    for i in range(len(design.magnets)):
        data_changes[f"magnets[{i}].gap"] = 1e-3
    soft = solve(design.replace(data_changes))
    assert abs(sum(e.force for e in soft.elements) - soft.weight) <= 1e-9 * soft.weight
    assert all(m.gap > 0.03 for m in soft.magnets)  # the soft links let the arrays hang low


def test_asymmetric_preset_balances_and_rolls_to_the_heavy_side() -> None:
    from podsim.design import load

    asym = load("asymmetric-pod")
    assert isinstance(asym, Design)
    eq = solve(asym)
    f, my, mx = _resultants(eq.to_dict())
    w, length = eq.weight, asym.body.envelope.length
    assert abs(f - w) <= 1e-9 * w
    assert abs(my) <= 1e-9 * w * length and abs(mx) <= 1e-9 * w * length
    # CG 12 mm to the left (+y): the left side sinks, i.e. roll < 0 (+ is right side down).
    assert eq.roll < 0
    left = [c.gap for c in eq.cushions if c.y > 0]
    right = [c.gap for c in eq.cushions if c.y < 0]
    assert max(left) < max(right) and min(left) < min(right)
    # and the mirror image rolls the other way by the same amount
    mirror = asym.replace({"body.cg.y": -asym.body.cg.y})
    assert solve(mirror).roll == pytest.approx(-eq.roll, rel=1e-6)
