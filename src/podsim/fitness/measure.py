"""The values the criteria judge, each computed once per design.

One :class:`Measured` per criterion and subject (``"pod"``, or a maneuver's name): the value in
SI, or None with the reason when it could not be measured. :func:`static_values` reads the
equilibrium, :func:`damping_values` sweeps the speed from lift-off to cruise,
:func:`gap_values` reads the nonlinear maneuver runs (:func:`maneuver_gaps` of each run), and
:func:`comfort_values` the comfort at their passenger points.

Where the equilibrium does not yet carry a figure of merit (load reserve, k h / F, pressure
ratio) it is computed here from the pad's force law in the simplest correct way; each is one
small function, to be read from :class:`~podsim.equilibrium.CushionResult` once it has it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from podsim.analysis.comfort import PointComfort, comfort_measures, worst
from podsim.comfort import comfort_band
from podsim.core.constants import ALPHA_AIR_BUDGET, GAMMA_AIR, R_AIR
from podsim.core.errors import DesignError, SolverError
from podsim.core.kinds import ElementKind
from podsim.core.results import Result, note, quantity

if TYPE_CHECKING:
    from podsim.analysis.ride import GuidewayRun
    from podsim.design.schema import Design
    from podsim.equilibrium import CushionResult, Equilibrium

#: Speeds of the damping sweep between lift-off and cruise (geometric spacing, both ends in).
SWEEP_POINTS = 8


@dataclass(frozen=True)
class Measured(Result):
    """One measured value for one criterion and subject."""

    criterion: str = field(metadata=note("the criterion's key"))
    subject: str = field(metadata=note("'pod', or the maneuver it was measured in"))
    value: float | None = field(metadata=note("the value in the criterion's SI unit; None: "
                                              "not measured"))
    detail: str = field(metadata=note("where it was found, or why it was not measured"))


@dataclass(frozen=True)
class ManeuverGaps(Result):
    """The smallest gaps of one nonlinear maneuver run, absolute and over the trim gap."""

    maneuver: str = field(metadata=note("the maneuver's name"))
    cushion_gap: float = field(metadata=quantity("m", "smallest cushion gap over the run"))
    cushion_ratio: float = field(
        metadata=quantity("1", "smallest cushion gap over that cushion's trim gap"))
    cushion: str = field(metadata=note("the cushion of the smallest ratio"))
    magnet_gap: float | None = field(metadata=quantity("m", "smallest magnet gap over the run"))
    magnet_ratio: float | None = field(
        metadata=quantity("1", "smallest magnet gap over that array's trim gap"))
    magnet: str | None = field(metadata=note("the array of the smallest ratio"))
    touchdown_time: float | None = field(
        metadata=quantity("s", "when a gap closed and the run stopped (None: it did not)"))
    comfort: list[PointComfort] = field(
        default_factory=list,
        metadata=note("ride comfort at the cabin points (empty: the run had no points)"))


def maneuver_gaps(name: str, ds: Any) -> ManeuverGaps:
    """The smallest gaps of a nonlinear run that starts at rest at the trim.

    Parameters
    ----------
    name : str
        The maneuver's name.
    ds : xarray.Dataset
        A run of :func:`podsim.analysis.timeresponse.simulate`; its first sample is the trim,
        so each gap's first value is its trim gap.

    Returns
    -------
    ManeuverGaps
        The smallest cushion and magnet gaps over the run (samples after a touchdown are
        NaN and left out) and, per element, the gap over its own trim gap; and the comfort
        at the run's passenger points (:func:`podsim.analysis.comfort.comfort_measures`).
    """
    gap = np.asarray(ds["gap"].values, dtype=float)
    kinds = [ElementKind(str(k)) for k in ds["gap_kind"].values]
    names = [str(n) for n in ds["gap_element"].values]
    trim = gap[0]
    smallest = np.nanmin(gap, axis=0)
    ratio = smallest / trim
    stopped = float(ds.attrs.get("touchdown_time_s", math.nan))

    def worst(cols: list[int]) -> tuple[float | None, float | None, str | None]:
        if not cols:
            return None, None, None
        i = cols[int(np.argmin(ratio[cols]))]
        return float(smallest[cols].min()), float(ratio[i]), names[i]

    c_gap, c_ratio, c_name = worst([i for i, k in enumerate(kinds)
                                    if k is ElementKind.CUSHION])
    m_gap, m_ratio, m_name = worst([i for i, k in enumerate(kinds) if k.is_magnet])
    assert c_gap is not None and c_ratio is not None and c_name is not None, "no cushions"
    return ManeuverGaps(name, c_gap, c_ratio, c_name, m_gap, m_ratio, m_name,
                        stopped if math.isfinite(stopped) else None, comfort_measures(ds))


def gap_values(runs: Sequence[ManeuverGaps]) -> list[Measured]:
    """The cushion and magnet gap criteria, one value per maneuver."""
    out = []
    for r in runs:
        where = (f"cushion {r.cushion}: {r.cushion_gap * 1e3:.3g} mm"
                 + (f", touchdown at {r.touchdown_time:.3g} s" if r.touchdown_time is not None
                    else ""))
        out.append(Measured("cushion_gap", r.maneuver, r.cushion_ratio, where))
        if r.magnet_ratio is None:
            out.append(Measured("magnet_gap", r.maneuver, None, "the design has no magnets"))
        else:
            assert r.magnet_gap is not None
            out.append(Measured("magnet_gap", r.maneuver, r.magnet_ratio,
                                f"array {r.magnet}: {r.magnet_gap * 1e3:.3g} mm"))
    return out


#: The comfort criteria: criterion -> (the PointComfort field, what it is in words, its
#: unit as shown).
COMFORT_CRITERIA = {
    "comfort_vertical": ("vertical_aw", "vertical a_w (Wk)", " m/s^2"),
    "comfort_total": ("total_aw", "total a_v", " m/s^2"),
    "comfort_nmv": ("n_mv", "N_MV", ""),
}


def comfort_values(runs: Sequence[ManeuverGaps]) -> list[Measured]:
    """The comfort criteria, one value per maneuver: the worst passenger point's value.

    Parameters
    ----------
    runs : sequence of ManeuverGaps

    Returns
    -------
    list of Measured
        Per maneuver and criterion of :data:`COMFORT_CRITERIA`; None with the reason when the
        run had no passenger points, or (N_MV) its record was shorter than one 5 s window.
    """
    out = []
    for r in runs:
        for criterion, (key, words, unit) in COMFORT_CRITERIA.items():
            if not r.comfort:
                out.append(Measured(criterion, r.maneuver, None,
                                    "the run has no passenger points"))
                continue
            p = worst(r.comfort, key)
            if p is None:
                out.append(Measured(criterion, r.maneuver, None,
                                    f"{words}: the record ({r.comfort[0].duration:.3g} s) is "
                                    "shorter than one 5 s window"))
                continue
            value = float(getattr(p, key))
            scale = (f"{p.n_mv_scale}, EN 12299" if key == "n_mv"
                     else f"{' / '.join(comfort_band(value))}, ISO 2631-1")
            out.append(Measured(criterion, r.maneuver, value,
                                f"{p.point} of the cabin: {words} {value:.3g}{unit} "
                                f"({scale})"))
    return out


#: The guideway of the guideway criteria.
GUIDEWAY = "german-low"


def guideway_values(run: GuidewayRun | None, limits: tuple[float, float] | None = None
                    ) -> list[Measured]:
    """The guideway criteria from the cruise over :data:`GUIDEWAY`
    (:func:`podsim.analysis.ride.guideway_run`): the smallest cushion gap over its trim gap and
    the worst cabin point's vertical a_w.

    Both scale with the guideway's rms elevation (a linear model from rest at the trim), so
    each value's detail also says by what factor the rms elevation must shrink to meet
    ``limits`` (the gap ratio's and a_w's limit), when given: for the gap 1 - s (1 - ratio)
    >= limit, for a_w s a_w <= limit.

    Parameters
    ----------
    run : GuidewayRun or None
        None: not measured.
    limits : (float, float), optional

    Returns
    -------
    list of Measured
    """
    subject = f"cruise over {GUIDEWAY}"
    if run is None:
        return [Measured(c, subject, None, "the cruise over the guideway was not run")
                for c in ("guideway_gap", "guideway_comfort")]
    out = []
    ratio = run.min_cushion_ratio
    gap = run.min_cushion_gap if run.min_cushion_gap is not None else math.nan
    detail = (f"{run.min_cushion_element}: {gap * 1e3:.3g} mm "
              f"({'touches down' if run.touches_down else 'clear'}); track "
              f"{run.track_rms * 1e3:.3g} mm rms over 1-100 m" if ratio is not None
              else "no cushions")
    if ratio is not None and limits is not None and ratio < limits[0]:
        detail += (f"; passes on a guideway {(1.0 - ratio) / (1.0 - limits[0]):.3g} times "
                   "smoother in rms elevation")
    out.append(Measured("guideway_gap", subject, ratio, detail))
    p = worst(run.comfort, "vertical_aw")
    if p is None:
        out.append(Measured("guideway_comfort", subject, None, "the run has no passenger "
                            "points"))
    else:
        value = float(p.vertical_aw)
        text = (f"{p.point} of the cabin: a_w z {value:.3g} m/s^2 "
                f"({' / '.join(comfort_band(value))}, ISO 2631-1)")
        if limits is not None and value > limits[1]:
            text += f"; passes on a guideway {value / limits[1]:.3g} times smoother in rms"
        out.append(Measured("guideway_comfort", subject, value, text))
    return out


# ------------------------------------------------------------- figures of merit (swappable)


def load_reserve(eq: Equilibrium, i: int) -> float:
    """Cushion ``i``'s largest lift at its supply pressure (the supremum as its gap closes)
    over the lift it carries at the trim (:attr:`CushionResult.load_reserve`)."""
    return float(eq.cushions[i].load_reserve)


def stiffness_ratio(c: CushionResult) -> float:
    """k h / F of a cushion at the trim (:attr:`CushionResult.stiffness_ratio`)."""
    return float(c.stiffness_ratio)


def pressure_ratio(eq: Equilibrium, i: int) -> float:
    """Lift over (p_s - p_a) times the pad's footprint area: the mean gauge pressure under the
    pad as a share of the supply's (:attr:`CushionResult.pressure_ratio`)."""
    return float(eq.cushions[i].pressure_ratio)


