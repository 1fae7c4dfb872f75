"""Axisymmetric 5-degree wedge cases of circular cushions (MODEL.md §3c, cushion.md B2).

Two cases, one solver set-up (rhoSimpleFoam, laminar, perfect gas, ``transonic yes``,
PBiCGStab/DILU; :mod:`podsim.cfd.openfoam.foam`). Coordinates: x = radius r, y = height above the
guideway (the ground is y = 0), wedge about the y axis. Pressures absolute [Pa].

:class:`~podsim.cfd.cases.plenum_case.PlenumCase` (module :mod:`podsim.cfd.cases.plenum_case`) --
the paper's
plenum cushion, built on the shared pieces here.

:class:`ThinFilmCase` -- the centrally fed radial film of cushion.md B2 (recess r0 held at
p_s, film r0..R of gap h, exit to p_a, optional exit plenum), the closed-form-checkable
baseline: ``F = pi (R^2 - r0^2)(p_pad - p_a) + pi r0^2 (p_s - p_a)``.

Both: the inlet is ``totalPressure`` p0 = p_s (incompressible form with the local rho,
as in cushion.md), ``totalTemperature`` T; the outlet fixed p_a with ``inletOutlet`` U and T;
walls no-slip at T (isothermal walls); analytic initial fields from the reduced-order model
with the velocity capped at ``u_cap`` (needed at 100 Pa, cushion.md B3). No-slip walls: the
Knudsen number at the film exit is 0.07-0.13 at 100 Pa (slip regime), which this continuum
model does not capture.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from podsim.cfd.cases.blocks import BlockGrid, revolution_factor, scaled
from podsim.cfd.openfoam import foam
from podsim.cfd.openfoam.runner import CaseSpec, Outputs
from podsim.core.constants import GAMMA_AIR
from podsim.forces.gas import Ambient

R_GAS = 8314.47 / foam.AIR_MOL_WEIGHT  # OpenFOAM's R for the thermo file [J/(kg K)]
ANGLE = 5.0
_P = "[1 -1 -2 0 0 0 0]"
_U = "[0 1 -1 0 0 0 0]"
_T = "[0 0 0 1 0 0 0]"


def _common_files(
    case: Path, spec: _Axisym, functions: dict[str, Any], central: bool = False,
    max_co: float = 0.1, relax: float = 0.7, p_solver: dict[str, Any] | None = None,
) -> None:
    mu = Ambient(spec.p_ambient, spec.temperature).viscosity
    foam.write_air_thermo(case, mu, density_based=central)
    foam.write_laminar(case)
    if central:
        foam.write_control(case, end_iterations=spec.iterations, functions=functions,
                           application="rhoCentralFoam",
                           extra={"adjustTimeStep": False, "maxCo": max_co,
                                  "rDeltaTSmoothingCoeff": 0.02})
        foam.write_central_schemes(case)
        foam.write_central_solution(case)
        return
    foam.write_control(case, end_iterations=spec.iterations, functions=functions)
    foam.write_schemes(case)
    foam.write_solution(case, residual=spec.residual, relax_u=relax, relax_h=relax,
                        p_solver=p_solver)


def _boundary(patch_types: dict[str, str], spec: _Axisym) -> dict[str, dict[str, dict[str, Any]]]:
    """p, U, T boundary dictionaries for patch kinds inlet/outlet/wall/slip/wedge."""
    ps, pa, t = spec.p_supply, spec.p_ambient, spec.temperature
    central = getattr(spec, "method", "simple") == "central"
    kinds: dict[str, tuple[dict[str, Any], ...]] = {
        "inlet": (
            {"type": "totalPressure", "p0": foam.Raw(f"uniform {ps!r}"),
             "rho": "none" if central else "rho", "psi": "thermo:psi" if central else "none",
             "gamma": GAMMA_AIR, "value": foam.Raw(f"uniform {ps!r}")},
            {"type": "pressureInletOutletVelocity", "value": foam.Raw("uniform (0 0 0)")},
            {"type": "totalTemperature", "T0": foam.Raw(f"uniform {t!r}"), "gamma": GAMMA_AIR,
             "value": foam.Raw(f"uniform {t!r}")},
        ),
        "inlet_static": (
            {"type": "fixedValue", "value": foam.Raw(f"uniform {ps!r}")},
            {"type": "zeroGradient"},
            {"type": "fixedValue", "value": foam.Raw(f"uniform {t!r}")},
        ),
        "outlet_choked": (
            {"type": "zeroGradient"},
            {"type": "inletOutlet", "inletValue": foam.Raw("uniform (0 0 0)"),
             "value": foam.Raw("uniform (0 0 0)")},
            {"type": "inletOutlet", "inletValue": foam.Raw(f"uniform {t!r}"),
             "value": foam.Raw(f"uniform {t!r}")},
        ),
        "outlet": (
            {"type": "fixedValue", "value": foam.Raw(f"uniform {pa!r}")},
            {"type": "inletOutlet", "inletValue": foam.Raw("uniform (0 0 0)"),
             "value": foam.Raw("uniform (0 0 0)")},
            {"type": "inletOutlet", "inletValue": foam.Raw(f"uniform {t!r}"),
             "value": foam.Raw(f"uniform {t!r}")},
        ),
        "wall": (
            {"type": "zeroGradient"},
            {"type": "noSlip"},
            {"type": "fixedValue", "value": foam.Raw(f"uniform {t!r}")},
        ),
        "slip": ({"type": "zeroGradient"}, {"type": "slip"}, {"type": "zeroGradient"}),
        "wedge": ({"type": "wedge"},) * 3,
    }
    out: dict[str, dict[str, dict[str, Any]]] = {"p": {}, "U": {}, "T": {}}
    for name, kind in patch_types.items():
        if kind == "inlet" and spec.inlet == "static":
            kind = "inlet_static"
        if kind == "outlet" and getattr(spec, "exit", "dump") == "choked":
            kind = "outlet_choked"
        for f, bc in zip(("p", "U", "T"), kinds[kind], strict=True):
            out[f][name] = bc
    return out


def _write_mesh(case: Path, grid: BlockGrid, patch_of: Any, types: dict[str, str]) -> None:
    kinds = {n: ("wall" if t == "wall" else "patch") for n, t in types.items()}
    foam.write_dict(case / "system" / "blockMeshDict", "dictionary",
                    grid.block_mesh_dict(patch_of, kinds), location="system")


def _cell_mean(case: Path, select: Any) -> float:
    """Mean (weighted by r, i.e. by wedge cell volume at equal cell size) final p of a set."""
    t = foam.latest_time(case)
    cc = case / "cellCentres.npy"
    if t is None or not cc.exists():
        return math.nan
    p = foam.read_internal_field(case / t / "p")
    c = np.load(cc)
    if p.ndim == 0:
        return float(p)
    mask = select(c[:, 0], c[:, 1])
    if not mask.any():
        return math.nan
    mask &= c[:, 0] >= c[mask, 0].max() * (1.0 - 1e-9)  # the outermost cell column only
    return float(np.average(p[mask], weights=c[mask, 0]))


def _cell_centres(case: Path, timeout: float) -> np.ndarray:
    run = foam.run_utility(("postProcess", "-func", "writeCellCentres", "-time", "0"),
                           case, timeout)
    if not run.ok:
        raise RuntimeError(f"writeCellCentres failed: {run.log.read_text()[-300:]}")
    c = foam.read_internal_field(case / "0" / "C")
    np.save(case / "cellCentres.npy", c)
    for name in ("C", "Cx", "Cy", "Cz", "V"):
        (case / "0" / name).unlink(missing_ok=True)
    return np.asarray(c, dtype=np.float64)


@dataclass(frozen=True, kw_only=True)
class _Axisym(CaseSpec):
    p_supply: float
    gap: float
    p_ambient: float = 100.0
    temperature: float = 293.15
    level: int = 1
    iterations: int = 4000
    residual: float = 1e-8
    u_cap: float = 100.0
    #: "total": totalPressure p0 = p_s at the inlet; "static": fixed static p = p_s there.
    inlet: str = "total"

    def params(self) -> dict[str, Any]:
        return asdict(self)

    def _check(self) -> None:
        if not (self.p_supply > self.p_ambient > 0.0):
            raise ValueError(f"p_supply ({self.p_supply}) must exceed p_ambient "
                             f"({self.p_ambient}) > 0")
        if not self.gap > 0.0:
            raise ValueError(f"gap must be > 0 m, got {self.gap}")

    @property
    def factor(self) -> float:
        return revolution_factor(ANGLE)

    def _write_fields(self, case: Path, types: dict[str, str]) -> None:
        bc = _boundary({**types, "back": "wedge", "front": "wedge"}, self)
        foam.write_field(case / "0" / "p", _P, self.p_ambient, bc["p"])
        foam.write_field(case / "0" / "U", _U, np.zeros(3), bc["U"])
        foam.write_field(case / "0" / "T", _T, self.temperature, bc["T"])

    def _write_initial(self, case: Path, p: np.ndarray, u: np.ndarray, types: dict[str, str],
                       t: np.ndarray | None = None, cap: bool = True) -> None:
        """Per-cell initial p and U (|U| capped at ``u_cap`` unless ``cap`` is False) and,
        if given, T."""
        bc = _boundary({**types, "back": "wedge", "front": "wedge"}, self)
        speed = np.linalg.norm(u, axis=1)
        scale = np.where(speed > self.u_cap, self.u_cap / np.maximum(speed, 1e-30), 1.0)
        foam.write_field(case / "0" / "p", _P, p, bc["p"])
        foam.write_field(case / "0" / "U", _U, u * scale[:, None] if cap else u, bc["U"])
        if t is not None:
            foam.write_field(case / "0" / "T", _T, t, bc["T"])

    def _avg(self, case: Path, name: str) -> tuple[float, np.ndarray]:
        d = foam.read_surface_values(case, name)
        col = next(k for k in d if k.startswith("areaAverage"))
        return float(d[col][-1]), d[col]

    def _flow(self, case: Path, name: str) -> float:
        d = foam.read_surface_values(case, name)
        return float(d["sum(phi)"][-1]) * self.factor


#: Start-up guard limits (as the plenum case's defaults): |U| [m/s], (T_min, T_max) [K].
_GUARD_U = 800.0
_GUARD_T = (60.0, 450.0)

_FILM_PATCHES = {"inlet": "inlet", "outlet": "outlet", "pad": "wall", "ground": "wall",
                 "dumpWall": "wall"}


@dataclass(frozen=True, kw_only=True)
class ThinFilmCase(_Axisym):
    """Centrally fed radial film of cushion.md B2 (the closed-form-checkable baseline).

    Film r0..R (``recess_radius``, ``radius``) of gap h fed at r = r0 at stagnation p_s;
    base mesh (level 1) ``n_radial`` x ``n_gap`` cells, radial grading ``grading`` (fine at
    the feed); ``dump=True`` adds an exit plenum R..R+0.05 m, 20 mm high. Initial field: the
    isothermal viscous solution ``p^2 = p_s^2 - (p_s^2 - p_a^2) ln(r/r0)/ln(R/r0)`` and the
    mean velocity ``mdot/(rho 2 pi r h)`` with a parabolic profile, capped at ``u_cap``.
    """

    radius: float = 0.4
    recess_radius: float = 0.02
    n_radial: int = 50
    n_gap: int = 4
    grading: float = 8.0
    dump: bool = False
    #: Opt-in start-up guard of the plenum case (system/fvOptions: |U| <= 800 m/s,
    #: 60 K <= T <= 450 K; docs/cfd.md) for the strongly supersonic film exits of the map at
    #: large gaps; ``relax`` is the U/h under-relaxation (0.3 with the guard in the map).
    #: Both enter :meth:`params` (the cache key) only when not at their defaults.
    guard: bool = False
    relax: float = 0.7

    def params(self) -> dict[str, Any]:
        d = asdict(self)
        for name, default in (("guard", False), ("relax", 0.7)):
            if d[name] == default:
                del d[name]
        return d

    @property
    def label(self) -> str:
        return f"film-{self.p_supply / 1e3:g}kPa-{self.gap * 1e3:g}mm-L{self.level}"

    def grid(self) -> BlockGrid:
        self._check()
        nr = scaled((self.n_radial,), self.level)
        ny = scaled((self.n_gap,), self.level)
        if not self.dump:
            return BlockGrid(r=(self.recess_radius, self.radius), y=(0.0, self.gap), nr=nr,
                             ny=ny, gr=(self.grading,), fluid=frozenset({(0, 0)}), angle=ANGLE)
        return BlockGrid(
            r=(self.recess_radius, self.radius, self.radius + 0.05), y=(0.0, self.gap, 0.02),
            nr=(nr[0], scaled((10,), self.level)[0]), ny=(ny[0], scaled((10,), self.level)[0]),
            gr=(self.grading, 4.0), gy=(1.0, 8.0),
            fluid=frozenset({(0, 0), (1, 0), (1, 1)}), angle=ANGLE,
        )

    @staticmethod
    def patch_of(c: int, w: int, side: str) -> str:
        if c == 0 and side == "left":
            return "inlet"
        if side == "bottom":
            return "ground"
        if c == 0 and side == "top":
            return "pad"
        if side == "left":
            return "dumpWall"
        return "outlet"

    def _types(self) -> dict[str, str]:
        names = self.grid().patch_names(self.patch_of)
        return {n: _FILM_PATCHES[n] for n in names if n not in ("back", "front")}

    def write(self, case_dir: Path) -> None:
        _write_mesh(case_dir, self.grid(), self.patch_of, self._types())
        functions: dict[str, Any] = {
            "avg_pad": foam.surface_average("pad", ["p"], "areaAverage"),
            "flow_inlet": foam.surface_average("inlet", ["phi"], "sum"),
            "flow_outlet": foam.surface_average("outlet", ["phi"], "sum"),
        }
        _common_files(case_dir, self, functions, relax=self.relax)
        if self.guard:
            foam.write_limits(case_dir, u_max=_GUARD_U, t_min=_GUARD_T[0], t_max=_GUARD_T[1])
        self._write_fields(case_dir, self._types())

    def initialise(self, case_dir: Path, timeout: float) -> None:
        c = _cell_centres(case_dir, timeout)
        x, y = c[:, 0], c[:, 1]
        r0, big_r, ps, pa = self.recess_radius, self.radius, self.p_supply, self.p_ambient
        mu = Ambient(pa, self.temperature).viscosity
        rt = R_GAS * self.temperature
        s = np.clip(np.log(np.maximum(x, r0) / r0) / math.log(big_r / r0), 0.0, 1.0)
        p = np.sqrt(ps**2 - (ps**2 - pa**2) * s)
        film = (x <= big_r) & (y <= self.gap)
        p = np.where(film, p, pa)
        m = math.pi * self.gap**3 * (ps**2 - pa**2) / (12 * mu * rt * math.log(big_r / r0))
        u = np.zeros((x.size, 3))
        prof = 6.0 * (y / self.gap) * (1.0 - y / self.gap)
        u[film, 0] = (m / (p[film] / rt * 2 * math.pi * x[film] * self.gap)) * prof[film]
        self._write_initial(case_dir, p, u, self._types())

    def extract(self, case_dir: Path) -> Outputs:
        pa, ps = self.p_ambient, self.p_supply
        r0, big_r = self.recess_radius, self.radius
        last, hist = self._avg(case_dir, "avg_pad")
        f_hist = math.pi * (big_r**2 - r0**2) * (hist - pa) + math.pi * r0**2 * (ps - pa)
        return Outputs(
            lift=float(f_hist[-1]),
            mass_flow_in=-self._flow(case_dir, "flow_inlet"),
            mass_flow_out=self._flow(case_dir, "flow_outlet"),
            lift_history=tuple(float(v) for v in f_hist),
            pressures={"pad": last, "exit": _cell_mean(
                case_dir, lambda x, y: (x < big_r) & (y < self.gap))},
            extra={"cells": float(self.grid().n_cells), **self._guard_checks(case_dir)},
        )

    def _guard_checks(self, case_dir: Path) -> dict[str, float]:
        """With the guard: cells of the final field at the |U| or T limits (in the film
        r < R and in all), the maximum |U| and the minimum T."""
        t = foam.latest_time(case_dir)
        cc = case_dir / "cellCentres.npy"
        if not self.guard or t is None or not cc.exists():
            return {}
        u = foam.read_internal_field(case_dir / t / "U")
        temp = foam.read_internal_field(case_dir / t / "T")
        if u.ndim != 2 or temp.ndim != 1:
            return {}
        speed = np.linalg.norm(u, axis=1)
        film = np.load(cc)[:, 0] < self.radius
        clipped = (temp <= _GUARD_T[0] * (1 + 1e-6)) | (temp >= _GUARD_T[1] * (1 - 1e-6))
        limited = speed >= _GUARD_U * (1 - 1e-6)
        return {"u_max": float(speed.max()), "t_min": float(temp.min()),
                "cells_t_clipped": float(clipped.sum()),
                "cells_t_clipped_in_film": float((clipped & film).sum()),
                "cells_u_limited": float(limited.sum())}
