"""What every command shares: quantity options parsed into SI with the option's name in the
error."""

from __future__ import annotations

from podsim.core.errors import DesignError, Problem
from podsim.core.units import parse_quantity


def positive_quantity(option: str, text: str, kind: str) -> float:
    """``text`` (e.g. ``"10 kPa"``; a bare number is SI) as a positive SI float of ``kind``."""
    try:
        value = parse_quantity(text, kind)
    except ValueError as exc:
        raise DesignError(Problem(option, text, str(exc))) from None
    if not value > 0.0:
        raise DesignError(Problem(option, text, f"must be a positive {kind}"))
    return value
