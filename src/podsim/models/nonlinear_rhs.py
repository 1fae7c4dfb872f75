"""The nonlinear model's force laws, vectorised over elements and instants, and their Jacobian.

:class:`GapForces` is built once from a :class:`~podsim.models.nonlinear.NonlinearModel`'s
parts: every constant (trim gaps, rows, gains, spline coefficients, lift amplitudes, link
constants, contact parameters) becomes an array, so that one evaluation of the generalised
internal force

    f(q, q', v) = -K_rest q - C q' + R_g^T [F(gap0 + R_g q, v) - F0]
                  - P^T [D(gap, v) - D0] + R_s^T F_n + (T_s - 1 d)^T F_t

is a fixed number of NumPy operations for any number of elements and instants (rows of q),
with no Python loop per element or per instant. R_g are the gap elements' rows, P the drag
projection (each array's drag along -x on its module's surge freedom, less the drive's
share s_i of the total), R_s and T_s the skids' vertical and longitudinal rows and d the
drive's generalised force per newton. The laws, exactly those of the per-element evaluation
they replace (a test compares the two on random states):

* **tabulated cushions**: all pads' cubic splines in log(gap) in one piecewise polynomial,
  pad p's knots shifted by ``p * SHIFT`` so one ``searchsorted`` finds every cushion's
  interval; F = sum_m c_m (x - x_i)^(3-m), x = ln max(gap, CLAMP_GAP), and
  dF/dgap = (dF/dx) / gap (zero where the gap is clamped);
* **untabulated cushions** (``tabulated=False``): the pad law itself, one vectorised call per
  pad type, dF/dgap = -k from the law's own stiffness;
* **EDS arrays** (7-DOF): F = F_inf e^(-2 k y) v^2 / (v^2 + v_t^2), D = F_inf e^(-2 k y)
  v v_t / (v^2 + v_t^2) for all arrays at once (:func:`podsim.forces.inductrack.evaluate`
  written over arrays of F_inf, k and v_t), dF/dy = -2 k F, dD/dy = -2 k D;
* **magnet chains** (3-DOF): the array's balance on its link in closed form
  (:func:`podsim.forces.inductrack.link_balance`, the Lambert W root of what
  :func:`podsim.assembly.statics.array_static` brackets), with its series slope
  dF/d(delta) = -k_l omega / (1 + omega); a root at or below the statics' 0.1 um floor is a
  touchdown of that array;
* **skids**: F_n = max(k d^n (1 + alpha d'), 0), d = max(-g, 0), F_t = -mu F_n tanh(w/v_reg)
  (:mod:`podsim.forces.contact`) for all skids at once, with
  dF_n/dg = -n k d^(n-1) (1 + alpha d'), dF_n/dg' = -k d^n alpha (both zero out of contact
  or where the force is clipped at zero), dF_t = -mu tanh(w/v_reg) dF_n
  - mu F_n sech^2(w/v_reg) dw / v_reg.

**Jacobian** (:meth:`GapForces.jacobian`): df/dq = -K_rest + R_g^T diag(dF/dgap gain) R_g
+ drag and contact terms; df/dq' = -C + contact terms; the state Jacobian of x = [q, q'] is
[[0, I], [M^-1 df/dq, M^-1 df/dq']]. It is exact for these laws wherever they are smooth:
at the clamp, at first contact and where F_n is clipped it takes the one-sided value of the
side the state is on (a test checks it against central differences at the trim and at
strained states, in contact included). The speed v(t) is a function of time only, so it
has no column. The cushion and EDS damping stay the linear view's (in C), as in the model.
"""

from __future__ import annotations

from bisect import bisect_left
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from podsim.core.errors import SolverError
from podsim.forces import inductrack

if TYPE_CHECKING:
    from podsim.models.nonlinear import NonlinearModel

#: Separation of the pads' log-gap knot ranges in the joined spline (ln gap spans ~[-16, 0]).
SHIFT = 100.0
#: Force laws are evaluated at no smaller gap than this [m] (``nonlinear.CLAMP_GAP``).
CLAMP = 1e-7
#: The statics' floor: a magnet chain whose balance gap is at or below this touches the track.
CHAIN_FLOOR = 1e-7


class Touchdown(SolverError):
    """A 3-DOF magnet chain's array would touch the track: its link balance has no root."""

    def __init__(self, element: str) -> None:
        super().__init__(f"magnet array '{element}' touches the track")
        self.element = element


