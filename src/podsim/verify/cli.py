"""``podsim verify``: our modes against MuJoCo's and Kane's, like the paper's Table 2.

Thin layer over :func:`podsim.verify.compare.verify`: parses, calls, prints. Bad input exits
with code 2 and a message naming the option, the value and the rule; a design whose
equilibrium fails exits 3; a missing MuJoCo or sympy exits 2 and names the extra to install.
When every engine runs but a target is missed the table is printed and the exit code is 1.
The command is mounted on the main app by ``app.command("verify")(verify_command)``.
"""

from __future__ import annotations

import sys
from typing import Annotated, Any

import typer
from rich.console import Console
from rich.table import Table
from rich.text import Text

from podsim.errors import DesignError, PodsimError, Problem, SolverError

out = Console(width=None if sys.stdout.isatty() else 160)
err = Console(stderr=True, width=None if sys.stderr.isatty() else 160)

DesignArg = Annotated[str, typer.Argument(help="Preset name or TOML file (design or intent).")]
ModelOpt = Annotated[str, typer.Option("--model", help="View to verify: 3dof or 7dof.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Machine-readable output on stdout.")]


def _fail(prefix: str, exc: Exception, code: int) -> typer.Exit:
    # Text, not markup: messages contain "[kg]" and the like.
    err.print(Text.assemble((prefix, "bold red"), str(exc)), highlight=False)
    return typer.Exit(code)


def verify_command(design: DesignArg = "industrial-pod", model: ModelOpt = "3dof",
                   as_json: JsonOpt = False) -> None:
    """Frequencies and mode shapes of a view from our matrices, from MuJoCo and from Kane's
    equations (sympy), with relative errors, MAC and the constant-acceleration response."""
    try:
        result = _run(design, model)
    except DesignError as exc:
        raise _fail("error: ", exc, 2) from None
    except SolverError as exc:
        raise _fail("solver error: ", exc, 3) from None
    except PodsimError as exc:
        raise _fail("error: ", exc, 2) from None
    data = result.to_dict()
    if as_json:
        from podsim.jsonsafe import dumps

        sys.stdout.write(dumps(data))
    else:
        print_verification(data)
    if not result.passed:
        failed = ", ".join(c.name for c in result.checks if not c.passed)
        err.print(Text.assemble(("verification failed: ", "bold red"), failed), highlight=False)
        raise typer.Exit(1)


def _run(design: str, model: str) -> Any:
    from podsim.cli import load_explicit
    from podsim.verify.compare import verify
    from podsim.verify.pod import VIEWS

    if model not in VIEWS:
        raise DesignError(Problem("--model", model, f"must be one of {', '.join(VIEWS)}"))
    explicit, _ = load_explicit(design)
    return verify(explicit, model)


def _num(value: Any, fmt: str) -> str:
    return "-" if value is None else format(value, fmt)


def print_verification(data: dict[str, Any]) -> None:
    """The table, the checks, the time response and the provenance, as rich tables."""
    table = Table(title=f"Verification of the {data['model']} model of "
                        f"'{data['design']['name']}' (sha256 {data['design']['sha256'][:12]})")
    for col in ("#", "f ours [Hz]", "f MuJoCo [Hz]", "f symbolic [Hz]", "MuJoCo/ours-1",
                "symbolic/ours-1", "MAC MuJoCo", "MAC symbolic"):
        table.add_column(col, justify="right")
    table.add_column("mode")
    for r in data["modes"]:
        table.add_row(str(r["mode"]), f"{r['f_ours_hz']:.6g}", f"{r['f_mujoco_hz']:.6g}",
                      f"{r['f_symbolic_hz']:.6g}", _num(r["rel_error_mujoco"], ".2e"),
                      _num(r["rel_error_symbolic"], ".2e"), f"{r['mac_mujoco']:.6f}",
                      f"{r['mac_symbolic']:.6f}", r["description"])
    out.print(table)
    checks = Table(title="Targets (issue 5)")
    for col in ("check", "value", "limit", "result"):
        checks.add_column(col, justify="left" if col == "check" else "right")
    for c in data["checks"]:
        checks.add_row(c["name"], _num(c["value"], ".3g"), f"{c['limit']:g}",
                       "pass" if c["passed"] else "FAIL")
    out.print(checks)
    tr = data.get("time_response")
    if tr:
        grid = Table(title=f"Constant-acceleration maneuver: MuJoCo against {tr['reference']}")
        for col in ("DOF", "peak", "max difference", "difference / peak"):
            grid.add_column(col, justify="right")
        for label, row in tr["per_dof"].items():
            if row.get("quiet"):
                grid.add_row(label, f"{row['peak']:.3g}", f"MuJoCo peak {row['mujoco_peak']:.2g}",
                             "quiet by symmetry")
            else:
                grid.add_row(label, f"{row['peak']:.4g}", f"{row['max_difference']:.3g}",
                             f"{row['rel']:.2e}")
        out.print(grid)
    static = data["mujoco_static"]
    shift = ", ".join(f"{k} {v:+.3g}" for k, v in static["shift"].items())
    out.print(f"MuJoCo's balance minus podsim's trim [m, rad]: {shift}", highlight=False,
              markup=False)
    versions = ", ".join(f"{k} {v}" for k, v in data["versions"].items())
    out.print(f"versions: {versions}", highlight=False, markup=False)
