"""The CLI's shared parts: option values in SI, the exit-code table, JSON errors, progress,
and the import structure that keeps ``podsim --help`` fast."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
import typer

from podsim.cli import common
from podsim.core.errors import (
    ArgumentError,
    DesignError,
    MissingDependency,
    PodsimError,
    Problem,
    SolverError,
)
from podsim.core.progress import Progress


@pytest.mark.parametrize(("text", "kind", "si"), [
    ("10", "time", 10.0), ("100", "speed", 100.0), ("4.9", "acceleration", 4.9),
    ("2.5e-3", "length", 2.5e-3), ("10 s", "time", 10.0), ("100 km/h", "speed", 100 / 3.6),
    ("1 mm", "length", 1e-3), ("9.58 kPa", "pressure", 9580.0),
])
def test_bare_numbers_are_si_and_units_convert(text: str, kind: str, si: float) -> None:
    assert common.quantity("--x", text, kind) == pytest.approx(si, rel=1e-12)


def test_acceleration_takes_si_and_g() -> None:
    assert common.acceleration("--mean-accel", "4.9") == 4.9
    assert common.acceleration("--mean-accel", "0.5g") == pytest.approx(4.903325, rel=1e-12)
    assert common.acceleration("--mean-accel", "4.9 m/s^2") == pytest.approx(4.9)
    assert common.maybe_acceleration("--mean-accel", None) is None


@pytest.mark.parametrize(("text", "kind", "positive", "rule"), [
    ("3 kg", "time", False, "is not a time"), ("fast", "speed", False, "cannot read"),
    ("nan", "time", False, "finite"), ("inf", "length", False, "finite"),
    ("-1", "time", True, "positive"), ("0 s", "time", True, "positive"),
])
def test_bad_values_are_argument_errors_naming_the_option(text: str, kind: str, positive: bool,
                                                          rule: str) -> None:
    with pytest.raises(ArgumentError) as info:
        common.quantity("--opt", text, kind, positive)
    problem = info.value.problems[0]
    assert (problem.field, problem.value) == ("--opt", text)
    assert rule in problem.rule
    assert "invalid argument" in str(info.value) and "invalid design" not in str(info.value)


def test_names_and_quantities_lists() -> None:
    assert common.names("--profiles", " cruise, scurve ,") == ("cruise", "scurve")
    with pytest.raises(ArgumentError, match="--profiles"):
        common.names("--profiles", " , ")
    assert common.quantities("--gaps", "1 mm, 2e-3", "length") == pytest.approx([1e-3, 2e-3])
    assert common.quantities("--gaps", "", "length") == []


@pytest.mark.parametrize(("exc", "kind", "code"), [
    (ArgumentError(Problem("--dt", 0, "must be > 0")), "argument", 2),
    (DesignError(Problem("mass", -1, "must be > 0")), "design", 2),
    (MissingDependency("no MuJoCo"), "missing-dependency", 2),
    (SolverError("no root"), "solver", 3),
    (common.CheckFailed("MAC too low"), "check-failed", 1),
    (PodsimError("other"), "error", 2),
])
def test_one_exit_code_table(exc: PodsimError, kind: str, code: int) -> None:
    assert common.error_kind(exc) == (kind, code)


def test_json_error_on_stderr(capsys: pytest.CaptureFixture[str]) -> None:
    code = common.report_error(ArgumentError(Problem("--dt", "0 s", "must be > 0")),
                               as_json=True)
    captured = capsys.readouterr()
    assert code == 2 and captured.out == ""
    doc = json.loads(captured.err)
    assert doc["error"] == "argument" and doc["exit_code"] == 2
    assert doc["problems"] == [{"field": "--dt", "value": "0 s", "rule": "must be > 0"}]


def test_command_wrapper_exits_with_the_table_code(capsys: pytest.CaptureFixture[str]) -> None:
    def fails(as_json: bool = False) -> None:
        raise SolverError("the trim did not converge")

    with pytest.raises(typer.Exit) as info:
        common.command(fails)()
    assert info.value.exit_code == 3
    assert "solver error: the trim did not converge" in capsys.readouterr().err
    with pytest.raises(typer.Exit):
        common.command(fails)(as_json=True)
    assert json.loads(capsys.readouterr().err)["error"] == "solver"


def test_options_named_turns_library_names_into_options() -> None:
    with pytest.raises(ArgumentError) as info, common.options_named({"dt": "--dt"}):
        raise ArgumentError(Problem("dt", 0.0, "must be > 0"))
    assert info.value.problems[0].field == "--dt"
    # A design problem about a named parameter is the user's option, so an argument error...
    with pytest.raises(ArgumentError), common.options_named({"pressure": "--pressure"}):
        raise DesignError(Problem("pressure", -5.0, "must be > 0"))
    # ... but a design's own content stays a design error.
    with pytest.raises(DesignError), common.options_named({"pressure": "--pressure"}):
        raise DesignError([Problem("pressure", -5.0, "x"), Problem("vehicle.mass", 0, "y")])


def test_progress_lines_on_a_log(capsys: pytest.CaptureFixture[str]) -> None:
    common.err.cache_clear()  # a console bound to this test's (captured, not a tty) stderr
    try:
        with common.progress_line() as progress:
            progress(Progress("modes", 4, 10, "7dof [rad]"))
    finally:
        common.err.cache_clear()
    assert "[4/10] modes: 7dof [rad]" in capsys.readouterr().err


def test_help_imports_no_numerics() -> None:
    """``import podsim.cli.app`` (what ``podsim --help`` runs) loads no numerics library: the
    commands import the library inside themselves."""
    code = ("import sys, podsim.cli.app; "
            "print(sorted(m for m in ('numpy', 'scipy', 'pydantic', 'xarray', 'pint') "
            "if m in sys.modules))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=60)
    assert res.stdout.strip() == "[]"
