"""The paper's maneuver claims (MODEL.md §10, claims 4-6), checked on computed runs.

Each check returns a :class:`Claim`: ``holds`` is what the numbers say, ``evidence`` says which
numbers and why, including where our model disagrees with the claim, and ``values`` holds those
numbers (their units in ``value_units``).
Inputs are the labelled runs of :func:`podsim.analysis.timeresponse.simulate` keyed by
``"<direction>-<profile>"`` (7-DOF view: the claims name magnet-module freedoms).

Thresholds, and why:

* claim 4, "zero vibration": every |q| <= 1e-12 of the constant run's peak (round-off of the
  exact solver is ~1e-16 relative; the exact answer is 0).
* claim 6, "peaks within about the first second": the peak |z| of each module within 1 s.
  "Move differently": ||z_f - z_r|| / max(||z_f||, ||z_r||) > 0.05 (5 % is well above the
  solver's round-off and well below the measured 1.9); "alike": ||u_f - u_r|| / ||u_f|| < 0.01.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from podsim.analysis.measures import FRACTION
from podsim.core.results import Result, note


@dataclass(frozen=True)
class Claim(Result):
    """One of the paper's claims as the computed runs judge it."""

    claim: str = field(metadata=note("the claim, numbered as in MODEL.md §10"))
    holds: bool | None = field(
        metadata=note("what the numbers say; None when the runs needed are absent"))
    evidence: str = field(metadata=note("which numbers, and why"))
    values: dict[str, Any] = field(metadata=note("the numbers behind the verdict, by name"))
    value_units: dict[str, str] = field(default_factory=dict,
                                        metadata=note("the unit of each named value, wherever "
                                                      "the name appears in ``values``"))


def check(runs: dict[str, Any]) -> list[Claim]:
    """Claims 4, 5a, 5b and 6 for every direction present in ``runs``.

    Parameters
    ----------
    runs : dict of str to xarray.Dataset
        Runs keyed by ``"<direction>-<profile>"``.

    Returns
    -------
    list of Claim
    """
    out = [claim_4(runs)]
    for direction in ("accelerating", "braking"):
        const, lin = runs.get(f"{direction}-constant"), runs.get(f"{direction}-linear")
        if const is not None and lin is not None:
            out += claim_5(const, lin, direction)
            out.append(claim_6(const, lin, direction))
    return out


def claim_4(runs: dict[str, Any]) -> Claim:
    cruise = [ds for name, ds in runs.items() if name.endswith("-cruise")]
    scale = max((float(np.abs(ds["displacement"].values).max()) for name, ds in runs.items()
                 if not name.endswith("-cruise")), default=1.0) or 1.0
    largest = max((float(np.abs(ds["displacement"].values).max()) for ds in cruise),
                  default=None)
    holds = None if largest is None else largest <= 1e-12 * scale
    return Claim(
        "4: cruise (a = 0) from equilibrium gives zero vibration", holds,
        "no cruise run" if largest is None else
        f"largest |q| over every DOF and time in the cruise runs: {largest:.3g} "
        f"(the maneuvers' peak is {scale:.3g}): the exact solver starts at rest at the "
        "equilibrium and a(t) = 0 keeps it there.",
        {"max_abs_q": largest}, {"max_abs_q": "m or rad (the DOF's unit)"})


def _settle(t: np.ndarray, x: np.ndarray, band: float, before: float = np.inf) -> float:
    """Time of the last sample with |x| > band among samples before ``before``."""
    outside = np.flatnonzero((np.abs(x) > band) & (t < before))
    return float(t[outside[-1]]) if outside.size else 0.0


