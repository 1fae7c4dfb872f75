"""Speed-varying EDS during a maneuver: a linear time-varying model and the comparison.

The linear views hold every element's stiffness and damping at the cruise trim. During a
maneuver the speed follows the profile, v(t) = v(0) + Delta v(t)
(:meth:`podsim.analysis.maneuvers.Profile.speed`), and each Inductrack array's lift, drag,
stiffness and damping follow it (:func:`podsim.forces.inductrack.evaluate`). About the cruise
trim (q = 0 at v0) the **linear time-varying (LTV) model** is

    M q'' + C(v) q' + K(v) q = b a(t) + f_eds(v) + (internal-state forces)

* K(v) = K + sum_e [k_e(v) - k_e(v0)] J_e^T J_e, C(v) likewise with c_e, over the bare EDS
  arrays e (7-DOF view): k_e(v) = 2 k F_e(y0_e, v) and c_e(v) = F_inf e^(-2 k y0) v_t
  (v_t^2 - v^2) / (v^2 + v_t^2)^2, **evaluated at the arrays' trim gaps y0_e** (the gaps'
  own change is the linear part J_e q; a coefficient's change with both gap and speed is
  second order);
* f_eds(v) = sum_e J_e^T [F_e(y0_e, v) - F_e(y0_e, v0)] - P^T [D(y0, v) - D(y0, v0)]: the
  change of the arrays' static lift (the lift lost as the pod slows is a load the cushions
  take) and of their drag on the longitudinal freedoms, P the nonlinear model's drag
  projection (each array's drag on its module's surge freedom less the force-driven drive's
  share of the total; :mod:`podsim.models.nonlinear`);
* the cushions' pressure states (:class:`~podsim.models.linear.DynamicElement`), the links,
  the drive and the geometric stiffness stay those of the trim (the arrays' preload changes
  with speed, and its geometric stiffness with it; that change is left out).

It runs on LSODA (:class:`podsim.analysis.lsoda.LsodaSolver`, with the exact Jacobian A(t)
of the state) and gives the labelled dataset of a maneuver run
(:func:`podsim.analysis.timeresponse.dataset`), its EDS forces and accelerations those of the
LTV model (the ``quasi_static`` and ``dynamic`` parts stay those of the fixed model). A gap
at :data:`~podsim.models.nonlinear.TOUCHDOWN_GAP` ends the run (a terminal event), like a
nonlinear run.

:func:`compare_speed_models` compares, for a brake from cruise down to the lift-off speed and
an acceleration from the lift-off speed to cruise, the fixed-stiffness linear run, the LTV
run and the nonlinear model with the speed held and with it following the profile.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from podsim.analysis.lsoda import LsodaSolver
from podsim.analysis.maneuvers import DEFAULT, Profile, constant, scurve
from podsim.analysis.simulation import simulate_nonlinear as run_nonlinear
from podsim.analysis.timeresponse import Solver, dataset, output_times
from podsim.core.errors import ArgumentError, Problem
from podsim.core.kinds import ElementKind
from podsim.core.results import Result, note, quantity
from podsim.equilibrium import Equilibrium
from podsim.models.linear import LinearModel
from podsim.models.nonlinear import TOUCHDOWN_GAP, NonlinearModel, build_nonlinear
from podsim.models.nonlinear_rhs import SpeedCurve
from podsim.models.views import build

#: The solver of the long comparison runs: LSODA at rtol 1e-7 (the states' absolute
#: tolerance 1e-12: displacements ~1e-4 m, pressure states ~1e-2), through ODEPACK's driver
#: (:mod:`podsim.analysis.lsoda`); the maneuver runs' default (rtol 1e-9) takes ~3x the steps.
LONG_RUN = LsodaSolver(rtol=1e-7, atol=1e-12)


@dataclass(frozen=True)
class EdsLaws:
    """The bare EDS arrays of a linear view and their laws at the trim gaps.

    ``columns``: the arrays' element indices; ``rows``: their rows J_e (arrays, n);
    ``amplitude``: F_inf e^(-2 k y0) [N]; ``wavenumber`` k [1/m]; ``vt`` the transition speed
    [m/s]; ``drag_map``: P (arrays, n); ``v0``: the trim speed [m/s].
    """

    columns: np.ndarray
    rows: np.ndarray
    amplitude: np.ndarray
    wavenumber: np.ndarray
    vt: np.ndarray
    drag_map: np.ndarray
    v0: float

    def lift(self, v: Any) -> np.ndarray:
        """F_e(y0, v) [N] (rows: speeds)."""
        v2 = np.asarray(v, dtype=float)[..., None] ** 2
        return np.asarray(self.amplitude * v2 / (v2 + self.vt**2))

    def drag(self, v: Any) -> np.ndarray:
        """D_e(y0, v) [N]."""
        vv = np.asarray(v, dtype=float)[..., None]
        return np.asarray(self.amplitude * vv * self.vt / (vv**2 + self.vt**2))

    def stiffness(self, v: Any) -> np.ndarray:
        """k_e(v) = 2 k F_e(y0, v) [N/m]."""
        return 2.0 * self.wavenumber * self.lift(v)

    def damping(self, v: Any) -> np.ndarray:
        """c_e(v) [N s/m] (:func:`podsim.forces.inductrack.evaluate`'s second form)."""
        v2 = np.asarray(v, dtype=float)[..., None] ** 2
        den = v2 + self.vt**2
        return np.asarray(self.amplitude * self.vt * (self.vt**2 - v2) / den**2)

    def load(self, v: Any) -> np.ndarray:
        """f_eds(v): the generalised force of the change of lift and drag from the trim [SI]
        (rows: speeds)."""
        d_lift = self.lift(v) - self.lift(self.v0)
        d_drag = self.drag(v) - self.drag(self.v0)
        return np.asarray(d_lift @ self.rows - d_drag @ self.drag_map)


def eds_laws(model: LinearModel, nonlinear: NonlinearModel) -> EdsLaws:
    """The :class:`EdsLaws` of ``model`` from the force-law constants of ``nonlinear`` (the
    same design, trim and view).

    Parameters
    ----------
    model : LinearModel
        A 7-DOF view (its EDS elements are bare arrays).
    nonlinear : NonlinearModel
        Its nonlinear model (the arrays' constants and the drag projection).

    Returns
    -------
    EdsLaws

    Raises
    ------
    ArgumentError
        When the view has no bare EDS arrays (the 3-DOF and 4-DOF views' link-and-magnet
        chains would need the series spring's speed dependence, not modelled here).
    """
    forces = nonlinear.forces
    ar = forces.arrays
    if ar is None or not any(el.kind == ElementKind.EDS for el in model.elements):
        raise ArgumentError(Problem("model", model.view, "needs bare EDS arrays (the 7-DOF "
                                    "view) for the speed-varying model"))
    columns = forces.gap_cols[ar.pos]
    names = [nonlinear.linear.elements[int(i)].name for i in columns]
    mine = np.array([[el.name for el in model.elements].index(nm) for nm in names])
    return EdsLaws(mine, model.rows[mine], ar.f_inf * np.exp(ar.minus_two_k * ar.gap0),
                   -0.5 * ar.minus_two_k, ar.vt, forces.drag_map, float(nonlinear.trim_speed))


@dataclass(frozen=True)
class VaryingSystem:
    """x' = A(v(t)) x + B a(t) + F(v(t)) of the LTV model (see the module docstring), with
    x = [q, q', y] of ``model`` and v(t) = ``start_speed`` + Delta v(t) of ``profile``."""

    model: LinearModel
    laws: EdsLaws
    profile: Profile
    start_speed: float
    _a0: np.ndarray = field(init=False, repr=False)
    _b: np.ndarray = field(init=False, repr=False)
    _w: np.ndarray = field(init=False, repr=False)  # M^-1 J_a^T
    _p: np.ndarray = field(init=False, repr=False)  # M^-1 P^T
    _speed: SpeedCurve = field(init=False, repr=False)
    _gap_rows: np.ndarray = field(init=False, repr=False)
    _gap0: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        m = self.model
        a, b = m.state_space()
        set_ = object.__setattr__
        set_(self, "_a0", a)
        set_(self, "_b", b)
        set_(self, "_w", np.linalg.solve(m.M, self.laws.rows.T))
        set_(self, "_p", np.linalg.solve(m.M, self.laws.drag_map.T))
        set_(self, "_speed", SpeedCurve.of(self.profile))
        gaps = m.gap_elements()
        gain = np.array([m.elements[i].gap_gain for i in gaps])
        set_(self, "_gap_rows", (m.rows[gaps] * gain[:, None]).T.copy())
        set_(self, "_gap0", np.array([m.elements[i].gap for i in gaps], dtype=float))

    def speed(self, t: float) -> float:
        """v(t) [m/s]."""
        return self.start_speed + self._speed(t)

    def changes(self, v: Any) -> tuple[np.ndarray, np.ndarray]:
        """(k_e(v) - k_e(v0), c_e(v) - c_e(v0)) of the arrays [N/m, N s/m]."""
        lw = self.laws
        return lw.stiffness(v) - lw.stiffness(lw.v0), lw.damping(v) - lw.damping(lw.v0)

    def derivative(self, t: float, x: np.ndarray, a: float) -> np.ndarray:
        n = self.model.size
        v = self.speed(t)
        dk, dc = self.changes(v)
        rows = self.laws.rows
        out = self._a0 @ x + self._b * a
        out[n:2 * n] += self._w @ (-dk * (rows @ x[:n]) - dc * (rows @ x[n:2 * n])
                                   + self.laws.lift(v) - self.laws.lift(self.laws.v0)) \
            - self._p @ (self.laws.drag(v) - self.laws.drag(self.laws.v0))
        return np.asarray(out)

    def jacobian(self, t: float, x: np.ndarray) -> np.ndarray:
        """A(v(t)): the trim's state matrix with the arrays' stiffness and damping changes."""
        n = self.model.size
        dk, dc = self.changes(self.speed(t))
        rows = self.laws.rows
        out = self._a0.copy()
        out[n:2 * n, :n] -= self._w @ (dk[:, None] * rows)
        out[n:2 * n, n:2 * n] -= self._w @ (dc[:, None] * rows)
        return out

    def touchdown(self, t: float, x: np.ndarray) -> float:
        """The smallest gap minus the touchdown gap [m] (zero at touchdown)."""
        n = self.model.size
        return float((self._gap0 + x[:n] @ self._gap_rows).min() - TOUCHDOWN_GAP)

    def closest(self, x: np.ndarray) -> str:
        """Name of the gap element with the smallest gap in state ``x``."""
        n = self.model.size
        k = int(np.argmin(self._gap0 + x[:n] @ self._gap_rows))
        return str(self.model.elements[self.model.gap_elements()[k]].name)

    def rest(self) -> np.ndarray:
        """The static state at the start speed (q' = 0, a = 0): K(v) q = f_eds(v), the rigid
        modes carrying no deflection, and each dynamic element's steady states
        y = -A_int^-1 B delta."""
        import scipy.linalg as sla

        m = self.model
        v = self.start_speed
        dk, _ = self.changes(v)
        rows = self.laws.rows
        k = m.K + rows.T @ (dk[:, None] * rows)
        _, vecs = sla.eigh(m.K, m.M)
        rigid = vecs[:, :m.rigid_modes]
        q = np.linalg.solve(k + m.M @ rigid @ rigid.T @ m.M, self.laws.load(v))
        ys = [np.linalg.solve(d.dynamics.A, -d.dynamics.B * float(m.rows[d.element] @ q))
              for d in m.dynamic]
        return np.concatenate([q, np.zeros_like(q), *ys])


def simulate_varying(eq: Equilibrium, profile: Profile, *, start_speed: float | None = None,
                     t_end: float | None = None, dt: float | None = None,
                     solver: Solver = LONG_RUN, x0: np.ndarray | None = None,
                     cushions: str = "dynamic") -> Any:
    """The LTV model's response to ``profile`` (see the module docstring).

    Parameters
    ----------
    eq : Equilibrium
        The cruise trim the model is linearised about (the 7-DOF view is built from it).
    profile : Profile
        The maneuver a(t) [m/s^2].
    start_speed : float, optional
        v(0) [m/s]; default the trim speed. The run starts from the static state at it
        (:meth:`VaryingSystem.rest`) unless ``x0`` is given.
    t_end : float, optional
        End of the run [s]; default 1.5 T.
    dt : float, optional
        Output step [s]; default :func:`~podsim.analysis.timeresponse.default_dt`.
    solver : Solver
        An ODE solver of :mod:`podsim.analysis.timeresponse`'s protocol; default
        :data:`LONG_RUN`.
    x0 : ndarray, optional
        Initial state [q, q', y].
    cushions : {"dynamic", "quasi-static"}
        The cushions of the linear view.

    Returns
    -------
    xarray.Dataset
        As a maneuver run, with ``speed_model`` = "ltv", ``start_speed_m_s`` and, when a gap
        closes, ``touchdown_time_s`` and ``touchdown_element``.

    Raises
    ------
    ArgumentError
        For a bad start speed, end time or step, or a view without bare EDS arrays.
    """
    model = build(eq, "7dof", cushions=cushions)
    nonlinear = build_nonlinear(eq, "7dof", cushions="quasi-static")
    system = VaryingSystem(model, eds_laws(model, nonlinear), profile,
                           float(nonlinear.trim_speed if start_speed is None else start_speed))
    if not (math.isfinite(system.start_speed) and system.start_speed >= 0.0):
        raise ArgumentError(Problem("start_speed", start_speed, "must be a speed >= 0 m/s"))
    times, step = output_times(model, profile, t_end, dt)
    start = system.rest() if x0 is None else np.asarray(x0, dtype=float)
    states, info = solver.solve(system, profile, times, start)
    ds = dataset(model, profile, times, states, {"t_end_s": float(times[-1]), "dt_s": step,
                                                 "nonlinear": False, **solver.describe()})
    _varying_outputs(ds, system, times, states)
    ds.attrs["speed_model"] = "ltv"
    ds.attrs["start_speed_m_s"] = system.start_speed
    if "touchdown_time_s" in info:
        ds.attrs["touchdown_time_s"] = info["touchdown_time_s"]
        ds.attrs["touchdown_element"] = info["touchdown_element"]
    return ds


def _varying_outputs(ds: Any, system: VaryingSystem, times: np.ndarray,
                     states: np.ndarray) -> None:
    """Replace the fixed model's EDS forces and accelerations by the LTV model's."""
    m, lw = system.model, system.laws
    n = m.size
    speed = system.start_speed + system.profile.speed(times)
    q, qd = states[:, :n], states[:, n:2 * n]
    k, c = lw.stiffness(speed), lw.damping(speed)
    delta, rate = q @ lw.rows.T, qd @ lw.rows.T
    force = ds["force"].values.copy()
    force[:, lw.columns] = lw.lift(speed) - lw.lift(lw.v0) - k * delta - c * rate
    ds["force"].values = force
    a_in = ds["profile_accel"].values
    qdd = np.array([system.derivative(float(t), x, float(a))[n:2 * n]
                    if np.isfinite(x[0]) else np.full(n, np.nan)
                    for t, x, a in zip(times, states, a_in, strict=True)])
    ds["acceleration"].values = qdd


def simulate_nonlinear(model: NonlinearModel, profile: Profile, t_end: float,
                       dt: float, solver: LsodaSolver = LONG_RUN,
                       x0: np.ndarray | None = None) -> Any:
    """A nonlinear run at the long runs' tolerances
    (:func:`podsim.analysis.simulation.simulate_nonlinear` on :data:`LONG_RUN`).

    Parameters
    ----------
    model : NonlinearModel
    profile : Profile
    t_end, dt : float
        End of the run and output step [s].
    solver : LsodaSolver
        Default :data:`LONG_RUN`.
    x0 : ndarray, optional
        Initial state [q, q', y]; default the trim (zeros).

    Returns
    -------
    xarray.Dataset
        As :func:`~podsim.analysis.timeresponse.simulate` returns it for a nonlinear model.

    Raises
    ------
    ArgumentError
        For a bad end time or step.
    """
    return run_nonlinear(model, profile, t_end, dt, solver, x0)


#: The models of the comparison: fixed-stiffness linear, LTV, nonlinear with the arrays held
#: at cruise, nonlinear with lift, drag and damping following v(t).
SPEED_MODELS = ("linear-fixed", "ltv", "nonlinear-fixed", "nonlinear-varying")


@dataclass(frozen=True)
class SpeedRun(Result):
    """The extremes of one run of the comparison."""

    maneuver: str = field(metadata=note("'braking' (cruise to lift-off) or 'accelerating' "
                                        "(lift-off to cruise)"))
    profile: str = field(metadata=note("'constant' or 'scurve'"))
    model: str = field(metadata=note("one of SPEED_MODELS"))
    duration: float = field(metadata=quantity("s", "the maneuver's length (v0 - v_lo) / a"))
    ran_to: float = field(metadata=quantity("s", "end of the run (the touchdown's time when "
                                            "a gap closed)"))
    touchdown: str = field(metadata=note("the element whose gap closed ('' when none did)"))
    min_cushion_gap: float = field(metadata=quantity("m", "smallest cushion gap"))
    min_cushion_where: str = field(metadata=note("its cushion"))
    min_cushion_time: float = field(metadata=quantity("s", "when"))
    min_magnet_gap: float = field(metadata=quantity("m", "smallest magnet gap"))
    min_magnet_where: str = field(metadata=note("its array"))
    min_magnet_time: float = field(metadata=quantity("s", "when"))
    vertical_peak: float = field(
        metadata=quantity("m/s^2", "largest |a_z| at the passenger points"))
    longitudinal_peak: float = field(
        metadata=quantity("m/s^2", "largest |a_x| at the passenger points, a(t) included"))
    eds_force_peak: float = field(
        metadata=quantity("N", "largest |change of an EDS array's force| from the trim"))
    wall_time: float = field(metadata=quantity("s", "the run's wall-clock time here"))


@dataclass(frozen=True)
class SpeedComparison(Result):
    """Fixed against speed-varying EDS over braking to and accelerating from lift-off."""

    design: str = field(metadata=note("the design's name"))
    cruise_speed: float = field(metadata=quantity("m/s", "the trim speed v0"))
    liftoff_speed: float = field(metadata=quantity("m/s", "the lift-off speed v_lo (the "
                                                   "speed envelope's)"))
    mean_accel: float = field(metadata=quantity("m/s^2", "the maneuvers' mean |a|"))
    dt: float = field(metadata=quantity("s", "output step"))
    solver: str = field(metadata=note("the ODE runs' solver and tolerances"))
    runs: list[SpeedRun] = field(metadata=note("one per maneuver, profile and model"))


def cut_at_touchdown(ds: Any) -> Any:
    """A run without a touchdown event (the exact linear path) stopped like the ODE runs: the
    samples after the first one with a gap at or below
    :data:`~podsim.models.nonlinear.TOUCHDOWN_GAP` are NaN and ``touchdown_time_s`` (that
    sample's time) and ``touchdown_element`` are set. A run that already stopped, or whose
    gaps stay open, is returned as it is.

    Parameters
    ----------
    ds : xarray.Dataset

    Returns
    -------
    xarray.Dataset
    """
    if math.isfinite(float(ds.attrs.get("touchdown_time_s", math.nan))):
        return ds
    g = ds["gap"].values
    closed = np.flatnonzero((g <= TOUCHDOWN_GAP).any(axis=1))
    if closed.size == 0:
        return ds
    i = int(closed[0])
    for name in ("displacement", "velocity", "acceleration", "gap", "force"):
        values = ds[name].values.copy()
        values[i + 1:] = np.nan
        ds[name].values = values
    ds.attrs["touchdown_time_s"] = float(ds["time"].values[i])
    ds.attrs["touchdown_element"] = str(ds["gap_element"].values[int(np.argmin(g[i]))])
    return ds


def _extremes(ds: Any, kind: str) -> tuple[float, str, float]:
    sel = np.asarray(ds["gap_kind"].values) == kind
    if not sel.any():
        return math.nan, "", math.nan
    g = ds["gap"].values[:, sel]
    alive = ~np.isnan(g[:, 0])
    g = g[alive]
    i, j = np.unravel_index(int(np.argmin(g)), g.shape)
    return (float(g[i, j]), str(np.asarray(ds["gap_element"].values)[sel][j]),
            float(ds["time"].values[alive][i]))


def run_summary(ds: Any, maneuver: str, profile: str, model: str, duration: float,
                wall: float) -> SpeedRun:
    """The :class:`SpeedRun` of a labelled run ``ds`` (passenger points attached).

    Parameters
    ----------
    ds : xarray.Dataset
        A run with ``passenger_points``.
    maneuver, profile, model : str
        Labels.
    duration, wall : float
        The maneuver's length and the run's wall time [s].

    Returns
    -------
    SpeedRun
    """
    from podsim.analysis.passengers import passenger_measures

    cushion = _extremes(ds, ElementKind.CUSHION)
    magnet = _extremes(ds, ElementKind.EDS)
    found = passenger_measures(ds)
    eds = np.asarray(ds["element_kind"].values) == ElementKind.EDS
    forces = np.abs(ds["force"].values[:, eds])
    t = ds["time"].values
    alive = ~np.isnan(ds["displacement"].values[:, 0])
    hit = float(ds.attrs.get("touchdown_time_s", math.nan))
    return SpeedRun(maneuver, profile, model, duration,
                    hit if math.isfinite(hit) else float(t[alive][-1]),
                    str(ds.attrs.get("touchdown_element", "")), *cushion, *magnet,
                    max((p.vertical_peak for p in found), default=math.nan),
                    max((p.longitudinal_peak for p in found), default=math.nan),
                    float(np.nanmax(forces)) if forces.size else math.nan, wall)


def maneuver_profile(kind: str, mean: float, delta_v: float, braking: bool) -> Profile:
    """The profile of a speed change ``delta_v`` [m/s] at the mean ``mean`` [m/s^2]: length
    T = delta_v / mean, ``kind`` "constant" or "scurve" (jerk :data:`DEFAULT`.jerk).

    Parameters
    ----------
    kind : {"constant", "scurve"}
    mean : float
        Mean |a| [m/s^2], > 0.
    delta_v : float
        The speed change [m/s], > 0.
    braking : bool

    Returns
    -------
    Profile

    Raises
    ------
    ArgumentError
        For another kind or a mean or speed change that is not > 0.
    """
    if not (math.isfinite(mean) and mean > 0.0):
        raise ArgumentError(Problem("mean_accel", mean, "must be an acceleration > 0 m/s^2"))
    if not (math.isfinite(delta_v) and delta_v > 0.0):
        raise ArgumentError(Problem("delta_v", delta_v, "must be a speed change > 0 m/s "
                                    "(the lift-off speed must be below the cruise speed)"))
    duration = delta_v / mean
    if kind == "constant":
        return constant(mean, duration, braking)
    if kind == "scurve":
        return scurve(mean, duration, DEFAULT.jerk, braking)
    raise ArgumentError(Problem("profile", kind, "must be 'constant' or 'scurve'"))


def compare_speed_models(eq: Equilibrium, liftoff_speed: float, *,
                         mean_accel: float = DEFAULT.mean_accel, dt: float = 0.01,
                         profiles: tuple[str, ...] = ("constant", "scurve"),
                         maneuvers: tuple[str, ...] = ("braking", "accelerating"),
                         models: tuple[str, ...] = SPEED_MODELS,
                         solver: LsodaSolver = LONG_RUN) -> SpeedComparison:
    """Fixed against speed-varying EDS stiffness, damping and forces over long maneuvers.

    **Braking** runs from the cruise trim at v0 with a(t) of mean ``mean_accel`` for
    T = (v0 - v_lo) / a, until the speed has fallen to the lift-off speed v_lo (or a gap
    closes). Below v_lo the trim no longer levitates (the arrays' lift is nearly gone and the
    cushions alone carry the pod at a gap under the envelope's limit, or not at all); the runs
    stop at v_lo and do not follow the landing. **Accelerating**
    runs from the static state at v_lo (the speed-varying models) or from the cruise trim (the
    fixed ones, which know no other speed) for the same T up to v0.

    Models (:data:`SPEED_MODELS`): ``linear-fixed`` the 7-DOF view with its pressure states,
    exact solver, stopped at its first sample with a closed gap (:func:`cut_at_touchdown`);
    ``ltv`` :func:`simulate_varying`; ``nonlinear-fixed`` the nonlinear model
    with the arrays held at v0 (``speed="fixed"``); ``nonlinear-varying`` with lift, drag and
    damping following v(t) (``eds_damping="speed"``). The ODE runs use ``solver``.

    Parameters
    ----------
    eq : Equilibrium
        The cruise trim.
    liftoff_speed : float
        v_lo [m/s] (:func:`podsim.analysis.envelope.speed_envelope`), in [0, v0).
    mean_accel : float
        Mean |a| [m/s^2]; default 0.5 g.
    dt : float
        Output step [s].
    profiles, maneuvers, models : tuple of str
        Which to run.
    solver : LsodaSolver
        For the LTV and nonlinear runs.

    Returns
    -------
    SpeedComparison

    Raises
    ------
    ArgumentError
        For a lift-off speed outside [0, v0), an unknown profile, maneuver or model.
    """
    from podsim.analysis.passengers import attach, cabin_points
    from podsim.analysis.timeresponse import simulate

    v0 = float(eq.parts.speed)
    if not (math.isfinite(liftoff_speed) and 0.0 <= liftoff_speed < v0):
        raise ArgumentError(Problem("liftoff_speed", liftoff_speed,
                                    f"must be a speed in [0, {v0:g}) m/s"))
    for name, given, allowed in (("maneuvers", maneuvers, ("braking", "accelerating")),
                                 ("models", models, SPEED_MODELS)):
        bad = [g for g in given if g not in allowed]
        if bad:
            raise ArgumentError(Problem(name, bad, f"must be among {', '.join(allowed)}"))
    lin = build(eq, "7dof")
    points = cabin_points(eq.design)
    built: dict[str, NonlinearModel] = {}
    runs = []
    for maneuver in maneuvers:
        braking = maneuver == "braking"
        start = v0 if braking else float(liftoff_speed)
        for kind in profiles:
            p = maneuver_profile(kind, mean_accel, v0 - liftoff_speed, braking)
            for name in models:
                tic = time.perf_counter()
                if name == "linear-fixed":
                    ds = cut_at_touchdown(simulate(lin, p, t_end=p.duration, dt=dt))
                elif name == "ltv":
                    ds = simulate_varying(eq, p, start_speed=start, t_end=p.duration, dt=dt,
                                          solver=solver)
                else:
                    key = f"{name}-{start!r}"
                    if key not in built:
                        built[key] = build_nonlinear(eq, "7dof", speed="fixed") \
                            if name == "nonlinear-fixed" else \
                            build_nonlinear(eq, "7dof", start_speed=start, eds_damping="speed")
                    nl = built[key]
                    x0 = None if name == "nonlinear-fixed" or braking else nl.rest_state()
                    ds = simulate_nonlinear(nl, p, p.duration, dt, solver, x0)
                attach(ds, lin, points)
                runs.append(run_summary(ds, maneuver, kind, name, p.duration,
                                        time.perf_counter() - tic))
    return SpeedComparison(eq.design.name, v0, float(liftoff_speed), float(mean_accel),
                           float(dt), str(solver.describe()), runs)
