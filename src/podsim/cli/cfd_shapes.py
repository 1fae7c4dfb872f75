"""``podsim cfd shapes``: the cushion shape study from the command line (issue 6).

One typer-compatible function, :func:`shapes`, mounted by the main CLI. Also runnable alone:
``python -m podsim.cli.cfd_shapes --help``.
"""

from __future__ import annotations

import datetime
import json
import platform
import shlex
import sys
from pathlib import Path
from typing import Annotated, Any

import typer

from podsim.core.errors import DesignError, Problem
from podsim.core.jsonsafe import plain
from podsim.core.provenance import git_revision

#: The command that regenerates the shipped ``data/shapes.json`` (run from the repo root).
REGENERATE = (
    "podsim cfd shapes --cells 300 --jobs 2 --openfoam --out src/podsim/cfd/data/shapes.json"
)


def _quantity(option: str, value: str | None, kind: str) -> float | None:
    """A positive quantity from an option, or None when the option was not given."""
    from podsim.cli.common import positive_quantity as positive

    return None if value is None else positive(option, value, kind)


def _own_args(argv: list[str]) -> list[str]:
    """The options of this command (after ``cfd shapes`` when run from the main CLI)."""
    if len(argv) >= 2 and argv[:2] == ["cfd", "shapes"]:
        return argv[2:]
    return argv


def _regime(rows: list[dict[str, Any]]) -> str:
    """Validity indicators over all shapes (min-max) against the film model's limits."""
    slip = bool(rows[0].get("slip", False))
    limits = (("knudsen", "Kn", 0.1 if slip else 0.01), ("reynolds", "Re*", 1.0),
              ("exit_mach", "exit Mach", 0.5), ("entrance_mach", "entrance Mach", 0.3))
    parts = []
    for key, label, limit in limits:
        lo, hi = min(r[key] for r in rows), max(r[key] for r in rows)
        flag = "OK" if hi <= limit else "OUT"
        parts.append(f"{label} {lo:.3g}-{hi:.3g} (limit {limit:g}, {flag})")
    lo, hi = (f(r["choked_fraction"] for r in rows) for f in (min, max))
    parts.append("exit unchoked" if hi == 0.0 else
                 f"exit choked for {100 * lo:.0f}-{100 * hi:.0f} % of the flow (crude closure)")
    return "; ".join(parts)


def _table(study: dict[str, Any]) -> str:
    pt = study["point"]
    lines = [
        f"{pt['name']}: {pt['feed']} at {pt['pressure'] / 1e3:.4g} kPa, gap "
        f"{pt['gap'] * 1e3:.3g} mm, tube {pt['ambient_pressure']:.4g} Pa, area "
        f"{pt['area']:.4g} m^2, {pt['cells']} cells across",
        f"{'shape':24s} {'lift N':>9s} {'F/Fc':>6s} {'L/Lc':>6s} {'ri/ric':>6s} "
        f"{'mdot g/s':>9s} {'m/mc':>6s} {'Mach':>5s} {'Kn':>6s}"
        + (f" {'plenum N':>9s} {'Fp/Fpc':>6s}" if "plenum_lift" in study["rows"][0] else ""),
    ]
    for r in study["rows"]:
        line = (
            f"{r['shape']:24s} {r['lift']:9.2f} {r['lift_ratio']:6.3f} "
            f"{r['perimeter_ratio']:6.3f} {r['inner_radius_ratio']:6.3f} "
            f"{1e3 * r['mass_flow']:9.4f} {r['mass_flow_ratio']:6.3f} {r['exit_mach']:5.2f} "
            f"{r['knudsen']:6.3f}"
        )
        if "plenum_lift" in r:
            line += f" {r['plenum_lift']:9.1f} {r['plenum_lift_ratio']:6.3f}"
        lines.append(line)
    lines.append("regime (Reynolds film): " + _regime(study["rows"]))
    return "\n".join(lines)


