"""Maneuver profiles: each knows its a(t), v(t), mean, peak, jerk; bad input names the field."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

from podsim.analysis import maneuvers as mv
from podsim.core.errors import ArgumentError

G = 9.80665
A = 0.5 * G
T = 10.0


@pytest.mark.parametrize("kind", ["constant", "linear", "scurve"])
def test_every_standard_profile_has_the_asked_mean(kind: str) -> None:
    p = mv.standard(kind, A, T)
    # The mean comes from the exact piecewise integral; compare with adaptive quadrature of
    # a(t) itself, split at the knots (quad's tolerance 1e-12 is far below 1e-9).
    pieces = np.union1d(p.breakpoints(), [0.0, T])
    area = sum(quad(lambda t: float(p.accel(t)), a, b, epsabs=1e-12, epsrel=1e-12)[0]
               for a, b in itertools.pairwise(pieces))
    assert area / T == pytest.approx(A, rel=1e-9)
    assert p.mean == pytest.approx(A, rel=1e-12)


def test_linear_default_falls_from_twice_the_mean_to_zero() -> None:
    p = mv.linear(A, T)
    assert p.peak == pytest.approx(2 * A)  # 1 g: Hyperloop Alpha's propulsion limit
    assert float(p.accel(0.0)) == pytest.approx(2 * A)
    assert float(p.accel(0.0, side="left")) == 0.0
    assert float(p.accel(T, side="left")) == pytest.approx(0.0, abs=1e-12)
    assert float(p.accel(5.0)) == pytest.approx(A)
    assert math.isinf(p.jerk)  # it jumps at t = 0


def test_linear_with_a_given_start() -> None:
    p = mv.linear(A, T, start=1.5 * A)
    assert float(p.accel(T, side="left")) == pytest.approx(0.5 * A)
    assert p.mean == pytest.approx(A)


def test_scurve_is_jerk_limited_with_the_closed_form_plateau() -> None:
    j = 2.5
    p = mv.scurve(A, T, jerk=j)
    a_p = (j * T - math.sqrt(j**2 * T**2 - 4 * j * A * T)) / 2
    assert p.peak == pytest.approx(a_p, rel=1e-12)
    assert p.jerk == pytest.approx(j, rel=1e-12)
    assert float(p.accel(0.0)) == 0.0 and float(p.accel(T)) == 0.0  # no jump anywhere
    slopes = np.diff(p.accel(np.linspace(0, T, 100001))) / (T / 100000)
    assert np.abs(slopes).max() <= j * (1 + 1e-9)


def test_scurve_at_the_jerk_floor_is_a_triangle() -> None:
    j = 4 * A / T
    p = mv.scurve(A, T, jerk=j)
    assert p.peak == pytest.approx(2 * A, rel=1e-9)
    assert p.mean == pytest.approx(A, rel=1e-12)


def test_speed_and_distance_are_the_integrals_of_a() -> None:
    p = mv.scurve(A, T)
    t = np.linspace(0.0, 15.0, 301)
    v = p.speed(t)
    s = p.distance(t)
    for k in (37, 150, 299):
        vk = quad(lambda x: float(p.accel(x)), 0.0, t[k], points=list(p.breakpoints()),
                  epsabs=1e-12)[0]
        sk = quad(lambda x: float(p.speed(x)), 0.0, t[k], points=list(p.breakpoints()),
                  epsabs=1e-12)[0]
        assert v[k] == pytest.approx(vk, rel=1e-9)
        assert s[k] == pytest.approx(sk, rel=1e-9)
    assert v[-1] == pytest.approx(A * T)  # after T the speed stays


def test_braking_is_the_negative() -> None:
    acc = mv.constant(A, T)
    brk = mv.constant(A, T, braking=True)
    t = np.linspace(-1, 12, 1301)
    assert np.array_equal(brk.accel(t), -acc.accel(t))
    assert brk.direction == "braking" and brk.name == "braking-constant"
    assert brk.mean == pytest.approx(-A)


def test_cruise_is_zero() -> None:
    p = mv.cruise(T)
    assert p.peak == 0.0 and p.mean == 0.0 and p.jerk == 0.0


def test_table_profile_reads_units_and_jumps(tmp_path: Path) -> None:
    f = tmp_path / "p.csv"
    f.write_text("time [ms], accel [g]\n0, 0\n0, 0.5\n4000, 0.5\n6000, 0.1\n10000, 0\n")
    p = mv.table(f)
    assert p.kind == "table" and p.duration == pytest.approx(10.0)
    assert float(p.accel(0.0)) == pytest.approx(0.5 * G)
    assert float(p.accel(5.0)) == pytest.approx(0.3 * G)
    assert p.mean == pytest.approx((0.5 * 4 + 0.6 / 2 * 2 + 0.1 / 2 * 4) * G / 10)
    assert math.isinf(p.jerk)
    assert mv.table(f, braking=True).mean == pytest.approx(-p.mean)


H = "t [s], a [m/s^2]\n"  # a header with units


@pytest.mark.parametrize(("text", "field", "rule"), [
    (H + "0, 0\n2, 1\n1, 0\n", "line 4", "must not decrease"),
    (H + "0, 0\n1, x\n", "line 3", "numbers"),
    (H + "0, 0\n", "profile", "at least two rows"),
    ("t [kg], a [g]\n0, 0\n1, 1\n", "header", "not a time"),
    ("t [s], a [m/s^2], b [m]\n0, 0, 0\n1, 1, 1\n", "header", "two columns"),
    (H + "-1, 0\n1, 1\n", "line 2", ">= 0"),
    (H + "1, 0\n1, nan\n", "line 3", "finite"),
    # Regression: a file without a header lost its first row (read as the header, SI).
    ("0, 0\n1, 1\n2, 0\n", "line 1", "must be a header naming each column's unit"),
    ("t, a\n0, 0\n1, 1\n", "header", "unit in brackets, e.g. 'time [s]'"),
    ("t [s], a\n0, 0\n1, 1\n", "header", "unit in brackets, e.g. 'accel [g]'"),
    ("t [], a [g]\n0, 0\n1, 1\n", "header", "unit in brackets"),
    ("", "profile", "is empty"),
])
def test_bad_tables_name_the_line_and_rule(tmp_path: Path, text: str, field: str,
                                           rule: str) -> None:
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(ArgumentError) as info:
        mv.table(f)
    message = str(info.value)
    assert field in message and rule in message


def test_missing_table_is_a_clear_error(tmp_path: Path) -> None:
    with pytest.raises(ArgumentError, match="cannot be read"):
        mv.table(tmp_path / "nope.csv")


@pytest.mark.parametrize(("call", "field"), [
    (lambda: mv.constant(-1.0, T), "mean_accel"),
    (lambda: mv.constant(A, 0.0), "duration"),
    (lambda: mv.constant(A, math.inf), "duration"),
    (lambda: mv.scurve(A, T, jerk=1.0), "jerk"),
    (lambda: mv.linear(A, T, start=3 * A), "start_accel"),
    (lambda: mv.standard("zigzag", A, T), "profile"),
])
def test_bad_parameters_name_the_field(call: object, field: str) -> None:
    with pytest.raises(ArgumentError) as info:
        call()  # type: ignore[operator]
    assert info.value.problems[0].field == field


def test_profile_by_name_uses_the_default_maneuver() -> None:
    p = mv.profile("scurve")
    assert p.mean == pytest.approx(mv.DEFAULT.mean_accel, rel=1e-12)
    assert p.duration == mv.DEFAULT.duration
    assert p.settings["jerk_limit_m_s3"] == mv.DEFAULT.jerk
    q = mv.profile("linear", mean_accel=2.0, duration=4.0, braking=True)
    assert (q.name, q.duration) == ("braking-linear", 4.0)
    assert q.mean == pytest.approx(-2.0, rel=1e-12)


@pytest.mark.parametrize(("kwargs", "fields"), [
    ({"name": "zigzag"}, ["profile"]),
    ({"name": "constant", "mean_accel": -4.9}, ["mean_accel"]),
    ({"name": "scurve", "jerk": 0.5}, ["jerk"]),
    ({"name": "p.csv", "mean_accel": 1.0, "jerk": 2.0}, ["mean_accel", "jerk"]),
])
def test_profile_rules_live_in_the_library(kwargs: dict[str, object],
                                           fields: list[str]) -> None:
    with pytest.raises(ArgumentError) as info:
        mv.profile(**kwargs)  # type: ignore[arg-type]
    assert [p.field for p in info.value.problems] == fields


def test_profile_from_a_csv_file(tmp_path: Path) -> None:
    f = tmp_path / "p.csv"
    f.write_text("time [s], accel [g]\n0, 0\n1, 0.2\n2, 0\n")
    p = mv.profile(str(f), braking=True)
    assert p.kind == "table" and p.direction == "braking" and p.duration == 2.0


def test_unused_settings_are_named() -> None:
    assert mv.unused_settings(["scurve"], 10.0, jerk=3.0, t_end=15.0) == []
    assert mv.unused_settings(["constant", "scurve"], 10.0, jerk=3.0) == []
    found = mv.unused_settings(["constant", "linear"], 10.0, jerk=3.0, t_end=5.0)
    assert [p.field for p in found] == ["jerk", "t_end"]
    assert "ignored" in found[0].rule and "shorter than the maneuver (10 s)" in found[1].rule
