"""Cushion shape study: ten planforms of equal area at the same pressure and gap.

Two operating points, both with every parameter equal across shapes except the planform:

* ``validation`` - cushion.md A4: recess at p_r = 3 kPa, tube 1 kPa, h = 0.5 mm, area
  pi 0.4^2, r0 = 0.02 m, no slip. Low exit Mach, Kn = 0.013: the Reynolds model is valid here
  (and matches OpenFOAM; :func:`openfoam_validation`).
* ``design`` - the pad of the paper's pod as podsim first built it (preset
  ``industrial-pod-v1``, sized): area of the 0.6 m body, tube 100 Pa, gap = nominal gap
  (1 mm), supply = the sized supply pressure (~9.6 kPa).
  Two models: (a) the Reynolds film fed from p_s through the ROM's inlet orifice (120 mm,
  C = 0.61) into a recess of the inlet's radius, with slip and the choked-exit closure - the
  film exit chokes and Re* > 1, so this is outside the viscous model's validity and shown for
  the ranking only; (b) the plenum network of MODEL.md §3a (:class:`podsim.forces.PlenumCushion`)
  with the edge leak and the lateral slot scaled by the perimeter ratio (shape enters only
  through L) - the model of the actual cushion, whose edge leak is an orifice, not a film.

Rows are sorted by lift; ratios are to the circle. Sources: cushion.md A1', A2, A4.
"""

from __future__ import annotations

import dataclasses
import datetime
import math
import platform
import shlex
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass
from multiprocessing import get_context
from typing import Any

from scipy.optimize import brentq

from podsim.core.errors import ArgumentError, DesignError, MissingDependency, Problem
from podsim.core.jsonsafe import plain
from podsim.core.provenance import git_revision, podsim_version
from podsim.film.reynolds import FilmGrid, Orifice, ReynoldsResult, solve_fed, solve_film
from podsim.film.shapes import SHAPES, make_shape, shape_names
from podsim.forces.gas import Ambient
from podsim.forces.plenum import PlenumCushion

__all__ = [
    "POINTS",
    "REGENERATE",
    "StudyPoint",
    "design_point",
    "openfoam_validation",
    "plenum_lift",
    "richardson",
    "run_study",
    "shape_study",
    "shipped_study",
    "validation_point",
    "validity",
]


@dataclass(frozen=True)
class StudyPoint:
    """One operating point of the study (SI). ``feed``: "recess" (p_r = ``pressure``) or
    "orifice" (p_s = ``pressure`` behind ``orifice_diameter``/``orifice_discharge``)."""

    name: str
    area: float
    pressure: float
    gap: float
    ambient_pressure: float
    temperature: float
    recess_radius: float
    feed: str
    slip: bool
    exit_choking: bool
    cells: int
    orifice_diameter: float = math.nan
    orifice_discharge: float = math.nan
    plenum: dict[str, float] | None = None

    def __post_init__(self) -> None:
        for f in ("pressure", "gap", "area"):
            v = getattr(self, f)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0.0):
                raise DesignError(Problem(f, v, "must be a finite number > 0"))
        if self.pressure <= self.ambient_pressure:
            rule = f"must exceed the tube pressure ({self.ambient_pressure:g} Pa)"
            raise DesignError(Problem("pressure", self.pressure, rule))

    @property
    def ambient(self) -> Ambient:
        return Ambient(self.ambient_pressure, self.temperature)


def shipped_study() -> dict[str, Any]:
    """The shipped results ``podsim/cfd/data/shapes.json`` (studies, OpenFOAM checks,
    provenance with the regenerating command)."""
    import json
    from importlib import resources

    text = (resources.files("podsim.cfd") / "data" / "shapes.json").read_text("utf-8")
    data: dict[str, Any] = json.loads(text)
    return data


def validation_point(cells: int = 300) -> StudyPoint:
    """cushion.md A4: p_r 3 kPa, p_a 1 kPa, h 0.5 mm, area pi 0.4^2, r0 0.02 m, no slip."""
    return StudyPoint("validation", math.pi * 0.4**2, 3000.0, 5e-4, 1000.0, 293.15, 0.02,
                      "recess", slip=False, exit_choking=True, cells=cells)


