"""Lift map of a circular cushion over supply pressure x gap from OpenFOAM (MODEL.md §3b/3c).

Pipeline: :func:`map_specs` (one axisymmetric case per grid point) ->
:func:`podsim.cfd.openfoam.runner.
run_cases` -> :func:`build_map` (table of every point with its status, the fit of the
converged points with :meth:`podsim.forces.cushion_map.CushionMap.fit`, the point-by-point
comparison with the reduced-order model, the stiffness check) -> JSON (:func:`write_map`).
:func:`shipped_map` rebuilds the fitted model from the shipped file.

Conventions: SI, absolute pressures [Pa]; "discrepancy" = (CFD - ROM)/ROM; stiffness
k = -dF/dh. Only points with status ``converged`` enter the fit or any comparison.
"""

from __future__ import annotations

import datetime as _dt
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from podsim.cfd.cases.axisym import ThinFilmCase
from podsim.cfd.cases.plenum_case import PlenumCase
from podsim.cfd.openfoam.runner import CaseResult, CaseSpec
from podsim.core.errors import ArgumentError, DesignError, MissingDependency, Problem
from podsim.core.jsonsafe import write_atomic
from podsim.core.provenance import git_revision, podsim_version
from podsim.forces.cushion_map import CushionMap
from podsim.forces.gas import Ambient

#: Default grid: the industrial pod's supply at trim is 9.58 kPa and its cushion gaps at
#: equilibrium 0.74-1.24 mm; 6-14 kPa x 0.5-1.5 mm brackets both with a margin on each side
#: (the fit is only trusted inside its box).
PRESSURES = (6e3, 8e3, 10e3, 12e3, 14e3)
GAPS = (0.5e-3, 0.7e-3, 0.9e-3, 1.1e-3, 1.3e-3, 1.5e-3)
KINDS = ("plenum", "film")

__all__ = [
    "GAPS",
    "KINDS",
    "PRESSURES",
    "MapReport",
    "build_map",
    "case_spec",
    "check_request",
    "map_settings",
    "map_specs",
    "plenum_pad",
    "require_openfoam",
    "rom_model",
    "stiffness_check",
    "write_map",
]


def map_specs(
    kind: str,
    pressures: Sequence[float],
    gaps: Sequence[float],
    *,
    level: int,
    p_ambient: float = 100.0,
    geometry: Any = None,
    guard: bool = False,
) -> list[CaseSpec]:
    """One case per (p_s, h), pressures outer, gaps inner. ``kind``: plenum or film.

    ``geometry`` (plenum only): a PlenumGeometry-like object; default the industrial pod pad.
    The film uses cushion.md B2's pad (R 0.4 m, r0 0.02 m) with the exit plenum;
    ``guard`` (film only; the plenum always has it) adds the start-up guard with U/h
    relaxation 0.3 (:class:`ThinFilmCase` ``guard``, ``relax``).
    """
    if guard and kind != "film":
        raise ValueError("guard is a film option (the plenum case always has its guard)")
    if kind == "plenum":
        base = PlenumCase.from_geometry(geometry, p_supply=1.0, gap=1.0) if geometry else None
        return [
            PlenumCase(**{**(base.params() if base else {}), "p_supply": float(p),
                          "gap": float(h), "level": level, "p_ambient": p_ambient})
            for p in pressures
            for h in gaps
        ]
    if kind == "film":
        opts: dict[str, Any] = {"guard": True, "relax": 0.3} if guard else {}
        return [
            ThinFilmCase(p_supply=float(p), gap=float(h), level=level, dump=True,
                         p_ambient=p_ambient, **opts)
            for p in pressures
            for h in gaps
        ]
    raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")


