"""The sensitivity helpers: Saltelli samples, failed points, constant outputs, bad arguments."""

from __future__ import annotations

import json
import math
import sys

import numpy as np
import pytest

from podsim.core.errors import ArgumentError, MissingDependency
from podsim.sweep.sensitivity import (
    HARMONICS,
    MIN_GROUPS,
    MIN_ROWS_PER_HARMONIC,
    first_order_indices,
    group_size,
    ranking,
    saltelli_points,
    sobol_indices,
)

NAMES = ("a", "b", "c")
BOUNDS = np.array([[0.0, 1.0], [1.0, 100.0], [-2.0, 2.0]])
LOG = (False, True, False)


def linear(x: np.ndarray) -> np.ndarray:
    """An additive output: every index is first order (S1 = ST)."""
    return 3.0 * x[:, 0] + 0.02 * x[:, 1] + 0.5 * x[:, 2]


def test_saltelli_points_layout_bounds_and_seed() -> None:
    x = saltelli_points(BOUNDS, 64, seed=0, log=LOG)
    assert x.shape == (64 * group_size(3), 3) == (64 * 5, 3)
    assert np.all(x >= BOUNDS[:, 0]) and np.all(x <= BOUNDS[:, 1])
    # Bit for bit the same with the same seed (seed 0 included), different with another.
    assert np.array_equal(x, saltelli_points(BOUNDS, 64, seed=0, log=LOG))
    assert not np.array_equal(x, saltelli_points(BOUNDS, 64, seed=1, log=LOG))
    # A group: A, then A with column j from B (j = 0, 1, 2), then B.
    g = x[:5]
    for j in range(3):
        mixed = g[1 + j]
        assert mixed[j] == g[4][j]
        assert np.array_equal(np.delete(mixed, j), np.delete(g[0], j))
    # The log-scale column is uniform in its logarithm: its log median sits mid-range
    # (1 and 100 -> 10; 64 x 5 rows of a balanced sequence, 10 % margin on the log).
    assert math.log10(np.median(x[:, 1])) == pytest.approx(1.0, abs=0.1)
    assert saltelli_points(BOUNDS, 8, 2, second_order=True).shape == (8 * 8, 3)


@pytest.mark.parametrize("points", [0, 3, 100, 2.0])
def test_saltelli_points_refuses_non_powers_of_two(points: object) -> None:
    with pytest.raises(ArgumentError, match=r"points.*power of two"):
        saltelli_points(BOUNDS, points, 0)  # type: ignore[arg-type]


def test_bad_bounds_and_log_are_refused() -> None:
    with pytest.raises(ArgumentError, match=r"bounds\[0\].*high must be above low"):
        saltelli_points(np.array([[1.0, 1.0]]), 8, 0)
    with pytest.raises(ArgumentError, match=r"bounds\[2\].*positive on a log scale"):
        saltelli_points(BOUNDS, 8, 0, log=(False, False, True))
    with pytest.raises(ArgumentError, match=r"log.*one flag"):
        saltelli_points(BOUNDS, 8, 0, log=(True,))
    with pytest.raises(ArgumentError, match="seed"):
        saltelli_points(BOUNDS, 8, -1)
    with pytest.raises(ArgumentError, match=r"names.*distinct"):
        sobol_indices(("a", "a", "c"), BOUNDS, np.zeros(5 * 64), seed=0)


def test_failed_rows_drop_their_whole_group() -> None:
    n = 128
    x = saltelli_points(BOUNDS, n, seed=4, log=LOG)
    y = linear(x)
    step = group_size(3)
    broken = y.copy()
    broken[[0, 7, 8, 9 * step + 2]] = np.nan  # groups 0, 1 (two rows) and 9
    broken[40 * step + 4] = np.inf  # group 40: an infinite output is a failure too
    si = sobol_indices(NAMES, BOUNDS, broken, seed=4, log=LOG)
    assert si.groups_dropped == 4 and si.groups == n - 4 and si.points == n * step
    # The same indices as the sample without those groups, bit for bit.
    keep = np.setdiff1d(np.arange(n), [0, 1, 9, 40])
    rows = (keep[:, None] * step + np.arange(step)).ravel()
    ref = sobol_indices(NAMES, BOUNDS, y[rows], seed=4, log=LOG)
    for name in ("S1", "S1_conf", "ST", "ST_conf"):
        assert np.array_equal(getattr(si, name), getattr(ref, name)), name
    assert ref.groups_dropped == 0 and ref.points == (n - 4) * step
    # An additive output: S1 = ST = c_j^2 var(x_j) / var(Y), within the 95 % interval.
    var = np.array([9.0 / 12, 0.02**2 * np.var(x[:, 1]), 0.25 * 16 / 12])
    assert np.all(np.abs(si.ST - var / var.sum()) <= si.ST_conf + 0.02)
    assert si.log == LOG and np.array_equal(si.bounds, BOUNDS)


def test_too_few_whole_groups_are_refused() -> None:
    x = saltelli_points(BOUNDS, 64, seed=0)
    y = linear(x)
    step = group_size(3)
    y[np.arange(0, (64 - MIN_GROUPS + 1) * step, step)] = np.nan  # 33 groups broken
    with pytest.raises(ArgumentError, match=f"31 of 64 groups.*at least {MIN_GROUPS}"):
        sobol_indices(NAMES, BOUNDS, y, seed=0)
    y = linear(x)
    y[np.arange(0, (64 - MIN_GROUPS) * step, step)] = np.nan  # exactly the minimum left
    assert sobol_indices(NAMES, BOUNDS, y, seed=0).groups == MIN_GROUPS


