"""The ``podsim`` command line: parses, calls the library, prints. No physics here.

Every command is a plain function below (or in :mod:`podsim.cli.cfd`,
:mod:`podsim.cli.cfd_shapes`, :mod:`podsim.cli.verify`, :mod:`podsim.cli.check`), registered
in one table at the end of this module under the one error handler
:func:`podsim.cli.common.command`. The library is imported inside the commands, so ``podsim
--help`` loads neither numpy nor scipy.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from podsim.cli import cfd, cfd_shapes, check, common, envelope, stability, sweep, verify
from podsim.cli.common import say, warn
from podsim.core.errors import ArgumentError, Problem

if TYPE_CHECKING:
    from podsim.design.schema import Design

DEFAULT_DESIGN = "industrial-pod"

DesignArg = Annotated[str, typer.Argument(
    help="Preset name (podsim design list) or TOML file, design or intent.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Machine-readable output on stdout "
                                                      "(errors as JSON on stderr).")]
SetOpt = Annotated[list[str] | None, typer.Option(
    "--set", help="Change a field of the explicit design: PATH=VALUE, e.g. "
                  "--set drive.mode=coupled --set 'drive.stiffness=5 MN/m'; repeatable "
                  "(default: no change).")]
SpeedOpt = Annotated[str | None, typer.Option(
    "--speed", help="Off-design speed: a bare number is m/s, or e.g. '100 km/h' "
                    "(default: the design's).")]
ModelOpt = Annotated[str, typer.Option("--model", help="View: 3dof, 4dof or 7dof.")]
CushionsOpt = Annotated[str, typer.Option(
    "--cushions", help="dynamic (the cushions' pressure states: their stiffness and damping "
                       "at every frequency) or quasi-static (static stiffness and "
                       "low-frequency damping); linear models only.")]

#: The library's maneuver and run parameters, as the options that set them.
RUN_OPTIONS = {"profile": "--profile", "mean_accel": "--mean-accel", "duration": "--duration",
               "jerk": "--jerk", "t_end": "--t-end", "dt": "--dt", "solver": "--solver",
               "model": "--model", "t_end/dt": "--t-end/--dt", "braking": "--braking",
               "cushions": "--cushions"}


# ---- design files -------------------------------------------------------------------------

def design_list() -> None:
    """List the built-in presets."""
    from podsim.design import preset_names

    for name in preset_names():
        say(name)


def design_show(design: DesignArg, as_json: JsonOpt = False) -> None:
    """Print a preset or file as TOML, every value in SI units with its source note.

    The output is the design file itself (valid TOML, the same as ``podsim design export``);
    the notes table and the hint go to stderr.
    """
    import sys

    from podsim import api
    from podsim.design import design_hash, dumps, to_dict

    obj = api.load(design)
    if as_json:
        common.print_json({"sha256": design_hash(obj), **to_dict(obj)})
        return
    sys.stdout.write(dumps(obj))
    sys.stdout.flush()
    if obj.notes:
        from rich.table import Table

        table = Table(title="Sources and reasons (the notes table of the file)")
        table.add_column("field")
        table.add_column("note")
        for key, note in obj.notes.items():
            table.add_row(key, note)
        common.err().print(table)
    common.err().print(f"to save it as a file: podsim design export {design} -o FILE.toml",
                       markup=False, highlight=False)


def design_export(
    design: DesignArg,
    output: Annotated[str, typer.Option("-o", "--output", help="The TOML file to write.")],
) -> None:
    """Write a preset or file as a TOML file that loads to the same design (same sha256)."""
    from podsim import api
    from podsim.design import design_hash, save

    target = common.out_file("-o", output)
    assert target is not None
    obj = api.load(design)
    save(obj, target, "-o")
    say(f"wrote {obj.kind} '{obj.name}' to {target} (sha256 {design_hash(obj)[:16]}...)")


def design_validate(design: DesignArg, as_json: JsonOpt = False) -> None:
    """Check a design or intent: every rule of the file, and the physics (an intent must
    size, a design must levitate and fit its tube). Exit code 2 names every broken rule."""
    from podsim import api
    from podsim.design import design_hash

    obj = api.validate(design)
    digest = design_hash(obj)
    if as_json:
        common.print_json({"valid": True, "kind": obj.kind, "name": obj.name, "sha256": digest})
        return
    say(f"valid {obj.kind} '{obj.name}' (sha256 {digest[:16]}...)")


def design_size(
    intent: DesignArg,
    output: Annotated[str, typer.Option("-o", "--output", help="Explicit design to write.")],
) -> None:
    """Size a design intent into an explicit design file."""
    from podsim import api
    from podsim.design import Intent, save

    target = common.out_file("-o", output)
    assert target is not None
    obj = api.load(intent)
    if not isinstance(obj, Intent):
        raise ArgumentError(Problem("INTENT", intent, "is an explicit design, not an intent"))
    save(api.size(obj), target, "-o")
    say(f"wrote {target}")


# ---- one design: sizing, statics, modes ---------------------------------------------------

def _changes(settings: list[str] | None) -> dict[str, object]:
    """``--set PATH=VALUE`` items as changes (values as JSON, else as text, so unit strings
    such as '5 MN/m' work); a path given twice keeps its last value, with a warning."""
    changes: dict[str, object] = {}
    for item in settings or []:
        path, sep, raw = item.partition("=")
        path = path.strip()
        if not sep or not path:
            raise ArgumentError(Problem("--set", item, "must be PATH=VALUE, e.g. "
                                        "drive.mode=coupled"))
        try:
            value: object = json.loads(raw)
        except json.JSONDecodeError:
            value = raw.strip()
        if path in changes:
            warn(f"--set {path} is given more than once; the last value, {raw.strip()!r}, "
                 "is used")
        changes[path] = value
    return changes


def _design(design: str, settings: list[str] | None = None, speed: str | None = None
            ) -> Design:
    """The explicit design (an intent is sized) with the ``--set`` and ``--speed`` changes."""
    from podsim import api

    changes = _changes(settings)
    if speed is not None:
        if "operating.speed" in changes:
            warn("--speed overrides --set operating.speed")
        changes["operating.speed"] = common.quantity("--speed", speed, "speed")
    explicit = api.size(design)
    if not changes:
        return explicit
    with common.options_named({"operating.speed": "--speed"} if speed is not None else {}):
        return explicit.replace(changes)


def size_cmd(design: DesignArg = DEFAULT_DESIGN, as_json: JsonOpt = False) -> None:
    """Preliminary sizing: pressures, air flow, magnet arrays, load shares."""
    from podsim import api
    from podsim.sizing import report

    explicit, intent = api.explicit(design)
    rep = report(explicit, intent)
    if as_json:
        common.print_json(rep.to_dict())
        return
    from rich.table import Table

    table = Table(title=f"Sizing of '{explicit.name}'")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_column("unit")
    for row in rep.rows:
        value = f"{row.value:.6g}" if isinstance(row.value, float) else str(row.value)
        table.add_row(row.label, value, row.unit)
    common.out().print(table)
    for w in rep.warnings:
        warn(w)


def equilibrium_cmd(design: DesignArg = DEFAULT_DESIGN, as_json: JsonOpt = False,
                    speed: SpeedOpt = None, settings: SetOpt = None) -> None:
    """Static equilibrium with the nonlinear force laws, and each element's linearisation."""
    from podsim import api

    eq = api.solve_equilibrium(_design(design, settings, speed))
    if as_json:
        common.print_json(eq.to_dict())
        return
    from podsim.cli.show import print_equilibrium

    print_equilibrium(eq)


