"""Global sensitivity of any measure to a sweep's parameters: Sobol' indices through SALib.

Two estimators, for two kinds of sample:

- :func:`sobol_indices` on a Saltelli sample (:func:`saltelli_points`): first-order ``S1``
  (the share of the output's variance that one parameter explains alone), total ``ST`` (the
  share it takes part in, interactions included) and optionally second-order ``S2``, each
  with a bootstrap confidence interval. It costs ``points x (P + 2)`` evaluations (``P``
  parameters; ``points x (2P + 2)`` with ``S2``) and needs that exact layout.
- :func:`first_order_indices` on any space-filling sample (Latin hypercube, Sobol', random):
  ``S1`` only, by RBD-FAST (random balance design Fourier amplitude sensitivity test: the
  output, reordered along each parameter, is read for its low harmonics). It reuses a sweep
  already run, but says nothing about interactions (``ST - S1``).

RBD-FAST rather than the moment-independent delta measure for the second: its ``S1`` is the
same variance share that :func:`sobol_indices` estimates, so the two rank parameters on one
scale; it is a few FFTs per parameter where the delta measure's kernel density estimates
grow with the square of the sample; and it comes with a bias correction for small samples.

The Saltelli estimators (SALib's, on the output standardised to zero mean and unit variance):
with ``A`` and ``B`` two independent base samples of ``N`` points and ``AB_j`` the matrix A
with its column j taken from B::

    V     = var(f(A), f(B))                                  (both halves pooled)
    S1_j  = mean( f(B) (f(AB_j) - f(A)) ) / V                (Saltelli et al. 2010)
    ST_j  = mean( (f(A) - f(AB_j))^2 ) / (2 V)               (Jansen 1999)

and ``S2`` by Saltelli 2002 from the extra matrices ``BA_j``. Each confidence interval is
``z * std`` of the estimate over 100 bootstrap resamples of the groups, ``z`` the normal
quantile of the level: a 95 % interval is about two standard errors of an i.i.d. sample, so
it overstates the error of the scrambled Sobol' sequence, which converges faster.

References: I. M. Sobol' (2001), Math. Comput. Simul. 55, 271-280; A. Saltelli (2002),
Comput. Phys. Commun. 145, 280-297; M. J. W. Jansen (1999), Comput. Phys. Commun. 117,
35-43; A. Saltelli et al. (2010), Comput. Phys. Commun. 181, 259-270; S. Tarantola,
D. Gatelli, T. Mara (2006), Reliab. Eng. Syst. Saf. 91, 717-727; J.-Y. Tissot, C. Prieur
(2012), Reliab. Eng. Syst. Saf. 107, 205-213.

The indices describe the output's variance over the sampled distribution: uniform over each
parameter's range, or over its logarithm for a log-scale parameter. They change with the
ranges; a result keeps the bounds it refers to. Failed points (NaN or infinite output) cannot
enter a variance: they are dropped and counted, and the indices then describe the region
where the measure exists, which is biased if the failures cluster.

SALib is imported on first use (the ``sweep`` extra).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from podsim.core.errors import ArgumentError, MissingDependency, Problem
from podsim.core.results import Result, note, quantity

if TYPE_CHECKING:
    from types import ModuleType

#: Fewest whole Saltelli groups (base points) :func:`sobol_indices` accepts after dropping
#: failed ones: below some thirty the bootstrap behind the confidence intervals (and the
#: normal approximation it uses) is itself unreliable.
MIN_GROUPS = 32
#: Harmonics RBD-FAST sums (SALib's ``M``; its default, adequate for smooth responses).
HARMONICS = 10
#: Fewest usable rows :func:`first_order_indices` accepts, as a multiple of the harmonics:
#: the small-sample bias correction subtracts ``2M/n``-proportional terms and degrades once
#: that ratio is large.
MIN_ROWS_PER_HARMONIC = 10
#: Bootstrap resamples behind every confidence interval.
RESAMPLES = 100

Measure = Literal["S1", "ST"]


def _salib(module: str) -> ModuleType:
    import importlib

    try:
        return importlib.import_module(f"SALib.{module}")
    except ImportError as exc:
        raise MissingDependency("Sobol' indices need the SALib package: pip install "
                                f"'podsim[sweep]' ({exc})") from exc


def _bad(where: str, value: Any, rule: str) -> ArgumentError:
    return ArgumentError(Problem(where, value, rule))


def _check_seed(seed: int) -> int:
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise _bad("seed", seed, "must be a whole number >= 0")
    return int(seed)


def _check_bounds(bounds: Any, log: Sequence[bool] | None,
                  names: Sequence[str] | None = None) -> tuple[np.ndarray, tuple[bool, ...]]:
    b = np.asarray(bounds, dtype=float)
    if b.ndim != 2 or b.shape[1] != 2 or b.shape[0] < 1:
        raise _bad("bounds", b.shape, "must be an array (parameters, 2) of low, high")
    if not np.all(np.isfinite(b)):
        raise _bad("bounds", b.tolist(), "must be finite")
    for j, (low, high) in enumerate(b):
        if not high > low:
            raise _bad(f"bounds[{j}]", (low, high), "high must be above low")
    if names is not None:
        if len(names) != len(b):
            raise _bad("names", list(names), f"must name each of the {len(b)} parameters")
        if len(set(names)) != len(names):
            raise _bad("names", list(names), "must be distinct")
    flags = tuple(bool(x) for x in log) if log is not None else (False,) * len(b)
    if len(flags) != len(b):
        raise _bad("log", list(flags), f"must give one flag for each of the {len(b)} "
                   "parameters")
    for j, on in enumerate(flags):
        if on and not b[j, 0] > 0:
            raise _bad(f"bounds[{j}]", tuple(b[j]), "must be positive on a log scale")
    return b, flags


def _salib_problem(bounds: np.ndarray, names: Sequence[str] | None = None) -> dict[str, Any]:
    p = len(bounds)
    return {"num_vars": p, "names": list(names) if names is not None
            else [f"x{j}" for j in range(p)], "bounds": bounds.tolist()}


def group_size(parameters: int, second_order: bool = False) -> int:
    """Rows of one Saltelli group: ``P + 2`` (``2P + 2`` with second-order indices).

    Parameters
    ----------
    parameters : int
        The number of parameters ``P``.
    second_order : bool
        Whether the sample carries the cross matrices for ``S2``.

    Returns
    -------
    int
        The rows SALib writes for each base point, in order: A, the P columns of B put in A,
        (the P columns of A put in B,) B.
    """
    return 2 * parameters + 2 if second_order else parameters + 2


def saltelli_points(bounds: np.ndarray, points: int, seed: int, *,
                    second_order: bool = False,
                    log: Sequence[bool] | None = None) -> np.ndarray:
    """Saltelli's sample on a scrambled Sobol' sequence, for :func:`sobol_indices`.

    Parameters
    ----------
    bounds : numpy.ndarray
        ``(P, 2)``: the low and high value of each parameter.
    points : int
        Base points ``N``, a power of two (the Sobol' sequence's balance needs it).
    seed : int
        Seeds the sequence's scrambling (whole number >= 0); the same seed gives the same
        array, bit for bit.
    second_order : bool
        Add the rows second-order indices need.
    log : sequence of bool, optional
        Per parameter: sample its logarithm uniformly (its bounds must be positive).

    Returns
    -------
    numpy.ndarray
        ``(N * (P + 2), P)`` (``N * (2P + 2)`` rows with ``second_order``): groups of
        :func:`group_size` consecutive rows, the layout :func:`sobol_indices` reads.

    Raises
    ------
    ArgumentError
        If ``points`` is not a power of two, the bounds are not finite increasing pairs (or
        not positive on a log scale), or the seed is not a whole number >= 0.
    MissingDependency
        If SALib is not installed.
    """
    if (isinstance(points, bool) or not isinstance(points, int | np.integer) or points < 1
            or points & (points - 1)):
        raise _bad("points", points, "must be a power of two (1, 2, 4, ... 1024, ...) for "
                   "Saltelli's sample")
    b, flags = _check_bounds(bounds, log)
    seed = _check_seed(seed)
    sobol = _salib("sample.sobol")
    space = b.copy()
    logged = np.asarray(flags, dtype=bool)
    space[logged] = np.log(b[logged])
    x = np.asarray(sobol.sample(_salib_problem(space), int(points),
                                calc_second_order=second_order, scramble=True, seed=seed),
                   dtype=float)
    x[:, logged] = np.exp(x[:, logged])
    return x


@dataclass(frozen=True)
class SobolIndices(Result):
    """Sobol' indices of one output from a Saltelli sample (:func:`sobol_indices`)."""

    names: tuple[str, ...] = field(metadata=note("the parameters, in the sample's order"))
    S1: np.ndarray = field(metadata=quantity("1", "first-order index of each parameter"))
    S1_conf: np.ndarray = field(metadata=quantity("1", "half-width of S1's confidence "
                                                  "interval"))
    ST: np.ndarray = field(metadata=quantity("1", "total index of each parameter"))
    ST_conf: np.ndarray = field(metadata=quantity("1", "half-width of ST's confidence "
                                                  "interval"))
    S2: np.ndarray | None = field(metadata=quantity("1", "second-order index of each pair "
                                                    "(symmetric, NaN on the diagonal); None "
                                                    "unless asked"))
    S2_conf: np.ndarray | None = field(metadata=quantity("1", "half-width of S2's "
                                                         "confidence interval"))
    confidence: float = field(metadata=quantity("1", "level of the confidence intervals"))
    groups: int = field(metadata=note("Saltelli groups (base points) the indices use"))
    groups_dropped: int = field(metadata=note("groups left out because one of their rows "
                                              "failed (NaN or infinite output)"))
    points: int = field(metadata=note("rows of the sample given, failed ones included"))
    constant: bool = field(metadata=note("the output did not vary over the base rows: no "
                                         "variance to share, every index is reported 0"))
    bounds: np.ndarray = field(metadata=note("(P, 2) the ranges the indices refer to"))
    log: tuple[bool, ...] = field(metadata=note("per parameter: sampled uniform in its "
                                                "logarithm"))
    seed: int = field(metadata=note("seed of the bootstrap resampling"))
    method: str = field(default="Saltelli et al. 2010 (S1), Jansen 1999 (ST), Saltelli 2002 "
                                "(S2); bootstrap confidence intervals (SALib sobol)",
                        metadata=note("the estimators"))