def shapes(
    jobs: Annotated[int, typer.Option("--jobs", help="Shapes solved in parallel.")] = 1,
    out: Annotated[Path | None, typer.Option(
        "--out", help="Write the results with provenance to this JSON file.")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON instead of tables.")] = False,
    pressure: Annotated[str | None, typer.Option(
        "--pressure", help="Design-point supply pressure, e.g. '9.6 kPa' (default: sized).")
    ] = None,
    gap: Annotated[str | None, typer.Option(
        "--gap", help="Design-point gap, e.g. '1 mm' (default: the preset's nominal gap).")
    ] = None,
    cells: Annotated[int, typer.Option(
        "--cells", help="Grid cells across the equal-area circle's diameter.")] = 300,
    point: Annotated[str, typer.Option(
        "--point", help="design, validation or both.")] = "both",
    openfoam: Annotated[bool, typer.Option(
        "--openfoam/--no-openfoam",
        help="Also run the OpenFOAM checks (circle wedge, square eighth; minutes).")] = False,
    cache: Annotated[Path | None, typer.Option(
        "--cache", help="Cache folder of OpenFOAM case results (re-runs reuse them).")] = None,
) -> None:
    """Ten cushion shapes of equal pad area at the same pressure and gap; lift per shape.

    The Reynolds film solver (podsim.film.reynolds) at the design point of the industrial pod
    and at the low-Mach validation point of cushion.md A4; the plenum-network ROM per shape at
    the design point. Sorted by lift, ratios to the circle.
    """
    from podsim.cfd.studies.shapestudy import (
        design_point,
        openfoam_validation,
        run_study,
        validation_point,
    )
    from podsim.core.provenance import podsim_version

    if point not in ("design", "validation", "both"):
        raise DesignError(Problem("--point", point, "must be design, validation or both"))
    if jobs < 1:
        raise DesignError(Problem("--jobs", jobs, "must be >= 1"))
    p = _quantity("--pressure", pressure, "pressure")
    h = _quantity("--gap", gap, "length")
    points = []
    if point in ("design", "both"):
        points.append(design_point(cells, p, h))
    if point in ("validation", "both"):
        points.append(validation_point(cells))
    result: dict[str, Any] = {"studies": {pt.name: run_study(pt, jobs=jobs) for pt in points}}
    if openfoam:
        from podsim.cfd.openfoam.foam import foam_version, have_openfoam

        if not have_openfoam():
            raise DesignError(Problem("--openfoam", True, "OpenFOAM (blockMesh) is not installed"))
        result["openfoam"] = openfoam_validation(jobs=jobs, cache_dir=cache)
        result["openfoam"]["version"] = foam_version()
    result["provenance"] = {
        "method": "2-D steady compressible Reynolds equation, cell-centred finite volumes on a "
                  "Cartesian grid with cut-cell boundary distances (Gibou et al. 2002), "
                  "scipy.sparse direct solves, Newton for the choked exit, brentq for the "
                  "orifice balance (podsim.film.reynolds); plenum network per shape "
                  "(podsim.cfd.studies.shapestudy.plenum_lift); OpenFOAM rhoSimpleFoam checks "
                  "(podsim.cfd.cases.axisym.ThinFilmCase, podsim.cfd.cases.box3d.SquareFilmCase)",
        "grid": f"{cells} cells across the diameter of the equal-area circle",
        "settings": {
            "reynolds": "boundary 'cut' (theta >= 1e-3), Newton to a flux residual of 1e-11 "
                        "of the recess-edge G difference, brentq xtol 1e-9 p_s; design point "
                        "with first-order slip and the choked-exit closure, validation point "
                        "no slip (closure inactive: unchoked)",
            "openfoam": "cushion.md B2 settings via podsim.cfd.openfoam.foam (rhoSimpleFoam "
                "laminar, "
                        "perfect gas, transonic yes, PBiCGStab/DILU, consistent SIMPLE, "
                        "relaxation U/h 0.7); residualControl 1e-10, at most 4000 iterations; "
                        "runner criteria: residuals 1e-5, mass balance 1 %, lift settled "
                        "within 0.1 % over the last 10 % (>= 20) iterations; square eighth "
                        "with 2 non-orthogonal correctors, radial grading 8, initial field "
                        "from the Reynolds solution",
        },
        "podsim_version": podsim_version(),
        "git": git_revision(short=True, mark_dirty=True),
        "argv": shlex.join(sys.argv),
        "python": platform.python_version(),
        "command": "podsim cfd shapes " + shlex.join(_own_args(sys.argv[1:])),
        "regenerate": REGENERATE,
        "generated": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
    }
    result = plain(result)
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps(result, indent=1) + "\n")
    if as_json:
        typer.echo(json.dumps(result, indent=1))
        return
    for study in result["studies"].values():
        typer.echo(_table(study) + "\n")
    if "openfoam" in result:
        for r in result["openfoam"]["runs"]:
            mesh = "x".join(str(n) for n in r["mesh"])
            typer.echo(f"OpenFOAM {r['shape']:6s} {mesh:>9s} {r['cells']:6d} cells "
                       f"{r['status']:11s} F {r['lift']:.2f} N ({100 * r['lift_vs_reynolds']:+.2f} "
                       f"% vs Reynolds), mdot {100 * r['mass_flow_vs_reynolds']:+.2f} %")


if __name__ == "__main__":
    typer.run(shapes)
