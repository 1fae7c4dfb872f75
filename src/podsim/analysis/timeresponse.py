"""Time response of a linear model to a maneuver: M q'' + C q' + K q = b a(t) (MODEL.md §9).

In state form x = [q, q'], x' = A x + B a(t) with A = [[0, I], [-M^-1 K, -M^-1 C]] and
B = [0; M^-1 b]; a model with internal states (cushion pressures,
:class:`~podsim.models.linear.DynamicElement`) appends them, x = [q, q', y]
(:meth:`~podsim.models.linear.LinearModel.state_space`). Two solvers share one call and one
result:

* ``exact``: the matrix exponential with a first-order hold. Over a step of length h on which
  a(t) = a0 + s (t - t0) is a straight line, x(t0 + h) = Phi x0 + G0 a0 + G1 s, where Phi, G0 and
  G1 are blocks of expm(Z h) with Z = [[A, B, 0], [0, 0, 1], [0, 0, 0]] (Van Loan 1978; no
  inverse of A, so rigid modes are fine). The profile's knots are added to the step grid, so
  the solution is exact to round-off for every piecewise-linear profile, jumps included
  (the state is continuous across a jump in a; only q'' jumps).
* ``ode`` / ``lsoda``: scipy ``solve_ivp`` (Radau: implicit; LSODA: switches to BDF when
  stiff), restarted at each knot so no step straddles a kink. They serve the nonlinear,
  speed-dependent model (:mod:`podsim.models.nonlinear`: the gap force laws kept, a terminal
  event at touchdown) and cross-check the exact path.

The result is an ``xarray.Dataset`` with every DOF's displacement, velocity and acceleration,
its quasi-static and dynamic parts, every gap and element force, the profile and provenance.
Displacements are from the static equilibrium; pitch is positive nose down (MODEL.md §1).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
import scipy.linalg as sla
from scipy.integrate import solve_ivp
from threadpoolctl import threadpool_limits

from podsim.analysis.lsoda import LsodaSolver, constant_jacobian, terminal_event
from podsim.analysis.lti import Propagator, sample
from podsim.analysis.maneuvers import Profile
from podsim.core.errors import ArgumentError, Problem, SolverError
from podsim.models.linear import LinearModel, Outputs
from podsim.models.nonlinear import NonlinearModel, NonlinearSystem


@dataclass(frozen=True)
class StateSpace:
    """x' = A x + B a(t), x = [q, q', y] (n DOFs, 2n + m states; m internal states y).

    ``outputs`` (from :meth:`from_model`) maps the states to the element forces, the gaps and
    the accelerations (:class:`~podsim.models.linear.Outputs`); ``labels`` names every state.
    """

    A: np.ndarray
    B: np.ndarray
    outputs: Outputs | None = None
    labels: tuple[str, ...] = ()

    @classmethod
    def from_model(cls, model: LinearModel) -> StateSpace:
        """A, B, the output maps and the state labels of ``model``
        (:meth:`~podsim.models.linear.LinearModel.state_space`: without internal states
        :func:`podsim.core.linalg.state_matrix` and ``state_input`` of M, C, K and b).

        Parameters
        ----------
        model : LinearModel

        Returns
        -------
        StateSpace
        """
        a, b = model.state_space()
        labels = (*model.labels, *(f"d/dt {lab}" for lab in model.labels),
                  *model.internal_labels)
        return cls(a, b, model.outputs(), labels)

    @property
    def jacobian(self) -> np.ndarray:
        return self.A

    def derivative(self, t: float, x: np.ndarray, a: float) -> np.ndarray:
        return np.asarray(self.A @ x + self.B * a)


class Solver(Protocol):
    """A time solver: states at ``times`` for a piecewise-linear input, from ``x0``."""

    @property
    def name(self) -> str: ...

    def solve(self, system: Any, profile: Profile, times: np.ndarray,
              x0: np.ndarray) -> tuple[np.ndarray, dict[str, Any]]: ...

    def describe(self) -> dict[str, Any]: ...


@dataclass(frozen=True)
class ExactSolver:
    """Matrix exponential with first-order hold: exact for piecewise-linear a(t).

    The recursion runs decoupled and in closed sums, with no Python per time step
    (:class:`podsim.analysis.lti.Propagator`: modal first-order recursions, coupled blocks for
    the rigid modes' Jordan blocks, the exact pieces of a step with a knot inside). ``times``
    is cut where its step changes (by more than 1e-9 of it), each stretch run on its own
    uniform grid.
    """

    name: str = "exact"

    def describe(self) -> dict[str, Any]:
        return {"solver": self.name, "method": "expm first-order hold (Van Loan)"}

    def solve(self, system: StateSpace, profile: Profile, times: np.ndarray,
              x0: np.ndarray) -> tuple[np.ndarray, dict[str, Any]]:
        out = np.zeros((times.size, x0.size))
        out[0] = x0
        prop = Propagator.of(system.A, system.B, x0)
        if prop.states.size == 0:
            return out, {}
        x = x0
        # Its matrix products are small: one BLAS thread is as fast, and does not fight the
        # other processes (or batch workers) for the cores.
        with threadpool_limits(limits=1, user_api="blas"):
            for i0, i1 in _uniform_stretches(times):
                grid = times[i0:i1 + 1]
                h = float(grid[-1] - grid[0]) / (i1 - i0)
                zs = prop.solve(h, sample([profile], grid), x)
                out[i0:i1 + 1] = prop.states_of(zs)[0]
                x = out[i1]
        return out, {}


def _uniform_stretches(times: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) indices of the stretches of ``times`` with one step (to 1e-9 of it)."""
    h = np.diff(times)
    cuts = [0]
    while cuts[-1] < h.size:
        i = cuts[-1]
        off = np.flatnonzero(np.abs(h[i:] - h[i]) > 1e-9 * abs(h[i]))
        cuts.append(i + int(off[0]) if off.size else h.size)
    return list(itertools.pairwise(cuts))


@dataclass(frozen=True)
class OdeSolver:
    """scipy ``solve_ivp`` restarted at each knot of the profile."""

    name: str = "ode"
    method: str = "Radau"
    rtol: float = 1e-10
    atol: float = 1e-16

    def describe(self) -> dict[str, Any]:
        return {"solver": self.name, "method": self.method, "rtol": self.rtol, "atol": self.atol}

    def solve(self, system: Any, profile: Profile, times: np.ndarray,
              x0: np.ndarray) -> tuple[np.ndarray, dict[str, Any]]:
        """States at ``times`` and what happened; for a system with a ``touchdown`` event the
        rows after the event are NaN (the run stops there) and the info holds its time and
        the smallest gap's element."""
        knots = profile.breakpoints()
        edges = np.union1d([times[0], times[-1]], knots[(knots > times[0]) & (knots < times[-1])])
        out = np.full((times.size, x0.size), np.nan)
        out[0] = x = x0
        # A system's Jacobian is a constant matrix (linear) or a function of (t, x) (nonlinear).
        jac = system.jacobian if callable(system.jacobian) else constant_jacobian(system.jacobian)
        events = [terminal_event(system.touchdown)] if hasattr(system, "touchdown") else None
        for t0, t1 in itertools.pairwise(edges):
            # Inside (t0, t1) a(t) is one straight line: evaluate it from its end values so the
            # right-hand side is smooth on the whole interval, ends included.
            a0 = float(profile.accel(t0, side="right"))
            a1 = float(profile.accel(t1, side="left"))

            def rhs(t: float, x: np.ndarray, t0: float = t0, t1: float = t1, a0: float = a0,
                    a1: float = a1) -> np.ndarray:
                return np.asarray(system.derivative(t, x, a0 + (a1 - a0) * (t - t0) / (t1 - t0)))

            inside = (times > t0) & (times <= t1)
            t_eval = np.union1d(times[inside], [t1])
            sol = solve_ivp(rhs, (t0, t1), x, method=self.method, t_eval=t_eval,
                            rtol=self.rtol, atol=self.atol, jac=jac, events=events)
            if not sol.success:
                raise SolverError(f"solve_ivp ({self.method}) failed on [{t0}, {t1}] s: "
                                  f"{sol.message}")
            got = np.isin(times, sol.t) & inside
            out[got] = sol.y.T[np.isin(sol.t, times[got])]
            if sol.status == 1:  # the touchdown event ended the run
                t_hit, x_hit = float(sol.t_events[0][0]), sol.y_events[0][0]
                return out, {"touchdown_time_s": t_hit,
                             "touchdown_element": system.closest(x_hit)}
            x = sol.y[:, -1]
        return out, {}


#: ``exact``: linear models only. ``ode``: Radau (solve_ivp), implicit, for stiff problems and
#: the tight cross-check of the exact path. ``lsoda``: LSODA, which switches between non-stiff
#: (Adams) and stiff (BDF) methods by itself, through ODEPACK's compiled driver
#: (:class:`~podsim.analysis.lsoda.LsodaSolver`); the default for nonlinear models, ~7 times
#: faster than Radau on them at the same answer (they are mildly stiff: 40 Hz at zeta 0.2 at
#: most).
#: Most output samples of one run.
MAX_STEPS = 2_000_000

SOLVERS: dict[str, Solver] = {"exact": ExactSolver(), "ode": OdeSolver(),
                              "lsoda": LsodaSolver(rtol=1e-9, atol=1e-15)}


def default_dt(model: LinearModel) -> float:
    """Output step: 20 samples per period of the highest mode, rounded down to 1, 2 or 5 x 10^k
    and at most 10 ms. The exact solver is exact at any step; this only sets how finely peaks
    are sampled (a peak between samples is missed by at most 1 - cos(pi / 20) = 1.2 % in the
    highest mode, less in the others)."""
    w2 = sla.eigh(model.K, model.M, eigvals_only=True)
    f_max = math.sqrt(max(float(w2.max()), 0.0)) / (2 * math.pi)
    dt = 0.01 if f_max <= 0.0 else min(0.01, 1.0 / (20.0 * f_max))
    exp = math.floor(math.log10(dt))
    mant = dt / 10**exp
    return float(max(m for m in (1.0, 2.0, 5.0) if m <= mant + 1e-12) * 10**exp)


def simulate(model: LinearModel | NonlinearModel, profile: Profile, t_end: float | None = None,
             dt: float | None = None, solver: str | None = None,
             x0: np.ndarray | None = None) -> Any:
    """Response of ``model`` to ``profile`` from ``x0`` (default: rest at equilibrium).

    Parameters
    ----------
    model : a linear model (any view), or a :class:`~podsim.models.nonlinear.NonlinearModel`
        (gap force laws kept; needs the ``ode`` solver; stops at a touchdown).
    profile : the maneuver a(t) [m/s^2].
    t_end : end of the simulation [s]; default 1.5 T (MODEL.md §9: T = 10 s -> 15 s).
    dt : output step [s]; default :func:`default_dt`.
    solver : a key of :data:`SOLVERS`; default ``exact`` for a linear model, ``lsoda`` for a
        nonlinear one.
    x0 : initial state [q, q'] (2n), or [q, q', y] (2n + m) for a model with m internal
        states (given as [q, q'], the internal states start at 0); default zeros.

    Returns
    -------
    xarray.Dataset
        Labelled response; see the module docstring and :func:`dataset`.
    """
    nonlinear = isinstance(model, NonlinearModel)
    lin = model.linear if isinstance(model, NonlinearModel) else model
    solver = ("lsoda" if nonlinear else "exact") if solver is None else solver
    times, dt = output_times(lin, profile, t_end, dt)
    if solver not in SOLVERS:
        raise ArgumentError(Problem("solver", solver, f"must be one of {', '.join(SOLVERS)}"))
    if nonlinear and solver == "exact":
        raise ArgumentError(Problem("solver", solver, "the exact solver needs a linear model; "
                                  "a nonlinear model runs with the lsoda or ode solver"))
    x_init = initial_state(model, x0)
    engine = SOLVERS[solver]
    if isinstance(model, LinearModel) and isinstance(engine, ExactSolver):
        # Only the labelled outputs, straight from the block states (no states array).
        settings = {"t_end_s": float(times[-1]), "dt_s": dt, "nonlinear": False,
                    **engine.describe()}
        return _package(model, profile, times, _exact_outputs(model, profile, times, x_init),
                        settings, nonlinear=False)
    return solve_on(engine, model, profile, times, dt, x_init)


def output_times(model: LinearModel, profile: Profile, t_end: float | None,
                 dt: float | None) -> tuple[np.ndarray, float]:
    """The output times of a run, from 0 to ``t_end`` (default 1.5 T) at ``dt`` (default
    :func:`default_dt` of ``model``), and the step.

    Raises
    ------
    ArgumentError
        For an end time that is not a finite time > 0, a step outside (0, t_end] or more
        than :data:`MAX_STEPS` steps.
    """
    t_end = 1.5 * profile.duration if t_end is None else float(t_end)
    dt = default_dt(model) if dt is None else float(dt)
    if not (math.isfinite(t_end) and t_end > 0.0):
        raise ArgumentError(Problem("t_end", t_end, "must be a finite time > 0 s"))
    if not (math.isfinite(dt) and 0.0 < dt <= t_end):
        raise ArgumentError(Problem("dt", dt, f"must be a time in (0, t_end = {t_end:g} s]"))
    steps = round(t_end / dt)
    if steps > MAX_STEPS:
        raise ArgumentError(Problem("dt", dt, f"gives {steps} steps to {t_end:g} s; "
                                    f"use at most {MAX_STEPS:,}"))
    return np.linspace(0.0, steps * dt, steps + 1), dt


def initial_state(model: LinearModel | NonlinearModel, x0: np.ndarray | None) -> np.ndarray:
    """The start state of a run: ``x0`` as [q, q'] (2n; any internal states start at 0) or
    whole; default zeros (rest at equilibrium).

    Raises
    ------
    ArgumentError
        For a start of the wrong length.
    """
    lin = model.linear if isinstance(model, NonlinearModel) else model
    n, big = lin.size, model.state_size
    x_init = np.zeros(big) if x0 is None else np.asarray(x0, dtype=float)
    if x_init.shape == (2 * n,) and big > 2 * n:
        x_init = np.concatenate([x_init, np.zeros(big - 2 * n)])
    if x_init.shape != (big,):
        need = f"2 x {n} = {2 * n}" + (f" or {big}" if big > 2 * n else "")
        raise ArgumentError(Problem("x0", x_init.shape, f"must have {need} entries"))
    return x_init


def solve_on(engine: Solver, model: LinearModel | NonlinearModel, profile: Profile,
             times: np.ndarray, dt: float, x_init: np.ndarray) -> Any:
    """The labelled run of ``model`` from ``x_init`` on ``times`` by ``engine``, with the
    touchdown's time and element when one stopped it."""
    settings = {"t_end_s": float(times[-1]), "dt_s": dt,
                "nonlinear": isinstance(model, NonlinearModel), **engine.describe()}
    system: Any = NonlinearSystem(model, profile) if isinstance(model, NonlinearModel) \
        else StateSpace.from_model(model)
    states, info = engine.solve(system, profile, times, x_init)
    ds = dataset(model, profile, times, states, settings)
    if "touchdown_time_s" in info:
        ds.attrs["touchdown_time_s"] = info["touchdown_time_s"]
        ds.attrs["touchdown_element"] = info["touchdown_element"]
    return ds


def dataset(source: LinearModel | NonlinearModel, profile: Profile, times: np.ndarray,
            states: np.ndarray, settings: dict[str, Any]) -> Any:
    """Label the states of a run: DOFs, their quasi-static and dynamic parts, gaps, forces.

    quasi_static(t) = sum over elastic modes of phi_i phi_i^T b a(t) / omega_i^2 (the static
    deflection the same load gives; rigid modes carry no static deflection), and
    dynamic = q - quasi_static - (rigid-mode part of q), phi mass-normalised.
    Element forces are the change from the static force on body A along the element,
    -(k delta + c delta'), delta = J q, or for an element with internal states (a cushion's
    pressures) -(C y + D delta + c delta') from its states; gaps are gap0 + gap_gain J q.
    The internal states themselves are not written (they are ``states[:, 2n:]``, labelled by
    ``LinearModel.internal_labels``); the forces carry them.

    For a nonlinear model the gap elements' forces are F_e(gap) - F_e(gap0) - c delta', the
    accelerations come from the nonlinear internal force, and the quasi-static part is the
    nonlinear static deflection under (a(t), v(t)), solved at the knots' sides and on a grid of
    at most 400 instants and interpolated linearly in time between them (it is smooth
    between knots). Rows after a touchdown are NaN; ``touchdown_time_s`` says when.

    Attributes: provenance (podsim version, design and its sha256, model, speed), the profile
    (kind, direction, mean, duration, ``profile_settings`` and ``profile_knots``: its knot times
    and the acceleration just before and after each, which give a(t) exactly), the solver and
    its ``settings``, the ``operating_point``, the ``nonlinear`` flag and the touchdown time and
    element. The JSON attributes are strict JSON (a non-finite number is ``null``).
    """
    if not isinstance(source, NonlinearModel):
        return _package(source, profile, times, _linear_parts(source, profile, times, states),
                        settings, nonlinear=False)
    model = source.linear
    n = model.size
    q, v = states[:, :n], states[:, n:2 * n]
    a_in = profile.accel(times, side="right")
    _, rigid = _modal_split(model, q, a_in)
    rows = model.rows
    delta, delta_dot = q @ rows.T, v @ rows.T
    k = np.array([el.stiffness for el in model.elements])
    c = np.array([el.damping for el in model.elements])
    forces = -(delta * k + delta_dot * c)
    internal_states = states[:, 2 * n:]
    alive = ~np.isnan(q[:, 0])
    speed = source.speed + profile.speed(times)
    internal = np.full_like(q, np.nan)
    y = internal_states[alive] if source.pressures is not None else None
    internal[alive] = source.internal_force(q[alive], v[alive], speed[alive], y)
    qdd = np.linalg.solve(model.M, (np.outer(a_in, model.b) + internal).T).T
    nl = np.zeros_like(forces)
    nl[alive] = source.element_forces(q[alive], speed[alive], y)[0]
    c_gap = c.copy()
    if source.pressures is not None:  # their pressures carry the damping
        c_gap[source.pressures.columns] = 0.0
    forces[:, source.gap_index] = nl[:, source.gap_index] \
        - (delta_dot * c_gap)[:, source.gap_index]
    quasi = _nonlinear_quasi_static(source, profile, times, int(np.count_nonzero(alive)))
    gaps = model.gap_elements()
    gap0 = np.array([model.elements[i].gap for i in gaps], dtype=float)
    gain = np.array([model.elements[i].gap_gain for i in gaps])
    parts = {"displacement": q, "velocity": v, "acceleration": qdd, "quasi_static": quasi,
             "dynamic": q - quasi - rigid, "gap": gap0 + gain * delta[:, gaps],
             "force": forces, "profile_accel": a_in}
    return _package(model, profile, times, parts, settings, nonlinear=True)


def _exact_outputs(model: LinearModel, profile: Profile, times: np.ndarray,
                   x0: np.ndarray) -> dict[str, np.ndarray]:
    """The labelled outputs of the exact run of ``model`` from ``x0`` on ``times``: the
    displacements, velocities, accelerations, gaps, element forces and the rigid-mode part,
    all as one real product of the block states (:meth:`~podsim.analysis.lti.Propagator.
    outputs`, time-major); the same maps as :func:`dataset` applies to the states
    (:meth:`~podsim.models.linear.LinearModel.outputs`), so the same values to round-off.
    A grid that is not uniform runs through the states (:class:`ExactSolver`)."""
    if len(_uniform_stretches(times)) != 1:
        states, _ = ExactSolver().solve(StateSpace.from_model(model), profile, times, x0)
        return _linear_parts(model, profile, times, states)
    n, big = model.size, model.state_size
    out = model.outputs()
    flex, projector = modal_parts(model)
    eye = np.eye(n, big)
    maps = [eye, np.eye(n, big, n), out.accel_map, out.gap_map, out.force_map,
            projector.T @ eye]  # q, q', q'', gap - gap0, force, rigid part
    sizes = [m.shape[0] for m in maps]
    a, b = model.state_space()
    prop = Propagator.of(a, b, x0)
    if prop.states.size:
        h = float(times[-1] - times[0]) / (times.size - 1)
        with threadpool_limits(limits=1, user_api="blas"):
            z = prop.solve(h, sample([profile], times), x0)
            y = prop.outputs(z, prop.output_map(np.vstack(maps)))[0]
    else:  # nothing moves: every output stays at rest
        y = np.zeros((times.size, sum(sizes)))
    q, v, qdd, dgap, force, rigid = np.split(y, np.cumsum(sizes)[:-1], axis=1)
    a_in = profile.accel(times, side="right")
    quasi = np.outer(a_in, flex)
    return {"displacement": q, "velocity": v,
            "acceleration": qdd + np.outer(a_in, out.accel_input), "quasi_static": quasi,
            "dynamic": q - quasi - rigid, "gap": out.gap0 + dgap, "force": force,
            "profile_accel": a_in}


def _linear_parts(model: LinearModel, profile: Profile, times: np.ndarray,
                  states: np.ndarray) -> dict[str, np.ndarray]:
    """The labelled outputs of a linear run from its states (as :func:`dataset`)."""
    out = model.outputs()
    n = model.size
    q, v = states[:, :n], states[:, n:2 * n]
    a_in = profile.accel(times, side="right")
    quasi, rigid = _modal_split(model, q, a_in)
    return {"displacement": q, "velocity": v,
            "acceleration": states @ out.accel_map.T + np.outer(a_in, out.accel_input),
            "quasi_static": quasi, "dynamic": q - quasi - rigid,
            "gap": out.gap0 + states @ out.gap_map.T, "force": states @ out.force_map.T,
            "profile_accel": a_in}


def _package(model: LinearModel, profile: Profile, times: np.ndarray,
             parts: dict[str, np.ndarray], settings: dict[str, Any], nonlinear: bool) -> Any:
    """The labelled Dataset of a run's outputs (see :func:`dataset`)."""
    import xarray as xr

    from podsim.analysis.export import attr_json
    from podsim.core.provenance import podsim_version

    gaps = model.gap_elements()
    op = model.operating_point
    dims = ("time", "dof")
    ds = xr.Dataset(
        {
            "displacement": (dims, parts["displacement"],
                             {"long_name": "displacement from equilibrium"}),
            "velocity": (dims, parts["velocity"], {"long_name": "velocity (unit per s)"}),
            "acceleration": (dims, parts["acceleration"],
                             {"long_name": "acceleration (unit per s^2)"}),
            "quasi_static": (dims, parts["quasi_static"],
                             {"long_name": "static deflection under b a(t)"}),
            "dynamic": (dims, parts["dynamic"],
                        {"long_name": "displacement minus quasi-static and rigid-mode parts"}),
            "gap": (("time", "gap_element"), parts["gap"],
                    {"units": "m", "long_name": "gap to the guideway"}),
            "force": (("time", "element"), parts["force"],
                      {"units": "N", "long_name": "element force minus its static force"}),
            "profile_accel": ("time", parts["profile_accel"],
                              {"units": "m/s^2", "long_name": "a(t+)"}),
            "profile_speed": ("time", profile.speed(times),
                              {"units": "m/s", "long_name": "speed change since t = 0"}),
        },
        coords={
            "time": ("time", times, {"units": "s"}),
            "dof": ("dof", model.labels),
            "dof_unit": ("dof", model.units),
            "element": ("element", [el.name for el in model.elements]),
            "element_kind": ("element", [el.kind for el in model.elements]),
            "gap_element": ("gap_element", [model.elements[i].name for i in gaps]),
            "gap_kind": ("gap_element", [model.elements[i].kind for i in gaps]),
        },
        attrs={
            "podsim_version": podsim_version(),
            "design": str(op.get("design", "")),
            "design_sha256": str(op.get("design_sha256", "")),
            "model": model.view,
            "speed_m_s": float(op.get("speed_m_s", float("nan"))),
            "profile": profile.kind,
            "direction": profile.direction,
            "mean_accel_m_s2": profile.mean,
            "duration_s": profile.duration,
            "solver": str(settings.get("solver", "")),
            "settings": attr_json(settings),
            "profile_settings": attr_json(profile.describe()),
            "profile_knots": attr_json({"times_s": profile.times, "before_m_s2": profile.before,
                                        "after_m_s2": profile.after}),
            "operating_point": attr_json(op),
            "nonlinear": int(nonlinear),
            "touchdown_time_s": float("nan"),
            "touchdown_element": "",
        },
    )
    return ds


def _nonlinear_quasi_static(model: NonlinearModel, profile: Profile, times: np.ndarray,
                            reached: int | None = None) -> np.ndarray:
    """The nonlinear static deflection at every output time: solved on a coarse grid (at most
    400 instants, with both sides of every knot) and interpolated linearly in time. With
    ``reached`` (the outputs before a touchdown stopped the run), only the grid up to the
    last of them is solved (the same grid, so the same values there) and the rest is NaN: the
    instants past a touchdown are the costly ones (no static solution at all)."""
    knots = profile.breakpoints()
    knots = knots[(knots >= times[0]) & (knots <= times[-1])]
    grid = np.union1d(np.linspace(times[0], times[-1], min(times.size, 400)), knots)
    out = np.full((times.size, model.linear.size), np.nan)
    upto = times.size if reached is None else max(int(reached), 1)
    # The grid points up to the last output reached, and the one after it (to interpolate).
    used = min(int(np.searchsorted(grid, times[upto - 1], side="left")) + 1, grid.size - 1) + 1
    grid = grid[:used]
    left = profile.accel(grid, side="left")
    right = profile.accel(grid, side="right")
    speed = model.speed + profile.speed(grid)
    q = model.quasi_static(np.concatenate([left, right]), np.concatenate([speed, speed]))
    q_left, q_right = q[:grid.size], q[grid.size:]
    t = times[:upto]
    k = np.clip(np.searchsorted(grid, t, side="right") - 1, 0, grid.size - 2)
    w = ((t - grid[k]) / (grid[k + 1] - grid[k]))[:, None]
    out[:upto] = (1 - w) * q_right[k] + w * q_left[k + 1]
    return out


def modal_parts(model: LinearModel) -> tuple[np.ndarray, np.ndarray]:
    """The quasi-static deflection per unit input and the rigid-mode projector of ``model``.

    Parameters
    ----------
    model : LinearModel

    Returns
    -------
    flex : numpy.ndarray
        (n): sum over elastic modes of phi_i phi_i^T b / omega_i^2 (phi mass-normalised), so
        that quasi_static(t) = flex a(t).
    projector : numpy.ndarray
        (n x n): M R R^T (R: the rigid mode shapes), so that the rigid-mode part of q is
        q @ projector (for each row q of a trace).
    """
    w2, phi = sla.eigh(model.K, model.M)
    r = model.rigid_modes
    elastic, rigid = phi[:, r:], phi[:, :r]
    flex = elastic @ ((elastic.T @ model.b) / w2[r:])
    return flex, model.M @ rigid @ rigid.T


def _modal_split(model: LinearModel, q: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, ...]:
    flex, projector = modal_parts(model)
    quasi = np.outer(a, flex)
    rigid_part = q @ projector  # (phi phi^T M q)^T for each row of q
    return quasi, rigid_part
