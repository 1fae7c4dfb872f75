"""The ``podsim`` command line: parses, calls the public API, prints. No physics here."""

from __future__ import annotations

import json
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from functools import wraps
from pathlib import Path
from typing import Annotated, Any, TypeVar

import typer
from rich.console import Console
from rich.table import Table
from rich.text import Text

from podsim.api import explicit as load_explicit
from podsim.cli.cfd import app as cfd_app
from podsim.cli.show import print_equilibrium, print_modes, print_run
from podsim.cli.verify import verify_command
from podsim.core.errors import DesignError, PodsimError, Problem, SolverError
from podsim.core.jsonsafe import dumps

app = typer.Typer(help="podsim: levitation and vibration dynamics of hyperloop pods.",
                  no_args_is_help=True, add_completion=False, pretty_exceptions_enable=False)
design_app = typer.Typer(help="Design files: show, validate, size.", no_args_is_help=True)
app.add_typer(design_app, name="design")
app.add_typer(cfd_app, name="cfd")
app.command("verify")(verify_command)

# Wide tables when piped (rich would fold them to 80 columns).
out = Console(width=None if sys.stdout.isatty() else 140)
err = Console(stderr=True, width=None if sys.stderr.isatty() else 140)
DEFAULT_DESIGN = "industrial-pod"
F = TypeVar("F", bound=Callable[..., Any])