def compressor_power(eq: Equilibrium) -> float:
    """Isentropic power [W] to compress each cushion's flow from the tube to its supply
    pressure, summed: mdot cp T ((p_s / p_a)^((gamma - 1) / gamma) - 1)."""
    cp = GAMMA_AIR * R_AIR / (GAMMA_AIR - 1.0)
    amb = eq.parts.ambient
    total = 0.0
    for el, c in zip(eq.parts.cushions, eq.cushions, strict=True):
        ratio = el.supply_pressure / amb.pressure
        total += c.mass_flow * cp * amb.temperature * (ratio ** (1.0 - 1.0 / GAMMA_AIR) - 1.0)
    return total


def _extreme(values: list[float], names: list[str], largest: bool) -> tuple[float, str]:
    i = int(np.argmax(values) if largest else np.argmin(values))
    return float(values[i]), names[i]


def static_values(eq: Equilibrium) -> list[Measured]:
    """The criteria judged at the trim: load reserve, k h / F, pressure ratio, compressor
    power, magnetic drag power, tube clearance."""
    names = [c.name for c in eq.cushions]
    n = len(names)
    reserve = _extreme([load_reserve(eq, i) for i in range(n)], names, False)
    stiff = _extreme([stiffness_ratio(c) for c in eq.cushions], names, False)
    ratios = [pressure_ratio(eq, i) for i in range(n)]
    high, low = _extreme(ratios, names, True), _extreme(ratios, names, False)
    power = compressor_power(eq)
    flow = eq.air_mass_flow
    drag = float(sum(m.drag for m in eq.magnets))
    env = eq.design.body.envelope
    clearance = 0.5 * (eq.design.tube.diameter - math.hypot(env.width, env.height))
    return [
        Measured("load_reserve", "pod", reserve[0], f"cushion {reserve[1]} (the smallest)"),
        Measured("stiffness_ratio", "pod", stiff[0], f"cushion {stiff[1]} (the smallest)"),
        Measured("pressure_ratio_high", "pod", high[0], f"cushion {high[1]} (the largest)"),
        Measured("pressure_ratio_low", "pod", low[0], f"cushion {low[1]} (the smallest)"),
        Measured("compressor_power", "pod", power,
                 f"air {flow:.3g} kg/s = {flow / ALPHA_AIR_BUDGET:.3g} x Hyperloop Alpha's "
                 f"{ALPHA_AIR_BUDGET:g} kg/s"),
        Measured("drag_power", "pod", drag * eq.speed,
                 f"drag {drag:.4g} N at {eq.speed:.4g} m/s" if eq.magnets
                 else "the design has no magnets"),
        Measured("tube_clearance", "pod", clearance,
                 f"{env.width:g} m x {env.height:g} m body in a {eq.design.tube.diameter:g} m "
                 "tube"),
    ]


