"""Static equilibrium of the rigid pod with the nonlinear force laws (MODEL.md §6).

Unknowns q = [heave z, pitch theta, roll phi] of the body from its reference position (every
gap at its design value). Each magnet array hangs on its share of the module's vertical link;
its static link deflection e solves  F_eds(gap0 + dz + e) - m_a g0 = k_l e  (so the link passes
F_eds - m_a g0 to the body). Balance of the whole pod about its CG:

    sum_i F_i - m g0 = 0,    -sum_i x_i F_i = 0 (pitch),    sum_i y_i F_i = 0 (roll)

solved by Newton's method with the analytic tangent stiffness K_t = sum_i k_i J_i^T J_i
(k_i the series stiffness of link and EDS for arrays), step-halving to keep every gap positive.
Converged when the force residual is below ``tol`` x weight and the moments below ``tol`` x
weight x body length.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from podsim.assembly.elements import Elements, elements
from podsim.assembly.feasibility import levitation_problems
from podsim.assembly.statics import array_static, cushion_states, cushion_warnings
from podsim.core.constants import ALPHA_AIR_BUDGET, G0
from podsim.core.errors import DesignError, SolverError
from podsim.core.provenance import podsim_version
from podsim.design.io import design_hash
from podsim.design.schema import Design


@dataclass(frozen=True)
class ElementResult:
    """One element at the equilibrium: position from the CG, gap, force and linearisation.

    For a magnet array ``force`` is the EDS lift on the array; its link passes
    ``force - array weight`` (``extra["link_force_N"]``) to the body.
    """

    name: str
    kind: str  # "cushion" | "magnet"
    x: float
    y: float
    gap: float
    force: float  # vertical, + up [N]
    stiffness: float  # -dF/dgap of the element itself [N/m]
    damping: float  # [N s/m]
    extra: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "kind": self.kind,
            "x_m": self.x,
            "y_m": self.y,
            "gap_m": self.gap,
            "force_N": self.force,
            "stiffness_N_per_m": self.stiffness,
            "damping_N_s_per_m": self.damping,
            **self.extra,
        }


@dataclass(frozen=True)
class Equilibrium:
    design: Design
    parts: Elements
    heave: float
    pitch: float
    roll: float
    residual: np.ndarray  # [force N, pitch moment N m, roll moment N m]
    iterations: int
    cushions: list[ElementResult]
    magnets: list[ElementResult]
    warnings: list[str]
    settings: dict[str, float | int] = field(default_factory=dict)

    @property
    def weight(self) -> float:
        return self.parts.mass.mass * G0

    @property
    def elements(self) -> list[ElementResult]:
        return self.cushions + self.magnets

    def to_dict(self) -> dict[str, Any]:
        mp = self.parts.mass
        eds = sum(m.force for m in self.magnets)
        flow = sum(c.extra["mass_flow_kg_s"] for c in self.cushions)
        pads: dict[str, Any] = {}
        for c, el in zip(self.cushions, self.parts.cushions, strict=True):
            entry = pads.setdefault(el.pad, {"supply_pressure_Pa": el.supply_pressure,
                                             "pressures_Pa": {}})
            for key, value in c.extra["pressures_Pa"].items():
                entry["pressures_Pa"].setdefault(key, []).append(value)
        for entry in pads.values():
            entry["pressures_Pa"] = {
                k: {"min": min(v), "max": max(v), "mean": float(np.mean(v))}
                for k, v in entry["pressures_Pa"].items()
            }
        by_module: dict[str, dict[str, float]] = {}
        for mel in self.parts.magnets:
            mod = by_module.setdefault(mel.module, {"array_length_m": mel.length, "mass_kg": 0.0})
            mod["mass_kg"] += mel.mass
        return {
            "podsim_version": podsim_version(),
            "design": {"name": self.design.name, "sha256": design_hash(self.design)},
            "mass_kg": mp.mass,
            "weight_N": self.weight,
            "cg_design_frame_m": {"x": mp.cg[0], "y": mp.cg[1], "z": mp.cg[2]},
            "inertia_kg_m2": {"xx": mp.inertia[0], "yy": mp.inertia[1], "zz": mp.inertia[2]},
            "speed_m_s": self.parts.speed,
            "heave_m": self.heave,
            "pitch_rad": self.pitch,
            "roll_rad": self.roll,
            "residual": {
                "force_N": self.residual[0],
                "pitch_moment_N_m": self.residual[1],
                "roll_moment_N_m": self.residual[2],
                "force_over_weight": abs(self.residual[0]) / self.weight,
            },
            "iterations": self.iterations,
            "settings": dict(self.settings),
            "pads": pads,
            "air_mass_flow_kg_s": flow,
            "air_budget_kg_s": ALPHA_AIR_BUDGET,
            "air_flow_over_budget": flow / ALPHA_AIR_BUDGET,
            "cushion_force_N": sum(c.force for c in self.cushions),
            "eds_force_N": eds,
            "eds_load_share": eds / self.weight,
            "modules": by_module,
            "transition_speed_m_s": (
                self.magnets[0].extra["transition_speed_m_s"] if self.magnets else None
            ),
            "elements": [e.to_dict() for e in self.elements],
            "warnings": list(self.warnings),
        }


def _balance(parts: Elements, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[Any]]:
    rows: list[np.ndarray] = []
    forces: list[float] = []
    stiff: list[float] = []
    states: list[Any] = []
    for c, (gap, st) in zip(parts.cushions, cushion_states(parts, q), strict=True):
        rows.append(parts.row(c.x, c.y))
        forces.append(float(st.lift))
        stiff.append(float(st.stiffness))
        states.append(("cushion", gap, st))
    for m in parts.magnets:
        row = parts.row(m.x, m.y)
        e, mst = array_static(m, float(row @ q), parts.speed)
        km = float(mst.stiffness)
        rows.append(row)
        forces.append(float(mst.lift))
        stiff.append(km * m.link_stiffness / (km + m.link_stiffness))
        states.append(("magnet", float(m.ref_gap + row @ q + e), mst, e))
    J = np.array(rows)
    F = np.array(forces)
    weight = parts.mass.mass * G0
    residual = J.T @ F - np.array([weight, 0.0, 0.0])
    tangent = (J * np.array(stiff)[:, None]).T @ J
    return residual, tangent, states


def solve(design: Design, tol: float = 1e-12, max_iter: int = 60) -> Equilibrium:
    """Static equilibrium of ``design`` at its operating speed (see the module docstring)."""
    parts = elements(design)
    try:
        return _newton(design, parts, tol, max_iter)
    except (SolverError, FloatingPointError) as exc:
        # Explain a failure by the design when it cannot levitate at all (the check costs a
        # few force-law evaluations, so it runs only here, not on every load).
        problems = levitation_problems(design)
        if problems:
            raise DesignError(problems, f"'{design.name}'") from None
        if isinstance(exc, SolverError):
            raise
        raise SolverError(f"equilibrium: floating-point failure in a force law ({exc})") from None


def _newton(design: Design, parts: Elements, tol: float, max_iter: int) -> Equilibrium:
    weight = parts.mass.mass * G0
    scale = np.array([weight, weight * design.body.envelope.length,
                      weight * design.body.envelope.length])
    q = np.zeros(3)
    with np.errstate(all="raise", under="ignore"):  # underflow of exp(-2ky) is harmless
        residual, tangent, states = _balance(parts, q)
        for it in range(1, max_iter + 1):
            if np.all(np.abs(residual) <= tol * scale):
                eq = _result(design, parts, q, residual, it - 1, states)
                return dataclasses.replace(eq, settings={"tol": tol, "max_iter": max_iter})
            try:
                step = np.linalg.solve(tangent, residual)
            except np.linalg.LinAlgError:
                raise SolverError("the pod has no stiffness in heave, pitch or roll: "
                                  "check the element layout") from None
            alpha = 1.0
            while True:
                try:
                    trial = _balance(parts, q + alpha * step)
                    if np.max(np.abs(trial[0]) / scale) < np.max(np.abs(residual) / scale) \
                            or alpha < 1e-3:
                        break
                except SolverError:
                    if alpha < 1e-6:
                        raise
                alpha /= 2
            q = q + alpha * step
            residual, tangent, states = trial
    raise SolverError(f"equilibrium not converged in {max_iter} iterations "
                      f"(residual {residual} N, N m)")


def _result(design: Design, parts: Elements, q: np.ndarray, residual: np.ndarray, iters: int,
            states: list[Any]) -> Equilibrium:
    cushions, magnets = [], []
    warnings = cushion_warnings(parts, q)
    n_c = len(parts.cushions)
    for c, (_, gap, st) in zip(parts.cushions, states[:n_c], strict=True):
        damping = c.damping_override if c.damping_override is not None else float(st.damping)
        cushions.append(ElementResult(
            c.name, "cushion", c.x, c.y, gap, float(st.lift), float(st.stiffness), damping,
            {"pad": c.pad, "mass_flow_kg_s": float(st.mass_flow),
             "pressures_Pa": {k: float(v) for k, v in st.pressures.items()},
             "exit_mach": float(st.exit_mach), "knudsen": float(st.knudsen),
             "indicators": {k: float(v) for k, v in st.indicators.items()},
             "damping_source": "design" if c.damping_override is not None else "model"}))
    for m, (_, gap, st, e) in zip(parts.magnets, states[n_c:], strict=True):
        km = float(st.stiffness)
        magnets.append(ElementResult(
            m.name, "magnet", m.x, m.y, gap, float(st.lift), km, float(st.damping),
            {"module": m.module, "link_deflection_m": e, "drag_N": float(st.drag),
             "link_force_N": float(st.lift) - m.mass * G0,
             "series_stiffness_N_per_m": km * m.link_stiffness / (km + m.link_stiffness),
             "transition_speed_m_s": float(st.transition_speed),
             "lift_to_drag": float(st.lift_to_drag)}))
    return Equilibrium(design, parts, float(q[0]), float(q[1]), float(q[2]), residual, iters,
                       cushions, magnets, warnings)
