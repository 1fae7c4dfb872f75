"""podsim's own exceptions.

A problem with user input names the field path (or the argument), the value and the rule it
breaks: :class:`DesignError` when it is a design's or intent's content, :class:`ArgumentError`
when it is an argument of a function or a command (a time step, an output folder, a solver
name, a profile file). The command line turns each kind into a message and an exit code
(:mod:`podsim.cli.common`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Problem:
    """One broken rule: where (dotted field path or argument name), what value, which rule."""

    field: str
    value: Any
    rule: str

    def __str__(self) -> str:
        shown = repr(self.value)
        if len(shown) > 80:
            shown = shown[:77] + "..."
        return f"{self.field or '<root>'} = {shown}: {self.rule}"


class PodsimError(Exception):
    """Base class of podsim's exceptions."""


class DesignError(PodsimError, ValueError):
    """A design or intent whose content breaks one or more rules."""

    def __init__(self, problems: list[Problem] | Problem, source: str | None = None) -> None:
        self.problems = [problems] if isinstance(problems, Problem) else list(problems)
        self.source = source
        super().__init__(self._message())

    def _message(self) -> str:
        where = f" ({self.source})" if self.source else ""
        lines = [f"invalid design{where}: {len(self.problems)} problem(s)"]
        lines += [f"  - {p}" for p in self.problems]
        return "\n".join(lines)


class ArgumentError(PodsimError, ValueError):
    """A bad argument to a podsim function or command (a time step, an output folder, a
    solver name, a profile file): the problems name the argument, the value and the rule."""

    def __init__(self, problems: list[Problem] | Problem) -> None:
        self.problems = [problems] if isinstance(problems, Problem) else list(problems)
        super().__init__("\n".join(["invalid argument: " + str(self.problems[0])]
                                   + [f"  - {p}" for p in self.problems[1:]]))


class SolverError(PodsimError, RuntimeError):
    """A numerical solve (root, equilibrium) that failed to converge."""


class MissingDependency(PodsimError, ImportError):
    """An optional library or program a command needs is not installed; the message says how
    to get it."""
