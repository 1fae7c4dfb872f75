"""podsim: levitation and vibration dynamics of hybrid-levitation hyperloop pods.

The public API, imported on first use (``import podsim`` itself stays cheap):

- :func:`load` a preset or TOML file, :func:`size` an intent into a design,
- :func:`sizing_report` of a design, :func:`solve_equilibrium` (static trim, linearised elements),
- :func:`linear_model` (a "3dof", "4dof" or "7dof" view with M, C, K, b and labels) and its
  :func:`modes`,
- maneuver profiles (:data:`maneuvers`: ``constant``, ``linear``, ``scurve``, ``table``, ...),
  :func:`simulate` (the labelled time response, an ``xarray.Dataset``) and its
  :func:`measures`.
"""

from __future__ import annotations

from importlib import import_module
from importlib.metadata import PackageNotFoundError, version
from typing import Any

try:
    __version__ = version("podsim")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"

_API: dict[str, tuple[str, str | None]] = {
    "load": ("podsim.design.io", "load"),
    "save": ("podsim.design.io", "save"),
    "size": ("podsim.sizing", "size"),
    "sizing_report": ("podsim.sizing", "report"),
    "solve_equilibrium": ("podsim.equilibrium", "solve"),
    "linear_model": ("podsim.models.views", "build"),
    "modes": ("podsim.analysis.modal", "modes"),
    "simulate": ("podsim.analysis.timeresponse", "simulate"),
    "measures": ("podsim.analysis.measures", "measures"),
    "maneuvers": ("podsim.analysis.maneuvers", None),
    "LinearModel": ("podsim.models.linear", "LinearModel"),
    "Design": ("podsim.design.schema", "Design"),
    "Intent": ("podsim.design.intent", "Intent"),
    "DesignError": ("podsim.errors", "DesignError"),
}

__all__ = ["__version__", *_API]


def __getattr__(name: str) -> Any:
    if name in _API:
        module, attr = _API[name]
        if attr is None:  # a module of the API
            return import_module(module)
        return getattr(import_module(module), attr)
    raise AttributeError(f"module 'podsim' has no attribute {name!r}")
