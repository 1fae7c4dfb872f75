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

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from podsim.core.errors import SolverError
from podsim.forces import inductrack

if TYPE_CHECKING:
    from podsim.models.nonlinear import NonlinearModel

#: Separation of the pads' log-gap knot ranges in the joined spline (ln gap spans ~[-16, 0]).
SHIFT = 100.0
#: The statics' floor: a magnet chain whose balance gap is at or below this touches the track.
CHAIN_FLOOR = 1e-7


class Touchdown(SolverError):
    """A 3-DOF magnet chain's array would touch the track: its link balance has no root."""

    def __init__(self, element: str) -> None:
        super().__init__(f"magnet array '{element}' touches the track")
        self.element = element


@dataclass(frozen=True)
class _Tables:
    cols: np.ndarray  # element index of each tabulated cushion
    gap0: np.ndarray
    shift: np.ndarray  # p * SHIFT of the cushion's pad
    first: np.ndarray  # index of the pad's first interval in the joined spline
    last: np.ndarray  # ... and of its last
    top: np.ndarray  # largest tabulated gap of the pad [m]
    pad: list[str]  # pad name of each cushion (for the error message)
    knots: np.ndarray  # joined, shifted log-gap knots
    coef: np.ndarray  # (4, intervals) power coefficients, highest first


@dataclass(frozen=True)
class _Laws:
    groups: list[tuple[str, Any, float, np.ndarray, np.ndarray]]  # pad, law, p_s, cols, gap0
    ambient: Any


@dataclass(frozen=True)
class _Arrays:
    cols: np.ndarray
    gap0: np.ndarray
    f_inf: np.ndarray
    two_k: np.ndarray
    vt: np.ndarray
    drag_map: np.ndarray  # P: (arrays, n)