def design_point(
    cells: int = 300, pressure: float | None = None, gap: float | None = None
) -> StudyPoint:
    """The sized industrial-pod-v1 pad (see the module docstring); ``pressure``/``gap`` override."""
    from podsim.design import load
    from podsim.design.schema import PlenumPadSpec
    from podsim.sizing import size

    intent = load("industrial-pod-v1")
    design = size(intent)  # type: ignore[arg-type]
    pad = design.pads["main"]
    if not isinstance(pad, PlenumPadSpec):
        raise DesignError(Problem("pads.main.type", pad.type, "the study needs a plenum pad"))
    plenum = {k: float(getattr(pad, k)) for k in (
        "body_radius", "plate_radius", "lateral_gap", "inlet_diameter", "body_depth",
        "cavity_depth", "inlet_discharge", "lateral_discharge", "edge_discharge")}
    return StudyPoint(
        "design", math.pi * pad.body_radius**2,
        float(pressure if pressure is not None else pad.supply_pressure),
        float(gap if gap is not None else intent.cushions.nominal_gap),  # type: ignore[union-attr]
        float(design.tube.pressure), float(design.tube.temperature), 0.5 * pad.inlet_diameter,
        "orifice", slip=True, exit_choking=True, cells=cells,
        orifice_diameter=float(pad.inlet_diameter), orifice_discharge=float(pad.inlet_discharge),
        plenum=plenum,
    )


def plenum_lift(params: dict[str, float], perimeter_ratio: float, p_supply: float, gap: float,
                ambient: Ambient) -> dict[str, float]:
    """Plenum-network lift of a shape with ``perimeter_ratio`` = L / L_circle at equal area.

    The network's equations contain the gap only through the edge conductance C_e L h and the
    plate perimeter only through the slot area (plate perimeter x lateral gap). A shape with
    perimeter ratio k is therefore exactly the circular cushion with lateral_gap x k at gap
    k h (same areas, same lift and flow). Exit Mach is 1 when the edge is choked; Kn uses
    the real gap.
    """
    base = PlenumCushion(**params)
    eq = dataclasses.replace(base, lateral_gap=base.lateral_gap * perimeter_ratio)
    st = eq.evaluate(p_supply, perimeter_ratio * gap, ambient)
    return {"lift": float(st.lift), "mass_flow": float(st.mass_flow),
            "cavity_pressure": float(st.pressures["cavity"]),
            "exit_mach": float(st.exit_mach), "knudsen": float(st.knudsen) * perimeter_ratio}


def _one(point: StudyPoint, name: str) -> dict[str, Any]:
    start = time.perf_counter()
    shape = make_shape(name, point.area)
    grid = FilmGrid.build(shape, point.recess_radius, point.cells)
    kw: dict[str, Any] = {"gap": point.gap, "ambient": point.ambient, "slip": point.slip,
                          "exit_choking": point.exit_choking}
    res: ReynoldsResult
    if point.feed == "recess":
        res = solve_film(grid, recess_pressure=point.pressure, **kw)
    else:
        orifice = Orifice(point.orifice_diameter, point.orifice_discharge)
        res = solve_fed(grid, supply_pressure=point.pressure, orifice=orifice, **kw)
    circle = make_shape("circle", point.area)
    row: dict[str, Any] = {
        "shape": name, "description": SHAPES[name][1],
        "perimeter": shape.perimeter, "perimeter_ratio": shape.perimeter / circle.perimeter,
        "inner_radius": shape.inner_radius,
        "inner_radius_ratio": shape.inner_radius / circle.inner_radius,
        "lift": res.lift, "mass_flow": res.mass_flow,
        "mass_balance": res.mass_flow_out / res.mass_flow - 1.0,
        "recess_pressure": res.recess_pressure, "exit_pressure_max": res.exit_pressure_max,
        "exit_mach": res.exit_mach, "choked_fraction": res.choked_fraction,
        "knudsen": res.knudsen, "reynolds": res.reynolds, "entrance_mach": res.entrance_mach,
        "warnings": res.warnings(), "slip": res.slip, "unknowns": res.unknowns,
        "spacing": res.spacing,
    }
    if point.plenum is not None:
        pl = plenum_lift(point.plenum, row["perimeter_ratio"], point.pressure, point.gap,
                         point.ambient)
        row.update({f"plenum_{k}": v for k, v in pl.items()})
    row["seconds"] = time.perf_counter() - start
    return row