@dataclass(frozen=True)
class FirstOrderIndices(Result):
    """First-order indices of one output from any sample (:func:`first_order_indices`)."""

    names: tuple[str, ...] = field(metadata=note("the parameters, in the sample's order"))
    S1: np.ndarray = field(metadata=quantity("1", "first-order index of each parameter"))
    S1_conf: np.ndarray = field(metadata=quantity("1", "half-width of S1's confidence "
                                                  "interval"))
    confidence: float = field(metadata=quantity("1", "level of the confidence intervals"))
    rows: int = field(metadata=note("rows the indices use"))
    rows_dropped: int = field(metadata=note("rows left out because their output failed (NaN "
                                            "or infinite)"))
    constant: bool = field(metadata=note("the output did not vary: every index is reported "
                                         "0"))
    bounds: np.ndarray = field(metadata=note("(P, 2) the ranges the indices refer to"))
    seed: int = field(metadata=note("seed of the bootstrap resampling"))
    harmonics: int = field(default=HARMONICS, metadata=note("harmonics summed (M)"))
    method: str = field(default="RBD-FAST with Tissot-Prieur 2012 bias correction; bootstrap "
                                "confidence intervals on half-size resamples (SALib rbd_fast)",
                        metadata=note("the estimator"))


def sobol_indices(names: Sequence[str], bounds: np.ndarray, Y: np.ndarray, *, seed: int,
                  second_order: bool = False, log: Sequence[bool] | None = None,
                  confidence: float = 0.95, min_groups: int = MIN_GROUPS,
                  X: np.ndarray | None = None) -> SobolIndices:
    """Sobol' indices of an output over a Saltelli sample (:func:`saltelli_points`).

    Saltelli's estimators combine the rows of a group (A, the P mixed rows, B), so a failed
    row spoils its group: every group with a NaN or infinite output is dropped whole and
    counted in ``groups_dropped``; the rest are a valid, smaller sample. A constant output
    (no variance over the base rows A and B) gives every index 0 with ``constant`` set.

    Parameters
    ----------
    names : sequence of str
        The parameters, in the sample's column order.
    bounds : numpy.ndarray
        ``(P, 2)``: the ranges sampled (kept in the result: the indices depend on them).
    Y : numpy.ndarray
        ``(rows,)``: the output at each row of the sample, in its order; NaN where a point
        failed.
    seed : int
        Seeds the bootstrap resampling of the confidence intervals (whole number >= 0).
    second_order : bool
        The sample has the second-order rows (as sampled); then ``S2`` is estimated too.
    log : sequence of bool, optional
        Per parameter: sampled uniform in its logarithm (recorded; the indices themselves
        are computed from the output alone).
    confidence : float
        Level of the confidence intervals, in (0, 1).
    min_groups : int
        Fewest whole groups accepted after dropping the failed ones.
    X : numpy.ndarray, optional
        ``(rows, P)``: the sample itself. Given, its layout is checked (each mixed row is A
        with one column from B), which catches rows out of order or a sample drawn with the
        other ``second_order`` setting (the row count alone cannot always tell).

    Returns
    -------
    SobolIndices
        S1, ST (and S2) with the half-widths of their confidence intervals and the counts.

    Raises
    ------
    ArgumentError
        If ``Y`` is not whole groups of :func:`group_size` rows (or ``X`` not Saltelli's
        layout), fewer than ``min_groups`` groups remain, the names or bounds do not match,
        or ``confidence`` is not in (0, 1).
    MissingDependency
        If SALib is not installed.
    """
    b, flags = _check_bounds(bounds, log, names)
    seed = _check_seed(seed)
    _check_confidence(confidence)
    if isinstance(min_groups, bool) or not isinstance(min_groups, int) or min_groups < 2:
        raise _bad("min_groups", min_groups, "must be a whole number >= 2")
    p = len(b)
    step = group_size(p, second_order)
    y = np.asarray(Y, dtype=float)
    if y.ndim != 1 or y.size == 0 or y.size % step:
        raise _bad("Y", y.shape, f"must be whole Saltelli groups of {step} rows "
                   f"({p} parameters{', second order' if second_order else ''})")
    if X is not None:
        _check_layout(np.asarray(X, dtype=float), b, y.size, second_order)
    grouped = y.reshape(-1, step)
    ok = np.all(np.isfinite(grouped), axis=1)
    kept = grouped[ok]
    if len(kept) < min_groups:
        raise _bad("Y", f"{len(kept)} of {len(grouped)} groups without a failed row",
                   f"Sobol' indices need at least {min_groups} whole groups")
    base = np.concatenate([kept[:, 0], kept[:, -1]])
    common: dict[str, Any] = dict(
        names=tuple(names), confidence=float(confidence), groups=len(kept),
        groups_dropped=int(np.count_nonzero(~ok)), points=int(y.size), bounds=b, log=flags,
        seed=seed)
    if np.ptp(base) == 0.0:
        zero = np.zeros(p)
        pair = np.where(np.eye(p, dtype=bool), math.nan, 0.0) if second_order else None
        return SobolIndices(S1=zero, S1_conf=zero.copy(), ST=zero.copy(),
                            ST_conf=zero.copy(), S2=pair,
                            S2_conf=None if pair is None else pair.copy(), constant=True,
                            **common)
    sobol = _salib("analyze.sobol")
    with warnings.catch_warnings():
        # A bootstrap resample whose A and B rows happen to be equal estimates 0 (SALib
        # warns each time); it widens the interval, which is the honest outcome.
        warnings.filterwarnings("ignore", message="Constant values encountered")
        # SALib seeds its resampling only for a truthy seed (0 would fall back to the
        # global generator), so it gets a generator of its own.
        si = sobol.analyze(_salib_problem(b, names), kept.ravel(),
                           calc_second_order=second_order, num_resamples=RESAMPLES,
                           conf_level=confidence, seed=np.random.default_rng(seed))
    s2 = s2c = None
    if second_order:
        s2, s2c = _symmetric(np.asarray(si["S2"])), _symmetric(np.asarray(si["S2_conf"]))
    return SobolIndices(S1=np.asarray(si["S1"], dtype=float),
                        S1_conf=np.asarray(si["S1_conf"], dtype=float),
                        ST=np.asarray(si["ST"], dtype=float),
                        ST_conf=np.asarray(si["ST_conf"], dtype=float), S2=s2, S2_conf=s2c,
                        constant=False, **common)


