"""What every command shares: the consoles, option values parsed into SI, output targets
checked, and the one error handler (:func:`command`) with the one exit-code table.

Exit codes: 0 done, 1 a check ran and failed (the results were printed), 2 bad input (an
argument, a design, a missing optional dependency), 3 a solver failed. With ``--json`` the
error goes to stderr as JSON too: ``{"error": kind, "message": ..., "problems": [{"field",
"value", "rule"}], "exit_code": N}``.

Nothing heavy is imported here (no numpy, no rich until a console is used), so ``podsim
--help`` stays fast.
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from functools import cache, wraps
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import typer

from podsim.core.errors import (
    ArgumentError,
    DesignError,
    MissingDependency,
    PodsimError,
    Problem,
    SolverError,
)

if TYPE_CHECKING:
    from rich.console import Console

    from podsim.core.progress import Progress

F = TypeVar("F", bound=Callable[..., Any])

EXIT_CHECK_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_SOLVER_FAILED = 3


class CheckFailed(PodsimError):
    """Every engine ran but a check missed its target; the results were printed."""


#: The one exit-code table: error class -> (kind in JSON, exit code). The first match wins.
EXIT_CODES: tuple[tuple[type[PodsimError], str, int], ...] = (
    (ArgumentError, "argument", EXIT_BAD_INPUT),
    (DesignError, "design", EXIT_BAD_INPUT),
    (MissingDependency, "missing-dependency", EXIT_BAD_INPUT),
    (SolverError, "solver", EXIT_SOLVER_FAILED),
    (CheckFailed, "check-failed", EXIT_CHECK_FAILED),
    (PodsimError, "error", EXIT_BAD_INPUT),
)


@cache
def out() -> Console:
    """The console for results (stdout); wide tables when piped, not folded to 80 columns."""
    from rich.console import Console

    return Console(width=None if sys.stdout.isatty() else 140)


@cache
def err() -> Console:
    """The console for messages, warnings and progress (stderr)."""
    from rich.console import Console

    return Console(stderr=True, width=None if sys.stderr.isatty() else 140)


def say(text: str) -> None:
    """A plain line of results on stdout (no markup: messages hold "[kg]" and the like)."""
    out().print(text, markup=False, highlight=False)


def warn(text: str) -> None:
    """A warning line on stderr."""
    from rich.text import Text

    err().print(Text.assemble(("warning: ", "yellow"), text), highlight=False)


def warn_problems(problems: list[Problem], names: Mapping[str, str]) -> None:
    """Warnings about settings, with the library's names shown as the user's options."""
    for p in problems:
        warn(str(Problem(names.get(p.field, p.field), p.value, p.rule)))


def print_json(data: Any) -> None:
    """``data`` as JSON on stdout (arrays and numpy numbers made plain, NaN as null)."""
    from podsim.core.jsonsafe import dumps

    sys.stdout.write(dumps(data))


def error_kind(exc: PodsimError) -> tuple[str, int]:
    """(kind, exit code) of an error, from :data:`EXIT_CODES`."""
    for cls, kind, code in EXIT_CODES:
        if isinstance(exc, cls):
            return kind, code
    raise AssertionError("PodsimError is the table's last row")


def report_error(exc: PodsimError, as_json: bool = False) -> int:
    """Print ``exc`` on stderr (text, or JSON with ``as_json``) and return its exit code."""
    kind, code = error_kind(exc)
    if as_json:
        problems = [{"field": p.field, "value": p.value, "rule": p.rule}
                    for p in getattr(exc, "problems", [])]
        doc = {"error": kind, "message": str(exc), "problems": problems, "exit_code": code}
        sys.stderr.write(json.dumps(doc, default=str) + "\n")
        return code
    from rich.text import Text

    prefix = "solver error: " if kind == "solver" else "error: "
    err().print(Text.assemble((prefix, "bold red"), str(exc)), highlight=False)
    return code


def command(func: F) -> F:
    """Run a command under the one error handler: podsim's errors become a message (JSON with
    ``--json``) and the exit code of :data:`EXIT_CODES`, never a traceback."""

    @wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return func(*args, **kwargs)
        except PodsimError as exc:
            raise typer.Exit(report_error(exc, bool(kwargs.get("as_json")))) from None

    return wrapper  # type: ignore[return-value]


@contextmanager
def options_named(names: Mapping[str, str]) -> Iterator[None]:
    """Show the library's parameter names as the command-line options the user typed.

    A :class:`DesignError` or :class:`ArgumentError` whose every problem names one of
    ``names`` becomes an :class:`ArgumentError` about those options; other errors pass as
    they are (a design's own content stays a DesignError).
    """
    try:
        yield
    except (ArgumentError, DesignError) as exc:
        if not isinstance(exc, ArgumentError) and not all(p.field in names
                                                          for p in exc.problems):
            raise
        raise ArgumentError([Problem(names.get(p.field, p.field), p.value, p.rule)
                             for p in exc.problems]) from None


def _number(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def _finite(option: str, text: str, value: float, kind: str, positive: bool) -> float:
    if not math.isfinite(value):
        raise ArgumentError(Problem(option, text, f"must be a finite {kind}"))
    if positive and not value > 0.0:
        raise ArgumentError(Problem(option, text, f"must be a positive {kind}"))
    return value


def quantity(option: str, text: str, kind: str, positive: bool = False) -> float:
    """``text`` as an SI float of ``kind``: a bare number is SI (as in design files), else a
    unit string such as ``"10 kPa"``.

    Raises
    ------
    ArgumentError
        Naming ``option`` when ``text`` is not a finite ``kind`` (or not > 0 with
        ``positive``).
    """
    from podsim.core.units import parse_quantity

    value = _number(text)
    if value is None:
        try:
            value = parse_quantity(text, kind)
        except ValueError as exc:
            raise ArgumentError(Problem(option, text, str(exc))) from None
    return _finite(option, text, value, kind, positive)


def maybe_quantity(option: str, text: str | None, kind: str,
                   positive: bool = False) -> float | None:
    """:func:`quantity`, or None when the option was not given."""
    return None if text is None else quantity(option, text, kind, positive)


def acceleration(option: str, text: str) -> float:
    """An acceleration: a bare number is m/s^2, ``0.5g`` is half of standard gravity."""
    from podsim.core.units import parse_acceleration

    value = _number(text)
    if value is None:
        try:
            value = parse_acceleration(text)
        except ValueError as exc:
            raise ArgumentError(Problem(option, text, str(exc))) from None
    return _finite(option, text, value, "acceleration", False)


def maybe_acceleration(option: str, text: str | None) -> float | None:
    """:func:`acceleration`, or None when the option was not given."""
    return None if text is None else acceleration(option, text)


def names(option: str, text: str) -> tuple[str, ...]:
    """A comma-separated list of names, e.g. ``cruise,scurve``."""
    items = tuple(s for s in (t.strip() for t in text.split(",")) if s)
    if not items:
        raise ArgumentError(Problem(option, text, "must be a comma-separated list of names"))
    return items


def quantities(option: str, text: str, kind: str) -> list[float]:
    """A comma-separated list of quantities, e.g. ``6 kPa,8 kPa`` (empty: an empty list)."""
    return [quantity(option, s, kind) for s in (t.strip() for t in text.split(",")) if s]


def out_folder(option: str, text: str | None) -> Path | None:
    """A results folder checked before any work (:func:`podsim.core.files.check_folder`)."""
    from podsim.core.files import check_folder

    return None if text is None else check_folder(text, option)


def out_file(option: str, text: str | None) -> Path | None:
    """An output file checked before any work (:func:`podsim.core.files.check_file`)."""
    from podsim.core.files import check_file

    return None if text is None else check_file(text, option)


@contextmanager
def progress_line() -> Iterator[Callable[[Progress], None]]:
    """A progress callback for the library: a status line on a terminal, else one line per
    step on stderr (a log keeps them)."""
    from rich.text import Text

    console = err()
    if console.is_terminal:
        with console.status("starting") as status:
            yield lambda event: status.update(Text(str(event)))
    else:
        yield lambda event: console.print(str(event), markup=False, highlight=False)