def modes_cmd(
    design: DesignArg = DEFAULT_DESIGN,
    model: ModelOpt = "3dof",
    as_json: JsonOpt = False,
    speed: SpeedOpt = None,
    settings: SetOpt = None,
    geometric: Annotated[bool, typer.Option(
        "--geometric/--no-geometric",
        help="Include the stiffness of the static forces turning with the body.")] = True,
    cushions: CushionsOpt = "dynamic",
) -> None:
    """Natural frequencies, damping ratios and mode shapes of a vibration model."""
    from podsim import api
    from podsim.models.scope import scope

    explicit = _design(design, settings, speed)
    with common.options_named({"model": "--model", "cushions": "--cushions"}):
        lm = api.linear_model(explicit, model, geometric=geometric, cushions=cushions)
    result = api.modes(lm)
    if as_json:
        common.print_json({**result.to_dict(), "scope": scope(lm)})
        return
    from podsim.cli.show import print_modes

    say(scope(lm))
    print_modes(result)


# ---- maneuvers ----------------------------------------------------------------------------

def simulate_cmd(
    design: DesignArg = DEFAULT_DESIGN,
    model: ModelOpt = "7dof",
    profile: Annotated[str, typer.Option(
        "--profile", help="cruise, constant, linear, scurve, or a CSV file with a header "
                          "giving units, e.g. 'time [s], accel [g]'.")] = "constant",
    mean_accel: Annotated[str | None, typer.Option(
        "--mean-accel", help="Mean acceleration over the maneuver: a bare number is m/s^2, "
                             "or e.g. 0.5g, '4.9 m/s^2' (default: 0.5g).")] = None,
    duration: Annotated[str | None, typer.Option(
        "--duration", help="Maneuver length T: a bare number is s, or e.g. '10 s' "
                           "(default: 10 s).")] = None,
    braking: Annotated[bool, typer.Option("--braking", help="Brake instead of accelerate.")
                       ] = False,
    jerk: Annotated[str | None, typer.Option(
        "--jerk", help="S-curve jerk limit: a bare number is m/s^3 (default: 2.5 m/s^3).")
    ] = None,
    t_end: Annotated[str | None, typer.Option(
        "--t-end", help="Simulated time: a bare number is s (default: 1.5 T).")] = None,
    dt: Annotated[str | None, typer.Option(
        "--dt", help="Output step: a bare number is s (default: 20 samples per period of "
                     "the highest mode, at most 10 ms).")] = None,
    solver: Annotated[str | None, typer.Option(
        "--solver", help="exact (expm, first-order hold), ode (solve_ivp Radau) or lsoda "
                         "(default: exact; lsoda with --nonlinear).")] = None,
    nonlinear: Annotated[bool, typer.Option(
        "--nonlinear", help="Keep the cushion and EDS force laws (large gap changes, speed "
                            "changes); stops at a touchdown.")] = False,
    out_dir: Annotated[str | None, typer.Option(
        "--out", help="Results folder: results.nc, results.csv, summary.json; an earlier "
                      "podsim results folder there is replaced (default: none).")] = None,
    keep: Annotated[str, typer.Option(
        "--keep", help="What --out keeps of the run: summary (the measures), signals "
                       "(displacements, gaps and the profile over time) or full (every trace; "
                       "2-4 MB of compressed NetCDF for 15 s at 1 ms).")] = "signals",
    csv: Annotated[bool, typer.Option(
        "--csv", help="Also write results.csv: what --keep keeps, as text (about 10 MB for "
                      "signals and 22 MB for full traces of 15 s at 1 ms).")] = False,
    allow_unstable: Annotated[bool, typer.Option(
        "--allow-unstable", help="Run an unstable operating point anyway (it is refused "
                                 "otherwise, naming its growing modes); the result is marked "
                                 "unstable.")] = False,
    near_contact: Annotated[float, typer.Option(
        "--near-contact", help="Warn when a gap falls below this share of its trim gap "
                               "(a run that keeps its gaps open is then 'near contact', not "
                               "'clear').")] = 0.2,
    as_json: JsonOpt = False,
    speed: SpeedOpt = None,
    settings: SetOpt = None,
    cushions: CushionsOpt = "dynamic",
) -> None:
    """Response of a vibration model to an accelerating or braking maneuver. The operating
    point's eigenvalues are checked first."""
    from podsim import api
    from podsim.analysis import maneuvers, runinfo
    from podsim.analysis.export import KEEP
    from podsim.analysis.passengers import cabin_points
    from podsim.analysis.simulation import entry

    if keep not in KEEP:
        raise ArgumentError(Problem("--keep", keep, f"must be one of {', '.join(KEEP)}"))

    out_path = common.out_folder("--out", out_dir)
    j = common.maybe_quantity("--jerk", jerk, "jerk")
    end = common.maybe_quantity("--t-end", t_end, "time")
    step = common.maybe_quantity("--dt", dt, "time")
    with common.options_named(RUN_OPTIONS):
        prof = maneuvers.profile(profile, mean_accel=common.maybe_acceleration(
            "--mean-accel", mean_accel), duration=common.maybe_quantity(
            "--duration", duration, "time"), jerk=j, braking=braking)
    common.warn_problems(maneuvers.unused_settings([prof.kind], prof.duration, jerk=j,
                                                   t_end=end), RUN_OPTIONS)
    explicit = _design(design, settings, speed)
    with common.options_named(RUN_OPTIONS):
        lm = api.nonlinear_model(explicit, model) if nonlinear \
            else api.linear_model(explicit, model, cushions=cushions)
        large = runinfo.check_output_size(runinfo.output_estimate(lm, prof, end, step))
        if large:
            warn(large)
        ds = api.simulate(lm, prof, t_end=end, dt=step, solver=solver,
                          allow_unstable=allow_unstable, passengers=cabin_points(explicit))
    with common.options_named({"near_contact": "--near-contact"}):
        found = entry(ds, prof, near_contact)
    data = runinfo.run_record(ds, found)
    if out_path is not None:
        _write_run(out_path, ds, data, keep, csv)
    if as_json:
        common.print_json(data)
        return
    from podsim.cli.show import print_run

    print_run(found)
    if out_path is not None:
        say(f"written to {out_path}/ (results.nc{', results.csv' if csv else ''}, summary.json)")


