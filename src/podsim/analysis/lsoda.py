"""LSODA with ODEPACK's own driver loop: the time solver of the nonlinear runs.

``solve_ivp(method="LSODA")`` takes one step per call from Python and builds a dense-output
object at every step for ``t_eval`` and events; on the nonlinear 7-DOF models that
bookkeeping costs more than the right-hand side. :class:`LsodaSolver` runs the same LSODA
(ODEPACK, the same rtol and atol, the Jacobian given) through ``scipy.integrate.odeint``,
whose loop over steps and output times is compiled: Python is entered only for the
right-hand side and the Jacobian.

It keeps the behaviour of :class:`podsim.analysis.timeresponse.OdeSolver`:

* **knots**: a(t) is one straight line between the profile's knots; each stretch between
  knots is a fresh integration (no step straddles a kink), and LSODA is told not to step
  past its end (``tcrit``);
* **the touchdown event** of a system with a ``touchdown(t, x)`` function (zero at a
  touchdown, falling through zero): every right-hand-side call checks it, which is at least
  as often as ``solve_ivp`` checks it (once per step). From the first call at a state past
  the touchdown (or one a force law refuses: a gap beyond a table) every call returns NaN,
  so the stretch ends within a few steps, and every output that depends on such a call is
  NaN (an accepted step carries the NaN into LSODA's history, a rejected one leaves no
  trace): the finite outputs are those of the run up to its last clean step. From the
  last of them a short window (:data:`WINDOW` outputs) is run with ``solve_ivp`` and the
  terminal event, which locates the crossing as before (``touchdown_time_s``, the closest
  element); when the crossing was a trial stage the run goes on in ODEPACK after the
  window. A stretch where ODEPACK gives up is run again as ``solve_ivp`` runs it, so a
  failure ends as it did.
"""

from __future__ import annotations

import itertools
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import ODEintWarning, odeint, solve_ivp

from podsim.analysis.maneuvers import Profile
from podsim.core.errors import SolverError

#: Output samples of the careful window after the first call past a touchdown.
WINDOW = 20


@dataclass(frozen=True)
class LsodaSolver:
    """LSODA through ODEPACK's driver (see the module docstring); the Solver protocol of
    :mod:`podsim.analysis.timeresponse`."""

    name: str = "lsoda"
    method: str = "LSODA"
    rtol: float = 1e-9
    atol: float = 1e-15

    def describe(self) -> dict[str, Any]:
        return {"solver": self.name, "method": self.method, "rtol": self.rtol, "atol": self.atol}

    def solve(self, system: Any, profile: Profile, times: np.ndarray,
              x0: np.ndarray) -> tuple[np.ndarray, dict[str, Any]]:
        """States at ``times`` from ``x0`` and what happened: for a system with a
        ``touchdown`` event the rows after it are NaN and the info holds its time
        (``touchdown_time_s``) and the smallest gap's element (``touchdown_element``).

        Parameters
        ----------
        system : object
            With ``derivative(t, x, a)``, ``jacobian`` (a matrix, or a function of (t, x))
            and optionally ``touchdown(t, x)`` and ``closest(x)``.
        profile : Profile
        times : ndarray
            Output times [s], increasing, from the start.
        x0 : ndarray

        Returns
        -------
        (ndarray, dict)

        Raises
        ------
        SolverError
            When LSODA fails where ``solve_ivp`` fails too.
        """
        knots = profile.breakpoints()
        edges = np.union1d([times[0], times[-1]], knots[(knots > times[0]) & (knots < times[-1])])
        out = np.full((times.size, x0.size), np.nan)
        out[0] = x = np.asarray(x0, dtype=float)
        jac = system.jacobian if callable(system.jacobian) else constant_jacobian(system.jacobian)
        event = getattr(system, "touchdown", None)
        both = getattr(system, "derivative_event", None)
        for t0, t1 in itertools.pairwise(edges):
            a0 = float(profile.accel(t0, side="right"))
            slope = (float(profile.accel(t1, side="left")) - a0) / (t1 - t0)
            stretch = _Stretch(self, system, jac, event, both, float(t0), float(t1), a0, slope)
            idx = np.flatnonzero((times > t0) & (times <= t1))
            grid = np.concatenate([[t0], times[idx]])
            if grid[-1] < t1:
                grid = np.append(grid, t1)
            states, info = stretch.run(grid, x)
            out[idx] = states[1:idx.size + 1]
            if info:
                return out, info
            x = states[-1]
        return out, {}