def _check_layout(x: np.ndarray, bounds: np.ndarray, rows: int, second_order: bool) -> None:
    p = len(bounds)
    step = group_size(p, second_order)
    if x.shape != (rows, p):
        raise _bad("X", x.shape, f"must be ({rows}, {p}): one row per output")
    g = x.reshape(-1, step, p)
    a, b = g[:, 0], g[:, -1]
    # Equal up to a round trip through a design file (a few ulps), not merely close.
    tol = 1e-9 * np.maximum(np.abs(bounds).max(axis=1), bounds[:, 1] - bounds[:, 0])
    blocks = [(a, b, 1)] + ([(b, a, 1 + p)] if second_order else [])
    for base, other, first in blocks:
        for j in range(p):
            want = base.copy()
            want[:, j] = other[:, j]
            if np.any(np.abs(g[:, first + j] - want) > tol):
                raise _bad("X", f"rows {first + j} of each group of {step}",
                           "are not Saltelli's layout"
                           f"{' with' if second_order else ' without'} second order (rows "
                           "out of order, or sampled with the other second_order setting)")


def _symmetric(upper: np.ndarray) -> np.ndarray:
    out = np.where(np.isnan(upper), upper.T, upper)
    np.fill_diagonal(out, math.nan)
    return np.asarray(out, dtype=float)


