"""Reduced-order air-cushion force laws (MODEL.md §3a; cushion.md Part A).

Two pad types share one interface, ``evaluate(p_supply, gap, ambient) -> CushionState``:

* :class:`PlenumCushion` - the source paper's cushion: a series network of compressible
  restrictions (inlet channel -> body plenum -> lateral slot around the plate -> cavity under
  the plate -> edge leak through the air gap) feeding two lumped volumes (cushion.md A1').
* :class:`ThinFilmPad` - an aerostatic thin-film pad (Hyperloop Alpha's skis): restrictor into a
  recess, then an isothermal compressible viscous radial film with first-order slip and a choked
  exit closure (cushion.md A2).

Conventions (MODEL.md §1 with the sign fix noted below)
-------------------------------------------------------
* SI units; pressures absolute unless called gauge (= p - p_a).
* z is up (ISO 8855) and the cushion gap is ``h = h0 + dz``: the gap grows when the body rises.
  (MODEL.md §1 writes ``h0 - dz``, which contradicts its own "shrinks when the body moves
  down" with z up; podsim uses ``h0 + dz``.)
* The lift F is the net vertical force on the pad [N], positive up.
* Stiffness ``k = -dF/dh`` [N/m], positive for a stable cushion.
* Damping ``c`` [N s/m] is the coefficient of the force opposing the gap rate:
  ``dF = -k dh - c dh/dt``; ``c > 0`` is dissipative.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from podsim.constants import GAMMA_AIR, R_AIR
from podsim.forces._roots import solve_decreasing
from podsim.forces.gas import (
    Ambient,
    _orifice,
    _require_above,
    _require_discharge,
    _require_positive,
    critical_pressure_ratio,
)

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
ComplexArray = NDArray[np.complex128]

__all__ = [
    "GAP_RANGE",
    "CushionState",
    "PlenumCushion",
    "RestrictorKind",
    "ThinFilmPad",
    "ValidityRule",
]

#: Gap range [m] over which the reduced-order solvers are tested to converge (1e-5 to 1e-2 m).
GAP_RANGE: tuple[float, float] = (1e-5, 1e-2)

_X_CRIT: float = critical_pressure_ratio(GAMMA_AIR)


# --------------------------------------------------------------------------------------------
# Result container
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ValidityRule:
    """One validity limit of a model: ``low <= indicator <= high`` or a warning with ``reason``.

    ``indicator`` names an array attribute of :class:`CushionState` (``knudsen``, ``reynolds``,
    ``exit_mach``, ``damping``, ...) or a key of :attr:`CushionState.indicators`. NaN values
    (indicator not defined by the model) never trigger a warning.
    """

    indicator: str
    low: float
    high: float
    reason: str


@dataclass(frozen=True)
class CushionState:
    """Steady state of a cushion at given supply pressures and gaps (arrays broadcast together).

    Attributes
    ----------
    lift : ndarray
        Net vertical force on the pad [N], positive up (gauge pressures x the areas they act on).
    mass_flow : ndarray
        Air mass flow through the pad [kg/s] (NaN if the model does not know it).
    stiffness : ndarray
        ``k = -dF/dh`` [N/m], analytic (implicit differentiation of the flow balance).
    damping : ndarray
        ``c`` in ``dF = -k dh - c dh/dt`` [N s/m]; each model states its estimate. Reported as
        computed: negative values (pneumatic hammer) are not clipped.
    pressures : dict[str, ndarray]
        Named internal absolute pressures [Pa].
    exit_mach : ndarray
        Mach number (adiabatic sound speed) at the exit to the tube [-].
    knudsen : ndarray
        ``lambda(p_exit) / h`` [-], the largest Knudsen number in the gap.
    reynolds : ndarray
        Model-specific Reynolds number [-] (see the model's docstring).
    choked : dict[str, ndarray]
        Boolean arrays, one per restriction: True where the restriction is choked.
    indicators : dict[str, ndarray]
        Further model-specific indicators (e.g. ``gap_ratio``), used by :meth:`validity`.
    rules : tuple[ValidityRule, ...]
        The model's validity limits.
    """

    lift: FloatArray
    mass_flow: FloatArray
    stiffness: FloatArray
    damping: FloatArray
    pressures: dict[str, FloatArray]
    exit_mach: FloatArray
    knudsen: FloatArray
    reynolds: FloatArray
    choked: dict[str, BoolArray]
    indicators: dict[str, FloatArray] = field(default_factory=dict)
    rules: tuple[ValidityRule, ...] = ()

    def _indicator(self, name: str) -> FloatArray:
        if name in self.indicators:
            return np.asarray(self.indicators[name], dtype=np.float64)
        value = getattr(self, name, None)
        if value is None:
            raise KeyError(f"unknown validity indicator {name!r}")
        return np.asarray(value, dtype=np.float64)

    def validity(self) -> list[str]:
        """Human-readable warnings, one per rule that some point breaks (empty if all valid)."""
        out: list[str] = []
        for rule in self.rules:
            value = self._indicator(rule.indicator)
            with np.errstate(invalid="ignore"):
                bad = (value < rule.low) | (value > rule.high)
            if not np.any(bad):
                continue
            worst = value[bad]
            out.append(
                f"{rule.indicator} outside [{rule.low:g}, {rule.high:g}] at {int(bad.sum())} of "
                f"{bad.size} point(s) (values {worst.min():.3g} to {worst.max():.3g}): "
                f"{rule.reason}"
            )
        return out


def _inputs(p_supply: ArrayLike, gap: ArrayLike, ambient: Ambient) -> tuple[FloatArray, FloatArray]:
    if not isinstance(ambient, Ambient):
        raise TypeError(f"ambient must be an Ambient, got {type(ambient).__name__}")
    ps = _require_above("p_supply", p_supply, ambient.pressure, "the ambient pressure")
    h = _require_positive("gap", gap, "m")
    ps, h = np.broadcast_arrays(ps, h)
    return np.array(ps, dtype=np.float64), np.array(h, dtype=np.float64)


def _check_geometry(owner: str, name: str, value: float, *, allow_zero: bool = False) -> None:
    ok = math.isfinite(value) and (value >= 0.0 if allow_zero else value > 0.0)
    if not ok:
        rule = ">= 0 m" if allow_zero else "> 0 m"
        raise ValueError(f"{owner}.{name} must be {rule}, got {value}")


# --------------------------------------------------------------------------------------------
# Plenum cushion
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _PlenumSolution:
    ps: FloatArray
    h: FloatArray
    pb: FloatArray
    pc: FloatArray
    mdot: FloatArray
    jac: FloatArray  # (..., 2, 2) d(net inflow)/d(p_b, p_c)
    g_h: FloatArray  # (..., 2) d(net inflow)/dh
    ratios: tuple[FloatArray, FloatArray, FloatArray]  # p_b/p_s, p_c/p_b, p_a/p_c


@dataclass(frozen=True, kw_only=True)
class PlenumCushion:
    """Circular plenum cushion as a series restrictor network (MODEL.md §3a, cushion.md A1').

    Network (absolute pressures)::

        p_s --inlet (C_in, A_in)--> p_b (body plenum, volume V_b = A_b body_depth)
            --lateral slot (C_l, A_l = 2 pi r_p lateral_gap)--> p_c (cavity under the plate,
              volume V_c = A_p (cavity_depth + h))
            --edge leak (C_e, L h, L = 2 pi r_b)--> p_a (tube)

    Every restriction is isentropic compressible orifice flow,
    ``mdot = C A p_up psi(p_down/p_up)/sqrt(R T)`` (:func:`podsim.forces.gas.orifice_mass_flow`),
    choked below the critical ratio 0.5283; at 100 Pa the edge leak is always choked. The steady
    mass balance ``mdot_in(p_b) = mdot_l(p_b, p_c) = mdot_e(p_c, h)`` fixes p_b and p_c (nested
    bracketed Newton: p_b in [p_c, p_s] for given p_c, then p_c in [p_a, p_s]; both residuals are
    monotone, so the roots are unique).

    Lift (thin walls, the lip underside has no area)::

        F = (p_b - p_a)(A_b - A_p) + (p_c - p_a) A_p

    the body ceiling sees p_b over the footprint A_b = pi r_b^2, the plate top p_b and the plate
    bottom p_c over the plate area A_p = pi r_p^2 (the plate hangs on pins from the body, so its
    force is part of the cushion's), the outside of the body p_a.

    Stiffness ``k = -dF/dh = -a . dp/dh`` with ``dp/dh = -G^-1 g_h`` (implicit differentiation
    of the two residuals ``N = [mdot_in - mdot_l, mdot_l - mdot_e]``, ``G = dN/dp`` (2 x 2),
    ``g_h = dN/dh = [0, -mdot_e/h]``, ``a = [A_b - A_p, A_p]``).

    Damping: the isothermal lumped-volume dynamics
    ``(V_i/(R T)) dp_i/dt = N_i - (p_i/(R T)) dV_i/dt`` with ``dV_c/dt = A_p dh/dt`` and V_b
    constant, linearised: ``x(s) = (sE - G)^-1 (g_h - w s) h(s)``, ``E = diag(V_b, V_c)/(R T)``,
    ``w = [0, p_c A_p/(R T)]``, ``F(s) = a . x(s) = -K(s) h(s)``. ``K(0) = k`` and the damping is
    the first-order coefficient ``c = dK/ds(0) = -a . G^-1 (w + E dp/dh)``. The squeeze term
    ``w`` is dissipative; the lag of the volumes behind the leak (``E dp/dh``) is not, and with
    the paper-like volumes c comes out **negative** (pneumatic hammer; for a choked single
    cavity ``c ~ -cavity_depth/h``). It is reported as computed and flagged by
    :meth:`CushionState.validity`. The expansion holds for frequencies well below 1/tau, with
    tau = ``indicators["pressure_time_constant"]`` (the slowest pole of ``(sE - G)``);
    :meth:`dynamic_stiffness` gives the full first-order-in-amplitude response.

    Parameters
    ----------
    body_radius : float
        Cushion footprint radius r_b [m]; edge-leak perimeter L = 2 pi r_b.
    plate_radius : float
        Pad plate radius r_p [m], 0 < r_p <= r_b (r_p = r_b: the cavity covers the footprint).
    lateral_gap : float
        Radial width of the annular slot around the plate [m]; A_l = 2 pi r_p lateral_gap.
    inlet_diameter : float
        Inlet channel diameter [m]; A_in = pi d^2 / 4.
    body_depth : float
        Depth of the body plenum [m] (V_b = A_b body_depth; used for the damping only).
    cavity_depth : float
        Depth of the cavity under the plate above the lip plane [m], >= 0
        (V_c = A_p (cavity_depth + h); damping only).
    inlet_discharge, lateral_discharge, edge_discharge : float
        Discharge coefficients in (0, 1]. Default 0.61, the contraction coefficient of a
        sharp-edged slot/orifice, pi/(pi + 2) (Kirchhoff free streamline; ISO 5167 orifice
        plates C ~ 0.6); Yun & Bliault (2000, p. 52) give 0.5-1.0 for cushion seals. For choked
        flow real coefficients are higher (~0.8); calibrate against CFD (MODEL.md §3c).

    Notes
    -----
    Indicators: ``exit_mach`` is the edge-throat Mach number (1 when choked, else isentropic
    from p_c/p_a); ``knudsen = lambda(p_throat)/h`` with ``p_throat = max(p_a, 0.5283 p_c)``;
    ``reynolds = mdot/(L mu)`` = rho u h / mu of the edge jet. Validity: continuum
    (Kn <= 0.01), inertia-dominated edge jet (Re >= 100, the orifice law has no viscous loss),
    h/r_b <= 0.02 (uniform plenum pressure, thin edge jet), damping >= 0.

    The solver converges for p_s from just above p_a to 1e5 Pa and h from 1e-5 to 1e-2 m
    (tested); it is quasi-static (no jet momentum or vortex terms, cushion.md A1').

    References
    ----------
    Yun & Bliault, *Theory and Design of Air Cushion Craft* (2000), ch. 2 (plenum cushion,
    eqs. 2.5, 2.8-2.9, heave stiffness and damping §2.7); Anderson, *Modern Compressible Flow*
    (isentropic orifice flow); cushion.md A1'.
    """

    body_radius: float
    plate_radius: float
    lateral_gap: float
    inlet_diameter: float
    body_depth: float
    cavity_depth: float
    inlet_discharge: float = 0.61
    lateral_discharge: float = 0.61
    edge_discharge: float = 0.61

    def __post_init__(self) -> None:
        owner = "PlenumCushion"
        for name in ("body_radius", "plate_radius", "lateral_gap", "inlet_diameter", "body_depth"):
            _check_geometry(owner, name, getattr(self, name))
        _check_geometry(owner, "cavity_depth", self.cavity_depth, allow_zero=True)
        if self.plate_radius > self.body_radius:
            raise ValueError(
                f"{owner}.plate_radius must be <= body_radius ({self.body_radius} m), "
                f"got {self.plate_radius}"
            )
        for name in ("inlet_discharge", "lateral_discharge", "edge_discharge"):
            _require_discharge(f"{owner}.{name}", getattr(self, name))

    # geometry ---------------------------------------------------------------------------
    @property
    def footprint_area(self) -> float:
        """A_b = pi r_b^2 [m^2]."""
        return math.pi * self.body_radius**2

    @property
    def plate_area(self) -> float:
        """A_p = pi r_p^2 [m^2]."""
        return math.pi * self.plate_radius**2

    @property
    def perimeter(self) -> float:
        """Edge-leak perimeter L = 2 pi r_b [m]."""
        return 2.0 * math.pi * self.body_radius

    @property
    def inlet_area(self) -> float:
        """A_in = pi d_in^2 / 4 [m^2]."""
        return math.pi * self.inlet_diameter**2 / 4.0

    @property
    def lateral_area(self) -> float:
        """A_l = 2 pi r_p lateral_gap [m^2]."""
        return 2.0 * math.pi * self.plate_radius * self.lateral_gap

    @property
    def body_volume(self) -> float:
        """V_b = A_b body_depth [m^3]."""
        return self.footprint_area * self.body_depth

    def _areas(self) -> tuple[float, float]:
        return self.footprint_area - self.plate_area, self.plate_area

    # solver ------------------------------------------------------------------------------
    def _solve(self, ps: FloatArray, h: FloatArray, ambient: Ambient) -> _PlenumSolution:
        pa = ambient.pressure
        srt = math.sqrt(R_AIR * ambient.temperature)
        g_in = self.inlet_discharge * self.inlet_area / srt
        g_l = self.lateral_discharge * self.lateral_area / srt
        g_e = self.edge_discharge * self.perimeter * h / srt
        gam = GAMMA_AIR

        # Warm start of the inner solve: last (p_c, p_b) and the slope dp_b/dp_c (predictor).
        last = {"pc": np.full_like(ps, pa), "pb": 0.5 * (ps + pa), "slope": np.zeros_like(ps)}

        def inner(pc: FloatArray) -> FloatArray:
            def residual(pb: FloatArray) -> tuple[FloatArray, FloatArray]:
                m1, _, d1 = _orifice(g_in, ps, pb, gam)
                m2, u2, _ = _orifice(g_l, pb, pc, gam)
                return m1 - m2, d1 - u2

            guess = last["pb"] + last["slope"] * (pc - last["pc"])
            guess = np.where(np.isfinite(guess), guess, 0.5 * (pc + ps))
            pb = solve_decreasing(residual, pc, ps, guess, what="body pressure p_b")
            last["pb"], last["pc"] = pb, pc
            return pb

        def outer(pc: FloatArray) -> tuple[FloatArray, FloatArray]:
            pb = inner(pc)
            m1, _, d1 = _orifice(g_in, ps, pb, gam)
            _, u2, d2 = _orifice(g_l, pb, pc, gam)
            me, ue, _ = _orifice(g_e, pc, pa, gam)
            with np.errstate(divide="ignore", invalid="ignore"):
                dpb_dpc = d2 / (d1 - u2)  # implicit derivative of the inner balance
            last["slope"] = dpb_dpc
            return m1 - me, d1 * dpb_dpc - ue

        # Start from the incompressible series estimate; Newton takes over from there.
        beta2 = (g_e / g_in) ** 2 + (g_e / g_l) ** 2
        pc0 = pa + (ps - pa) / (1.0 + beta2)
        pc = solve_decreasing(outer, np.full_like(ps, pa), ps, pc0, what="cavity pressure p_c")
        pb = inner(pc)

        _, _, d1 = _orifice(g_in, ps, pb, gam)
        _, u2, d2 = _orifice(g_l, pb, pc, gam)
        me, ue, _ = _orifice(g_e, pc, pa, gam)
        jac = np.empty((*ps.shape, 2, 2))
        jac[..., 0, 0] = d1 - u2
        jac[..., 0, 1] = -d2
        jac[..., 1, 0] = u2
        jac[..., 1, 1] = d2 - ue
        g_h = np.zeros((*ps.shape, 2))
        g_h[..., 1] = -me / h  # edge flow is proportional to its area L h
        return _PlenumSolution(
            ps=ps,
            h=h,
            pb=pb,
            pc=pc,
            mdot=me,
            jac=jac,
            g_h=g_h,
            ratios=(pb / ps, pc / pb, pa / pc),
        )

    def _matrices(
        self, sol: _PlenumSolution, ambient: Ambient
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """E diagonal (..., 2), w (..., 2) and a (2,) of the linearised volume dynamics."""
        rt = R_AIR * ambient.temperature
        a_b, a_c = self._areas()
        e = np.empty((*sol.h.shape, 2))
        e[..., 0] = self.body_volume / rt
        e[..., 1] = self.plate_area * (self.cavity_depth + sol.h) / rt
        w = np.zeros((*sol.h.shape, 2))
        w[..., 1] = sol.pc * self.plate_area / rt
        return e, w, np.array([a_b, a_c])

    @staticmethod
    def _solve2(m: NDArray[Any], v: NDArray[Any]) -> NDArray[Any]:
        """Solve the 2 x 2 systems m x = v elementwise by the explicit inverse.

        For m = G (statics) the determinant d1 (d2 - ue) + u2 ue is > 0 for the monotone
        restrictions (d1, d2 <= 0 < u2, ue), so G is never singular.
        """
        det = m[..., 0, 0] * m[..., 1, 1] - m[..., 0, 1] * m[..., 1, 0]
        x0 = (m[..., 1, 1] * v[..., 0] - m[..., 0, 1] * v[..., 1]) / det
        x1 = (m[..., 0, 0] * v[..., 1] - m[..., 1, 0] * v[..., 0]) / det
        return np.stack([x0, x1], axis=-1)

    def evaluate(self, p_supply: ArrayLike, gap: ArrayLike, ambient: Ambient) -> CushionState:
        """Lift, flow, stiffness, damping and validity indicators at (p_supply, gap).

        Parameters
        ----------
        p_supply : array_like
            Supply (stagnation) pressure p_s [Pa], absolute, > ambient pressure.
        gap : array_like
            Air gap h [m], > 0 (broadcast with ``p_supply``).
        ambient : Ambient
            Tube state (p_a, T).

        Returns
        -------
        CushionState
            ``pressures = {"body": p_b, "cavity": p_c}``; ``choked`` has keys ``inlet``,
            ``lateral``, ``edge``; ``indicators`` has ``gap_ratio`` (h/r_b) and
            ``pressure_time_constant`` [s].
        """
        ps, h = _inputs(p_supply, gap, ambient)
        sol = self._solve(ps, h, ambient)
        pa = ambient.pressure
        a_b, a_c = self._areas()
        lift = a_b * (sol.pb - pa) + a_c * (sol.pc - pa)

        e, w, a = self._matrices(sol, ambient)
        dp_dh = -self._solve2(sol.jac, sol.g_h)
        stiffness = -(dp_dh @ a)
        damping = -(self._solve2(sol.jac, w + e * dp_dh) @ a)

        # Slowest pole of (sE - G): eigenvalues of E^-1 G (real, negative for this network).
        m = sol.jac / e[..., :, None]
        tr = m[..., 0, 0] + m[..., 1, 1]
        det = m[..., 0, 0] * m[..., 1, 1] - m[..., 0, 1] * m[..., 1, 0]
        disc = np.sqrt(np.maximum(tr**2 - 4.0 * det, 0.0))
        tau = -2.0 / (tr + disc)

        r_bp, r_cb, r_ac = sol.ratios
        edge_choked = r_ac < _X_CRIT
        with np.errstate(invalid="ignore"):
            mach_sub = np.sqrt(
                2.0 / (GAMMA_AIR - 1.0) * np.expm1((GAMMA_AIR - 1.0) / GAMMA_AIR * np.log(1 / r_ac))
            )
        exit_mach = np.where(edge_choked, 1.0, mach_sub)
        p_throat = np.maximum(pa, _X_CRIT * sol.pc)
        knudsen = ambient.mean_free_path_at(p_throat) / h
        reynolds = sol.mdot / (self.perimeter * ambient.viscosity)
        return CushionState(
            lift=lift,
            mass_flow=sol.mdot,
            stiffness=stiffness,
            damping=damping,
            pressures={"body": sol.pb, "cavity": sol.pc},
            exit_mach=exit_mach,
            knudsen=knudsen,
            reynolds=reynolds,
            choked={
                "inlet": r_bp < _X_CRIT,
                "lateral": r_cb < _X_CRIT,
                "edge": edge_choked,
            },
            indicators={"gap_ratio": h / self.body_radius, "pressure_time_constant": tau},
            rules=_PLENUM_RULES,
        )

    def dynamic_stiffness(
        self, p_supply: ArrayLike, gap: ArrayLike, ambient: Ambient, s: ArrayLike
    ) -> ComplexArray:
        """Dynamic stiffness K(s) [N/m] of the linearised volume dynamics, ``dF(s) = -K(s) dh(s)``.

        ``K(s) = -a . (sE - G)^-1 (g_h - w s)`` (see the class docstring), valid to first order
        in the gap amplitude at any frequency covered by the lumped (uniform-pressure) volumes,
        i.e. below the acoustic modes of the plenum. ``K(0) = stiffness``,
        ``dK/ds(0) = damping``; at ``s = i Omega``, ``Re K`` is the dynamic stiffness and
        ``Im K / Omega`` the dynamic damping. ``s`` [1/s] broadcasts with p_supply and gap.
        """
        ps, h = _inputs(p_supply, gap, ambient)
        s_arr = np.asarray(s, dtype=np.complex128)
        if not np.all(np.isfinite(s_arr)):
            raise ValueError("s must be finite")
        sol = self._solve(ps, h, ambient)
        e, w, a = self._matrices(sol, ambient)
        shape = np.broadcast_shapes(ps.shape, s_arr.shape)
        s_b = np.broadcast_to(s_arr, shape)[..., None]
        e_b = np.broadcast_to(e, (*shape, 2))
        m = -np.broadcast_to(sol.jac, (*shape, 2, 2)).astype(np.complex128)
        m[..., 0, 0] += s_b[..., 0] * e_b[..., 0]
        m[..., 1, 1] += s_b[..., 0] * e_b[..., 1]
        rhs = np.broadcast_to(sol.g_h, (*shape, 2)) - np.broadcast_to(w, (*shape, 2)) * s_b
        x = self._solve2(m, rhs)
        return np.asarray(-(x @ a.astype(np.complex128)), dtype=np.complex128)

    def max_lift(self, p_supply: ArrayLike, ambient: Ambient) -> FloatArray:
        """Supremum of the lift over the gap [N]: ``(p_s - p_a) A_b`` (the limit h -> 0+).

        As h -> 0 the edge conductance vanishes, so p_b, p_c -> p_s; the lift decreases
        monotonically with h because both pressures do. Used to reject designs that cannot
        levitate at a given supply pressure.
        """
        ps = _require_above("p_supply", p_supply, ambient.pressure, "the ambient pressure")
        return np.asarray((ps - ambient.pressure) * self.footprint_area, dtype=np.float64)


_PLENUM_RULES: tuple[ValidityRule, ...] = (
    ValidityRule(
        "knudsen", 0.0, 0.01, "rarefied edge leak: the continuum orifice law is questionable"
    ),
    ValidityRule(
        "reynolds",
        100.0,
        math.inf,
        "viscous edge leak: the inviscid orifice law ignores the friction in the gap",
    ),
    ValidityRule(
        "gap_ratio",
        0.0,
        0.02,
        "gap not << footprint radius: uniform plenum pressure and thin edge jet questionable",
    ),
    ValidityRule(
        "damping",
        0.0,
        math.inf,
        "negative damping (pneumatic hammer: the plenum volumes lag the leak); the estimate is "
        "the low-frequency slope of K(s), valid well below 1/pressure_time_constant",
    ),
)


# --------------------------------------------------------------------------------------------
# Aerostatic thin-film pad
# --------------------------------------------------------------------------------------------
RestrictorKind = Literal["orifice", "inherent", "capillary", "none"]
#: (pad, p_s, p_r, h, ambient) -> (mdot, d mdot/d p_r, d mdot/d h)
_RestrictorLaw = Callable[
    ["ThinFilmPad", FloatArray, FloatArray, FloatArray, Ambient],
    tuple[FloatArray, FloatArray, FloatArray],
]


def _orifice_restrictor(
    pad: ThinFilmPad, ps: FloatArray, pr: FloatArray, h: FloatArray, ambient: Ambient
) -> tuple[FloatArray, FloatArray, FloatArray]:
    g = pad.discharge * math.pi * pad.restrictor_diameter**2 / 4.0
    g /= math.sqrt(R_AIR * ambient.temperature)
    m, _, d_down = _orifice(g, ps, pr, GAMMA_AIR)
    return m, d_down, np.zeros_like(m)


def _inherent_restrictor(
    pad: ThinFilmPad, ps: FloatArray, pr: FloatArray, h: FloatArray, ambient: Ambient
) -> tuple[FloatArray, FloatArray, FloatArray]:
    # Curtain area pi d h around the feed hole: flow proportional to h at fixed pressures.
    g = pad.discharge * math.pi * pad.restrictor_diameter * h
    g = g / math.sqrt(R_AIR * ambient.temperature)
    m, _, d_down = _orifice(g, ps, pr, GAMMA_AIR)
    return m, d_down, m / h


def _capillary_restrictor(
    pad: ThinFilmPad, ps: FloatArray, pr: FloatArray, h: FloatArray, ambient: Ambient
) -> tuple[FloatArray, FloatArray, FloatArray]:
    # Isothermal compressible Poiseuille flow in the bore (no slip: Kn in the bore << 0.01).
    k = math.pi * pad.restrictor_diameter**4
    k /= 256.0 * ambient.viscosity * R_AIR * ambient.temperature * pad.restrictor_length
    m = k * (ps**2 - pr**2)
    return m, -2.0 * k * pr, np.zeros_like(m)


_RESTRICTORS: Mapping[str, _RestrictorLaw] = {
    "orifice": _orifice_restrictor,
    "inherent": _inherent_restrictor,
    "capillary": _capillary_restrictor,
}

# Gauss-Legendre nodes in t on [0, 1], mapped to s = 1 - (1 - t)^2: the film pressure behaves
# like sqrt(s0 - s) with s0 just above 1 when p_e << p_r, and the grading clusters the nodes there
# (64 nodes: <= 4e-11 relative to adaptive quad even for p_e/p_r = 1e-3; test_cushion_thinfilm).
_N_QUAD = 64
_T, _WT = np.polynomial.legendre.leggauss(_N_QUAD)
_T = 0.5 * (_T + 1.0)
_QS: FloatArray = 1.0 - (1.0 - _T) ** 2
_QW: FloatArray = 0.5 * _WT * 2.0 * (1.0 - _T)


@dataclass(frozen=True)
class _FilmSolution:
    pr: FloatArray
    pe: FloatArray
    b: FloatArray
    mdot: FloatArray
    exit_choked: BoolArray
    dpr_dh: FloatArray
    dpe_dh: FloatArray


@dataclass(frozen=True)
class ThinFilmPad:
    """Circular aerostatic thin-film pad (MODEL.md §3a, cushion.md A2; Hyperloop Alpha skis).

    Supply p_s -> restrictor -> recess (radius r0, uniform p_r) -> isothermal compressible
    viscous radial film of uniform thickness h -> exit at r = R (pressure p_e) -> tube p_a.

    Film (Reynolds equation with Burgdorfer's first-order slip, flow factor 1 + 6 Kn,
    Kn = lambda(p)/h)::

        G(p) = p^2/2 + b p,   b = 6 Lambda / h,   Lambda = lambda p = mu sqrt(pi R_g T/2)
        G(p(r)) = G(p_r) - (G(p_r) - G(p_e)) s,   s = ln(r/r0)/ln(R/r0)
        mdot = 2 pi h^3 (G(p_r) - G(p_e)) / (12 mu R_g T ln(R/r0))

    (``slip=False``: b = 0, ``mdot = pi h^3 (p_r^2 - p_e^2)/(12 mu R_g T ln(R/r0))``.)

    Exit choking: the film is isothermal (walls at T), and isothermal flow with friction chokes
    when the velocity reaches the isothermal sound speed ``sqrt(R_g T)`` (Shapiro, *The Dynamics
    and Thermodynamics of Compressible Fluid Flow*, ch. 6: limiting Mach 1/sqrt(gamma)). So
    p_e = p_a while ``mdot <= p_a 2 pi R h / sqrt(R_g T)``; otherwise p_e rises until
    ``mdot = rho_e sqrt(R_g T) 2 pi R h``, which is a quadratic in p_e (closed form). This is the
    crude closure of cushion.md A2: beyond it inertia and entrance losses dominate (cushion.md B).

    Restrictors (mdot from p_s into the recess; Powell, *Design of Aerostatic Bearings*, 1970)::

        "orifice"   : C (pi d^2/4) p_s psi(p_r/p_s) / sqrt(R_g T)
        "inherent"  : C (pi d h)   p_s psi(p_r/p_s) / sqrt(R_g T)   (curtain area)
        "capillary" : pi d^4 (p_s^2 - p_r^2) / (256 mu R_g T l)
        "none"      : p_r = p_s (recess fed directly)

    p_r solves ``mdot_restrictor(p_r) = mdot_film(p_r)`` (bracketed Newton in [p_a, p_s]).

    Lift (gauge, positive up)::

        F = pi r0^2 (p_r - p_a) + 2 pi Int_{r0}^{R} (p(r) - p_a) r dr
          = pi r0^2 (p_r - p_a) + pi (R^2 - r0^2)(p_e - p_a)
            + 2 pi r0^2 ln(R/r0) Int_0^1 (p(s) - p_e) exp(2 s ln(R/r0)) ds

    by 64-point Gauss-Legendre in s (graded towards the exit). With p_r fixed and no slip or
    choking, F is independent of h: the restrictor is what makes the pad a spring.

    Stiffness ``k = -dF/dh`` by implicit differentiation of the restrictor balance and of the
    exit-choking condition, including the h-dependence of the slip term b, of the film
    conductance (h^3), of the inherent curtain area and of the choked exit area (2 pi R h).
    It jumps where the exit starts to choke (the closure has a kink there).

    Damping: the squeeze-film estimate of a solid disc, ``c = 3 pi mu R^4 / (2 h^3)``
    (MODEL.md §3a; incompressible, no slip, low squeeze number
    ``sigma = 12 mu omega R^2/(p h^2)``); an estimate that ignores the feed, compressibility
    (which lowers it at high frequency) and slip (which lowers it by about 1/(1 + 6 Kn)).

    Parameters
    ----------
    radius : float
        Pad radius R [m].
    recess_radius : float
        Recess (feed pocket) radius r0 [m], 0 < r0 < R.
    restrictor : {"orifice", "inherent", "capillary", "none"}
        Feed restrictor type.
    restrictor_diameter : float
        Orifice / feed-hole / capillary bore diameter d [m]; > 0 unless restrictor is "none".
    restrictor_length : float
        Capillary length l [m]; > 0 for "capillary".
    discharge : float
        Discharge coefficient of the orifice/inherent restrictor in (0, 1] (0.61: sharp edge).
    slip : bool
        Include first-order slip (Burgdorfer 1959). At 100 Pa, Kn = 0.07-0.13 for 1-0.5 mm.

    Notes
    -----
    Indicators: ``exit_mach = u_e / sqrt(gamma R_g T)`` (1/sqrt(gamma) = 0.845 when the exit is
    choked); ``knudsen = lambda(p_e)/h``; ``reynolds`` = modified film Reynolds number
    ``Re* = rho u h^2/(mu r) = mdot h / (2 pi mu r0^2)`` at the recess edge (its maximum);
    ``indicators``: ``gap_ratio = h/(R - r0)``, ``entrance_mach`` (mean Mach at r0),
    ``exit_choked`` (0/1). Validity: Kn <= 0.1 with slip (0.01 without), Re* <= 1, exit Mach
    <= 0.5 (cushion.md B4: the viscous model matches CFD within 1-2 % below that), exit not
    choked, entrance Mach <= 0.3, h/(R - r0) <= 0.01.

    References
    ----------
    Burgdorfer, "The influence of the molecular mean free path on the performance of
    hydrodynamic gas lubricated bearings", ASME J. Basic Eng. 81 (1959) 94; Powell, *Design of
    Aerostatic Bearings* (1970); cushion.md A2.
    """

    radius: float
    recess_radius: float
    restrictor: RestrictorKind
    restrictor_diameter: float = 0.0
    restrictor_length: float = 0.0
    discharge: float = 0.61
    slip: bool = True

    def __post_init__(self) -> None:
        owner = "ThinFilmPad"
        _check_geometry(owner, "radius", self.radius)
        _check_geometry(owner, "recess_radius", self.recess_radius)
        if self.recess_radius >= self.radius:
            raise ValueError(
                f"{owner}.recess_radius must be < radius ({self.radius} m), "
                f"got {self.recess_radius}"
            )
        kinds = (*_RESTRICTORS, "none")
        if self.restrictor not in kinds:
            raise ValueError(f"{owner}.restrictor must be one of {kinds}, got {self.restrictor!r}")
        if self.restrictor != "none":
            _check_geometry(owner, "restrictor_diameter", self.restrictor_diameter)
        if self.restrictor == "capillary":
            _check_geometry(owner, "restrictor_length", self.restrictor_length)
        _require_discharge(f"{owner}.discharge", self.discharge)
        if not isinstance(self.slip, bool):
            raise ValueError(f"{owner}.slip must be a bool, got {self.slip!r}")

    @property
    def area(self) -> float:
        """Pad area pi R^2 [m^2]."""
        return math.pi * self.radius**2

    @property
    def _log_ratio(self) -> float:
        return math.log(self.radius / self.recess_radius)

    # film ---------------------------------------------------------------------------------
    def _film_constants(
        self, h: FloatArray, ambient: Ambient
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """b = 6 Lambda/h [Pa], film conductance K_f [kg/(s Pa^2)], exit K_c [kg/(s Pa)]."""
        rt = R_AIR * ambient.temperature
        lam = ambient.slip_constant if self.slip else 0.0
        b = 6.0 * lam / h
        k_f = 2.0 * math.pi * h**3 / (12.0 * ambient.viscosity * rt * self._log_ratio)
        k_c = 2.0 * math.pi * self.radius * h / math.sqrt(rt)
        return b, k_f, k_c

    @staticmethod
    def _film(
        pr: FloatArray, pa: float, b: FloatArray, k_f: FloatArray, k_c: FloatArray
    ) -> tuple[FloatArray, FloatArray, BoolArray, FloatArray]:
        """Exit pressure, film flow, choked flag and d mdot/d p_r at recess pressure p_r."""
        g_r = 0.5 * pr**2 + b * pr
        big_b = b + k_c / k_f
        pe_star = 2.0 * g_r / (big_b + np.sqrt(big_b**2 + 2.0 * g_r))  # stable quadratic root
        choked = pe_star > pa
        pe = np.where(choked, pe_star, pa)
        # G(p_r) - G(p_a) without cancellation when p_r ~ p_a.
        dg = (pr - pa) * (0.5 * (pr + pa) + b)
        m = np.where(choked, k_c * pe, k_f * dg)
        dm_dpr = np.where(choked, k_c * (pr + b) / (pe + big_b), k_f * (pr + b))
        return pe, m, choked, dm_dpr

    def _solve(self, ps: FloatArray, h: FloatArray, ambient: Ambient) -> _FilmSolution:
        pa = ambient.pressure
        b, k_f, k_c = self._film_constants(h, ambient)
        law = _RESTRICTORS.get(self.restrictor)
        if law is None:  # "none": recess at supply pressure
            pr = ps.copy()
        else:

            def residual(p: FloatArray) -> tuple[FloatArray, FloatArray]:
                m_res, dres, _ = law(self, ps, p, h, ambient)
                _, m_film, _, dfilm = self._film(p, pa, b, k_f, k_c)
                return m_res - m_film, dres - dfilm

            pr = solve_decreasing(residual, np.full_like(ps, pa), ps, what="recess pressure p_r")
        pe, m, choked, dm_dpr = self._film(pr, pa, b, k_f, k_c)

        # Partial derivatives at fixed p_r (db/dh = -b/h, dK_f/dh = 3 K_f/h, dK_c/dh = K_c/h).
        # Choked: c(p_e) = K_f (G_r - G_e) - K_c p_e = 0 gives dp_e/dh|p_r = c_h / (-c_pe).
        c_h = (2.0 * k_c * pe - k_f * (pr - pe) * b) / h
        c_pe = k_f * (pe + b) + k_c
        dpe_dh_part = np.where(choked, c_h / c_pe, 0.0)
        dm_dh_part = np.where(
            choked, k_c * pe / h + k_c * dpe_dh_part, 3.0 * m / h - k_f * (pr - pa) * b / h
        )
        dpe_dpr = np.where(choked, (pr + b) / c_pe * k_f, 0.0)
        if law is None:
            dpr_dh = np.zeros_like(pr)
        else:
            _, dres_dpr, dres_dh = law(self, ps, pr, h, ambient)
            dpr_dh = -(dres_dh - dm_dh_part) / (dres_dpr - dm_dpr)
        dpe_dh = dpe_dpr * dpr_dh + dpe_dh_part
        return _FilmSolution(
            pr=pr, pe=pe, b=b, mdot=m, exit_choked=choked, dpr_dh=dpr_dh, dpe_dh=dpe_dh
        )

    def _lift(
        self, pr: FloatArray, pe: FloatArray, b: FloatArray, pa: float, *, partials: bool
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Lift and its partial derivatives w.r.t. p_r, p_e and b (zeros unless ``partials``)."""
        log_r = self._log_ratio
        r0 = self.recess_radius
        s = _QS
        weight = _QW * 2.0 * math.pi * r0**2 * log_r * np.exp(2.0 * log_r * s)
        pr_ = pr[..., None]
        pe_ = pe[..., None]
        b_ = b[..., None]
        g = (0.5 * pr_**2 + b_ * pr_) * (1.0 - s) + (0.5 * pe_**2 + b_ * pe_) * s
        p = 2.0 * g / (b_ + np.sqrt(b_**2 + 2.0 * g))
        # p - p_e from G(p) - G(p_e) = (p - p_e)((p + p_e)/2 + b): no cancellation.
        dp = (pr_ - pe_) * (0.5 * (pr_ + pe_) + b_) * (1.0 - s) / (0.5 * (p + pe_) + b_)
        annulus = math.pi * (self.radius**2 - r0**2)
        lift = math.pi * r0**2 * (pr - pa) + annulus * (pe - pa) + dp @ weight
        if not partials:
            zero = np.zeros_like(lift)
            return lift, zero, zero, zero
        inv = 1.0 / (p + b_)
        f_pr = math.pi * r0**2 + ((1.0 - s) * (pr_ + b_) * inv) @ weight
        f_pe = (s * (pe_ + b_) * inv) @ weight
        f_b = (((1.0 - s) * pr_ + s * pe_ - p) * inv) @ weight
        return lift, f_pr, f_pe, f_b

    def evaluate(self, p_supply: ArrayLike, gap: ArrayLike, ambient: Ambient) -> CushionState:
        """Lift, flow, stiffness, damping estimate and validity indicators at (p_supply, gap).

        Parameters
        ----------
        p_supply : array_like
            Supply pressure p_s [Pa], absolute, > ambient pressure.
        gap : array_like
            Film thickness h [m], > 0 (broadcast with ``p_supply``).
        ambient : Ambient
            Tube state (p_a, T).

        Returns
        -------
        CushionState
            ``pressures = {"recess": p_r, "exit": p_e}``; ``choked`` has keys ``restrictor``
            (orifice/inherent below the critical ratio) and ``exit``.
        """
        ps, h = _inputs(p_supply, gap, ambient)
        sol = self._solve(ps, h, ambient)
        pa = ambient.pressure
        lift, f_pr, f_pe, f_b = self._lift(sol.pr, sol.pe, sol.b, pa, partials=True)
        dlift_dh = f_pr * sol.dpr_dh + f_pe * sol.dpe_dh - f_b * sol.b / h
        mu = ambient.viscosity
        rt = R_AIR * ambient.temperature
        u_exit = sol.mdot * rt / (sol.pe * 2.0 * math.pi * self.radius * h)
        u_entry = sol.mdot * rt / (sol.pr * 2.0 * math.pi * self.recess_radius * h)
        restrictor_choked = (sol.pr / ps < _X_CRIT) & (self.restrictor in ("orifice", "inherent"))
        return CushionState(
            lift=lift,
            mass_flow=sol.mdot,
            stiffness=-dlift_dh,
            damping=3.0 * math.pi * mu * self.radius**4 / (2.0 * h**3),
            pressures={"recess": sol.pr, "exit": sol.pe},
            exit_mach=u_exit / ambient.sound_speed,
            knudsen=ambient.mean_free_path_at(sol.pe) / h,
            reynolds=sol.mdot * h / (2.0 * math.pi * mu * self.recess_radius**2),
            choked={"restrictor": restrictor_choked, "exit": sol.exit_choked},
            indicators={
                "gap_ratio": h / (self.radius - self.recess_radius),
                "entrance_mach": u_entry / ambient.sound_speed,
                "exit_choked": sol.exit_choked.astype(np.float64),
            },
            rules=_FILM_RULES_SLIP if self.slip else _FILM_RULES_NOSLIP,
        )

    def pressure_profile(
        self, p_supply: ArrayLike, gap: ArrayLike, ambient: Ambient, radius: ArrayLike
    ) -> FloatArray:
        """Film pressure p(r) [Pa] at radii ``radius`` (shape (..., n_r)), p_r inside the recess.

        ``p_supply`` and ``gap`` broadcast to the leading shape; ``radius`` is a 1-D array of
        radii in [0, R] [m].
        """
        ps, h = _inputs(p_supply, gap, ambient)
        r = np.atleast_1d(np.asarray(radius, dtype=np.float64))
        if r.ndim != 1 or np.any((r < 0.0) | (r > self.radius)):
            raise ValueError(f"radius must be a 1-D array of values in [0, {self.radius}] m")
        sol = self._solve(ps, h, ambient)
        s = np.clip(np.log(np.maximum(r, self.recess_radius) / self.recess_radius), 0.0, None)
        s = s / self._log_ratio
        pr, pe, b = sol.pr[..., None], sol.pe[..., None], sol.b[..., None]
        g = (0.5 * pr**2 + b * pr) * (1.0 - s) + (0.5 * pe**2 + b * pe) * s
        return np.asarray(2.0 * g / (b + np.sqrt(b**2 + 2.0 * g)), dtype=np.float64)

    def max_lift(self, p_supply: ArrayLike, ambient: Ambient) -> FloatArray:
        """Supremum of the lift over the solver's gap range GAP_RANGE = 1e-5..1e-2 m [N].

        Unlike the plenum cushion the thin-film lift need not be monotone in h (slip lowers it
        at small gaps, exit choking raises it at large ones), so the supremum is found
        numerically: a 41-point logarithmic scan followed by golden-section refinement of the
        best interval (relative accuracy ~1e-9 in h). Without restrictor the supremum sits at
        the largest gap, where the exit chokes hard and the film is far outside its validity;
        it is an upper bound for rejecting designs that cannot levitate, not an operating
        point.
        """
        ps = _require_above("p_supply", p_supply, ambient.pressure, "the ambient pressure")
        pa = ambient.pressure
        logh = np.linspace(math.log(GAP_RANGE[0]), math.log(GAP_RANGE[1]), 41)

        def lift_at(p: FloatArray, lh: FloatArray) -> FloatArray:
            h = np.exp(lh)
            sol = self._solve(p, h, ambient)
            return self._lift(sol.pr, sol.pe, sol.b, pa, partials=False)[0]

        flat = ps.reshape(-1)
        grid_p, grid_h = np.meshgrid(flat, logh, indexing="ij")
        lifts = lift_at(grid_p, grid_h)
        best = np.argmax(lifts, axis=1)
        lo = logh[np.clip(best - 1, 0, logh.size - 1)]
        hi = logh[np.clip(best + 1, 0, logh.size - 1)]
        inv_phi = (math.sqrt(5.0) - 1.0) / 2.0
        x1 = hi - inv_phi * (hi - lo)
        x2 = lo + inv_phi * (hi - lo)
        f1, f2 = lift_at(flat, x1), lift_at(flat, x2)
        for _ in range(45):
            left = f1 >= f2  # maximum in [lo, x2]
            hi = np.where(left, x2, hi)
            lo = np.where(left, lo, x1)
            x_new = np.where(left, hi - inv_phi * (hi - lo), lo + inv_phi * (hi - lo))
            f_new = lift_at(flat, x_new)
            x1, x2, f1, f2 = (
                np.where(left, x_new, x2),
                np.where(left, x1, x_new),
                np.where(left, f_new, f2),
                np.where(left, f1, f_new),
            )
        best_lift = np.maximum(np.maximum(f1, f2), lifts.max(axis=1))
        return np.asarray(best_lift.reshape(ps.shape), dtype=np.float64)


def _film_rules(kn_max: float, slip_text: str) -> tuple[ValidityRule, ...]:
    return (
        ValidityRule("knudsen", 0.0, kn_max, slip_text),
        ValidityRule(
            "reynolds",
            0.0,
            1.0,
            "film inertia not negligible (modified Reynolds number at the recess edge > 1): "
            "entrance losses lower p_r and the lift (cushion.md B4)",
        ),
        ValidityRule(
            "exit_mach",
            0.0,
            0.5,
            "high exit Mach number: the viscous film model matches CFD within 1-2 % only "
            "below ~0.5 (cushion.md B4)",
        ),
        ValidityRule(
            "exit_choked",
            0.0,
            0.5,
            "film exit choked: the crude choked-exit closure is active; inertia and entrance "
            "losses dominate and the viscous model is outside its validity",
        ),
        ValidityRule(
            "entrance_mach",
            0.0,
            0.3,
            "compressible entrance flow at the recess edge: pressure drop not in the model",
        ),
        ValidityRule(
            "gap_ratio", 0.0, 0.01, "gap not << land width R - r0: thin-film assumption fails"
        ),
    )


_FILM_RULES_SLIP = _film_rules(
    0.1, "Knudsen number > 0.1: first-order slip is inaccurate (transition regime)"
)
_FILM_RULES_NOSLIP = _film_rules(
    0.01, "Knudsen number > 0.01 with slip=False: rarefaction matters, enable slip"
)
