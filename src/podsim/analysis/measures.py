"""Measures of a maneuver response (issue 4): peaks, dynamic peaks, settling, touchdown margin.

For each DOF signal q(t) of a run (:func:`podsim.analysis.timeresponse.simulate`):

* ``peak``: max_t |q(t)|.
* ``dynamic_peak``: max_t |q_dyn(t)|, where q_dyn = q - q_qs - q_rigid is the part of the
  motion the quasi-static response q_qs = K^+ b a(t) does not explain (rigid modes excluded).
  (None for a nonlinear run where the load has no static balance at some instant).
* ``settling_time_s``: the time after which |q_dyn| stays within ``fraction`` (5 %) of its own
  peak for the rest of the run: the time of the last sample above that band. A signal that is
  still outside the band at the end of the run has not settled (None). A signal with no
  dynamic part at all (below ``floor`` x the largest dynamic peak of the same unit) settles at 0.
* ``min_cushion_gap_m`` / ``min_magnet_gap_m``: the smallest gap of any cushion / magnet array
  over the run, the touchdown margin (negative would mean contact: the linear model does not
  know about contact, so a negative value is reported as it is and flagged).

A nonlinear run that touches down (its gap reaches 1 um, ``touchdown_time_s`` in its
attributes) stops there: its later samples are NaN, its signals count as not settled, and
its smallest gap is that floor.

Keys are ``<dof>_<unit>`` (``body_heave_m``, ``body_pitch_rad``), as ``summary.json`` lists them.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from podsim.models.nonlinear import TOUCHDOWN_GAP

#: Settling band, as a share of the signal's own dynamic peak (issue 4).
FRACTION = 0.05
#: Below this share of the largest dynamic peak of the same unit a signal counts as still.
FLOOR = 1e-9


def key(dof: str, unit: str) -> str:
    """The summary key of a DOF: ``body_heave`` in m -> ``body_heave_m``."""
    return f"{dof}_{unit}"


def measures(ds: Any, fraction: float = FRACTION, floor: float = FLOOR) -> dict[str, Any]:
    """Peak, dynamic peak and settling time per DOF and the minimum gaps of one run."""
    t = ds["time"].values
    keys = [key(str(d), str(u)) for d, u in zip(ds["dof"].values, ds["dof_unit"].values,
                                               strict=True)]
    units = [str(u) for u in ds["dof_unit"].values]
    q = ds["displacement"].values
    dyn = ds["dynamic"].values
    stopped = float(ds.attrs.get("touchdown_time_s", np.nan))
    ran = ~np.isnan(q[:, 0])
    q, dyn, t = q[ran], dyn[ran], t[ran]
    peak = np.abs(q).max(axis=0)
    # A nonlinear run's quasi-static part is NaN where no static balance exists (the load
    # would close a gap even without dynamics): its dynamic part is undefined there.
    defined = ~np.isnan(dyn)
    dyn_abs = np.where(defined, np.abs(np.nan_to_num(dyn)), 0.0)
    dyn_peak = dyn_abs.max(axis=0)
    undefined = ~defined.all(axis=0)
    largest = {u: max(dyn_peak[i] for i in range(len(units)) if units[i] == u) for u in units}
    settling: dict[str, float | None] = {}
    for i, name in enumerate(keys):
        if undefined[i]:
            settling[name] = None
            continue
        if dyn_peak[i] <= floor * largest[units[i]] or dyn_peak[i] == 0.0:
            settling[name] = 0.0
            continue
        outside = np.flatnonzero(np.abs(dyn[:, i]) > fraction * dyn_peak[i])
        last = int(outside[-1])
        unsettled = last == t.size - 1 or np.isfinite(stopped)
        settling[name] = None if unsettled else float(t[last])
    gap = ds["gap"].values[ran]
    kinds = [str(k) for k in ds["gap_kind"].values]
    names = [str(n) for n in ds["gap_element"].values]
    cushion = [i for i, k in enumerate(kinds) if k == "cushion"]
    magnet = [i for i, k in enumerate(kinds) if k in ("eds", "magnet")]
    mins = {}
    for label, cols in (("min_cushion_gap_m", cushion), ("min_magnet_gap_m", magnet)):
        value = float(gap[:, cols].min()) if cols else None
        hit = str(ds.attrs.get("touchdown_element", ""))
        if np.isfinite(stopped) and hit in names and names.index(hit) in cols:
            value = min(value if value is not None else TOUCHDOWN_GAP, TOUCHDOWN_GAP)
        mins[label] = value
    result: dict[str, Any] = {
        "peak": dict(zip(keys, peak.tolist(), strict=True)),
        "dynamic_peak": {k: None if undefined[i] else float(dyn_peak[i])
                         for i, k in enumerate(keys)},
        "settling_time_s": settling,
        **mins,
        "settling_fraction": fraction,
        "touchdown_time_s": stopped if np.isfinite(stopped) else None,
    }
    result["touchdown"] = bool(np.isfinite(stopped)) or any(
        v is not None and v <= 0.0 for v in (mins["min_cushion_gap_m"],
                                             mins["min_magnet_gap_m"]))
    return result