def claim_5(const: Any, lin: Any, direction: str) -> list[Claim]:
    """5a: constant excites less (dynamic peaks); 5b: its oscillations die out sooner."""
    t = const["time"].values
    dofs = [str(d) for d in const["dof"].values]
    dc, dl = np.abs(const["dynamic"].values), np.abs(lin["dynamic"].values)
    ratio = dc.max(axis=0) / np.where(dl.max(axis=0) > 0, dl.max(axis=0), np.inf)
    elastic = dl.max(axis=0) > 0
    a = Claim(
        f"5a ({direction}): constant acceleration excites less vibration than linear",
        bool(np.all(ratio[elastic] < 1.0)),
        "dynamic peak, constant / linear, per DOF: " + ", ".join(
            f"{d} {r:.3f}" for d, r in zip(dofs, ratio, strict=True)) + ". The dynamic part "
        "starts with the jump in a at t = 0: a_mean for the constant profile, 2 a_mean "
        "for the linear one, hence 0.5.",
        {"dynamic_peak_ratio": dict(zip(dofs, ratio.tolist(), strict=True))},
        {"dynamic_peak_ratio": "1"})
    end = float(const.attrs["duration_s"])
    own = {d: (_settle(t, dc[:, i], FRACTION * dc[:, i].max()),
               _settle(t, dl[:, i], FRACTION * dl[:, i].max())) for i, d in enumerate(dofs)}
    band = {d: FRACTION * dl[:, i].max() for i, d in enumerate(dofs)}
    window = {d: (_settle(t, dc[:, i], band[d], end), _settle(t, dl[:, i], band[d], end))
              for i, d in enumerate(dofs)}
    slow = [d for i, d in enumerate(dofs) if elastic[i]]
    holds_own = all(own[d][0] < own[d][1] for d in slow)
    holds_window = all(window[d][0] <= window[d][1] for d in slow)
    key = "body_heave" if "body_heave" in dofs else slow[0]
    b = Claim(
        f"5b ({direction}): constant acceleration's oscillations die out sooner", holds_own,
        (f"By the settling time of the summary (|dynamic| within {FRACTION:.0%} of its own "
         f"peak for the rest of the run) the constant run settles at {own[key][0]:.2f} s "
         f"and the linear one at {own[key][1]:.2f} s ({key}): the constant profile steps "
         f"off at T = {end:g} s and rings again, the linear one ends at a = 0 without a "
         "jump. Within the maneuver, measured against one band for both "
         f"({FRACTION:.0%} of the linear run's peak), the constant run settles at "
         f"{window[key][0]:.2f} s and the linear one at {window[key][1]:.2f} s, which is "
         "the paper's sense: " + ("it holds there for every DOF" if holds_window else
                                     "it does not hold there for every DOF") +
         ". Relative to their own peaks both decay alike: same modes, same damping."),
        {"settling_own_peak": own, "settling_common_band_in_maneuver": window,
         "holds_in_maneuver_common_band": holds_window},
        {"settling_own_peak": "s", "settling_common_band_in_maneuver": "s"})
    return [a, b]


def claim_6(const: Any, lin: Any, direction: str) -> Claim:
    """The modules' vertical motion peaks early; front and rear differ vertically, not
    longitudinally."""
    t = const["time"].values
    facts: dict[str, Any] = {}
    ok = True
    for name, ds in (("constant", const), ("linear", lin)):
        q = {str(d): ds["displacement"].values[:, i] for i, d in enumerate(ds["dof"].values)}
        zf, zr, uf, ur = (q[k] for k in ("front_heave", "rear_heave", "front_surge",
                                          "rear_surge"))
        peaks = {k: float(t[np.argmax(np.abs(q[k]))]) for k in ("front_heave", "rear_heave")}
        vertical = float(np.linalg.norm(zf - zr) / max(np.linalg.norm(zf), np.linalg.norm(zr)))
        longitudinal = float(np.linalg.norm(uf - ur) / np.linalg.norm(uf))
        facts[name] = {"peak_time": peaks, "vertical_difference": vertical,
                       "longitudinal_difference": longitudinal,
                       "vertical_correlation": float(np.corrcoef(zf, zr)[0, 1])}
        ok &= max(peaks.values()) <= 1.0 and vertical > 0.05 and longitudinal < 0.01
    c = facts["constant"]
    return Claim(
        f"6 ({direction}): magnet vertical motion peaks within about 1 s; front and rear "
        "differ vertically, move alike longitudinally", bool(ok),
        (f"constant run: vertical peaks at {c['peak_time']['front_heave']:.3f} s "
         f"(front) and {c['peak_time']['rear_heave']:.3f} s (rear); "
         f"||z_f - z_r|| / ||z|| = {c['vertical_difference']:.2f} (correlation "
         f"{c['vertical_correlation']:+.2f}: the body pitches, so one module rises as "
         f"the other sinks); ||u_f - u_r|| / ||u_f|| = {c['longitudinal_difference']:.1e}"
         " (the modules ride on the body's surge). Linear run: "
         f"{facts['linear']['vertical_difference']:.2f} and "
         f"{facts['linear']['longitudinal_difference']:.1e}."),
        facts, {"peak_time": "s", "vertical_difference": "1", "longitudinal_difference": "1",
                "vertical_correlation": "1"})
