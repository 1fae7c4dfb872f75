"""One sweep point: the design and maneuver it names, measured (:mod:`podsim.sweep.measures`).

:func:`evaluate_point` is a pure function of the spec and the point's stored values: every
point is computed from scratch (the trim solved from the sizing, never warm-started from
another point), so its result does not depend on which worker ran it or in what order. The
only thing kept between points is the last design's trim and models, reused when the next
point names the same design (a maneuver or seed sweep), which gives the same numbers as
computing them again.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np

from podsim.sweep.measures import MODES, constraint_names, groups_for, margin_name
from podsim.sweep.spec import Maneuver, SweepSpec

if TYPE_CHECKING:
    from podsim.analysis.maneuvers import Profile
    from podsim.design.intent import Intent
    from podsim.design.schema import Design
    from podsim.equilibrium import Equilibrium
    from podsim.fitness.measure import ManeuverGaps, Measured

#: The last design's trim and linear 7-DOF model, by design hash (one entry per process).
_LAST: dict[str, tuple[Any, ...]] = {}


def point_inputs(spec: SweepSpec, x: Sequence[float]
                 ) -> tuple[Design | Intent, Maneuver, str, int]:
    """The design (or intent), maneuver, guideway spectrum and seed of one point.

    Raises
    ------
    DesignError
        When the changed design breaks a rule (the point then fails with that message).
    """
    from podsim.design.schema import replaced

    changes: dict[str, object] = {}
    maneuver: dict[str, Any] = {}
    spectrum, seed = spec.spectrum, 1
    for p, value in zip(spec.parameters, x, strict=True):
        v = p.decode(float(value))
        if p.target == "design":
            changes[p.path] = v
        elif p.target == "maneuver":
            maneuver[p.field] = v
        elif p.field == "seed":
            seed = int(v)
        else:
            spectrum = str(v)
    design = replaced(spec.design, changes) if changes else spec.design
    return design, replace(spec.maneuver, **maneuver), spectrum, seed


def profiles(m: Maneuver) -> list[Profile]:
    """The maneuver's profiles: one, or the check's eight ('check') at its mean, duration and
    jerk."""
    from podsim.analysis.maneuvers import standard
    from podsim.fitness.run import DIRECTIONS, PROFILES

    if m.profile == "check":
        return [standard(kind, m.mean_accel, m.duration, direction == "braking", m.jerk)
                for direction in DIRECTIONS for kind in PROFILES]
    return [standard(m.profile, m.mean_accel, m.duration, m.braking, m.jerk)]


def _trim(design: Design) -> tuple[str, Equilibrium]:
    from podsim.design.io import design_hash
    from podsim.equilibrium import solve

    key = design_hash(design)
    if key not in _LAST:
        _LAST.clear()
        _LAST[key] = (solve(design),)
    return key, _LAST[key][0]


def evaluate_point(spec: SweepSpec, x: Sequence[float]) -> dict[str, float | np.ndarray]:
    """Every stored measure of one point (:func:`podsim.sweep.measures.stored`).

    Parameters
    ----------
    spec : SweepSpec
    x : sequence of float
        The point's stored values, in the order of ``spec.parameters``.

    Returns
    -------
    dict of str to float or ndarray
        SI values; a measure that does not apply (no magnets: the magnet gap) is NaN.

    Raises
    ------
    DesignError, SolverError
        When the point's design breaks a rule or cannot levitate, or a solve fails: the
        sweep records the message for this point and goes on.
    """
    from podsim.api import explicit

    obj, maneuver, spectrum, seed = point_inputs(spec, x)
    design = explicit(obj)[0]
    _key, eq = _trim(design)
    names = constraint_names(spec.constraints, spec.criteria)
    groups = groups_for(spec.measures, names, [o.measure for o in spec.objectives])
    out: dict[str, float | np.ndarray] = {}
    values: list[Measured] = _static(eq, out)
    if "modes" in groups:
        _modes(eq, out)
    if "maneuver" in groups:
        values += _maneuvers(design, eq, maneuver, out)
    if "damping" in groups:
        values += _damping(design, eq, out)
    if "guideway" in groups:
        values += _guideway(eq, spectrum, seed, spec.criteria, out)
    if "verdict" in groups:
        _verdict(values, names, spec.criteria, out)
    return out


def _static(eq: Equilibrium, out: dict[str, float | np.ndarray]) -> list[Measured]:
    from podsim.fitness.measure import static_values
    from podsim.forces.inductrack import magnet_mass

    values = static_values(eq)
    for m in values:
        out[m.criterion] = _f(m.value)
    design = eq.design
    out["air_flow"] = float(eq.air_mass_flow)
    out["magnet_mass"] = float(sum(
        magnet_mass(p.array, p.length, design.arrays[g.array].density, 0.0)
        for p, g in zip(eq.parts.magnets, design.magnets, strict=True)))
    out["eds_share"] = float(eq.eds_load_share)
    out["trim_cushion_gap"] = float(min(c.gap for c in eq.cushions))
    out["trim_magnet_gap"] = float(min(m.gap for m in eq.magnets)) if eq.magnets else math.nan
    return values


def _modes(eq: Equilibrium, out: dict[str, float | np.ndarray]) -> None:
    from podsim.analysis.modal import modes
    from podsim.fitness.measure import smallest_damping
    from podsim.models.views import build

    result = modes(build(eq, "7dof"))
    flexible = [m for m in result.modes if not m.rigid][:MODES]
    freq = np.full(MODES, math.nan)
    zeta = np.full(MODES, math.nan)
    for i, m in enumerate(flexible):
        freq[i] = m.frequency_hz
        zeta[i] = m.damping_ratio if m.damping_ratio is not None else 1.0
    out["frequency"], out["damping_ratio"] = freq, zeta
    out["cruise_damping"] = smallest_damping(eq)[0]


def _maneuvers(design: Design, eq: Equilibrium, m: Maneuver,
               out: dict[str, float | np.ndarray]) -> list[Measured]:
    from podsim.fitness.measure import comfort_values, gap_values, maneuver_gaps
    from podsim.fitness.run import maneuver_run

    runs: list[ManeuverGaps] = []
    peaks: dict[str, list[float]] = {}
    for p in profiles(m):
        ds = (maneuver_run(design, p, m.t_end) if m.model == "nonlinear"
              else _linear_run(design, eq, p, m.t_end))
        runs.append(maneuver_gaps(p.name, ds))
        for name, value in _peaks(ds).items():
            peaks.setdefault(name, []).append(value)
    out.update({name: max(v) for name, v in peaks.items()})
    values = gap_values(runs) + comfort_values(runs)
    for name in ("cushion_gap", "magnet_gap", "comfort_vertical", "comfort_total",
                 "comfort_nmv"):
        out[name] = _worst(values, name)
    out["min_cushion_gap"] = min(r.cushion_gap for r in runs)
    gaps = [r.magnet_gap for r in runs if r.magnet_gap is not None]
    out["min_magnet_gap"] = min(gaps) if gaps else math.nan
    out["touchdown"] = float(any(r.touchdown_time is not None for r in runs))
    return values


#: The peaks over the maneuvers: measure -> (variable, coordinate, index, change from the
#: first sample).
PEAKS = {"peak_heave": ("displacement", "dof", "body_heave", True),
         "peak_pitch": ("displacement", "dof", "body_pitch", True),
         "peak_heave_accel": ("acceleration", "dof", "body_heave", False),
         "peak_pitch_accel": ("acceleration", "dof", "body_pitch", False)}


def _peaks(ds: Any) -> dict[str, float]:
    """The body's largest heave and pitch excursions from the trim and its largest heave and
    pitch accelerations over a run (NaN samples after a touchdown left out), and the largest
    change of an array's EDS force from the trim (NaN without arrays)."""
    from podsim.core.kinds import ElementKind

    out = {}
    for name, (var, dim, label, from_start) in PEAKS.items():
        series = np.asarray(ds[var].sel({dim: label}).values, dtype=float)
        out[name] = float(np.nanmax(np.abs(series - series[0] if from_start else series)))
    magnets = [i for i, k in enumerate(ds["element_kind"].values)
               if ElementKind(str(k)).is_magnet]
    out["peak_eds_force"] = math.nan
    if magnets:
        f = np.asarray(ds["force"].values, dtype=float)[:, magnets]
        out["peak_eds_force"] = float(np.nanmax(np.abs(f - f[0])))
    return out