# ------------------------------------------------------------- damping over the speed range


def _at_speed(design: Design, speed: float) -> Equilibrium | None:
    """The equilibrium at ``speed``, or None where the pod cannot levitate."""
    from podsim.equilibrium import solve

    try:
        return solve(design.replace({"operating.speed": speed}))
    except (DesignError, SolverError):
        return None


def lift_off_speed(design: Design) -> float | None:
    """The lowest speed at which the pod levitates: the speed envelope's lift-off speed
    (:func:`podsim.analysis.envelope.speed_envelope`: the trim exists with every cushion gap
    and magnet gap above the envelope's clearances); 0 when it levitates at rest, None when
    not even at its own speed."""
    from podsim.analysis.envelope import speed_envelope

    env = speed_envelope(design, max_speed=design.operating.speed, samples=9)
    return env.liftoff_speed


def sweep_speeds(lift_off: float, cruise: float, points: int = SWEEP_POINTS) -> list[float]:
    """Speeds from lift-off to cruise, geometrically spaced (the EDS changes most at low
    speed), both ends included; from rest the sweep starts at 1 % of cruise."""
    start = max(lift_off, 0.01 * cruise)
    if start >= cruise:
        return [cruise]
    return [float(v) for v in np.geomspace(start, cruise, points)]


