"""Measure a design for the verdict: the trim, the damping sweep over speed, the nonlinear
maneuvers and the cruise over a rough guideway (with ``jobs`` > 1 all of them in one pool of
worker processes, the sweep and the guideway run beside the maneuvers), then judge.

The maneuvers are the study's defaults: accelerating and braking x cruise, constant, linear
and S-curve at 0.5 g mean over 10 s, simulated to 15 s, from rest at the trim, on the
nonlinear 7-DOF model, with the cabin's passenger points (their comfort is judged too). A
maneuver whose operating point has a growing mode is run all the same (the verdict fails it
on modal damping; its gaps are still worth knowing).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from podsim.analysis.maneuvers import DEFAULT
from podsim.core.progress import Progress, ProgressCallback, report
from podsim.core.results import Result, note
from podsim.fitness.criteria import Criteria, load_criteria
from podsim.fitness.measure import (
    GUIDEWAY,
    ManeuverGaps,
    Measured,
    SpeedSweep,
    comfort_values,
    damping_values,
    gap_values,
    guideway_values,
    maneuver_gaps,
    speed_sweep,
    static_values,
)
from podsim.fitness.verdict import Verdict, judge

if TYPE_CHECKING:
    from podsim.analysis.maneuvers import Profile
    from podsim.analysis.ride import GuidewayRun
    from podsim.design.schema import Design
    from podsim.equilibrium import Equilibrium
    from podsim.models.nonlinear import NonlinearModel

#: The built-in presets that have a twin with the other cushion law (the same pod and cushion,
#: its lift from podsim's OpenFOAM lift map instead of the reduced-order network).
CUSHION_TWINS = {"industrial-pod": "industrial-pod-cfd", "industrial-pod-cfd": "industrial-pod",
                 "industrial-pod-v1": "industrial-pod-v1-cfd",
                 "industrial-pod-v1-cfd": "industrial-pod-v1"}
#: The criteria that read the nonlinear maneuvers.
MANEUVER_CRITERIA = ("cushion_gap", "magnet_gap", "comfort_vertical", "comfort_total",
                     "comfort_nmv")
#: The criteria that read the cruise over a rough guideway.
GUIDEWAY_CRITERIA = ("guideway_gap", "guideway_comfort")
#: The directions and profiles of the verdict's maneuvers.
DIRECTIONS = ("accelerating", "braking")
PROFILES = ("cruise", "constant", "linear", "scurve")


def default_profiles() -> list[Profile]:
    """The verdict's maneuvers (see the module docstring)."""
    from podsim.analysis.maneuvers import standard

    return [standard(kind, DEFAULT.mean_accel, DEFAULT.duration, direction == "braking",
                     DEFAULT.jerk) for direction in DIRECTIONS for kind in PROFILES]


@dataclass(frozen=True)
class Measurement(Result):
    """Everything a design was measured on for the verdict."""

    design: str = field(metadata=note("the design's name"))
    values: list[Measured] = field(metadata=note("every measured value"))
    maneuvers: list[ManeuverGaps] = field(metadata=note("the gaps of each nonlinear run"))
    sweep: SpeedSweep = field(metadata=note("the damping sweep from lift-off to cruise"))


# ------------------------------------------------------------- the maneuvers, in workers


_MODELS: dict[str, NonlinearModel] = {}


def _model(design: Design) -> NonlinearModel:
    """The design's nonlinear 7-DOF model, built once per process."""
    from podsim.design import design_hash
    from podsim.equilibrium import solve
    from podsim.models.nonlinear import build_nonlinear

    key = design_hash(design)
    if key not in _MODELS:
        _MODELS.clear()
        _MODELS[key] = build_nonlinear(solve(design), "7dof")
    return _MODELS[key]


