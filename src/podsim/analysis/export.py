"""Write time responses to NetCDF and CSV.

NetCDF is written with xarray's ``scipy`` engine (netCDF-3 64-bit offset, float64), which needs
no library beyond scipy. Several runs go in one file along a ``maneuver`` dimension; each run's
provenance attributes become variables along it. CSV is one wide table per run with the unit of
every column in brackets.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Any

import numpy as np

#: Per-run attributes that differ between runs, kept as variables along ``maneuver``.
RUN_ATTRS = ("profile", "direction", "mean_accel_m_s2", "duration_s", "solver", "settings",
             "profile_settings")


def combine(runs: dict[str, Any]) -> Any:
    """One Dataset of several runs of the same model on the same time grid."""
    import xarray as xr

    names = list(runs)
    first = runs[names[0]]
    for name in names[1:]:
        if not np.array_equal(runs[name]["time"].values, first["time"].values):
            raise ValueError(f"run '{name}' has another time grid than '{names[0]}'")
    parts = []
    for name in names:
        ds = runs[name]
        extra = {a: ((), ds.attrs[a]) for a in RUN_ATTRS if a in ds.attrs}
        part = ds.assign(extra)
        part.attrs = {}
        parts.append(part)
    out = xr.concat(parts, dim=xr.DataArray(names, dims="maneuver", name="maneuver"),
                    data_vars="all", coords="minimal", compat="equals")
    out.attrs = {k: v for k, v in first.attrs.items() if k not in RUN_ATTRS}
    return out


def to_netcdf(ds: Any, path: Path) -> Path:
    """Write ``ds`` to ``path`` (NetCDF-3, float64) through a temporary file."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        ds.to_netcdf(tmp, engine="scipy")
        tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def csv_text(ds: Any) -> str:
    """One run as a wide CSV table: time, the profile, every DOF (displacement, velocity,
    acceleration, quasi-static, dynamic), every gap and every element force."""
    columns: list[tuple[str, np.ndarray]] = [
        ("time [s]", ds["time"].values),
        ("profile_accel [m/s^2]", ds["profile_accel"].values),
        ("profile_speed [m/s]", ds["profile_speed"].values),
    ]
    for i, (dof, unit) in enumerate(zip(ds["dof"].values, ds["dof_unit"].values, strict=True)):
        for var, suffix, u in (("displacement", "", unit), ("velocity", "_velocity", f"{unit}/s"),
                               ("acceleration", "_acceleration", f"{unit}/s^2"),
                               ("quasi_static", "_quasi_static", unit),
                               ("dynamic", "_dynamic", unit)):
            columns.append((f"{dof}{suffix} [{u}]", ds[var].values[:, i]))
    for i, name in enumerate(ds["gap_element"].values):
        columns.append((f"gap_{name} [m]", ds["gap"].values[:, i]))
    for i, name in enumerate(ds["element"].values):
        columns.append((f"force_{name} [N]", ds["force"].values[:, i]))
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow([c[0] for c in columns])
    data = np.column_stack([c[1] for c in columns])
    writer.writerows([[repr(float(v)) for v in row] for row in data])
    return buf.getvalue()
