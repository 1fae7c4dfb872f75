"""Tube gas state and isentropic orifice flow (podsim.forces.gas)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from podsim.core.constants import GAMMA_AIR, R_AIR
from podsim.core.errors import ArgumentError
from podsim.forces.gas import (
    Ambient,
    critical_flow_function,
    critical_pressure_ratio,
    flow_function,
    flow_function_derivative,
    orifice_mass_flow,
    orifice_mass_flow_partials,
    sutherland_viscosity,
)

T = 293.15


def test_ambient_defaults_and_properties() -> None:
    amb = Ambient()
    assert amb.pressure == 100.0
    assert amb.temperature == 293.15
    # Sutherland at 293.15 K: 1.813e-5 Pa s (White, Table 1-2 constants); the tabulated value
    # for air at 20 C is 1.81e-5 (cushion.md), so 0.5 % covers the table's rounding.
    assert amb.viscosity == pytest.approx(1.81e-5, rel=5e-3)
    # Sutherland's law reproduces its own reference point exactly.
    assert float(sutherland_viscosity(273.15)) == pytest.approx(1.716e-5, rel=1e-12)
    # cushion.md A2: lambda = 66 um at 100 Pa and 6.6 um at 1 kPa (printed to 2 digits).
    assert amb.mean_free_path == pytest.approx(66e-6, rel=1e-2)
    assert float(amb.mean_free_path_at(1000.0)) == pytest.approx(6.6e-6, rel=1e-2)
    # lambda p is pressure independent by construction (hard-sphere definition).
    assert float(amb.mean_free_path_at(1234.0)) * 1234.0 == pytest.approx(amb.slip_constant)
    # 343.2 m/s at 20 C for gamma = 1.4, R = 287.05 (0.1 % for the rounding of that number).
    assert amb.sound_speed == pytest.approx(343.2, rel=1e-3)
    assert amb.isothermal_sound_speed == pytest.approx(amb.sound_speed / math.sqrt(1.4))
    assert amb.density == pytest.approx(100.0 / (R_AIR * 293.15))


def test_critical_values() -> None:
    # MODEL.md / cushion.md print x* = 0.5283 and psi* = 0.6847 (4 digits -> 1e-4 absolute).
    assert critical_pressure_ratio() == pytest.approx(0.5283, abs=1e-4)
    assert critical_flow_function() == pytest.approx(0.6847, abs=1e-4)
    # psi is continuous at the clip: the unclipped formula at x* equals psi* (rounding only).
    xc = critical_pressure_ratio()
    direct = math.sqrt(2 * 1.4 / 0.4 * (xc ** (2 / 1.4) - xc ** (2.4 / 1.4)))
    assert direct == pytest.approx(critical_flow_function(), rel=1e-12)


def test_flow_function_values() -> None:
    x = np.array([0.0, 0.2, 0.5, 0.5283, 0.6, 0.8, 0.95, 1.0])
    psi = flow_function(x)
    xc = critical_pressure_ratio()
    expected = np.where(
        x < xc,
        critical_flow_function(),
        np.sqrt(7.0 * (np.maximum(x, xc) ** (2 / 1.4) - np.maximum(x, xc) ** (2.4 / 1.4))),
    )
    # Same formula written differently (expm1 form inside): agreement to rounding.
    np.testing.assert_allclose(psi, expected, rtol=1e-12, atol=1e-15)
    assert psi[-1] == 0.0
    # Incompressible limit psi ~ sqrt(2 (1 - x)) (1 + O(1 - x)): relative gap ~ 1-x.
    eps = 1e-6
    assert float(flow_function(1.0 - eps)) == pytest.approx(math.sqrt(2 * eps), rel=2 * eps)


@pytest.mark.parametrize("x", [0.53, 0.6, 0.7, 0.85, 0.95, 0.999])
def test_flow_function_derivative_matches_central_difference(x: float) -> None:
    # Step scaled to the distance from the two special points (x* where psi' = 0, x = 1 where
    # psi ~ sqrt(1 - x)): truncation ~ (d/(1 - x))^2 / 8 ~ 1e-9 relative. Rounding is
    # ~ eps psi / d, i.e. absolute (4e-10 for d = 1.7e-7 at x = 0.53), dominant near x* where
    # psi' -> 0; hence rel 1e-8 plus abs 1e-9 (psi' is 0.005 at x = 0.53).
    d = 1e-4 * min(1.0 - x, x - critical_pressure_ratio())
    fd = (flow_function(x + d) - flow_function(x - d)) / (2 * d)
    assert float(flow_function_derivative(x)) == pytest.approx(float(fd), rel=1e-8, abs=1e-9)


def test_flow_function_derivative_branches() -> None:
    xc = critical_pressure_ratio()
    # Choked: psi is constant.
    np.testing.assert_array_equal(flow_function_derivative(np.array([0.0, 0.3, 0.52])), 0.0)
    # Continuous at x*: psi has its maximum there, so the slope just above x* is ~0.
    assert abs(float(flow_function_derivative(xc + 1e-9))) < 1e-6
    assert float(flow_function_derivative(1.0)) == -math.inf


def test_orifice_mass_flow_choked_and_unchoked() -> None:
    c, a, p_up = 0.61, 1e-3, 13e3
    choked = orifice_mass_flow(c, a, p_up, np.array([0.0, 100.0, 0.5 * p_up]), T)
    expected = c * a * p_up * critical_flow_function() / math.sqrt(R_AIR * T)
    # Independent of the downstream pressure below the critical ratio (exactly the same value).
    np.testing.assert_allclose(choked, expected, rtol=1e-14)
    # No reverse flow.
    np.testing.assert_array_equal(orifice_mass_flow(c, a, p_up, [p_up, 2 * p_up], T), 0.0)
    # Incompressible limit: mdot = C A sqrt(2 rho_up dp) (1 + O(dp/p)); dp/p = 1e-5.
    dp = 1.0
    m = float(orifice_mass_flow(c, a, 1e5, 1e5 - dp, T))
    rho = 1e5 / (R_AIR * T)
    assert m == pytest.approx(c * a * math.sqrt(2 * rho * dp), rel=2e-5)


@pytest.mark.parametrize("p_down", [100.0, 7000.0, 9000.0, 12000.0, 12900.0])
def test_orifice_partials_match_central_difference(p_down: float) -> None:
    c, a, p_up = 0.61, 2e-3, 13e3
    d_up, d_down = orifice_mass_flow_partials(c, a, p_up, p_down, T)
    step = 1e-3  # Pa; smooth within +-step of every test point (away from x* = 6868 Pa)
    fd_up = (
        orifice_mass_flow(c, a, p_up + step, p_down, T)
        - orifice_mass_flow(c, a, p_up - step, p_down, T)
    ) / (2 * step)
    fd_down = (
        orifice_mass_flow(c, a, p_up, p_down + step, T)
        - orifice_mass_flow(c, a, p_up, p_down - step, T)
    ) / (2 * step)
    # Truncation (step/(p_up - p_down))^2 <= 1e-10; rounding 1e-16 mdot/step ~ 1e-13 mdot/Pa.
    assert float(d_up) == pytest.approx(float(fd_up), rel=1e-7)
    assert float(d_down) == pytest.approx(float(fd_down), rel=1e-7, abs=1e-14)
    if p_down < critical_pressure_ratio() * p_up:
        assert float(d_down) == 0.0


def test_orifice_partials_reverse_flow_are_zero() -> None:
    d_up, d_down = orifice_mass_flow_partials(0.61, 1e-3, 1000.0, 2000.0, T)
    assert float(d_up) == 0.0
    assert float(d_down) == 0.0


def test_broadcasting() -> None:
    m = orifice_mass_flow(0.61, np.array([1e-3, 2e-3])[:, None], 1e4, np.array([1e2, 5e3, 9e3]), T)
    assert m.shape == (2, 3)
    np.testing.assert_allclose(m[1], 2 * m[0], rtol=1e-14)  # linear in the area


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: flow_function(1.5), "x"),
        (lambda: flow_function(-0.1), "x"),
        (lambda: flow_function(0.5, gamma=1.0), "gamma"),
        (lambda: flow_function_derivative(0.5, gamma=0.9), "gamma"),
        (lambda: orifice_mass_flow(0.61, -1e-3, 1e4, 100.0, T), "area"),
        (lambda: orifice_mass_flow(0.0, 1e-3, 1e4, 100.0, T), "discharge"),
        (lambda: orifice_mass_flow(0.61, 1e-3, -1e4, 100.0, T), "p_up"),
        (lambda: orifice_mass_flow(0.61, 1e-3, 1e4, np.nan, T), "p_down"),
        (lambda: orifice_mass_flow(0.61, 1e-3, 1e4, 100.0, -5.0), "temperature"),
        (lambda: orifice_mass_flow_partials(0.61, 1e-3, 1e4, -1.0, T), "p_down"),
        (lambda: Ambient(pressure=-1.0), "pressure"),
        (lambda: Ambient(temperature=0.0), "temperature"),
        (lambda: Ambient().mean_free_path_at(0.0), "pressure"),
        (lambda: sutherland_viscosity(-1.0), "temperature"),
    ],
)
def test_bad_inputs_raise_value_error_naming_argument(call: object, name: str) -> None:
    with pytest.raises(ArgumentError, match=name):
        call()  # type: ignore[operator]


def test_error_message_states_value_and_rule() -> None:
    with pytest.raises(ArgumentError, match=r"area = -0.001: must be > 0 m\^2"):
        orifice_mass_flow(0.61, -1e-3, 1e4, 100.0, T)


def test_other_gamma() -> None:
    # Textbook values for gamma = 1.3 (superheated steam): x* = 0.546, psi* = 0.667 (3 digits).
    assert critical_pressure_ratio(1.3) == pytest.approx(0.546, abs=5e-4)
    assert critical_flow_function(1.3) == pytest.approx(0.667, abs=5e-4)
    assert float(flow_function(0.2, gamma=1.3)) == pytest.approx(critical_flow_function(1.3))
    assert GAMMA_AIR == 1.4