def rom_model(spec: CaseSpec, slip: bool = False) -> Any:
    """The reduced-order model (MODEL.md §3a) of the same cushion as ``spec``.

    Plenum: :class:`~podsim.forces.plenum.PlenumCushion` with its default discharge
    coefficients (0.61). Film: :class:`~podsim.forces.thinfilm.ThinFilmPad` with the recess
    at p_s (``restrictor="none"``), no slip unless ``slip`` (the CFD has no-slip walls).
    """
    if isinstance(spec, PlenumCase):
        return spec.rom()
    if isinstance(spec, ThinFilmCase):
        from podsim.forces.thinfilm import ThinFilmPad

        return ThinFilmPad(radius=spec.radius, recess_radius=spec.recess_radius,
                           restrictor="none", slip=slip)
    raise TypeError(f"no reduced-order model for {type(spec).__name__}")


@dataclass(frozen=True)
class MapReport:
    """Everything :func:`build_map` computes (see :meth:`to_dict` for the JSON layout)."""

    kind: str
    points: list[dict[str, Any]]
    fit: CushionMap | None
    rom: list[dict[str, Any]]
    stiffness: list[dict[str, Any]]
    calibration: dict[str, Any]
    provenance: dict[str, Any]

    @property
    def converged(self) -> list[dict[str, Any]]:
        return [p for p in self.points if p["status"] == "converged"]

    def to_dict(self) -> dict[str, Any]:
        fit: dict[str, Any] | None = None
        if self.fit is not None:
            fit = {
                "form": "ln F = sum_{i+j<=degree} c_ij xi^i eta^j (podsim.forces.cushion_map)",
                "degree": self.fit.degree,
                "rms_relative_error": self.fit.rms_relative_error,
                "max_relative_error": self.fit.max_relative_error,
                "mass_flow_rms_relative_error": self.fit.mass_flow_rms_relative_error,
                "mass_flow_max_relative_error": self.fit.mass_flow_max_relative_error,
                "p_range": list(self.fit.p_range),
                "h_range": list(self.fit.h_range),
                "table": self.fit.to_dict(),
            }
        return {
            "kind": self.kind,
            "provenance": self.provenance,
            "points": self.points,
            "fit": fit,
            "rom_comparison": self.rom,
            "stiffness_check": self.stiffness,
            "rom_calibration": self.calibration,
        }


def _point(spec: CaseSpec, res: CaseResult) -> dict[str, Any]:
    params = spec.params()
    return {
        "p_supply": params["p_supply"],
        "gap": params["gap"],
        "status": res.status,
        "reason": res.reason,
        "lift": res.lift,
        "mass_flow_in": res.mass_flow_in,
        "mass_flow_out": res.mass_flow_out,
        "mass_imbalance": res.mass_imbalance,
        "pressures": res.pressures,
        "iterations": res.iterations,
        "wall_time": round(res.wall_time, 2),
        "final_residuals": res.final_residuals,
        "extra": res.extra,
        "key": res.key,
    }


def build_map(
    kind: str,
    specs: Sequence[CaseSpec],
    results: Sequence[CaseResult],
    *,
    degree: int = 2,
    provenance: dict[str, Any] | None = None,
) -> MapReport:
    """Table, fit (converged points only; None if too few), ROM comparison, stiffness check."""
    points = [_point(s, r) for s, r in zip(specs, results, strict=True)]
    good = [(s, r) for s, r in zip(specs, results, strict=True) if r.converged]
    p_a = float(specs[0].params()["p_ambient"]) if specs else 100.0
    fit: CushionMap | None = None
    n_terms = (degree + 1) * (degree + 2) // 2
    if len(good) >= n_terms:
        ps = [s.params()["p_supply"] for s, _ in good]
        hs = [s.params()["gap"] for s, _ in good]
        try:
            fit = CushionMap.fit(ps, hs, [r.lift for _, r in good], ambient_pressure=p_a,
                                 mass_flow=[r.mass_flow_in for _, r in good], degree=degree)
        except ValueError:
            fit = None  # e.g. every converged point at one pressure: reported as "no fit"
    rom = [_rom_row(s, r) for s, r in good]
    return MapReport(
        kind=kind,
        points=points,
        fit=fit,
        rom=rom,
        stiffness=stiffness_check(fit, good) if fit is not None else [],
        calibration=_calibrate(good),
        provenance=provenance or {},
    )


