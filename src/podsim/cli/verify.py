"""``podsim verify``: our modes against MuJoCo's and Kane's, like the paper's Table 2.

Thin layer over :func:`podsim.api.run_verification`: parses, calls, prints. Registered with
the other commands in :mod:`podsim.cli.app`, under the one error handler: bad input exits 2
naming the option, the value and the rule; a design whose equilibrium fails exits 3; a missing
MuJoCo or sympy exits 2 and names the extra to install; when every engine runs but a target is
missed the table is printed and the exit code is 1.
"""

from __future__ import annotations

from typing import Annotated

import typer

from podsim.cli import common

DesignArg = Annotated[str, typer.Argument(
    help="Preset name (podsim design list) or TOML file, design or intent.")]
ModelOpt = Annotated[str, typer.Option("--model", help="View to verify: 3dof or 7dof.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Machine-readable output on stdout "
                                                      "(errors as JSON on stderr).")]


#: The engines model rigid pads; the reference pod's pads are on mounts, so the default
#: here is the first reference pod (its pads rigid).
VERIFY_DEFAULT = "industrial-pod-v1"


def verify_command(design: DesignArg = VERIFY_DEFAULT, model: ModelOpt = "3dof",
                   as_json: JsonOpt = False) -> None:
    """Frequencies and mode shapes of a view from our matrices, from MuJoCo and from Kane's
    equations (sympy), with relative errors, MAC and the constant-acceleration response."""
    from podsim import api

    with common.options_named({"model": "--model", "view": "--model"}):
        result = api.run_verification(design, model)
    if as_json:
        common.print_json(result.to_dict())
    else:
        from podsim.cli.show import print_verification

        print_verification(result)
    if not result.passed:
        failed = ", ".join(c.name for c in result.checks if not c.passed)
        raise common.CheckFailed(f"verification failed: {failed}")
