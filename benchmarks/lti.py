"""(a) One maneuver on the linear 7-DOF model: ``podsim.simulate`` (exact) against scipy
``solve_ivp`` (RK45 at rtol 1e-8, and Radau) and python-control ``forced_response``, each
with its error against an independent closed-form modal reference.

The model is ``podsim.linear_model("industrial-pod", "7dof")``, the default (dynamic)
cushions on mounted pads: 27 DOFs (the view's 7 and 20 pad heaves) and 40 pressure states,
94 states in all; the maneuvers the study's accelerating constant, linear and S-curve
profiles (0.5 g mean over 10 s), 15 s at 1 ms; and the constant one on the first reference
pod's quasi-static cushions (``industrial-pod-v1``, rigid pads: 14 states).

``podsim.simulate`` is timed as a user calls it: the labelled Dataset with every DOF's
displacement, velocity and acceleration, their quasi-static and dynamic parts, every gap and
element force (the baselines return the states only).

Every baseline solves the same state-space system ``x' = A x + B a(t)`` (A, B from
``LinearModel.state_space``) from rest, with the same output times:

* solve_ivp is restarted at each knot of the profile (where a(t) has a kink or a jump), so no
  step straddles one (the same courtesy podsim's own ODE path takes), with a(t) the straight
  line of the segment; atol is 1e-14 so that rtol alone controls the error (the states span
  1e-6 m to 1e4 Pa); Radau gets the exact Jacobian A;
* ``forced_response`` gets a(t) sampled at the output times (it interpolates linearly between
  samples, so a jump is smeared over one step: that is its error, not a setting).

The reference: the elastic part of the state (the rigid surge mode decoupled by the
mass-normalised undamped modes, checked to be an invariant subspace) diagonalised,
``A_e = V diag(lambda) V^-1``, and each mode integrated in closed form on each straight
segment of a(t), at every output time directly from the segment's start (no step
recursion): ``z(t0 + tau) = e^(lambda tau) z0 + beta (a0 tau phi1(lambda tau) + s tau^2
phi2(lambda tau))``. The rigid mode follows ``eta'' = phi_r^T b a(t)`` in closed form. Its
own accuracy is limited by the conditioning of V and the rigid mode's round-off; every run
checks it against a direct matrix exponential from t = 0 at three instants of the first
piece of a(t) (``expm_check``, ~1e-12 of the peak). Error of a run: :func:`rel_error`.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from typing import Any

import numpy as np
import scipy.linalg as sla
from common import Row, Side, interleaved, speedup, unavailable
from scipy.integrate import solve_ivp

PROFILES = ("constant", "linear", "scurve")
RTOL = 1e-8
ATOL = 1e-14


def _phi(x: np.ndarray, k: int) -> np.ndarray:
    """phi_1(x) = (e^x - 1) / x and phi_2(x) = (e^x - 1 - x) / x^2, series near 0."""
    out = np.empty_like(x)
    small = np.abs(x) < 0.1
    xs = x[small]
    term = np.ones_like(xs) / (1.0 if k == 1 else 2.0)
    total = term.copy()
    for j in range(1, 14):
        term = term * xs / (j + k)
        total = total + term
    out[small] = total
    xb = x[~small]
    out[~small] = np.expm1(xb) / xb if k == 1 else (np.expm1(xb) - xb) / xb**2
    return out


def reference(model: Any, profile: Any, times: np.ndarray) -> tuple[np.ndarray, dict[str, float]]:
    """Displacements q at ``times`` from rest, by the closed-form modal solution (see the
    module docstring), and its diagnostics (invariance residual, cond(V))."""
    a_mat, b_vec = model.state_space()
    n, big = model.size, a_mat.shape[0]
    _, phi = sla.eigh(model.K, model.M)
    r = model.rigid_modes
    pr, pe = phi[:, :r], phi[:, r:]
    m_int = big - 2 * n
    s = sla.block_diag(pe, pe, np.eye(m_int))
    s_pinv = sla.block_diag(pe.T @ model.M, pe.T @ model.M, np.eye(m_int))
    a_e = s_pinv @ a_mat @ s
    b_e = s_pinv @ b_vec
    invariance = float(np.abs(a_mat @ s - s @ a_e).max() / np.abs(a_mat).max())
    lam, vec = np.linalg.eig(a_e)
    beta = np.linalg.solve(vec, b_e)
    rigid_gain = pr.T @ model.b  # eta'' = phi_r^T b a(t), phi_r mass-normalised
    knots = profile.breakpoints()
    edges = np.union1d([times[0], times[-1]], knots[(knots > times[0]) & (knots < times[-1])])
    z = np.zeros(lam.size, dtype=complex)
    eta, eta_d = np.zeros(r), np.zeros(r)
    q = np.empty((times.size, n))
    q[0] = 0.0
    n_e = n - r
    for t0, t1 in itertools.pairwise(edges):
        a0 = float(profile.accel(t0, side="right"))
        a1 = float(profile.accel(t1, side="left"))
        slope = (a1 - a0) / (t1 - t0)
        sel = np.nonzero((times > t0) & (times <= t1))[0]
        tau = np.append(times[sel] - t0, t1 - t0)
        x = lam[None, :] * tau[:, None]
        zt = np.exp(x) * z + beta * (a0 * tau[:, None] * _phi(x, 1)
                                     + slope * tau[:, None] ** 2 * _phi(x, 2))
        p_e = (zt @ vec.T).real[:, :n_e]
        tt = tau[:, None]
        rig = eta + eta_d * tt + rigid_gain * (a0 * tt**2 / 2 + slope * tt**3 / 6)
        rig_d = eta_d + rigid_gain * (a0 * tt + slope * tt**2 / 2)
        q_all = p_e @ pe.T + rig @ pr.T
        q[sel] = q_all[:-1]
        z, eta, eta_d = zt[-1], rig[-1], rig_d[-1]
    return q, {"invariance_residual": invariance, "cond_V": float(np.linalg.cond(vec)),
               "expm_check": _expm_check(a_mat, b_vec, profile, times, q, model.units)}


def _expm_check(a_mat: np.ndarray, b_vec: np.ndarray, profile: Any, times: np.ndarray,
                q: np.ndarray, units: list[str]) -> float:
    """The reference against a direct matrix exponential from t = 0 (Van Loan's augmented
    matrix, one expm per instant) at three instants of the first straight piece of a(t):
    an independent check of the reference itself, in the units of :func:`rel_error`."""
    knots = profile.breakpoints()
    first = min([k for k in knots if k > times[0]] + [times[-1]])
    picks = np.nonzero((times > 0) & (times <= first))[0]
    picks = picks[np.linspace(0, picks.size - 1, min(3, picks.size)).astype(int)]
    big = a_mat.shape[0]
    a0 = float(profile.accel(0.0, side="right"))
    slope = (float(profile.accel(first, side="left")) - a0) / (first - times[0])
    z = np.zeros((big + 2, big + 2))
    z[:big, :big], z[:big, big], z[big, big + 1] = a_mat, b_vec, 1.0
    got = np.array([(sla.expm(z * times[k])[:big, big:] @ [a0, slope])[:q.shape[1]]
                    for k in picks])
    return rel_error(q[picks], got, units) if picks.size else float("nan")


def rel_error(q: np.ndarray, q_ref: np.ndarray, units: list[str]) -> float:
    """The largest, over the DOF units (m, rad), of max |q - q_ref| over the DOFs of that unit
    divided by the largest peak |q_ref| among them.

    Per unit rather than per DOF: a DOF with a small peak next to large ones of the same unit
    (the body's surge, 1e-4 m, beside the modules' 5e-3 m) carries the round-off of the rigid
    surge mode (b phi_r ~ 1e-18 |b|), which every method resolves differently; relative to
    its own peak that is ~1e-9 for any solver, relative to the motion ~1e-11."""
    live_q, live_ref = np.isfinite(q).all(axis=1), np.isfinite(q_ref).all(axis=1)
    if abs(int(live_q.sum()) - int(live_ref.sum())) > 1:
        return float("nan")  # one stopped (touchdown) where the other did not: no error
    live = live_q & live_ref  # rows after a touchdown are NaN on both sides
    q, q_ref = q[live], q_ref[live]
    worst = 0.0
    for unit in set(units):
        cols = [k for k, u in enumerate(units) if u == unit]
        peak = float(np.abs(q_ref[:, cols]).max())
        if peak > 0.0:
            worst = max(worst, float(np.abs(q[:, cols] - q_ref[:, cols]).max()) / peak)
    return worst


def ivp(a_mat: np.ndarray, b_vec: np.ndarray, profile: Any, times: np.ndarray, method: str,
        n: int) -> np.ndarray:
    """Displacements from a plain solve_ivp of x' = A x + B a(t), restarted at the knots."""
    knots = profile.breakpoints()
    edges = np.union1d([times[0], times[-1]], knots[(knots > times[0]) & (knots < times[-1])])
    out = np.empty((times.size, n))
    out[0] = 0.0
    x = np.zeros(a_mat.shape[0])
    jac = a_mat if method != "RK45" else None
    for t0, t1 in itertools.pairwise(edges):
        a0 = float(profile.accel(t0, side="right"))
        slope = (float(profile.accel(t1, side="left")) - a0) / (t1 - t0)

        def rhs(t: float, y: np.ndarray, t0: float = t0, a0: float = a0,
                slope: float = slope) -> np.ndarray:
            return a_mat @ y + b_vec * (a0 + slope * (t - t0))

        sel = (times > t0) & (times <= t1)
        t_eval = np.union1d(times[sel], [t1])
        sol = solve_ivp(rhs, (t0, t1), x, method=method, t_eval=t_eval, rtol=RTOL, atol=ATOL,
                        **({"jac": jac} if jac is not None else {}))
        if not sol.success:
            raise RuntimeError(f"solve_ivp {method}: {sol.message}")
        out[sel] = sol.y[:n, :sel.sum()].T
        x = sol.y[:, -1]
    return out


