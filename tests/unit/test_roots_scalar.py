"""The scalar bracketed Newton against closed forms and against scipy's brentq."""

from __future__ import annotations

import math

import pytest
from scipy.optimize import brentq

from podsim.assembly.elements import elements
from podsim.assembly.statics import array_static
from podsim.core.constants import G0
from podsim.core.errors import SolverError
from podsim.design import Design
from podsim.forces import inductrack
from podsim.forces.roots import solve_decreasing_scalar


def test_closed_form_root_with_and_without_a_slope() -> None:
    def f(x: float) -> tuple[float, float]:
        return math.exp(-x) - 0.5, -math.exp(-x)

    # Newton converges quadratically: the tolerance is the bracket's rtol.
    assert solve_decreasing_scalar(f, 0.0, 10.0, rtol=1e-14) == pytest.approx(math.log(2),
                                                                              rel=1e-13)
    # No slope (0): bisection only, still inside the bracket and to the tolerance.
    root = solve_decreasing_scalar(lambda x: (f(x)[0], 0.0), 0.0, 10.0, rtol=1e-12)
    assert abs(root - math.log(2)) <= 1e-12 * 10.0


def test_a_root_at_a_bracket_end_and_a_failure() -> None:
    # A root on the bracket's edge is reached to the tolerance rtol (hi - lo) = 1e-12.
    assert abs(solve_decreasing_scalar(lambda x: (1.0 - x, -1.0), 1.0, 2.0) - 1.0) <= 1e-12
    with pytest.raises(SolverError, match="did not converge"):
        solve_decreasing_scalar(lambda x: (0.7 - x, 0.0), 0.0, 2.0, maxiter=3)


def test_link_deflection_matches_brentq(design: Design) -> None:
    """The array's balance on its link solved by brentq (scipy, a second method) agrees."""
    parts = elements(design)
    for m in parts.magnets:
        e, _ = array_static(m, 0.0, parts.speed)

        def g(x: float, m: object = m) -> float:
            gap = m.ref_gap + x  # type: ignore[attr-defined]
            lift = float(inductrack.lift(m.array, m.circuit, m.length, gap,  # type: ignore[attr-defined]
                                         parts.speed))
            return lift - m.mass * G0 - m.link_stiffness * x  # type: ignore[attr-defined]

        ref = brentq(g, -m.ref_gap + 1e-7, 0.2, xtol=1e-16, rtol=1e-15)
        # Both stop within a few ulp of the root (e ~ 1e-2 m): 1e-13 relative.
        assert e == pytest.approx(ref, rel=1e-13)
