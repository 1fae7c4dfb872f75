"""One maneuver run from a design: stability first, time response, measures, what to write.

Shared by ``podsim simulate``, :func:`podsim.simulate` and the study. :func:`simulate_checked`
checks the operating point's eigenvalues before it integrates
(:func:`podsim.analysis.stability.require`: an unstable point is refused, naming its growing
modes, unless ``allow_unstable``; the run is then marked unstable) and stores the passenger
points with the run (:mod:`podsim.analysis.passengers`).

A run's :class:`RunSummary` is its :class:`~podsim.analysis.measures.RunMeasures` (peaks,
dynamic peaks, settling times, minimum gaps, touchdown, near contact, passenger acceleration
and jerk, ride comfort at the cabin points, the stability mark) with what the run was: its
name, direction and profile, the profile's mean (signed: negative when braking), duration,
peak and jerk, the model, the end time, and, for a linear run, the touchdown-free mean
acceleration and the element that limits it. That limit is exact for the linear model (its
gaps scale with the profile) and an upper bound for the pod: the plenum cushion softens as
its gap closes, so the nonlinear model may touch down at a smaller mean.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from podsim.analysis import passengers, stability
from podsim.analysis.contact_measures import ContactMeasures, contact_measures, with_contact
from podsim.analysis.lsoda import LsodaSolver
from podsim.analysis.maneuvers import Profile
from podsim.analysis.measures import NEAR_CONTACT, RunMeasures, measures
from podsim.analysis.passengers import Points
from podsim.analysis.timeresponse import initial_state, output_times, simulate, solve_on
from podsim.core.constants import G0
from podsim.core.results import note, quantity
from podsim.models.linear import LinearModel
from podsim.models.nonlinear import NonlinearModel

#: The nonlinear runs' solver: LSODA at the tolerances of the ``lsoda`` solver of
#: :mod:`podsim.analysis.timeresponse`, through ODEPACK's own driver (:mod:`podsim.analysis.lsoda`).
NONLINEAR = LsodaSolver()


@dataclass(frozen=True)
class RunSummary(RunMeasures):
    """One maneuver run: its measures (the fields of
    :class:`~podsim.analysis.measures.RunMeasures`) and what was run."""

    name: str = field(metadata=note("'<direction>-<profile>'"))
    direction: str = field(metadata=note("'accelerating' or 'braking'"))
    profile: str = field(
        metadata=note("the profile's kind: cruise, constant, linear, scurve, table"))
    mean_accel: float = field(
        metadata=quantity("m/s^2", "mean acceleration over the maneuver, < 0 braking"))
    duration: float = field(metadata=quantity("s", "the maneuver's length T"))
    peak_accel: float = field(
        metadata=quantity("m/s^2", "the acceleration of largest magnitude, signed"))
    max_jerk: float = field(
        metadata=quantity("m/s^3", "largest |da/dt| between jumps; inf (None in JSON) when the "
                          "profile jumps"))
    breakpoints: list[float] = field(metadata=quantity("s", "the profile's knots"))
    profile_settings: dict[str, Any] = field(
        metadata=note("what built the profile (its builder's settings, e.g. the jerk limit or "
                      "the source file)"))
    design: str = field(metadata=note("the design's name"))
    design_sha256: str = field(metadata=note("SHA-256 of the design's canonical form"))
    model: str = field(metadata=note("the model's view ('3dof', '7dof', ...)"))
    nonlinear: bool = field(metadata=note("the nonlinear model (gap force laws kept)"))
    solver: str = field(metadata=note("the time solver"))
    t_end: float = field(metadata=quantity("s", "simulated time"))
    touchdown_free_mean_accel: float | None = field(
        metadata=quantity("m/s^2", "an upper bound: the largest |mean| of this profile shape "
                          "that keeps every gap open in the linear model (exact there; the "
                          "nonlinear model may touch down earlier); None when no gap closes "
                          "or for a nonlinear run"))
    limiting_element: str | None = field(metadata=note("the element whose gap sets that limit"))
    nonlinear_check: RunMeasures | None = field(default=None,
                                                metadata=note("the same maneuver on the "
                                                              "nonlinear model (the study fills "
                                                              "it; None when not run)"))
    contact: ContactMeasures | None = field(default=None,
                                            metadata=note("the skids' contact through the run "
                                                          "(nonlinear runs with skids; None "
                                                          "otherwise)"))


def simulate_checked(model: LinearModel | NonlinearModel, profile: Profile,
                     t_end: float | None = None, dt: float | None = None,
                     solver: str | None = None, *, allow_unstable: bool = False,
                     points: Points | None = None) -> Any:
    """The response of ``model`` under ``profile``, its operating point checked first.

    Parameters
    ----------
    model : LinearModel or NonlinearModel
    profile : Profile
    t_end, dt, solver
        As :func:`podsim.analysis.timeresponse.simulate` takes them.
    allow_unstable : bool
        Run an unstable operating point anyway; the run is marked unstable.
    points : mapping of str to (x, y, z), optional
        Passenger points in the design frame [m]
        (:func:`podsim.analysis.passengers.cabin_points`); default none.

    Returns
    -------
    xarray.Dataset
        The run, with the attributes ``stable``, ``stability``, ``growing_modes`` and, with
        points, ``passenger_points``.

    Raises
    ------
    UnstableError
        (a :class:`~podsim.core.errors.DesignError`) for an unstable operating point without
        ``allow_unstable``, naming every growing mode and how to proceed.
    """
    found = stability.require(model, allow_unstable)
    if isinstance(model, NonlinearModel) and solver in (None, NONLINEAR.name):
        ds = simulate_nonlinear(model, profile, t_end, dt)
    else:
        ds = simulate(model, profile, t_end=t_end, dt=dt, solver=solver)
    if isinstance(model, NonlinearModel) and model.skids:
        ds = with_contact(ds, model)
    stability.mark(ds, found)
    if points:
        passengers.attach(ds, stability.linear_view(model), points)
    return ds


def simulate_nonlinear(model: NonlinearModel, profile: Profile, t_end: float | None = None,
                       dt: float | None = None, solver: LsodaSolver = NONLINEAR,
                       x0: np.ndarray | None = None) -> Any:
    """The response of a nonlinear model, as :func:`podsim.analysis.timeresponse.simulate`
    gives it (the same dataset, stopped at a touchdown), on ``solver``.

    Parameters
    ----------
    model : NonlinearModel
    profile : Profile
    t_end, dt : float, optional
        End of the run and output step [s] (defaults: :func:`output_times`).
    solver : LsodaSolver
        Default :data:`NONLINEAR` (rtol 1e-9, atol 1e-15).
    x0 : ndarray, optional
        Initial state [q, q', y], or [q, q'] (the pressure states then start at the trim's);
        default the trim (zeros).

    Returns
    -------
    xarray.Dataset

    Raises
    ------
    ArgumentError
        For a bad end time, step or initial state.
    """
    times, step = output_times(model.linear, profile, t_end, dt)
    return solve_on(solver, model, profile, times, step, initial_state(model, x0))


def run(model: LinearModel | NonlinearModel, profile: Profile, t_end: float | None = None,
        dt: float | None = None, solver: str | None = None, *, allow_unstable: bool = False,
        points: Points | None = None,
        near_contact: float = NEAR_CONTACT) -> tuple[Any, RunSummary]:
    """The labelled response of ``model`` under ``profile`` and its summary.

    Parameters
    ----------
    model : LinearModel or NonlinearModel
    profile : Profile
    t_end, dt, solver
        As :func:`podsim.analysis.timeresponse.simulate` takes them.
    allow_unstable, points
        As :func:`simulate_checked` takes them.
    near_contact : float
        As :func:`podsim.analysis.measures.measures` takes it.

    Returns
    -------
    (xarray.Dataset, RunSummary)

    Raises
    ------
    UnstableError
        As :func:`simulate_checked` raises it.
    """
    ds = simulate_checked(model, profile, t_end, dt, solver, allow_unstable=allow_unstable,
                          points=points)
    return ds, entry(ds, profile, near_contact)


def entry(ds: Any, profile: Profile, near_contact: float = NEAR_CONTACT) -> RunSummary:
    """The summary of a run (see the module docstring).

    Parameters
    ----------
    ds : xarray.Dataset
        The run, from :func:`simulate_checked` (or
        :func:`podsim.analysis.timeresponse.simulate`: then unchecked) with ``profile``.
    profile : Profile
    near_contact : float
        As :func:`podsim.analysis.measures.measures` takes it.

    Returns
    -------
    RunSummary
    """
    found = measures(ds, near_contact=near_contact)
    nonlinear = bool(ds.attrs.get("nonlinear"))
    # The scaling argument holds for the linear model only.
    scale, element = (None, None) if nonlinear else touchdown_free_scale(ds)
    return RunSummary(
        **{f.name: getattr(found, f.name) for f in dataclasses.fields(RunMeasures)},
        name=profile.name, direction=profile.direction, profile=profile.kind,
        mean_accel=profile.mean, duration=profile.duration, peak_accel=profile.peak,
        max_jerk=profile.jerk, breakpoints=[float(t) for t in profile.breakpoints()],
        profile_settings=dict(profile.settings), design=str(ds.attrs.get("design", "")),
        design_sha256=str(ds.attrs.get("design_sha256", "")), model=str(ds.attrs["model"]),
        nonlinear=nonlinear, solver=str(ds.attrs.get("solver", "")),
        t_end=float(ds["time"].values[-1]),
        touchdown_free_mean_accel=None if scale is None else abs(profile.mean) * scale,
        contact=contact_measures(ds) if "skid_gap" in ds else None,
        limiting_element=element)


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


def warnings(runs: list[RunSummary]) -> list[str]:
    """Plain-words warnings for runs that are unstable, whose gaps close (the linear model
    knows no contact) or come near contact.

    Parameters
    ----------
    runs : list of RunSummary

    Returns
    -------
    list of str
        Per run: that it is unstable, that it touches down or that it comes near contact
        (its nonlinear check too; the nonlinear touchdowns have their own table).
    """
    out = []
    for r in runs:
        if r.stable is False:
            out.append(f"{r.name}: UNSTABLE operating point, run on request: "
                       + "; ".join(r.growing_modes)
                       + ". The response grows with these modes; it is not the maneuver's.")
        if r.near_contact and r.min_gap_ratio is not None:
            out.append(f"{r.name}: near contact: the gap of {r.min_gap_ratio_element} falls to "
                       f"{r.min_gap_ratio:.1%} of its trim gap (below "
                       f"{r.near_contact_fraction:.0%}; min cushion gap "
                       f"{_mm(r.min_cushion_gap)}, min magnet gap {_mm(r.min_magnet_gap)}).")
        c = r.nonlinear_check
        if c is not None and c.near_contact and c.min_gap_ratio is not None:
            out.append(f"{r.name} (nonlinear check): near contact: the gap of "
                       f"{c.min_gap_ratio_element} falls to {c.min_gap_ratio:.1%} of its trim "
                       f"gap (min cushion gap {_mm(c.min_cushion_gap)}); it stays open, but "
                       "not with margin.")
        if r.touchdown and r.touchdown_time is not None:
            out.append(f"{r.name} (nonlinear {r.model}): the gap of "
                       f"{r.touchdown_element or 'an element'} closes at "
                       f"{r.touchdown_time:.3f} s; the run stops there (no contact law).")
        elif r.touchdown:
            text = (f"{r.name}: the gap of {r.limiting_element} closes (min cushion gap "
                    f"{_mm(r.min_cushion_gap)}, min magnet gap {_mm(r.min_magnet_gap)}): the "
                    "linear model ignores contact, so the response after touchdown is not "
                    "physical.")
            safe = r.touchdown_free_mean_accel
            if safe is not None:
                text += (f" This profile shape stays clear in the linear model up to a mean "
                         f"of {safe:.3g} m/s^2 ({safe / G0:.3g} g), an upper bound: the "
                         "nonlinear model may touch down earlier.")
            out.append(text)
    return out


def _mm(value: float | None) -> str:
    return "-" if value is None else f"{value * 1e3:.3f} mm"