def control_response(a_mat: np.ndarray, b_vec: np.ndarray, profile: Any, times: np.ndarray,
                     n: int) -> Callable[[], np.ndarray] | None:
    """A call of python-control's forced_response for the displacements, or None without
    python-control."""
    try:
        import control
    except ImportError:
        return None
    c_mat = np.zeros((n, a_mat.shape[0]))
    c_mat[:, :n] = np.eye(n)
    u = profile.accel(times, side="right")

    def run() -> np.ndarray:
        sys_ = control.ss(a_mat, b_vec.reshape(-1, 1), c_mat, np.zeros((n, 1)))
        return np.asarray(control.forced_response(sys_, T=times, U=u).outputs).T

    return run


def rows(quick: bool) -> list[Row]:
    import podsim
    from podsim.maneuvers import DEFAULT, standard

    t_end, dt = (0.02, 1e-3) if quick else (DEFAULT.t_end, 1e-3)
    times = np.linspace(0.0, t_end, round(t_end / dt) + 1)
    # The default model (dynamic cushions), and the quasi-static one (14 states, no pressure
    # states: far less stiff, so the explicit RK45 is not limited by stability there).
    cases = [("7-DOF", podsim.linear_model("industrial-pod", "7dof"), PROFILES),
             ("7-DOF quasi-static cushions",
              # the first reference pod: on the default pod's mounted pads the quasi-static
              # cushion (c(0) at every frequency) is unstable, and is refused
              podsim.linear_model("industrial-pod-v1", "7dof", cushions="quasi-static"),
              ("constant",))]
    out: list[Row] = []
    for label, model, kinds in cases:
        for kind in kinds:
            profile = standard(kind, DEFAULT.mean_accel, DEFAULT.duration, False)
            case = f"{label} {kind}, {t_end:g} s at {dt * 1e3:g} ms ({times.size} samples)"
            out += _case(podsim.simulate, model, profile, times, case, 1 if quick else 3)
    return out


