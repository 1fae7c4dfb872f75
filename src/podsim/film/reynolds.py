"""Steady compressible Reynolds equation over a pad planform (cushion.md A2, A4).

Physics (isothermal ideal gas, uniform gap h, no sliding, first-order slip optional)::

    q = -K grad G,   K = h^3 / (12 mu R_g T),   G(p) = p^2/2 + b p,   b = 6 Lambda / h
    div q = 0  in the film  (Laplace's equation for G)

q is the mass flux per unit width [kg/(m s)], Lambda = lambda p = mu sqrt(pi R_g T/2) (Burgdorfer's
flow factor 1 + 6 Kn; ``slip=False``: b = 0, G = p^2/2). Boundary conditions: p = p_r on the
central circular recess (radius r0, the same for every shape); on the pad edge p = p_a, or -
with ``exit_choking`` - the crude isothermal choking closure of
:class:`podsim.forces.ThinFilmPad` applied locally: the outward flux per unit edge length
cannot exceed ``p_e h / sqrt(R_g T)`` (isothermal sound speed, Shapiro ch. 6), so
``q_n = min(K |dG/dn| with p_e = p_a, p_e h/sqrt(R_g T))`` and p_e > p_a where it chokes.
The recess may be fed at a stated pressure or behind the inlet orifice law of the ROM
(:func:`podsim.forces.gas.orifice_mass_flow`, ``C A p_s psi(p_r/p_s)/sqrt(R_g T)``).

Outputs: lift ``F = Int_shape (p - p_a) dA`` (recess included), mass flow, the pressure field.

Discretisation: cell-centred finite volumes on a uniform Cartesian grid (spacing d). Unknowns are
the cells whose centre lies in the film. A face between two film cells carries
``K (G_P - G_N)``; a face whose neighbour lies in the recess or outside the pad is cut where
the boundary crosses the line between the centres, at ``theta d`` from P (found by bisection
on the exact signed distance), and carries ``(K/theta) (G_P - G_B)``. This is the symmetric
cut-cell scheme of Gibou, Fedkiw, Cheng & Kang, J. Comput. Phys. 176 (2002) 205: the matrix is
symmetric positive definite, the scheme conserves mass exactly (recess inflow = edge outflow to
round-off) and the solution converges at second order. ``boundary="staircase"`` puts the
boundary on the cell faces (theta = 1/2; first order) for comparison. Lift quadrature: cell
area fractions from the signed distance (half-plane formula). Choking makes the edge faces
nonlinear: Newton's method with backtracking; the restrictor balance is a bracketed root.

Validity (reported with every result): thin film h << size, modified Reynolds number
``Re* = mdot h / (2 pi mu r0^2) << 1`` at the recess edge, exit Mach << 1 (cushion.md B4: the
viscous film matches CFD within 1-2 % for exit Mach <~ 0.5), Kn < 0.01 without slip, < 0.1 with.
At the industrial pod's design point (p_a = 100 Pa) the exit chokes and the closure is crude.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray
from scipy.optimize import brentq
from scipy.sparse.linalg import spsolve

from podsim.core import checks
from podsim.core.constants import R_AIR
from podsim.film.shapes import Shape, cell_area_fraction, segment_crossing
from podsim.forces.gas import Ambient, orifice_mass_flow

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

__all__ = ["FilmGrid", "Orifice", "ReynoldsResult", "solve_fed", "solve_film"]


@dataclass(frozen=True, eq=False)
class FilmGrid:
    """Cartesian cut-cell discretisation of the film region (pad minus recess).

    Build with :meth:`build`. ``cells`` is the number of cells across the diameter of the
    equal-area circle, so every shape of one area gets the same spacing ``d`` [m].
    """

    shape: Shape
    recess_radius: float
    spacing: float
    x: FloatArray  # cell-centre coordinates, 1-D
    y: FloatArray
    index: IntArray  # (ny, nx) unknown number, -1 outside the film
    recess: NDArray[np.bool_]  # (ny, nx) centre inside the recess
    fraction: FloatArray  # (ny, nx) area fraction inside the pad
    interior: IntArray  # (m, 2) film-film faces (unknown numbers)
    rec_cell: IntArray  # recess faces: film unknown, cut distance theta, boundary point
    rec_theta: FloatArray
    rec_point: FloatArray
    edge_cell: IntArray  # edge faces: film unknown, theta, |n . e|, outside flat index
    edge_theta: FloatArray
    edge_normal: FloatArray
    edge_outside: IntArray
    edge_point: FloatArray
    boundary: str

    @classmethod
    def build(
        cls, shape: Shape, recess_radius: float, cells: int, boundary: str = "cut"
    ) -> FilmGrid:
        """Grid for ``shape`` with a central recess of radius r0 [m].

        Raises ArgumentError unless 0 < r0 < inner radius - 2 d, cells >= 16 and boundary is
        "cut" or "staircase".
        """
        checks.one_of("boundary", boundary, ("cut", "staircase"))
        checks.integer("cells", cells, 16)
        r0 = checks.number("recess_radius", recess_radius, "m", above=0.0)
        d = 2.0 * math.sqrt(shape.area / math.pi) / cells
        checks.require(r0 < shape.inner_radius - 2.0 * d, "recess_radius", r0,
                       "must be < the pad's inner radius minus two cells "
                       f"({shape.inner_radius:.4g} m)")
        half_x, half_y = shape.half_extent
        nx_half = math.ceil(half_x / d) + 2
        ny_half = math.ceil(half_y / d) + 2
        x = np.asarray((np.arange(-nx_half, nx_half) + 0.5) * d, dtype=np.float64)
        y = np.asarray((np.arange(-ny_half, ny_half) + 0.5) * d, dtype=np.float64)
        xx, yy = np.meshgrid(x, y)
        phi = shape.signed_distance(xx, yy)
        recess = np.hypot(xx, yy) <= r0
        film = (phi < 0.0) & ~recess
        index = np.full(film.shape, -1, dtype=np.intp)
        index[film] = np.arange(int(film.sum()))

        def phi_rec(px: FloatArray, py: FloatArray) -> FloatArray:
            return np.asarray(r0 - np.hypot(px, py), dtype=np.float64)

        inter: list[IntArray] = []
        rc: list[IntArray] = []
        rt: list[FloatArray] = []
        rp: list[FloatArray] = []
        ep: list[FloatArray] = []
        ec: list[IntArray] = []
        et: list[FloatArray] = []
        en: list[FloatArray] = []
        eo: list[IntArray] = []
        flat = np.arange(film.size).reshape(film.shape)
        for axis in (0, 1):  # faces between (j, i) and its neighbour along y (0) or x (1)
            a = (slice(None, -1), slice(None)) if axis == 0 else (slice(None), slice(None, -1))
            b = (slice(1, None), slice(None)) if axis == 0 else (slice(None), slice(1, None))
            fa, fb = film[a], film[b]
            inter.append(np.stack([index[a][fa & fb], index[b][fa & fb]], axis=1))
            for p_sl, n_sl, mask in ((a, b, fa & ~fb), (b, a, fb & ~fa)):
                px, py = xx[p_sl][mask], yy[p_sl][mask]
                qx, qy = xx[n_sl][mask], yy[n_sl][mask]
                to_recess = recess[n_sl][mask]
                cell = index[p_sl][mask]
                theta = np.full(px.shape, 0.5)
                if boundary == "cut":
                    theta = np.where(
                        to_recess,
                        segment_crossing(phi_rec, px, py, qx, qy),
                        segment_crossing(shape.signed_distance, px, py, qx, qy),
                    )
                theta = np.maximum(theta, 1e-3)
                bx = px + theta * (qx - px)
                by = py + theta * (qy - py)
                rc.append(cell[to_recess])
                rt.append(theta[to_recess])
                rp.append(np.stack([bx[to_recess], by[to_recess]], axis=1))
                edge = ~to_recess
                bx, by = bx[edge], by[edge]
                ep.append(np.stack([bx, by], axis=1))
                h = 1e-7 * d
                if axis == 1:
                    g = shape.signed_distance(bx + h, by) - shape.signed_distance(bx - h, by)
                    o = shape.signed_distance(bx, by + h) - shape.signed_distance(bx, by - h)
                else:
                    g = shape.signed_distance(bx, by + h) - shape.signed_distance(bx, by - h)
                    o = shape.signed_distance(bx + h, by) - shape.signed_distance(bx - h, by)
                normal = np.abs(g) / np.maximum(np.hypot(g, o), 1e-300)
                ec.append(cell[edge])
                et.append(theta[edge])
                en.append(normal if boundary == "cut" else np.ones_like(normal))
                eo.append(flat[n_sl][mask][edge])

        if boundary == "cut":
            gx = np.gradient(phi, d, axis=1)
            gy = np.gradient(phi, d, axis=0)
            fraction = cell_area_fraction(phi, gx, gy, d)
        else:
            fraction = (phi < 0.0).astype(np.float64)
        return cls(
            shape=shape, recess_radius=r0, spacing=d, x=x, y=y, index=index, recess=recess,
            fraction=fraction, interior=np.concatenate(inter),
            rec_cell=np.concatenate(rc), rec_theta=np.concatenate(rt),
            rec_point=np.concatenate(rp),
            edge_cell=np.concatenate(ec), edge_theta=np.concatenate(et),
            edge_normal=np.concatenate(en), edge_outside=np.concatenate(eo),
            edge_point=np.concatenate(ep),
            boundary=boundary,
        )

    @property
    def unknowns(self) -> int:
        """Number of film cells."""
        return int((self.index >= 0).sum())

    def laplacian(self) -> sp.csr_matrix:
        """Symmetric film matrix (K = 1) with the recess faces' conductance 1/theta on the
        diagonal; edge faces are added by the solver."""
        n = self.unknowns
        i, j = self.interior[:, 0], self.interior[:, 1]
        ones = np.ones(len(i))
        diag = np.bincount(i, minlength=n) + np.bincount(j, minlength=n)
        diag = diag + np.bincount(self.rec_cell, 1.0 / self.rec_theta, minlength=n)
        rows = np.concatenate([i, j, np.arange(n)])
        cols = np.concatenate([j, i, np.arange(n)])
        vals = np.concatenate([-ones, -ones, diag.astype(np.float64)])
        return sp.csr_matrix((vals, (rows, cols)), shape=(n, n))


@dataclass(frozen=True)
class Orifice:
    """Inlet restrictor of the ROM: ``mdot = C (pi d^2/4) p_s psi(p_r/p_s) / sqrt(R_g T)``."""

    diameter: float
    discharge: float = 0.61

    def __post_init__(self) -> None:
        checks.number("orifice.diameter", self.diameter, "m", above=0.0)
        checks.array("orifice.discharge", self.discharge, above=0.0, at_most=1.0)

    @property
    def area(self) -> float:
        return math.pi * self.diameter**2 / 4.0


@dataclass(frozen=True, eq=False)
class ReynoldsResult:
    """One solve. SI units; pressures absolute. ``pressure`` is (ny, nx) on ``x``, ``y``
    (NaN outside the pad). Indicators as in :class:`podsim.forces.ThinFilmPad`:
    ``exit_mach`` max over edge faces, ``choked_fraction`` share of the flow leaving through
    choked edge faces, ``knudsen`` = lambda(p_e)/h max, ``reynolds`` = Re* at the recess edge,
    ``entrance_mach`` mean Mach at r0, ``gap_ratio`` = h/(inner radius - r0)."""

    shape: str
    gap: float
    recess_pressure: float
    supply_pressure: float
    lift: float
    mass_flow: float
    mass_flow_out: float
    exit_pressure_max: float
    exit_mach: float
    choked_fraction: float
    knudsen: float
    reynolds: float
    entrance_mach: float
    gap_ratio: float
    spacing: float
    unknowns: int
    newton_iterations: int
    slip: bool
    pressure: FloatArray
    x: FloatArray
    y: FloatArray

    def warnings(self) -> list[str]:
        """Broken validity limits of the viscous film model (empty: in its valid regime)."""
        kn_max = 0.1 if self.slip else 0.01
        out = []
        if self.knudsen > kn_max:
            out.append(f"Knudsen {self.knudsen:.3g} > {kn_max}: rarefaction")
        if self.reynolds > 1.0:
            out.append(f"modified Reynolds {self.reynolds:.3g} > 1: film inertia")
        if self.exit_mach > 0.5:
            out.append(f"exit Mach {self.exit_mach:.3g} > 0.5: compressible exit")
        if self.choked_fraction > 0.0:
            out.append(f"exit choked ({100 * self.choked_fraction:.0f} % of the flow)")
        if self.entrance_mach > 0.3:
            out.append(f"entrance Mach {self.entrance_mach:.3g} > 0.3: entrance loss")
        if self.gap_ratio > 0.01:
            out.append(f"gap/land {self.gap_ratio:.3g} > 0.01: not a thin film")
        return out


class _Film:
    """Discrete film equations at one gap (K = 1 units: every flux divided by K)."""

    def __init__(self, grid: FilmGrid, gap: float, ambient: Ambient, slip: bool, choking: bool):
        rt = R_AIR * ambient.temperature
        self.grid, self.gap, self.ambient, self.choking = grid, gap, ambient, choking
        self.k = gap**3 / (12.0 * ambient.viscosity * rt)
        self.b = 6.0 * ambient.slip_constant / gap if slip else 0.0
        self.lap = grid.laplacian()
        self.c = 1.0 / grid.edge_theta
        self.a = gap * grid.edge_normal * grid.spacing / math.sqrt(rt) / self.k
        n = grid.unknowns
        self.lin = (self.lap + sp.diags(np.bincount(grid.edge_cell, self.c, minlength=n))).tocsc()
        self.last: FloatArray | None = None
        self.unit: FloatArray | None = None
        self.solves = 0

    def g_of(self, p: FloatArray | float) -> FloatArray:
        return np.asarray(0.5 * np.square(p) + self.b * np.asarray(p), dtype=np.float64)

    def p_of(self, g: FloatArray) -> FloatArray:
        return np.asarray(2.0 * g / (self.b + np.sqrt(self.b**2 + 2.0 * g)), dtype=np.float64)

    def edge(self, g: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, NDArray[np.bool_]]:
        """Edge-face flux, its derivative, exit pressure and choked flag (cell values g)."""
        gp = g[self.grid.edge_cell]
        ga = float(self.g_of(self.ambient.pressure))
        c, a = self.c, self.a
        free = c * (gp - ga)
        if not self.choking:
            return free, c, np.full_like(gp, self.ambient.pressure), np.zeros(gp.shape, bool)
        cb = c * self.b + a
        pb = 2.0 * c * gp / (cb + np.sqrt(cb**2 + 2.0 * c**2 * gp))
        choked = (a * pb < free) & (pb > self.ambient.pressure)
        flux = np.where(choked, a * pb, free)
        dflux = np.where(choked, a * c / (a + c * (pb + self.b)), c)
        return flux, dflux, np.where(choked, pb, self.ambient.pressure), choked

    def solve(self, pr: float) -> tuple[FloatArray, int]:
        """Cell values of G at recess pressure pr: linear solve, then Newton if choked."""
        grid, n = self.grid, self.grid.unknowns
        gr, ga = float(self.g_of(pr)), float(self.g_of(self.ambient.pressure))
        rhs = np.bincount(grid.rec_cell, gr / grid.rec_theta, minlength=n)
        if self.unit is None:  # lin u = recess faces' 1/theta; G_lin = G_a + (G_r - G_a) u
            self.unit = spsolve(self.lin, np.bincount(grid.rec_cell, 1.0 / grid.rec_theta,
                                                      minlength=n))
        if self.last is None or not self.choking:
            g = ga + (gr - ga) * self.unit
        else:
            g = ga + (self.last - ga) * (gr - ga) / max(float(self.last.max()) - ga, 1e-300)
        scale = max((gr - ga) * 1e-11, 1e-13 * gr)  # flux residual, K = 1 units
        it = 0
        for it in range(1, 60):
            flux, dflux, _, choked = self.edge(g)
            res = self.lap @ g - rhs + np.bincount(grid.edge_cell, flux, minlength=n)
            norm = float(np.abs(res).max())
            if norm <= scale or (it == 1 and not choked.any() and norm <= 1e3 * scale):
                break
            jac = (self.lap + sp.diags(np.bincount(grid.edge_cell, dflux, minlength=n))).tocsc()
            step = spsolve(jac, -res)
            self.solves += 1
            t = 1.0
            while t > 1e-3:
                trial = np.maximum(g + t * step, 0.0)
                f2, _, _, _ = self.edge(trial)
                r2 = self.lap @ trial - rhs + np.bincount(grid.edge_cell, f2, minlength=n)
                if float(np.abs(r2).max()) < (1.0 - 1e-4 * t) * norm:
                    break
                t *= 0.5
            g = trial
        else:
            from podsim.core.errors import SolverError

            raise SolverError(f"Reynolds film: Newton did not converge (residual {norm:.3g})")
        self.last = g
        return g, it

    def mass_flow(self, g: FloatArray, pr: float) -> float:
        grid = self.grid
        gr = float(self.g_of(pr))
        return self.k * float(np.sum((gr - g[grid.rec_cell]) / grid.rec_theta))

    def result(
        self, g: FloatArray, pr: float, ps: float, iterations: int
    ) -> ReynoldsResult:
        grid, amb, h = self.grid, self.ambient, self.gap
        pa = amb.pressure
        flux, _, pe, choked = self.edge(g)
        field = np.full(grid.index.shape, np.nan)
        film = grid.index >= 0
        field[film] = self.p_of(g[grid.index[film]])
        field[grid.recess] = pr
        flat = field.reshape(-1)
        count = np.bincount(grid.edge_outside, minlength=flat.size)
        mean_pe = np.bincount(grid.edge_outside, pe, minlength=flat.size) / np.maximum(count, 1)
        part = (grid.fraction.reshape(-1) > 0.0) & np.isnan(flat)
        flat[part & (count > 0)] = mean_pe[part & (count > 0)]
        left = (grid.fraction > 0.0) & np.isnan(field)
        if left.any():  # partial cells with no edge face: mean of the film neighbours
            pad = np.pad(field, 1, constant_values=np.nan)
            stack = np.stack([pad[1 + dj: pad.shape[0] - 1 + dj, 1 + di: pad.shape[1] - 1 + di]
                              for dj in (-1, 0, 1) for di in (-1, 0, 1)])
            known = ~np.isnan(stack)
            total = np.where(known, stack, 0.0).sum(axis=0)
            near = np.where(known.any(axis=0), total / np.maximum(known.sum(axis=0), 1), np.nan)
            field[left] = np.where(np.isnan(near[left]), pa, near[left])
        lift = float(np.nansum(grid.fraction * (field - pa))) * grid.spacing**2
        m_in = self.mass_flow(g, pr)
        m_out = self.k * float(flux.sum())
        rt = R_AIR * amb.temperature
        good = grid.edge_normal >= 0.5
        q_n = self.k * flux[good] / (grid.edge_normal[good] * grid.spacing)
        mach = float((q_n * rt / (pe[good] * h)).max()) / amb.sound_speed
        r0 = grid.recess_radius
        field[~(grid.fraction > 0.0) & ~grid.recess & ~film] = np.nan
        return ReynoldsResult(
            shape=grid.shape.name, gap=h, recess_pressure=pr, supply_pressure=ps, lift=lift,
            mass_flow=m_in, mass_flow_out=m_out, exit_pressure_max=float(pe.max()),
            exit_mach=mach,
            choked_fraction=float(flux[choked].sum() / flux.sum()),
            knudsen=float(amb.slip_constant / (pe.min() * h)),
            reynolds=m_in * h / (2.0 * math.pi * amb.viscosity * r0**2),
            entrance_mach=m_in * rt / (pr * 2.0 * math.pi * r0 * h) / amb.sound_speed,
            gap_ratio=h / (grid.shape.inner_radius - r0), spacing=grid.spacing,
            unknowns=grid.unknowns, newton_iterations=iterations, slip=self.b > 0.0,
            pressure=field, x=grid.x, y=grid.y,
        )


def _film(
    grid: FilmGrid, gap: float, ambient: Ambient, slip: bool, exit_choking: bool
) -> _Film:
    gap = checks.number("gap", gap, "m", above=0.0)
    checks.flag("slip", slip)
    checks.flag("exit_choking", exit_choking)
    return _Film(grid, gap, ambient, slip, exit_choking)


def solve_film(
    grid: FilmGrid,
    *,
    gap: float,
    recess_pressure: float,
    ambient: Ambient,
    slip: bool = False,
    exit_choking: bool = True,
) -> ReynoldsResult:
    """Film over ``grid`` with the recess held at ``recess_pressure`` p_r [Pa absolute].

    Solves ``div(K grad G) = 0`` with G(p_r) on the recess edge and G(p_a) (or the choked
    closure) on the pad edge; see the module docstring for the equations and the validity
    range (check :meth:`ReynoldsResult.warnings`). ``gap`` h [m]; ``ambient`` gives p_a, T
    and mu (Sutherland). Source: cushion.md A2 (radial closed form, slip, exit choking), A4.

    Raises ArgumentError unless gap > 0 and p_r > p_a (field, value, rule named).
    """
    film = _film(grid, gap, ambient, slip, exit_choking)
    pr = checks.number("recess_pressure", recess_pressure, "Pa", above=ambient.pressure,
                       what="the tube pressure")
    g, it = film.solve(pr)
    return film.result(g, pr, math.nan, it)


def solve_fed(
    grid: FilmGrid,
    *,
    gap: float,
    supply_pressure: float,
    orifice: Orifice,
    ambient: Ambient,
    slip: bool = False,
    exit_choking: bool = True,
) -> ReynoldsResult:
    """Film fed from ``supply_pressure`` p_s [Pa absolute] through ``orifice`` into the recess.

    p_r solves ``C A p_s psi(p_r/p_s)/sqrt(R_g T) = mdot_film(p_r)`` (brentq on (p_a, p_s);
    the orifice flow falls and the film flow rises with p_r, so the root is unique). The
    orifice law is MODEL.md §3a / cushion.md A1' (:func:`podsim.forces.gas.orifice_mass_flow`).
    Same equations, units and validity as :func:`solve_film`.

    Raises ArgumentError unless gap > 0 and p_s > p_a.
    """
    film = _film(grid, gap, ambient, slip, exit_choking)
    pa = ambient.pressure
    ps = checks.number("supply_pressure", supply_pressure, "Pa", above=pa,
                       what="the tube pressure")
    temp = ambient.temperature

    def balance(pr: float) -> float:
        m_res = float(orifice_mass_flow(orifice.discharge, orifice.area, ps, pr, temp))
        g, _ = film.solve(pr)
        return m_res - film.mass_flow(g, pr)

    span = ps - pa
    pr = brentq(balance, pa + 1e-6 * span, ps - 1e-9 * span, xtol=1e-9 * ps, rtol=1e-12)
    g, it = film.solve(pr)
    return film.result(g, pr, ps, it)

