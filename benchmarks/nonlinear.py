"""(c) The nonlinear path: ``podsim.simulate`` on the quasi-static nonlinear model of
``industrial-pod-v1`` (rigid pads; ``build_nonlinear(..., cushions="quasi-static")``)
(7-DOF, cushion and EDS force laws kept) against a plain ``solve_ivp`` whose right-hand side
is written here, in straightforward Python, from the same force laws. podsim runs the same
LSODA (ODEPACK) through its compiled driver (``odeint``: Python only for the right-hand side
and the Jacobian), with a one-state right-hand side that folds M^-1 into every map and its
exact Jacobian, the touchdown checked at every call and located by a solve_ivp event
(:mod:`podsim.analysis.lsoda`); its time includes the whole labelled dataset.

The plain right-hand side (:class:`PlainRHS`): gaps ``gap0 + J q`` from the linear view's
rows; each pad's cushion lift from a cubic spline in log(gap) of the cushion law
(``CushionElement.model.evaluate`` on 2,000 gaps from 0.1 um to ten times the largest trim
gap, what podsim itself tabulates, since the plenum law costs milliseconds a call); each EDS
array's lift and drag from ``podsim.forces.inductrack.evaluate`` at v0 + Delta v(t); the
force changes from the trim on ``K_rest``, ``C``, ``M`` and ``b`` of the model; the drag
change on the module's surge freedom less the drive's take-up (its shares read from the
model). The Jacobian given to the plain solvers is the linear view's constant state matrix
(podsim gives its exact, state-dependent one). Both sides are restarted at the profile's
knots and run at podsim's LSODA tolerances (rtol 1e-9, atol 1e-15); Radau at the same
tolerances is a second baseline.

Accuracy: both against a reference from the plain right-hand side at rtol 1e-12 (LSODA),
as :func:`lti.rel_error` measures it (per DOF unit, relative to the peak).
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
from common import Row, Side, speedup, timed
from lti import rel_error
from scipy.integrate import solve_ivp

RTOL, ATOL = 1e-9, 1e-15
REF_RTOL = 1e-12
CASES = (("scurve", False), ("constant", True))


class PlainRHS:
    """x' = f(t, x) of the nonlinear 7-DOF model, written from the force laws."""

    def __init__(self, model: Any, equilibrium: Any) -> None:
        from scipy.interpolate import CubicSpline

        from podsim.forces import inductrack

        self._eds = inductrack.evaluate
        lin = model.linear
        self.n = n = lin.size
        self.v0 = float(model.speed)
        names = [el.name for el in lin.elements]
        parts = equilibrium.parts
        self.k_rest, self.c = model.K_rest, lin.C
        self.m_inv, self.b = np.linalg.inv(lin.M), lin.b
        self.pads = []  # (rows, gap0, spline) per pad
        pads: dict[str, list[Any]] = {}
        for cu in parts.cushions:
            if cu.name in names:
                pads.setdefault(cu.pad, []).append(cu)
        for group in pads.values():
            idx = [names.index(cu.name) for cu in group]
            gap0 = np.array([lin.elements[i].gap for i in idx], dtype=float)
            grid = np.geomspace(1e-7, 10.0 * gap0.max(), 2000)
            lift = group[0].model.evaluate(group[0].supply_pressure, grid, parts.ambient).lift
            self.pads.append((lin.rows[idx], gap0, CubicSpline(np.log(grid), lift)))
        self.arrays = []  # (row, gap0, magnet, surge DOF index)
        for mg in parts.magnets:
            if mg.name in names:
                i = names.index(mg.name)
                self.arrays.append((lin.rows[i], float(lin.elements[i].gap), mg,
                                    lin.labels.index(f"{mg.module}_surge")))
        self.share = np.asarray(model._drag_share, dtype=float)  # the drive's take-up
        self.f_pad0 = [spline(np.log(g0)) for _, g0, spline in self.pads]
        self.eds0 = [self._array(k, np.zeros(n), self.v0) for k in range(len(self.arrays))]
        a = np.zeros((2 * n, 2 * n))
        a[:n, n:] = np.eye(n)
        a[n:, :n] = -self.m_inv @ lin.K
        a[n:, n:] = -self.m_inv @ lin.C
        self.jac = a
        self.gap_rows = lin.rows[model.gap_index]
        self.gap0 = np.array([lin.elements[i].gap for i in model.gap_index], dtype=float)

    def touchdown(self, t: float, x: np.ndarray) -> float:
        """Smallest gap less 1 um: zero at a touchdown, where podsim's run stops too."""
        return float((self.gap0 + self.gap_rows @ x[:self.n]).min() - 1e-6)

    def _array(self, k: int, q: np.ndarray, speed: float) -> tuple[float, float]:
        row, gap0, mg, _ = self.arrays[k]
        st = self._eds(mg.array, mg.circuit, mg.length, max(gap0 + row @ q, 1e-7), speed)
        return float(st.lift), float(st.drag)

    def __call__(self, t: float, x: np.ndarray, accel: float, speed: float) -> np.ndarray:
        n = self.n
        q, v = x[:n], x[n:]
        f = -self.k_rest @ q - self.c @ v + self.b * accel
        for (rows, gap0, spline), f0 in zip(self.pads, self.f_pad0, strict=True):
            f += rows.T @ (spline(np.log(np.maximum(gap0 + rows @ q, 1e-7))) - f0)
        d_drag = []
        for k, (row, _, _, _) in enumerate(self.arrays):
            lift, drag = self._array(k, q, speed)
            f += row * (lift - self.eds0[k][0])
            d_drag.append(drag - self.eds0[k][1])
        total = sum(d_drag)
        for k, (_, _, _, surge) in enumerate(self.arrays):
            f[surge] -= d_drag[k] - self.share[k] * total
        return np.concatenate([v, self.m_inv @ f])