def _write_run(out_dir: Path, ds: Any, data: dict[str, Any], keep: str, csv: bool) -> None:
    from podsim.analysis.export import csv_text, write_results
    from podsim.core.files import write_folder
    from podsim.core.jsonsafe import dumps

    files: dict[str, Any] = {"results.nc": lambda p: write_results(ds, p, keep=keep),
                             "summary.json": dumps(data)}
    if csv:
        files["results.csv"] = csv_text(ds, keep=keep)
    write_folder(out_dir, files)


#: StudySettings' fields as the options that set them.
STUDY_OPTIONS = {"mean_accel": "--mean-accel", "duration": "--duration", "t_end": "--t-end",
                 "jerk": "--jerk", "profiles": "--profiles", "directions": "--directions",
                 "skip": "--skip", "jobs": "--jobs", "keep": "--keep", "twin": "--twin",
                 "allow_unstable": "--allow-unstable"}


def study_cmd(
    design: Annotated[str | None, typer.Argument(
        help="Preset name or TOML file, design or intent (default: industrial-pod).",
        show_default=False)] = None,
    out_dir: Annotated[str, typer.Option(
        "--out", help="Results folder: new, empty, or an earlier podsim results folder "
                      "(replaced whole).")] = "results",
    mean_accel: Annotated[str | None, typer.Option(
        "--mean-accel", help="Mean acceleration of every maneuver: a bare number is m/s^2, "
                             "or e.g. 0.5g (default: 0.5g).")] = None,
    duration: Annotated[str | None, typer.Option(
        "--duration", help="Maneuver length T: a bare number is s (default: 10 s).")] = None,
    t_end: Annotated[str | None, typer.Option(
        "--t-end", help="Simulated time: a bare number is s (default: 15 s).")] = None,
    jerk: Annotated[str | None, typer.Option(
        "--jerk", help="S-curve jerk limit: a bare number is m/s^3 (default: 2.5 m/s^3).")
    ] = None,
    profiles: Annotated[str, typer.Option(
        "--profiles", help="Profiles to run, comma-separated.")
    ] = "cruise,constant,linear,scurve",
    directions: Annotated[str, typer.Option(
        "--directions", help="Directions to run, comma-separated.")] = "accelerating,braking",
    skip: Annotated[str, typer.Option(
        "--skip", help="Parts to leave out, comma-separated: nonlinear, verification, "
                       "figures, ride (rough guideways), stability (across speed), speed "
                       "(speed-varying EDS) (default: none).", show_default=False)] = "",
    jobs: Annotated[int | None, typer.Option(
        "--jobs", help="Processes working at once (default: 2, 1 on a one-core machine).",
        show_default=False)] = None,
    keep: Annotated[str, typer.Option(
        "--keep", help="What to write of the runs: summary, signals or full.")] = "summary",
    twin: Annotated[str | None, typer.Option(
        "--twin", help="The same pod with the other cushion law (preset or file; 'auto': a "
                       "preset's built-in twin), measured for the verdict's cushion-model "
                       "uncertainty; its maneuvers take minutes (default: none).")] = None,
    allow_unstable: Annotated[bool, typer.Option(
        "--allow-unstable", help="Run an unstable operating point anyway (refused otherwise, "
                                 "naming its growing modes); the runs are marked unstable.")
    ] = False,
    cache: Annotated[bool, typer.Option(
        "--cache/--no-cache", help="Read and store the MuJoCo and sympy verification in the "
                                   "cache folder ($PODSIM_CACHE_DIR, else the user's cache "
                                   "folder), keyed by design, code and engine versions.")
    ] = True,
    design_option: Annotated[str | None, typer.Option(
        "--design", hidden=True, help="Deprecated: give the design as the first argument.")
    ] = None,
) -> None:
    """The main job on a design: sizing, equilibrium, stiffness, 3-DOF and 7-DOF modes, the
    maneuvers (each direction x each profile), the paper's claims 4-6, the check against
    MuJoCo and a symbolic model, the verdict (is the pod fit to run?), figures and an HTML
    report that opens with the verdict, written to --out."""
    from podsim.analysis import maneuvers
    from podsim.study import StudySettings, run_study

    if design_option is not None:
        if design is not None:
            raise ArgumentError(Problem("--design", design_option, (
                f"the design is given twice (also as the argument {design!r}); --design is "
                "deprecated, give the design as the first argument only")))
        warn("--design is deprecated; give the design as the first argument: "
             f"podsim study {design_option} --out DIR")
        design = design_option
    out_path = common.out_folder("--out", out_dir)
    assert out_path is not None
    given: dict[str, Any] = {
        "mean_accel": common.maybe_acceleration("--mean-accel", mean_accel),
        "duration": common.maybe_quantity("--duration", duration, "time"),
        "t_end": common.maybe_quantity("--t-end", t_end, "time"),
        "jerk": common.maybe_quantity("--jerk", jerk, "jerk"),
        "profiles": common.names("--profiles", profiles),
        "directions": common.names("--directions", directions),
        "skip": frozenset(common.names("--skip", skip)) if skip.strip() else frozenset(),
        "jobs": jobs, "keep": keep, "twin": twin, "allow_unstable": allow_unstable}
    with common.options_named(STUDY_OPTIONS):
        settings = StudySettings(**{k: v for k, v in given.items() if v is not None})
    common.warn_problems(maneuvers.unused_settings(
        settings.profiles, settings.duration, jerk=given["jerk"], t_end=settings.t_end),
        STUDY_OPTIONS)
    with common.progress_line() as progress:
        run_study(design or DEFAULT_DESIGN, out_path, settings, progress=progress, cache=cache)
    shown = sorted(p.name + ("/" if p.is_dir() else "") for p in out_path.iterdir())
    say(f"study written to {out_path}/ ({', '.join(shown)})")


