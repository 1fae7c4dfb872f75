"""The pressure states of plenum cushions in the nonlinear model.

A plenum cushion's lift follows its two pressures, which follow the gap through the lumped
volume dynamics (:meth:`podsim.forces.plenum.PlenumCushion.pressure_rates`, nonlinear):

    (V_b / R T) p_b' = m_in(p_s, p_b) - m_l(p_b, p_c)
    (V_c / R T) p_c' = m_l(p_b, p_c) - m_e(p_c, h) - (p_c / R T) A_p h'
    F = (p_b - p_a)(A_b - A_p) + (p_c - p_a) A_p

so the nonlinear model carries the cushion's own dynamics (its stiffness and damping at every
frequency, pneumatic hammer included) and not only its static law F(h) with the low-frequency
damping c(0), which holds only for omega tau << 1. A pad on a mount rings at ~50-100 Hz, where
omega tau ~ 10: there the quasi-static form is not just inaccurate but wrong in sign (c(0) < 0
for a restrictive inlet, while the pressure states damp the pad).

States: per cushion, ``y = (p_b - p_b0, p_c - p_c0) / p_s`` (dimensionless, 0 at the trim, of
order 0.01-0.1 like the displacements in mm, so that one absolute tolerance fits all states),
in the order of the cushions. Linearised at the trim these states give exactly the dynamic
stiffness K(s) of the linear views (:meth:`~podsim.forces.plenum.PlenumCushion.state_space`
realises the same K(s) in shifted coordinates; a test compares the two).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from podsim.assembly.elements import CushionElement
from podsim.core.constants import GAMMA_AIR, R_AIR
from podsim.forces.gas import Ambient, critical_pressure_ratio
from podsim.forces.plenum import PlenumCushion


@dataclass(frozen=True)
class CushionPressures:
    """Pressure states of the plenum cushions of a nonlinear model (see the module docstring).

    Attributes
    ----------
    columns : indices of the cushions into the linear view's elements, one per cushion.
    names : the cushions' names.
    laws : each cushion's plenum law.
    supply : each cushion's supply pressure p_s [Pa].
    p0 : the trim pressures (p_b0, p_c0) of each cushion [Pa], shape (k, 2).
    ambient : the tube state.
    """

    columns: np.ndarray
    names: tuple[str, ...]
    laws: tuple[PlenumCushion, ...]
    supply: np.ndarray
    p0: np.ndarray
    ambient: Ambient

    @classmethod
    def of(cls, cushions: list[tuple[int, CushionElement]], gaps: np.ndarray,
           ambient: Ambient) -> CushionPressures | None:
        """The states of the plenum cushions among ``cushions`` ((element index, element)
        pairs) at their trim ``gaps`` [m]; None when none is a plenum."""
        pick = [(k, i, c) for k, (i, c) in enumerate(cushions)
                if isinstance(c.model, PlenumCushion)]
        if not pick:
            return None
        laws = tuple(c.model for _, _, c in pick if isinstance(c.model, PlenumCushion))
        supply = np.array([c.supply_pressure for _, _, c in pick], dtype=float)
        p0 = np.array([np.ravel(law.trim_pressures(ps, gaps[k], ambient))
                       for (k, _, _), law, ps in zip(pick, laws, supply, strict=True)])
        return cls(np.array([i for _, i, _ in pick]), tuple(c.name for _, _, c in pick),
                   laws, supply, p0, ambient)

    @property
    def size(self) -> int:
        return 2 * len(self.names)

    @property
    def labels(self) -> tuple[str, ...]:
        return tuple(f"{n} {which} pressure" for n in self.names for which in ("body", "cavity"))

    def pressures(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(p_b, p_c) [Pa] of states ``y`` (rows: instants), each (instants, cushions)."""
        y3 = np.atleast_2d(y).reshape(-1, len(self.names), 2)
        p = self.p0[None] + y3 * self.supply[None, :, None]
        return p[..., 0], p[..., 1]

    @cached_property
    def groups(self) -> list[tuple[PlenumCushion, np.ndarray]]:
        """The cushions by law (one evaluation per law, not per cushion): (law, indices)."""
        found: dict[int, tuple[PlenumCushion, list[int]]] = {}
        for k, law in enumerate(self.laws):
            found.setdefault(id(law), (law, []))[1].append(k)
        return [(law, np.array(idx)) for law, idx in found.values()]

    def lift(self, y: np.ndarray) -> np.ndarray:
        """Lift of every cushion [N] (instants, cushions)."""
        pb, pc = self.pressures(y)
        out = np.empty_like(pb)
        for law, idx in self.groups:
            out[:, idx] = law.lift_at(pb[:, idx], pc[:, idx], self.ambient)
        return out

    def rates(self, y: np.ndarray, gap: np.ndarray, gap_rate: np.ndarray) -> np.ndarray:
        """y' (instants, 2 k) at states ``y``, gaps [m] and gap rates [m/s] (instants, k)."""
        pb, pc = self.pressures(y)
        gap, gap_rate = np.atleast_2d(gap), np.atleast_2d(gap_rate)
        out = np.empty((pb.shape[0], len(self.names), 2))
        for law, idx in self.groups:
            ps = self.supply[idx]
            dpb, dpc = law.pressure_rates(ps, pb[:, idx], pc[:, idx], gap[:, idx],
                                          gap_rate[:, idx], self.ambient)
            out[:, idx, 0] = dpb / ps
            out[:, idx, 1] = dpc / ps
        return out.reshape(pb.shape[0], -1)

    @cached_property
    def lift_slope(self) -> np.ndarray:
        """dF/dy (k x 2k): the lift is linear in the pressures, F = (p_b - p_a)(A_b - A_p)
        + (p_c - p_a) A_p with p = p0 + y p_s."""
        k = len(self.names)
        out = np.zeros((k, 2 * k))
        for j, law in enumerate(self.laws):
            out[j, 2 * j] = (law.footprint_area - law.plate_area) * self.supply[j]
            out[j, 2 * j + 1] = law.plate_area * self.supply[j]
        return out

    @cached_property
    def kernel(self) -> PressureRates:
        """The rates of one state with every constant of every cushion as an array
        (:class:`PressureRates`: the time solver's inner loop)."""
        return PressureRates.of(self)

    def state_jacobian(self, y: np.ndarray, gap: np.ndarray, gap_rate: np.ndarray
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(dy'/dy (2k x 2k, block diagonal), dy'/dh (2k x k), dy'/dh' (2k x k)) at one state
        (``y`` 1-D, gaps and rates (k,)), from the law's own slopes
        (:meth:`~podsim.forces.plenum.PlenumCushion.pressure_jacobian`)."""
        pb, pc = self.pressures(y)
        k = len(self.names)
        a_yy, a_yh, a_yr = np.zeros((2 * k, 2 * k)), np.zeros((2 * k, k)), np.zeros((2 * k, k))
        for law, idx in self.groups:
            bb, bc, cb, cc, ch, cr = law.pressure_jacobian(
                self.supply[idx], pb[0, idx], pc[0, idx], gap[idx], gap_rate[idx], self.ambient)
            b, c = 2 * idx, 2 * idx + 1
            # y = dp / p_s per cushion: the p_s scale cancels within a cushion's block
            a_yy[b, b], a_yy[b, c], a_yy[c, b], a_yy[c, c] = bb, bc, cb, cc
            a_yh[c, idx] = ch / self.supply[idx]
            a_yr[c, idx] = cr / self.supply[idx]
        return a_yy, a_yh, a_yr

    def rest(self, gap: np.ndarray) -> np.ndarray:
        """The steady states y at gaps ``gap`` [m] (instants, k); a gap at or below zero is
        held at the smallest one the law solves (1e-7 m: the pad face on the guideway)."""
        gap2 = np.maximum(np.atleast_2d(gap), 1e-7)
        out = np.empty((gap2.shape[0], len(self.names), 2))
        for k, law in enumerate(self.laws):
            pb, pc = law.trim_pressures(self.supply[k], gap2[:, k], self.ambient)
            out[:, k, 0] = (pb - self.p0[k, 0]) / self.supply[k]
            out[:, k, 1] = (pc - self.p0[k, 1]) / self.supply[k]
        return out.reshape(gap2.shape[0], -1)


#: psi(x)^2 = PSI2 x^(2/gamma) (1 - x^((gamma - 1)/gamma)) (:func:`podsim.forces.gas.flow_function`)
_PSI2 = 2.0 * GAMMA_AIR / (GAMMA_AIR - 1.0)
#: The choking pressure ratio x* (psi is held at psi(x*) below it)
_CRITICAL = critical_pressure_ratio(GAMMA_AIR)


@dataclass(frozen=True)
class PressureRates:
    """y' of the pressure states at one state, all cushions in one pass, and its Jacobian.

    The same lumped-volume rates as :meth:`PlenumCushion.pressure_rates` (two-way inlet and
    slot, the edge leak shut at h <= 0) and the same slopes as
    :meth:`PlenumCushion.pressure_jacobian`, with each cushion's conductances, volumes and
    areas as arrays, so that one call is a fixed number of NumPy operations on the 3 k
    restrictions whatever the laws (a test compares both with the law on random states).
    Per restriction from pressure p_1 to p_2: ``m = sign(p_1 - p_2) K p_up psi(p_down /
    p_up)``, psi the isentropic flow function held at its choked value below the critical
    ratio; in the states y = dp / p_s::

        y_b' = (R T / V_b p_s) (m_in - m_l)
        y_c' = [(R T / A_p p_s) (m_l - m_e) - (p_c / p_s) h'] / (d_c + h)
    """

    supply: np.ndarray  # p_s (k,)
    p0: np.ndarray  # trim (p_b0, p_c0) (k, 2)
    ambient: np.ndarray  # p_a, one per cushion
    conductance: np.ndarray  # (3 k,): inlet and slot C A / sqrt(R T), edge C L / sqrt(R T)
    body: np.ndarray  # R T / (V_b p_s)
    cavity: np.ndarray  # R T / (A_p p_s)
    plate: np.ndarray  # A_p
    depth: np.ndarray  # cavity depth d_c
    rt: float  # R T

    @classmethod
    def of(cls, states: CushionPressures) -> PressureRates:
        """The arrays of ``states``' cushions."""
        amb = states.ambient
        srt = math.sqrt(R_AIR * amb.temperature)
        rt = R_AIR * amb.temperature
        laws = states.laws
        ps = np.asarray(states.supply, dtype=float)
        cond = np.concatenate([[law.inlet_discharge * law.inlet_area / srt for law in laws],
                               [law.lateral_discharge * law.lateral_area / srt for law in laws],
                               [law.edge_discharge * law.perimeter / srt for law in laws]])
        plate = np.array([law.plate_area for law in laws])
        return cls(ps, np.asarray(states.p0, dtype=float), np.full(ps.size, amb.pressure), cond,
                   rt / (np.array([law.body_volume for law in laws]) * ps), rt / (plate * ps),
                   plate, np.array([law.cavity_depth for law in laws]), rt)

    def _flows(self, y: np.ndarray, gap: np.ndarray, slopes: bool) -> tuple[Any, ...]:
        """(p_b, p_c, signed flows (3 k; the edge per metre of gap), h = max(gap, 0), and
        with ``slopes`` the signed flows' slopes in their first and second pressure)."""
        ps = self.supply
        pb = self.p0[:, 0] + y[0::2] * ps
        pc = self.p0[:, 1] + y[1::2] * ps
        first = np.concatenate((ps, pb, pc))
        second = np.concatenate((pb, pc, self.ambient))
        up = np.maximum(first, second)
        ratio = np.minimum(first, second) / up
        lnx = np.log(np.maximum(ratio, _CRITICAL))
        lead = np.exp((2.0 / GAMMA_AIR) * lnx)
        psi = np.sqrt(np.maximum(lead * np.expm1(((GAMMA_AIR - 1.0) / GAMMA_AIR) * lnx)
                                 * -_PSI2, 0.0))
        forward = first >= second
        flow = np.where(forward, up * psi, -up * psi) * self.conductance
        h = np.maximum(gap, 0.0)
        if not slopes:
            return pb, pc, flow, h
        with np.errstate(divide="ignore", invalid="ignore"):
            x1g = np.exp(lnx / GAMMA_AIR)
            num = x1g * (2.0 * x1g / np.maximum(ratio, _CRITICAL) - (GAMMA_AIR + 1.0)) \
                / (GAMMA_AIR - 1.0)
            dpsi = np.where(ratio < _CRITICAL, 0.0, np.where(psi > 0.0, num / psi, -np.inf))
            d_up = self.conductance * (psi - ratio * dpsi)
            d_down = self.conductance * dpsi
        d_up = np.where(np.isfinite(d_up), d_up, 0.0)
        d_down = np.where(np.isfinite(d_down), d_down, 0.0)
        return (pb, pc, flow, h, np.where(forward, d_up, -d_down),
                np.where(forward, d_down, -d_up))

    def __call__(self, y: np.ndarray, gap: np.ndarray, gap_rate: np.ndarray) -> np.ndarray:
        """y' (2 k,) at states ``y`` (2 k,), gaps [m] and gap rates [m/s] (k,)."""
        k = self.supply.size
        _, _, flow, h = self._flows(y, gap, False)
        m_l = flow[k:2 * k]
        out = np.empty(2 * k)
        out[0::2] = self.body * (flow[:k] - m_l)
        out[1::2] = (self.cavity * (m_l - np.maximum(flow[2 * k:] * h, 0.0))
                     - (self.p0[:, 1] / self.supply + y[1::2])
                     * np.where(gap > 0.0, gap_rate, 0.0)) / (self.depth + h)
        return out

    def jacobian(self, y: np.ndarray, gap: np.ndarray, gap_rate: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(dy'/dy as (k, 2, 2) blocks, dy_c'/dh (k,), dy_c'/dh' (k,)) at one state: the
        slopes of :meth:`PlenumCushion.pressure_jacobian` (an infinite slope, where an
        orifice's two pressures are equal, taken as zero), in the scaled states."""
        k = self.supply.size
        ps = self.supply
        _, pc, flow, h, d_first, d_second = self._flows(y, gap, True)
        open_ = gap > 0.0
        rate = np.where(open_, gap_rate, 0.0)
        m_l = flow[k:2 * k]
        m_e = np.maximum(flow[2 * k:] * h, 0.0)
        d_first = d_first.copy()
        d_second = d_second.copy()
        d_first[2 * k:] *= h  # the edge's conductance is per metre of gap
        d_second[2 * k:] *= h
        v_c = self.plate * (self.depth + h)
        dpc = (self.rt * (m_l - m_e) - pc * self.plate * rate) / v_c
        with np.errstate(divide="ignore", invalid="ignore"):
            dme_dh = np.where(open_ & (h > 0.0), m_e / h, 0.0)
        # dp'/dp of the law; y = dp / p_s scales both sides alike, so the block is the same
        blocks = np.empty((k, 2, 2))
        blocks[:, 0, 0] = self.body * ps * (d_second[:k] - d_first[k:2 * k])
        blocks[:, 0, 1] = -self.body * ps * d_second[k:2 * k]
        blocks[:, 1, 0] = self.rt * d_first[k:2 * k] / v_c
        blocks[:, 1, 1] = (self.rt * (d_second[k:2 * k] - d_first[2 * k:])
                           - self.plate * rate) / v_c
        a_ch = np.where(open_, (-self.rt * dme_dh - dpc * self.plate) / v_c, 0.0) / ps
        a_cr = np.where(open_, -pc * self.plate / v_c, 0.0) / ps
        return blocks, a_ch, a_cr
