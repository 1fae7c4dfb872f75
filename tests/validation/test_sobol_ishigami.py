"""Sobol' indices against the closed form of the Ishigami function (Ishigami & Homma 1990).

    Y = sin x1 + a sin^2 x2 + b x3^4 sin x1,   x_i uniform on [-pi, pi],   a = 7, b = 0.1

Its variance splits exactly (Sobol' & Levitan 1999; Saltelli et al. 2008, sec. 2.4):

    V1  = (1 + b pi^4 / 5)^2 / 2        V2 = a^2 / 8        V3 = 0
    V13 = 8 b^2 pi^8 / 225              V  = V1 + V2 + V13

so S1 = (V1, V2, 0) / V, ST = (V1 + V13, V2, V13) / V and S13 = V13 / V: a parameter with no
effect alone but a large one through an interaction (x3), which separates S1 from ST. The
expected values below are computed from these expressions, not typed in.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from podsim.sweep.sensitivity import (
    first_order_indices,
    ranking,
    saltelli_points,
    sobol_indices,
)

A, B = 7.0, 0.1
NAMES = ("x1", "x2", "x3")
BOUNDS = np.array([[-math.pi, math.pi]] * 3)

V1 = 0.5 * (1.0 + B * math.pi**4 / 5.0) ** 2
V2 = A**2 / 8.0
V13 = 8.0 * B**2 * math.pi**8 / 225.0
V = V1 + V2 + V13
S1_EXACT = np.array([V1, V2, 0.0]) / V
ST_EXACT = np.array([V1 + V13, V2, V13]) / V


def ishigami(x: np.ndarray) -> np.ndarray:
    return np.sin(x[:, 0]) + A * np.sin(x[:, 1]) ** 2 + B * x[:, 2] ** 4 * np.sin(x[:, 0])


def test_closed_form_is_the_known_one() -> None:
    # The literature's rounded values, as a check on the expressions above (4 digits printed).
    assert S1_EXACT == pytest.approx([0.3139, 0.4424, 0.0], abs=5e-5)
    assert ST_EXACT == pytest.approx([0.5576, 0.4424, 0.2437], abs=5e-5)
    # The variance decomposition is complete: V = var(Y) (uniform inputs; 1e6 draws give
    # var(Y) to ~0.3 % at 1 sigma, the kurtosis of x3^4 included).
    x = np.random.default_rng(7).uniform(-math.pi, math.pi, (1_000_000, 3))
    assert np.var(ishigami(x)) == pytest.approx(V, rel=0.01)


def test_saltelli_indices_match_the_closed_form() -> None:
    n = 2**13
    x = saltelli_points(BOUNDS, n, seed=3)
    si = sobol_indices(NAMES, BOUNDS, ishigami(x), seed=3)
    assert si.groups == n and si.groups_dropped == 0 and not si.constant
    # Tolerance: at N = 2^13 SALib's bootstrap 95 % half-widths are 0.017-0.03 for S1 and
    # 0.009-0.03 for ST (checked below), so 0.02 is about one half-width; the scrambled
    # Sobol' sequence converges faster than the i.i.d. bootstrap assumes (errors of 1e-3
    # were seen across seeds 0-3), so this leaves room and still fails a wrong estimator,
    # whose error would be of the size of the indices.
    assert si.S1 == pytest.approx(S1_EXACT, abs=0.02)
    assert si.ST == pytest.approx(ST_EXACT, abs=0.02)
    # The confidence intervals bracket the truth and are not vacuously wide.
    assert np.all(np.abs(si.S1 - S1_EXACT) <= si.S1_conf)
    assert np.all(np.abs(si.ST - ST_EXACT) <= si.ST_conf)
    assert np.all(si.S1_conf < 0.04) and np.all(si.ST_conf < 0.04)
    # The interaction shows: x3 matters only with x1.
    assert si.ST[2] - si.S1[2] == pytest.approx(V13 / V, abs=0.03)
    assert [name for name, _ in ranking(si)] == ["x1", "x2", "x3"]
    assert [name for name, _ in ranking(si, "S1")][:2] == ["x2", "x1"]


def test_second_order_index_of_the_interaction() -> None:
    x = saltelli_points(BOUNDS, 2**11, seed=1, second_order=True)
    si = sobol_indices(NAMES, BOUNDS, ishigami(x), seed=1, second_order=True)
    assert si.S2 is not None and si.S2_conf is not None
    exact = np.array([[math.nan, 0.0, V13 / V], [0.0, math.nan, 0.0],
                      [V13 / V, 0.0, math.nan]])
    off = ~np.eye(3, dtype=bool)
    # Saltelli's 2002 S2 estimator is the noisiest of the three (half-widths 0.055-0.076 at
    # N = 2^11, errors of 0.004 seen across seeds 0-2): the CI is the tolerance.
    assert np.all(np.abs(si.S2[off] - exact[off]) <= si.S2_conf[off])
    assert np.all(si.S2_conf[off] < 0.1)
    assert np.array_equal(si.S2, si.S2.T, equal_nan=True)


def test_rbd_fast_on_a_latin_hypercube_matches_the_closed_form() -> None:
    from scipy.stats import qmc

    n = 4096
    unit = qmc.LatinHypercube(3, rng=np.random.default_rng(11)).random(n)
    x = BOUNDS[:, 0] + unit * (BOUNDS[:, 1] - BOUNDS[:, 0])
    fo = first_order_indices(NAMES, BOUNDS, x, ishigami(x), seed=11)
    assert fo.rows == n and fo.rows_dropped == 0
    # Tolerance: RBD-FAST's bootstrap (half-size resamples, so conservative by ~sqrt 2)
    # gives 95 % half-widths of 0.007-0.035 at n = 4096; errors up to 0.012 were seen across
    # seeds 0-3. 0.03 is about one half-width; the CI brackets the truth.
    assert fo.S1 == pytest.approx(S1_EXACT, abs=0.03)
    assert np.all(np.abs(fo.S1 - S1_EXACT) <= fo.S1_conf)
    assert [name for name, _ in ranking(fo)] == ["x2", "x1", "x3"]