def smallest_damping(eq: Equilibrium) -> tuple[float, str]:
    """The smallest damping ratio of the 7-DOF view's non-rigid modes at ``eq`` and the mode
    it belongs to (an overdamped real pair counts as damped: ratio 1)."""
    from podsim.analysis.modal import modes
    from podsim.models.views import build

    result = modes(build(eq, "7dof"))  # cushions with their pressure states (the default)
    found = [(m.damping_ratio if m.damping_ratio is not None else 1.0,
              f"mode {m.number} ({m.frequency_hz:.3g} Hz, {m.description})")
             for m in result.modes if not m.rigid]
    # The states' own modes (pressure relaxation, pad bounce) count too: a growing one is a
    # pneumatic hammer.
    found += [(m.damping_ratio, f"internal mode {m.number} ({m.natural_frequency_hz:.3g} Hz, "
               f"{m.description})") for m in result.internal_modes]
    zeta, name = min(found, key=lambda pair: pair[0])
    return float(zeta), name


@dataclass(frozen=True)
class SpeedSweep(Result):
    """The smallest modal damping ratio at each speed of the sweep."""

    lift_off_speed: float | None = field(
        metadata=quantity("m/s", "lowest speed with an equilibrium (None: none at all)"))
    speeds: list[float] = field(metadata=quantity("m/s", "the speeds of the sweep"))
    damping: list[float] = field(metadata=quantity("1", "smallest damping ratio at each"))
    modes: list[str] = field(metadata=note("the mode it belongs to at each"))


def speed_sweep(design: Design, points: int = SWEEP_POINTS,
                equilibrium: Equilibrium | None = None) -> SpeedSweep:
    """The smallest modal damping ratio of the 7-DOF view from lift-off to cruise speed.

    Parameters
    ----------
    design : Design
        The explicit design; its operating speed is the cruise speed.
    points : int
        Speeds of the sweep.
    equilibrium : Equilibrium, optional
        The design's trim when the caller has it: the sweep's last point (the cruise speed
        itself, the same solve) is not solved again.

    Returns
    -------
    SpeedSweep
        Empty when the pod cannot levitate even at its own speed.
    """
    lift = lift_off_speed(design)
    if lift is None:
        return SpeedSweep(None, [], [], [])
    speeds, zetas, where = [], [], []
    cruise = design.operating.speed
    for v in sweep_speeds(lift, cruise, points):
        eq = equilibrium if equilibrium is not None and v == cruise else _at_speed(design, v)
        if eq is None:  # just above a bisected lift-off the trim may still fail
            continue
        zeta, mode = smallest_damping(eq)
        speeds.append(v)
        zetas.append(zeta)
        where.append(mode)
    return SpeedSweep(lift, speeds, zetas, where)


def damping_values(sweep: SpeedSweep) -> list[Measured]:
    """The modal damping criterion from a speed sweep: its smallest ratio and where."""
    if not sweep.speeds:
        return [Measured("modal_damping", "pod", None, "the pod has no equilibrium between "
                         "lift-off and its speed")]
    i = int(np.argmin(sweep.damping))
    return [Measured("modal_damping", "pod", sweep.damping[i],
                     f"{sweep.modes[i]} at {sweep.speeds[i]:.4g} m/s (lift-off "
                     f"{sweep.lift_off_speed:.3g} m/s)")]