def _check_confidence(confidence: float) -> None:
    if not (isinstance(confidence, int | float) and 0.0 < confidence < 1.0):
        raise _bad("confidence", confidence, "must be a level between 0 and 1 (e.g. 0.95)")


def first_order_indices(names: Sequence[str], bounds: np.ndarray, X: np.ndarray,
                        Y: np.ndarray, *, seed: int,
                        confidence: float = 0.95) -> FirstOrderIndices:
    """First-order indices of an output over any space-filling sample, by RBD-FAST.

    Use it on a sweep already run with a Latin hypercube, Sobol' or random sample; for total
    indices (interactions) run a Saltelli sample and :func:`sobol_indices`. The method orders
    the rows along each parameter, so it depends only on the ranks of each column (a log
    scale changes nothing). A parameter with few distinct values (an integer count, a grid's
    levels) makes steps along the reordered output whose harmonics reach beyond the ten
    summed: with 2 to 5 values its S1 came out 0.02 to 0.03 low in trials (2000 rows).
    Rows whose output failed (NaN or infinite) are dropped and counted.

    Parameters
    ----------
    names : sequence of str
        The parameters, in the sample's column order.
    bounds : numpy.ndarray
        ``(P, 2)``: the ranges sampled; every row of ``X`` must lie inside them.
    X : numpy.ndarray
        ``(rows, P)``: the sample's parameter values.
    Y : numpy.ndarray
        ``(rows,)``: the output at each row; NaN where a point failed.
    seed : int
        Seeds the bootstrap resampling of the confidence intervals (whole number >= 0).
    confidence : float
        Level of the confidence intervals, in (0, 1).

    Returns
    -------
    FirstOrderIndices
        S1 with the half-width of its confidence interval, and the counts.

    Raises
    ------
    ArgumentError
        If the shapes do not match, ``X`` is not finite or leaves the bounds, a column does
        not vary, fewer than ``MIN_ROWS_PER_HARMONIC x HARMONICS`` rows remain, or
        ``confidence`` is not in (0, 1).
    MissingDependency
        If SALib is not installed.
    """
    b, _ = _check_bounds(bounds, None, names)
    seed = _check_seed(seed)
    _check_confidence(confidence)
    p = len(b)
    x = np.asarray(X, dtype=float)
    y = np.asarray(Y, dtype=float)
    if x.ndim != 2 or x.shape[1] != p:
        raise _bad("X", x.shape, f"must be (rows, {p}): one column per parameter")
    if y.shape != (len(x),):
        raise _bad("Y", y.shape, f"must hold one output per row of X ({len(x)},)")
    if not np.all(np.isfinite(x)):
        raise _bad("X", "non-finite values", "every parameter value must be finite")
    outside = np.any((x < b[:, 0]) | (x > b[:, 1]), axis=0)
    if outside.any():
        j = int(np.argmax(outside))
        raise _bad(f"X[:, {j}]", (float(x[:, j].min()), float(x[:, j].max())),
                   f"leaves the bounds of {names[j]} {tuple(b[j])}")
    ok = np.isfinite(y)
    x, y = x[ok], y[ok]
    need = MIN_ROWS_PER_HARMONIC * HARMONICS
    if len(y) < need:
        raise _bad("Y", f"{len(y)} of {len(ok)} rows with a finite output",
                   f"RBD-FAST needs at least {need} rows")
    flat = np.ptp(x, axis=0) == 0.0
    if flat.any():
        j = int(np.argmax(flat))
        raise _bad(f"X[:, {j}]", float(x[0, j]), f"{names[j]} does not vary over the rows "
                   "used")
    common: dict[str, Any] = dict(names=tuple(names), confidence=float(confidence),
                                  rows=len(y), rows_dropped=int(np.count_nonzero(~ok)),
                                  bounds=b, seed=seed)
    if np.ptp(y) == 0.0:
        return FirstOrderIndices(S1=np.zeros(p), S1_conf=np.zeros(p), constant=True,
                                 **common)
    rbd = _salib("analyze.rbd_fast")
    si = rbd.analyze(_salib_problem(b, names), x, y, M=HARMONICS, num_resamples=RESAMPLES,
                     conf_level=confidence, seed=seed)
    return FirstOrderIndices(S1=np.asarray(si["S1"], dtype=float),
                             S1_conf=np.asarray(si["S1_conf"], dtype=float), constant=False,
                             **common)


