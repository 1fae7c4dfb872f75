"""Static states of a design's elements at a rigid-body displacement (MODEL.md §6).

Shared by the equilibrium, the sizing report and the feasibility checks: every cushion's
force-law state at its displaced gap (each pad type evaluated in one vectorised call) and each
magnet array's balance on its link.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from podsim.assembly.elements import Elements, MagnetElement
from podsim.core.constants import G0
from podsim.core.errors import SolverError
from podsim.forces import inductrack
from podsim.forces.cushion import CushionState
from podsim.forces.inductrack import EDSState
from podsim.forces.roots import solve_decreasing_scalar

MIN_GAP = 1e-7  # [m] a gap below this is a touchdown


def array_static(el: MagnetElement, dz: float, speed: float) -> tuple[float, EDSState]:
    """Link deflection e [m] (+ = array pushed up towards the body) and the array's EDS state.

    Solves g(e) = F(gap0 + dz + e) - m g0 - k_l e = 0, whose left side falls monotonically in
    e, by the bracketed safeguarded Newton of
    :func:`podsim.forces.roots.solve_decreasing_scalar`
    with the exact slope g'(e) = -2 k F - k_l (F ~ exp(-2 k y), MODEL.md §4).
    """
    k2 = 2.0 * 2.0 * np.pi / el.array.wavelength

    def lift(gap: float) -> float:
        return float(inductrack.lift(el.array, el.circuit, el.length, gap, speed))

    def g(e: float) -> tuple[float, float]:
        f = lift(el.ref_gap + dz + e)
        return f - el.mass * G0 - el.link_stiffness * e, -k2 * f - el.link_stiffness

    lo = MIN_GAP - (el.ref_gap + dz)
    if g(lo)[0] <= 0:
        raise SolverError(f"magnet array '{el.name}' touches the track (dz = {dz:.4g} m)")
    hi = (lift(el.ref_gap + dz + lo) - el.mass * G0) / el.link_stiffness + 1e-9
    # Start from the unloaded link (e = 0): g is smooth and convex, Newton needs a few steps.
    e = solve_decreasing_scalar(g, lo, hi, 0.0, rtol=1e-14,
                                what=f"link deflection of '{el.name}'")
    gap = el.ref_gap + dz + e
    return e, inductrack.evaluate(el.array, el.circuit, el.length, gap, speed)


def cushion_gaps(parts: Elements, q: np.ndarray) -> np.ndarray:
    gaps = np.array([c.ref_gap + parts.row(c.x, c.y) @ q for c in parts.cushions])
    if np.any(gaps <= MIN_GAP):
        i = int(np.argmin(gaps))
        raise SolverError(f"cushion '{parts.cushions[i].name}' touches the guideway")
    return gaps


def by_pad(parts: Elements) -> dict[str, list[int]]:
    groups: dict[str, list[int]] = {}
    for i, c in enumerate(parts.cushions):
        groups.setdefault(c.pad, []).append(i)
    return groups


def cushion_states(parts: Elements, q: np.ndarray) -> list[tuple[float, CushionState]]:
    """Gap and state of every cushion, each pad type evaluated in one vectorised call."""
    gaps = cushion_gaps(parts, q)
    out: list[tuple[float, CushionState] | None] = [None] * len(gaps)
    for idx in by_pad(parts).values():
        c0 = parts.cushions[idx[0]]
        state = c0.model.evaluate(c0.supply_pressure, gaps[idx], parts.ambient)
        for j, i in enumerate(idx):
            out[i] = (float(gaps[i]), _pick(state, j))
    return [o for o in out if o is not None]


def cushion_warnings(parts: Elements, q: np.ndarray) -> list[str]:
    """Validity warnings of the cushion models at displacement q, one line per rule and pad."""
    gaps = cushion_gaps(parts, q)
    warnings = []
    for pad, idx in by_pad(parts).items():
        c0 = parts.cushions[idx[0]]
        state = c0.model.evaluate(c0.supply_pressure, gaps[idx], parts.ambient)
        warnings += [f"pad '{pad}': {w}" for w in state.validity()]
    return warnings


def _pick(state: CushionState, j: int) -> CushionState:
    """Entry ``j`` of a vectorised state (every array field sliced, dicts entry-wise)."""

    def at(a: Any) -> Any:
        if isinstance(a, dict):
            return {k: at(v) for k, v in a.items()}
        if isinstance(a, np.ndarray | float | int | np.generic):
            arr = np.asarray(a).reshape(-1)
            return arr[j] if arr.size > 1 else arr[0]
        return a

    values = {f.name: at(getattr(state, f.name)) for f in dataclasses.fields(state)}
    return dataclasses.replace(state, **values)
