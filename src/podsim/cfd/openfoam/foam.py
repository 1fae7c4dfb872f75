"""Generic OpenFOAM case I/O (no physics beyond the stated solver settings).

Stable API (shared by the axisymmetric and the 3-D cases; extend, do not change):

- :func:`foam_format` / :func:`write_dict` -- Python values to OpenFOAM dictionary syntax
  (dict -> ``{}`` block, list/tuple -> ``( )`` list, bool -> ``yes``/``no``, :class:`Raw` verbatim).
- :func:`write_field` -- a ``0/`` field file with a uniform or per-cell internal field.
- :func:`write_air_thermo`, :func:`write_laminar`, :func:`write_control`, :func:`write_schemes`,
  :func:`write_solution` -- the rhoSimpleFoam settings measured to converge on this machine
  (cushion.md B2): laminar, perfect gas, ``transonic yes``, PBiCGStab/DILU for p.
- :func:`run_utility` -- run an OpenFOAM binary in a case with the bashrc environment and a
  wall-time limit (the process group is killed on timeout).
- :func:`parse_log` -- per-iteration initial residuals, the "SIMPLE solution converged" flag and
  the first fatal error of a solver log.
- :func:`read_surface_values`, :func:`read_internal_field`, :func:`latest_time` -- results.

Running and parsing live in :mod:`podsim.cfd.openfoam.foam_run` and are re-exported here.

Conventions: SI units; pressures absolute [Pa]; OpenFOAM's ``p`` of a compressible solver is
the absolute static pressure and ``phi`` the mass flux [kg/s] through a face.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from podsim.cfd.openfoam.foam_run import (
    BASHRC,
    LogSummary,
    UtilityRun,
    foam_version,
    have_openfoam,
    latest_time,
    parse_log,
    read_internal_field,
    read_surface_values,
    run_utility,
)

FloatArray = NDArray[np.float64]
#: Air as in cushion.md B2 (Cp, molar mass, viscosity, Prandtl number); R = 8314.47/28.96.
AIR_CP = 1005.0
AIR_MOL_WEIGHT = 28.96
AIR_PRANDTL = 0.71

__all__ = [
    "BASHRC",
    "LogSummary",
    "Raw",
    "UtilityRun",
    "foam_format",
    "foam_version",
    "have_openfoam",
    "latest_time",
    "parse_log",
    "read_internal_field",
    "read_surface_values",
    "run_utility",
    "surface_average",
    "write_air_thermo",
    "write_central_schemes",
    "write_central_solution",
    "write_control",
    "write_dict",
    "write_field",
    "write_laminar",
    "write_limits",
    "write_schemes",
    "write_solution",
]


@dataclass(frozen=True)
class Raw:
    """Text written verbatim into a dictionary (e.g. ``Raw("uniform (0 0 0)")``)."""

    text: str


# --------------------------------------------------------------------------------------------
# dictionaries
# --------------------------------------------------------------------------------------------
def _scalar(value: Any) -> str:
    if isinstance(value, Raw):
        return value.text
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int | np.integer):
        return str(int(value))
    if isinstance(value, float | np.floating):
        f = float(value)
        if not math.isfinite(f):
            raise ValueError(f"cannot write a non-finite number ({f}) to an OpenFOAM dictionary")
        return repr(f)
    if isinstance(value, str):
        return value
    raise TypeError(f"cannot write {type(value).__name__} to an OpenFOAM dictionary")


def foam_format(body: Mapping[str, Any], indent: int = 0) -> str:
    """OpenFOAM dictionary text of ``body`` (keys in insertion order).

    Values: Mapping -> sub-dictionary, list/tuple -> ``(a b c)`` (nested lists allowed),
    bool -> yes/no, int/float -> number (``repr``, so round-trips exactly), str or
    :class:`Raw` -> verbatim, ``None`` -> a bare keyword (``key;``).
    """
    pad = "    " * indent
    lines: list[str] = []
    for key, value in body.items():
        if isinstance(value, Mapping):
            lines.append(f"{pad}{key}\n{pad}{{")
            lines.append(foam_format(value, indent + 1))
            lines.append(f"{pad}}}")
        elif value is None:
            lines.append(f"{pad}{key};")
        else:
            lines.append(f"{pad}{key:<16} {_value(value)};")
    return "\n".join(line for line in lines if line)


def _value(value: Any) -> str:
    if isinstance(value, list | tuple):
        return "(" + " ".join(_value(v) for v in value) + ")"
    return _scalar(value)


def _header(foam_class: str, obj: str, location: str | None) -> str:
    loc = f'    location    "{location}";\n' if location else ""
    return (
        "FoamFile\n{\n    version     2.0;\n    format      ascii;\n"
        f"    class       {foam_class};\n{loc}    object      {obj};\n}}\n"
    )


def write_dict(
    path: Path | str,
    foam_class: str,
    body: Mapping[str, Any] | str,
    *,
    location: str | None = None,
) -> Path:
    """Write an OpenFOAM file: FoamFile header (``object`` = file name) then ``body``.

    ``body`` is a mapping (formatted by :func:`foam_format`) or ready text. Parent
    directories are created. Returns the path.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    text = body if isinstance(body, str) else foam_format(body)
    path.write_text(_header(foam_class, path.name, location) + "\n" + text + "\n")
    return path


