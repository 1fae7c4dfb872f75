"""podsim.core.checks: every check returns what it was given, as floats, or raises an
ArgumentError whose message names the argument, the offending value and the rule."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from podsim.core import checks
from podsim.core.errors import ArgumentError


@pytest.mark.parametrize(("call", "name", "value", "rule"), [
    (lambda: checks.array("gap", [1e-3, math.nan]), "gap", "nan", "must be finite"),
    (lambda: checks.array("gap", "wide"), "gap", "'wide'", "must be real numbers"),
    (lambda: checks.array("gap", [1e-3, -2e-3, -1.0], "m", above=0.0), "gap", "-0.002",
     "must be > 0 m"),
    (lambda: checks.array("area", 0.0, "m^2", above=0.0), "area", "0.0", "must be > 0 m^2"),
    (lambda: checks.array("speed", -5, "m/s", at_least=0.0), "speed", "-5.0",
     "must be >= 0 m/s"),
    (lambda: checks.array("p_supply", 50.0, "Pa", above=100.0, what="the ambient pressure"),
     "p_supply", "50.0", "must be > the ambient pressure (100 Pa)"),
    (lambda: checks.array("discharge", 1.2, above=0.0, at_most=1.0), "discharge", "1.2",
     "must be in (0, 1]"),
    (lambda: checks.array("x", [0.5, -0.1], at_least=0.0, at_most=1.0), "x", "-0.1",
     "must be in [0, 1]"),
    (lambda: checks.array("mach", 1.0, below=1.0), "mach", "1.0", "must be < 1"),
    (lambda: checks.array("share", 2.0, at_most=1.0), "share", "2.0", "must be <= 1"),
    (lambda: checks.number("pitch", "abc"), "pitch", "'abc'", "must be a real number"),
    (lambda: checks.number("pitch", True), "pitch", "True", "must be a real number"),
    (lambda: checks.number("pitch", [1.0, 2.0]), "pitch", "[1.0, 2.0]",
     "must be a single real number"),
    (lambda: checks.number("length", -22.0, "m", above=0.0), "length", "-22.0", "must be > 0 m"),
    (lambda: checks.number("factor", math.inf, at_least=0.0), "factor", "inf",
     "must be finite"),
    (lambda: checks.number("added_inductance", -1e-9, "H", at_least=0.0), "added_inductance",
     "-1e-09", "must be >= 0 H"),
    (lambda: checks.number("gamma", 0.9, above=1.0), "gamma", "0.9", "must be > 1"),
    (lambda: checks.integer("cells", 8, 16), "cells", "8", "must be an integer >= 16"),
    (lambda: checks.integer("segments", 4.0, 2), "segments", "4.0",
     "must be an integer >= 2"),
    (lambda: checks.flag("slip", 1), "slip", "1", "must be a bool"),
    (lambda: checks.one_of("boundary", "x", ("cut", "staircase")), "boundary", "'x'",
     "must be one of 'cut', 'staircase'"),
    (lambda: checks.require(False, "jerk", 0.5, "is too low"), "jerk", "0.5", "is too low"),
])
def test_message_names_argument_value_and_rule(call: Callable[[], Any], name: str, value: str,
                                               rule: str) -> None:
    with pytest.raises(ArgumentError) as info:
        call()
    assert str(info.value) == f"invalid argument: {name} = {value}: {rule}"
    problem = info.value.problems[0]
    assert (problem.field, problem.rule) == (name, rule)


def test_offending_value_is_a_plain_float() -> None:
    """The first bad entry of an array, as a Python float (no 'np.float64(...)' shown)."""
    with pytest.raises(ArgumentError) as info:
        checks.array("gap", np.array([[1e-3, 2e-3], [-3e-3, -4e-3]]), "m", above=0.0)
    assert type(info.value.problems[0].value) is float
    assert info.value.problems[0].value == -3e-3


def test_argument_error_is_a_value_error() -> None:
    """Callers that catch ValueError (the force laws' old contract) still catch it."""
    with pytest.raises(ValueError, match="gap"):
        checks.array("gap", -1.0, "m", above=0.0)


def test_good_values_come_back_as_floats() -> None:
    arr = checks.array("gap", [1, 2], "m", above=0.0)
    assert arr.dtype == np.float64 and arr.tolist() == [1.0, 2.0]
    assert checks.array("x", 3).ndim == 0
    assert checks.array("speed", 0.0, "m/s", at_least=0.0) == 0.0
    assert checks.array("c", 1.0, above=0.0, at_most=1.0) == 1.0  # (0, 1] includes 1
    assert checks.array("x", 0.0, at_least=0.0, at_most=1.0) == 0.0
    x = checks.number("length", np.float64(2.5), "m", above=0.0)
    assert type(x) is float and x == 2.5
    assert checks.number("n", np.asarray(4)) == 4.0  # a 0-d array is one number
    assert checks.integer("cells", np.int64(40), 16) == 40
    assert checks.flag("slip", np.bool_(True)) is True
    assert checks.one_of("boundary", "cut", ("cut", "staircase")) == "cut"
    checks.require(True, "anything", None, "never shown")
