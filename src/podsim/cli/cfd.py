"""``podsim cfd``: one OpenFOAM cushion case, or the supply-pressure x gap lift map.

Thin layer: parses options (unit strings via :func:`podsim.core.units.parse_quantity`), calls
:mod:`podsim.cfd.studies.liftmap` / :mod:`podsim.cfd.openfoam.runner`, prints. Bad input exits with
code 2 and
a message naming the option, the value and the rule; a missing OpenFOAM exits with code 2 too.
"""

from __future__ import annotations

import shlex
import sys
from collections.abc import Callable
from dataclasses import asdict
from functools import wraps
from pathlib import Path
from typing import Annotated, Any, TypeVar

import typer
from rich.console import Console
from rich.table import Table
from rich.text import Text

from podsim.cli.common import positive_quantity
from podsim.core.errors import DesignError, PodsimError, Problem
from podsim.core.jsonsafe import dumps, write_atomic

app = typer.Typer(help="Air-cushion CFD with OpenFOAM (MODEL.md §3c).", no_args_is_help=True,
                  add_completion=False, pretty_exceptions_enable=False)
out = Console(width=None if sys.stdout.isatty() else 140)
err = Console(stderr=True, width=None if sys.stderr.isatty() else 140)
F = TypeVar("F", bound=Callable[..., Any])
DEFAULT_CACHE = Path.home() / ".cache" / "podsim" / "cfd"

JsonOpt = Annotated[bool, typer.Option("--json", help="Machine-readable output on stdout.")]
JobsOpt = Annotated[int, typer.Option("--jobs", help="Cases run at once (one core each).")]
OutOpt = Annotated[Path | None, typer.Option("--out", help="Write the result JSON here.")]
KindOpt = Annotated[str, typer.Option("--kind", help="plenum (the paper's cushion) or film.")]
LevelOpt = Annotated[int, typer.Option("--level", help="Mesh level (each +1 doubles cells/dir).")]
CacheOpt = Annotated[Path, typer.Option("--cache-dir", help="Result cache (by case hash).")]
TimeoutOpt = Annotated[str, typer.Option("--timeout", help="Wall-time limit per case.")]
KeepOpt = Annotated[bool, typer.Option("--keep", help="Keep the case directories.")]
DesignOpt = Annotated[str, typer.Option("--design", help="Preset or file: its plenum pad.")]
GuardOpt = Annotated[bool, typer.Option(
    "--guard", help="Film: start-up guard (|U|, T limits) and relaxation 0.3.")]


class CfdInputError(PodsimError):
    """OpenFOAM missing or a case that cannot be built."""


def _friendly(func: F) -> F:
    @wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return func(*args, **kwargs)
        except PodsimError as exc:
            err.print(Text.assemble(("error: ", "bold red"), str(exc)), highlight=False)
            raise typer.Exit(2) from None

    return wrapper  # type: ignore[return-value]


def _list(option: str, text: str, kind: str) -> list[float]:
    items = [s for s in (t.strip() for t in text.split(",")) if s]
    if not items:
        raise DesignError(Problem(option, text, f"must be a comma-separated list of {kind}s"))
    values = [positive_quantity(option, s, kind) for s in items]
    if len(set(values)) != len(values):
        raise DesignError(Problem(option, text, "values must be distinct"))
    return sorted(values)


MAX_GAP = 5e-3  # [m] thin-gap cases: h << the cushion radius
MAX_SUPPLY = 1e5  # [Pa] beyond the cushion range the settings were validated for


def _range(option: str, text: str, values: list[float], upper: float, what: str) -> None:
    high = [v for v in values if v > upper]
    if high:
        raise DesignError(Problem(option, text, f"must be <= {what} (got {high[0]:g} SI)"))


def _guard_check(kind: str, guard: bool) -> None:
    if guard and kind != "film":
        raise DesignError(Problem("--guard", kind, "is a film option (the plenum has its guard)"))