def _rom_row(spec: CaseSpec, res: CaseResult) -> dict[str, Any]:
    prm = spec.params()
    amb = Ambient(prm["p_ambient"], prm["temperature"])
    st = rom_model(spec).evaluate(prm["p_supply"], prm["gap"], amb)
    f_rom, m_rom = float(st.lift), float(st.mass_flow)
    row = {
        "p_supply": prm["p_supply"],
        "gap": prm["gap"],
        "lift_cfd": res.lift,
        "lift_rom": f_rom,
        "lift_discrepancy": res.lift / f_rom - 1.0,
        "mass_flow_cfd": res.mass_flow_in,
        "mass_flow_rom": m_rom,
        "mass_flow_discrepancy": res.mass_flow_in / m_rom - 1.0,
        "rom_exit_mach": float(st.exit_mach),
        "rom_knudsen": float(st.knudsen),
    }
    for name, value in st.pressures.items():
        row[f"p_{name}_rom"] = float(value)
    for name, value in res.pressures.items():
        row[f"p_{name}_cfd"] = value
    if isinstance(spec, ThinFilmCase):
        slip = rom_model(spec, slip=True).evaluate(prm["p_supply"], prm["gap"], amb)
        row["lift_rom_slip"] = float(slip.lift)
        row["mass_flow_rom_slip"] = float(slip.mass_flow)
    return row


def _calibrate(good: Sequence[tuple[CaseSpec, CaseResult]]) -> dict[str, Any]:
    """Plenum: discharge coefficients (C_in, C_l, C_e) that calibrate the ROM to the CFD.

    Least squares (``scipy.optimize.least_squares``, bounds [0.05, 1]) over the converged
    points of the residuals ln(mdot_ROM/mdot_CFD), p_b,ROM/p_b,CFD - 1 and
    p_c,ROM/p_c,CFD - 1 (body = ceiling average, cavity = plate-bottom average): three
    observables per point pin the three coefficients (cushion.md A1' recommends this over
    a polynomial: the calibrated ROM stays physical off the map). Film: nothing to calibrate.
    """
    plen = [(s, r) for s, r in good if isinstance(s, PlenumCase)]
    if not plen:
        return {}
    from scipy.optimize import least_squares

    spec0 = plen[0][0]
    assert isinstance(spec0, PlenumCase)
    base = spec0.rom()
    ps = np.array([s.params()["p_supply"] for s, _ in plen])
    hs = np.array([s.params()["gap"] for s, _ in plen])
    m_cfd = np.array([r.mass_flow_in for _, r in plen])
    pb_cfd = np.array([r.pressures["body"] for _, r in plen])
    pc_cfd = np.array([r.pressures["cavity"] for _, r in plen])
    amb = Ambient(spec0.p_ambient, spec0.temperature)

    def state(c: np.ndarray) -> Any:
        rom = type(base)(**{**base.__dict__, "inlet_discharge": float(c[0]),
                            "lateral_discharge": float(c[1]), "edge_discharge": float(c[2])})
        return rom.evaluate(ps, hs, amb)

    def residuals(c: np.ndarray) -> np.ndarray:
        st = state(c)
        return np.concatenate([np.log(st.mass_flow / m_cfd), st.pressures["body"] / pb_cfd - 1,
                               st.pressures["cavity"] / pc_cfd - 1])

    sol = least_squares(residuals, x0=np.array([0.61, 0.61, 0.61]), bounds=(0.05, 1.0))
    st = state(sol.x)
    f_cfd = np.array([r.lift for _, r in plen])
    return {
        "method": "least squares on ln mdot, p_body, p_cavity (relative)",
        "inlet_discharge": float(sol.x[0]),
        "lateral_discharge": float(sol.x[1]),
        "edge_discharge": float(sol.x[2]),
        "rms_residual": float(np.sqrt(np.mean(sol.fun**2))),
        "points": [
            {"p_supply": float(p), "gap": float(h), "lift_discrepancy": float(f / fl - 1),
             "mass_flow_discrepancy": float(m / ml - 1)}
            for p, h, f, fl, m, ml in zip(ps, hs, f_cfd, st.lift, m_cfd, st.mass_flow,
                                          strict=True)
        ],
    }