def write_field(
    path: Path | str,
    dimensions: str,
    internal: float | Sequence[float] | NDArray[Any],
    boundary: Mapping[str, Mapping[str, Any]],
) -> Path:
    """Write a ``0/`` field: scalar if ``internal`` is a float or 1-D array, vector if (3,)/(n, 3).

    ``dimensions`` is OpenFOAM's ``[kg m s K mol A cd]`` text, e.g. ``"[1 -1 -2 0 0 0 0]"``.
    A per-cell array gives ``nonuniform List<scalar|vector>`` in cell order.
    """
    arr = np.asarray(internal, dtype=np.float64)
    vector = arr.shape == (3,) or (arr.ndim == 2 and arr.shape[1] == 3)
    if arr.ndim == 0:
        text = f"uniform {_scalar(float(arr))}"
    elif arr.shape == (3,):
        text = "uniform (" + " ".join(repr(float(v)) for v in arr) + ")"
    elif vector:
        rows = "\n".join(f"({r[0]:.9g} {r[1]:.9g} {r[2]:.9g})" for r in arr)
        text = f"nonuniform List<vector>\n{len(arr)}\n(\n{rows}\n)"
    elif arr.ndim == 1:
        rows = "\n".join(f"{v:.9g}" for v in arr)
        text = f"nonuniform List<scalar>\n{len(arr)}\n(\n{rows}\n)"
    else:
        raise ValueError(f"internal field must be scalar, (3,), (n,) or (n, 3), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{Path(path).name}: the internal field has non-finite values")
    body = (
        f"dimensions      {dimensions};\n\ninternalField   {text};\n\n"
        f"boundaryField\n{{\n{foam_format(dict(boundary), 1)}\n}}"
    )
    return write_dict(path, "volVectorField" if vector else "volScalarField", body, location="0")


# --------------------------------------------------------------------------------------------
# shared case files (cushion.md B2 settings)
# --------------------------------------------------------------------------------------------
def write_air_thermo(case: Path, viscosity: float, *, density_based: bool = False) -> None:
    """constant/thermophysicalProperties: perfect gas, hConst, constant mu.

    Air with Cp = 1005 J/(kg K), M = 28.96 kg/kmol (R = 287.1 J/(kg K)), Pr = 0.71 and the
    given dynamic viscosity [Pa s] (the caller passes Sutherland's value at the wall
    temperature, :attr:`podsim.forces.gas.Ambient.viscosity`). ``heRhoThermo`` with
    sensible enthalpy for rhoSimpleFoam; ``density_based=True``: ``hePsiThermo`` with
    sensible internal energy for rhoCentralFoam.
    """
    write_dict(
        case / "constant" / "thermophysicalProperties",
        "dictionary",
        {
            "thermoType": {
                "type": "hePsiThermo" if density_based else "heRhoThermo",
                "mixture": "pureMixture",
                "transport": "const",
                "thermo": "hConst",
                "equationOfState": "perfectGas",
                "specie": "specie",
                "energy": "sensibleInternalEnergy" if density_based else "sensibleEnthalpy",
            },
            "mixture": {
                "specie": {"molWeight": AIR_MOL_WEIGHT},
                "thermodynamics": {"Cp": AIR_CP, "Hf": 0.0},
                "transport": {"mu": viscosity, "Pr": AIR_PRANDTL},
            },
        },
        location="constant",
    )