def run_study(point: StudyPoint, *, jobs: int = 1, shapes: list[str] | None = None
              ) -> dict[str, Any]:
    """All shapes at ``point``; rows sorted by lift (descending) with ratios to the circle."""
    names = shape_names() if shapes is None else list(shapes)
    for n in names:
        make_shape(n, point.area)  # ArgumentError for unknown names
    if "circle" not in names:
        names.insert(0, "circle")
    if jobs < 1:
        raise ArgumentError(Problem("jobs", jobs, "must be >= 1"))
    start = time.perf_counter()
    if jobs == 1:
        rows = [_one(point, n) for n in names]
    else:
        # spawn: no fork of a (possibly threaded) parent; workers import podsim afresh.
        with ProcessPoolExecutor(max_workers=jobs, mp_context=get_context("spawn")) as pool:
            rows = list(pool.map(_one, [point] * len(names), names))
    ref = next(r for r in rows if r["shape"] == "circle")
    for r in rows:
        r["lift_ratio"] = r["lift"] / ref["lift"]
        r["mass_flow_ratio"] = r["mass_flow"] / ref["mass_flow"]
        if "plenum_lift" in r:
            r["plenum_lift_ratio"] = r["plenum_lift"] / ref["plenum_lift"]
    rows.sort(key=lambda r: -r["lift"])
    return {"point": asdict(point), "rows": rows, "wall_time": time.perf_counter() - start}


def richardson(values: list[float], sizes: list[float]) -> dict[str, float]:
    """Observed order and Richardson estimate from three grids ``f_i = f* + C h_i^p``.

    ``sizes`` are relative cell sizes (any refinement ratios; p from bisection on
    ``(f1 - f2)/(f2 - f3) = (h1^p - h2^p)/(h2^p - h3^p)``). With two grids, p = 2 is assumed
    (the observed order of the wedge). Returns order, estimate and the finest grid's error.
    """
    f, h = [float(v) for v in values], [float(v) for v in sizes]
    if len(f) == 2:
        p = 2.0
    else:
        ratio = (f[0] - f[1]) / (f[1] - f[2])

        def g(q: float) -> float:
            return (h[0] ** q - h[1] ** q) / (h[1] ** q - h[2] ** q) - ratio

        p = brentq(g, 0.05, 8.0) if g(0.05) * g(8.0) < 0.0 else math.nan
    est = f[-1] + (f[-1] - f[-2]) * h[-1] ** p / (h[-2] ** p - h[-1] ** p)
    return {"order": p, "estimate": est, "fine_error": f[-1] / est - 1.0}


#: Square-eighth meshes (radial, around, gap) of the validation: refinement 1, 1.5, 2.
SQUARE_MESHES: tuple[tuple[int, int, int], ...] = ((40, 12, 8), (60, 18, 12), (80, 24, 16))


