"""Vectorised bracketed root finder for monotone residuals (the force laws and the statics).

The cushion mass balances are monotone in their unknown pressure with the root bracketed by
physics (for example the cavity pressure lies between the tube and the supply pressure), so a
safeguarded Newton iteration ("rtsafe", Press et al., *Numerical Recipes*, 3rd ed., §9.4) is both
robust (it never leaves the bracket and falls back to bisection) and fast (quadratic
convergence with the analytic slopes the force laws need anyway). It works elementwise on
arrays of any shape, which a Python loop over scipy's scalar solvers would not.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from podsim.core.errors import SolverError

FloatArray = NDArray[np.float64]
Residual = Callable[[FloatArray], tuple[FloatArray, FloatArray]]


def solve_decreasing(
    fun: Residual,
    lo: FloatArray,
    hi: FloatArray,
    x0: FloatArray | None = None,
    *,
    rtol: float = 1e-12,
    maxiter: int = 200,
    what: str = "root",
) -> FloatArray:
    """Solve ``f(x) = 0`` elementwise for f decreasing with ``f(lo) >= 0 >= f(hi)``.

    Parameters
    ----------
    fun
        Vectorised residual: ``fun(x) -> (f, df/dx)`` with arrays of the shape of ``lo``.
        ``df/dx`` may be infinite or zero; those steps fall back to bisection.
    lo, hi
        Bracket, ``lo <= hi`` elementwise (broadcast to a common shape).
    x0
        Optional start inside the bracket (default: the midpoint).
    rtol
        Convergence when the Newton step or the bracket is below
        ``max(rtol * (hi - lo), 4 eps max(|lo|, |hi|))`` (initial bracket).
    maxiter
        Iteration cap; every step at least halves the bracket or is an accepted Newton step,
        so 200 is never reached for well-posed inputs.
    what
        Name of the unknown for the error message.

    Raises
    ------
    SolverError
        If some element has not converged after ``maxiter`` iterations.
    """
    lo, hi = np.broadcast_arrays(np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64))
    lo = lo.copy()
    hi = hi.copy()
    # Tolerance relative to the bracket width (the pressure differences matter, not their
    # absolute level), floored at a few ulp of x.
    eps = np.finfo(np.float64).eps
    tol = np.maximum(rtol * (hi - lo), 4.0 * eps * np.maximum(np.abs(lo), np.abs(hi)))
    tol = np.maximum(tol, np.finfo(np.float64).tiny)
    x = 0.5 * (lo + hi) if x0 is None else np.clip(np.asarray(x0, dtype=np.float64), lo, hi)
    done = (hi - lo) <= tol
    dx_old = hi - lo
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for _ in range(maxiter):
            f, df = fun(x)
            exact = f == 0.0
            # Keep the bracket: f > 0 means the root is above x (f decreases).
            lo = np.where(f > 0.0, x, lo)
            hi = np.where(f < 0.0, x, hi)
            step = f / df
            newton = x - step
            use_newton = (
                np.isfinite(newton)
                & (newton > lo)
                & (newton < hi)
                & (np.abs(2.0 * step) <= np.abs(dx_old))
            )
            x_new = np.where(use_newton, newton, 0.5 * (lo + hi))
            dx = np.abs(x_new - x)
            # A Newton step below the tolerance (possibly below one ulp of x) is convergence.
            tiny_step = np.isfinite(step) & (np.abs(step) <= tol)
            x_new = np.where(tiny_step, np.clip(newton, lo, hi), x_new)
            converged = done | exact | tiny_step | (dx <= tol) | ((hi - lo) <= tol)
            x = np.where(done | exact, x, x_new)
            dx_old = np.where(use_newton, dx, hi - lo)
            done = converged
            if np.all(done):
                return np.asarray(x, dtype=np.float64)
    raise SolverError(
        f"{what}: bracketed Newton did not converge in {maxiter} iterations for "
        f"{int(np.sum(~done))} of {done.size} points"
    )


def solve_decreasing_scalar(
    fun: Callable[[float], tuple[float, float]],
    lo: float,
    hi: float,
    x0: float | None = None,
    *,
    rtol: float = 1e-12,
    maxiter: int = 200,
    what: str = "root",
) -> float:
    """:func:`solve_decreasing` for one unknown, in plain floats (no array overhead per step).

    Parameters
    ----------
    fun
        ``fun(x) -> (f, df/dx)``; ``df/dx`` may be zero or infinite (a bisection step then).
    lo, hi
        Bracket with ``f(lo) >= 0 >= f(hi)``.
    x0
        Optional start inside the bracket (default: the midpoint).
    rtol, maxiter, what
        As for :func:`solve_decreasing`.

    Returns
    -------
    float
        The root, within ``max(rtol (hi - lo), 4 eps max(|lo|, |hi|))``.

    Raises
    ------
    SolverError
        If it has not converged after ``maxiter`` iterations.
    """
    eps = float(np.finfo(np.float64).eps)
    tol = max(rtol * (hi - lo), 4.0 * eps * max(abs(lo), abs(hi)), float(np.finfo(float).tiny))
    x = 0.5 * (lo + hi) if x0 is None else min(max(float(x0), lo), hi)
    dx_old = hi - lo
    for _ in range(maxiter):
        f, df = fun(x)
        if f == 0.0:
            return x
        if f > 0.0:  # f decreases: the root is above x
            lo = x
        else:
            hi = x
        step = f / df if df != 0.0 and math.isfinite(df) else math.inf
        newton = x - step
        if abs(step) <= tol:  # a Newton step below the tolerance (maybe below one ulp) is done
            return min(max(newton, lo), hi)
        if math.isfinite(newton) and lo < newton < hi and abs(2.0 * step) <= abs(dx_old):
            x_new, dx_old = newton, abs(step)
        else:
            x_new, dx_old = 0.5 * (lo + hi), hi - lo
        if abs(x_new - x) <= tol or hi - lo <= tol:
            return x_new
        x = x_new
    raise SolverError(f"{what}: bracketed Newton did not converge in {maxiter} iterations")