def _checks(kind: str, level: int, jobs: int, p_ambient: float, pressures: list[float]) -> None:
    from podsim.cfd.openfoam.foam import have_openfoam
    from podsim.cfd.studies.liftmap import KINDS

    if kind not in KINDS:
        raise DesignError(Problem("--kind", kind, f"must be one of {', '.join(KINDS)}"))
    if not 1 <= level <= 4:
        raise DesignError(Problem("--level", level, "must be 1, 2, 3 or 4"))
    if jobs < 1:
        raise DesignError(Problem("--jobs", jobs, "must be >= 1"))
    low = [p for p in pressures if p <= p_ambient]
    if low:
        raise DesignError(Problem("--p-supply", low[0],
                                  f"must exceed the tube pressure ({p_ambient:g} Pa)"))
    if not have_openfoam():
        raise CfdInputError("OpenFOAM not found (blockMesh, rhoSimpleFoam and "
                            "/usr/share/openfoam/etc/bashrc); install the Debian package "
                            "'openfoam'")


def _geometry(design: str) -> Any:
    from podsim.design import Intent, load
    from podsim.design.schema import PlenumGeometry
    from podsim.sizing import size

    obj = load(design)
    explicit = size(obj) if isinstance(obj, Intent) else obj
    pads = [p for p in explicit.pads.values() if isinstance(p, PlenumGeometry)]
    if not pads:
        raise DesignError(Problem("--design", design, "has no plenum pad to build a case from"))
    return pads[0], explicit.tube


def _write_json(path: Path, data: Any) -> None:
    write_atomic(path, data)


@app.command("case")
@_friendly
def case_cmd(
    p_supply: Annotated[str, typer.Option("--p-supply", help="Supply pressure, e.g. '9.58 kPa'.")]
    = "9.58 kPa",
    gap: Annotated[str, typer.Option("--gap", help="Air gap, e.g. '1 mm'.")] = "1 mm",
    kind: KindOpt = "plenum",
    level: LevelOpt = 1,
    iterations: Annotated[int, typer.Option("--iterations", help="Solver iterations (max).")]
    = 0,
    design: DesignOpt = "industrial-pod",
    jobs: JobsOpt = 1,
    out_path: OutOpt = None,
    as_json: JsonOpt = False,
    cache_dir: CacheOpt = DEFAULT_CACHE,
    timeout: TimeoutOpt = "10 min",
    keep: KeepOpt = False,
    init_level: Annotated[int, typer.Option(
        "--init-level", help="Plenum: initialise from this coarser level's solution.")] = 0,
    guard: GuardOpt = False,
) -> None:
    """Run one case: lift, mass flow in/out, pressures, convergence status and reason."""
    from podsim.cfd.openfoam.runner import run_cases
    from podsim.cfd.studies.liftmap import map_specs

    ps = positive_quantity("--p-supply", p_supply, "pressure")
    h = positive_quantity("--gap", gap, "length")
    _range("--gap", gap, [h], MAX_GAP, "5 mm")
    _range("--p-supply", p_supply, [ps], MAX_SUPPLY, "100 kPa")
    limit = positive_quantity("--timeout", timeout, "time")
    geom, tube = _geometry(design)
    _checks(kind, level, jobs, tube.pressure, [ps])
    _guard_check(kind, guard)
    if iterations < 0:
        raise DesignError(Problem("--iterations", iterations, "must be >= 0 (0: default)"))
    if init_level and (kind != "plenum" or not 1 <= init_level < level):
        raise DesignError(Problem("--init-level", init_level,
                                  "plenum only, and from 1 to --level - 1"))
    spec = map_specs(kind, [ps], [h], level=level, p_ambient=tube.pressure, geometry=geom,
                     guard=guard)[0]
    if iterations:
        spec = type(spec)(**{**spec.params(), "iterations": iterations})
    if init_level:
        spec = type(spec)(**{**spec.params(), "init_level": init_level})
    res = run_cases([spec], jobs=1, cache_dir=cache_dir, timeout=limit, progress=not as_json,
                    keep=keep)[0]
    data = {"case": spec.params(), **res.to_dict(), "mass_imbalance": res.mass_imbalance}
    if out_path is not None:
        _write_json(out_path, data)
    if as_json:
        sys.stdout.write(dumps(data))
        return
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
    out.print(table)
    out.print(f"{res.status}: {res.reason}" + (" (cached)" if res.cached else ""),
              highlight=False, markup=False)


