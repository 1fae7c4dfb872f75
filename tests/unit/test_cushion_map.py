"""CushionMap: fit to a PlenumCushion table, derivative, extrapolation warning, round trip."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from podsim.core.errors import ArgumentError
from podsim.forces.cushion import PlenumCushion
from podsim.forces.cushion_map import CushionMap
from podsim.forces.gas import Ambient

AMB = Ambient()
PAD = PlenumCushion(
    body_radius=0.6,
    plate_radius=0.55,
    lateral_gap=0.003,
    inlet_diameter=0.08,
    body_depth=0.15,
    cavity_depth=0.003,
)
PS, HH = np.meshgrid(np.linspace(10e3, 20e3, 5), np.linspace(0.5e-3, 1.3e-3, 6), indexing="ij")
TABLE = PAD.evaluate(PS, HH, AMB)


def _map(degree: int) -> CushionMap:
    return CushionMap.fit(
        PS, HH, TABLE.lift, ambient_pressure=AMB.pressure, mass_flow=TABLE.mass_flow, degree=degree
    )


def test_fit_reproduces_its_points_within_reported_error() -> None:
    for degree in (2, 3):
        m = _map(degree)
        rel = m.lift(PS, HH) / TABLE.lift - 1
        # The reported errors are those of the table's own points (recomputed here).
        assert m.max_relative_error == pytest.approx(float(np.max(np.abs(rel))), rel=1e-12)
        assert m.rms_relative_error == pytest.approx(float(np.sqrt(np.mean(rel**2))), rel=1e-12)
        mf = m.mass_flow(PS, HH) / TABLE.mass_flow - 1
        assert m.mass_flow_max_relative_error == pytest.approx(float(np.abs(mf).max()), rel=1e-12)
    # Adequacy of the form on this grid (measured 2.7e-3 and 1.0e-4): degree 3 is needed for
    # a stiffness to 1 %, see the next test.
    assert _map(2).max_relative_error < 5e-3
    assert _map(3).max_relative_error < 3e-4
    assert _map(3).p_range == (10e3, 20e3)
    assert _map(3).h_range == pytest.approx((0.5e-3, 1.3e-3), rel=1e-15)


def test_fit_stiffness_against_the_underlying_model() -> None:
    m = _map(3)
    p2, h2 = np.meshgrid(np.linspace(10.5e3, 19.5e3, 4), np.linspace(0.55e-3, 1.25e-3, 5))
    d = 1e-5 * h2
    fd = -(PAD.evaluate(p2, h2 + d, AMB).lift - PAD.evaluate(p2, h2 - d, AMB).lift) / (2 * d)
    # Off-grid; a fit with value error eps ~1e-4 has slope error ~ eps (deg^2 / y_half) in
    # d lnF/d ln h, and k/(F/h) is only 0.05-0.3 here, so a few % are expected; measured 1 %.
    np.testing.assert_allclose(m.stiffness(p2, h2), fd, rtol=3e-2)


def test_fit_stiffness_is_the_derivative_of_the_fit() -> None:
    m = _map(2)
    p, h = np.array([11e3, 15e3, 19e3]), np.array([0.6e-3, 1.0e-3, 2.0e-3])
    d = 1e-6 * h
    fd = -(m.lift(p, h + d) - m.lift(p, h - d)) / (2 * d)
    # Smooth closed form: truncation 1e-12, rounding 1e-16 F/(1e-6 h k) ~ 1e-9.
    np.testing.assert_allclose(m.stiffness(p, h), fd, rtol=1e-7)


def test_power_law_table_is_recovered_exactly() -> None:
    """F = C (p_s - p_a)^a h^b is linear in the fit variables: degree 1 is exact."""
    ps = np.array([5e3, 8e3, 12e3, 20e3])[:, None]
    h = np.array([4e-4, 7e-4, 1e-3])[None, :]
    lift = 3.0 * (ps - 100.0) ** 0.9 * h**-0.7
    m = CushionMap.fit(ps, h, lift, ambient_pressure=100.0, degree=1)
    assert m.max_relative_error < 1e-13
    k = m.stiffness(9e3, 8e-4)
    f = m.lift(9e3, 8e-4)
    assert float(f) == pytest.approx(3.0 * 8.9e3**0.9 * 8e-4**-0.7, rel=1e-12)
    assert float(k) == pytest.approx(0.7 * float(f) / 8e-4, rel=1e-12)  # k = -b F / h


def test_out_of_range_warns_and_extrapolates() -> None:
    m = _map(3)
    inside = m.evaluate(15e3, 1e-3, AMB)
    assert inside.validity() == []
    out = m.evaluate(np.array([15e3, 25e3]), np.array([2e-3, 1e-3]), AMB)
    text = "\n".join(out.validity())
    assert "gap outside" in text and "supply pressure outside" in text
    # Not clipped: the value at 2 mm is the fit's extrapolation, below the 1.3 mm boundary value.
    assert float(out.lift[0]) == pytest.approx(float(m.lift(15e3, 2e-3)), rel=1e-15)
    assert float(out.lift[0]) < float(m.lift(15e3, 1.3e-3))
    # The underlying model at 2 mm for comparison: extrapolation is worse but not absurd.
    assert float(out.lift[0]) == pytest.approx(float(PAD.evaluate(15e3, 2e-3, AMB).lift), rel=0.1)


def test_evaluate_fields() -> None:
    m = _map(3)
    st = m.evaluate(np.array([12e3, 18e3]), 1e-3, AMB, damping=-5e4)
    np.testing.assert_array_equal(st.damping, -5e4)
    np.testing.assert_allclose(
        st.mass_flow, PAD.evaluate([12e3, 18e3], 1e-3, AMB).mass_flow, rtol=1e-3
    )
    assert np.all(np.isnan(st.knudsen))
    no_flow = CushionMap.fit(PS, HH, TABLE.lift, ambient_pressure=100.0, degree=2)
    assert np.all(np.isnan(no_flow.evaluate(12e3, 1e-3, AMB).mass_flow))
    assert np.all(np.isnan(no_flow.evaluate(12e3, 1e-3, AMB).damping))
    with pytest.raises(ArgumentError, match=r"ambient\.pressure"):
        m.evaluate(12e3, 1e-3, Ambient(pressure=200.0))


def test_max_lift_over_fitted_gap_range() -> None:
    m = _map(3)
    ps = np.array([10e3, 14e3, 20e3])
    h = np.linspace(*m.h_range, 2001)
    dense = m.lift(ps[:, None], h[None, :]).max(axis=1)
    f_max = m.max_lift(ps, AMB)
    # Exact polynomial maximum: at least the dense-grid maximum, within rounding.
    assert np.all(f_max >= dense * (1 - 1e-12))
    np.testing.assert_allclose(f_max, dense, rtol=1e-6)
    # For the plenum the maximum is at the smallest fitted gap.
    np.testing.assert_allclose(f_max, m.lift(ps, m.h_range[0]), rtol=1e-12)


def test_max_lift_interior_maximum() -> None:
    # ln F = -(eta)^2 peaks inside the box: a table whose lift peaks at the middle gap.
    h = np.geomspace(1e-4, 1e-2, 5)
    ps = np.array([1e3, 2e3, 4e3])[:, None]
    eta = np.log(h / 1e-3) / math.log(10.0)
    lift = (ps - 100.0) * np.exp(-(eta**2))[None, :]
    m = CushionMap.fit(ps, h[None, :], lift, ambient_pressure=100.0, degree=2)
    assert float(m.max_lift(2e3, Ambient())) == pytest.approx(1900.0, rel=1e-10)


def test_round_trip_refits_identically() -> None:
    m = _map(3)
    d = json.loads(json.dumps(m.to_dict()))
    back = CushionMap.from_dict(d)
    np.testing.assert_array_equal(back.coefficients, m.coefficients)
    assert back.max_relative_error == m.max_relative_error
    assert back == m
    with pytest.raises(ArgumentError, match="unknown key"):
        CushionMap.from_dict({**d, "colour": "red"})
    with pytest.raises(ArgumentError, match="missing key"):
        CushionMap.from_dict({k: v for k, v in d.items() if k != "lift"})


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"lift": -TABLE.lift}, "lift = -[0-9.]+: must be > 0 N"),
        ({"gap": -HH}, "gap = -[0-9.]+: must be > 0 m"),
        ({"p_supply": PS * 0 + 50.0}, r"p_supply = 50.0: must be > ambient_pressure \(100 Pa\)"),
        ({"degree": 0}, "degree = 0: must be an integer >= 1"),
        ({"degree": 8}, "needs at least 45 points"),
        ({"mass_flow": -TABLE.mass_flow}, "mass_flow = -[0-9.]+: must be > 0 kg/s"),
    ],
)
def test_bad_tables_raise(kwargs: dict[str, object], match: str) -> None:
    args: dict[str, object] = {"p_supply": PS, "gap": HH, "lift": TABLE.lift, "degree": 2}
    args.update(kwargs)
    with pytest.raises(ArgumentError, match=match):
        CushionMap.fit(ambient_pressure=100.0, **args)  # type: ignore[arg-type]


def test_degenerate_table_raises() -> None:
    with pytest.raises(ArgumentError,
                       match=r"p_supply = 10000\.0: must take at least two distinct values"):
        CushionMap.fit(
            np.full(6, 1e4), np.linspace(5e-4, 1e-3, 6), np.ones(6), ambient_pressure=100.0
        )
    with pytest.raises(ArgumentError, match="rank-deficient"):
        # Two supply pressures cannot carry a quadratic term in xi.
        CushionMap.fit(
            np.repeat([1e4, 2e4], 4),
            np.tile([4e-4, 6e-4, 8e-4, 1e-3], 2),
            np.ones(8),
            ambient_pressure=100.0,
        )
    with pytest.raises(ArgumentError, match=r"gap = -0.001: must be > 0 m"):
        _map(2).lift(12e3, -1e-3)
