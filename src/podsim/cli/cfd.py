"""``podsim cfd case`` and ``podsim cfd map``: one OpenFOAM cushion case, or the supply
pressure x gap lift map.

Thin layer: parses options (a bare number is SI, else a unit string), calls
:mod:`podsim.cfd.studies.liftmap` (which checks every rule before a case runs) and
:mod:`podsim.cfd.openfoam.runner`, prints. Registered in :mod:`podsim.cli.app`.
"""

from __future__ import annotations

import shlex
from pathlib import Path
from typing import Annotated, Any

import typer

from podsim.cli import common

DEFAULT_CACHE = Path.home() / ".cache" / "podsim" / "cfd"

JsonOpt = Annotated[bool, typer.Option("--json", help="Machine-readable output on stdout "
                                                      "(errors as JSON on stderr).")]
JobsOpt = Annotated[int, typer.Option("--jobs", help="Cases run at once (one core each).")]
OutOpt = Annotated[str | None, typer.Option(
    "--out", help="Write the result JSON to this file (default: none).")]
KindOpt = Annotated[str, typer.Option("--kind", help="plenum (the paper's cushion) or film.")]
LevelOpt = Annotated[int, typer.Option("--level", help="Mesh level 1-4 (each +1 doubles the "
                                                       "cells per direction).")]
CacheOpt = Annotated[Path, typer.Option("--cache-dir", help="Result cache (by case hash).")]
TimeoutOpt = Annotated[str, typer.Option("--timeout", help="Wall-time limit per case.")]
KeepOpt = Annotated[bool, typer.Option("--keep", help="Keep the case directories.")]
DesignOpt = Annotated[str, typer.Option("--design", help="Preset or file: its plenum pad.")]
GuardOpt = Annotated[bool, typer.Option(
    "--guard", help="Film: start-up guard (|U|, T limits) and relaxation 0.3.")]

#: The library's names of a single case's settings, as this command's options.
CASE_OPTIONS = {"kind": "--kind", "pressures": "--p-supply", "gaps": "--gap",
                "level": "--level", "jobs": "--jobs", "guard": "--guard",
                "iterations": "--iterations", "init_level": "--init-level"}
MAP_OPTIONS = {"kind": "--kind", "pressures": "--pressures", "gaps": "--gaps",
               "level": "--level", "jobs": "--jobs", "guard": "--guard", "degree": "--degree"}


def _pad(design: str) -> tuple[Any, Any]:
    from podsim import api
    from podsim.cfd.studies.liftmap import plenum_pad

    explicit = api.size(design)
    with common.options_named({"pads": "--design"}):  # the design is fine, the choice is not
        return plenum_pad(explicit)


def case_cmd(
    p_supply: Annotated[str, typer.Option("--p-supply", help="Supply pressure, e.g. '9.58 kPa'.")]
    = "9.58 kPa",
    gap: Annotated[str, typer.Option("--gap", help="Air gap, e.g. '1 mm'.")] = "1 mm",
    kind: KindOpt = "plenum",
    level: LevelOpt = 1,
    iterations: Annotated[int, typer.Option(
        "--iterations", help="Solver iterations at most (0: the case's default).")] = 0,
    design: DesignOpt = "industrial-pod-v1",
    jobs: JobsOpt = 1,
    out_path: OutOpt = None,
    as_json: JsonOpt = False,
    cache_dir: CacheOpt = DEFAULT_CACHE,
    timeout: TimeoutOpt = "10 min",
    keep: KeepOpt = False,
    init_level: Annotated[int, typer.Option(
        "--init-level", help="Plenum: initialise from this coarser level's solution (0: no).")
    ] = 0,
    guard: GuardOpt = False,
) -> None:
    """Run one case: lift, mass flow in/out, pressures, convergence status and reason."""
    from podsim.cfd.openfoam.runner import run_cases
    from podsim.cfd.studies.liftmap import case_spec, check_request, require_openfoam

    target = common.out_file("--out", out_path)
    ps = common.quantity("--p-supply", p_supply, "pressure")
    h = common.quantity("--gap", gap, "length")
    limit = common.quantity("--timeout", timeout, "time", positive=True)
    geom, tube = _pad(design)
    with common.options_named(CASE_OPTIONS):
        check_request(kind, [ps], [h], level=level, jobs=jobs, p_ambient=tube.pressure,
                      guard=guard)
        spec = case_spec(kind, ps, h, level=level, p_ambient=tube.pressure, geometry=geom,
                         guard=guard, iterations=iterations, init_level=init_level)
    require_openfoam()
    res = run_cases([spec], jobs=1, cache_dir=cache_dir, timeout=limit, progress=not as_json,
                    keep=keep)[0]
    data = {"case": spec.params(), **res.to_dict(), "mass_imbalance": res.mass_imbalance}
    if target is not None:
        _write_json(target, data)
    if as_json:
        common.print_json(data)
        return
    from rich.table import Table

    table = Table(title=f"{spec.label}: {res.status}")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    rows = [("lift [N]", res.lift), ("mass flow in [kg/s]", res.mass_flow_in),
            ("mass flow out [kg/s]", res.mass_flow_out),
            ("mass imbalance [%]", 100 * res.mass_imbalance)]
    rows += [(f"p {k} [Pa]", v) for k, v in res.pressures.items()]
    rows += [("iterations", res.iterations), ("wall time [s]", res.wall_time)]
    for label, value in rows:
        table.add_row(label, f"{value:.6g}" if isinstance(value, float) else str(value))
    common.out().print(table)
    common.say(f"{res.status}: {res.reason}" + (" (cached)" if res.cached else ""))


