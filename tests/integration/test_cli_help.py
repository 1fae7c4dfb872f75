"""What the command line says about itself: every command registered once, every default in
--help, no internal wording, and output that says what it is."""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Any

import pytest
import typer
from clirun import podsim
from typer.testing import CliRunner

from podsim.cli.app import app


def _commands(group: Any, path: tuple[str, ...] = ()) -> Iterator[tuple[tuple[str, ...], Any]]:
    if hasattr(group, "commands"):  # a group (typer bundles its own click)
        for name, sub in group.commands.items():
            yield from _commands(sub, (*path, name))
    else:
        yield path, group


COMMANDS = dict(_commands(typer.main.get_command(app)))


def test_every_command_is_there() -> None:
    assert set(COMMANDS) == {
        ("size",), ("equilibrium",), ("modes",), ("simulate",), ("study",), ("verify",),
        ("check",), ("envelope",), ("stability",), ("design", "list"), ("design", "show"),
        ("design", "export"), ("design", "validate"), ("design", "size"), ("cfd", "case"),
        ("cfd", "map"), ("cfd", "shapes"), ("sweep", "run"), ("sweep", "resume"),
        ("sweep", "status"), ("sweep", "report"), ("optimize",)}


@pytest.mark.parametrize("path", sorted(COMMANDS), ids=" ".join)
def test_help_shows_every_default(path: tuple[str, ...]) -> None:
    """Options that take a value show their default: typer's "[default: ...]" or, where the
    default is computed (None in the signature), "(default: ...)" in the help text. Flags are
    off unless given."""
    for param in COMMANDS[path].params:
        if getattr(param, "is_flag", False) or param.required or getattr(param, "hidden", False):
            continue
        text = getattr(param, "help", None) or ""
        shown = param.default not in (None, "") and getattr(param, "show_default", True)
        assert shown or "(default:" in text, f"{' '.join(path)} {param.name}: no default"


@pytest.mark.parametrize("path", sorted(COMMANDS), ids=" ".join)
def test_help_has_no_internal_wording(path: tuple[str, ...]) -> None:
    res = CliRunner().invoke(app, [*path, "--help"])
    assert res.exit_code == 0, res.output
    for word in ("issue", "MODEL.md", "cushion.md", "session", "helper"):
        assert word not in res.output, f"{' '.join(path)}: {word!r} in --help"


def test_four_dof_modes_say_what_the_view_leaves_out() -> None:
    res = podsim("modes", "--model", "4dof")
    assert res.returncode == 0, res.stderr
    first = res.stdout.splitlines()[0]
    assert first.startswith("4dof view (OrcaPod form): body heave/pitch")
    assert "no cushions, no longitudinal freedoms" in first
    data = json.loads(podsim("modes", "--model", "4dof", "--json").stdout)
    assert "no cushions" in data["scope"]