@dataclass(frozen=True)
class _Tables:
    pos: np.ndarray  # position of each tabulated cushion among the gap elements
    rows: np.ndarray  # their rows (cushions, n)
    rows_t: np.ndarray  # rows.T, contiguous
    gap0: np.ndarray
    shift: np.ndarray  # p * SHIFT of the cushion's pad
    last: np.ndarray  # index of the pad's last interval in the joined spline
    top: np.ndarray  # largest tabulated gap of the pad [m]
    pad: list[str]  # pad name of each cushion (for the error message)
    knots: np.ndarray  # joined, shifted log-gap knots
    raw_knots: np.ndarray  # the same knots unshifted
    coef: np.ndarray  # (4, intervals) power coefficients, highest first


@dataclass(frozen=True)
class _Laws:
    groups: list[tuple[np.ndarray, np.ndarray, Any, float, np.ndarray]]  # pos, rows, law, p_s,
    ambient: Any  # gap0


@dataclass(frozen=True)
class _Arrays:
    pos: np.ndarray
    rows: np.ndarray
    rows_t: np.ndarray
    gap0: np.ndarray
    f_inf: np.ndarray
    minus_two_k: np.ndarray
    vt: np.ndarray
    vt2: np.ndarray


@dataclass(frozen=True)
class _Chains:
    pos: np.ndarray
    rows: np.ndarray
    rows_t: np.ndarray
    free0: np.ndarray  # ref_gap + dz0: the unloaded link's gap at q = 0
    load: np.ndarray  # m g0
    k_link: np.ndarray
    f_inf: np.ndarray
    wavenumber: np.ndarray
    vt2: np.ndarray
    names: list[str]


@dataclass(frozen=True)
class _Skids:
    rows: np.ndarray  # R_s (skids, n)
    surge: np.ndarray  # T_s (skids, n)
    friction_rows: np.ndarray  # T_s - d (the drive takes the friction up), (skids, n)
    clearance: np.ndarray
    stiffness: np.ndarray
    exponent: np.ndarray
    alpha: np.ndarray
    mu: np.ndarray
    v_reg: np.ndarray


