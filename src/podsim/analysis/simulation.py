"""One maneuver run from a design: model, time response, measures, and what to write.

Shared by ``podsim simulate`` and the study. The run's summary entry has the keys issue 4 asks
for in ``summary.json`` (``name``, ``direction``, ``profile``, ``mean_accel_m_s2`` (signed:
negative when braking), ``duration_s``, ``peak``, ``dynamic_peak``, ``settling_time_s``,
``min_cushion_gap_m``, ``min_magnet_gap_m``) and a few more: the profile's peak and jerk, the
touchdown flag and the touchdown-free mean acceleration.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from podsim.analysis.maneuvers import Profile
from podsim.analysis.measures import measures
from podsim.analysis.timeresponse import simulate
from podsim.models.linear import LinearModel
from podsim.models.nonlinear import NonlinearModel


def run(model: LinearModel | NonlinearModel, profile: Profile, t_end: float | None = None,
        dt: float | None = None, solver: str | None = None) -> tuple[Any, dict[str, Any]]:
    """(labelled response, summary entry) of ``model`` under ``profile``."""
    ds = simulate(model, profile, t_end=t_end, dt=dt, solver=solver)
    return ds, entry(ds, profile)


def entry(ds: Any, profile: Profile) -> dict[str, Any]:
    """The summary entry of a run (see the module docstring)."""
    found = measures(ds)
    # The scaling argument holds for the linear model only.
    limit = (None, None) if ds.attrs.get("nonlinear") else touchdown_free_scale(ds)
    mean = profile.mean
    return {
        "name": profile.name,
        "direction": profile.direction,
        "profile": profile.kind,
        "mean_accel_m_s2": mean,
        "duration_s": profile.duration,
        "peak_accel_m_s2": profile.peak,
        "max_jerk_m_s3": profile.jerk,
        "model": ds.attrs["model"],
        "t_end_s": float(ds["time"].values[-1]),
        **found,
        "touchdown_free_mean_accel_m_s2": None if limit[0] is None else abs(mean) * limit[0],
        "limiting_element": limit[1],
        "nonlinear": bool(ds.attrs.get("nonlinear")),
        "touchdown_element": str(ds.attrs.get("touchdown_element", "")) or None,
        "peak_time_s": {str(d): float(ds["time"].values[np.argmax(np.abs(col))])
                        for d, col in zip(ds["dof"].values, ds["displacement"].values.T,
                                          strict=True)},
        "profile_settings": profile.describe(),
    }


def touchdown_free_scale(ds: Any) -> tuple[float | None, str | None]:
    """The largest factor on the whole profile (every acceleration and jerk scaled alike)
    that keeps every gap open, and the element that limits it.

    The model is linear, so gap_e(t; s) = gap0_e + s (gap_e(t) - gap0_e) for a profile scaled
    by s; it stays > 0 for s < gap0_e / max_t (gap0_e - gap_e(t)). None when no gap closes.
    """
    gap = ds["gap"].values
    if gap.size == 0:
        return None, None
    gap0 = gap[0]  # the run starts at rest at equilibrium
    closing = (gap0[None, :] - gap).max(axis=0)
    scale = np.full(closing.shape, np.inf)
    moving = closing > 1e-15 * np.abs(gap0)
    scale[moving] = gap0[moving] / closing[moving]
    if not np.isfinite(scale).any():
        return None, None
    i = int(np.argmin(scale))
    return float(scale[i]), str(ds["gap_element"].values[i])


def warnings(entries: list[dict[str, Any]]) -> list[str]:
    """Plain-words warnings for runs whose gaps close (the linear model knows no contact)."""
    out = []
    for e in entries:
        if e["touchdown"] and e.get("touchdown_time_s") is not None:
            out.append(f"{e['name']} (nonlinear {e['model']}): the gap of "
                       f"{e.get('touchdown_element') or 'an element'} closes at "
                       f"{e['touchdown_time_s']:.3f} s; the run stops there (no contact law).")
        elif e["touchdown"]:
            safe = e["touchdown_free_mean_accel_m_s2"]
            out.append(
                f"{e['name']}: the gap of {e['limiting_element']} closes (min cushion gap "
                f"{_mm(e['min_cushion_gap_m'])}, min magnet gap {_mm(e['min_magnet_gap_m'])}): "
                "the linear model ignores contact, so the response after touchdown is not "
                f"physical. This profile shape stays clear up to a mean of {safe:.3g} m/s^2 "
                f"({safe / 9.80665:.3g} g).")
    return out


def _mm(value: float | None) -> str:
    return "-" if value is None else f"{value * 1e3:.3f} mm"