def stiffness_check(
    fit: CushionMap | None, good: Sequence[tuple[CaseSpec, CaseResult]]
) -> list[dict[str, Any]]:
    """Fit stiffness vs central differences ``-(F(h+) - F(h-))/(h+ - h-)`` of map points.

    Central differences use the two neighbouring gaps of a converged point at the same p_s
    (both converged); they are second-order accurate at the midpoint only for equal spacing,
    so the row also gives the spacing. Compared at the middle point.
    """
    if fit is None:
        return []
    by_p: dict[float, dict[float, float]] = {}
    for s, r in good:
        prm = s.params()
        by_p.setdefault(prm["p_supply"], {})[prm["gap"]] = r.lift
    rows = []
    for p, col in sorted(by_p.items()):
        hs = sorted(col)
        for lo, mid, hi in zip(hs, hs[1:], hs[2:], strict=False):
            k_fd = -(col[hi] - col[lo]) / (hi - lo)
            k_fit = float(fit.stiffness(p, mid))
            rows.append({"p_supply": p, "gap": mid, "spacing": hi - lo, "k_fd": k_fd,
                         "k_fit": k_fit,
                         "relative_difference": k_fit / k_fd - 1.0 if k_fd else math.nan})
    return rows


def provenance(command: str, specs: Sequence[CaseSpec], results: Sequence[CaseResult],
               settings: dict[str, Any]) -> dict[str, Any]:
    """Where the numbers come from: versions, mesh, settings, date, command, status counts."""
    counts: dict[str, int] = {}
    for r in results:
        counts[r.status] = counts.get(r.status, 0) + 1
    first = specs[0] if specs else None
    cells = next((r.extra.get("cells") for r in results if r.extra.get("cells")), None)
    return {
        "openfoam_version": next((r.openfoam_version for r in results), "unknown"),
        "podsim_version": podsim_version(),
        "date": _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "command": command,
        "case": type(first).__name__ if first else None,
        "case_parameters": first.params() if first else None,
        "cells": cells,
        "settings": settings,
        "status_counts": counts,
        "wall_time_cases_s": round(sum(r.wall_time for r in results), 1),
        "git_commit": git_revision(),
    }


def write_map(report: MapReport, path: Path) -> Path:
    """Write the report as JSON atomically (a temporary file renamed into place)."""
    return write_atomic(path, report.to_dict())


#: Largest gap a case may have [m]: the thin-gap cases assume h << the cushion radius.
MAX_GAP = 5e-3
#: Largest supply pressure [Pa]: beyond the cushion range the solver settings were checked for.
MAX_SUPPLY = 1e5
#: Mesh levels (each +1 doubles the cells per direction) and fit degrees there are.
LEVELS = (1, 2, 3, 4)
DEGREES = (1, 2, 3, 4)


def check_request(kind: str, pressures: Sequence[float], gaps: Sequence[float], *, level: int,
                  jobs: int, p_ambient: float, guard: bool = False,
                  degree: int | None = None) -> None:
    """Every rule the cases of a map (or one case) must meet, checked before any is run.

    Parameters
    ----------
    kind : {"plenum", "film"}
    pressures, gaps : sequences of float
        Supply pressures [Pa] and gaps [m]; each non-empty, distinct and positive.
    level : int
        Mesh level, one of :data:`LEVELS`.
    jobs : int
        Cases run at once, >= 1.
    p_ambient : float
        The tube pressure [Pa]; every supply pressure must exceed it.
    guard : bool
        The film's start-up guard (a film option).
    degree : int, optional
        The fit's degree, one of :data:`DEGREES`.

    Raises
    ------
    ArgumentError
        Naming ``kind``, ``pressures``, ``gaps``, ``level``, ``jobs``, ``guard`` or
        ``degree``, with the value and the rule.
    """
    problems = []
    if kind not in KINDS:
        problems.append(Problem("kind", kind, f"must be one of {', '.join(KINDS)}"))
    for name, values, upper, what in (("pressures", pressures, MAX_SUPPLY, "100 kPa"),
                                      ("gaps", gaps, MAX_GAP, "5 mm")):
        if not values:
            problems.append(Problem(name, list(values), "must give at least one value"))
        elif len(set(values)) != len(values):
            problems.append(Problem(name, list(values), "values must be distinct"))
        elif not all(math.isfinite(v) and v > 0.0 for v in values):
            problems.append(Problem(name, list(values), "values must be positive"))
        elif max(values) > upper:
            problems.append(Problem(name, list(values), f"must be <= {what} (got "
                                    f"{max(values):g} SI)"))
    low = [p for p in pressures if p <= p_ambient]
    if low:
        problems.append(Problem("pressures", low[0],
                                f"must exceed the tube pressure ({p_ambient:g} Pa)"))
    if level not in LEVELS:
        problems.append(Problem("level", level, "must be 1, 2, 3 or 4"))
    if jobs < 1:
        problems.append(Problem("jobs", jobs, "must be >= 1"))
    if guard and kind != "film":
        problems.append(Problem("guard", kind, "is a film option (the plenum has its guard)"))
    if degree is not None and degree not in DEGREES:
        problems.append(Problem("degree", degree, "must be 1 to 4"))
    if problems:
        raise ArgumentError(problems)