def _linear_run(design: Design, eq: Equilibrium, profile: Profile, t_end: float) -> Any:
    """One maneuver on the exact linear 7-DOF view at the trim: gaps may pass through zero
    (no contact), which the gap ratio then shows as negative."""
    from podsim.analysis.passengers import cabin_points
    from podsim.analysis.simulation import simulate_checked
    from podsim.models.views import build

    key, _eq = _trim(design)
    cached = _LAST[key]
    if len(cached) < 2:
        _LAST[key] = cached = (eq, build(eq, "7dof"))
    return simulate_checked(cached[1], profile, t_end=t_end, allow_unstable=True,
                            points=cabin_points(design))


def _damping(design: Design, eq: Equilibrium, out: dict[str, float | np.ndarray]
             ) -> list[Measured]:
    from podsim.fitness.measure import damping_values, speed_sweep

    sweep = speed_sweep(design, equilibrium=eq)
    values = damping_values(sweep)
    out["modal_damping"] = _f(values[0].value)
    out["liftoff_speed"] = _f(sweep.lift_off_speed)
    return values


def _guideway(eq: Equilibrium, spectrum: str, seed: int, criteria: Mapping[str, Any],
              out: dict[str, float | np.ndarray]) -> list[Measured]:
    from podsim.analysis.ride import guideway_run
    from podsim.fitness.measure import guideway_values

    values = guideway_values(guideway_run(eq, spectrum, seed=seed))
    for m in values:
        out[m.criterion] = _f(m.value)
    return values


