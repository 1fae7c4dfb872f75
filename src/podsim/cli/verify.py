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
from rich.text import Text

from podsim.cli.show import print_verification
from podsim.core.errors import DesignError, PodsimError, Problem, SolverError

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
        from podsim.core.jsonsafe import dumps

        sys.stdout.write(dumps(data))
    else:
        print_verification(data)
    if not result.passed:
        failed = ", ".join(c.name for c in result.checks if not c.passed)
        err.print(Text.assemble(("verification failed: ", "bold red"), failed), highlight=False)
        raise typer.Exit(1)


def _run(design: str, model: str) -> Any:
    from podsim.api import explicit as load_explicit
    from podsim.verify.compare import verify
    from podsim.verify.pod import VIEWS

    if model not in VIEWS:
        raise DesignError(Problem("--model", model, f"must be one of {', '.join(VIEWS)}"))
    explicit, _ = load_explicit(design)
    return verify(explicit, model)
