"""The paper's plenum cushion as an axisymmetric OpenFOAM wedge (MODEL.md §3a/3c).

The cushion (MODEL.md §3a plenum network, built as geometry):
inlet channel of radius d_in/2 on the axis, length ``inlet_length``, into the body plenum
(depth ``body_depth``, inner wall radius r_w = r_p + lateral_gap) above the pad plate (radius
r_p, thickness ``plate_thickness``); the lateral passage is the annulus r_p < r < r_w beside
the plate; under the plate the cavity (depth ``cavity_depth`` above the lip plane y = h); the
body wall r_w < r < r_b is the lip, its underside at the air gap h; beyond r_b an exit plenum
(``dump_length`` long, up to the body top) opens to the tube at p_a. Lift (what the cushion
carries) is the pressure force on its walls::

    F = A_ceil (p_ceil - p_a) + A_pb (p_pb - p_a) + A_lip (p_lip - p_a) - A_pt (p_pt - p_a)

(area-averaged patch pressures; ceiling r_in..r_w, plate bottom and top, lip r_w..r_b; the
inlet opening and the vertical walls carry no lift; viscous stresses on horizontal walls act
sideways). ``ground_force`` (the guideway reaction) is reported as a check; it differs by the
inlet's momentum and pressure flux.

Shared solver set-up, boundary conditions and helpers: :mod:`podsim.cfd.cases.axisym`.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from podsim.cfd.cases.axisym import (
    ANGLE,
    R_GAS,
    _Axisym,
    _cell_centres,
    _cell_mean,
    _common_files,
    _write_mesh,
)
from podsim.cfd.cases.blocks import BlockGrid, scaled
from podsim.cfd.openfoam import foam
from podsim.cfd.openfoam.runner import Criteria, Outputs
from podsim.core.constants import GAMMA_AIR
from podsim.forces.gas import Ambient

_PLENUM_PATCHES = {
    "axis": "slip", "ground": "wall", "outlet": "outlet", "inlet": "inlet",
    "inletWall": "wall", "lip": "wall", "plateBottom": "wall", "ceiling": "wall",
    "plateTop": "wall", "bodyOuter": "wall", "plateEdge": "wall", "bodyInner": "wall",
}


#: Options that appear in ``params()`` (the cache key) only when they differ from these.
_OPTIONAL_DEFAULTS: dict[str, Any] = {
    "init_level": 0, "init_iterations": 3000, "p_linear_solver": "PBiCGStab", "p_max_iter": 0,
    "p_rel_tol": 1e-3,
}


@dataclass(frozen=True, kw_only=True)
class PlenumCase(_Axisym):
    """The paper's plenum cushion as an axisymmetric wedge (see the module docstring).

    Geometry [m] defaults to the pad of the first reference pod (presets/industrial-pod-v1.toml);
    ``plate_thickness``, ``inlet_length``, ``dump_length`` and ``axis_radius`` (a slip rod
    that keeps the wedge free of collapsed cells) are CFD-only choices. ``level`` doubles every
    cell count per step (level 1: 1,238 cells). The initial field comes from
    :class:`podsim.forces.plenum.PlenumCushion` with its default discharge coefficients.
    """

    body_radius: float = 0.60
    plate_radius: float = 0.55
    lateral_gap: float = 3e-3
    inlet_diameter: float = 0.12
    body_depth: float = 0.01
    cavity_depth: float = 1e-3
    plate_thickness: float = 5e-3
    inlet_length: float = 0.03
    dump_length: float = 0.05
    axis_radius: float = 1e-3
    #: "dump": exit plenum to the tube at fixed p_a; "choked": outlet at the lip edge r_b with
    #: zero-gradient p (meant for a choked exit; here it falls into a zero-flow state, so it
    #: is not used: docs/cfd.md).
    exit: str = "dump"
    #: "simple": rhoSimpleFoam (default); "central": rhoCentralFoam (Kurganov-Tadmor, local
    #: time stepping with Courant number ``max_co``; slow to settle here, kept as an option).
    method: str = "simple"
    max_co: float = 0.1
    #: Under-relaxation of U and h (0.3: the SIMPLE iterates settle into a limit cycle of
    #: ~0.2 % in lift; 0.7 gives ~1 %).
    relax: float = 0.3
    #: Start-up guard (system/fvOptions): |U| <= limit_u, limit_t_min <= T <= limit_t_max
    #: (``limit_u = 0``: no guard; the case then diverges, the failure-path test).
    #: 800 m/s is above the steady-flow maximum sqrt(2 cp T0) = 768 m/s; temperatures are
    #: clipped only in the supersonic exit jet in the dump (reported as cells_t_clipped).
    limit_u: float = 800.0
    limit_t_min: float = 60.0
    limit_t_max: float = 450.0
    #: Window (fraction of the iterations at the end) over which lift and flows are averaged.
    window: float = 0.4
    iterations: int = 6000
    #: Fine-mesh options (docs/cfd.md, "Grid error"); each enters :meth:`params` (the cache
    #: key) only when it differs from its default, so the keys of the shipped map are kept.
    #: ``init_level`` > 0: initialise p, U, T from the same case solved first on that coarser
    #: level (``init_iterations`` iterations, in ``<case>/coarse``; each fine cell takes the
    #: value of the coarse cell containing it -- the levels nest) instead of the ROM field.
    init_level: int = 0
    init_iterations: int = 3000
    #: Linear solver for p: "PBiCGStab" (DILU, default) or "GAMG" (GaussSeidel smoother);
    #: ``p_max_iter`` > 0 replaces OpenFOAM's cap of 1,000 solver iterations, ``p_rel_tol``
    #: the relative tolerance.
    p_linear_solver: str = "PBiCGStab"
    p_max_iter: int = 0
    p_rel_tol: float = 1e-3

    def params(self) -> dict[str, Any]:
        d = asdict(self)
        for name, default in _OPTIONAL_DEFAULTS.items():
            if d[name] == default:
                del d[name]
        if self.init_level == 0:
            d.pop("init_iterations", None)
        return d

    def _p_solver(self) -> dict[str, Any] | None:
        out: dict[str, Any] = {}
        if self.p_linear_solver == "GAMG":
            out.update({"solver": "GAMG", "smoother": "GaussSeidel", "preconditioner": None})
        elif self.p_linear_solver != "PBiCGStab":
            raise ValueError(f"p_linear_solver must be PBiCGStab or GAMG, "
                             f"got {self.p_linear_solver!r}")
        if self.p_max_iter > 0:
            out["maxIter"] = self.p_max_iter
        if self.p_rel_tol != _OPTIONAL_DEFAULTS["p_rel_tol"]:
            out["relTol"] = self.p_rel_tol
        return out or None

    def criteria(self, base: Criteria) -> Criteria:
        """The plenum's SIMPLE iterates settle into a small limit cycle rather than to machine
        residuals: the residual test only catches divergence (p, h residuals <= 1e-2), the
        lift test is the drift of the window mean (<= 0.2 %), the mass balance (1 %) is on
        window means."""
        return Criteria(residual_tol=1e-2, residual_fields=("p", "h"), mass_tol=base.mass_tol,
                        settle_tol=2e-3, settle_fraction=self.window / 2, settle_min=200,
                        settle_on="mean")

    @property
    def solver(self) -> str:  # type: ignore[override]
        return "rhoCentralFoam" if self.method == "central" else "rhoSimpleFoam"

    @property
    def label(self) -> str:
        return f"plenum-{self.p_supply / 1e3:g}kPa-{self.gap * 1e3:g}mm-L{self.level}"

    @classmethod
    def from_geometry(cls, geom: Any, **kw: Any) -> PlenumCase:
        """From a :class:`podsim.design.schema.PlenumGeometry` (or any object with its fields)."""
        names = ("body_radius", "plate_radius", "lateral_gap", "inlet_diameter", "body_depth",
                 "cavity_depth")
        values: dict[str, Any] = {n: float(getattr(geom, n)) for n in names}
        return cls(**values, **kw)

    def _breaks(self) -> tuple[tuple[float, ...], tuple[float, ...]]:
        r_w = self.plate_radius + self.lateral_gap
        r = (self.axis_radius, self.inlet_diameter / 2, self.plate_radius, r_w,
             self.body_radius, self.body_radius + self.dump_length)
        y1 = self.gap + self.cavity_depth
        y2 = y1 + self.plate_thickness
        y3 = y2 + self.body_depth
        return r, (0.0, self.gap, y1, y2, y3, y3 + self.inlet_length)

    def grid(self) -> BlockGrid:
        """Blocks: columns 0 axis..r_in, 1 ..r_p, 2 lateral slot ..r_w, 3 lip ..r_b, 4 dump;
        rows 0 air gap, 1 cavity above the lip plane, 2 plate level, 3 body, 4 inlet channel.
        Solid: the plate (0-1, 2), the lip/body wall (3, 1-4), above the body (1-4, 4)."""
        self._check()
        r, y = self._breaks()
        if not (r[0] < r[1] < r[2] < r[3] < r[4]):
            raise ValueError(f"plenum radii must increase (axis, inlet, plate, wall, body): {r}")
        fluid = {(c, 0) for c in range(5)} | {(c, 1) for c in (0, 1, 2, 4)}
        fluid |= {(2, 2), (4, 2), (0, 3), (1, 3), (2, 3), (4, 3), (0, 4)}
        if self.exit == "choked":
            fluid = {cw for cw in fluid if cw[0] != 4}
        return BlockGrid(
            r=r, y=y,
            nr=scaled((6, 40, 4, 16, 12), self.level),
            ny=scaled((6, 3, 4, 8, 4), self.level),
            gr=(1.0, 1.0, 1.0, 0.5, 4.0), fluid=frozenset(fluid), angle=ANGLE,
        )

    @staticmethod
    def patch_of(c: int, w: int, side: str) -> str:
        """Patch name of the boundary face ``side`` of fluid block (column c, row w)."""
        if side == "left" and c == 0:
            return "axis"
        if side == "bottom" and w == 0:
            return "ground"
        if (c == 4 and (side == "right" or (side == "top" and w == 3))) or (
            c == 3 and side == "right"
        ):
            return "outlet"
        if c == 0 and w == 4:
            return "inlet" if side == "top" else "inletWall"
        if side == "top":
            return "lip" if c == 3 else {1: "plateBottom", 3: "ceiling"}[w]
        if side == "bottom":
            return "plateTop"
        if side == "left":
            return "bodyOuter" if c == 4 else "plateEdge"
        return "bodyInner"

    def _areas(self) -> dict[str, float]:
        r, _ = self._breaks()
        return {
            "ceiling": math.pi * (r[3] ** 2 - r[1] ** 2),
            "plateBottom": math.pi * (r[2] ** 2 - r[0] ** 2),
            "plateTop": math.pi * (r[2] ** 2 - r[0] ** 2),
            "lip": math.pi * (r[4] ** 2 - r[3] ** 2),
            "ground": math.pi * (r[5] ** 2 - r[0] ** 2),
        }

    def write(self, case_dir: Path) -> None:
        grid = self.grid()
        types = self._types()
        _write_mesh(case_dir, grid, self.patch_of, types)
        functions: dict[str, Any] = {
            f"avg_{n}": foam.surface_average(n, ["p"], "areaAverage") for n in self._areas()
        }
        functions["flow_inlet"] = foam.surface_average("inlet", ["phi"], "sum")
        functions["flow_outlet"] = foam.surface_average("outlet", ["phi"], "sum")
        _common_files(case_dir, self, functions, self.method == "central", self.max_co,
                      self.relax, self._p_solver())
        if self.limit_u > 0:  # 0 disables the guard
            foam.write_limits(case_dir, u_max=self.limit_u, t_min=self.limit_t_min,
                              t_max=self.limit_t_max)
        self._write_fields(case_dir, types)

    def rom(self) -> Any:
        from podsim.forces.plenum import PlenumCushion

        return PlenumCushion(
            body_radius=self.body_radius, plate_radius=self.plate_radius,
            lateral_gap=self.lateral_gap, inlet_diameter=self.inlet_diameter,
            body_depth=self.body_depth, cavity_depth=self.cavity_depth,
        )

    def initialise(self, case_dir: Path, timeout: float) -> None:
        """Initial p and U from the ROM pressures p_b, p_c and flow (velocity capped), or
        p, U, T from the coarse-level solution (``init_level``)."""
        if self.init_level > 0:
            self._initialise_from_coarse(case_dir, timeout)
            return
        st = self.rom().evaluate(self.p_supply, self.gap, Ambient(self.p_ambient,
                                                                  self.temperature))
        pb, pc, m = float(st.pressures["body"]), float(st.pressures["cavity"]), float(
            st.mass_flow)
        c = _cell_centres(case_dir, timeout)
        x, y = c[:, 0], c[:, 1]
        rr, yy = self._breaks()
        rho = lambda p: p / (R_GAS * self.temperature)  # noqa: E731
        p = np.full(x.shape, self.p_ambient)
        u = np.zeros((x.size, 3))
        inlet = y > yy[4]
        body = (y > yy[3]) & (y <= yy[4])
        slot = (y > yy[2]) & (y <= yy[3]) & (x < rr[3])
        cavity = (y <= yy[2]) & (x < rr[3])
        land = (y <= yy[1]) & (x >= rr[3]) & (x < rr[4])
        # Inlet channel and body at the channel's static pressure p_s - rho u^2/2 (no initial
        # jump at the totalPressure inlet: a jump drives a Stokes-like velocity spike there).
        u_in = min(m / (rho(self.p_supply) * math.pi * rr[1] ** 2), self.u_cap)
        pb = max(pc, self.p_supply - 0.5 * rho(self.p_supply) * u_in**2)
        p[inlet] = pb
        u[inlet, 1] = -u_in
        p[body & (x < rr[3])] = pb
        u[body & (x < rr[3]), 0] = m / (rho(pb) * 2 * math.pi * x[body & (x < rr[3])]
                                         * self.body_depth)
        frac = (y[slot] - yy[2]) / (yy[3] - yy[2])
        p[slot] = pc + (pb - pc) * frac
        u[slot, 1] = m / (rho(pc) * 2 * math.pi * rr[2] * self.lateral_gap)
        p[cavity] = pc
        # Land: the isothermal viscous film law p^2 linear in r down to p_a at r_b (a jump
        # to p_a at the exit corner in the initial field makes the first iterations diverge).
        s = (x[land] - rr[3]) / (rr[4] - rr[3])
        p[land] = np.sqrt(pc**2 - (pc**2 - self.p_ambient**2) * s)
        u[land, 0] = 1.5 * m / (rho(p[land]) * 2 * math.pi * x[land] * self.gap)
        # Exit plenum: an outward stream at the cap. Cells at rest have no convective term
        # in the momentum diagonal and answer the first pressure correction with a
        # Stokes-like velocity spike (thousands of m/s at 100 Pa) that crashes the energy
        # equation; a moving start damps it.
        u[x >= rr[4], 0] = self.u_cap
        self._write_initial(case_dir, p, u, self._types())

    def _initialise_from_coarse(self, case_dir: Path, timeout: float) -> None:
        from scipy.spatial import cKDTree

        from podsim.cfd.openfoam.runner import run_case

        if not 1 <= self.init_level < self.level:
            raise ValueError(f"init_level must be in 1..{self.level - 1}, got {self.init_level}")
        coarse = replace(self, level=self.init_level, init_level=0,
                         iterations=self.init_iterations)
        start = time.monotonic()
        res = run_case(coarse, case_dir / "coarse", timeout)
        if res.status == "failed":
            raise RuntimeError(f"coarse initialisation (level {self.init_level}) failed: "
                               f"{res.reason}")
        src = case_dir / "coarse"
        t = foam.latest_time(src)
        if t is None:
            raise RuntimeError("coarse initialisation wrote no fields")
        fields = {n: foam.read_internal_field(src / t / n) for n in ("p", "U", "T")}
        (case_dir / "init.json").write_text(json.dumps({
            "init_status": res.status, "init_lift": res.lift,
            "init_iterations": res.iterations, "init_wall_time": time.monotonic() - start,
            "init_cells": float(coarse.grid().n_cells)}))
        c = _cell_centres(case_dir, max(1.0, timeout - (time.monotonic() - start)))
        _, idx = cKDTree(np.load(src / "cellCentres.npy")[:, :2]).query(c[:, :2])
        self._write_initial(case_dir, fields["p"][idx], fields["U"][idx], self._types(),
                            t=fields["T"][idx], cap=False)

    def extract(self, case_dir: Path) -> Outputs:
        """Lift, flows and pressures as means over the last ``window`` of the iterations."""
        pa = self.p_ambient
        areas = self._areas()
        avg = {n: self._avg(case_dir, f"avg_{n}")[1] for n in areas}
        flow_in = -foam.read_surface_values(case_dir, "flow_inlet")["sum(phi)"] * self.factor
        flow_out = foam.read_surface_values(case_dir, "flow_outlet")["sum(phi)"] * self.factor
        sign = {"ceiling": 1.0, "plateBottom": 1.0, "lip": 1.0, "plateTop": -1.0}
        n = min(len(v) for v in (*avg.values(), flow_in, flow_out))
        hist = np.zeros(n)
        for k, sg in sign.items():
            hist += sg * areas[k] * (avg[k][-n:] - pa)
        w = max(1, round(self.window * n))

        def mean(x: np.ndarray) -> float:
            return float(np.mean(x[-w:]))

        lift = mean(hist)
        extra = {"ground_force": areas["ground"] * (mean(avg["ground"]) - pa),
                 "cells": float(self.grid().n_cells), "window_iterations": float(w),
                 "lift_fluctuation": float(np.ptp(hist[-w:]) / lift)}
        extra.update(self._field_checks(case_dir))
        init = case_dir / "init.json"
        if init.exists():
            extra.update({k: (1.0 if v == "converged" else 0.0) if k == "init_status" else
                          float(v) for k, v in json.loads(init.read_text()).items()})
        return Outputs(
            lift=lift,
            mass_flow_in=mean(flow_in[-n:]),
            mass_flow_out=mean(flow_out[-n:]),
            lift_history=tuple(float(v) for v in hist),
            pressures={"body": mean(avg["ceiling"]), "cavity": mean(avg["plateBottom"]),
                       "plate_top": mean(avg["plateTop"]), "lip": mean(avg["lip"]),
                       "exit": self._exit_pressure(case_dir)},
            extra=extra,
        )

    def _field_checks(self, case_dir: Path) -> dict[str, float]:
        """Final-field indicators: max |U|, max Mach, cells at the T limits, exit Mach."""
        t = foam.latest_time(case_dir)
        cc = case_dir / "cellCentres.npy"
        if t is None or not cc.exists():
            return {}
        c = np.load(cc)
        u = foam.read_internal_field(case_dir / t / "U")
        temp = foam.read_internal_field(case_dir / t / "T")
        if u.ndim != 2 or temp.ndim != 1:
            return {}
        speed = np.linalg.norm(u, axis=1)
        mach = speed / np.sqrt(GAMMA_AIR * R_GAS * temp)
        tol = 1e-6 * self.limit_t_min
        clipped = (temp <= self.limit_t_min + tol) | (temp >= self.limit_t_max - tol)
        inside = c[:, 0] < self.body_radius
        return {"u_max": float(speed.max()), "mach_max": float(mach.max()),
                "cells_t_clipped": float(clipped.sum()),
                "cells_t_clipped_inside_body": float((clipped & inside).sum()),
                "cells_u_limited": float((speed >= self.limit_u * (1 - 1e-6)).sum())}

    def _types(self) -> dict[str, str]:
        names = self.grid().patch_names(self.patch_of)
        return {n: _PLENUM_PATCHES[n] for n in names if n not in ("back", "front")}

    def _exit_pressure(self, case_dir: Path) -> float:
        """Volume-weighted mean p of the gap cells in the last radial cell column before r_b."""
        grid = self.grid()
        r_b = self.body_radius
        width = (r_b - grid.r[3]) / grid.nr[3]  # upper bound of the last (graded) cell
        return _cell_mean(case_dir, lambda x, y: (x > r_b - 2 * width) & (x < r_b) & (y < self.gap))