def _verdict(values: list[Measured], names: Sequence[str], criteria: Mapping[str, Any],
             out: dict[str, float | np.ndarray]) -> None:
    """Each constraint's relative margin (the worst subject's), the smallest, feasibility."""
    from podsim.fitness.criteria import load_criteria
    from podsim.fitness.verdict import judge

    crit = load_criteria(dict(criteria))
    chosen = {n: replace(crit[n], on=True, advisory=False) for n in names}
    verdict = judge(values, chosen)
    smallest = math.inf
    feasible = True
    for n in names:
        margins = [c.relative_margin if c.relative_margin is not None else c.margin
                   for c in verdict.checks if c.criterion == n]
        known = [v for v in margins if v is not None]
        worst = min(known) if len(known) == len(margins) and known else math.nan
        out[margin_name(n)] = worst
        feasible = feasible and worst >= 0.0
        smallest = min(smallest, worst) if not math.isnan(worst) else math.nan
    out["margin"] = smallest if names else math.nan
    out["feasible"] = float(feasible and not math.isnan(smallest))


def _worst(values: Sequence[Measured], criterion: str) -> float:
    """The worst value of a criterion over its subjects (smallest for 'min' criteria)."""
    from podsim.fitness.criteria import SPECS

    got = [m.value for m in values if m.criterion == criterion and m.value is not None]
    if not got:
        return math.nan
    return float(min(got) if SPECS[criterion].sense == "min" else max(got))


def _f(value: float | None) -> float:
    return math.nan if value is None else float(value)


__all__ = ["evaluate_point", "point_inputs", "profiles"]