def _case(simulate: Any, model: Any, profile: Any, times: np.ndarray, case: str,
          repeat: int) -> list[Row]:
    """The rows of one model and maneuver: against RK45, Radau, python-control, and
    podsim's own error."""
    a_mat, b_vec = model.state_space()
    n = model.size
    t_end, dt = float(times[-1]), float(times[1] - times[0])
    q_ref, diag = reference(model, profile, times)
    results: dict[str, np.ndarray] = {}

    def keep(name: str, func: Callable[[], np.ndarray]) -> Callable[[], None]:
        def call() -> None:
            results[name] = func()
        return call

    funcs = {
        "podsim": keep("podsim", lambda: simulate(model, profile, t_end=t_end,
                                                  dt=dt)["displacement"].values),
        "RK45": keep("RK45", lambda: ivp(a_mat, b_vec, profile, times, "RK45", n)),
        "Radau": keep("Radau", lambda: ivp(a_mat, b_vec, profile, times, "Radau", n)),
    }
    ctrl = control_response(a_mat, b_vec, profile, times, n)
    if ctrl is not None:
        funcs["control"] = keep("control", ctrl)
    funcs["podsim"]()  # warm: the first call imports and caches what every call uses

    def cold() -> None:  # the decomposition again: a model not run before
        from podsim.analysis import lti as _lti

        cache = getattr(_lti, "_CACHE", None)  # a tree without the cache: every run is cold
        if cache is not None:
            cache.clear()
        simulate(model, profile, t_end=t_end, dt=dt)

    funcs["podsim cold"] = cold
    slow = {k: funcs.pop(k) for k in ("RK45", "Radau")}  # seconds to a minute: once
    timing = {**interleaved(funcs, repeat), **interleaved(slow, 1)}
    err = {k: rel_error(v, q_ref, model.units) for k, v in results.items()}
    acc = ("max |q - q_ref| / peak per DOF unit; q_ref closed-form modal "
           f"(cond V {diag['cond_V']:.2g}, invariance {diag['invariance_residual']:.1e}, "
           f"against a direct expm {diag['expm_check']:.1e})")

    def side(k: str, label: str) -> Side:
        return Side(label, timing[k]["wall_s"], timing[k]["cpu_s"], err[k])

    cand = side("podsim", "podsim.simulate (exact)")
    cold_side = Side("podsim.simulate (exact), decomposition included",
                     timing["podsim cold"]["wall_s"], timing["podsim cold"]["cpu_s"],
                     err["podsim"])
    out = [speedup("a", case, cand, side("RK45", f"solve_ivp RK45 rtol {RTOL:g}"),
                   100.0, ">= 100x (stretch 300x)", acc),
           speedup("a", case + ", first run of a model", cold_side,
                   side("RK45", f"solve_ivp RK45 rtol {RTOL:g}"), None, "-", acc),
           speedup("a", case, cand, side("Radau", f"solve_ivp Radau rtol {RTOL:g}"),
                   None, "-", acc)]
    if ctrl is not None:
        out.append(speedup("a", case, cand, side("control", "control.forced_response"),
                           20.0, ">= 20x", acc))
    else:
        out.append(unavailable("a", case, "skipped: python-control not installed "
                               "(pip install '.[bench]')", ">= 20x"))
    out.append(Row("a", case + ": accuracy", Side("podsim.simulate (exact)", error=err["podsim"]),
                   None, err["podsim"], "of peak", 1e-9, True, "<= 1e-9 of peak", acc))
    return out