def maneuver_run(design: Design, profile: Profile, t_end: float) -> Any:
    """One nonlinear maneuver of ``design`` as the verdict runs it: from rest at the trim,
    with the cabin's passenger points, an unstable operating point run all the same (the
    damping criterion fails it on its own; its gaps are still worth knowing).

    Returns
    -------
    xarray.Dataset
        The run (:func:`podsim.analysis.simulation.simulate_checked`).
    """
    from podsim.analysis.passengers import cabin_points
    from podsim.analysis.simulation import simulate_checked

    return simulate_checked(_model(design), profile, t_end=t_end, allow_unstable=True,
                            points=cabin_points(design))


def run_maneuver(design: Design, profile: Profile, t_end: float) -> ManeuverGaps:
    """One nonlinear maneuver of ``design`` (:func:`maneuver_run`) and its gaps
    (:func:`maneuver_gaps`)."""
    return maneuver_gaps(profile.name, maneuver_run(design, profile, t_end))


def _sweep(design: Design) -> SpeedSweep:
    """The damping sweep of ``design`` with its trim (a worker's task)."""
    from podsim.equilibrium import solve

    return speed_sweep(design, equilibrium=solve(design))


def _guideway(design: Design) -> GuidewayRun:
    """The cruise of ``design`` over :data:`~podsim.fitness.measure.GUIDEWAY` (a worker's
    task)."""
    from podsim.analysis.ride import guideway_run
    from podsim.equilibrium import solve

    return guideway_run(solve(design), GUIDEWAY)


def run_maneuvers(design: Design, profiles: Sequence[Profile], t_end: float = DEFAULT.t_end,
                  jobs: int = 1, done: Callable[[int, str], None] | None = None
                  ) -> list[ManeuverGaps]:
    """The nonlinear maneuvers of ``design``, in ``jobs`` worker processes (1: here).

    Parameters
    ----------
    design : Design
    profiles : sequence of Profile
    t_end : float
        Simulated time of each run [s].
    jobs : int
        Worker processes; every process builds the same model from the same design, so the
        results do not depend on it.
    done : callable, optional
        Called with (index, name) as each maneuver's result is collected, in order.

    Returns
    -------
    list of ManeuverGaps
        In the order of ``profiles``.
    """
    out: list[ManeuverGaps] = []
    if jobs <= 1 or len(profiles) <= 1:
        for i, p in enumerate(profiles):
            out.append(run_maneuver(design, p, t_end))
            if done is not None:
                done(i, p.name)
        return out
    import multiprocessing

    # "spawn": a fresh interpreter per worker, safe whatever threads this one runs.
    with ProcessPoolExecutor(min(jobs, len(profiles)),
                             multiprocessing.get_context("spawn")) as pool:
        futures = [pool.submit(run_maneuver, design, p, t_end) for p in profiles]
        for i, (p, fut) in enumerate(zip(profiles, futures, strict=True)):
            out.append(fut.result())
            if done is not None:
                done(i, p.name)
    return out


# ------------------------------------------------------------- measure and judge


