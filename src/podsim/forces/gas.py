"""Tube gas state and compressible-flow helpers for the air-cushion force laws.

Everything here is SI, vectorised with numpy broadcasting and free of model choices beyond those
stated: air is an ideal gas with the specific gas constant and ratio of specific heats of
:mod:`podsim.core.constants`; viscosity follows Sutherland's law.

The orifice law (MODEL.md §3a, cushion.md A1') is the isentropic nozzle flow of a perfect gas from
a reservoir at ``p_up`` into a receiver at ``p_down`` with a discharge coefficient ``C``
(Anderson, *Modern Compressible Flow*, 3rd ed., §5.4; Powell, *Design of Aerostatic Bearings*,
1970, ch. 3)::

    mdot = C A p_up psi(p_down / p_up) / sqrt(R T)
    psi(x) = sqrt( 2 gamma / (gamma - 1) * (x**(2/gamma) - x**((gamma + 1)/gamma)) ),  x >= x*
    psi(x) = psi(x*),                                                             x <  x*

with the critical (choking) pressure ratio ``x* = (2/(gamma+1))**(gamma/(gamma-1))`` (0.5283 for
air) and ``psi* = 0.6847``. Below ``x*`` the throat is sonic and the flow no longer depends on the
downstream pressure. No reverse flow is modelled: the flow is zero when ``p_down >= p_up``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from podsim.core import checks
from podsim.core.constants import (
    GAMMA_AIR,
    R_AIR,
    SUTHERLAND_MU_REF,
    SUTHERLAND_S,
    SUTHERLAND_T_REF,
)

FloatArray = NDArray[np.float64]

__all__ = [
    "Ambient",
    "critical_flow_function",
    "critical_pressure_ratio",
    "flow_function",
    "flow_function_derivative",
    "orifice_mass_flow",
    "orifice_mass_flow_partials",
    "sutherland_viscosity",
]


# --------------------------------------------------------------------------------------------
# Gas properties
# --------------------------------------------------------------------------------------------
def sutherland_viscosity(temperature: ArrayLike) -> FloatArray:
    """Dynamic viscosity of air [Pa s] from Sutherland's law.

    ``mu = mu_ref (T/T_ref)**1.5 (T_ref + S)/(T + S)`` with the constants of
    :mod:`podsim.core.constants` (White, *Viscous Fluid Flow*, 3rd ed., Table 1-2). Accurate to
    about
    2 % for 170-1900 K; independent of pressure down to the slip regime.
    """
    t = checks.array("temperature", temperature, "K", above=0.0)
    ratio = t / SUTHERLAND_T_REF
    return np.asarray(
        SUTHERLAND_MU_REF * ratio**1.5 * (SUTHERLAND_T_REF + SUTHERLAND_S) / (t + SUTHERLAND_S),
        dtype=np.float64,
    )


@dataclass(frozen=True)
class Ambient:
    """Gas state in the tube (the sink of every cushion leak).

    Parameters
    ----------
    pressure : float
        Tube pressure p_a [Pa], > 0. Default 100 Pa (MODEL.md §11).
    temperature : float
        Gas and wall temperature T [K], > 0. Default 293.15 K. Every cushion model is isothermal
        at this temperature (supply air is assumed to arrive at the tube temperature).

    Notes
    -----
    The gas constant and the ratio of specific heats are those of air
    (:data:`podsim.core.constants.R_AIR`, :data:`podsim.core.constants.GAMMA_AIR`); they are
    physical
    constants, not inputs.
    """

    pressure: float = 100.0
    temperature: float = 293.15

    def __post_init__(self) -> None:
        checks.number("Ambient.pressure", self.pressure, "Pa", above=0.0)
        checks.number("Ambient.temperature", self.temperature, "K", above=0.0)

    @property
    def gas_constant(self) -> float:
        """Specific gas constant R [J/(kg K)]."""
        return R_AIR

    @property
    def gamma(self) -> float:
        """Ratio of specific heats [-]."""
        return GAMMA_AIR

    @property
    def viscosity(self) -> float:
        """Dynamic viscosity mu [Pa s] (Sutherland's law); 1.813e-5 Pa s at 293.15 K."""
        return float(sutherland_viscosity(self.temperature))

    @property
    def sound_speed(self) -> float:
        """Adiabatic speed of sound sqrt(gamma R T) [m/s]."""
        return math.sqrt(GAMMA_AIR * R_AIR * self.temperature)

    @property
    def isothermal_sound_speed(self) -> float:
        """Isothermal speed of sound sqrt(R T) [m/s] (the choking speed of isothermal flow)."""
        return math.sqrt(R_AIR * self.temperature)

    @property
    def density(self) -> float:
        """Tube gas density p_a / (R T) [kg/m^3]."""
        return self.pressure / (R_AIR * self.temperature)

    @property
    def mean_free_path(self) -> float:
        """Mean free path at the tube pressure [m] (66 um at 100 Pa, 293 K)."""
        return float(self.mean_free_path_at(self.pressure))

    @property
    def slip_constant(self) -> float:
        """Lambda = lambda p = mu sqrt(pi R T / 2) [Pa m], independent of pressure."""
        return self.viscosity * math.sqrt(math.pi * R_AIR * self.temperature / 2.0)

    def mean_free_path_at(self, pressure: ArrayLike) -> FloatArray:
        """Mean free path lambda = (mu/p) sqrt(pi R T / 2) [m] at absolute ``pressure`` [Pa].

        The hard-sphere (Maxwell) definition used by Burgdorfer (1959) and cushion.md A2.
        """
        p = checks.array("pressure", pressure, "Pa", above=0.0)
        return np.asarray(self.slip_constant / p, dtype=np.float64)


# --------------------------------------------------------------------------------------------
# Isentropic orifice flow
# --------------------------------------------------------------------------------------------
def critical_pressure_ratio(gamma: float = GAMMA_AIR) -> float:
    """Choking pressure ratio x* = (2/(gamma+1))**(gamma/(gamma-1)) [-] (0.5283 for air)."""
    checks.number("gamma", gamma, above=1.0)
    return (2.0 / (gamma + 1.0)) ** (gamma / (gamma - 1.0))


def critical_flow_function(gamma: float = GAMMA_AIR) -> float:
    """psi* = sqrt(gamma (2/(gamma+1))**((gamma+1)/(gamma-1))) [-] (0.6847 for air)."""
    checks.number("gamma", gamma, above=1.0)
    return math.sqrt(gamma * (2.0 / (gamma + 1.0)) ** ((gamma + 1.0) / (gamma - 1.0)))


def _psi(x: FloatArray, gamma: float) -> tuple[FloatArray, FloatArray]:
    """psi(x) and dpsi/dx for x in [0, 1] (no checks). dpsi/dx(1) = -inf."""
    xc = (2.0 / (gamma + 1.0)) ** (gamma / (gamma - 1.0))
    xe = np.maximum(x, xc)
    # x^(2/g) - x^((g+1)/g) = x^(2/g) (1 - x^((g-1)/g)); expm1 keeps it accurate near x = 1,
    # where the incompressible limit psi ~ sqrt(2 (1 - x)) lives.
    lnx = np.log(xe)
    bracket = np.exp(2.0 / gamma * lnx) * -np.expm1((gamma - 1.0) / gamma * lnx)
    psi = np.sqrt(2.0 * gamma / (gamma - 1.0) * np.maximum(bracket, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        x1g = np.exp(lnx / gamma)
        num = x1g * (2.0 * x1g / xe - (gamma + 1.0)) / (gamma - 1.0)
        dpsi = np.where(psi > 0.0, num / psi, -np.inf)
    dpsi = np.where(x < xc, 0.0, dpsi)
    return psi, dpsi


def _check_ratio(x: ArrayLike) -> FloatArray:
    return checks.array("x (pressure ratio p_down/p_up)", x, at_least=0.0, at_most=1.0)


def flow_function(x: ArrayLike, gamma: float = GAMMA_AIR) -> FloatArray:
    """Compressible orifice flow function psi(x) [-], clipped at the critical ratio.

    Parameters
    ----------
    x : array_like
        Pressure ratio p_down / p_up, in [0, 1].
    gamma : float
        Ratio of specific heats, > 1.

    Returns
    -------
    ndarray
        ``psi(x) = sqrt(2 gamma/(gamma-1) (x^(2/gamma) - x^((gamma+1)/gamma)))`` for x >= x*,
        ``psi* = psi(x*)`` (0.6847 for air) for x < x* (choked). psi(1) = 0; near x = 1,
        psi ~ sqrt(2 (1 - x)) (the incompressible orifice law).

    References
    ----------
    Anderson, *Modern Compressible Flow*, 3rd ed., §5.4 (isentropic nozzle flow).
    """
    checks.number("gamma", gamma, above=1.0)
    return _psi(_check_ratio(x), gamma)[0]


def flow_function_derivative(x: ArrayLike, gamma: float = GAMMA_AIR) -> FloatArray:
    """dpsi/dx [-]: 0 when choked (x < x*), continuous at x* (psi has its maximum there).

    ``dpsi/dx = x^(1/gamma) (2 x^(1/gamma - 1) - (gamma + 1)) / ((gamma - 1) psi(x))``; it tends
    to -inf as x -> 1 (square-root law of the incompressible orifice) and is -inf at x = 1.
    """
    checks.number("gamma", gamma, above=1.0)
    return _psi(_check_ratio(x), gamma)[1]


def _orifice(
    conductance: FloatArray | float,
    p_up: FloatArray | float,
    p_down: FloatArray | float,
    gamma: float,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """mdot, dmdot/dp_up, dmdot/dp_down for ``conductance = C A / sqrt(R T)`` (no checks)."""
    p_up = np.asarray(p_up, dtype=np.float64)
    p_down = np.asarray(p_down, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = np.clip(p_down / p_up, 0.0, 1.0)
    psi, dpsi = _psi(x, gamma)
    forward = p_down < p_up
    m = np.where(forward, conductance * p_up * psi, 0.0)
    # At p_down == p_up the flow is 0 and the one-sided slopes are infinite (sqrt law).
    d_up = np.where(forward | (p_down == p_up), conductance * (psi - x * dpsi), 0.0)
    d_down = np.where(forward | (p_down == p_up), conductance * dpsi, 0.0)
    return m, d_up, d_down


def _orifice_inputs(
    discharge: ArrayLike, area: ArrayLike, p_up: ArrayLike, p_down: ArrayLike, temperature: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    c = checks.array("discharge", discharge, above=0.0)
    a = checks.array("area", area, "m^2", above=0.0)
    pu = checks.array("p_up", p_up, "Pa", above=0.0)
    pd = checks.array("p_down", p_down, "Pa", at_least=0.0)
    temperature = checks.number("temperature", temperature, "K", above=0.0)
    return c * a / np.sqrt(R_AIR * temperature), pu, pd


def orifice_mass_flow(
    discharge: ArrayLike,
    area: ArrayLike,
    p_up: ArrayLike,
    p_down: ArrayLike,
    temperature: float,
) -> FloatArray:
    """Isentropic orifice mass flow [kg/s], ``C A p_up psi(p_down/p_up) / sqrt(R T)``.

    Parameters
    ----------
    discharge : array_like
        Discharge coefficient C [-] (> 0; 0.61 for a sharp-edged orifice).
    area : array_like
        Geometric flow area A [m^2] (> 0).
    p_up, p_down : array_like
        Absolute upstream (stagnation) and downstream pressures [Pa].
    temperature : float
        Upstream stagnation temperature T [K].

    Returns
    -------
    ndarray
        Mass flow from up to down; 0 when ``p_down >= p_up`` (no reverse flow is modelled);
        independent of p_down when choked (``p_down/p_up < 0.5283``).
    """
    g, pu, pd = _orifice_inputs(discharge, area, p_up, p_down, temperature)
    return _orifice(g, pu, pd, GAMMA_AIR)[0]


def orifice_mass_flow_partials(
    discharge: ArrayLike,
    area: ArrayLike,
    p_up: ArrayLike,
    p_down: ArrayLike,
    temperature: float,
) -> tuple[FloatArray, FloatArray]:
    """Partials (d mdot/d p_up, d mdot/d p_down) [kg/(s Pa)] of :func:`orifice_mass_flow`.

    With x = p_down/p_up and ``K = C A / sqrt(R T)``::

        d mdot/d p_up   = K (psi(x) - x psi'(x))    (> 0)
        d mdot/d p_down = K psi'(x)                 (<= 0, 0 when choked)

    At ``p_down == p_up`` the one-sided (forward-flow) limits are returned (+inf, -inf); for
    ``p_down > p_up`` both are 0 (no reverse flow). The mass flow is linear in C and A, so its
    derivative with respect to those is mdot/C and mdot/A.
    """
    g, pu, pd = _orifice_inputs(discharge, area, p_up, p_down, temperature)
    _, d_up, d_down = _orifice(g, pu, pd, GAMMA_AIR)
    return d_up, d_down
