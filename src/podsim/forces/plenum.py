"""The source paper's plenum cushion (MODEL.md §3a; cushion.md A1'). Conventions: see
:mod:`podsim.forces.cushion`."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from podsim.core import checks
from podsim.core.constants import GAMMA_AIR, R_AIR
from podsim.core.errors import SolverError
from podsim.forces.cushion_state import (
    _X_CRIT,
    ComplexArray,
    CushionState,
    FloatArray,
    PadDynamics,
    ValidityRule,
    _inputs,
    complex_s,
)
from podsim.forces.gas import Ambient, _orifice
from podsim.forces.roots import solve_decreasing

#: Newton steps on both mass balances before the nested bracketed solve takes over (from the
#: series estimate it needs 5-8 on the documented range).
NEWTON_STEPS = 30
#: Largest relative mismatch of the three flows accepted from the nested solve. Round-off
#: alone gives up to ~1e-7 where one restriction takes a drop of ~1e-9 p_s (a wide-open slot:
#: the square-root law amplifies the pressures' round-off); an early stop gives percents.
BALANCE_TOL = 1e-5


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
    mass balance ``mdot_in(p_b) = mdot_l(p_b, p_c) = mdot_e(p_c, h)`` fixes p_b and p_c (Newton
    on both at once from the incompressible series estimate; where it does not converge, nested
    bracketed Newton: p_b in [p_c, p_s] for given p_c, then p_c in [p_a, p_s]; both residuals
    are monotone, so the roots are unique).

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
    :meth:`dynamic_stiffness` gives the full first-order-in-amplitude response and
    :meth:`state_space` a realisation of it with the two pressures as states.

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
            checks.number(f"{owner}.{name}", getattr(self, name), "m", above=0.0)
        checks.number(f"{owner}.cavity_depth", self.cavity_depth, "m", at_least=0.0)
        checks.require(self.plate_radius <= self.body_radius, f"{owner}.plate_radius",
                       self.plate_radius, f"must be <= body_radius ({self.body_radius} m)")
        for name in ("inlet_discharge", "lateral_discharge", "edge_discharge"):
            checks.array(f"{owner}.{name}", getattr(self, name), above=0.0, at_most=1.0)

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
    def _conductances(self, h: FloatArray, ambient: Ambient
                      ) -> tuple[float, float, FloatArray]:
        """C A / sqrt(R T) of the inlet, the lateral slot and the edge leak (area L h)."""
        srt = math.sqrt(R_AIR * ambient.temperature)
        return (self.inlet_discharge * self.inlet_area / srt,
                self.lateral_discharge * self.lateral_area / srt,
                self.edge_discharge * self.perimeter * h / srt)

    def _start(self, ps: FloatArray, h: FloatArray, ambient: Ambient
               ) -> tuple[FloatArray, FloatArray]:
        """The incompressible series estimate of (p_b, p_c): each restriction takes a share of
        p_s - p_a proportional to 1 / conductance^2."""
        pa = ambient.pressure
        g_in, g_l, g_e = self._conductances(h, ambient)
        beta2 = (g_e / g_in) ** 2 + (g_e / g_l) ** 2
        pc0 = pa + (ps - pa) / (1.0 + beta2)
        pb0 = pc0 + (ps - pa) * (g_e / g_l) ** 2 / (1.0 + beta2)
        return pb0, pc0

    def _newton(self, ps: FloatArray, h: FloatArray, ambient: Ambient
                ) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
        """Both mass balances at once: Newton on (p_b, p_c) with the analytic 2 x 2 Jacobian G.

        det G = d1 d2 - d1 ue + u2 ue > 0 for the monotone restrictions (d1, d2 <= 0 < u2,
        ue), so every step exists; a step that would leave p_a < p_c < p_b < p_s is halved
        until it does not. Converged where the step is below 1e-13 (p_s - p_a); the
        quadratic convergence leaves the last step's error at round-off (floored at 8 ulp of
        p_s). Returns (p_b, p_c,
        converged) per element; the nested solve takes the elements that did not converge.
        """
        pa = ambient.pressure
        g_in, g_l, g_e = self._conductances(h, ambient)
        gam = GAMMA_AIR
        pb, pc = self._start(ps, h, ambient)
        # Floored at a few ulp of p_s: near-equal pressures (a wide-open slot, p_s -> p_a at a
        # high tube pressure) cannot be resolved below their round-off.
        tol = np.maximum(1e-13 * (ps - pa), 8.0 * np.finfo(np.float64).eps * ps)
        done = np.zeros(ps.shape, dtype=bool)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            for _ in range(NEWTON_STEPS):
                m1, _, d1 = _orifice(g_in, ps, pb, gam)
                m2, u2, d2 = _orifice(g_l, pb, pc, gam)
                me, ue, _ = _orifice(g_e, pc, pa, gam)
                n0, n1 = m1 - m2, m2 - me
                j00, j01, j10, j11 = d1 - u2, -d2, u2, d2 - ue
                det = j00 * j11 - j01 * j10
                db = -(j11 * n0 - j01 * n1) / det
                dc = -(j00 * n1 - j10 * n0) / det
                good = np.isfinite(db) & np.isfinite(dc)
                small = good & (np.abs(db) <= tol) & (np.abs(dc) <= tol)
                db = np.where(good & ~done, db, 0.0)
                dc = np.where(good & ~done, dc, 0.0)
                for _ in range(60):  # halve the steps that leave the ordering
                    nb, nc = pb + db, pc + dc
                    out = ~((pa < nc) & (nc < nb) & (nb < ps))
                    if not np.any(out):
                        break
                    db = np.where(out, 0.5 * db, db)
                    dc = np.where(out, 0.5 * dc, dc)
                else:
                    nb, nc = np.where(out, pb, nb), np.where(out, pc, nc)
                pb, pc = nb, nc
                done |= small
                if np.all(done):
                    break
        return pb, pc, done

    def _nested(self, ps: FloatArray, h: FloatArray, ambient: Ambient
                ) -> tuple[FloatArray, FloatArray]:
        """The mass balances as two nested bracketed Newton solves (p_b in [p_c, p_s] for
        given p_c, then p_c in [p_a, p_s]): slower than :meth:`_newton`, but bracketed, so
        it converges wherever the balances have their (unique) root."""
        pa = ambient.pressure
        g_in, g_l, g_e = self._conductances(h, ambient)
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

        _, pc0 = self._start(ps, h, ambient)
        pc = solve_decreasing(outer, np.full_like(ps, pa), ps, pc0, what="cavity pressure p_c")
        return inner(pc), pc

    def _check_balance(self, ps: FloatArray, h: FloatArray, pb: FloatArray, pc: FloatArray,
                       ambient: Ambient) -> None:
        """Refuse a nested solution whose flows do not balance: its stopping rule (a Newton
        step below the tolerance) can stop early where the slot's slopes are steep."""
        g_in, g_l, g_e = self._conductances(h, ambient)
        m1, _, _ = _orifice(g_in, ps, pb, GAMMA_AIR)
        m2, _, _ = _orifice(g_l, pb, pc, GAMMA_AIR)
        me, _, _ = _orifice(g_e, pc, ambient.pressure, GAMMA_AIR)
        with np.errstate(divide="ignore", invalid="ignore"):
            err = np.maximum(np.abs(m1 - m2), np.abs(m2 - me)) / m1
        bad = ~(err <= BALANCE_TOL)
        if np.any(bad):
            i = int(np.argmax(bad))
            raise SolverError(f"plenum cushion: the mass balance did not converge at p_s = "
                              f"{ps[i]:g} Pa, h = {h[i]:g} m (flows differ by {err[i]:.2g} of "
                              f"the inlet flow)")

    def _solve(self, ps: FloatArray, h: FloatArray, ambient: Ambient) -> _PlenumSolution:
        pa = ambient.pressure
        g_in, g_l, g_e = self._conductances(h, ambient)
        gam = GAMMA_AIR
        new_b, new_c, converged = self._newton(ps, h, ambient)
        pb: FloatArray = np.array(new_b, dtype=np.float64).reshape(-1)
        pc: FloatArray = np.array(new_c, dtype=np.float64).reshape(-1)
        ok = np.asarray(converged, dtype=bool).reshape(-1)
        if not np.all(ok):
            rest = np.logical_not(ok)
            pb[rest], pc[rest] = self._nested(ps.reshape(-1)[rest], h.reshape(-1)[rest], ambient)
            self._check_balance(ps.reshape(-1)[rest], h.reshape(-1)[rest], pb[rest], pc[rest],
                                ambient)
        pb, pc = pb.reshape(ps.shape), pc.reshape(ps.shape)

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
        s_arr = complex_s(s)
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

    def state_space(self, p_supply: float, gap: float, ambient: Ambient) -> PadDynamics:
        """The exact realisation of :meth:`dynamic_stiffness` with two pressure states.

        The linearised volume dynamics ``E x' = G x + g_h dh - w dh'`` (x = [dp_b, dp_c], see
        the class docstring) have the gap *rate* as an input. The shifted state
        ``y = x + E^-1 w dh`` (body pressure change, and the cavity pressure change plus
        ``p_c dh / (cavity_depth + h)``, the isothermal compression the plate's motion
        would give alone) removes it::

            y'  = E^-1 G y + E^-1 (g_h - G E^-1 w) dh
            dF  = a . x = a . y - (a . E^-1 w) dh

        so in the form of :class:`~podsim.forces.cushion_state.PadDynamics`
        (``dF = -(C y + D dh + c dh')``): ``A = E^-1 G``, ``B = E^-1 (g_h - G E^-1 w)``,
        ``C = -a``, ``D = a . E^-1 w = A_p p_c / (cavity_depth + h)`` (the frozen-flow,
        isothermal stiffness of the trapped cavity, ``K(inf)``), ``c = 0``. Substituting
        ``(sI - E^-1 G)^-1 E^-1 = (sE - G)^-1`` gives back
        ``K(s) = -a . (sE - G)^-1 (g_h - w s)`` exactly.

        Parameters
        ----------
        p_supply : float
            Supply pressure p_s [Pa], absolute, > ambient pressure.
        gap : float
            Air gap h [m], > 0.
        ambient : Ambient
            Tube state (p_a, T).

        Returns
        -------
        PadDynamics
            States ``("body_pressure", "cavity_pressure")`` [Pa].

        Raises
        ------
        ArgumentError
            When p_supply or gap is not a scalar in its range.
        """
        ps, h = _inputs(p_supply, gap, ambient)
        checks.require(ps.size == 1, "p_supply, gap", ps.shape, "must be scalars")
        return self.state_spaces(ps.reshape(1), h.reshape(1), ambient)[0]

    def state_spaces(self, p_supply: ArrayLike, gap: ArrayLike, ambient: Ambient
                     ) -> list[PadDynamics]:
        """:meth:`state_space` at many operating points, with one vectorised mass-balance
        solve (a view's cushions share one law at different gaps).

        Parameters
        ----------
        p_supply : array_like
            Supply pressures p_s [Pa], absolute, > ambient pressure.
        gap : array_like
            Air gaps h [m], > 0 (broadcast with ``p_supply``).
        ambient : Ambient
            Tube state (p_a, T).

        Returns
        -------
        list of PadDynamics
            One per point of the broadcast inputs, flattened in C order.
        """
        ps, h = _inputs(p_supply, gap, ambient)
        sol = self._solve(ps.reshape(-1), h.reshape(-1), ambient)
        e_all, w_all, a = self._matrices(sol, ambient)
        out = []
        for e, w, g, g_h in zip(e_all, w_all, sol.jac, sol.g_h, strict=True):
            ew = w / e
            out.append(PadDynamics(
                A=g / e[:, None],
                B=(g_h - g @ ew) / e,
                C=-a,
                D=float(a @ ew),
                c=0.0,
                labels=("body_pressure", "cavity_pressure"),
            ))
        return out

    def trim_pressures(self, p_supply: ArrayLike, gap: ArrayLike, ambient: Ambient
                       ) -> tuple[FloatArray, FloatArray]:
        """The steady body and cavity pressures (p_b, p_c) [Pa] at (p_supply, gap): the rest
        point of :meth:`pressure_rates`.

        Parameters
        ----------
        p_supply : array_like
            Supply pressure p_s [Pa], absolute, > ambient pressure.
        gap : array_like
            Air gap h [m], > 0 (broadcast with ``p_supply``).
        ambient : Ambient
            Tube state (p_a, T).

        Returns
        -------
        (p_b, p_c) : tuple of ndarray
        """
        ps, h = _inputs(p_supply, gap, ambient)
        sol = self._solve(ps, h, ambient)
        return sol.pb, sol.pc

    def pressure_rates(self, p_supply: ArrayLike, p_body: ArrayLike, p_cavity: ArrayLike,
                       gap: ArrayLike, gap_rate: ArrayLike, ambient: Ambient
                       ) -> tuple[FloatArray, FloatArray]:
        """dp_b/dt and dp_c/dt [Pa/s] of the lumped volumes, nonlinear (the class docstring's
        ``(V_i/(R T)) dp_i/dt = N_i - (p_i/(R T)) dV_i/dt``, not linearised)::

            (V_b / R T) dp_b/dt = m_in(p_s, p_b) - m_l(p_b, p_c)
            (V_c / R T) dp_c/dt = m_l(p_b, p_c) - m_e(p_c, h) - (p_c / R T) A_p dh/dt

        with V_c = A_p (cavity_depth + h). The inlet and the lateral slot pass flow both ways
        (a gap closing fast can push the cavity above the body pressure): each is the
        orifice law from the higher to the lower pressure, with the sign of the difference.
        The edge leak is the orifice law from p_c to p_a through L h; at h <= 0 (the pad
        face on the guideway, only with skids) it is shut and V_c is that of the cavity.
        Linearised at :meth:`trim_pressures` this is ``E x' = G x + g_h dh - w dh'``, the
        system behind :meth:`dynamic_stiffness` (a test checks it by finite differences).
        No checks (the time solver's inner loop); broadcast over all arguments.

        Parameters
        ----------
        p_supply, p_body, p_cavity : array_like
            Supply, body and cavity pressures [Pa], absolute, > 0.
        gap, gap_rate : array_like
            Air gap h [m] and its rate dh/dt [m/s].
        ambient : Ambient
            Tube state (p_a, T).

        Returns
        -------
        (dp_b/dt, dp_c/dt) : tuple of ndarray [Pa/s]
        """
        rt = R_AIR * ambient.temperature
        _, pc, h, rate, open_, forward, m, _, _ = self._flows(p_supply, p_body, p_cavity, gap,
                                                              gap_rate, ambient)
        m = np.where(forward, m, -m)
        m_in, m_l, m_e = m[0], m[1], np.maximum(m[2], 0.0)
        v_c = self.plate_area * (self.cavity_depth + h)
        dpb = rt * (m_in - m_l) / self.body_volume
        dpc = (rt * (m_l - m_e) - pc * self.plate_area * np.where(open_, rate, 0.0)) / v_c
        return np.asarray(dpb, dtype=np.float64), np.asarray(dpc, dtype=np.float64)

    def _flows(self, p_supply: ArrayLike, p_body: ArrayLike, p_cavity: ArrayLike,
               gap: ArrayLike, gap_rate: ArrayLike, ambient: Ambient) -> tuple[Any, ...]:
        """The three restrictions in one evaluation of the orifice law (the solver's inner
        loop): inlet p_s -> p_b and slot p_b -> p_c, each from its higher pressure, and the
        edge p_c -> p_a through L max(h, 0). (p_b, p_c, max(h, 0), h', h > 0, forward,
        unsigned flows, d/d p_up, d/d p_down), the last four stacked over the three."""
        srt = math.sqrt(R_AIR * ambient.temperature)
        ps, pb, pc, gap, rate = np.broadcast_arrays(
            *(np.asarray(a, dtype=np.float64) for a in (p_supply, p_body, p_cavity, gap,
                                                         gap_rate)))
        open_ = gap > 0.0
        h = np.maximum(gap, 0.0)
        first = np.stack([ps, pb, pc])
        second = np.stack([pb, pc, np.full_like(pc, ambient.pressure)])
        forward = first >= second
        up, down = np.where(forward, first, second), np.where(forward, second, first)
        cond = np.stack([np.full_like(h, self.inlet_discharge * self.inlet_area / srt),
                         np.full_like(h, self.lateral_discharge * self.lateral_area / srt),
                         self.edge_discharge * self.perimeter * h / srt])
        m, d_up, d_down = _orifice(cond, up, down, GAMMA_AIR)
        return pb, pc, h, rate, open_, forward, m, d_up, d_down

    def pressure_jacobian(self, p_supply: ArrayLike, p_body: ArrayLike, p_cavity: ArrayLike,
                          gap: ArrayLike, gap_rate: ArrayLike, ambient: Ambient
                          ) -> tuple[FloatArray, ...]:
        """The derivatives of :meth:`pressure_rates` at a state: (d pb'/d pb, d pb'/d pc,
        d pc'/d pb, d pc'/d pc, d pc'/d h, d pc'/d h') [SI], from the orifice law's own slopes
        (an infinite slope, where an orifice's two pressures are equal, is taken as zero: the
        stiff solver needs only an approximate Jacobian). No checks; broadcast."""
        rt = R_AIR * ambient.temperature
        _, pc, h, rate, open_, forward, m, d_up, d_down = self._flows(
            p_supply, p_body, p_cavity, gap, gap_rate, ambient)
        d_up = np.where(np.isfinite(d_up), d_up, 0.0)
        d_down = np.where(np.isfinite(d_down), d_down, 0.0)
        # slope of the signed flow in its first and second pressure, either direction
        d_first = np.where(forward, d_up, -d_down)
        d_second = np.where(forward, d_down, -d_up)
        v_c = self.plate_area * (self.cavity_depth + h)
        m_l, m_e = np.where(forward[1], m[1], -m[1]), np.maximum(m[2], 0.0)
        dpc = (rt * (m_l - m_e) - pc * self.plate_area * np.where(open_, rate, 0.0)) / v_c
        with np.errstate(divide="ignore", invalid="ignore"):
            dme_dh = np.where(open_ & (h > 0.0), m_e / h, 0.0)
        a_bb = rt * (d_second[0] - d_first[1]) / self.body_volume
        a_bc = -rt * d_second[1] / self.body_volume
        a_cb = rt * d_first[1] / v_c
        a_cc = (rt * (d_second[1] - d_first[2])
                - self.plate_area * np.where(open_, rate, 0.0)) / v_c
        a_ch = np.where(open_, (-rt * dme_dh - dpc * self.plate_area) / v_c, 0.0)
        a_cr = np.where(open_, -pc * self.plate_area / v_c, 0.0)
        return a_bb, a_bc, a_cb, a_cc, a_ch, a_cr

    def lift_at(self, p_body: ArrayLike, p_cavity: ArrayLike, ambient: Ambient) -> FloatArray:
        """The lift [N] of given body and cavity pressures,
        ``F = (p_b - p_a)(A_b - A_p) + (p_c - p_a) A_p`` (the class docstring). No checks."""
        a_b, a_c = self._areas()
        return np.asarray(a_b * (np.asarray(p_body) - ambient.pressure)
                          + a_c * (np.asarray(p_cavity) - ambient.pressure), dtype=np.float64)

    def max_lift(self, p_supply: ArrayLike, ambient: Ambient) -> FloatArray:
        """Supremum of the lift over the gap [N]: ``(p_s - p_a) A_b`` (the limit h -> 0+).

        As h -> 0 the edge conductance vanishes, so p_b, p_c -> p_s; the lift decreases
        monotonically with h because both pressures do. Used to reject designs that cannot
        levitate at a given supply pressure.
        """
        ps = checks.array("p_supply", p_supply, "Pa", above=ambient.pressure,
                          what="the ambient pressure")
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
