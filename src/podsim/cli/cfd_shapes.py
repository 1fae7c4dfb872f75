"""``podsim cfd shapes``: the cushion shape study from the command line.

Thin layer over :func:`podsim.cfd.studies.shapestudy.shape_study` (which runs the study and
writes its provenance): parses, calls, prints. Registered in :mod:`podsim.cli.app`; also
runnable alone: ``python -m podsim.cli.cfd_shapes --help``.
"""

from __future__ import annotations

import json
import shlex
import sys
from pathlib import Path
from typing import Annotated, Any

import typer

from podsim.cli import common

#: The study's parameters, as this command's options.
OPTIONS = {"point": "--point", "jobs": "--jobs", "pressure": "--pressure", "gap": "--gap",
           "cells": "--cells"}


def _own_args(argv: list[str]) -> list[str]:
    """The options of this command (after ``cfd shapes`` when run from the main CLI)."""
    if len(argv) >= 2 and argv[:2] == ["cfd", "shapes"]:
        return argv[2:]
    return argv


def _regime(rows: list[dict[str, Any]]) -> str:
    """The validity indicators over all shapes (min-max) against the film model's limits."""
    from podsim.cfd.studies.shapestudy import validity

    found = validity(rows)
    parts = [f"{i['label']} {i['low']:.3g}-{i['high']:.3g} (limit {i['limit']:g}, "
             f"{'OK' if i['ok'] else 'OUT'})" for i in found["indicators"]]
    lo, hi = found["choked"]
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
    out: Annotated[str | None, typer.Option(
        "--out", help="Write the results with provenance to this JSON file (default: none).")
    ] = None,
    as_json: Annotated[bool, typer.Option(
        "--json", help="Print JSON instead of tables (errors as JSON on stderr).")] = False,
    pressure: Annotated[str | None, typer.Option(
        "--pressure", help="Design-point supply pressure: a bare number is Pa, or e.g. "
                           "'9.6 kPa' (default: the sized preset's).")] = None,
    gap: Annotated[str | None, typer.Option(
        "--gap", help="Design-point gap: a bare number is m, or e.g. '1 mm' (default: the "
                      "preset's nominal gap).")] = None,
    cells: Annotated[int, typer.Option(
        "--cells", help="Grid cells across the equal-area circle's diameter.")] = 300,
    point: Annotated[str, typer.Option(
        "--point", help="design, validation or both.")] = "both",
    openfoam: Annotated[bool, typer.Option(
        "--openfoam/--no-openfoam",
        help="Also run the OpenFOAM checks (circle wedge, square eighth; minutes).")] = False,
    cache: Annotated[Path | None, typer.Option(
        "--cache", help="Cache folder of OpenFOAM case results, re-runs reuse them "
                        "(default: none).")] = None,
) -> None:
    """Ten cushion shapes of equal pad area at the same pressure and gap; lift per shape.

    The Reynolds film solver at the design point of the industrial pod and at a low-Mach
    validation point; the plenum-network model per shape at the design point. Sorted by lift,
    ratios to the circle.
    """
    from podsim.cfd.studies.shapestudy import shape_study

    target = common.out_file("--out", out)
    p = common.maybe_quantity("--pressure", pressure, "pressure", positive=True)
    h = common.maybe_quantity("--gap", gap, "length", positive=True)
    with common.options_named(OPTIONS):
        result = shape_study(point, cells=cells, pressure=p, gap=h, jobs=jobs,
                             openfoam=openfoam, cache_dir=cache,
                             command="podsim cfd shapes " + shlex.join(_own_args(sys.argv[1:])))
    if target is not None:
        from podsim.core.files import write_file

        write_file(target, json.dumps(result, indent=1) + "\n", "--out")
    if as_json:
        sys.stdout.write(json.dumps(result, indent=1) + "\n")
        return
    for study in result["studies"].values():
        common.say(_table(study) + "\n")
    for r in result.get("openfoam", {}).get("runs", []):
        mesh = "x".join(str(n) for n in r["mesh"])
        common.say(f"OpenFOAM {r['shape']:6s} {mesh:>9s} {r['cells']:6d} cells "
                   f"{r['status']:11s} F {r['lift']:.2f} N ({100 * r['lift_vs_reynolds']:+.2f} "
                   f"% vs Reynolds), mdot {100 * r['mass_flow_vs_reynolds']:+.2f} %")


if __name__ == "__main__":
    typer.run(common.command(shapes))
