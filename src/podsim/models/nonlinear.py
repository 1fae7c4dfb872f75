"""A view with the nonlinear gap force laws: large gap changes and speed changes.

The linear model (:mod:`podsim.models.linear`) replaces each gap element's force F_e(gap, v)
by its tangent at the equilibrium. Here the gap elements keep their force laws:

    M q'' = -K_rest q - C q' + sum_e J_e^T [F_e(gap_e(q), v(t)) - F_e(gap0_e, v0)] + b a(t)
            - sum_modules e_x [D_m(v(t)) - D_m(v0)]

* gap_e(q) = gap0_e + J_e q for cushions and EDS arrays (the kinematics stay those of small
  rotations, the same rows J as the linear view: the gaps move by ~1 mm against lever arms of
  ~10 m, so the second-order terms are ~1e-7 m);
* a 3-DOF magnet chain passes the lift of its array at the link deflection that balances it
  (the root :func:`podsim.assembly.statics.array_static` brackets, here in closed form by
  :func:`podsim.forces.inductrack.link_balance`), so the chain's nonlinearity is that of the
  EDS;
* the cushion law is tabulated once per pad at its (fixed) supply pressure: a cubic spline of
  F in log(gap) on 2,000 points from 0.1 um to ten times the largest trim gap (lift within
  ~1e-7, stiffness within ~1e-4 of the law; a test checks both), because the time solver
  calls it ~10^4 times and the plenum network costs ~3 ms per call; ``tabulated=False`` uses
  the law itself;
* **plenum cushions carry their pressures as states** (``cushions="dynamic"``, the default;
  :mod:`podsim.models.pressures`): the lift is that of the body and cavity pressures, which
  follow the gap through the nonlinear lumped-volume dynamics, so the cushion's stiffness
  and damping at every frequency (pneumatic hammer included) are in the run, and its c(0)
  leaves C. The state is [q, q', y] (:attr:`NonlinearModel.state_size`). With
  ``cushions="quasi-static"`` (and always for pads without volumes: thin film, lift map) the
  cushion is its static law plus c(0), valid for omega tau << 1 only: a pad on a mount rings
  at omega tau ~ 10, where a restrictive plenum's c(0) < 0 makes that model blow up within
  milliseconds while the pressure states damp it;
* K_rest = K - sum_e k_e J_e^T J_e: the links, the drive and the geometric stiffness stay
  linear; C is the linear damping at the equilibrium (the EDS damping changes with gap and
  speed; that is left out and said so);
* v(t) = v0 + Delta v(t) of the maneuver: the EDS lift and the magnetic drag D_m on each module
  (along -x, on the module's surge freedom where the view has one) follow the speed and the
  gap. Over a 0.5 g brake of 10 s the speed falls from 339 to 290 m/s; the lift changes by
  ~0.06 %, the drag by ~+17 %. A force-driven drive follows the reference trajectory, so it
  also takes up the change of the total drag, in its front/rear shares s_i: module i feels
  -(Delta D_i - s_i sum_j Delta D_j) and the pod as a whole is not slowed (without this the
  rigid surge mode would drift). A coupled drive is a spring to the guideway and takes the
  drag through its deflection. The 3-DOF view has no surge freedom and leaves the drag out
  (its pitch moment, a few N m, is negligible next to the maneuver's 76 kN m);
  ``drag=False`` leaves it out everywhere.

**Evaluation**: the laws are evaluated vectorised over elements and instants by
:class:`podsim.models.nonlinear_rhs.GapForces` (all constants precomputed at build, no Python
loop per element or instant), which also gives the analytic Jacobian d f/d(q, q') that
:class:`NonlinearSystem` hands to the stiff solvers (equations and validity in that module).

Linearised at q = 0 and v = v0 this is exactly the linear view (a test checks it by finite
differences). The force laws are those of :mod:`podsim.forces` with their validity ranges;
without skids a gap of 1 um is a touchdown, where the model stops.

**Skids** (a design's ``skids`` section): each skid s is a one-sided contact at a body point
(x_s, y_s) on the cushion-face plane (z = 0 of the design frame), with the law of
:mod:`podsim.forces.contact`. Its gap is g_s = g0_s + r_s q (g0_s at the trim, r_s the
point's vertical row), its normal force F_n(g_s, g_s') acts up on the body along r_s, and its
friction F_t = -mu F_n tanh(w_s / v_reg) acts along x at the contact point (row t_s, which
carries the point's height below the CG into the pitch), w_s = v(t) + t_s q' the sliding
speed on the guideway. The drive takes up the friction like the drag (a force-driven drive
follows the reference trajectory; the 3-DOF view's longitudinal balance is quasi-static): it
adds -sum_s F_t along its own line of action, d = (b - b_inertial) / m_total, the
generalised force of a unit drive force (so it follows wherever the views apply the drive;
a coupled 7-DOF drive has d = 0 and takes the friction through its spring). With skids a
touchdown no longer stops the run: the cushion law is held at its value at
:data:`CLAMP_GAP` (0.1 um) for any smaller or negative gap (the pad face sliding on the
guideway carries at most the lift it has at 0.1 um; stiffness zero there), and only a magnet
array reaching the track stops it. A skid in contact at the trim is a design error (the
equilibrium carries the weight on cushions and arrays only).

**Start speed**: ``start_speed`` v_s sets v(t) = v_s + Delta v(t) while the force offsets
stay those of the trim at the design speed v0; below the lift-off speed the pod then settles
onto its skids. :meth:`NonlinearModel.rest_state` is the static state at the start (the
initial state for a run that starts away from the trim).

**Speed options** (``build_nonlinear(speed=..., eds_damping=...)``): by default the arrays'
lift and drag follow v(t) and their damping stays the trim's. ``speed="fixed"`` holds the
arrays' forces at the trim speed v0 for the whole run (the paper's fixed-magnet assumption;
the nonlinear counterpart of a fixed-stiffness linear run); ``eds_damping="speed"`` lets each
bare EDS array's damping follow its gap and the speed too (its c0 leaves C for c(gap, v)),
so that the model linearised along the run is the speed-varying linear model of
:mod:`podsim.analysis.varying`. The defaults evaluate exactly what they did before the
options existed.

**Mounted pads** (``CushionElement.mount``, the convention of
:class:`podsim.design.schema.PadMount`): the quasi-static view this model replaces already
gives each mounted pad its heave freedom ``<cushion>_pad_heave`` after the view's own DOFs
and its mount, a linear spring-damper (k_s, c_s) from the body point above the pad to the pad
(element ``<cushion>-mount``, kind ``mount``), with the pad's mass out of the body's vertical
inertia (:func:`podsim.models.views.build`). Here the cushion law acts on the pad's gap
h = h_trim + zeta_p; ``pads`` names the mounted cushions in DOF order. Linearised at the trim
this model is that quasi-static view ``model.linear``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from podsim.assembly.elements import CushionElement, MagnetElement
from podsim.core.errors import ArgumentError, DesignError, Problem, SolverError
from podsim.core.kinds import ElementKind
from podsim.design.schema import Design
from podsim.equilibrium import Equilibrium
from podsim.equilibrium import solve as solve_equilibrium
from podsim.forces.contact import ContactLaw
from podsim.models.kinematics import (
    X_AXIS,
    Z_AXIS,
    point_jacobian,
    selection,
)
from podsim.models.linear import LinearModel
from podsim.models.nonlinear_rhs import (
    CLAMP,
    GapForces,
    SpeedCurve,
    StateRates,
    Touchdown,
    build_forces,
)
from podsim.models.pressures import CushionPressures
from podsim.models.views import _front_rear, _shares, build, placed

#: A gap at or below this is a touchdown [m]: the time solver stops there.
TOUCHDOWN_GAP = 1e-6
#: Force laws are evaluated at no smaller gap than this [m] (the equilibrium solver's floor).
#: Only trial stages of the step that finds the touchdown go below it; the cushion lift is
#: flat there (its stiffness at 1 um is ~1e3 N/m, a thousandth of its value at the trim).
CLAMP_GAP = CLAMP

__all__ = ["CLAMP_GAP", "TOUCHDOWN_GAP", "NonlinearModel", "NonlinearSystem", "Skid",
           "Touchdown", "build_nonlinear"]


@dataclass(frozen=True)
class Skid:
    """One skid of a nonlinear model: its gap at the trim, its rows and its contact law."""

    name: str
    clearance: float  # [m] gap to the guideway at the trim (q = 0)
    row: np.ndarray  # vertical displacement of the contact point per unit q
    surge_row: np.ndarray  # longitudinal displacement of the contact point per unit q
    law: ContactLaw


@dataclass(frozen=True)
class NonlinearModel:
    """A linear view plus the force laws of its gap elements (see the module docstring).

    Attributes
    ----------
    linear : the linear view (labels, M, C, K, b, rows, elements) this model extends.
    K_rest : K without the gap elements' own stiffness [SI].
    gap_index : indices (into ``linear.elements``) of the elements with a force law.
    speed : the speed at the start of a run, v(0) [m/s] (the trim's speed unless the model
        was built with another ``start_speed``).
    trim_speed : the speed v0 [m/s] the equilibrium was solved at (the force offsets' speed).
    skids : the skids (empty: no contact law, a touchdown stops a run).
    pads : the cushions whose mounted pads have their own heave freedom, in DOF order.
    dynamic : the same view at the same trim with the cushions' own dynamics (pressure
        states; :func:`podsim.models.views.build`). The force laws here are quasi-static and
        cannot show pneumatic hammer, so the stability of a run is judged on this view.
    """

    linear: LinearModel
    K_rest: np.ndarray
    gap_index: list[int]
    speed: float
    _cushions: dict[str, list[tuple[int, CushionElement]]] = field(repr=False)
    _arrays: list[tuple[int, MagnetElement, float]] = field(repr=False)
    _chains: list[tuple[int, MagnetElement, float]] = field(repr=False)
    _drag_rows: list[tuple[int | None, MagnetElement]] = field(repr=False)
    _drag_share: list[float] = field(repr=False)
    _ambient: Any = field(repr=False)
    _tables: dict[str, Any] = field(repr=False)
    _f0: np.ndarray = field(repr=False)
    _drag0: np.ndarray = field(repr=False)
    trim_speed: float = float("nan")
    skids: list[Skid] = field(default_factory=list)
    pads: list[str] = field(default_factory=list)
    _drive_unit: np.ndarray | None = field(default=None, repr=False)
    dynamic: LinearModel | None = field(default=None, repr=False)
    _forces: GapForces | None = field(default=None, repr=False)
    pressures: CushionPressures | None = field(default=None, repr=False)
    #: The force laws without the pressurised cushions, with C less their c(0): the
    #: mechanical part of a run with pressure states.
    _forces_dynamic: GapForces | None = field(default=None, repr=False)
    #: "profile": the arrays' lift and drag at v(t); "fixed": at the trim speed throughout.
    speed_mode: str = "profile"
    #: "trim": the EDS damping stays the trim's (in C); "speed": it follows gap and v.
    eds_damping: str = "trim"

    @property
    def forces(self) -> GapForces:
        """The vectorised force laws (:mod:`podsim.models.nonlinear_rhs`)."""
        assert self._forces is not None  # set by build_nonlinear
        return self._forces

    @property
    def view(self) -> str:
        return self.linear.view

    @property
    def state_size(self) -> int:
        """Length of the state [q, q', y]: 2 n plus the plenum cushions' pressure states."""
        return 2 * self.linear.size + (self.pressures.size if self.pressures else 0)

    @property
    def state_labels(self) -> tuple[str, ...]:
        labels = self.linear.labels
        return (*labels, *(f"d/dt {lab}" for lab in labels),
                *(self.pressures.labels if self.pressures else ()))

    def gaps(self, q: np.ndarray) -> np.ndarray:
        """Gap of every gap element [m] at displacement q (rows: time, columns: elements)."""
        rows = self.linear.rows[self.gap_index]
        gap0 = np.array([self.linear.elements[i].gap for i in self.gap_index], dtype=float)
        gain = np.array([self.linear.elements[i].gap_gain for i in self.gap_index])
        return np.asarray(gap0 + gain * (np.atleast_2d(q) @ rows.T))

    def element_forces(self, q: np.ndarray, speed: Any, y: np.ndarray | None = None
                       ) -> tuple[np.ndarray, np.ndarray]:
        """(F_e - F_e0 per element [N], zero for the linear ones; D_m - D_m0 per magnet
        array [N]) at displacements ``q`` (one row per instant) and speeds ``speed``; with
        pressure states ``y`` the plenum cushions' lift is that of their pressures (without,
        their static law at the gap)."""
        q2 = np.atleast_2d(np.asarray(q, dtype=float))
        v = np.broadcast_to(np.asarray(speed, dtype=float), (q2.shape[0],))
        forces = self.forces
        gap, drag, _, _ = forces.gap_forces(q2, v)
        out = np.zeros((q2.shape[0], len(self.linear.elements)))
        out[:, forces.gap_cols] = gap - self._f0[:, forces.gap_cols]
        if y is not None and self.pressures is not None:
            cols = self.pressures.columns
            out[:, cols] = self.pressures.lift(np.atleast_2d(y)) - self._f0[:, cols]
        return out, drag - self._drag0

    def internal_force(self, q: np.ndarray, v: np.ndarray, speed: Any,
                       y: np.ndarray | None = None) -> np.ndarray:
        """Generalised force of the springs, dampers, gap laws and drag at (q, q', speed); one
        row per instant. With the pressure states ``y`` (rows: instants) the plenum cushions
        act through their pressures and their low-frequency damping c(0) is left out of C
        (the states carry it); without, the quasi-static model (static law, C with c(0))."""
        q2 = np.atleast_2d(np.asarray(q, dtype=float))
        v2 = np.atleast_2d(np.asarray(v, dtype=float))
        sp = np.broadcast_to(np.asarray(speed, dtype=float), (q2.shape[0],))
        if y is None or self.pressures is None:
            return self.forces.internal_force(q2, v2, sp)
        assert self._forces_dynamic is not None
        p = self.pressures
        return self._forces_dynamic.internal_force(q2, v2, sp) \
            + p.lift(np.atleast_2d(y)) @ self.linear.rows[p.columns]

    def contact_forces(self, q: np.ndarray, v: np.ndarray, speed: Any
                       ) -> tuple[np.ndarray, ...]:
        """(normal force [N], friction force along x [N], gap [m], sliding speed [m/s]) of
        every skid (columns) at (q, q', speed) (rows: instants)."""
        q2 = np.atleast_2d(np.asarray(q, dtype=float))
        v2 = np.atleast_2d(np.asarray(v, dtype=float))
        sp = np.broadcast_to(np.asarray(speed, dtype=float), (q2.shape[0],))
        return self.forces.contact(q2, v2, sp)

    def rest_state(self, accel: float = 0.0) -> np.ndarray:
        """The static state [q, q' = 0, y] at the start speed under the acceleration ``accel``
        [m/s^2] (y: the plenum cushions' steady pressures at their gaps): the initial state
        of a run that does not start at the trim (e.g. below the lift-off speed, on the
        skids).

        Raises
        ------
        SolverError
            When no static state exists (a gap closes without skids, or the iteration does
            not settle).
        """
        q = self.quasi_static(np.array([accel]), np.array([self.speed]))[0]
        if np.isnan(q).any():
            raise SolverError(f"no static state at {self.speed:.6g} m/s and {accel:.6g} m/s^2: "
                              "a gap closes (no skids) or the balance does not settle")
        y = self.pressures.rest(self.gaps(q)[:, self._pressure_gaps()])[0] \
            if self.pressures is not None else np.zeros(0)
        return np.concatenate([q, np.zeros_like(q), y])

    def _pressure_gaps(self) -> np.ndarray:
        """Columns of :meth:`gaps` that hold the pressurised cushions."""
        assert self.pressures is not None
        where = {i: k for k, i in enumerate(self.gap_index)}
        return np.array([where[int(i)] for i in self.pressures.columns])

    def pressure_rates(self, q: np.ndarray, v: np.ndarray, y: np.ndarray) -> np.ndarray:
        """y' of the pressure states at (q, q', y) (rows: instants)."""
        assert self.pressures is not None
        rows = self.linear.rows[self.pressures.columns]
        gain = np.array([self.linear.elements[int(i)].gap_gain
                         for i in self.pressures.columns])
        gap = self.gaps(q)[:, self._pressure_gaps()]
        return self.pressures.rates(y, gap, gain * (np.atleast_2d(v) @ rows.T))

    def quasi_static(self, accel: np.ndarray, speed: np.ndarray, tol: float = 1e-10,
                     max_iter: int = 100) -> np.ndarray:
        """Static deflection q with internal_force(q, 0, v) + b a = 0 for each (a, v) pair
        (one row per pair); NaN where a gap closes or the iteration does not settle.

        Modified Newton with the linear K, all unsettled pairs at once (a pair stops once its
        step is below ``tol`` of its deflection), plus the rigid modes'
        mass-weighted projector in the iteration matrix so that a rigid mode carries no
        deflection (as in the linear quasi-static part; the drive's take-up of the drag keeps
        the rigid direction force-free)."""
        import scipy.linalg as sla

        lin = self.linear
        a = np.ravel(np.asarray(accel, dtype=float))
        v = np.ravel(np.asarray(speed, dtype=float))
        _, vecs = sla.eigh(lin.K, lin.M)
        rigid = vecs[:, :lin.rigid_modes]
        k_aug = lin.K + lin.M @ rigid @ rigid.T @ lin.M
        q = np.linalg.solve(k_aug, np.outer(a, lin.b).T).T  # the linear answer to start from
        done = np.zeros(a.size, dtype=bool)
        rows = np.array([s.row for s in self.skids]).reshape(-1, lin.size)
        clear = np.array([s.clearance for s in self.skids])
        active = np.arange(a.size)  # each pair iterates on its own: a settled one stops
        for _ in range(max_iter):
            qa = q[active]
            try:
                r = self.internal_force(qa, np.zeros_like(qa), v[active]) \
                    + np.outer(a[active], lin.b)
            except Touchdown:
                return np.full_like(q, np.nan)
            if self.skids:  # contact springs in the iteration matrix, per pair
                k_c = np.column_stack([s.law.normal_stiffness(g) for s, g in
                                       zip(self.skids, (clear + qa @ rows.T).T, strict=True)])
                k_it = k_aug[None] + np.einsum("pj,ja,jb->pab", k_c, rows, rows)
                step = np.linalg.solve(k_it, r[:, :, None])[:, :, 0]
            else:
                step = np.linalg.solve(k_aug, r.T).T
            qa = qa + step
            q[active] = qa
            scale = np.maximum(np.abs(qa).max(axis=1), 1e-12)
            settled = np.abs(step).max(axis=1) <= tol * scale
            done[active[settled]] = True
            active = active[~settled]
            if active.size == 0:
                break
        gaps = self.gaps(q)
        if self.skids:  # only a magnet array reaching the track closes a gap
            kinds = [lin.elements[i].kind.is_magnet for i in self.gap_index]
            gaps = gaps[:, np.array(kinds, dtype=bool)]
        closed = (gaps <= TOUCHDOWN_GAP).any(axis=1)
        q[~done | closed] = np.nan
        return q


@dataclass(frozen=True)
class NonlinearSystem:
    """x' = f(t, x) of a :class:`NonlinearModel` under a maneuver: q'' from the internal
    force at v0 + Delta v(t) plus b a(t), with its analytic Jacobian.

    Everything constant is precomputed here: M^-1, M^-1 b, the speed curve v(t) as scalar
    piecewise quadratics (the same formula as :meth:`Profile.speed`), and the rows and trim
    gaps of the touchdown event, so a call costs the force laws' few array operations.
    """

    model: NonlinearModel
    profile: Any
    _m_inv: np.ndarray = field(init=False, repr=False)
    _b: np.ndarray = field(init=False, repr=False)
    _speed: SpeedCurve = field(init=False, repr=False)
    _event_rows: np.ndarray = field(init=False, repr=False)
    _event_gap0: np.ndarray = field(init=False, repr=False)
    _event_gain: np.ndarray = field(init=False, repr=False)
    #: (gap rows of the pressurised cushions (gain in), their trim gaps, M^-1 df/dy), with
    #: pressure states
    _tangent: tuple[np.ndarray, ...] = field(init=False, repr=False, default=())
    #: x' of one state with M^-1 folded in; None: the general evaluation (skids, chains,
    #: untabulated laws)
    _rates: StateRates | None = field(init=False, repr=False, default=None)

    def __post_init__(self) -> None:
        lin = self.model.linear
        m_inv = np.linalg.inv(lin.M)
        set_ = object.__setattr__  # frozen: derived fields are set once, here
        set_(self, "_m_inv", m_inv)
        set_(self, "_b", m_inv @ lin.b)
        set_(self, "_speed", SpeedCurve.of(self.profile))
        index = index_all = self.model.gap_index
        if self.model.skids:  # only a magnet array reaching the track stops the run
            index = [i for i in index if lin.elements[i].kind.is_magnet]
        set_(self, "_event_rows", lin.rows[index].T.copy())
        set_(self, "_event_gap0", np.array([lin.elements[i].gap for i in index], dtype=float))
        set_(self, "_event_gain", np.array([lin.elements[i].gap_gain for i in index],
                                           dtype=float))
        p = self.model.pressures
        f0, d0 = self.model._f0[0, index_all], self.model._drag0[0]
        if p is not None:  # the gap rows of the pressurised cushions and M^-1 df/dy
            cols = p.columns
            gain = np.array([lin.elements[int(i)].gap_gain for i in cols])
            rows = lin.rows[cols] * gain[:, None]
            gap0 = np.array([lin.elements[int(i)].gap for i in cols], dtype=float)
            set_(self, "_tangent", (rows, gap0, m_inv @ lin.rows[cols].T @ p.lift_slope))
            assert self.model._forces_dynamic is not None
            set_(self, "_rates", StateRates.of(
                self.model._forces_dynamic, m_inv, lin.b, self.model.state_size, f0, d0,
                p.kernel, rows, gap0, lin.rows[cols],
                p.lift(np.zeros((1, p.size)))[0] - self.model._f0[0, cols], p.lift_slope))
        else:
            set_(self, "_rates", StateRates.of(self.model.forces, m_inv, lin.b,
                                               self.model.state_size, f0, d0))

    def speed(self, t: float) -> float:
        """v(t) = v(0) + Delta v(t) [m/s]."""
        return self.model.speed + self._speed(t)

    def derivative(self, t: float, x: np.ndarray, a: float) -> np.ndarray:
        """x' at time ``t`` [s], state ``x`` and input acceleration ``a`` [m/s^2]."""
        if self._rates is not None:
            return self._rates(x, a, self.speed(t))
        model = self.model
        n = model.linear.size
        sp = np.array([self.speed(t)])
        if model.pressures is None:
            f = model.forces.internal_force(x[None, :n], x[None, n:], sp)[0]
            return np.concatenate([x[n:], self._m_inv @ f + self._b * a])
        q, v, y = x[None, :n], x[None, n:2 * n], x[None, 2 * n:]
        f = model.internal_force(q, v, sp, y)[0]
        return np.concatenate([x[n:2 * n], self._m_inv @ f + self._b * a,
                               model.pressure_rates(q, v, y)[0]])

    def derivative_event(self, t: float, x: np.ndarray, a: float) -> tuple[np.ndarray, float]:
        """(:meth:`derivative`, :meth:`touchdown`) in one evaluation (the gaps are computed
        once)."""
        if self._rates is not None and not self.model.skids:
            rates, low = self._rates.rates(x, a, self.speed(t))
            return rates, low - TOUCHDOWN_GAP
        return self.derivative(t, x, a), self.touchdown(t, x)

    def jacobian(self, t: float, x: np.ndarray) -> np.ndarray:
        """d x'/d x = [[0, I], [M^-1 df/dq, M^-1 df/dq']] at (t, x): the force laws' own
        stiffness and damping derivatives (:meth:`GapForces.jacobian`), and with pressure
        states the volume dynamics' own slopes at the state
        (:meth:`CushionPressures.state_jacobian`; the lift is linear in the pressures)."""
        model = self.model
        n = model.linear.size
        if self._rates is not None:
            out = np.zeros((model.state_size,) * 2)
            out[:n, n:2 * n] = np.eye(n)
            out[n:2 * n, :n], out[n:2 * n, n:2 * n] = \
                self._rates.mechanical_jacobian(x, self.speed(t))
            if model.pressures is not None:
                self._pressure_jacobian(x, out)
            return out
        if model.pressures is None:
            dq, dv = model.forces.jacobian(x[:n], x[n:], self.speed(t))
            out = np.zeros((2 * n, 2 * n))
        else:
            assert model._forces_dynamic is not None
            dq, dv = model._forces_dynamic.jacobian(x[:n], x[n:2 * n], self.speed(t))
            out = np.zeros((model.state_size,) * 2)
            self._pressure_jacobian(x, out)
        out[:n, n:2 * n] = np.eye(n)
        out[n:2 * n, :n] = self._m_inv @ dq
        out[n:2 * n, n:2 * n] = self._m_inv @ dv
        return out

    def _pressure_jacobian(self, x: np.ndarray, out: np.ndarray) -> None:
        """The pressure states' blocks of the Jacobian, in place: M^-1 df/dy and the volume
        dynamics' own slopes at the state (:meth:`PressureRates.jacobian`)."""
        model = self.model
        assert model.pressures is not None
        n = model.linear.size
        rows, gap0, f_y = self._tangent
        blocks, a_ch, a_cr = model.pressures.kernel.jacobian(
            x[2 * n:], gap0 + rows @ x[:n], rows @ x[n:2 * n])
        k = blocks.shape[0]
        out[n:2 * n, 2 * n:] = f_y
        body = 2 * n + 2 * np.arange(k)
        for r in (0, 1):
            for c in (0, 1):
                out[body + r, body + c] = blocks[:, r, c]
        out[body + 1, :n] = a_ch[:, None] * rows
        out[body + 1, n:2 * n] = a_cr[:, None] * rows

    def closest(self, x: np.ndarray) -> str:
        """Name of the gap element with the smallest gap in state ``x``."""
        gaps = self.model.gaps(x[: self.model.linear.size])[0]
        return str(self.model.linear.elements[self.model.gap_index[int(np.argmin(gaps))]].name)

    def touchdown(self, t: float, x: np.ndarray) -> float:
        """Event function: the smallest gap minus :data:`TOUCHDOWN_GAP` (zero at touchdown).
        With skids only the magnet gaps count (the skids carry the pod onto the guideway);
        1.0 when there are none (the event never fires)."""
        if self._event_gap0.size == 0:
            return 1.0
        gaps = self._event_gap0 + self._event_gain * (x[: self.model.linear.size]
                                                      @ self._event_rows)
        return float(gaps.min() - TOUCHDOWN_GAP)


#: How the EDS arrays' forces see the speed (``build_nonlinear(speed=...)``).
SPEED_OPTIONS = ("profile", "fixed")
#: How the EDS arrays' damping enters (``build_nonlinear(eds_damping=...)``).
EDS_DAMPING_OPTIONS = ("trim", "speed")


def build_nonlinear(source: Design | Equilibrium, view: str = "7dof", drag: bool = True,
                    tabulated: bool = True, start_speed: float | None = None,
                    cushions: str = "dynamic", speed: str = "profile",
                    eds_damping: str = "trim") -> NonlinearModel:
    """The nonlinear model of ``view`` (see the module docstring).

    Parameters
    ----------
    source : Design or Equilibrium
        The trim is solved at the design's speed.
    view : {"3dof", "7dof"}
        With geometric stiffness, like the default linear view; mounted pads add their heave
        freedoms after the view's.
    drag : bool
        False leaves the change of magnetic drag out.
    tabulated : bool
        False evaluates the cushion law itself at every call instead of its spline.
    start_speed : float, optional
        Speed at the start of a run [m/s], >= 0; default the trim's.
    cushions : {"dynamic", "quasi-static"}
        ``dynamic``: the plenum cushions' pressures are states (:mod:`podsim.models.pressures`);
        ``quasi-static``: every cushion is its static law with the damping c(0) (valid for
        omega tau << 1 only). Cushions without volumes (thin film, lift map) are quasi-static
        either way.
    speed : {"profile", "fixed"}
        ``profile``: the arrays' lift and drag follow v(t) = v(0) + Delta v(t) of the run;
        ``fixed``: they stay at the trim speed v0 throughout (the paper's assumption: the
        magnets' forces, stiffness included, held at cruise; skid friction still sees v(t)).
    eds_damping : {"trim", "speed"}
        ``trim``: the EDS arrays' damping stays the trim's (in C); ``speed``: each array's
        damping follows its gap and the speed the arrays see,
        c = F_inf e^(-2 k y) v_t (v_t^2 - v^2) / (v^2 + v_t^2)^2
        (:func:`podsim.forces.inductrack.evaluate`), with its analytic Jacobian. Needs bare
        EDS arrays (the 7-DOF view).

    Returns
    -------
    NonlinearModel

    Raises
    ------
    ArgumentError
        For an element without a force law in the view, a bad ``start_speed``, ``speed`` or
        ``eds_damping``, or ``eds_damping="speed"`` on a view without bare EDS arrays.
    DesignError
        When a skid touches the guideway at the trim.
    """
    eq = source if isinstance(source, Equilibrium) else solve_equilibrium(source)
    if start_speed is not None and not (np.isfinite(start_speed) and start_speed >= 0.0):
        raise ArgumentError(Problem("start_speed", start_speed, "must be a speed >= 0 m/s"))
    if cushions not in ("dynamic", "quasi-static"):
        raise ArgumentError(Problem("cushions", cushions, "must be 'dynamic' or 'quasi-static'"))
    if speed not in SPEED_OPTIONS:
        raise ArgumentError(Problem("speed", speed, "must be 'profile' or 'fixed'"))
    if eds_damping not in EDS_DAMPING_OPTIONS:
        raise ArgumentError(Problem("eds_damping", eds_damping, "must be 'trim' or 'speed'"))
    # The force laws here are quasi-static, so the view they replace is the quasi-static one;
    # it already gives every mounted pad its heave freedom and mount (views._cushions).
    lin = build(eq, view, cushions="quasi-static")
    parts = eq.parts
    pads = _pads_of(lin, eq)
    by_name = {el.name: i for i, el in enumerate(lin.elements)}
    cushions_of: dict[str, list[tuple[int, CushionElement]]] = {}
    for c in parts.cushions:
        if c.name in by_name:
            cushions_of.setdefault(c.pad, []).append((by_name[c.name], c))
    arrays: list[tuple[int, MagnetElement, float]] = []
    chains: list[tuple[int, MagnetElement, float]] = []
    q_eq = np.array([eq.heave, eq.pitch, eq.roll])
    for m in parts.magnets:
        i = by_name.get(m.name)
        if i is None:
            continue
        if lin.elements[i].kind == ElementKind.EDS:
            arrays.append((i, m, 0.0))
        elif lin.elements[i].kind == ElementKind.MAGNET:
            chains.append((i, m, float(parts.row(m.x, m.y) @ q_eq)))
        else:
            raise ArgumentError(Problem("model", view, f"element {m.name} is of kind "
                                      f"'{lin.elements[i].kind}', which has no force law here"))
    gap_index = sorted([i for idx in cushions_of.values() for i, _ in idx]
                       + [i for i, _, _ in arrays] + [i for i, _, _ in chains])
    k_rest = lin.K.copy()
    for i in gap_index:
        el, row = lin.elements[i], lin.rows[i]
        k_rest -= el.stiffness * np.outer(row, row)
    labels = lin.labels
    front = _front_rear(eq)[0] if "front_surge" in labels else None
    drag_rows = []
    for _, m, _ in arrays:
        label = "front_surge" if m.module == front else "rear_surge"
        drag_rows.append((labels.index(label) if drag and label in labels else None, m))
    share = _drive_take_up(eq, lin, [m for _, m in drag_rows])
    if eds_damping == "speed" and not arrays:
        raise ArgumentError(Problem("eds_damping", eds_damping, f"needs bare EDS arrays (the "
                                    f"7-DOF view); the {view} view has magnet chains"))
    v0 = float(parts.speed)
    tables = {pad: _table(idx, lin, parts.ambient) for pad, idx in cushions_of.items()} \
        if tabulated else {}
    skids = _skids(eq, lin)
    rest = (cushions_of, arrays, chains, drag_rows, share, parts.ambient, tables)
    unit = _drive_unit(lin) if skids else None
    model = NonlinearModel(lin, k_rest, gap_index, v0, *rest,
                           np.zeros((1, len(lin.elements))), np.zeros((1, len(arrays))),
                           v0, skids, pads, unit)
    model = replace(model, _forces=build_forces(model, tables))
    f0, d0 = model.element_forces(np.zeros(lin.size), v0)
    start = v0 if start_speed is None else float(start_speed)
    model = NonlinearModel(lin, k_rest, gap_index, start, *rest, f0, d0, v0, skids, pads,
                           unit, build(eq, view), speed_mode=speed, eds_damping=eds_damping)
    model = replace(model, _forces=build_forces(model, tables, f0[0, gap_index], d0[0]))
    if cushions == "quasi-static":
        return model
    flat = [pair for idx in cushions_of.values() for pair in idx]
    gaps = np.array([float(lin.elements[i].gap or 0.0) for i, _ in flat])
    pressures = CushionPressures.of(flat, gaps, parts.ambient)
    if pressures is None:
        return model
    # The mechanical part without the pressurised cushions: their laws leave the groups and
    # their c(0) leaves C; the trim forces (the base) keep them, the pressures' lift adds back.
    held = {int(i) for i in pressures.columns}
    c_dyn = lin.C.copy()
    for i in held:
        el, row = lin.elements[i], lin.rows[i]
        c_dyn -= el.damping * np.outer(row, row)
    others = {pad: [(i, c) for i, c in idx if i not in held] for pad, idx in cushions_of.items()}
    bare = replace(model, _cushions={pad: idx for pad, idx in others.items() if idx},
                   linear=replace(lin, C=c_dyn))
    left = {pad: tables[pad] for pad in bare._cushions if pad in tables}
    mech = build_forces(bare, left, f0[0, gap_index], d0[0])
    return replace(model, pressures=pressures, _forces_dynamic=mech)


def _pads_of(lin: LinearModel, eq: Equilibrium) -> list[str]:
    """The cushions whose mounted pads have a heave freedom in the view, in DOF order."""
    mounted = {f"{c.name}-pad": c.name for c in eq.parts.cushions if c.mount is not None}
    return [mounted[d.body] for d in lin.dofs if d.body in mounted]




def _skids(eq: Equilibrium, lin: LinearModel) -> list[Skid]:
    """The design's skids as contact points of the view's body (see the module docstring)."""
    spec = eq.design.skids
    if spec is None:
        return []
    law = ContactLaw(spec.stiffness, spec.exponent, spec.restitution, spec.impact_speed,
                     spec.friction, spec.slip_speed)
    if spec.positions is not None:
        points = [(f"skid{k + 1:02d}", s.x, s.y, s.clearance, f"skids.positions[{k}]")
                  for k, s in enumerate(spec.positions)]
    else:
        assert spec.protrusion is not None
        points = [(f"skid-{c.name}", c.x, c.y, c.gap - spec.protrusion, "skids.protrusion")
                  for c in eq.design.cushions]
    name = "pod" if "pod" in lin.bodies else "body"
    body = lin.bodies[name]
    dofs = lin.dofs
    q_eq = np.array([eq.heave, eq.pitch, eq.roll])
    cg = eq.parts.mass.cg
    out = []
    for label, x, y, clearance, where in points:
        if clearance <= 0.0:
            raise DesignError(Problem(where, clearance, f"skid {label} would reach below the "
                                      "guideway at the reference position (its clearance must "
                                      "be > 0 m)"), eq.design.name)
        jac = point_jacobian(body, placed(eq, np.array([x, y, 0.0]))) @ selection(dofs, name)
        trim = clearance + float(eq.parts.row(x - cg[0], y - cg[1]) @ q_eq)
        if trim <= 0.0:
            raise DesignError(Problem(where, clearance, f"skid {label} touches the guideway "
                                      f"at the trim (gap {trim:.4g} m): the skids must clear "
                                      "it while the pod levitates"), eq.design.name)
        out.append(Skid(label, trim, np.asarray(Z_AXIS @ jac), np.asarray(X_AXIS @ jac), law))
    return out


def _drive_unit(lin: LinearModel) -> np.ndarray | None:
    """Generalised force of a unit total drive force along +x: (b - b_inertial) / m_total,
    b_inertial = -sum_bodies m X J(cg) S; None when the view's b holds no drive force."""
    inertial = np.zeros(lin.size)
    for body in lin.bodies.values():
        s = selection(lin.dofs, body.name)
        inertial += -body.mass * (X_AXIS @ point_jacobian(body, body.cg) @ s)
    drive = lin.b - inertial
    if np.abs(drive).max() <= 1e-12 * max(np.abs(lin.b).max(), 1.0):
        return None
    return np.asarray(drive / lin.total_mass)


def _table(idx: list[tuple[int, CushionElement]], lin: LinearModel, ambient: Any
           ) -> tuple[Any, float]:
    """(cubic spline of the pad's lift in log(gap), the largest tabulated gap [m])."""
    from scipy.interpolate import CubicSpline

    c0 = idx[0][1]
    top = 10.0 * max(float(lin.elements[i].gap or 0.0) for i, _ in idx)
    gaps = np.geomspace(CLAMP_GAP, top, 2000)
    lift = c0.model.evaluate(c0.supply_pressure, gaps, ambient).lift
    return CubicSpline(np.log(gaps), np.asarray(lift, dtype=float)), top


def _drive_take_up(eq: Equilibrium, lin: LinearModel, arrays: list[MagnetElement]
                   ) -> list[float]:
    """Per array, the share of the total drag change its module's drive takes up: the drive
    share s_i of its module, split over the module's arrays (a force-driven drive only).

    Where the forces act (MODEL.md §12): the magnetic drag and the drive both act at the
    module's array-track interface, so module i feels the net ``n_i = -(Delta D_i - s_i
    sum_j Delta D_j)`` there, and ``sum_i n_i = 0``. On a rigid pod (3-DOF, which leaves the
    drag out) such a set has no moment at all. In a half vehicle ``n_i`` acts on the module
    and its couple ``n_i (z_interface,i - z_attachment,i)`` on the body through the links
    (:func:`podsim.models.views.interface_rows` gives the generalised force per newton);
    the couples cancel when both interfaces sit equally far below their attachments (the
    industrial pod) and otherwise leave ``n_f (e_r - e_f)`` (e the depth below the
    attachment): on the asymmetric pod (e = 0.300 and 0.335 m, front share 0.6) a 0.5 g
    brake's drag changes of 149 N (front) and 109 N (rear) give n_f = 6 N and 0.2 N m, against
    the 4.0e4 N m of the drive's own couple on the body. Applying ``n_i`` on the surge freedom
    alone, as :meth:`NonlinearModel.internal_force` does, leaves that couple out."""
    drive = eq.design.drive
    if lin.rigid_modes == 0 or drive is None or drive.mode == "coupled":
        return [0.0] * len(arrays)
    shares = _shares(eq)
    counts = {m.module: sum(1 for a in arrays if a.module == m.module) for m in arrays}
    return [shares[m.module] / counts[m.module] for m in arrays]
