"""Argument checks of podsim's functions and parameter objects.

Every check either returns the value (as floats where it is numeric) or raises
:class:`~podsim.core.errors.ArgumentError` with one :class:`~podsim.core.errors.Problem` that
names the argument, the offending value (for an array, its first offending entry) and the rule,
e.g. ``invalid argument: gap = -0.001: must be > 0 m``. Nothing is clipped. A design file's
content is checked by :mod:`podsim.design` instead and raises
:class:`~podsim.core.errors.DesignError`; these checks are for values handed to a function
(a gap, a speed, a grid size, a force law's geometry), whoever computed them.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from podsim.core.errors import ArgumentError, Problem

FloatArray = NDArray[np.float64]
T = TypeVar("T")

__all__ = ["array", "flag", "integer", "number", "one_of", "require"]


def require(ok: bool, name: str, value: Any, rule: str) -> None:
    """Raise unless ``ok``: the general form of every check below.

    Parameters
    ----------
    ok : whether the rule holds.
    name : the argument's name (a dotted path for a field of a parameter object).
    value : what was given (shown in the message).
    rule : what the value must satisfy, starting with "must".

    Raises
    ------
    ArgumentError
        When ``ok`` is false.
    """
    if not ok:
        raise ArgumentError(Problem(name, value, rule))


def _with_unit(text: str, unit: str) -> str:
    return f"{text} {unit}" if unit else text


def _first(arr: FloatArray, bad: NDArray[np.bool_]) -> float:
    return float(arr[bad].flat[0])


def _bounds_rule(low: float | None, low_open: bool, high: float | None, high_open: bool,
                 unit: str, what: str | None) -> str:
    if low is not None and high is not None:
        span = f"{'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}"
        return _with_unit(f"must be in {span}", unit)
    bound, op = (low, ">" if low_open else ">=") if low is not None else (
        high, "<" if high_open else "<=")
    limit = _with_unit(f"{bound:g}", unit)
    return f"must be {op} {what} ({limit})" if what else f"must be {op} {limit}"


def array(name: str, value: ArrayLike, unit: str = "", *, above: float | None = None,
          at_least: float | None = None, below: float | None = None,
          at_most: float | None = None, what: str | None = None) -> FloatArray:
    """``value`` as a float array whose every entry is finite and within the bounds given.

    Parameters
    ----------
    name : the argument's name (a dotted path for a field of a parameter object).
    value : a number or an array of them.
    unit : the SI unit shown in a bound's rule ("m", "Pa"; empty for a pure number).
    above, at_least : exclusive or inclusive lower bound (give at most one).
    below, at_most : exclusive or inclusive upper bound (give at most one).
    what : what a single bound is, for the rule: ``above=100.0, what="the ambient pressure"``
        gives "must be > the ambient pressure (100 Pa)".

    Returns
    -------
    numpy.ndarray
        float64, the shape of ``value`` (0-d for a number).

    Raises
    ------
    ArgumentError
        Not numbers ("must be real numbers"), an entry that is NaN or infinite ("must be
        finite"), or one out of bounds ("must be > 0 m", "must be in (0, 1]"); the value shown
        is the first offending entry.
    """
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ArgumentError(Problem(name, value, "must be real numbers")) from None
    bad = ~np.isfinite(arr)
    if bad.any():
        raise ArgumentError(Problem(name, _first(arr, bad), "must be finite"))
    low, low_open = (above, True) if above is not None else (at_least, False)
    high, high_open = (below, True) if below is not None else (at_most, False)
    if low is not None:
        bad |= (arr <= low) if low_open else (arr < low)
    if high is not None:
        bad |= (arr >= high) if high_open else (arr > high)
    if bad.any():
        rule = _bounds_rule(low, low_open, high, high_open, unit, what)
        raise ArgumentError(Problem(name, _first(arr, bad), rule))
    return arr


def number(name: str, value: Any, unit: str = "", *, above: float | None = None,
           at_least: float | None = None, below: float | None = None,
           at_most: float | None = None, what: str | None = None) -> float:
    """``value`` as one finite float within the bounds given (see :func:`array`).

    Parameters
    ----------
    name : the argument's name.
    value : an int or float (a NumPy scalar or 0-d array included), not a bool, a string or
        an array of several.
    unit, above, at_least, below, at_most, what : as :func:`array`.

    Returns
    -------
    float

    Raises
    ------
    ArgumentError
        Not a single real number ("must be a real number"), NaN or infinite, or out of
        bounds.
    """
    require(not isinstance(value, bool | np.bool_ | str | bytes), name, value,
            "must be a real number")
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        arr = np.asarray(np.nan)
        require(False, name, value, "must be a real number")
    require(arr.ndim == 0, name, value, "must be a single real number")
    return float(array(name, arr, unit, above=above, at_least=at_least, below=below,
                       at_most=at_most, what=what))


def integer(name: str, value: Any, minimum: int) -> int:
    """``value`` as an int >= ``minimum`` (a bool or a float such as 4.0 is refused).

    Parameters
    ----------
    name : the argument's name.
    value : the integer.
    minimum : the smallest allowed value.

    Returns
    -------
    int

    Raises
    ------
    ArgumentError
        Not an integer, or below ``minimum`` ("must be an integer >= 2").
    """
    ok = isinstance(value, int | np.integer) and not isinstance(value, bool | np.bool_)
    require(ok and value >= minimum, name, value, f"must be an integer >= {minimum}")
    return int(value)


def flag(name: str, value: Any) -> bool:
    """``value`` if it is a bool (True or False; 0, 1 or "yes" are refused).

    Parameters
    ----------
    name : the argument's name.
    value : the flag.

    Returns
    -------
    bool

    Raises
    ------
    ArgumentError
        Not a bool ("must be a bool").
    """
    require(isinstance(value, bool | np.bool_), name, value, "must be a bool")
    return bool(value)


def one_of(name: str, value: T, choices: Iterable[T]) -> T:
    """``value`` if it is one of ``choices``.

    Parameters
    ----------
    name : the argument's name.
    value : the choice made.
    choices : the allowed values, in the order the message lists them.

    Returns
    -------
    The value.

    Raises
    ------
    ArgumentError
        Any other value ("must be one of 'cut', 'staircase'").
    """
    allowed = list(choices)
    require(value in allowed, name, value,
            "must be one of " + ", ".join(repr(c) for c in allowed))
    return value