@dataclass(frozen=True)
class _Stretch:
    """One stretch between knots, where a(t) = a0 + slope (t - t0)."""

    solver: LsodaSolver
    system: Any
    jac: Any
    event: Any
    both: Any  # the system's derivative_event, or None
    t0: float
    t1: float
    a0: float
    slope: float

    def rhs(self, t: float, x: np.ndarray) -> np.ndarray:
        return np.asarray(self.system.derivative(t, x, self.a0 + self.slope * (t - self.t0)))

    def rhs_event(self, t: float, x: np.ndarray) -> tuple[np.ndarray, float]:
        """(x', the event function) at (t, x): in one call where the system offers it
        (``derivative_event``)."""
        a = self.a0 + self.slope * (t - self.t0)
        if self.both is not None:
            rates, event = self.both(t, x, a)
            return np.asarray(rates), float(event)
        return np.asarray(self.system.derivative(t, x, a)), float(self.event(t, x))

    def run(self, grid: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, dict[str, Any]]:
        """States at ``grid`` (grid[0]: the start, state ``x``) and the touchdown info."""
        states = np.full((grid.size, x.size), np.nan)
        states[0] = x
        last = grid.size - 1
        i = 0  # states[: i + 1] are known
        while i < last:
            part = self._odeint(grid[i:], states[i])
            if part is None:  # ODEPACK gave up: the rest as solve_ivp runs it
                end = last
            else:
                good = self._clean(part)
                states[i:i + good] = part[:good]
                if good == part.shape[0]:
                    return states, {}
                i += good - 1
                end = min(i + WINDOW, last)
            window, info = self._careful(grid[i:end + 1], states[i])
            states[i:end + 1] = window
            if info:
                return states, info
            i = end
        return states, {}

    def _clean(self, part: np.ndarray) -> int:
        """How many leading rows of an odeint result are the run's: finite, and (only a
        NaN stop can follow a crossing) not past the touchdown."""
        finite = np.isfinite(part).all(axis=1)
        good = part.shape[0] if finite.all() else int(np.argmin(finite))
        if good < part.shape[0] and self.event is not None:
            while good > 1 and self.event(0.0, part[good - 1]) < 0.0:
                good -= 1
        return max(good, 1)

    def _odeint(self, grid: np.ndarray, x: np.ndarray) -> np.ndarray | None:
        """odeint over ``grid``, never past the stretch's end; None when ODEPACK gives up."""
        guard = _Guard(self)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ODEintWarning)
            ys, info = odeint(guard.rhs, x, grid, Dfun=guard.jac, tfirst=True,
                              full_output=True, rtol=self.solver.rtol, atol=self.solver.atol,
                              tcrit=[self.t1], mxstep=1_000_000)
        if "successful" not in str(info.get("message", "")):
            return None
        return np.asarray(ys)

    def _careful(self, grid: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, dict[str, Any]]:
        """solve_ivp with the terminal touchdown event over ``grid`` (the path of
        :class:`~podsim.analysis.timeresponse.OdeSolver`)."""
        out = np.full((grid.size, x.size), np.nan)
        out[0] = x
        events = [terminal_event(self.event)] if self.event is not None else None
        sol = solve_ivp(self.rhs, (grid[0], grid[-1]), x, method=self.solver.method,
                        t_eval=grid[1:], rtol=self.solver.rtol, atol=self.solver.atol,
                        jac=self.jac, events=events)
        if not sol.success:
            raise SolverError(f"solve_ivp ({self.solver.method}) failed on [{self.t0}, "
                              f"{self.t1}] s: {sol.message}")
        if np.size(sol.t):  # none when the event comes before the first output
            got = np.isin(grid, sol.t)
            got[0] = False
            out[got] = np.asarray(sol.y).T[np.isin(sol.t, grid[got])]
        if sol.status == 1:
            t_hit, x_hit = float(sol.t_events[0][0]), sol.y_events[0][0]
            return out, {"touchdown_time_s": t_hit,
                         "touchdown_element": self.system.closest(x_hit)}
        return out, {}


class _Guard:
    """The right-hand side and Jacobian of one odeint call, NaN from the first call at a
    state past the touchdown or refused by a force law (see the module docstring)."""

    def __init__(self, stretch: _Stretch) -> None:
        self.stretch = stretch
        self.stopped = False

    def rhs(self, t: float, x: np.ndarray) -> np.ndarray:
        st = self.stretch
        if not self.stopped:
            try:
                if st.event is None:
                    return st.rhs(t, x)
                rates, event = st.rhs_event(t, x)
                if event >= 0.0:
                    return rates
            except SolverError:
                pass
        self.stopped = True
        return np.full(x.size, np.nan)

    def jac(self, t: float, x: np.ndarray) -> np.ndarray:
        if self.stopped:
            return np.full((x.size, x.size), np.nan)
        return np.asarray(self.stretch.jac(t, x))


def constant_jacobian(matrix: np.ndarray) -> Any:
    """A constant Jacobian as the function of (t, x) the solvers take."""
    return lambda t, x: matrix


def terminal_event(event: Any) -> Any:
    """``event(t, x)`` as a terminal solve_ivp event on a falling crossing (a touchdown)."""
    def touchdown(t: float, x: np.ndarray) -> float:
        return float(event(t, x))

    touchdown.terminal = True  # type: ignore[attr-defined]
    touchdown.direction = -1  # type: ignore[attr-defined]
    return touchdown
