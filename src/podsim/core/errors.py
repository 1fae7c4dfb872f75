"""podsim's own exceptions.

Every problem with user input is a :class:`DesignError` that names the field path, the value and
the rule it breaks; the CLI turns it into a message and exit code 2.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Problem:
    """One broken rule: where (dotted field path), what value, which rule."""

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
    """A design or intent that breaks one or more rules."""

    def __init__(self, problems: list[Problem] | Problem, source: str | None = None) -> None:
        self.problems = [problems] if isinstance(problems, Problem) else list(problems)
        self.source = source
        super().__init__(self._message())

    def _message(self) -> str:
        head = f"invalid design{f' {self.source}' if self.source else ''}"
        lines = [f"{head}: {len(self.problems)} problem(s)"]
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
    """An optional library a command needs is not installed; the message says how to get it."""
