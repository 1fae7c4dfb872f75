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

import math
from collections.abc import Iterable
from typing import Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from podsim.core.errors import ArgumentError, Problem

FloatArray = NDArray[np.float64]
T = TypeVar("T")

__all__ = [
    "above",
    "finite",
    "flag",
    "in_range",
    "integer",
    "nonnegative",
    "nonnegative_number",
    "number",
    "one_of",
    "positive",
    "positive_number",
    "require",
]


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


def finite(name: str, value: ArrayLike) -> FloatArray:
    """``value`` as a float array whose every entry is finite.

    Parameters
    ----------
    name : the argument's name.
    value : a number or an array of them.

    Returns
    -------
    numpy.ndarray
        float64, the shape of ``value`` (0-d for a number).

    Raises
    ------
    ArgumentError
        Not numbers ("must be real numbers"), or an entry that is NaN or infinite
        ("must be finite").
    """
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ArgumentError(Problem(name, value, "must be real numbers")) from None
    bad = ~np.isfinite(arr)
    if bad.any():
        raise ArgumentError(Problem(name, _first(arr, bad), "must be finite"))
    return arr


def positive(name: str, value: ArrayLike, unit: str = "") -> FloatArray:
    """``value`` as a finite float array with every entry > 0.

    Parameters
    ----------
    name : the argument's name.
    value : a number or an array of them.
    unit : the SI unit shown in the rule ("m", "Pa"; empty for a pure number).

    Returns
    -------
    numpy.ndarray
        float64, the shape of ``value``.

    Raises
    ------
    ArgumentError
        An entry that is not finite, or <= 0 ("must be > 0 m").
    """
    arr = finite(name, value)
    bad = arr <= 0.0
    if bad.any():
        raise ArgumentError(Problem(name, _first(arr, bad), _with_unit("must be > 0", unit)))
    return arr


def nonnegative(name: str, value: ArrayLike, unit: str = "") -> FloatArray:
    """``value`` as a finite float array with every entry >= 0.

    Parameters
    ----------
    name : the argument's name.
    value : a number or an array of them.
    unit : the SI unit shown in the rule.

    Returns
    -------
    numpy.ndarray
        float64, the shape of ``value``.

    Raises
    ------
    ArgumentError
        An entry that is not finite, or < 0 ("must be >= 0 m/s").
    """
    arr = finite(name, value)
    bad = arr < 0.0
    if bad.any():
        raise ArgumentError(Problem(name, _first(arr, bad), _with_unit("must be >= 0", unit)))
    return arr


def above(name: str, value: ArrayLike, bound: float, unit: str = "",
          what: str | None = None) -> FloatArray:
    """``value`` as a finite float array with every entry > ``bound``.

    Parameters
    ----------
    name : the argument's name.
    value : a number or an array of them.
    bound : the exclusive lower bound.
    unit : the SI unit of value and bound.
    what : what the bound is, for the rule ("the ambient pressure" gives
        "must be > the ambient pressure (100 Pa)").

    Returns
    -------
    numpy.ndarray
        float64, the shape of ``value``.

    Raises
    ------
    ArgumentError
        An entry that is not finite, or <= ``bound``.
    """
    arr = finite(name, value)
    bad = arr <= bound
    if bad.any():
        limit = _with_unit(f"{bound:g}", unit)
        rule = f"must be > {what} ({limit})" if what else f"must be > {limit}"
        raise ArgumentError(Problem(name, _first(arr, bad), rule))
    return arr


def in_range(name: str, value: ArrayLike, low: float, high: float, unit: str = "", *,
             low_open: bool = True, high_open: bool = False) -> FloatArray:
    """``value`` as a finite float array with every entry between ``low`` and ``high``.

    Parameters
    ----------
    name : the argument's name.
    value : a number or an array of them.
    low, high : the bounds.
    unit : the SI unit shown in the rule.
    low_open, high_open : whether each bound is excluded (default ``(low, high]``, the range
        of a discharge coefficient).

    Returns
    -------
    numpy.ndarray
        float64, the shape of ``value``.

    Raises
    ------
    ArgumentError
        An entry that is not finite or outside the range ("must be in (0, 1]").
    """
    arr = finite(name, value)
    bad = (arr <= low if low_open else arr < low) | (arr >= high if high_open else arr > high)
    if bad.any():
        span = f"{'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}"
        raise ArgumentError(Problem(name, _first(arr, bad), _with_unit(f"must be in {span}",
                                                                       unit)))
    return arr


def number(name: str, value: Any) -> float:
    """``value`` as one finite float.

    Parameters
    ----------
    name : the argument's name.
    value : an int or float (a NumPy scalar or 0-d array included), not a bool, a string or
        an array of several.

    Returns
    -------
    float

    Raises
    ------
    ArgumentError
        Not a single real number ("must be a real number"), or NaN or infinite.
    """
    require(not isinstance(value, bool | np.bool_ | str | bytes), name, value,
            "must be a real number")
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        arr = np.asarray(np.nan)
        require(False, name, value, "must be a real number")
    require(arr.ndim == 0, name, value, "must be a single real number")
    x = float(arr)
    require(math.isfinite(x), name, x, "must be finite")
    return x


def positive_number(name: str, value: Any, unit: str = "") -> float:
    """One finite float > 0 (:func:`number`, then :func:`positive`).

    Parameters
    ----------
    name : the argument's name.
    value : the number.
    unit : the SI unit shown in the rule.

    Returns
    -------
    float

    Raises
    ------
    ArgumentError
        Not a single real number, not finite, or <= 0.
    """
    return float(positive(name, number(name, value), unit))


def nonnegative_number(name: str, value: Any, unit: str = "") -> float:
    """One finite float >= 0 (:func:`number`, then :func:`nonnegative`).

    Parameters
    ----------
    name : the argument's name.
    value : the number.
    unit : the SI unit shown in the rule.

    Returns
    -------
    float

    Raises
    ------
    ArgumentError
        Not a single real number, not finite, or < 0.
    """
    return float(nonnegative(name, number(name, value), unit))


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