def measure(design: Design, *, equilibrium: Equilibrium | None = None,
            gaps: Sequence[ManeuverGaps] | None = None,
            profiles: Sequence[Profile] | None = None, t_end: float = DEFAULT.t_end,
            jobs: int = 1, progress: ProgressCallback | None = None,
            label: str = "", start: int = 0, total: int | None = None,
            sweep: SpeedSweep | None = None, guideway: GuidewayRun | None = None,
            ride: bool = True,
            guideway_limits: tuple[float, float] | None = None) -> Measurement:
    """Every value the criteria judge, for one explicit design.

    Parameters
    ----------
    design : Design
    equilibrium : Equilibrium, optional
        The design's trim when the caller has it.
    gaps : sequence of ManeuverGaps, optional
        The maneuvers when the caller has run them (a study); otherwise ``profiles`` are run.
    sweep : SpeedSweep, optional
        The damping sweep (:func:`~podsim.fitness.measure.speed_sweep`) when the caller has
        it; otherwise it is computed.
    guideway : GuidewayRun, optional
        The cruise over :data:`~podsim.fitness.measure.GUIDEWAY` when the caller has it;
        otherwise it is run when ``ride`` is True (else its criteria are not measured).
    ride : bool
        Run the cruise over the guideway when it is not given.
    guideway_limits : (float, float), optional
        The guideway criteria's limits (gap ratio, a_w), for the smoothness they ask for.
    profiles : sequence of Profile, optional
        Default :func:`default_profiles`; empty: no maneuvers (their criteria are then not
        measured).
    t_end : float
        Simulated time of each maneuver [s].
    jobs : int
        Worker processes for the maneuvers.
    progress : callable, optional
        Called with a Progress at each step.
    label : str
        Prefix of the progress steps (e.g. the design's name).
    start, total : int
        Steps already reported and the total of the whole job (default: this design's
        :func:`steps`), when this measurement is part of a longer one.

    Returns
    -------
    Measurement
    """
    from podsim.equilibrium import solve

    todo = [] if gaps is not None else list(default_profiles() if profiles is None
                                            else profiles)
    whole = total if total is not None else 2 + len(todo)

    def step(index: int, name: str, detail: str = "") -> None:
        report(progress, Progress(f"{label}{name}", start + index, whole, detail))

    step(1, "trim and figures of merit")
    eq = equilibrium if equilibrium is not None else solve(design)
    values = static_values(eq)
    pending = sum([sweep is None, guideway is None and ride, gaps is None and bool(todo)])
    if jobs > 1 and pending > 1:
        sweep, gaps, guideway = _in_pool(design, todo, t_end, jobs, step, sweep, gaps,
                                         guideway, ride)
    step(2, "modal damping from lift-off to cruise")
    if sweep is None:
        sweep = speed_sweep(design, equilibrium=eq)
    values += damping_values(sweep)
    if gaps is None:
        gaps = [] if not todo else run_maneuvers(design, todo, t_end, jobs,
                             lambda i, name: step(3 + i, "nonlinear maneuvers",
                                                  f"{name} ({i + 1}/{len(todo)})"))
    values += gap_values(gaps) + comfort_values(gaps)
    if guideway is None and ride:
        from podsim.analysis.ride import guideway_run

        step(2, "cruise over a rough guideway", GUIDEWAY)
        guideway = guideway_run(eq, GUIDEWAY)
    values += guideway_values(guideway, guideway_limits)
    return Measurement(design.name, values, list(gaps), sweep)


def _in_pool(design: Design, todo: Sequence[Profile], t_end: float, jobs: int,
             step: Callable[..., None], sweep: SpeedSweep | None,
             gaps: Sequence[ManeuverGaps] | None, guideway: GuidewayRun | None, ride: bool
             ) -> tuple[SpeedSweep | None, list[ManeuverGaps] | None, GuidewayRun | None]:
    """The sweep, the maneuvers and the guideway run that are still to do, in ``jobs``
    worker processes at once (the sweep first: it is the longest task); each is what it is
    when run alone (every process builds the same model from the same design)."""
    import multiprocessing

    runs = list(todo) if gaps is None else []
    width = min(jobs, sum([sweep is None, guideway is None and ride]) + len(runs))
    with ProcessPoolExecutor(width, multiprocessing.get_context("spawn")) as pool:
        f_sweep = pool.submit(_sweep, design) if sweep is None else None
        f_runs = [pool.submit(run_maneuver, design, p, t_end) for p in runs]
        f_ride = pool.submit(_guideway, design) if guideway is None and ride else None
        for i, (p, fut) in enumerate(zip(runs, f_runs, strict=True)):
            fut.result()
            step(3 + i, "nonlinear maneuvers", f"{p.name} ({i + 1}/{len(runs)})")
        out_runs = [fut.result() for fut in f_runs] if gaps is None else list(gaps)
        out_sweep = f_sweep.result() if f_sweep is not None else sweep
        out_ride = f_ride.result() if f_ride is not None else guideway
    return out_sweep, out_runs, out_ride


