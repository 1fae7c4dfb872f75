"""Progress of long work, reported through a callback so the library never draws on a
terminal: the CLI turns the events into a status line, a notebook may print them, a sweep may
ignore them."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class Progress:
    """One step of a longer job: ``index`` of ``total`` (1-based), with a short detail."""

    step: str
    index: int
    total: int
    detail: str = ""

    def __str__(self) -> str:
        return f"[{self.index}/{self.total}] {self.step}{': ' + self.detail if self.detail else ''}"


#: What a long-running function accepts as ``progress=``; None reports nothing.
ProgressCallback = Callable[[Progress], None]


def report(callback: ProgressCallback | None, event: Progress) -> None:
    """Send ``event`` to ``callback`` when there is one."""
    if callback is not None:
        callback(event)