@dataclass(frozen=True)
class _Chains:
    cols: np.ndarray
    free0: np.ndarray  # ref_gap + dz0: the unloaded link's gap at q = 0
    load: np.ndarray  # m g0
    k_link: np.ndarray
    f_inf: np.ndarray
    wavenumber: np.ndarray
    vt: np.ndarray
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

    n: int
    k_rest: np.ndarray
    damping: np.ndarray
    rows: np.ndarray  # all elements' rows (elements, n)
    gap_cols: np.ndarray  # the gap elements (sorted, = model.gap_index)
    gap_rows: np.ndarray  # R_g
    f0: np.ndarray  # F at the trim per gap element (gap_cols order)
    d0: np.ndarray  # D at the trim per array
    tables: _Tables | None
    laws: _Laws | None
    arrays: _Arrays
    chains: _Chains
    skids: _Skids | None

    # -- the laws ----------------------------------------------------------------------------
    def _cushions(self, delta: np.ndarray, slope: bool) -> tuple[list[np.ndarray], ...]:
        cols, forces, slopes = [], [], []
        tb = self.tables
        if tb is not None and tb.cols.size:
            raw = tb.gap0 + delta[:, tb.cols]
            gaps = np.maximum(raw, CLAMP)
            if np.any(gaps > tb.top):
                j = int(np.argmax((gaps - tb.top).max(axis=0)))
                raise SolverError(f"a cushion of pad '{tb.pad[j]}' opens to {gaps.max():.4g} m, "
                                  f"beyond the tabulated {tb.top[j]:.4g} m: the pod lifts off")
            x = np.log(gaps)
            i = np.clip(np.searchsorted(tb.knots, x + tb.shift, side="right") - 1,
                        tb.first, tb.last)
            dx = x + tb.shift - tb.knots[i]
            c = tb.coef[:, i]
            forces.append(((c[0] * dx + c[1]) * dx + c[2]) * dx + c[3])
            if slope:
                dfdx = (3.0 * c[0] * dx + 2.0 * c[1]) * dx + c[2]
                slopes.append(np.where(raw > CLAMP, dfdx / gaps, 0.0))
            cols.append(tb.cols)
        if self.laws is not None:
            for _pad, law, ps, gcols, gap0 in self.laws.groups:
                raw = gap0 + delta[:, gcols]
                gaps = np.maximum(raw, CLAMP)
                state = law.evaluate(ps, gaps.ravel(), self.laws.ambient)
                forces.append(np.asarray(state.lift, dtype=float).reshape(gaps.shape))
                if slope:
                    k = np.asarray(state.stiffness, dtype=float).reshape(gaps.shape)
                    slopes.append(np.where(raw > CLAMP, -k, 0.0))
                cols.append(gcols)
        return cols, forces, slopes

    def _eds(self, delta: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, ...]:
        ar = self.arrays
        raw = ar.gap0 + delta[:, ar.cols]
        gaps = np.maximum(raw, CLAMP)
        a = ar.f_inf * np.exp(-ar.two_k * gaps)
        vv = v[:, None]
        den = vv**2 + ar.vt**2
        lift = a * vv**2 / den
        drag = a * vv * ar.vt / den
        live = raw > CLAMP
        return lift, drag, np.where(live, -ar.two_k * lift, 0.0), np.where(live, -ar.two_k * drag,
                                                                         0.0)

    def _chain(self, delta: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        ch = self.chains
        vv = v[:, None]
        lift0 = ch.f_inf * vv**2 / (vv**2 + ch.vt**2)
        gap, lift, slope = inductrack.link_balance(lift0, ch.wavenumber, ch.k_link, ch.load,
                                                   ch.free0 + delta[:, ch.cols])
        if np.any(gap <= CHAIN_FLOOR):
            raise Touchdown(ch.names[int(np.argmin(gap.min(axis=0)))])
        return lift, slope

    def gap_forces(self, q: np.ndarray, v: np.ndarray, slope: bool = False
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(F per gap element, in ``gap_cols`` order [N]; D per EDS array [N]; dF/d(delta);
        dD/d(delta)) at displacements ``q`` (instants, n) and speeds ``v`` (instants,);
        the slopes only when ``slope`` (else empty)."""
        delta = q @ self.rows.T
        nt = q.shape[0]
        force = np.empty((nt, len(self.rows)))
        dfd = np.zeros((nt, len(self.rows))) if slope else np.empty((0, 0))
        cols, forces, slopes = self._cushions(delta, slope)
        for c, f in zip(cols, forces, strict=True):
            force[:, c] = f
        for c, s in zip(cols, slopes, strict=False):  # slopes empty unless asked for
            dfd[:, c] = s
        drag = np.zeros((nt, 0))
        ddd = np.zeros((nt, 0))
        if self.arrays.cols.size:
            lift, drag, sl, sd = self._eds(delta, v)
            force[:, self.arrays.cols] = lift
            if slope:
                dfd[:, self.arrays.cols] = sl
                ddd = sd
        if self.chains.cols.size:
            lift, sc = self._chain(delta, v)
            force[:, self.chains.cols] = lift
            if slope:
                dfd[:, self.chains.cols] = sc
        g = self.gap_cols
        return force[:, g], drag, dfd[:, g] if slope else dfd, ddd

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
        force, drag, _, _ = self.gap_forces(q, v)
        f = -q @ self.k_rest - qd @ self.damping + (force - self.f0) @ self.gap_rows
        if drag.shape[1]:
            f -= (drag - self.d0) @ self.arrays.drag_map
        if self.skids is not None:
            normal, friction, _, _ = self.contact(q, qd, v)
            f += normal @ self.skids.rows + friction @ self.skids.friction_rows
        return np.asarray(f)

    def jacobian(self, q: np.ndarray, qd: np.ndarray, v: float) -> tuple[np.ndarray, np.ndarray]:
        """(df/dq, df/dq') [SI] at one state (q, q' 1-D) and speed ``v`` (see the module
        docstring)."""
        q2, qd2, vv = q[None], qd[None], np.array([v])
        _, _, dfd, ddd = self.gap_forces(q2, vv, slope=True)
        rg = self.gap_rows
        dq = -self.k_rest + rg.T @ (dfd[0][:, None] * rg)
        dv = -self.damping.copy()
        if ddd.shape[1]:
            ar = self.arrays
            dq -= ar.drag_map.T @ (ddd[0][:, None] * self.rows[ar.cols])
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
        return dq, dv


CLAMP = 1e-7  # the same floor as nonlinear.CLAMP_GAP (checked at build)


def build_forces(model: NonlinearModel, tables: dict[str, Any], f0: np.ndarray | None = None,
                 d0: np.ndarray | None = None) -> GapForces:
    """The :class:`GapForces` of ``model`` from its parts (its ``_tables`` splines when
    tabulated); ``f0``/``d0`` the trim forces (default zero, for the first evaluation)."""
    lin = model.linear
    n = lin.size
    gap0_of = {i: float(lin.elements[i].gap or 0.0) for i in model.gap_index}
    table_cols: list[int] = []
    shift, first, last, top, pad_of, knots, coef = [], [], [], [], [], [], []
    groups = []
    offset = 0
    for p, (pad, idx) in enumerate(model._cushions.items()):
        cols = [i for i, _ in idx]
        c0 = idx[0][1]
        if pad in tables:
            spline, t = tables[pad]
            x = np.asarray(spline.x, dtype=float)
            knots.append(x + p * SHIFT)
            coef.append(np.asarray(spline.c, dtype=float))
            m = x.size - 1
            table_cols += cols
            shift += [p * SHIFT] * len(cols)
            first += [offset] * len(cols)
            last += [offset + m - 1] * len(cols)
            top += [t] * len(cols)
            pad_of += [pad] * len(cols)
            offset += x.size  # the joined knots hold every pad's knots; intervals index them
            coef.append(np.full((4, 1), np.nan))  # the gap between pads: never selected
        else:
            groups.append((pad, c0.model, c0.supply_pressure, np.array(cols),
                           np.array([gap0_of[i] for i in cols])))
    tb = None
    if table_cols:
        tb = _Tables(np.array(table_cols), np.array([gap0_of[i] for i in table_cols]),
                     np.array(shift), np.array(first), np.array(last), np.array(top), pad_of,
                     np.concatenate(knots), np.concatenate(coef, axis=1))
    laws = _Laws(groups, model._ambient) if groups else None
    arrays = _arrays(model, gap0_of)
    chains = _chains(model)
    return GapForces(n, model.K_rest, lin.C, lin.rows, np.array(model.gap_index, dtype=int),
                     lin.rows[model.gap_index],
                     np.zeros(len(model.gap_index)) if f0 is None else f0,
                     np.zeros(len(model._arrays)) if d0 is None else d0,
                     tb, laws, arrays, chains, _skid_arrays(model))


def _arrays(model: NonlinearModel, gap0_of: dict[int, float]) -> _Arrays:
    n = model.linear.size
    els = [el for _, el, _ in model._arrays]
    drag_map = np.zeros((len(els), n))
    for k, (row, _) in enumerate(model._drag_rows):
        if row is not None:
            drag_map[k, row] += 1.0
    for k, (row, _) in enumerate(model._drag_rows):  # the drive takes up s_i of the total
        if row is not None:
            drag_map[:, row] -= model._drag_share[k]
    return _Arrays(np.array([i for i, _, _ in model._arrays], dtype=int),
                   np.array([gap0_of[i] for i, _, _ in model._arrays]),
                   np.array([inductrack.amplitude(el.array, el.circuit, el.length)
                             for el in els]),
                   np.array([2.0 * el.array.wavenumber for el in els]),
                   np.array([inductrack.transition_speed(el.array, el.circuit) for el in els]),
                   drag_map)


def _chains(model: NonlinearModel) -> _Chains:
    from podsim.core.constants import G0

    els = [el for _, el, _ in model._chains]
    return _Chains(np.array([i for i, _, _ in model._chains], dtype=int),
                   np.array([el.ref_gap + dz0 for _, el, dz0 in model._chains]),
                   np.array([el.mass * G0 for el in els]),
                   np.array([el.link_stiffness for el in els]),
                   np.array([inductrack.amplitude(el.array, el.circuit, el.length)
                             for el in els]),
                   np.array([el.array.wavenumber for el in els]),
                   np.array([inductrack.transition_speed(el.array, el.circuit) for el in els]),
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
        from bisect import bisect_left

        if t > self.end:
            return self.final
        k = bisect_left(self.starts, t) - 1  # the last piece with t_k < t
        if k < 0:
            return 0.0
        tau = min(t - self.starts[k], self.length[k])
        return self.base[k] + self.accel[k] * tau + 0.5 * self.jerk[k] * tau**2