DesignArg = Annotated[str, typer.Argument(help="Preset name or TOML file (design or intent).")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Machine-readable output.")]


def _friendly(func: F) -> F:
    """Turn podsim's own errors into a message and an exit code (2 input, 3 solver)."""

    @wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return func(*args, **kwargs)
        except DesignError as exc:
            _fail("error: ", exc)
            raise typer.Exit(2) from None
        except SolverError as exc:
            _fail("solver error: ", exc)
            raise typer.Exit(3) from None
        except PodsimError as exc:
            _fail("error: ", exc)
            raise typer.Exit(2) from None

    return wrapper  # type: ignore[return-value]


def _fail(prefix: str, exc: Exception) -> None:
    # Text, not markup: messages contain "[mass]" and the like.
    err.print(Text.assemble((prefix, "bold red"), str(exc)), highlight=False)


def print_json(data: Any) -> None:
    sys.stdout.write(dumps(data))


def _fmt(value: Any) -> str:
    if isinstance(value, bool) or value is None:
        return str(value)
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


@design_app.command("list")
def design_list() -> None:
    """List the built-in presets."""
    from podsim.design import preset_names

    for name in preset_names():
        out.print(name)


@design_app.command("show")
@_friendly
def design_show(design: DesignArg, as_json: JsonOpt = False) -> None:
    """Show a preset or file with every value in SI units and its source note."""
    from podsim.design import design_hash, dumps, load, to_dict

    obj = load(design)
    if as_json:
        print_json({"sha256": design_hash(obj), **to_dict(obj)})
        return
    out.print(dumps(obj), markup=False, highlight=False)
    if obj.notes:
        table = Table(title="Sources and reasons", show_lines=False)
        table.add_column("field")
        table.add_column("note")
        for key, note in obj.notes.items():
            table.add_row(key, note)
        out.print(table)


@design_app.command("validate")
@_friendly
def design_validate(design: DesignArg) -> None:
    """Validate a design or intent file; exit code 2 names every broken rule."""
    from podsim.design import design_hash, load

    obj = load(design)
    out.print(f"valid {obj.kind} '{obj.name}' (sha256 {design_hash(obj)[:16]}...)",
              highlight=False)


@design_app.command("size")
@_friendly
def design_size(
    intent: DesignArg,
    output: Annotated[Path, typer.Option("-o", "--output", help="Explicit design to write.")],
) -> None:
    """Size a design intent into an explicit design file."""
    from podsim.design import Intent, load, save
    from podsim.sizing import size

    obj = load(intent)
    if not isinstance(obj, Intent):
        raise DesignError(Problem("intent", intent, "is an explicit design, not an intent"))
    design = size(obj)
    save(design, output)
    out.print(f"wrote {output}", highlight=False)


@app.command("size")
@_friendly
def size_cmd(design: DesignArg = DEFAULT_DESIGN, as_json: JsonOpt = False) -> None:
    """Preliminary sizing: pressures, air flow, magnet arrays, load shares (MODEL.md §5)."""
    from podsim.sizing import report

    explicit, intent = load_explicit(design)
    rep = report(explicit, intent)
    if as_json:
        print_json(rep.to_dict())
        return
    table = Table(title=f"Sizing of '{explicit.name}'")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_column("unit")
    for row in rep.rows:
        table.add_row(row.label, _fmt(row.value), row.unit)
    out.print(table)
    for w in rep.warnings:
        out.print(Text.assemble(("warning: ", "yellow"), w), highlight=False)


def _at_speed(explicit: Any, speed: str | None) -> Any:
    """The design at an off-design speed given on the command line."""
    from podsim.core.units import parse_quantity

    if speed is None:
        return explicit
    try:
        return explicit.replace({"operating.speed": parse_quantity(speed, "speed")})
    except ValueError as exc:  # DesignError is a ValueError too
        rule = "; ".join(p.rule for p in exc.problems) if isinstance(exc, DesignError) \
            else str(exc)
        raise DesignError(Problem("--speed", speed, rule)) from None


def _with_changes(explicit: Any, settings: list[str] | None) -> Any:
    """The design with ``--set PATH=VALUE`` changes (values as JSON, else as text, so unit
    strings such as '5 MN/m' work)."""
    if not settings:
        return explicit
    changes: dict[str, object] = {}
    for item in settings:
        path, sep, raw = item.partition("=")
        if not sep or not path.strip():
            raise DesignError(Problem("--set", item, "must be PATH=VALUE, e.g. drive.mode=coupled"))
        try:
            changes[path.strip()] = json.loads(raw)
        except json.JSONDecodeError:
            changes[path.strip()] = raw.strip()
    return explicit.replace(changes)


SetOpt = Annotated[list[str] | None, typer.Option(
    "--set", help="Change a field of the explicit design: PATH=VALUE, e.g. "
                  "--set drive.mode=coupled --set 'drive.stiffness=5 MN/m'. Repeatable.")]
SpeedOpt = Annotated[str | None, typer.Option(
    "--speed", help="Off-design speed, e.g. '100 km/h' (default: the design's).")]


@app.command("equilibrium")
@_friendly
def equilibrium_cmd(
    design: DesignArg = DEFAULT_DESIGN,
    as_json: JsonOpt = False,
    speed: SpeedOpt = None,
    settings: SetOpt = None,
) -> None:
    """Static equilibrium with the nonlinear force laws, and each element's linearisation."""
    from podsim.equilibrium import solve

    eq = solve(_at_speed(_with_changes(load_explicit(design)[0], settings), speed))
    data = eq.to_dict()
    if as_json:
        print_json(data)
        return
    print_equilibrium(data)


@app.command("modes")
@_friendly
def modes_cmd(
    design: DesignArg = DEFAULT_DESIGN,
    model: Annotated[str, typer.Option("--model", help="View: 3dof, 4dof or 7dof.")] = "3dof",
    as_json: JsonOpt = False,
    speed: SpeedOpt = None,
    settings: SetOpt = None,
    geometric: Annotated[bool, typer.Option(
        "--geometric/--no-geometric",
        help="Include the stiffness of the static forces turning with the body.")] = True,
) -> None:
    """Natural frequencies, damping ratios and mode shapes of a vibration model."""
    from podsim.analysis.modal import modes
    from podsim.models.views import build

    explicit = _at_speed(_with_changes(load_explicit(design)[0], settings), speed)
    result = modes(build(explicit, model, geometric=geometric))
    data = result.to_dict()
    if as_json:
        print_json(data)
        return
    print_modes(data)


@app.command("simulate")
@_friendly
def simulate_cmd(
    design: DesignArg = DEFAULT_DESIGN,
    model: Annotated[str, typer.Option("--model", help="View: 3dof, 4dof or 7dof.")] = "7dof",
    profile: Annotated[str, typer.Option(
        "--profile", help="cruise, constant, linear, scurve, or a CSV file (time, accel).")
    ] = "constant",
    mean_accel: Annotated[str | None, typer.Option(
        "--mean-accel", help="Mean acceleration over the maneuver, e.g. 0.5g or '4.9 m/s^2' "
                             "[default: 0.5g].")] = None,
    duration: Annotated[str | None, typer.Option(
        "--duration", help="Maneuver length T, e.g. 10s [default: 10 s].")] = None,
    braking: Annotated[bool, typer.Option("--braking", help="Brake instead of accelerate.")
                       ] = False,
    jerk: Annotated[str | None, typer.Option(
        "--jerk", help="S-curve jerk limit [default: 2.5 m/s^3].")] = None,
    t_end: Annotated[str | None, typer.Option(
        "--t-end", help="Simulated time [default: 1.5 T].")] = None,
    dt: Annotated[str | None, typer.Option(
        "--dt", help="Output step [default: 20 samples per period of the highest mode].")
    ] = None,
    solver: Annotated[str | None, typer.Option(
        "--solver", help="exact (expm, first-order hold), ode (solve_ivp Radau) or lsoda "
                         "[default: exact; lsoda with --nonlinear].")] = None,
    nonlinear: Annotated[bool, typer.Option(
        "--nonlinear", help="Keep the cushion and EDS force laws (large gap changes, speed "
                            "changes); stops at a touchdown.")] = False,
    out_dir: Annotated[Path | None, typer.Option(
        "--out", help="Write results.nc, results.csv and summary.json here.")] = None,
    as_json: JsonOpt = False,
    speed: SpeedOpt = None,
    settings: SetOpt = None,
) -> None:
    """Response of a vibration model to an accelerating or braking maneuver (MODEL.md §9)."""
    from podsim.analysis.simulation import run, warnings
    from podsim.core.files import check_folder
    from podsim.models.nonlinear import build_nonlinear
    from podsim.models.views import build

    if out_dir is not None:
        check_folder(out_dir)
    explicit = _at_speed(_with_changes(load_explicit(design)[0], settings), speed)
    prof = _profile(profile, mean_accel, duration, braking, jerk)
    names = {"model": "--model", "dt": "--dt", "t_end": "--t-end", "solver": "--solver"}
    with _options_named(names):
        lm = build_nonlinear(explicit, model) if nonlinear else build(explicit, model)
        ds, entry = run(lm, prof, t_end=_time("--t-end", t_end), dt=_time("--dt", dt),
                        solver=solver)
    data = _run_summary(explicit, entry, ds)
    data["warnings"] = warnings([entry])
    if out_dir is not None:
        _write_run(out_dir, ds, data)
    if as_json:
        print_json(data)
        return
    print_run(data)
    if out_dir is not None:
        out.print(f"written to {out_dir}/ (results.nc, results.csv, summary.json)",
                  highlight=False)


def _time(option: str, value: str | None) -> float | None:
    from podsim.core.units import parse_quantity

    if value is None:
        return None
    try:
        return parse_quantity(value, "time")
    except ValueError as exc:
        raise DesignError(Problem(option, value, str(exc))) from None


def _profile(kind: str, mean_accel: str | None, duration: str | None, braking: bool,
             jerk: str | None) -> Any:
    from podsim.analysis import maneuvers
    from podsim.core.units import parse_acceleration, parse_quantity

    if kind not in maneuvers.STANDARD:
        if not kind.lower().endswith(".csv"):
            raise DesignError(Problem("--profile", kind, "must be one of "
                                      f"{', '.join(maneuvers.STANDARD)} or a .csv file"))
        for option, value in (("--mean-accel", mean_accel), ("--duration", duration),
                              ("--jerk", jerk)):
            if value is not None:
                raise DesignError(Problem(option, value, "does not apply to a CSV profile "
                                          "(the file gives a(t) and its duration)"))
        return maneuvers.table(Path(kind), braking=braking)
    try:
        mean = (parse_acceleration(mean_accel) if mean_accel is not None
                else maneuvers.DEFAULT.mean_accel)
    except ValueError as exc:
        raise DesignError(Problem("--mean-accel", mean_accel, str(exc))) from None
    if mean < 0:
        raise DesignError(Problem("--mean-accel", mean_accel, "must be >= 0; use --braking "
                                  "to brake"))
    length = _time("--duration", duration)
    try:
        j = parse_quantity(jerk, "jerk") if jerk is not None else maneuvers.DEFAULT_JERK
    except ValueError as exc:
        raise DesignError(Problem("--jerk", jerk, str(exc))) from None
    with _options_named({"mean_accel": "--mean-accel", "duration": "--duration",
                         "jerk": "--jerk"}):
        return maneuvers.standard(kind, mean, maneuvers.DEFAULT.duration if length is None
                                  else length, braking, j)


@contextmanager
def _options_named(names: dict[str, str]) -> Iterator[None]:
    """Report the library's parameter names as the command-line options the user typed."""
    try:
        yield
    except DesignError as exc:
        raise DesignError([Problem(names.get(p.field, p.field), p.value, p.rule)
                           for p in exc.problems]) from None


def _run_summary(explicit: Any, entry: dict[str, Any], ds: Any) -> dict[str, Any]:
    from podsim.core.provenance import podsim_version
    from podsim.design import design_hash

    return {"podsim_version": podsim_version(),
            "design": {"name": explicit.name, "sha256": design_hash(explicit)},
            "settings": json.loads(ds.attrs["settings"]), "maneuver": entry}


def _write_run(out_dir: Path, ds: Any, data: dict[str, Any]) -> None:
    from podsim.analysis.export import csv_text, to_netcdf
    from podsim.core.files import write_folder

    write_folder(out_dir, {"results.nc": lambda p: to_netcdf(ds, p),
                           "results.csv": csv_text(ds), "summary.json": dumps(data)})


@app.command("study")
@_friendly
def study_cmd(
    design: Annotated[str, typer.Option("--design", help="Preset or file.")] = DEFAULT_DESIGN,
    out_dir: Annotated[Path, typer.Option("--out", help="Output folder.")] = Path("results"),
) -> None:
    """The main job on a design: sizing, equilibrium, stiffness, 3-DOF and 7-DOF modes, eight
    maneuvers (accelerating and braking x cruise, constant, linear, S-curve at 0.5 g mean over
    10 s), the paper's claims 4-6, figures and an HTML report, written to --out."""
    from podsim.study import run_study

    run_study(design, out_dir, console=out)


def main() -> None:
    app()


if __name__ == "__main__":
    main()