def require_openfoam() -> None:
    """Raise :class:`~podsim.core.errors.MissingDependency` unless OpenFOAM can run here."""
    from podsim.cfd.openfoam.foam import have_openfoam

    if not have_openfoam():
        raise MissingDependency("OpenFOAM not found (blockMesh, rhoSimpleFoam and "
                                "/usr/share/openfoam/etc/bashrc); install the Debian package "
                                "'openfoam'")


def plenum_pad(design: Any) -> tuple[Any, Any]:
    """(the first plenum pad, the tube) of an explicit design, the geometry of its cases.

    Raises
    ------
    DesignError
        When the design has no plenum pad.
    """
    from podsim.design.schema import PlenumGeometry

    pads = [p for p in design.pads.values() if isinstance(p, PlenumGeometry)]
    if not pads:
        raise DesignError(Problem("pads", sorted(design.pads), "has no plenum pad to build a "
                                  "case from"))
    return pads[0], design.tube


def case_spec(kind: str, p_supply: float, gap: float, *, level: int, p_ambient: float,
              geometry: Any = None, guard: bool = False, iterations: int = 0,
              init_level: int = 0) -> CaseSpec:
    """One case of :func:`map_specs`, with a solver iteration cap and a coarser start.

    Parameters
    ----------
    kind, p_supply, gap, level, p_ambient, geometry, guard
        As for :func:`map_specs` (one pressure and one gap).
    iterations : int
        Largest number of solver iterations; 0 keeps the case's default.
    init_level : int
        Plenum only: start from this coarser level's solution (1 to ``level`` - 1); 0: no.

    Returns
    -------
    CaseSpec

    Raises
    ------
    ArgumentError
        Naming ``iterations`` or ``init_level``.
    """
    if iterations < 0:
        raise ArgumentError(Problem("iterations", iterations, "must be >= 0 (0: default)"))
    if init_level and (kind != "plenum" or not 1 <= init_level < level):
        raise ArgumentError(Problem("init_level", init_level,
                                    "plenum only, and from 1 to level - 1"))
    spec = map_specs(kind, [p_supply], [gap], level=level, p_ambient=p_ambient,
                     geometry=geometry, guard=guard)[0]
    extra = {k: v for k, v in (("iterations", iterations), ("init_level", init_level)) if v}
    return type(spec)(**{**spec.params(), **extra}) if extra else spec


def map_settings(specs: Sequence[CaseSpec], *, timeout: float, degree: int) -> dict[str, Any]:
    """The settings block of a map's provenance: limits, fit degree, convergence criteria and
    where the solver settings are written."""
    from dataclasses import asdict

    from podsim.cfd.openfoam.runner import Criteria

    return {"timeout_s": timeout, "degree": degree,
            "criteria": asdict(specs[0].criteria(Criteria())),
            "solver_settings": "cushion.md B2 "
                               "(podsim.cfd.openfoam.foam.write_solution/_schemes)"}