def plain(rhs: PlainRHS, profile: Any, times: np.ndarray, method: str,
          rtol: float) -> np.ndarray:
    """Displacements at ``times`` from solve_ivp of :class:`PlainRHS`, restarted at knots."""
    knots = profile.breakpoints()
    edges = np.union1d([times[0], times[-1]], knots[(knots > times[0]) & (knots < times[-1])])
    out = np.full((times.size, rhs.n), np.nan)
    out[0] = 0.0
    x = np.zeros(2 * rhs.n)

    def event(t: float, y: np.ndarray) -> float:
        return rhs.touchdown(t, y)

    event.terminal = True  # type: ignore[attr-defined]
    event.direction = -1  # type: ignore[attr-defined]
    for t0, t1 in itertools.pairwise(edges):
        a0 = float(profile.accel(t0, side="right"))
        slope = (float(profile.accel(t1, side="left")) - a0) / (t1 - t0)

        def f(t: float, y: np.ndarray, t0: float = t0, a0: float = a0,
              slope: float = slope) -> np.ndarray:
            return rhs(t, y, a0 + slope * (t - t0), rhs.v0 + float(profile.speed(t)))

        sel = (times > t0) & (times <= t1)
        sol = solve_ivp(f, (t0, t1), x, method=method, t_eval=np.union1d(times[sel], [t1]),
                        rtol=rtol, atol=ATOL, jac=lambda t, y: rhs.jac, events=[event])
        if not sol.success:
            raise RuntimeError(f"solve_ivp {method}: {sol.message}")
        got = min(int(sel.sum()), sol.t.size)
        out[np.nonzero(sel)[0][:got]] = sol.y[:rhs.n, :got].T
        if sol.status == 1:  # touchdown: the run stops, like podsim's
            break
        x = sol.y[:, -1]
    return out


def rows(quick: bool) -> list[Row]:
    import podsim
    from podsim.maneuvers import DEFAULT, standard
    from podsim.models.nonlinear import build_nonlinear

    # The plain right-hand side is the quasi-static gap laws on rigid pads: the same physics
    # as podsim's quasi-static nonlinear model of the first reference pod.
    eq = podsim.solve_equilibrium("industrial-pod-v1")
    model = build_nonlinear(eq, "7dof", cushions="quasi-static")
    rhs = PlainRHS(model, eq)
    t_end, dt = (0.003, 1e-3) if quick else (DEFAULT.t_end, 1e-3)
    times = np.linspace(0.0, t_end, round(t_end / dt) + 1)
    units = model.linear.units
    out: list[Row] = []
    podsim.simulate(model, standard("constant", DEFAULT.mean_accel, DEFAULT.duration, False),
                    t_end=0.01, dt=1e-3)  # warm: imports and caches
    for kind, braking in CASES:
        profile = standard(kind, DEFAULT.mean_accel, DEFAULT.duration, braking)
        ref = plain(rhs, profile, times, "LSODA", REF_RTOL)
        ds, w_pod, c_pod = timed(lambda p=profile: podsim.simulate(model, p, t_end=t_end, dt=dt))
        q_pod = ds["displacement"].values
        got = {}
        for method in ("LSODA", "Radau"):
            q, w, c = timed(lambda p=profile, m=method: plain(rhs, p, times, m, RTOL))
            got[method] = Side(f"solve_ivp {method}, Python RHS, rtol {RTOL:g}", w, c,
                               rel_error(q, ref, units))
        case = f"nonlinear 7-DOF {profile.name}, {t_end:g} s at {dt * 1e3:g} ms"
        cand = Side("podsim.simulate (nonlinear, LSODA via odeint)", w_pod, c_pod,
                    rel_error(q_pod, ref, units),
                    {"touchdown_time_s": float(ds.attrs.get("touchdown_time_s", np.nan))})
        acc = (f"max |q - q_ref| / peak per DOF unit; q_ref: the plain RHS, LSODA rtol "
               f"{REF_RTOL:g}")
        out.append(speedup("c", case, cand, got["LSODA"], 20.0, ">= 20x", acc))
        out.append(speedup("c", case, cand, got["Radau"], None, "-", acc))
    return out