def ranking(indices: SobolIndices | FirstOrderIndices,
            measure: Measure | None = None) -> list[tuple[str, float]]:
    """The parameters from the most to the least influential.

    Parameters
    ----------
    indices : SobolIndices or FirstOrderIndices
        The indices of one output.
    measure : {'ST', 'S1'}, optional
        The index to rank by; by default ``ST`` where there is one (it counts interactions),
        else ``S1``.

    Returns
    -------
    list of (str, float)
        ``(name, index)`` pairs, largest index first; equal indices keep the sample's order.

    Raises
    ------
    ArgumentError
        If ``measure`` is not one the indices have.
    """
    have = ("S1", "ST") if isinstance(indices, SobolIndices) else ("S1",)
    chosen = measure if measure is not None else have[-1]
    if chosen not in have:
        raise _bad("measure", measure, f"must be one of {', '.join(have)} for these indices")
    values = np.asarray(getattr(indices, chosen), dtype=float)
    order = sorted(range(len(values)), key=lambda j: -values[j])
    return [(indices.names[j], float(values[j])) for j in order]


__all__ = ["HARMONICS", "MIN_GROUPS", "FirstOrderIndices", "SobolIndices",
           "first_order_indices", "group_size", "ranking", "saltelli_points", "sobol_indices"]