def test_rows_that_are_not_whole_groups_are_refused() -> None:
    y = linear(saltelli_points(BOUNDS, 64, seed=0))
    with pytest.raises(ArgumentError, match="whole Saltelli groups of 5 rows"):
        sobol_indices(NAMES, BOUNDS, y[:-1], seed=0)
    with pytest.raises(ArgumentError, match=r"groups of 8 rows.*second order"):
        sobol_indices(NAMES, BOUNDS, y[: 8 * 33 + 1], seed=0, second_order=True)
    # 64 groups of 5 rows are also 40 groups of 8: only the sample itself can tell.
    x = saltelli_points(BOUNDS, 64, seed=0)
    assert sobol_indices(NAMES, BOUNDS, y, seed=0, X=x).groups == 64
    with pytest.raises(ArgumentError, match="not Saltelli's layout with second order"):
        sobol_indices(NAMES, BOUNDS, y, seed=0, second_order=True, X=x)
    shuffled = np.random.default_rng(0).permutation(len(x))
    with pytest.raises(ArgumentError, match="rows out of order"):
        sobol_indices(NAMES, BOUNDS, y[shuffled], seed=0, X=x[shuffled])
    x2 = saltelli_points(BOUNDS, 32, seed=0, second_order=True)
    assert sobol_indices(NAMES, BOUNDS, linear(x2), seed=0, second_order=True,
                         X=x2 * (1 + 1e-15)).groups == 32
    with pytest.raises(ArgumentError, match="confidence"):
        sobol_indices(NAMES, BOUNDS, y, seed=0, confidence=95)


def test_constant_output_gives_zero_indices_and_a_flag() -> None:
    # Warnings are errors in the suite: no division by a zero variance may happen.
    n = 64
    y = np.full(n * group_size(3, True), 4.2)
    si = sobol_indices(NAMES, BOUNDS, y, seed=0, second_order=True)
    assert si.constant
    assert np.array_equal(si.S1, np.zeros(3)) and np.array_equal(si.ST, np.zeros(3))
    assert si.S2 is not None and np.all(si.S2[~np.eye(3, dtype=bool)] == 0.0)
    # Constant over the base rows A and B only (the mixed rows vary): no variance estimate.
    x = saltelli_points(BOUNDS, n, seed=0)
    y = linear(x)
    step = group_size(3)
    y[0::step] = 1.0
    y[step - 1::step] = 1.0
    assert sobol_indices(NAMES, BOUNDS, y, seed=0).constant
    fo = first_order_indices(NAMES, BOUNDS, x, np.full(len(x), -1.0), seed=0)
    assert fo.constant and np.array_equal(fo.S1, np.zeros(3))


def test_the_seed_drives_the_bootstrap_only() -> None:
    y = linear(saltelli_points(BOUNDS, 64, seed=0))
    a, b = sobol_indices(NAMES, BOUNDS, y, seed=0), sobol_indices(NAMES, BOUNDS, y, seed=0)
    c = sobol_indices(NAMES, BOUNDS, y, seed=5)
    assert np.array_equal(a.S1_conf, b.S1_conf) and np.array_equal(a.ST_conf, b.ST_conf)
    assert np.array_equal(a.S1, c.S1) and not np.array_equal(a.S1_conf, c.S1_conf)


def test_first_order_indices_drop_failed_rows_and_check_the_sample() -> None:
    rng = np.random.default_rng(2)
    x = BOUNDS[:, 0] + rng.random((500, 3)) * (BOUNDS[:, 1] - BOUNDS[:, 0])
    y = linear(x)
    y[[3, 30, 300]] = np.nan
    fo = first_order_indices(NAMES, BOUNDS, x, y, seed=0)
    assert fo.rows == 497 and fo.rows_dropped == 3
    ok = np.isfinite(y)
    ref = first_order_indices(NAMES, BOUNDS, x[ok], y[ok], seed=0)
    assert np.array_equal(fo.S1, ref.S1) and np.array_equal(fo.S1_conf, ref.S1_conf)
    need = MIN_ROWS_PER_HARMONIC * HARMONICS
    with pytest.raises(ArgumentError, match=f"at least {need} rows"):
        first_order_indices(NAMES, BOUNDS, x[: need], y[: need], seed=0)
    with pytest.raises(ArgumentError, match=r"X\[:, 1\].*leaves the bounds of b"):
        first_order_indices(NAMES, BOUNDS, x * [1, 2, 1], y, seed=0)
    flat = x.copy()
    flat[:, 2] = 0.5
    with pytest.raises(ArgumentError, match="c does not vary"):
        first_order_indices(NAMES, BOUNDS, flat, y, seed=0)
    with pytest.raises(ArgumentError, match="one output per row"):
        first_order_indices(NAMES, BOUNDS, x, y[:-1], seed=0)


def test_ranking_and_export() -> None:
    x = saltelli_points(BOUNDS, 64, seed=0)
    si = sobol_indices(NAMES, BOUNDS, linear(x), seed=0)
    order = ranking(si)
    assert [v for _, v in order] == sorted((v for _, v in order), reverse=True)
    assert order[0][0] == "a" and dict(order) == dict(zip(NAMES, si.ST.tolist(), strict=True))
    fo = first_order_indices(NAMES, BOUNDS, x, linear(x), seed=0)
    with pytest.raises(ArgumentError, match=r"measure.*S1"):
        ranking(fo, "ST")
    out = json.loads(json.dumps(si.to_dict()))
    assert out["names"] == list(NAMES) and len(out["ST"]) == 3 and out["S2"] is None
    assert out["units"]["S1"] == "1" and out["groups"] == 64


def test_missing_salib_says_how_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "SALib.sample.sobol", None)
    with pytest.raises(MissingDependency, match=r"podsim\[sweep\]"):
        saltelli_points(BOUNDS, 8, 0)