def write_laminar(case: Path) -> None:
    """constant/turbulenceProperties with ``simulationType laminar``."""
    write_dict(
        case / "constant" / "turbulenceProperties",
        "dictionary",
        {"simulationType": "laminar"},
        location="constant",
    )


def write_control(
    case: Path,
    *,
    end_iterations: int,
    functions: Mapping[str, Mapping[str, Any]] | None = None,
    application: str = "rhoSimpleFoam",
    extra: Mapping[str, Any] | None = None,
) -> None:
    """system/controlDict for a steady run of ``end_iterations`` SIMPLE iterations.

    Fields are written only at the end (or when residualControl stops the run); function
    objects (e.g. from :func:`surface_average`) run every iteration. ``extra`` entries are
    added at the top level (e.g. ``maxCo`` for a local-time-stepping solver).
    """
    body: dict[str, Any] = {
        "application": application,
        "startFrom": "startTime",
        "startTime": 0,
        "stopAt": "endTime",
        "endTime": end_iterations,
        "deltaT": 1,
        "writeControl": "timeStep",
        "writeInterval": end_iterations,
        "purgeWrite": 0,
        "writeFormat": "ascii",
        "writePrecision": 10,
        "writeCompression": "off",
        "timeFormat": "general",
        "timePrecision": 8,
        "runTimeModifiable": False,
        **(extra or {}),
    }
    if functions:
        body["functions"] = dict(functions)
    write_dict(case / "system" / "controlDict", "dictionary", body, location="system")


def surface_average(patch: str, fields: Sequence[str], operation: str) -> dict[str, Any]:
    """A ``surfaceFieldValue`` function object on one patch, written every iteration.

    ``operation``: ``areaAverage`` (area-weighted mean), ``sum`` (e.g. of ``phi``: the mass
    flow [kg/s] through the patch of the computational domain, positive outward).
    """
    return {
        "type": "surfaceFieldValue",
        "libs": ["libfieldFunctionObjects.so"],
        "log": False,
        "writeControl": "timeStep",
        "writeInterval": 1,
        "writeFields": False,
        "regionType": "patch",
        "name": patch,
        "operation": operation,
        "fields": list(fields),
    }


def write_schemes(case: Path) -> None:
    """system/fvSchemes of cushion.md B2: steady, linearUpwind U, upwind h/K/p convection."""
    write_dict(
        case / "system" / "fvSchemes",
        "dictionary",
        {
            "ddtSchemes": {"default": "steadyState"},
            "gradSchemes": {"default": "Gauss linear"},
            "divSchemes": {
                "default": "none",
                "div(phi,U)": "bounded Gauss linearUpwind grad(U)",
                "div(phi,h)": "bounded Gauss upwind",
                "div(phi,e)": "bounded Gauss upwind",
                "div(phi,K)": "bounded Gauss upwind",
                "div(phid,p)": "Gauss upwind",
                "div(phi,Ekp)": "bounded Gauss upwind",
                "div(((rho*nuEff)*dev2(T(grad(U)))))": "Gauss linear",
            },
            "laplacianSchemes": {"default": "Gauss linear corrected"},
            "interpolationSchemes": {"default": "linear"},
            "snGradSchemes": {"default": "corrected"},
        },
        location="system",
    )