def _write_json(path: Path, data: Any) -> None:
    from podsim.core.files import write_file
    from podsim.core.jsonsafe import dumps

    write_file(path, dumps(data, indent=1), "--out")


def map_cmd(
    pressures: Annotated[str, typer.Option("--pressures", help="Supply pressures, comma list.")]
    = "6 kPa,8 kPa,10 kPa,12 kPa,14 kPa",
    gaps: Annotated[str, typer.Option("--gaps", help="Gaps, comma list.")]
    = "0.5 mm,0.7 mm,0.9 mm,1.1 mm,1.3 mm,1.5 mm",
    kind: KindOpt = "plenum",
    level: LevelOpt = 1,
    degree: Annotated[int, typer.Option("--degree", help="Degree 1-4 of the polynomial fit "
                                                         "of ln F.")] = 2,
    design: DesignOpt = "industrial-pod-v1",
    jobs: JobsOpt = 2,
    out_path: OutOpt = None,
    as_json: JsonOpt = False,
    cache_dir: CacheOpt = DEFAULT_CACHE,
    timeout: TimeoutOpt = "10 min",
    keep: KeepOpt = False,
    retry_failed: Annotated[bool, typer.Option("--retry-failed", help="Re-run cached failures.")]
    = False,
    guard: GuardOpt = False,
) -> None:
    """Map lift and mass flow over supply pressure x gap, fit F(p, h), compare with the ROM.

    --out is written only when every case has finished (atomically); failed or unconverged
    points are kept in the table with their reason and never fitted.
    """
    from podsim.cfd.openfoam.runner import run_cases
    from podsim.cfd.studies.liftmap import (
        build_map,
        check_request,
        map_settings,
        map_specs,
        provenance,
        require_openfoam,
    )

    target = common.out_file("--out", out_path)
    p_list = sorted(common.quantities("--pressures", pressures, "pressure"))
    h_list = sorted(common.quantities("--gaps", gaps, "length"))
    limit = common.quantity("--timeout", timeout, "time", positive=True)
    geom, tube = _pad(design)
    with common.options_named(MAP_OPTIONS):
        check_request(kind, p_list, h_list, level=level, jobs=jobs, p_ambient=tube.pressure,
                      guard=guard, degree=degree)
    require_openfoam()
    specs = map_specs(kind, p_list, h_list, level=level, p_ambient=tube.pressure, geometry=geom,
                      guard=guard)
    results = run_cases(specs, jobs=jobs, cache_dir=cache_dir, timeout=limit,
                        progress=not as_json, keep=keep, retry_failed=retry_failed)
    command = "podsim cfd map " + " ".join(
        [f"--kind {kind}", f"--pressures {shlex.quote(pressures)}",
         f"--gaps {shlex.quote(gaps)}", f"--level {level}", f"--degree {degree}",
         f"--design {shlex.quote(design)}", f"--jobs {jobs}", f"--timeout {shlex.quote(timeout)}"]
        + (["--guard"] if guard else [])
        + ([f"--out {shlex.quote(str(target))}"] if target else []))
    settings = map_settings(specs, timeout=limit, degree=degree)
    report = build_map(kind, specs, results, degree=degree,
                       provenance=provenance(command, specs, results, settings))
    doc = report.to_dict()
    if target is not None:
        _write_json(target, doc)
    if as_json:
        common.print_json(doc)
        return
    _print_map(report)


def _print_map(report: Any) -> None:
    from rich.table import Table

    table = Table(title=f"{report.kind} lift map")
    for col in ("p_s [kPa]", "h [mm]", "status", "lift [N]", "mdot [g/s]", "ROM lift [N]",
                "CFD/ROM-1 [%]"):
        table.add_column(col, justify="right")
    rom = {(r["p_supply"], r["gap"]): r for r in report.rom}
    for p in report.points:
        r = rom.get((p["p_supply"], p["gap"]))
        ok = p["status"] == "converged"
        table.add_row(
            f"{p['p_supply'] / 1e3:g}", f"{p['gap'] * 1e3:g}", p["status"],
            f"{p['lift']:.1f}" if ok else "-", f"{1e3 * p['mass_flow_in']:.3f}" if ok else "-",
            f"{r['lift_rom']:.1f}" if r else "-",
            f"{100 * r['lift_discrepancy']:+.1f}" if r else "-",
        )
    common.out().print(table)
    if report.fit is not None:
        common.say(f"fit (degree {report.fit.degree}, {len(report.converged)} points): rms "
                   f"{100 * report.fit.rms_relative_error:.2f} %, max "
                   f"{100 * report.fit.max_relative_error:.2f} %")
    else:
        common.say("no fit: too few converged points")
    for p in report.points:
        if p["status"] != "converged":
            common.say(f"  {p['p_supply'] / 1e3:g} kPa, {p['gap'] * 1e3:g} mm: {p['status']}: "
                       f"{p['reason']}")
