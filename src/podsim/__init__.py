"""podsim: levitation and vibration dynamics of hybrid-levitation hyperloop pods.

The public API, imported on first use (``import podsim`` itself stays cheap). Every function
accepts what a user naturally has: a preset name, a TOML file, an intent or an explicit design
(and, where a model is wanted, an equilibrium or a model).

- designs: :func:`load`, :func:`save`, :func:`validate`, :func:`size`, :func:`explicit`,
  :func:`sizing_report`;
- statics: :func:`solve_equilibrium`, :func:`speed_envelope` (lift-off speed);
- models: :func:`linear_model` (``"3dof"``, ``"4dof"``, ``"7dof"``), :func:`nonlinear_model`,
  :func:`modes`;
- maneuvers: the :mod:`podsim.maneuvers` module (``constant``, ``linear``, ``scurve``,
  ``table``, ...), :func:`simulate` (a labelled ``xarray.Dataset``), :func:`measures`,
  :func:`simulate_batch` (many maneuvers and designs at once, per-run measures),
  :func:`compare_speed_models` (fixed against speed-varying EDS over long maneuvers);
- guideway irregularity: the :mod:`podsim.guideway` module (spectra ``"fra-1"`` ..
  ``"german-high"``, :func:`realise`, :func:`read_profile`), :func:`track_response` (time
  response to a rough guideway), :func:`frequency_response` (transmissibility from the
  guideway and the maneuver load), :func:`track_statistics` (output PSDs and rms);
- stability across the speed range: :func:`stability` (critical speeds, hybrid and
  EDS-only);
- checks and the main job: :func:`run_verification` (MuJoCo and sympy), :func:`check` (is
  the pod fit to run?), :func:`run_study`;
- design sweeps: :func:`load_spec` and :func:`sweep_spec` (a sweep's specification),
  :func:`run_sweep`, :func:`resume_sweep`, :func:`sweep_status` (the points measured into a
  Zarr store, locally or on Dask), :func:`optimize` (the best design, judged by the check).

(The names differ from the subpackages ``podsim.equilibrium``, ``podsim.verify`` and
``podsim.study`` on purpose: an imported submodule would shadow a function of the same name.)

Errors: :class:`DesignError` (a design's content), :class:`ArgumentError` (a function's or a
command's argument), :class:`SolverError` (a solve that failed).
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

from podsim.core.provenance import podsim_version

__version__ = podsim_version()

_API: dict[str, tuple[str, str | None]] = {
    "load": ("podsim.api", "load"),
    "save": ("podsim.design.io", "save"),
    "validate": ("podsim.api", "validate"),
    "size": ("podsim.api", "size"),
    "explicit": ("podsim.api", "explicit"),
    "sizing_report": ("podsim.api", "sizing_report"),
    "solve_equilibrium": ("podsim.api", "solve_equilibrium"),
    "linear_model": ("podsim.api", "linear_model"),
    "nonlinear_model": ("podsim.api", "nonlinear_model"),
    "modes": ("podsim.api", "modes"),
    "speed_envelope": ("podsim.api", "speed_envelope"),
    "simulate": ("podsim.api", "simulate"),
    "simulate_batch": ("podsim.api", "simulate_batch"),
    "measures": ("podsim.analysis.measures", "measures"),
    "run_verification": ("podsim.api", "run_verification"),
    "run_study": ("podsim.study", "run_study"),
    "check": ("podsim.api", "check"),
    # speed-varying EDS during maneuvers
    "compare_speed_models": ("podsim.api", "compare_speed_models"),
    # guideway irregularity: spectra and profiles (podsim.guideway) and the pod's response
    "track_response": ("podsim.api", "track_response"),
    "frequency_response": ("podsim.api", "frequency_response"),
    "track_statistics": ("podsim.api", "track_statistics"),
    "realise": ("podsim.guideway", "realise"),
    "read_profile": ("podsim.guideway", "read_profile"),
    "TrackProfile": ("podsim.guideway", "TrackProfile"),
    # design sweeps, sensitivity and optimisation (the "sweep" extra)
    "load_spec": ("podsim.sweep.spec", "load_spec"),
    "sweep_spec": ("podsim.sweep.spec", "sweep_spec"),
    "run_sweep": ("podsim.sweep.jobs", "run_sweep"),
    "resume_sweep": ("podsim.sweep.jobs", "resume_sweep"),
    "sweep_status": ("podsim.sweep.jobs", "sweep_status"),
    "optimize": ("podsim.sweep.jobs", "run_optimize"),
    # stability across the speed range
    "stability": ("podsim.api", "stability"),
    "LinearModel": ("podsim.models.linear", "LinearModel"),
    "Design": ("podsim.design.schema", "Design"),
    "Intent": ("podsim.design.intent", "Intent"),
    "DesignError": ("podsim.core.errors", "DesignError"),
    "ArgumentError": ("podsim.core.errors", "ArgumentError"),
    "SolverError": ("podsim.core.errors", "SolverError"),
}

__all__ = ["__version__", "guideway", "maneuvers", *_API]


def __getattr__(name: str) -> Any:
    if name in ("maneuvers", "guideway"):  # real modules: podsim/maneuvers.py, guideway/
        return import_module(f"podsim.{name}")
    if name in _API:
        module, attr = _API[name]
        return getattr(import_module(module), str(attr))
    raise AttributeError(f"module 'podsim' has no attribute {name!r}")