def write_solution(
    case: Path,
    *,
    residual: float = 1e-8,
    relax_u: float = 0.7,
    relax_h: float = 0.7,
    p_min_factor: float = 0.05,
    p_max_factor: float = 2.0,
    non_orthogonal_correctors: int = 0,
    p_solver: Mapping[str, Any] | None = None,
) -> None:
    """system/fvSolution of cushion.md B2 (the settings that converged here).

    ``non_orthogonal_correctors`` > 0 for meshes with skewed cells (the 3-D square eighth).
    ``p_solver`` entries replace or extend the p solver's dictionary (e.g. ``maxIter``,
    ``relTol``, or another ``solver``/``preconditioner``; a value None removes the entry).

    PBiCGStab/DILU for p (GAMG broke down on the transonic matrix), SIMPLE ``consistent yes``,
    ``transonic yes``, p bounded to [pMinFactor, pMaxFactor] x its initial range, residual
    control on p and h only (the wedge's out-of-plane U residual stays ~1e-2).
    """
    write_dict(
        case / "system" / "fvSolution",
        "dictionary",
        {
            "solvers": {
                "p": {k: v for k, v in {
                    "solver": "PBiCGStab",
                    "preconditioner": "DILU",
                    "tolerance": 1e-12,
                    "relTol": 0.001,
                    **(p_solver or {}),
                }.items() if v is not None},  # None removes an entry
                '"(U|h|e)"': {
                    "solver": "PBiCGStab",
                    "preconditioner": "DILU",
                    "tolerance": 1e-10,
                    "relTol": 0.01,
                },
            },
            "SIMPLE": {
                "nNonOrthogonalCorrectors": non_orthogonal_correctors,
                "consistent": True,
                "transonic": True,
                "pMinFactor": p_min_factor,
                "pMaxFactor": p_max_factor,
                "residualControl": {"p": residual, "h": residual},
            },
            "relaxationFactors": {
                "fields": {"p": 1, "rho": 1},
                "equations": {"U": relax_u, "h": relax_h, "e": relax_h},
            },
        },
        location="system",
    )


def write_central_schemes(case: Path) -> None:
    """system/fvSchemes for rhoCentralFoam: local time stepping (``localEuler``), Kurganov-
    Tadmor central fluxes with vanLeer reconstruction of rho, U, T (the settings of the
    OpenFOAM tutorial ``rhoCentralFoam/biconic25-55Run35``)."""
    write_dict(
        case / "system" / "fvSchemes",
        "dictionary",
        {
            "fluxScheme": "Kurganov",
            "ddtSchemes": {"default": "localEuler"},
            "gradSchemes": {"default": "Gauss linear"},
            "divSchemes": {"default": "none", "div(tauMC)": "Gauss linear"},
            "laplacianSchemes": {"default": "Gauss linear corrected"},
            "interpolationSchemes": {
                "default": "linear",
                "reconstruct(rho)": "vanLeer",
                "reconstruct(U)": "vanLeerV",
                "reconstruct(T)": "vanLeer",
            },
            "snGradSchemes": {"default": "corrected"},
        },
        location="system",
    )


def write_central_solution(case: Path) -> None:
    """system/fvSolution for rhoCentralFoam: explicit conserved variables (``diagonal``),
    implicit viscous corrections of U and e (Gauss-Seidel)."""
    smooth = {"solver": "smoothSolver", "smoother": "GaussSeidel", "nSweeps": 2,
              "tolerance": 1e-9}
    write_dict(
        case / "system" / "fvSolution",
        "dictionary",
        {
            "solvers": {
                '"(rho|rhoU|rhoE)"': {"solver": "diagonal"},
                "U": {**smooth, "relTol": 0.01},
                "e": {**smooth, "relTol": 0.1},
            },
        },
        location="system",
    )


def write_limits(case: Path, *, u_max: float, t_min: float, t_max: float) -> None:
    """system/fvOptions clipping |U| <= u_max [m/s] and t_min <= T <= t_max [K] each iteration.

    A start-up guard (``limitVelocity``, ``limitTemperature``): the first SIMPLE iterations of
    a large, nearly stagnant plenum at 100 Pa answer the pressure correction with velocity
    spikes of thousands of m/s that crash the energy equation. Whether a limit is still active
    in the final field must be checked and reported (it is, by the plenum case).
    """
    write_dict(
        case / "system" / "fvOptions",
        "dictionary",
        {
            "limitU": {"type": "limitVelocity", "active": True, "selectionMode": "all",
                       "max": u_max},
            "limitT": {"type": "limitTemperature", "active": True, "selectionMode": "all",
                       "min": t_min, "max": t_max},
        },
        location="system",
    )