@app.command("map")
@_friendly
def map_cmd(
    pressures: Annotated[str, typer.Option("--pressures", help="Supply pressures, comma list.")]
    = "6 kPa,8 kPa,10 kPa,12 kPa,14 kPa",
    gaps: Annotated[str, typer.Option("--gaps", help="Gaps, comma list.")]
    = "0.5 mm,0.7 mm,0.9 mm,1.1 mm,1.3 mm,1.5 mm",
    kind: KindOpt = "plenum",
    level: LevelOpt = 1,
    degree: Annotated[int, typer.Option("--degree", help="Fit degree (MODEL.md §3b).")] = 2,
    design: DesignOpt = "industrial-pod",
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

    ``--out`` is written only when every case has finished (atomically); failed or
    unconverged points are kept in the table with their reason and never fitted.
    """
    from podsim.cfd.openfoam.runner import Criteria, run_cases
    from podsim.cfd.studies.liftmap import build_map, map_specs, provenance

    p_list = _list("--pressures", pressures, "pressure")
    h_list = _list("--gaps", gaps, "length")
    _range("--gaps", gaps, h_list, MAX_GAP, "5 mm")
    _range("--pressures", pressures, p_list, MAX_SUPPLY, "100 kPa")
    limit = positive_quantity("--timeout", timeout, "time")
    geom, tube = _geometry(design)
    _checks(kind, level, jobs, tube.pressure, p_list)
    _guard_check(kind, guard)
    if not 1 <= degree <= 4:
        raise DesignError(Problem("--degree", degree, "must be 1 to 4"))
    specs = map_specs(kind, p_list, h_list, level=level, p_ambient=tube.pressure, geometry=geom,
                      guard=guard)
    results = run_cases(specs, jobs=jobs, cache_dir=cache_dir, timeout=limit,
                        progress=not as_json, keep=keep, retry_failed=retry_failed)
    command = "podsim cfd map " + " ".join(
        [f"--kind {kind}", f"--pressures {shlex.quote(pressures)}",
         f"--gaps {shlex.quote(gaps)}", f"--level {level}", f"--degree {degree}",
         f"--design {shlex.quote(design)}", f"--jobs {jobs}", f"--timeout {shlex.quote(timeout)}"]
        + (["--guard"] if guard else [])
        + ([f"--out {shlex.quote(str(out_path))}"] if out_path else []))
    settings = {"timeout_s": limit, "degree": degree,
                "criteria": asdict(specs[0].criteria(Criteria())),
                "solver_settings": "cushion.md B2 "
                    "(podsim.cfd.openfoam.foam.write_solution/_schemes)"}
    report = build_map(kind, specs, results, degree=degree,
                       provenance=provenance(command, specs, results, settings))
    doc = report.to_dict()
    if out_path is not None:
        _write_json(out_path, doc)
    if as_json:
        sys.stdout.write(dumps(doc))
        return
    _print_map(report)


def _print_map(report: Any) -> None:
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
    out.print(table)
    if report.fit is not None:
        out.print(f"fit (degree {report.fit.degree}, {len(report.converged)} points): rms "
                  f"{100 * report.fit.rms_relative_error:.2f} %, max "
                  f"{100 * report.fit.max_relative_error:.2f} %", highlight=False)
    else:
        out.print("no fit: too few converged points", highlight=False)
    for p in report.points:
        if p["status"] != "converged":
            out.print(f"  {p['p_supply'] / 1e3:g} kPa, {p['gap'] * 1e3:g} mm: {p['status']}: "
                      f"{p['reason']}", highlight=False, markup=False)


def _mount_shapes() -> None:
    from podsim.cli.cfd_shapes import shapes

    app.command("shapes")(_friendly(shapes))


_mount_shapes()
