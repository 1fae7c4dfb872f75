"""Closed-form limits of the reduced-order cushion models (MODEL.md §3a, cushion.md A1', A2)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import gamma as gamma_fn
from scipy.special import gammainc

from podsim.core.constants import R_AIR
from podsim.forces.cushion import PlenumCushion, ThinFilmPad
from podsim.forces.gas import Ambient, critical_flow_function

T = 293.15
C = 0.61


# ----------------------------------------------------------------------------------------------
# Plenum cushion
# ----------------------------------------------------------------------------------------------
def _plenum(**kw: float) -> PlenumCushion:
    base = {
        "body_radius": 0.6,
        "plate_radius": 0.55,
        "lateral_gap": 0.003,
        "inlet_diameter": 0.08,
        "body_depth": 0.15,
        "cavity_depth": 0.003,
    }
    base.update(kw)
    return PlenumCushion(**base)


# Incompressible limit: 1 atm tube, 10 Pa gauge supply (dp/p = 1e-4).
ATM = Ambient(pressure=1e5)
DP = 10.0


def test_incompressible_two_restriction_limit() -> None:
    """p_c,g = p_s,g / (1 + beta^2), beta = C_e L h / (C_in A_in); slot wide open, p_b = p_c."""
    pad = _plenum(lateral_gap=0.5)  # slot area 1.7 m^2 >> inlet 5e-3 m^2: p_b - p_c ~ 1e-5 dp
    h = C * pad.inlet_area / (C * pad.perimeter)  # beta = 1, where the stiffness peaks
    for scale in (0.5, 1.0, 2.0):
        st = pad.evaluate(ATM.pressure + DP, scale * h, ATM)
        beta = pad.perimeter * scale * h / pad.inlet_area
        pc_g = float(st.pressures["cavity"]) - ATM.pressure
        # Compressibility enters at O(dp/p) = 1e-4 times an O(0.1-1) coefficient (density change
        # across each orifice; measured <= 3e-5) and the finite slot at (A_in/A_l)^2 ~ 1e-5.
        assert pc_g == pytest.approx(DP / (1 + beta**2), rel=1e-4)
        assert float(st.lift) == pytest.approx(pad.footprint_area * DP / (1 + beta**2), rel=1e-4)
        # cushion.md A1': k = 2 A p_s,g beta^2 / (h (1 + beta^2)^2).
        k = 2 * pad.footprint_area * DP * beta**2 / (scale * h * (1 + beta**2) ** 2)
        assert float(st.stiffness) == pytest.approx(k, rel=1e-4)
        # Yun & Bliault eq. 2.9: Q = C h L sqrt(2 p_c / rho) (mass flow with the cavity density).
        rho = ATM.pressure / (R_AIR * T)
        q = C * scale * h * pad.perimeter * math.sqrt(2 * pc_g / rho)
        assert float(st.mass_flow) / rho == pytest.approx(q, rel=1e-4)


def test_incompressible_three_restriction_series() -> None:
    """Series orifices: dp_i = q / (C_i A_i)^2 with a common q; all three drops matter here."""
    pad = _plenum(inlet_diameter=0.1, lateral_gap=0.002)
    h = 1.2e-3
    ga, gl, ge = C * pad.inlet_area, C * pad.lateral_area, C * pad.perimeter * h
    r = np.array([1 / ga**2, 1 / gl**2, 1 / ge**2])
    assert r.min() / r.max() > 0.3  # comparable drops, so the test is not a two-orifice one
    st = pad.evaluate(ATM.pressure + DP, h, ATM)
    pb_g = float(st.pressures["body"]) - ATM.pressure
    pc_g = float(st.pressures["cavity"]) - ATM.pressure
    # O(dp/p) = 1e-4 compressibility, as above (measured 3e-5 and 1.2e-5).
    assert pc_g == pytest.approx(DP * r[2] / r.sum(), rel=1e-4)
    assert pb_g == pytest.approx(DP * (r[1] + r[2]) / r.sum(), rel=1e-4)
    a_b, a_p = pad.footprint_area, pad.plate_area
    assert float(st.lift) == pytest.approx(pb_g * (a_b - a_p) + pc_g * a_p, rel=1e-12)
    # Stiffness: d/dh of the series split with r_e ~ h^-2.
    s = r.sum()
    dpc = DP * (-2 * r[2] / h * s - r[2] * (-2 * r[2] / h)) / s**2
    dpb = DP * (-2 * r[2] / h * s - (r[1] + r[2]) * (-2 * r[2] / h)) / s**2
    k = -(dpb * (a_b - a_p) + dpc * a_p)
    assert float(st.stiffness) == pytest.approx(k, rel=1e-4)


def test_doubly_choked_plenum() -> None:
    """Inlet and edge choked: p_c = C_in A_in p_s / (C_e L h) exactly, and k = A p_c / h."""
    pad = _plenum(plate_radius=0.6, inlet_diameter=0.02)  # plate = body: F = (p_c - p_a) A
    amb = Ambient()
    h = np.array([0.5e-3, 1e-3, 1.3e-3])
    ps = 13e3
    st = pad.evaluate(ps, h, amb)
    assert np.all(st.choked["inlet"]) and np.all(st.choked["edge"])
    pc = C * pad.inlet_area * ps / (C * pad.perimeter * h)
    # Exact in the model (psi* cancels); only the root tolerance (1e-12 of the bracket) remains.
    np.testing.assert_allclose(st.pressures["cavity"], pc, rtol=1e-10)
    area = pad.footprint_area
    np.testing.assert_allclose(st.lift, (pc - amb.pressure) * area, rtol=1e-10)
    np.testing.assert_allclose(st.stiffness, area * pc / h, rtol=1e-9)
    # MODEL.md's "k = F/h" holds for the absolute pressure; with gauge lift it is short by
    # p_a A / h (0.8-1.5 % here, since p_c ~ 7-13 p_a at these gaps).
    np.testing.assert_allclose(st.stiffness, (st.lift + amb.pressure * area) / h, rtol=1e-9)
    mdot = C * pad.inlet_area * ps * critical_flow_function() / math.sqrt(R_AIR * T)
    np.testing.assert_allclose(st.mass_flow, mdot, rtol=1e-12)  # choked: independent of h


# ----------------------------------------------------------------------------------------------
# Thin-film pad
# ----------------------------------------------------------------------------------------------
R, R0 = 0.4, 0.02
LN = math.log(R / R0)


def _film_lift_closed_form(pr: float, pe: float, pa: float) -> float:
    """No-slip compressible film with fixed p_r, p_e: exact lift via the incomplete gamma.

    p^2 = A - B ln(r/r0); with u = p^2, r dr = -(r0^2/B) exp(2(A - u)/B) du, so
    Int p r dr = (r0^2/B) e^{2A/B} Int_{p_e^2}^{A} sqrt(u) e^{-2u/B} du
               = (r0^2/B) e^{alpha A} alpha^{-3/2} Gamma(3/2) [P(3/2, alpha A) - P(3/2, alpha u_e)]
    with alpha = 2/B, u_e = p_e^2 and P the regularised lower incomplete gamma function.
    """
    a = pr**2
    b = (pr**2 - pe**2) / LN
    al = 2 / b
    integral = (R0**2 / b) * math.exp(al * a) * al**-1.5 * gamma_fn(1.5)
    integral *= gammainc(1.5, al * a) - gammainc(1.5, al * pe**2)
    return math.pi * R0**2 * (pr - pa) + 2 * math.pi * integral - math.pi * (R**2 - R0**2) * pa


def test_thin_film_compressible_closed_forms() -> None:
    """cushion.md A2 validation case: p_r = 3 kPa (restrictor 'none'), p_a = 1 kPa, h = 0.5 mm."""
    amb = Ambient(pressure=1e3)
    pad = ThinFilmPad(R, R0, "none", slip=False)
    st = pad.evaluate(3e3, 0.5e-3, amb)
    assert not st.choked["exit"]
    mu = amb.viscosity
    mdot = math.pi * 0.5e-3**3 * (3e3**2 - 1e3**2) / (12 * mu * R_AIR * T * LN)
    assert float(st.mass_flow) == pytest.approx(mdot, rel=1e-13)  # same expression, rounding
    # Independent closed form of the lift integral: quadrature error ~1e-13.
    assert float(st.lift) == pytest.approx(_film_lift_closed_form(3e3, 1e3, 1e3), rel=1e-11)
    # cushion.md B4 prints the ROM lift of this case as 240.31 N (5 digits).
    assert float(st.lift) == pytest.approx(240.31, abs=0.005)


def test_thin_film_closed_form_choked_exit() -> None:
    """With the exit choked the profile is the same law between p_r and the raised p_e."""
    amb = Ambient()
    st = ThinFilmPad(R, R0, "none", slip=False).evaluate(10e3, 1e-3, amb)
    assert st.choked["exit"]
    pe = float(st.pressures["exit"])
    assert float(st.lift) == pytest.approx(_film_lift_closed_form(10e3, pe, 100.0), rel=1e-11)


def test_thin_film_incompressible_limit_and_effective_area() -> None:
    """W = pi (R^2 - r0^2) dp / (2 ln(R/r0)) is the TOTAL load (pocket included)."""
    amb = Ambient(pressure=1e5)
    pad = ThinFilmPad(R, R0, "none", slip=False)
    st = pad.evaluate(1e5 + DP, 1e-3, amb)
    area_eff = math.pi * (R**2 - R0**2) / (2 * LN)
    # Compressibility: p = sqrt(p^2 linear in s) departs from linear at O(dp/p) = 1e-4
    # (measured 3.4e-5), and the departure is first order: 10x smaller gauge, 10x smaller error.
    err = float(st.lift) / (area_eff * DP) - 1
    assert abs(err) < 1e-4
    err_small = float(pad.evaluate(1e5 + DP / 10, 1e-3, amb).lift) / (area_eff * DP / 10) - 1
    assert err / err_small == pytest.approx(10.0, rel=1e-2)
    # Adding the pocket again (pi r0^2 dp) would be 1.5 % too high: that form does not match.
    assert float(st.lift) / (area_eff * DP + math.pi * R0**2 * DP) - 1 < -0.014
    # Q = pi h^3 dp / (6 mu ln(R/r0)) with the mean film density, exactly for the p^2 law.
    rho_mean = (2e5 + DP) / 2 / (R_AIR * T)
    q = math.pi * 1e-3**3 * DP / (6 * amb.viscosity * LN)
    assert float(st.mass_flow) / rho_mean == pytest.approx(q, rel=1e-12)
