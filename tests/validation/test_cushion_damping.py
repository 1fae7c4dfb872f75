"""Plenum damping: nonlinear lumped-volume ODE in the time domain against the linearisation.

The gap is driven slowly and with a small amplitude, h(t) = h0 + a sin(Omega t). After the
transients, the lift's first harmonic gives the dynamic stiffness: with
dF = -K(i Omega) dh, F - F0 = -a [Re K sin(Omega t) + Im K cos(Omega t)], so projecting onto
sin and cos over whole periods gives Re K (in-phase, -> k) and Im K / Omega (quadrature, -> c).

The ODE here is written from the physics (public orifice law only), independently of the
implementation in podsim.forces.cushion:

    (V_b/(R T)) dp_b/dt = mdot_in - mdot_l
    (V_c/(R T)) dp_c/dt = mdot_l - mdot_e(h) - (p_c/(R T)) A_p dh/dt,  V_c = A_p (d_c + h)

Expected agreement:
* with K(i Omega) of ``dynamic_stiffness`` (exact linear response): the neglected terms are
  O((a/h0)^2) = 1e-6 in the first harmonic (the O(a) nonlinearity only feeds the mean and the
  second harmonic, which whole-period projection removes), plus the solver tolerance (1e-10);
* with the s -> 0 coefficients (k, c) of ``evaluate``: K(i Omega) = k + i Omega c + O(Omega^2),
  so the relative deviation is O((Omega tau)^2) with tau the slowest pressure time constant.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest
from numpy.typing import NDArray
from scipy.integrate import solve_ivp

from podsim.core.constants import R_AIR
from podsim.forces.cushion import PlenumCushion
from podsim.forces.gas import Ambient, orifice_mass_flow, orifice_mass_flow_partials

AMB = Ambient()
T = AMB.temperature
RT = R_AIR * T
PS, H0 = 13e3, 1e-3
AMPLITUDE = 1e-3 * H0

PAPER_LIKE = PlenumCushion(
    body_radius=0.6,
    plate_radius=0.55,
    lateral_gap=0.003,
    inlet_diameter=0.08,
    body_depth=0.15,
    cavity_depth=0.003,
)
# Small body, no cavity depth: the squeeze term wins and the damping is positive.
SMALL_VOLUMES = PlenumCushion(
    body_radius=0.6,
    plate_radius=0.55,
    lateral_gap=0.003,
    inlet_diameter=0.08,
    body_depth=0.001,
    cavity_depth=0.0,
)


@dataclass(frozen=True)
class Harmonic:
    k: float  # in-phase: Re K(i Omega) [N/m]
    c: float  # quadrature: Im K(i Omega) / Omega [N s/m]


def _time_domain(pad: PlenumCushion, omega: float, tau: float, p0: tuple[float, float]) -> Harmonic:
    a_b, a_p = pad.footprint_area - pad.plate_area, pad.plate_area
    v_b = pad.body_volume
    pa = AMB.pressure
    # Static lift from the start pressures; subtracting it keeps the projection integrals small
    # (it integrates to zero over whole periods anyway).
    f0 = a_b * (p0[0] - pa) + a_p * (p0[1] - pa)

    def gap(t: float) -> tuple[float, float]:
        return H0 + AMPLITUDE * math.sin(omega * t), AMPLITUDE * omega * math.cos(omega * t)

    def flows(y: NDArray[np.float64], h: float) -> tuple[float, float, float]:
        pb, pc = y[0], y[1]
        m_in = float(orifice_mass_flow(pad.inlet_discharge, pad.inlet_area, PS, pb, T))
        m_l = float(orifice_mass_flow(pad.lateral_discharge, pad.lateral_area, pb, pc, T))
        m_e = float(orifice_mass_flow(pad.edge_discharge, pad.perimeter * h, pc, pa, T))
        return m_in, m_l, m_e

    def rhs(t: float, y: NDArray[np.float64]) -> list[float]:
        h, hdot = gap(t)
        m_in, m_l, m_e = flows(y, h)
        v_c = a_p * (pad.cavity_depth + h)
        lift = a_b * (y[0] - pa) + a_p * (y[1] - pa) - f0
        return [
            RT * (m_in - m_l) / v_b,
            (RT * (m_l - m_e) - y[1] * a_p * hdot) / v_c,
            lift * math.sin(omega * t),
            lift * math.cos(omega * t),
        ]

    def jac(t: float, y: NDArray[np.float64]) -> NDArray[np.float64]:
        h, hdot = gap(t)
        pb, pc = y[0], y[1]
        _, d_in = orifice_mass_flow_partials(pad.inlet_discharge, pad.inlet_area, PS, pb, T)
        u_l, d_l = orifice_mass_flow_partials(pad.lateral_discharge, pad.lateral_area, pb, pc, T)
        u_e, _ = orifice_mass_flow_partials(pad.edge_discharge, pad.perimeter * h, pc, pa, T)
        v_c = a_p * (pad.cavity_depth + h)
        sn, cs = math.sin(omega * t), math.cos(omega * t)
        j = np.zeros((4, 4))
        j[0, 0] = RT * float(d_in - u_l) / v_b
        j[0, 1] = -RT * float(d_l) / v_b
        j[1, 0] = RT * float(u_l) / v_c
        j[1, 1] = (RT * float(d_l - u_e) - a_p * hdot) / v_c
        j[2, :2] = [a_b * sn, a_p * sn]
        j[3, :2] = [a_b * cs, a_p * cs]
        return j

    period = 2 * math.pi / omega
    # Absolute tolerances: 1e-10 of the pressures and of the harmonic integrals' scale
    # F0 (a/h0) period.
    scale = 1e-10 * abs(f0) * AMPLITUDE / H0 * period
    atol = [1e-10 * p0[0], 1e-10 * p0[1], scale, scale]
    opts = {"method": "Radau", "rtol": 1e-10, "atol": atol, "jac": jac}
    # Run-in of 25 slowest time constants (transient e^-25 ~ 1e-11, started from the static
    # state, so it is O(a Omega tau) to begin with), then one whole period of projection with
    # the harmonic integrals as extra ODE states (any start phase works over a whole period).
    y0 = np.array([p0[0], p0[1], 0.0, 0.0])
    t1 = 25.0 * tau
    run_in = solve_ivp(rhs, (0.0, t1), y0, **opts)
    assert run_in.success
    y1 = run_in.y[:, -1].copy()
    y1[2:] = 0.0
    proj = solve_ivp(rhs, (t1, t1 + period), y1, **opts)
    assert proj.success
    s_int, c_int = proj.y[2, -1], proj.y[3, -1]
    # (2/period) Int over a period of (F - F0) sin = -a Re K; likewise cos -> -a Im K.
    return Harmonic(
        k=-2 * s_int / (period * AMPLITUDE), c=-2 * c_int / (period * AMPLITUDE * omega)
    )


@pytest.mark.parametrize(
    ("pad", "sign"),
    [(PAPER_LIKE, -1.0), (SMALL_VOLUMES, 1.0)],
    ids=["paper-like (pneumatic hammer)", "small volumes (dissipative)"],
)
def test_time_domain_matches_linearisation(pad: PlenumCushion, sign: float) -> None:
    st = pad.evaluate(PS, H0, AMB)
    k, c = float(st.stiffness), float(st.damping)
    # Negative c: the lift lags the gap and the cushion does work on the body,
    # -pi a^2 Omega c > 0 per cycle; the time domain must show the same sign.
    assert math.copysign(1.0, c) == sign
    tau = float(st.indicators["pressure_time_constant"])
    p0 = (float(st.pressures["body"]), float(st.pressures["cavity"]))
    deviations = []
    for omega_tau in (0.1, 0.05):
        omega = omega_tau / tau
        td = _time_domain(pad, omega, tau, p0)
        kk = complex(pad.dynamic_stiffness(PS, H0, AMB, 1j * omega))
        # Exact linear response: O((a/h0)^2) = 1e-6 nonlinearity + 1e-10 solver tolerance
        # (measured 2e-7). The quadrature part is only Omega c/k ~ 1-7 % of the in-phase part,
        # but the projections are ODE states, so it is resolved to the same relative level.
        assert td.k == pytest.approx(kk.real, rel=1e-5)
        assert td.c == pytest.approx(kk.imag / omega, rel=1e-5)
        assert math.copysign(1.0, td.c) == sign
        # Low-frequency coefficients: O((Omega tau)^2) deviation (coefficient ~1 measured).
        dk, dc = td.k / k - 1, td.c / c - 1
        assert abs(dk) < 2 * omega_tau**2
        assert abs(dc) < 2 * omega_tau**2
        deviations.append((dk, dc))
    # Halving Omega divides the deviation by 4: the time domain converges to (k, c) at second
    # order, i.e. the analytic damping is the true low-frequency limit, sign included.
    (dk1, dc1), (dk2, dc2) = deviations
    assert dk1 / dk2 == pytest.approx(4.0, rel=0.05)
    assert dc1 / dc2 == pytest.approx(4.0, rel=0.05)