@dataclass(frozen=True)
class GapForces:
    """The vectorised force laws of one nonlinear model (see the module docstring)."""

    k_rest: np.ndarray
    damping: np.ndarray
    gap_cols: np.ndarray  # the gap elements (sorted, = model.gap_index)
    base: np.ndarray  # -R_g^T F0 + P^T D0: the trim forces' part of f
    drag_map: np.ndarray  # P: (arrays, n)
    tables: _Tables | None
    laws: _Laws | None
    arrays: _Arrays | None
    chains: _Chains | None
    skids: _Skids | None
    #: The arrays' and chains' speed when it is held (``speed="fixed"``); None: v(t).
    eds_speed: float | None = None
    #: The EDS arrays' trim damping c0 when their damping follows gap and speed
    #: (``eds_damping="speed"``); None: it stays c0, in C.
    eds_c0: np.ndarray | None = None

    # -- the laws ----------------------------------------------------------------------------
    def _groups(self, q: np.ndarray, v: np.ndarray, slope: bool) -> list[tuple[Any, ...]]:
        """Per group of laws (joined tables, each untabulated pad type, the EDS arrays, the
        chains): (positions in gap order, rows R, F, dF/d(delta) or None, D, dD/d(delta))."""
        out: list[tuple[Any, ...]] = []
        tb = self.tables
        if tb is not None:
            raw = q @ tb.rows_t + tb.gap0
            gaps = np.maximum(raw, CLAMP)
            if (gaps > tb.top).any():
                j = int(np.argmax((gaps - tb.top).max(axis=0)))
                raise SolverError(f"a cushion of pad '{tb.pad[j]}' opens to {gaps.max():.4g} m, "
                                  f"beyond the tabulated {tb.top[j]:.4g} m: the pod lifts off")
            x = np.log(gaps)
            # gap >= CLAMP puts x at or above the pad's first knot; cap the last interval
            i = np.minimum(np.searchsorted(tb.knots, x + tb.shift, side="right") - 1, tb.last)
            dx = x - tb.raw_knots[i]
            c = tb.coef[:, i]
            force = ((c[0] * dx + c[1]) * dx + c[2]) * dx + c[3]
            dfd = np.where(raw > CLAMP, ((3.0 * c[0] * dx + 2.0 * c[1]) * dx + c[2]) / gaps,
                           0.0) if slope else None
            out.append((tb.pos, tb.rows, force, dfd, None, None))
        if self.laws is not None:
            for pos, rows, law, ps, gap0 in self.laws.groups:
                raw = q @ rows.T + gap0
                gaps = np.maximum(raw, CLAMP)
                state = law.evaluate(ps, gaps.ravel(), self.laws.ambient)
                force = np.asarray(state.lift, dtype=float).reshape(gaps.shape)
                dfd = np.where(raw > CLAMP, -np.asarray(state.stiffness, dtype=float)
                               .reshape(gaps.shape), 0.0) if slope else None
                out.append((pos, rows, force, dfd, None, None))
        ar = self.arrays
        if self.eds_speed is not None:  # the arrays and chains at the held speed
            v = np.full(q.shape[0], self.eds_speed)
        if ar is not None:
            raw = q @ ar.rows_t + ar.gap0
            a = ar.f_inf * np.exp(ar.minus_two_k * np.maximum(raw, CLAMP))
            vv = v[:, None]
            v2 = vv * vv
            den = v2 + ar.vt2
            lift = a * (v2 / den)
            drag = a * (vv * ar.vt / den)
            if slope:
                live = raw > CLAMP
                out.append((ar.pos, ar.rows, lift, np.where(live, ar.minus_two_k * lift, 0.0),
                            drag, np.where(live, ar.minus_two_k * drag, 0.0)))
            else:
                out.append((ar.pos, ar.rows, lift, None, drag, None))
        ch = self.chains
        if ch is not None:
            v2 = (v * v)[:, None]
            lift0 = ch.f_inf * (v2 / (v2 + ch.vt2))
            gap, lift, dfd = inductrack.link_balance(lift0, ch.wavenumber, ch.k_link, ch.load,
                                                     q @ ch.rows_t + ch.free0)
            if (gap <= CHAIN_FLOOR).any():
                raise Touchdown(ch.names[int(np.argmin(gap.min(axis=0)))])
            out.append((ch.pos, ch.rows, lift, dfd, None, None))
        return out

    def gap_forces(self, q: np.ndarray, v: np.ndarray, slope: bool = False
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(F per gap element, in ``gap_cols`` order [N]; D per EDS array [N]; dF/d(delta) per
        gap element; dD/d(delta) per array) at displacements ``q`` (instants, n) and speeds
        ``v`` (instants,); the slopes only when ``slope`` (else empty)."""
        nt = q.shape[0]
        ng = self.gap_cols.size
        force = np.empty((nt, ng))
        dfd = np.zeros((nt, ng)) if slope else np.empty((0, 0))
        drag = ddd = np.zeros((nt, 0))
        for pos, _, f, df, d, dd in self._groups(q, v, slope):
            force[:, pos] = f
            if slope:
                dfd[:, pos] = df
            if d is not None:
                drag, ddd = d, (dd if slope else ddd)
        return force, drag, dfd, ddd

    def contact(self, q: np.ndarray, qd: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, ...]:
        """(F_n, F_t, gap, sliding speed) of every skid (columns) at (q, q', v)."""
        sk = self.skids
        nt = q.shape[0]
        if sk is None:
            empty = np.zeros((nt, 0))
            return empty, empty, empty, empty
        gap = sk.clearance + q @ sk.rows.T
        rate = qd @ sk.rows.T
        slip = v[:, None] + qd @ sk.surge.T
        d = np.maximum(-gap, 0.0)
        normal = np.maximum(sk.stiffness * d**sk.exponent * (1.0 + sk.alpha * -rate), 0.0)
        friction = -sk.mu * normal * np.tanh(slip / sk.v_reg)
        return normal, friction, gap, slip

    # -- the generalised force and its Jacobian ----------------------------------------------
    def internal_force(self, q: np.ndarray, qd: np.ndarray, v: np.ndarray) -> np.ndarray:
        """f(q, q', v) for rows of instants (see the module docstring)."""
        f = self.base - q @ self.k_rest - qd @ self.damping
        for _, rows, force, _, drag, _ in self._groups(q, v, False):
            f += force @ rows
            if drag is not None:
                f -= drag @ self.drag_map
        if self.skids is not None:
            normal, friction, _, _ = self.contact(q, qd, v)
            f += normal @ self.skids.rows + friction @ self.skids.friction_rows
        if self.eds_c0 is not None:
            f += self._array_damping(q, qd, v)[0]
        return f

    def _array_damping(self, q: np.ndarray, qd: np.ndarray, v: np.ndarray
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(R_a^T [-(c(gap, v) - c0) delta'] per instant, c(gap, v) - c0, dc/dgap) of the EDS
        arrays whose damping follows their gap and speed: c = F_inf e^(-2 k y) v_t
        (v_t^2 - v^2) / (v^2 + v_t^2)^2 (:func:`podsim.forces.inductrack.evaluate`),
        dc/dy = -2 k c (zero where the gap is clamped)."""
        ar = self.arrays
        assert ar is not None and self.eds_c0 is not None
        if self.eds_speed is not None:
            v = np.full(q.shape[0], self.eds_speed)
        raw = q @ ar.rows_t + ar.gap0
        a = ar.f_inf * np.exp(ar.minus_two_k * np.maximum(raw, CLAMP))
        v2 = (v * v)[:, None]
        den = v2 + ar.vt2
        c = a * (ar.vt * (ar.vt2 - v2) / (den * den))
        dc = c - self.eds_c0
        slope = np.where(raw > CLAMP, ar.minus_two_k * c, 0.0)
        return -(dc * (qd @ ar.rows_t)) @ ar.rows, dc, slope

    def jacobian(self, q: np.ndarray, qd: np.ndarray, v: float) -> tuple[np.ndarray, np.ndarray]:
        """(df/dq, df/dq') [SI] at one state (q, q' 1-D) and speed ``v`` (see the module
        docstring)."""
        dq = -self.k_rest.copy()
        dv = -self.damping.copy()
        for _, rows, _, dfd, _, ddd in self._groups(q[None], np.array([v]), True):
            dq += rows.T @ (dfd[0][:, None] * rows)
            if ddd is not None:
                dq -= self.drag_map.T @ (ddd[0][:, None] * rows)
        sk = self.skids
        if sk is not None:
            gap = sk.clearance + q @ sk.rows.T
            rate = qd @ sk.rows.T
            slip = v + qd @ sk.surge.T
            d = np.maximum(-gap, 0.0)
            spring = sk.stiffness * d**sk.exponent
            normal = spring * (1.0 + sk.alpha * -rate)
            on = (d > 0.0) & (normal > 0.0)
            dn_dg = np.where(on, -sk.exponent * sk.stiffness
                             * np.where(on, d, 1.0) ** (sk.exponent - 1.0)
                             * (1.0 + sk.alpha * -rate), 0.0)
            dn_dr = np.where(on, -spring * sk.alpha, 0.0)
            th = np.tanh(slip / sk.v_reg)
            normal = np.maximum(normal, 0.0)
            # friction: -mu tanh dF_n, plus -mu F_n sech^2 / v_reg along the sliding row
            dq += (sk.rows.T * dn_dg) @ sk.rows + (sk.friction_rows.T * (-sk.mu * th * dn_dg)) \
                @ sk.rows
            dv += (sk.rows.T * dn_dr) @ sk.rows \
                + (sk.friction_rows.T * (-sk.mu * th * dn_dr)) @ sk.rows \
                + (sk.friction_rows.T * (-sk.mu * normal * (1.0 - th**2) / sk.v_reg)) @ sk.surge
        if self.eds_c0 is not None:
            ar = self.arrays
            assert ar is not None
            _, dc, slope = self._array_damping(q[None], qd[None], np.array([v]))
            rate = qd @ ar.rows_t
            dq += ar.rows_t @ ((-slope[0] * rate)[:, None] * ar.rows)
            dv += ar.rows_t @ (-dc[0][:, None] * ar.rows)
        return dq, dv


#: (positions among the gap elements, rows, rows transposed) of some element indices
_Picker = Callable[[list[int]], tuple[np.ndarray, np.ndarray, np.ndarray]]


def build_forces(model: NonlinearModel, tables: dict[str, Any], f0: np.ndarray | None = None,
                 d0: np.ndarray | None = None) -> GapForces:
    """The :class:`GapForces` of ``model`` from its parts (its ``_tables`` splines when
    tabulated).

    Parameters
    ----------
    model : NonlinearModel
        Its linear view, gap elements, arrays, chains, drag rows and skids.
    tables : dict
        Pad name -> (cubic spline of the lift in log gap, largest tabulated gap [m]); pads
        without one use their law.
    f0, d0 : ndarray, optional
        The gap elements' forces (``gap_index`` order) and the arrays' drags at the trim
        [N]; default zero (for the evaluation that finds them).

    Returns
    -------
    GapForces
    """
    lin = model.linear
    rows = lin.rows
    where = {i: k for k, i in enumerate(model.gap_index)}

    def gap0(cols: list[int]) -> np.ndarray:
        return np.array([float(lin.elements[i].gap or 0.0) for i in cols])

    def picked(cols: list[int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        r = rows[cols]
        return np.array([where[i] for i in cols], dtype=int), r, np.ascontiguousarray(r.T)

    table_cols: list[int] = []
    shift, last, top, pad_of, knots, raw, coef = [], [], [], [], [], [], []
    groups = []
    offset = 0
    for p, (pad, idx) in enumerate(model._cushions.items()):
        cols = [i for i, _ in idx]
        c0 = idx[0][1]
        if pad in tables:
            spline, t = tables[pad]
            x = np.asarray(spline.x, dtype=float)
            knots.append(x + p * SHIFT)
            raw.append(x)
            # one column per knot: the pad's intervals, then a never-selected one (the step
            # to the next pad's knots), so interval and knot indices coincide
            coef += [np.asarray(spline.c, dtype=float), np.full((4, 1), np.nan)]
            table_cols += cols
            shift += [p * SHIFT] * len(cols)
            last += [offset + x.size - 2] * len(cols)
            top += [t] * len(cols)
            pad_of += [pad] * len(cols)
            offset += x.size
        else:
            pos, r, _ = picked(cols)
            groups.append((pos, r, c0.model, c0.supply_pressure, gap0(cols)))
    tb = None
    if table_cols:
        tb = _Tables(*picked(table_cols), gap0(table_cols), np.array(shift), np.array(last),
                     np.array(top), pad_of, np.concatenate(knots), np.concatenate(raw),
                     np.concatenate(coef, axis=1))
    laws = _Laws(groups, model._ambient) if groups else None
    drag_map = _drag_map(model)
    f0 = np.zeros(len(model.gap_index)) if f0 is None else f0
    d0 = np.zeros(len(model._arrays)) if d0 is None else d0
    base = -f0 @ rows[model.gap_index] + d0 @ drag_map
    arrays = _arrays(model, picked, gap0)
    held = model.trim_speed if model.speed_mode == "fixed" else None
    trim_c = np.array([lin.elements[i].damping for i, _, _ in model._arrays]) \
        if model.eds_damping == "speed" and arrays is not None else None
    return GapForces(model.K_rest, lin.C, np.array(model.gap_index, dtype=int), base,
                     drag_map, tb, laws, arrays, _chains(model, picked), _skid_arrays(model),
                     held, trim_c)


def _drag_map(model: NonlinearModel) -> np.ndarray:
    """P: each array's drag along -x on its module's surge row, less the drive's share s_i
    of the total on every row (the module docstring of the model)."""
    drag_map = np.zeros((len(model._arrays), model.linear.size))
    for k, (row, _) in enumerate(model._drag_rows):
        if row is not None:
            drag_map[k, row] += 1.0
            drag_map[:, row] -= model._drag_share[k]
    return drag_map


def _arrays(model: NonlinearModel, picked: _Picker, gap0: Callable[[list[int]], np.ndarray]
            ) -> _Arrays | None:
    if not model._arrays:
        return None
    cols = [i for i, _, _ in model._arrays]
    els = [el for _, el, _ in model._arrays]
    vt = np.array([inductrack.transition_speed(el.array, el.circuit) for el in els])
    return _Arrays(*picked(cols), gap0(cols),
                   np.array([inductrack.amplitude(el.array, el.circuit, el.length)
                             for el in els]),
                   np.array([-2.0 * el.array.wavenumber for el in els]), vt, vt**2)


def _chains(model: NonlinearModel, picked: _Picker) -> _Chains | None:
    from podsim.core.constants import G0

    if not model._chains:
        return None
    els = [el for _, el, _ in model._chains]
    vt = np.array([inductrack.transition_speed(el.array, el.circuit) for el in els])
    return _Chains(*picked([i for i, _, _ in model._chains]),
                   np.array([el.ref_gap + dz0 for _, el, dz0 in model._chains]),
                   np.array([el.mass * G0 for el in els]),
                   np.array([el.link_stiffness for el in els]),
                   np.array([inductrack.amplitude(el.array, el.circuit, el.length)
                             for el in els]),
                   np.array([el.array.wavenumber for el in els]), vt**2,
                   [el.name for el in els])


def _skid_arrays(model: NonlinearModel) -> _Skids | None:
    if not model.skids:
        return None
    rows = np.array([s.row for s in model.skids])
    surge = np.array([s.surge_row for s in model.skids])
    unit = model._drive_unit
    friction_rows = surge - unit if unit is not None else surge.copy()
    laws = [s.law for s in model.skids]
    return _Skids(rows, surge, friction_rows, np.array([s.clearance for s in model.skids]),
                  np.array([w.stiffness for w in laws]), np.array([w.exponent for w in laws]),
                  np.array([w.damping_factor for w in laws]), np.array([w.friction for w in laws]),
                  np.array([w.slip_speed for w in laws]))


@dataclass(frozen=True)
class SpeedCurve:
    """Delta v(t) of a profile as scalar piecewise quadratics: per straight piece of a(t) from
    t_k (length h, a(t_k+) = a0, slope j), Delta v = v_k + a0 tau + j tau^2 / 2, tau =
    min(t - t_k, h), the formula of :meth:`podsim.analysis.maneuvers.Profile.speed` term for
    term, so the two agree to the last bit; after the last knot the final speed."""

    starts: list[float]
    length: list[float]
    base: list[float]
    accel: list[float]
    jerk: list[float]
    end: float
    final: float

    @classmethod
    def of(cls, profile: Any) -> SpeedCurve:
        """The curve of ``profile`` (its ``times``, ``before`` and ``after``)."""
        times = [float(t) for t in profile.times]
        starts, length, base, accel, jerk = [], [], [], [], []
        v_k = 0.0
        for k in range(len(times) - 1):
            h = times[k + 1] - times[k]
            if h <= 0.0:
                continue
            a0 = float(profile.after[k])
            j = (float(profile.before[k + 1]) - a0) / h
            starts.append(times[k])
            length.append(h)
            base.append(v_k)
            accel.append(a0)
            jerk.append(j)
            v_k += a0 * h + 0.5 * j * h**2
        return cls(starts, length, base, accel, jerk, times[-1] if times else 0.0, v_k)

    def __call__(self, t: float) -> float:
        if t > self.end:
            return self.final
        k = bisect_left(self.starts, t) - 1  # the last piece with t_k < t
        if k < 0:
            return 0.0
        tau = min(t - self.starts[k], self.length[k])
        return self.base[k] + self.accel[k] * tau + 0.5 * self.jerk[k] * tau**2


@dataclass(frozen=True)
class StateRates:
    """x' = f(x, a, v) of one state x = [q, q', y] and its Jacobian, every map premultiplied
    by M^-1 (the time solver's inner loop; :class:`podsim.models.nonlinear.NonlinearSystem`).

    With the forces of :class:`GapForces` (tabulated cushions and EDS arrays) and the plenum
    pressure states y (:mod:`podsim.models.pressures`)::

        q'' = c + A_q q + A_v q' + A_y y + W [F_t(g_t), F_a(g_a, v), D_a(g_a, v)] + M^-1 b a
        g = g0 + R q,   W = M^-1 [R_t^T, R_a^T, -P^T]

    with the forces as changes from their trim values (the trim is a rest point to the last
    bit), c = M^-1 R_p^T (F_p(y = 0) - F_p0) the pressures' trim residual, A_q = -M^-1 K_rest,
    A_v = -M^-1 C, A_y = M^-1 R_p^T dF_p/dy (the lift is linear in the pressures); one matrix
    [A | W | c | M^-1 b] times [x, F - F0, 1, a] gives q''. The tabulated cushions' knots
    are uniform in log gap (:func:`podsim.models.nonlinear._table` tabulates on a geometric
    grid), so a cushion's interval is ``floor((ln g - x_0) / h)``, no search (off a uniform
    grid a search finds it). The same laws as :meth:`GapForces.internal_force` (a test
    compares the two on random states); models with untabulated laws, magnet chains or skids
    use :class:`GapForces` itself (:meth:`of` returns None).
    """

    n: int
    size: int
    matrix: np.ndarray  # [A_q, A_v, A_y | W | c | M^-1 b] (n, size + k_t + 2 k_a + 2)
    gap_rows: np.ndarray  # R: tabulated cushions, arrays, pressurised cushions (gain in)
    gap0: np.ndarray
    counts: tuple[int, int]  # k_t, k_a
    slope_map: np.ndarray  # W (n, k_t + 2 k_a)
    slope_rows: np.ndarray  # [R_t; R_a; R_a]: the rows of each entry of W
    trim: np.ndarray  # [F_t, F_a, D_a] at the trim
    tables: _Tables | None
    lookup: tuple[Any, ...]  # (x_0, 1 / h, first interval) per cushion, or () to search
    coef: np.ndarray  # the joined spline's coefficients, (intervals, 4), highest first
    top: float  # the smallest tabulated gap limit [m] (a quick check before the exact one)
    arrays: _Arrays | None
    vt: float | None  # the arrays' common transition speed (None: they differ)
    eds_speed: float | None
    eds_c0: np.ndarray | None
    damping_map: np.ndarray  # M^-1 R_a^T (n, k_a)
    pressures: Any  # PressureRates or None

    @classmethod
    def of(cls, forces: GapForces, m_inv: np.ndarray, b: np.ndarray, size: int,
           f0: np.ndarray, d0: np.ndarray, pressures: Any = None,
           pressure_rows: np.ndarray | None = None, pressure_gap0: np.ndarray | None = None,
           lift_rows: np.ndarray | None = None, lift_offset: np.ndarray | None = None,
           lift_y: np.ndarray | None = None) -> StateRates | None:
        """The rates of ``forces`` (mechanical part) with M^-1 ``m_inv`` and drive ``b``, the
        gap elements' trim forces ``f0`` (gap order) and the arrays' trim drags ``d0``; with
        pressure states, their :class:`~podsim.models.pressures.PressureRates`, the gap rows
        (gain included) and trim gaps of their cushions, the rows their lift acts on, their
        lift at y = 0 less their trim force and dF/dy. None when the forces hold laws this
        kernel does not (see the class docstring)."""
        if forces.laws is not None or forces.chains is not None or forces.skids is not None:
            return None
        n = m_inv.shape[0]
        tb, ar = forces.tables, forces.arrays
        rows_t = tb.rows if tb is not None else np.zeros((0, n))
        rows_a = ar.rows if ar is not None else np.zeros((0, n))
        drag = forces.drag_map if ar is not None else np.zeros((0, n))
        force_map = m_inv @ np.vstack([rows_t, rows_a, -drag]).T
        linear = np.zeros((n, size))
        linear[:, :n] = -m_inv @ forces.k_rest
        linear[:, n:2 * n] = -m_inv @ forces.damping
        # The forces enter as changes from the trim, so that the trim is a rest point to the
        # last bit: base = -R^T F0 + P^T D0 is the trim forces' part, left out with them.
        const = np.zeros(n)
        p_rows = np.zeros((0, n)) if pressure_rows is None else pressure_rows
        p_gap0 = np.zeros(0) if pressure_gap0 is None else pressure_gap0
        if pressures is not None:
            assert lift_rows is not None and lift_offset is not None and lift_y is not None
            const = m_inv @ (lift_offset @ lift_rows)
            linear[:, 2 * n:] = m_inv @ lift_rows.T @ lift_y
        trim = np.concatenate([f0[tb.pos] if tb is not None else [],
                               f0[ar.pos] if ar is not None else [],
                               d0 if ar is not None else []])
        gap0 = np.concatenate([tb.gap0 if tb is not None else [],
                               ar.gap0 if ar is not None else [], p_gap0])
        vts = ar.vt if ar is not None else np.zeros(0)
        common = float(vts[0]) if vts.size and np.all(vts == vts[0]) else None
        return cls(n, size, np.hstack([linear, force_map, const[:, None], (m_inv @ b)[:, None]]),
                   np.vstack([rows_t, rows_a, p_rows]), gap0,
                   (rows_t.shape[0], rows_a.shape[0]), force_map,
                   np.vstack([rows_t, rows_a, rows_a]), trim, tb,
                   _lookup(tb) if tb is not None else (),
                   np.ascontiguousarray(tb.coef.T) if tb is not None else np.zeros((0, 4)),
                   float(tb.top.min()) if tb is not None else np.inf, ar, common,
                   forces.eds_speed, forces.eds_c0, m_inv @ rows_a.T, pressures)

    def _table(self, g: np.ndarray, slope: bool) -> tuple[np.ndarray, np.ndarray | None]:
        """The tabulated cushions' lift at gaps ``g`` and, when ``slope``, dF/dgap."""
        tb = self.tables
        assert tb is not None
        if g.max() > self.top and (g > tb.top).any():
            j = int(np.argmax(g - tb.top))
            raise SolverError(f"a cushion of pad '{tb.pad[j]}' opens to {g.max():.4g} m, "
                              f"beyond the tabulated {tb.top[j]:.4g} m: the pod lifts off")
        gc = np.maximum(g, CLAMP)
        x = np.log(gc)
        if self.lookup:
            start, inv, first = self.lookup
            i = ((x - start) * inv).astype(np.intp)
            i = np.minimum(i + first if first is not None else i, tb.last)
        else:
            i = np.minimum(np.searchsorted(tb.knots, x + tb.shift, side="right") - 1, tb.last)
        dx = x - tb.raw_knots[i]
        c = self.coef[i]
        c0, c1, c2 = c[:, 0], c[:, 1], c[:, 2]
        force = ((c0 * dx + c1) * dx + c2) * dx + c[:, 3]
        if not slope:
            return force, None
        return force, np.where(g > CLAMP, ((3.0 * c0 * dx + 2.0 * c1) * dx + c2) / gc, 0.0)

    def _speed_factors(self, v: float) -> tuple[Any, Any, Any]:
        """(v^2, v v_t, 1) / (v^2 + v_t^2) of the arrays at the speed they see (floats when
        their transition speeds agree)."""
        ar = self.arrays
        assert ar is not None
        s = v if self.eds_speed is None else self.eds_speed
        if self.vt is not None:
            one = s * s + self.vt * self.vt
            return s * s / one, s * self.vt / one, 1.0 / one
        den = s * s + ar.vt2
        return s * s / den, s * ar.vt / den, 1.0 / den

    def _damping_change(self, amp: np.ndarray, v: float) -> np.ndarray:
        """c(gap, v) - c0 of the arrays whose damping follows gap and speed:
        F_inf e^(-2 k y) v_t (v_t^2 - v^2) / (v^2 + v_t^2)^2."""
        ar = self.arrays
        assert ar is not None and self.eds_c0 is not None
        s = v if self.eds_speed is None else self.eds_speed
        _, _, inv = self._speed_factors(v)
        return np.asarray(amp * (ar.vt * (ar.vt2 - s * s) * inv * inv) - self.eds_c0)

    def __call__(self, x: np.ndarray, a: float, v: float) -> np.ndarray:
        """x' at state ``x``, input acceleration ``a`` [m/s^2] and speed ``v`` [m/s]."""
        return self.rates(x, a, v)[0]

    def rates(self, x: np.ndarray, a: float, v: float) -> tuple[np.ndarray, float]:
        """(x', the smallest gap of every gap element [m]) at ``x``, ``a`` and ``v``."""
        n = self.n
        qd = x[n:2 * n]
        gap = self.gap0 + self.gap_rows @ x[:n]
        kt, ka = self.counts
        parts = []
        if kt:
            parts.append(self._table(gap[:kt], False)[0])
        if ka:
            ar = self.arrays
            assert ar is not None
            amp = ar.f_inf * np.exp(ar.minus_two_k * np.maximum(gap[kt:kt + ka], CLAMP))
            lift, drag, _ = self._speed_factors(v)
            parts += [amp * lift, amp * drag]
        forces = (np.concatenate(parts) if len(parts) > 1 else parts[0] if parts
                  else np.zeros(0)) - self.trim
        acc = self.matrix @ np.concatenate((x, forces, (1.0, a)))
        if self.eds_c0 is not None:
            assert self.arrays is not None
            acc -= self.damping_map @ (self._damping_change(amp, v) * (self.arrays.rows @ qd))
        if self.pressures is None:
            return np.concatenate([qd, acc]), float(gap.min())
        rates = self.pressures(x[2 * n:], gap[kt + ka:], self.gap_rows[kt + ka:] @ qd)
        return np.concatenate([qd, acc, rates]), float(gap.min())

    def mechanical_jacobian(self, x: np.ndarray, v: float) -> tuple[np.ndarray, np.ndarray]:
        """(d q''/d q, d q''/d q') at state ``x`` and speed ``v`` (:meth:`GapForces.jacobian`
        times M^-1)."""
        n = self.n
        q, qd = x[:n], x[n:2 * n]
        gap = self.gap0 + self.gap_rows @ q
        kt, ka = self.counts
        slopes = []
        if kt:
            slope = self._table(gap[:kt], True)[1]
            assert slope is not None
            slopes.append(slope)
        amp = None
        if ka:
            ar = self.arrays
            assert ar is not None
            ga = gap[kt:kt + ka]
            amp = ar.f_inf * np.exp(ar.minus_two_k * np.maximum(ga, CLAMP))
            lift, drag, _ = self._speed_factors(v)
            live = np.where(ga > CLAMP, ar.minus_two_k * amp, 0.0)
            slopes += [live * lift, live * drag]
        dq = self.matrix[:, :n] + (self.slope_map * np.concatenate(slopes)) @ self.slope_rows \
            if slopes else self.matrix[:, :n].copy()
        dv = self.matrix[:, n:2 * n].copy()
        if self.eds_c0 is not None:
            ar = self.arrays
            assert ar is not None and amp is not None
            dc = self._damping_change(amp, v)
            slope_c = np.where(gap[kt:kt + ka] > CLAMP, ar.minus_two_k * (dc + self.eds_c0),
                               0.0)
            dq += (self.damping_map * (-slope_c * (ar.rows @ qd))) @ ar.rows
            dv -= (self.damping_map * dc) @ ar.rows
        return dq, dv


def _lookup(tb: _Tables) -> tuple[Any, ...]:
    """(x_0, 1 / h, index of the first interval or None when all are 0) per tabulated cushion,
    when every pad's knots are uniform to 1e-9 of h; () otherwise (the intervals are then
    searched)."""
    starts, inv, first = [], [], []
    offset = 0
    pads: dict[str, tuple[float, float, int]] = {}
    for k, pad in enumerate(tb.pad):
        if pad not in pads:
            last = int(tb.last[k])
            x = tb.raw_knots[offset:last + 2]
            h = np.diff(x)
            if np.abs(h - h.mean()).max() > 1e-9 * h.mean():
                return ()
            pads[pad] = (float(x[0]), 1.0 / float(h.mean()), offset)
            offset = last + 2
        x0, ih, off = pads[pad]
        starts.append(x0)
        inv.append(ih)
        first.append(off)
    one = len(pads) == 1
    return (starts[0] if one else np.array(starts), inv[0] if one else np.array(inv),
            None if not any(first) else np.array(first, dtype=np.intp))