def openfoam_validation(*, square_meshes: tuple[tuple[int, int, int], ...] = SQUARE_MESHES,
                        wedge_levels: tuple[int, ...] = (1, 2, 3), jobs: int = 2,
                        cache_dir: Any = None, timeout: float = 3600.0,
                        progress: bool = False) -> dict[str, Any]:
    """OpenFOAM at the validation point: circle wedge
    (:class:`podsim.cfd.cases.axisym.ThinFilmCase`,
    ``wedge_levels``, 50 x 4 cells doubled per level) and square eighth
    (:class:`podsim.cfd.cases.box3d.SquareFilmCase`, ``square_meshes``), with grid convergence
    (:func:`richardson`) and the Reynolds values on a fine grid (600 cells) for comparison."""
    from podsim.cfd.cases.axisym import ThinFilmCase
    from podsim.cfd.cases.box3d import SquareFilmCase
    from podsim.cfd.openfoam.runner import Criteria, run_cases

    pt = validation_point()
    base: dict[str, Any] = {"p_supply": pt.pressure, "gap": pt.gap,
                            "p_ambient": pt.ambient_pressure, "temperature": pt.temperature}
    wedges = [ThinFilmCase(**base, level=lv, radius=0.4, recess_radius=0.02, residual=1e-10)
              for lv in wedge_levels]
    boxes = [SquareFilmCase(**base, n_radial=a, n_around=b, n_gap=c, residual=1e-10)
             for a, b, c in square_meshes]
    # Started from the Reynolds/analytic field the coarse cases meet residualControl in < 50
    # SIMPLE iterations; judge the lift's settling over the last 20 (default 50).
    results = run_cases([*wedges, *boxes], jobs=jobs, cache_dir=cache_dir, timeout=timeout,
                        progress=progress, criteria=Criteria(settle_min=20))
    ref = {n: _one(dataclasses.replace(pt, cells=600), n) for n in ("circle", "square")}
    out: dict[str, Any] = {"condition": asdict(pt), "runs": [], "grid": {},
                           "reynolds": {k: {"lift": v["lift"], "mass_flow": v["mass_flow"]}
                                        for k, v in ref.items()}}
    meshes = [[*w.grid().nr, *w.grid().ny] for w in wedges] + [list(b.counts()) for b in boxes]
    nw = len(wedges)
    groups = (("circle", results[:nw], meshes[:nw], [2.0 ** -(lv - 1) for lv in wedge_levels]),
              ("square", results[nw:], meshes[nw:],
               [square_meshes[0][0] / m[0] for m in square_meshes]))
    for shape, res_list, mesh_list, sizes in groups:
        r = ref[shape]
        for res, mesh in zip(res_list, mesh_list, strict=True):
            out["runs"].append({
                "shape": shape, "mesh": mesh, "cells": int(res.extra.get("cells", 0)),
                "status": res.status, "reason": res.reason, "lift": res.lift,
                "mass_flow": res.mass_flow_in, "mass_flow_out": res.mass_flow_out,
                "iterations": res.iterations, "wall_time": res.wall_time,
                "lift_vs_reynolds": res.lift / r["lift"] - 1.0,
                "mass_flow_vs_reynolds": res.mass_flow_in / r["mass_flow"] - 1.0})
        ok = [i for i, res in enumerate(res_list) if res.status == "converged"]
        if len(ok) >= 2:
            grid: dict[str, Any] = {"sizes": [sizes[i] for i in ok]}
            for q, attr in (("lift", "lift"), ("mass_flow", "mass_flow_in")):
                est = richardson([getattr(res_list[i], attr) for i in ok], grid["sizes"])
                est["vs_reynolds"] = est["estimate"] / r[q] - 1.0
                grid[q] = est
            out["grid"][shape] = grid
    return out


#: The operating points :func:`shape_study` can run.
POINTS = ("design", "validation", "both")

#: The command that regenerates the shipped ``data/shapes.json`` (run from the repo root).
REGENERATE = (
    "podsim cfd shapes --cells 300 --jobs 2 --openfoam --out src/podsim/cfd/data/shapes.json"
)

#: How the results were computed, for the provenance block.
METHOD = (
    "2-D steady compressible Reynolds equation, cell-centred finite volumes on a Cartesian "
    "grid with cut-cell boundary distances (Gibou et al. 2002), scipy.sparse direct solves, "
    "Newton for the choked exit, brentq for the orifice balance (podsim.film.reynolds); "
    "plenum network per shape (podsim.cfd.studies.shapestudy.plenum_lift); OpenFOAM "
    "rhoSimpleFoam checks (podsim.cfd.cases.axisym.ThinFilmCase, "
    "podsim.cfd.cases.box3d.SquareFilmCase)")
SETTINGS = {
    "reynolds": "boundary 'cut' (theta >= 1e-3), Newton to a flux residual of 1e-11 of the "
                "recess-edge G difference, brentq xtol 1e-9 p_s; design point with first-order "
                "slip and the choked-exit closure, validation point no slip (closure "
                "inactive: unchoked)",
    "openfoam": "cushion.md B2 settings via podsim.cfd.openfoam.foam (rhoSimpleFoam laminar, "
                "perfect gas, transonic yes, PBiCGStab/DILU, consistent SIMPLE, relaxation U/h "
                "0.7); residualControl 1e-10, at most 4000 iterations; runner criteria: "
                "residuals 1e-5, mass balance 1 %, lift settled within 0.1 % over the last "
                "10 % (>= 20) iterations; square eighth with 2 non-orthogonal correctors, "
                "radial grading 8, initial field from the Reynolds solution",
}