def verdict_of(measured: Measurement, criteria: Criteria,
               other: Measurement | None = None) -> Verdict:
    """:func:`~podsim.fitness.verdict.judge` of a measurement, with the other cushion law's
    values beside the cushion-dependent ones."""
    from podsim.fitness.criteria import SPECS

    shown = None
    if other is not None:
        shown = [m for m in other.values if SPECS[m.criterion].cushion_law]
    return judge(measured.values, criteria, design=measured.design,
                 maneuvers=[g.maneuver for g in measured.maneuvers], sweep=measured.sweep,
                 other=shown, other_name=other.design if other is not None else None)


def check_design(design: Design, criteria: Criteria | None = None, *,
                 twin: Design | None = None, equilibrium: Equilibrium | None = None,
                 gaps: Sequence[ManeuverGaps] | None = None,
                 profiles: Sequence[Profile] | None = None, t_end: float = DEFAULT.t_end,
                 jobs: int = 1, progress: ProgressCallback | None = None,
                 sweep: SpeedSweep | None = None,
                 guideway: GuidewayRun | None = None) -> Verdict:
    """Measure ``design`` (and its cushion-law ``twin``) and judge it.

    Parameters
    ----------
    design : Design
    criteria : dict of str to Criterion, optional
        Default :func:`~podsim.fitness.criteria.load_criteria` (the shipped ones).
    twin : Design, optional
        The same pod with the other cushion law; its cushion-dependent values are shown beside
        the design's.
    equilibrium, gaps, sweep, guideway : optional
        What the caller already computed for ``design`` (a study's trim, nonlinear runs,
        :func:`~podsim.fitness.measure.speed_sweep` and cruise over the guideway).
    profiles : sequence of Profile, optional
        The maneuvers to run where they were not given (default :func:`default_profiles`;
        none when the gap criteria are off).
    t_end : float
        Simulated time of each maneuver [s].
    jobs : int
        Worker processes for the maneuvers.
    progress : callable, optional

    Returns
    -------
    Verdict
    """
    crit = criteria if criteria is not None else load_criteria()
    runs = list(default_profiles() if profiles is None else profiles)
    if not needs_maneuvers(crit):
        runs = []
    first = 2 + (0 if gaps is not None else len(runs))
    total = first + (0 if twin is None else 2 + len(runs))
    ride = any(crit[name].on for name in GUIDEWAY_CRITERIA if name in crit)
    limits = (crit["guideway_gap"].limit, crit["guideway_comfort"].limit) \
        if all(name in crit for name in GUIDEWAY_CRITERIA) else None
    mine = measure(design, equilibrium=equilibrium, gaps=gaps, sweep=sweep, profiles=runs,
                   t_end=t_end, jobs=jobs, progress=progress,
                   label="" if twin is None else f"{design.name}: ", total=total,
                   guideway=guideway, ride=ride, guideway_limits=limits)
    other = None
    if twin is not None:
        other = measure(twin, profiles=runs, t_end=t_end, jobs=jobs, progress=progress,
                        label=f"{twin.name}: ", start=first, total=total, ride=ride,
                        guideway_limits=limits)
    return verdict_of(mine, crit, other)


def needs_maneuvers(criteria: Criteria) -> bool:
    """Whether a criterion that reads the nonlinear maneuvers is on."""
    return any(criteria[name].on for name in MANEUVER_CRITERIA if name in criteria)


def twin_of(source: object) -> str | None:
    """The built-in twin of a preset given by name (:data:`CUSHION_TWINS`), else None."""
    return CUSHION_TWINS.get(source) if isinstance(source, str) else None


__all__ = ["CUSHION_TWINS", "Measurement", "check_design", "default_profiles",
           "maneuver_run", "measure", "run_maneuvers", "twin_of", "verdict_of"]
