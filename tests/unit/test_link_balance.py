"""The closed-form balance of an array on its link against the statics' bracketed Newton, its
slope against central differences, and its limits (no speed, a root through the track)."""

from __future__ import annotations

import numpy as np
import pytest

from podsim.api import size
from podsim.assembly.elements import elements
from podsim.assembly.statics import array_static
from podsim.core.constants import G0
from podsim.core.errors import SolverError
from podsim.forces import inductrack


def arrays():  # type: ignore[no-untyped-def]
    return elements(size("industrial-pod")).magnets


def closed_form(el, dz: np.ndarray, speed: np.ndarray):  # type: ignore[no-untyped-def]
    vt = inductrack.transition_speed(el.array, el.circuit)
    lift0 = inductrack.amplitude(el.array, el.circuit, el.length) * speed**2 / (speed**2 + vt**2)
    return inductrack.link_balance(lift0, el.array.wavenumber, el.link_stiffness,
                                   el.mass * G0, el.ref_gap + dz)


def test_link_balance_is_the_statics_root() -> None:
    """Gap and lift agree with array_static (Newton to 1e-14 in the deflection) to 1e-12
    relative, over +-60 % of the gap and 5-400 m/s; the lift balances weight and link."""
    rng = np.random.default_rng(7)
    for el in arrays():
        dz = rng.uniform(-0.6, 0.6, 50) * el.ref_gap
        speed = rng.uniform(5.0, 400.0, 50)
        gap, lift, _ = closed_form(el, dz, speed)
        for k in range(dz.size):
            e, state = array_static(el, float(dz[k]), float(speed[k]))
            assert gap[k] == pytest.approx(el.ref_gap + dz[k] + e, rel=1e-12)
            assert lift[k] == pytest.approx(float(state.lift), rel=1e-12)
        e = gap - el.ref_gap - dz
        np.testing.assert_allclose(lift, el.mass * G0 + el.link_stiffness * e, rtol=1e-12)


def test_link_balance_slope_is_the_series_stiffness() -> None:
    """dF/dc by central differences (h = 1 nm; error h^2 F''' / 6 ~ 1e-10 relative) and the
    series stiffness k_e k_l / (k_e + k_l), k_e = 2 k F, both to 1e-6."""
    el = arrays()[0]
    dz = np.linspace(-0.5, 0.5, 11) * el.ref_gap
    speed = np.full(dz.size, 300.0)
    _, lift, slope = closed_form(el, dz, speed)
    h = 1e-9
    num = (closed_form(el, dz + h, speed)[1] - closed_form(el, dz - h, speed)[1]) / (2 * h)
    np.testing.assert_allclose(slope, num, rtol=1e-6)
    k_e = 2.0 * el.array.wavenumber * lift
    np.testing.assert_allclose(-slope, k_e * el.link_stiffness / (k_e + el.link_stiffness),
                               rtol=1e-12)


def test_link_balance_limits() -> None:
    """At rest the link carries the weight alone (no lift, gap c - W / k_l, no warning from
    ln 0); pushed through the track the closed form gives a gap below zero where the statics
    refuse."""
    el = arrays()[0]
    gap, lift, slope = closed_form(el, np.array([0.0]), np.array([0.0]))
    assert lift[0] == 0.0 and slope[0] == 0.0
    assert gap[0] == pytest.approx(el.ref_gap - el.mass * G0 / el.link_stiffness, rel=1e-15)
    # the body displacement that puts the balance at the statics' 0.1 um floor
    floor = 1e-7
    f_floor = float(inductrack.lift(el.array, el.circuit, el.length, floor, 300.0))
    crit = floor - (f_floor - el.mass * G0) / el.link_stiffness - el.ref_gap
    gap, _, _ = closed_form(el, np.array([crit - 1e-6, crit + 1e-6]), np.full(2, 300.0))
    with pytest.raises(SolverError):
        array_static(el, crit - 1e-6, 300.0)
    assert gap[0] < floor < gap[1]
    e, _ = array_static(el, crit + 1e-6, 300.0)
    assert gap[1] == pytest.approx(el.ref_gap + crit + 1e-6 + e, rel=1e-9)