def shape_study(point: str = "both", *, cells: int = 300, pressure: float | None = None,
                gap: float | None = None, jobs: int = 1, openfoam: bool = False,
                cache_dir: Any = None, command: str = "") -> dict[str, Any]:
    """The whole shape study with its provenance, JSON-safe (the layout of ``shapes.json``).

    Parameters
    ----------
    point : {"design", "validation", "both"}
        Which operating points to run (see the module docstring).
    cells : int
        Grid cells across the equal-area circle's diameter.
    pressure, gap : float, optional
        Design-point supply pressure [Pa] and gap [m]; default the sized preset's.
    jobs : int
        Shapes solved in parallel.
    openfoam : bool
        Also run :func:`openfoam_validation` (minutes).
    cache_dir : path, optional
        Cache folder of OpenFOAM case results.
    command : str
        The command line that asked for it, recorded in the provenance.

    Returns
    -------
    dict
        ``studies`` (one :func:`run_study` per point), ``openfoam`` when asked for, and
        ``provenance`` (method, settings, versions, command, date).

    Raises
    ------
    ArgumentError
        For an unknown ``point`` or ``jobs`` < 1.
    MissingDependency
        When ``openfoam`` is asked for and OpenFOAM is not installed.
    """
    if point not in POINTS:
        raise ArgumentError(Problem("point", point, f"must be {', '.join(POINTS[:-1])} or "
                                    f"{POINTS[-1]}"))
    if jobs < 1:
        raise ArgumentError(Problem("jobs", jobs, "must be >= 1"))
    if openfoam:
        from podsim.cfd.openfoam.foam import have_openfoam

        if not have_openfoam():
            raise MissingDependency("OpenFOAM (blockMesh, rhoSimpleFoam) is not installed; "
                                    "install the Debian package 'openfoam'")
    points = []
    if point in ("design", "both"):
        points.append(design_point(cells, pressure, gap))
    if point in ("validation", "both"):
        points.append(validation_point(cells))
    result: dict[str, Any] = {"studies": {pt.name: run_study(pt, jobs=jobs) for pt in points}}
    if openfoam:
        from podsim.cfd.openfoam.foam import foam_version

        result["openfoam"] = openfoam_validation(jobs=jobs, cache_dir=cache_dir)
        result["openfoam"]["version"] = foam_version()
    result["provenance"] = {
        "method": METHOD,
        "grid": f"{cells} cells across the diameter of the equal-area circle",
        "settings": SETTINGS,
        "podsim_version": podsim_version(),
        "git": git_revision(short=True, mark_dirty=True),
        "argv": shlex.join(sys.argv),
        "python": platform.python_version(),
        "command": command,
        "regenerate": REGENERATE,
        "generated": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
    }
    data: dict[str, Any] = plain(result)
    return data


#: The Reynolds film model's validity limits on the study's indicators: (row key, label,
#: limit with slip, limit without). Kn <= 0.1 with first-order slip, 0.01 without (continuum
#: flow); a thin viscous film needs a reduced Reynolds number <= 1 and low exit and entrance
#: Mach numbers.
LIMITS = (("knudsen", "Kn", 0.1, 0.01), ("reynolds", "Re*", 1.0, 1.0),
          ("exit_mach", "exit Mach", 0.5, 0.5), ("entrance_mach", "entrance Mach", 0.3, 0.3))


def validity(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The range of each validity indicator over the shapes, against the film model's limit.

    Parameters
    ----------
    rows : list of dict
        The ``rows`` of one :func:`run_study`.

    Returns
    -------
    dict
        ``indicators``: per indicator ``label``, ``low``, ``high``, ``limit`` and ``ok``
        (high <= limit); ``choked``: the lowest and highest choked fraction of the exit flow.
    """
    slip = bool(rows[0].get("slip", False))
    indicators = []
    for key, label, with_slip, without in LIMITS:
        limit = with_slip if slip else without
        low, high = min(r[key] for r in rows), max(r[key] for r in rows)
        indicators.append({"label": label, "low": low, "high": high, "limit": limit,
                           "ok": high <= limit})
    choked = [r["choked_fraction"] for r in rows]
    return {"indicators": indicators, "choked": (min(choked), max(choked))}