# ---- the one registration table -----------------------------------------------------------

app = typer.Typer(help="podsim: levitation and vibration dynamics of hyperloop pods.",
                  no_args_is_help=True, add_completion=False, pretty_exceptions_enable=False,
                  rich_markup_mode=None)
design_app = typer.Typer(help="Design files: list, show, export, validate, size.",
                         no_args_is_help=True, rich_markup_mode=None)
cfd_app = typer.Typer(help="Air-cushion CFD with OpenFOAM: one case, a lift map, the "
                           "cushion shape study.", no_args_is_help=True, rich_markup_mode=None)
sweep_app = typer.Typer(help="Design sweeps: run a spec, resume a stopped sweep, its status "
                             "and report.", no_args_is_help=True, rich_markup_mode=None)

COMMANDS: dict[typer.Typer, dict[str, Callable[..., None]]] = {
    app: {"size": size_cmd, "equilibrium": equilibrium_cmd, "modes": modes_cmd,
          "simulate": simulate_cmd, "study": study_cmd, "verify": verify.verify_command,
          "check": check.check_command,
          "envelope": envelope.envelope_command, "stability": stability.stability_command,
          "optimize": sweep.optimize_cmd},
    design_app: {"list": design_list, "show": design_show, "export": design_export,
                 "validate": design_validate, "size": design_size},
    cfd_app: {"case": cfd.case_cmd, "map": cfd.map_cmd, "shapes": cfd_shapes.shapes},
    sweep_app: {"run": sweep.run_cmd, "resume": sweep.resume_cmd, "status": sweep.status_cmd,
                "report": sweep.report_cmd},
}
for _group, _commands in COMMANDS.items():
    for _name, _func in _commands.items():
        _group.command(_name)(common.command(_func))
app.add_typer(design_app, name="design")
app.add_typer(cfd_app, name="cfd")
app.add_typer(sweep_app, name="sweep")


def main() -> None:
    """The ``podsim`` entry point."""
    app()


if __name__ == "__main__":
    main()
