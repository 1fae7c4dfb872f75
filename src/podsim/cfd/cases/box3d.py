"""3-D OpenFOAM case of a centrally fed square thin film on one eighth of the pad.

The square pad (side a, centred, recess radius r0 held at stagnation p_s) has the symmetry of
the square (8 mirror images), so one eighth ``0 <= y <= x <= a/2``, ``0 <= z <= h`` is solved,
with ``symmetryPlane`` patches on y = 0 and on the diagonal y = x. It is one blockMesh hex:
vertices (r0, 0), (a/2, 0), (a/2, a/2), (r0/sqrt2, r0/sqrt2), the recess edge an ``arc``;
``n_radial`` cells from the recess to the edge (grading 8, fine at the feed, as the wedge of
cushion.md B2), ``n_around`` across the eighth, ``n_gap`` across the film. z = 0 is the
guideway (``ground``), z = h the pad (``pad``); the edge x = a/2 is the ``outlet`` at p_a.

Solver and boundary conditions are those of the axisymmetric wedge (:mod:`podsim.cfd.cases.axisym`,
cushion.md B2): rhoSimpleFoam laminar, perfect gas, ``transonic yes``, ``totalPressure`` p_s
and ``totalTemperature`` at the inlet, fixed p_a at the outlet, no-slip isothermal walls. The
initial p is the 2-D Reynolds solution (:mod:`podsim.film.reynolds`) and U its mean film
velocity ``-(h^2/12 mu) grad p`` with a parabolic profile (cushion.md B3: needed at low p_a).

Lift of the whole pad: ``F = 8 A_8 (p_pad - p_a) + pi r0^2 (p_s - p_a)``, A_8 = a^2/8 - pi r0^2/8
the pad patch area of the eighth, p_pad its area-averaged pressure; mass flow = 8 x the outlet
flux. Valid where the wedge is (exit Mach <~ 0.5; cushion.md B4); no-slip continuum model.

Grid error, measured at cushion.md A4's condition on 40x12x8, 60x18x12 and 80x24x16 cells
(docs/cfd-shapes.md): the mass flow converges at order 1.8 (the Poiseuille profile across the
gap), the finest mesh +1.2 % above its Richardson estimate; the lift at order 1.0, the finest
-0.4 %. The coarse CI mesh (3,840 cells, ~5 s) is +4 % in flow and -1 % in lift.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy.interpolate import RegularGridInterpolator

from podsim.cfd.openfoam import foam
from podsim.cfd.openfoam.runner import CaseSpec, Outputs
from podsim.core.constants import GAMMA_AIR
from podsim.film.reynolds import FilmGrid, solve_film
from podsim.film.shapes import make_shape
from podsim.forces.gas import Ambient

__all__ = ["SquareFilmCase"]

_P = "[1 -1 -2 0 0 0 0]"
_U = "[0 1 -1 0 0 0 0]"
_T = "[0 0 0 1 0 0 0]"


def _cell_centres(case: Path, timeout: float) -> np.ndarray:
    """Cell centres (n, 3) [m] from ``postProcess -func writeCellCentres -time 0``."""
    run = foam.run_utility(("postProcess", "-func", "writeCellCentres", "-time", "0"),
                           case, timeout)
    if not run.ok:
        raise RuntimeError(f"writeCellCentres failed: {run.log.read_text()[-300:]}")
    centres = foam.read_internal_field(case / "0" / "C")
    for name in ("C", "Cx", "Cy", "Cz", "V"):
        (case / "0" / name).unlink(missing_ok=True)
    return np.asarray(centres, dtype=np.float64)


@dataclass(frozen=True, kw_only=True)
class SquareFilmCase(CaseSpec):
    """Eighth of a square film of planform ``area`` [m^2] (default pi 0.4^2, cushion.md A4).

    ``level`` refines every direction by 2**(level - 1); the base mesh is
    ``n_radial x n_around x n_gap`` cells.
    """

    p_supply: float
    gap: float
    p_ambient: float = 100.0
    temperature: float = 293.15
    area: float = math.pi * 0.4**2
    recess_radius: float = 0.02
    n_radial: int = 40
    n_around: int = 12
    n_gap: int = 4
    grading: float = 8.0
    level: int = 1
    iterations: int = 4000
    residual: float = 1e-8
    u_cap: float = 100.0
    non_orthogonal_correctors: int = 2

    def params(self) -> dict[str, Any]:
        return asdict(self)

    @property
    def label(self) -> str:
        nr, nt, nz = self.counts()
        return f"square3d-{self.p_supply / 1e3:g}kPa-{self.gap * 1e3:g}mm-{nr}x{nt}x{nz}"

    @property
    def half_side(self) -> float:
        return 0.5 * math.sqrt(self.area)

    def counts(self) -> tuple[int, int, int]:
        f = 2 ** (self.level - 1)
        return self.n_radial * f, self.n_around * f, self.n_gap * f

    @property
    def n_cells(self) -> int:
        a, b, c = self.counts()
        return a * b * c

    def _check(self) -> None:
        if not (self.p_supply > self.p_ambient > 0.0):
            raise ValueError(f"p_supply ({self.p_supply}) must exceed p_ambient "
                             f"({self.p_ambient}) > 0")
        if not (self.gap > 0.0 and 0.0 < self.recess_radius < 0.5 * self.half_side):
            raise ValueError("need gap > 0 and 0 < recess_radius < a/4")
        if self.level < 1:
            raise ValueError(f"level must be >= 1, got {self.level}")

    def block_mesh_dict(self) -> str:
        self._check()
        s, r0, h = self.half_side, self.recess_radius, self.gap
        c = r0 / math.sqrt(2.0)
        base = [(r0, 0.0), (s, 0.0), (s, s), (c, c)]
        verts = [f"    ({x:.12g} {y:.12g} {z:.12g})" for z in (0.0, h) for x, y in base]
        nr, nt, nz = self.counts()
        mid = (r0 * math.cos(math.pi / 8), r0 * math.sin(math.pi / 8))
        arcs = "\n".join(
            f"    arc {a} {b} ({mid[0]:.12g} {mid[1]:.12g} {z:.12g})"
            for a, b, z in ((0, 3, 0.0), (4, 7, h))
        )
        patch = {
            "inlet": ("patch", "(0 4 7 3)"), "outlet": ("patch", "(1 2 6 5)"),
            "ground": ("wall", "(0 3 2 1)"), "pad": ("wall", "(4 5 6 7)"),
            "symY": ("symmetryPlane", "(0 1 5 4)"), "symDiag": ("symmetryPlane", "(3 7 6 2)"),
        }
        bnd = "\n".join(
            f"    {n}\n    {{\n        type {t};\n        faces ({f});\n    }}"
            for n, (t, f) in patch.items()
        )
        return (
            "scale 1;\n\nvertices\n(\n" + "\n".join(verts) + "\n);\n\nblocks\n(\n"
            f"    hex (0 1 2 3 4 5 6 7) ({nr} {nt} {nz}) simpleGrading ({self.grading:g} 1 1)\n"
            ");\n\nedges\n(\n" + arcs + "\n);\n\nboundary\n(\n" + bnd + "\n);\n"
        )

    def _bc(self) -> dict[str, dict[str, dict[str, Any]]]:
        """p, U, T patch conditions: the wedge's (cushion.md B2) plus the symmetry planes."""
        ps, pa, t = self.p_supply, self.p_ambient, self.temperature

        def uni(v: float | str) -> foam.Raw:
            return foam.Raw(f"uniform {v!r}" if isinstance(v, float) else f"uniform {v}")

        zero = uni("(0 0 0)")
        sym = {"type": "symmetryPlane"}
        wall_t = {"type": "fixedValue", "value": uni(t)}
        return {
            "p": {"inlet": {"type": "totalPressure", "p0": uni(ps), "rho": "rho", "psi": "none",
                            "gamma": GAMMA_AIR, "value": uni(ps)},
                  "outlet": {"type": "fixedValue", "value": uni(pa)},
                  "pad": {"type": "zeroGradient"}, "ground": {"type": "zeroGradient"},
                  "symY": sym, "symDiag": sym},
            "U": {"inlet": {"type": "pressureInletOutletVelocity", "value": zero},
                  "outlet": {"type": "inletOutlet", "inletValue": zero, "value": zero},
                  "pad": {"type": "noSlip"}, "ground": {"type": "noSlip"},
                  "symY": sym, "symDiag": sym},
            "T": {"inlet": {"type": "totalTemperature", "T0": uni(t), "gamma": GAMMA_AIR,
                            "value": uni(t)},
                  "outlet": {"type": "inletOutlet", "inletValue": uni(t), "value": uni(t)},
                  "pad": wall_t, "ground": wall_t, "symY": sym, "symDiag": sym},
        }

    def write(self, case_dir: Path) -> None:
        foam.write_dict(case_dir / "system" / "blockMeshDict", "dictionary",
                        self.block_mesh_dict(), location="system")
        functions: dict[str, Any] = {
            "avg_pad": foam.surface_average("pad", ["p"], "areaAverage"),
            "flow_inlet": foam.surface_average("inlet", ["phi"], "sum"),
            "flow_outlet": foam.surface_average("outlet", ["phi"], "sum"),
        }
        amb = Ambient(self.p_ambient, self.temperature)
        foam.write_air_thermo(case_dir, amb.viscosity)
        foam.write_laminar(case_dir)
        foam.write_control(case_dir, end_iterations=self.iterations, functions=functions)
        foam.write_schemes(case_dir)
        # The eighth's corner cells are up to 45 degrees non-orthogonal (the block corner at
        # (a/2, a/2)): they need non-orthogonal correctors.
        foam.write_solution(case_dir, residual=self.residual,
                            non_orthogonal_correctors=self.non_orthogonal_correctors)
        bc = self._bc()
        foam.write_field(case_dir / "0" / "p", _P, self.p_ambient, bc["p"])
        foam.write_field(case_dir / "0" / "U", _U, np.zeros(3), bc["U"])
        foam.write_field(case_dir / "0" / "T", _T, self.temperature, bc["T"])

    def initialise(self, case_dir: Path, timeout: float) -> None:
        """Initial p and U from the 2-D Reynolds solution (100 cells across the pad)."""
        cc = _cell_centres(case_dir, timeout)
        amb = Ambient(self.p_ambient, self.temperature)
        grid = FilmGrid.build(make_shape("square", self.area), self.recess_radius, 100)
        res = solve_film(grid, gap=self.gap, recess_pressure=self.p_supply, ambient=amb,
                         exit_choking=False)
        field = np.where(np.isnan(res.pressure), self.p_ambient, res.pressure)
        dpdy, dpdx = np.gradient(field, res.y, res.x)
        pts = np.column_stack([cc[:, 1], cc[:, 0]])
        interp = {k: RegularGridInterpolator((res.y, res.x), v, bounds_error=False,
                                             fill_value=None)
                  for k, v in (("p", field), ("x", dpdx), ("y", dpdy))}
        p = np.clip(interp["p"](pts), self.p_ambient, self.p_supply)
        zeta = cc[:, 2] / self.gap
        mean = -(self.gap**2) / (12.0 * amb.viscosity)
        u = np.zeros_like(cc)
        u[:, 0] = mean * interp["x"](pts) * 6.0 * zeta * (1.0 - zeta)
        u[:, 1] = mean * interp["y"](pts) * 6.0 * zeta * (1.0 - zeta)
        speed = np.linalg.norm(u, axis=1)
        u *= np.where(speed > self.u_cap, self.u_cap / np.maximum(speed, 1e-30), 1.0)[:, None]
        bc = self._bc()
        foam.write_field(case_dir / "0" / "p", _P, p, bc["p"])
        foam.write_field(case_dir / "0" / "U", _U, u, bc["U"])

    def extract(self, case_dir: Path) -> Outputs:
        pa, ps, r0 = self.p_ambient, self.p_supply, self.recess_radius
        d = foam.read_surface_values(case_dir, "avg_pad")
        hist = d[next(k for k in d if k.startswith("areaAverage"))]
        a8 = self.half_side**2 / 2.0 - math.pi * r0**2 / 8.0
        f_hist = 8.0 * a8 * (hist - pa) + math.pi * r0**2 * (ps - pa)

        def flow(name: str) -> float:
            return 8.0 * float(foam.read_surface_values(case_dir, name)["sum(phi)"][-1])

        return Outputs(
            lift=float(f_hist[-1]),
            mass_flow_in=-flow("flow_inlet"),
            mass_flow_out=flow("flow_outlet"),
            lift_history=tuple(float(v) for v in f_hist),
            pressures={"pad": float(hist[-1])},
            extra={"cells": float(self.n_cells), "pad_area_eighth": a8},
        )
