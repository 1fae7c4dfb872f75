"""The main job: every analysis podsim has, on one design, written to one folder.

:func:`run_study` computes everything before it writes anything, so a bad design leaves no
partial output: the sizing, the static equilibrium, the 3-DOF and 7-DOF modes, the maneuvers
(by default accelerating and braking x cruise, constant, linear and S-curve at 0.5 g mean over
10 s, on the 7-DOF model, simulated to 15 s), each rerun on the nonlinear 7-DOF model, the
paper's claims 4-6 checked on them, the Table 2 check of both views against MuJoCo and a
Kane's-method model (skipped, and said so, without the ``verify`` extra), the figures and the
reports. :class:`StudySettings` chooses the maneuvers, what to skip, how many processes to use
and how much of the time histories ``results.nc`` keeps.

The folder holds ``design.toml`` (the explicit design), ``summary.json``
(:meth:`StudySummary.to_dict`), ``report.md``, ``report.html``, ``results.nc`` and
``figures/*.png``.
"""

from __future__ import annotations

import math
import os
import sys
import time
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from podsim.analysis.maneuvers import DEFAULT, STANDARD
from podsim.core.errors import ArgumentError, Problem
from podsim.core.progress import Progress, ProgressCallback, report
from podsim.core.results import Result, note, quantity

if TYPE_CHECKING:
    import xarray as xr

    from podsim.analysis.claims import Claim
    from podsim.analysis.maneuvers import Profile
    from podsim.analysis.measures import RunMeasures
    from podsim.analysis.modal import ModalResult
    from podsim.analysis.ride import RideResult
    from podsim.analysis.simulation import RunSummary
    from podsim.analysis.speed_stability import SpeedStability
    from podsim.analysis.varying import SpeedComparison
    from podsim.api import DesignLike
    from podsim.design.schema import Design
    from podsim.equilibrium import Equilibrium
    from podsim.fitness.measure import ManeuverGaps, SpeedSweep
    from podsim.fitness.verdict import Verdict
    from podsim.models.nonlinear import NonlinearModel
    from podsim.report.tables import StiffnessRow
    from podsim.sizing import SizingReport
    from podsim.verify.cache import Cached
    from podsim.verify.compare import Verification

#: The directions a study can run.
DIRECTIONS = ("accelerating", "braking")
#: The parts of a study that :attr:`StudySettings.skip` may leave out.
SKIPPABLE = ("nonlinear", "verification", "figures", "ride", "stability", "speed")
#: What ``results.nc`` may hold (:attr:`StudySettings.keep`).
KEEP = ("summary", "signals", "full")
#: The views the study analyses; the maneuvers run on the last.
VIEWS = ("3dof", "7dof")
#: Speeds of the study's stability sweep (the ``podsim stability`` command's default is finer).
STABILITY_POINTS = 12
#: The models of the study's speed comparison: the paper's fixed-stiffness linear model, the
#: linear time-varying one, and the nonlinear model with the speed following the profile.
SPEED_MODELS = ("linear-fixed", "ltv", "nonlinear-varying")
#: The steps, in the order they are reported (the independent parts run beside the linear
#: maneuvers, the claims and the figures; their steps are reported as their results are
#: collected).
_STEPS = ("load and size", "sizing report", "static equilibrium", "modes", "maneuvers",
          "claims", "figures", "nonlinear check", "verification (MuJoCo, sympy)",
          "ride over rough guideways", "stability across speed", "speed-varying EDS", "verdict",
          "reports", "write results")


def default_jobs() -> int:
    """Two processes, or one on a one-core machine: the study's parts are about two
    processes' worth of work, and each worker costs its own start-up and memory."""
    return min(2, os.cpu_count() or 1)


def _finite(value: Any) -> bool:
    return (isinstance(value, int | float) and not isinstance(value, bool)
            and math.isfinite(value))


def _names(value: Any) -> tuple[str, ...] | None:
    """A tuple of names from a sequence of strings; None for anything else (a bare string)."""
    if isinstance(value, str) or not isinstance(value, Iterable):
        return None
    items = tuple(value)
    return items if all(isinstance(v, str) for v in items) else None


@dataclass(frozen=True)
class StudySettings(Result):
    """What a study runs. Every maneuver is each of ``directions`` x each of ``profiles`` on the
    7-DOF model, from rest at the equilibrium.

    Raises
    ------
    ArgumentError
        Naming each bad field, its value and the rule.
    """

    mean_accel: float = field(default=DEFAULT.mean_accel,
                              metadata=quantity("m/s^2", "mean acceleration of every maneuver "
                                                "(>= 0; braking is its own direction)"))
    duration: float = field(default=DEFAULT.duration, metadata=quantity("s", "maneuver length T"))
    t_end: float = field(default=DEFAULT.t_end,
                         metadata=quantity("s", "simulated time of every run"))
    jerk: float = field(default=DEFAULT.jerk,
                        metadata=quantity("m/s^3", "jerk limit of the S-curve"))
    profiles: tuple[str, ...] = field(default=("cruise", "constant", "linear", "scurve"),
                                      metadata=note("profiles to run: cruise, constant, linear, "
                                                    "scurve"))
    directions: tuple[str, ...] = field(default=DIRECTIONS,
                                        metadata=note("'accelerating' and/or 'braking'"))
    skip: frozenset[str] = field(default=frozenset(),
                                 metadata=note("parts left out: any of 'nonlinear' (the "
                                               "nonlinear rerun of each maneuver), "
                                               "'verification' (MuJoCo and sympy), "
                                               "'figures', 'ride' (cruise over rough "
                                               "guideways), 'stability' (across the speed "
                                               "range), 'speed' (fixed against "
                                               "speed-varying EDS)"))
    jobs: int = field(default_factory=lambda: default_jobs(),
                      metadata=note("processes working at once on the independent parts (the "
                                    "nonlinear reruns, the verification, the damping sweep, "
                                    "the figures): this one and jobs - 1 workers; 1 runs "
                                    "everything in this process (default: 2, 1 on a one-core "
                                    "machine)"))
    keep: str = field(default="summary",
                      metadata=note("what results.nc holds: 'summary', 'signals' or 'full'"))
    twin: str | None = field(default=None,
                             metadata=note("the same pod with the other cushion law (a preset "
                                           "name or file, or 'auto' for a preset's built-in "
                                           "twin), measured for the verdict's cushion-model "
                                           "uncertainty; None: not assessed"))
    allow_unstable: bool = field(default=False,
                                 metadata=note("run an unstable operating point anyway (it is "
                                               "refused otherwise, naming its growing modes); "
                                               "every run is then marked unstable"))

    def __post_init__(self) -> None:
        problems = []
        for name, positive in (("mean_accel", False), ("duration", True), ("t_end", True),
                               ("jerk", True)):
            value = getattr(self, name)
            if not _finite(value) or value < 0 or (positive and value == 0):
                rule = "must be a finite number " + ("> 0" if positive else ">= 0")
                problems.append(Problem(name, value, rule))
            else:
                object.__setattr__(self, name, float(value))
        for name, allowed in (("profiles", tuple(STANDARD)), ("directions", DIRECTIONS)):
            raw = getattr(self, name)
            items = _names(raw)
            if items is None or not items:
                problems.append(Problem(name, raw, "must be a non-empty sequence of names "
                                        f"from {', '.join(allowed)}"))
            elif any(v not in allowed for v in items) or len(set(items)) != len(items):
                problems.append(Problem(name, raw, "must name each of "
                                        f"{', '.join(allowed)} at most once"))
            else:
                object.__setattr__(self, name, items)
        items = _names(self.skip)
        if items is None or any(v not in SKIPPABLE for v in items):
            problems.append(Problem("skip", self.skip, "must be a set of names from "
                                    f"{', '.join(SKIPPABLE)}"))
        else:
            object.__setattr__(self, "skip", frozenset(items))
        if isinstance(self.jobs, bool) or not isinstance(self.jobs, int) or self.jobs < 1:
            problems.append(Problem("jobs", self.jobs, "must be a whole number >= 1"))
        if not isinstance(self.allow_unstable, bool):
            problems.append(Problem("allow_unstable", self.allow_unstable, "must be True or "
                                    "False"))
        if self.keep not in KEEP:
            problems.append(Problem("keep", self.keep, f"must be one of {', '.join(KEEP)}"))
        if self.twin is not None and (not isinstance(self.twin, str) or not self.twin.strip()):
            problems.append(Problem("twin", self.twin, "must be a preset name, a file or "
                                    "'auto'"))
        if not problems and "scurve" in self.profiles:
            need = 4.0 * self.mean_accel / self.duration
            if self.jerk < need:
                problems.append(Problem("jerk", self.jerk, "is too low for the S-curve: it "
                                        f"must be at least 4 mean_accel / duration = {need:g} "
                                        "m/s^3"))
        if problems:
            raise ArgumentError(problems)


@dataclass(frozen=True)
class DesignInfo(Result):
    """Which design a study ran."""

    name: str = field(metadata=note("the design's name"))
    sha256: str = field(metadata=note("SHA-256 of the explicit design's canonical form"))
    source: str | None = field(metadata=note("the preset name or file given; None for an object"))


@dataclass(frozen=True)
class PartTime(Result):
    """Where a study's time went: one part, in the process that ran it."""

    part: str = field(metadata=note("the part (a step, or one of the independent parts)"))
    process: str = field(metadata=note("'main' (the study's own process) or 'worker'"))
    wall: float = field(metadata=quantity("s", "its wall-clock time"))
    cpu: float = field(metadata=quantity("s", "its CPU time in that process"))
    peak_memory: float = field(
        metadata=quantity("MB", "the peak resident memory of that process when the part ended "
                                "(its largest so far, this part's or an earlier one's)"))


@dataclass(frozen=True)
class StudySummary(Result):
    """Everything a study found (``summary.json`` is its :meth:`to_dict`)."""

    design: DesignInfo = field(metadata=note("the design"))
    podsim_version: str = field(metadata=note("the podsim that ran the study"))
    settings: StudySettings = field(metadata=note("what the study ran"))
    sizing: SizingReport = field(metadata=note("the preliminary sizing numbers"))
    equilibrium: Equilibrium = field(metadata=note("the static trim"))
    stiffness: list[StiffnessRow] = field(
        metadata=note("stiffness and damping per element kind of the 7-DOF view"))
    modes: dict[str, ModalResult] = field(metadata=note("the modes of each view"))
    maneuvers: list[RunSummary] = field(
        metadata=note("every maneuver run, with its nonlinear rerun"))
    claims: list[Claim] = field(metadata=note("the paper's claims 4-6 as the runs judge them"))
    warnings: list[str] = field(metadata=note("every warning of the study, once, in order"))
    verification: dict[str, Verification] | None = field(
        metadata=note("the Table 2 check per view; None when it was not run"))
    verification_skipped: str | None = field(metadata=note("why the verification was not run"))
    verdict: Verdict | None = field(
        default=None, metadata=note("is the pod fit to run? (the report's first section)"))
    verification_source: dict[str, str] | None = field(
        default=None, metadata=note("where each view's verification came from: computed, or "
                                    "read from the verification cache"))
    ride: RideResult | None = field(
        default=None, metadata=note("cruise over rough guideways: gaps, comfort, the PSD "
                                    "against the time runs; None when skipped"))
    stability: SpeedStability | None = field(
        default=None, metadata=note("every mode of the 7-DOF view from lift-off to 1.2 x "
                                    "cruise, hybrid and EDS-only; None when skipped"))
    speed_models: SpeedComparison | None = field(
        default=None, metadata=note("fixed against speed-varying EDS, braking to and "
                                    "accelerating from lift-off; None when skipped"))
    timing: list[PartTime] | None = field(
        default=None, metadata=note("the wall and CPU time and peak memory of every part, in "
                                    "the order they were collected (measured: the one part "
                                    "of the summary that differs from run to run)"))


def run_study(design: DesignLike, out_dir: Path, settings: StudySettings = StudySettings(),
              progress: ProgressCallback | None = None, *,
              cache: bool | str | os.PathLike[str] = True) -> StudySummary:
    """Run every analysis on ``design`` and write the results to ``out_dir``.

    Parameters
    ----------
    design : str, path, Intent or Design
        Anything :func:`podsim.api.explicit` accepts; an intent is sized.
    out_dir : Path
        The results folder: created when missing; an earlier podsim results folder is replaced
        whole; a non-empty folder podsim did not write is refused.
    settings : StudySettings
        What to run.
    progress : callable, optional
        Called with a :class:`~podsim.core.progress.Progress` at each step.
    cache : bool or path
        Where the verification (MuJoCo, sympy) is cached by design: True the default folder
        (:func:`podsim.verify.cache.default_folder`), a path that folder, False no cache. A
        cached result is the one the same code and engines computed for the same design; the
        summary's ``verification_source`` says which views came from it.

    Returns
    -------
    StudySummary
        What ``summary.json`` holds.

    Raises
    ------
    ArgumentError
        When ``settings`` is not a StudySettings, or ``cache`` is neither a bool nor a path.
    DesignError
        For a design that is invalid or cannot levitate (nothing is written then).
    SolverError
        When the equilibrium or a time solution fails.

    Examples
    --------
    >>> import podsim
    >>> from podsim.study import StudySettings
    >>> quick = StudySettings(profiles=("constant",), directions=("braking",), skip=frozenset(
    ...     {"nonlinear", "verification", "figures", "ride", "stability", "speed"}))
    >>> summary = podsim.run_study("industrial-pod", "study-out", quick)
    >>> [m.name for m in summary.maneuvers]
    ['braking-constant']
    """
    from dataclasses import replace

    from podsim.analysis import maneuvers
    from podsim.analysis.claims import check
    from podsim.analysis.export import write_results
    from podsim.analysis.modal import modes
    from podsim.analysis.passengers import cabin_points
    from podsim.analysis.simulation import run, warnings
    from podsim.api import explicit as load_explicit
    from podsim.core.files import check_folder, write_folder
    from podsim.core.jsonsafe import dumps as dumps_json
    from podsim.core.provenance import podsim_version
    from podsim.design import design_hash, dumps
    from podsim.equilibrium import solve
    from podsim.models.views import build
    from podsim.report.html import render_html
    from podsim.report.markdown import render_markdown
    from podsim.report.tables import stiffness_rows
    from podsim.sizing import report as sizing_report

    if not isinstance(settings, StudySettings):
        raise ArgumentError(Problem("settings", type(settings).__name__,
                                    "must be a podsim.study.StudySettings"))
    cache_dir = _cache_folder(cache)
    check_folder(out_dir, "out_dir")

    def step(name: str, detail: str = "") -> None:
        report(progress, Progress(name, _STEPS.index(name) + 1, len(_STEPS), detail))

    times: list[PartTime] = []
    clock = _Clock(times)
    with clock("load, size, equilibrium and modes"):
        step("load and size")
        explicit, intent = load_explicit(design)
        twin = _twin(design, settings)
        step("sizing report")
        sizing = sizing_report(explicit, intent)
        step("static equilibrium")
        equilibrium = solve(explicit)
        step("modes")
        models = {view: build(equilibrium, view) for view in VIEWS}
        modal = {view: modes(lm) for view, lm in models.items()}
    profiles = [maneuvers.standard(kind, settings.mean_accel, settings.duration,
                                   direction == "braking", settings.jerk)
                for direction in settings.directions for kind in settings.profiles]
    cabin = cabin_points(explicit)
    # Workers pay off for the parts that take seconds each; without them (the damping sweep
    # and figures only) a worker's start-up costs more than it saves.
    heavy = not {"nonlinear", "verification"} <= settings.skip
    with _Parts(explicit, equilibrium, settings.jobs if heavy else 1) as parts:
        # The parts that need only the design start first, the longest first, so the
        # workers are busy while this process runs the linear maneuvers.
        views = [] if "verification" in settings.skip else [
            parts.submit(f"verification {view}", _verification, view, cache_dir)
            for view in VIEWS]
        # The speed models start from the damping sweep's lift-off speed (one speed-envelope
        # search of the design instead of two): one part.
        sweep = parts.submit("damping sweep" + ("" if "speed" in settings.skip else
                                                " and speed-varying EDS"),
                             _sweep_and_speed, "speed" not in settings.skip)
        stability_part = [] if "stability" in settings.skip else [
            parts.submit("stability across speed", _stability,
                         "figures" not in settings.skip)]
        ride_part = [] if "ride" in settings.skip else [
            parts.submit("ride over rough guideways", _ride, cabin,
                         "figures" not in settings.skip)]
        checks = ([] if "nonlinear" in settings.skip else
                  [parts.submit(f"nonlinear check {p.name}", _nonlinear_check, p,
                                settings.t_end, settings.allow_unstable, cabin)
                   for p in profiles])
        runs: dict[str, xr.Dataset] = {}
        entries = []
        with clock("linear maneuvers"):
            for n, profile in enumerate(profiles, start=1):
                step("maneuvers", f"{profile.name} ({n}/{len(profiles)})")
                runs[profile.name], found = run(models[VIEWS[-1]], profile,
                                                t_end=settings.t_end,
                                                allow_unstable=settings.allow_unstable,
                                                points=cabin)
                entries.append(found)
        step("claims")
        with clock("claims"):
            claims = check(runs)
        names: list[str] = []
        drawn = []
        if "figures" not in settings.skip:
            from podsim.report.figures import figure_runs, study_figure_names

            names = study_figure_names(runs)
            step("figures")
            drawn = [parts.submit(f"figure {name}", _figure, name, modal,
                                  figure_runs(name, runs)) for name in names]
        # This process takes the parts no worker has started yet, from the last submitted
        # (the figures first, then nonlinear checks): every process stays busy to the end.
        parts.help()
        figures = dict(zip(names, parts.collect(drawn, lambda n: None), strict=True))
        nonlinear = parts.collect(checks, lambda n: step(
            "nonlinear check", f"{profiles[n].name} ({n + 1}/{len(profiles)})"))
        verified = parts.collect(views, lambda n: step("verification (MuJoCo, sympy)",
                                                       VIEWS[n]))
        rode = parts.collect(ride_part, lambda n: step("ride over rough guideways"))
        steady = parts.collect(stability_part, lambda n: step("stability across speed"))
        ((swept, comparison),) = parts.collect(
            [sweep], lambda n: None if "speed" in settings.skip else step("speed-varying EDS"))
    times += parts.times
    ride = rode[0][0] if rode else None
    stable = steady[0][0] if steady else None
    for extra in (*rode, *steady):
        figures.update(extra[1])
    if nonlinear:
        entries = [_with_check(e, c) for (c, _), e in zip(nonlinear, entries, strict=True)]
    verification, skipped, sources = _verification_result(verified)
    step("verdict")
    with clock("verdict"):
        verdict = _verdict(explicit, twin, equilibrium, settings, profiles,
                           [g for _, g in nonlinear] if "nonlinear" not in settings.skip
                           else [], swept,
                           lambda event: step("verdict", f"{event.step} {event.detail}".strip()),
                           _low_guideway(ride))
    every = [*sizing.warnings, *equilibrium.warnings,
             *(w for m in modal.values() for w in m.warnings), *warnings(entries)]
    summary = StudySummary(
        design=DesignInfo(explicit.name, design_hash(explicit),
                          str(design) if isinstance(design, str | os.PathLike) else None),
        podsim_version=podsim_version(), settings=settings, sizing=sizing,
        equilibrium=equilibrium, stiffness=stiffness_rows(models[VIEWS[-1]]), modes=modal,
        maneuvers=entries, claims=claims, warnings=list(dict.fromkeys(every)),
        verification=verification, verification_skipped=skipped, verdict=verdict,
        verification_source=sources, ride=ride, stability=stable, speed_models=comparison)
    step("reports")
    with clock("reports"):
        report_md = render_markdown(summary, figures)
        report_html = render_html(summary, figures)
    # The timing goes into summary.json only: the reports stay the same from run to run.
    summary = replace(summary, timing=times)
    files: dict[str, Any] = {
        "design.toml": dumps(explicit),
        "summary.json": dumps_json(summary.to_dict()),
        "report.md": report_md,
        "report.html": report_html,
        "results.nc": lambda path: write_results(runs, path, keep=settings.keep),
        **{f"figures/{name}.png": data for name, data in figures.items()},
    }
    step("write results", f"{len(files)} files to {out_dir}")
    write_folder(out_dir, files, "out_dir")
    return summary


def _cache_folder(cache: bool | str | os.PathLike[str]) -> Path | None:
    """The verification cache folder ``cache`` names (None: no cache)."""
    from podsim.verify.cache import default_folder

    if cache is True:
        return default_folder()
    if cache is False:
        return None
    if isinstance(cache, str | os.PathLike) and os.fspath(cache).strip():
        return Path(os.fspath(cache)).expanduser()
    raise ArgumentError(Problem("cache", cache, "must be True (the default folder), False (no "
                                "cache) or a folder's path"))


def _twin(source: DesignLike, settings: StudySettings) -> Design | None:
    """The explicit design of the settings' twin (None: not asked for)."""
    from podsim.api import explicit as load_explicit
    from podsim.fitness.run import CUSHION_TWINS, twin_of

    if settings.twin is None:
        return None
    name = twin_of(source) if settings.twin == "auto" else settings.twin
    if name is None:
        raise ArgumentError(Problem("twin", settings.twin, "has no built-in twin for this "
                                    "design; built-in twins: " + ", ".join(CUSHION_TWINS)))
    return load_explicit(name)[0]


def _verdict(explicit: Design, twin: Design | None, equilibrium: Equilibrium,
             settings: StudySettings, profiles: list[Profile], gaps: list[ManeuverGaps],
             sweep: SpeedSweep, progress: ProgressCallback,
             guideway: Any = None) -> Verdict:
    """The verdict from the study's own trim, damping sweep and nonlinear runs (none when
    they were skipped: the gap criteria are then not measured); the twin, when asked for, is
    measured in full with the study's maneuvers."""
    from podsim.fitness.run import check_design

    return check_design(explicit, twin=twin, equilibrium=equilibrium, gaps=gaps, sweep=sweep,
                        profiles=profiles if "nonlinear" not in settings.skip else [],
                        jobs=settings.jobs, progress=progress, t_end=settings.t_end,
                        guideway=guideway)


def _low_guideway(ride: RideResult | None) -> Any:
    """The verdict's guideway run from the study's ride part, when it ran."""
    from podsim.fitness.measure import GUIDEWAY

    if ride is None:
        return None
    return next((g for g in ride.runs if g.spectrum == GUIDEWAY), None)


def _with_check(entry: RunSummary, found: RunMeasures) -> RunSummary:
    from dataclasses import replace

    return replace(entry, nonlinear_check=found)


def _verification_result(found: list[Cached | str]
                         ) -> tuple[dict[str, Verification] | None, str | None,
                                    dict[str, str] | None]:
    """The verification per view, why it was not run, and where each view's came from."""
    if not found:
        return None, "skipped by the study's settings", None
    reasons = [r for r in found if isinstance(r, str)]
    if reasons:
        return None, reasons[0], None
    done = {view: v for view, v in zip(VIEWS, found, strict=True) if not isinstance(v, str)}
    return ({view: v.result for view, v in done.items()}, None,
            {view: v.source for view, v in done.items()})


# ------------------------------------------------------------- the independent parts


@dataclass
class _Context:
    """What the independent parts need, built once per process from the explicit design."""

    design: Design
    equilibrium: Equilibrium | None = None
    nonlinear: NonlinearModel | None = field(default=None, repr=False)

    def trim(self) -> Equilibrium:
        if self.equilibrium is None:
            from podsim.equilibrium import solve

            self.equilibrium = solve(self.design)
        return self.equilibrium

    def nonlinear_model(self) -> NonlinearModel:
        if self.nonlinear is None:
            from podsim.models.nonlinear import build_nonlinear

            self.nonlinear = build_nonlinear(self.trim(), VIEWS[-1])
        return self.nonlinear


#: The context of a worker process (set by :func:`_start_worker`).
_WORKER: _Context | None = None


def _start_worker(design: Design) -> None:
    global _WORKER
    _WORKER = _Context(design)


def _nonlinear_check(context: _Context, profile: Profile, t_end: float,
                     allow_unstable: bool = False, points: Any = None
                     ) -> tuple[RunMeasures, ManeuverGaps]:
    """The maneuver on the nonlinear 7-DOF model (gap force laws kept, speed-dependent EDS;
    :mod:`podsim.models.nonlinear`), its linearisation checked first: does it touch down, and
    what margin is left (the run's measures, and its gaps for the verdict)."""
    from podsim.analysis.measures import measures
    from podsim.analysis.simulation import simulate_checked
    from podsim.fitness.measure import maneuver_gaps

    ds = simulate_checked(context.nonlinear_model(), profile, t_end=t_end,
                          allow_unstable=allow_unstable, points=points)
    return measures(ds), maneuver_gaps(profile.name, ds)


def _verification(context: _Context, view: str, cache: Path | None) -> Cached | str:
    """The paper's Table 2 check of ``view`` (from the cache in ``cache`` when it holds it),
    or why it cannot run (MuJoCo or sympy missing: the ``verify`` extra; a design the
    engines do not model, such as pads on mounts)."""
    from podsim.core.errors import DesignError, MissingDependency

    try:
        from podsim.verify.cache import cached_verify

        return cached_verify(context.trim(), view, cache)
    except MissingDependency as exc:
        return str(exc)
    except DesignError as exc:
        return "; ".join(p.rule for p in exc.problems)


def _sweep_and_speed(context: _Context, speed: bool
                     ) -> tuple[SpeedSweep, SpeedComparison | None]:
    """The verdict's damping sweep from lift-off to cruise and, when ``speed``, the speed
    models from the sweep's lift-off speed."""
    from podsim.fitness.measure import speed_sweep

    sweep = speed_sweep(context.design)
    return sweep, _speed_models(context, sweep.lift_off_speed) if speed else None


def _ride(context: _Context, points: Any, draw: bool) -> tuple[RideResult, dict[str, bytes]]:
    """Cruise over the rough guideways (:func:`podsim.analysis.ride.ride_study`), and its
    figures: the transmissibility and the output PSDs at cruise."""
    from podsim.analysis.ride import RIDE_SPECTRA, WAVELENGTHS, ride_study

    eq = context.trim()
    result = ride_study(eq, points=points)
    figures: dict[str, bytes] = {}
    if draw:
        import numpy as np

        from podsim.analysis.track import footprints, frequency_response, stationary
        from podsim.guideway.spectra import spectrum
        from podsim.models.views import build
        from podsim.report.figures import png
        from podsim.report.track_figures import track_psd_figure, transmissibility_figure

        model = build(eq, VIEWS[-1])
        fps = footprints(eq.design)
        resp = frequency_response(model, np.geomspace(0.1, 300.0, 400), footprints=fps,
                                  points=points)
        figures["transmissibility"] = png(transmissibility_figure(resp))
        found = {name: stationary(model, spectrum(name), wavelengths=WAVELENGTHS,
                                  footprints=fps, points=points) for name in RIDE_SPECTRA}
        figures["guideway-psd"] = png(track_psd_figure(found))
    return result, figures


def _stability(context: _Context, draw: bool) -> tuple[SpeedStability, dict[str, bytes]]:
    """Every mode of the 7-DOF view with the EDS circuit states from lift-off to 1.2 x
    cruise, for the design and its EDS-only variant, and the Campbell and root-locus
    figures."""
    from podsim.analysis.speed_stability import VARIANTS, speed_stability

    result = speed_stability(context.design, (VIEWS[-1],), VARIANTS, STABILITY_POINTS,
                             "circuit")
    figures: dict[str, bytes] = {}
    if draw:
        from podsim.report.figures import png
        from podsim.report.stability_figures import campbell_figure, root_locus_figure

        figures["campbell"] = png(campbell_figure(result))
        figures["root-locus"] = png(root_locus_figure(result))
    return result, figures


def _speed_models(context: _Context, lift: float | None) -> SpeedComparison:
    """Fixed against speed-varying EDS (:func:`podsim.analysis.varying.compare_speed_models`)
    over the constant 0.5 g brake from cruise to ``lift`` (the lift-off speed,
    :func:`podsim.fitness.measure.lift_off_speed`) and acceleration back: the paper's fixed
    linear model, the linear time-varying one and the nonlinear model with v(t)."""
    from podsim.analysis.varying import compare_speed_models

    if lift is None:
        raise ArgumentError(Problem("design", context.design.name, "does not levitate at its "
                                    "own speed, so there is no lift-off speed"))
    return compare_speed_models(context.trim(), lift, profiles=("constant",),
                                models=SPEED_MODELS)


def _figure(context: _Context, name: str, modal: dict[str, ModalResult],
            runs: dict[str, xr.Dataset] | None) -> bytes:
    """One figure of the study as PNG bytes."""
    from podsim.report.figures import study_figure

    return study_figure(name, context.design, context.trim(), modal, runs)


def _peak_mb() -> float:
    """This process's peak resident memory so far [MB] (0 where it cannot be read)."""
    try:
        import resource
    except ImportError:  # not on Windows
        return 0.0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return peak / (2**20 if sys.platform == "darwin" else 2**10)  # bytes on macOS, else kB


def _measured(label: str, process: str, func: Callable[..., Any], *args: Any
              ) -> tuple[Any, PartTime]:
    wall, cpu = time.perf_counter(), time.process_time()
    value = func(*args)
    return value, PartTime(label, process, time.perf_counter() - wall,
                           time.process_time() - cpu, _peak_mb())


class _Clock:
    """Times the steps of the study's own process into ``times``."""

    def __init__(self, times: list[PartTime]) -> None:
        self.times = times

    @contextmanager
    def __call__(self, label: str) -> Iterator[None]:
        wall, cpu = time.perf_counter(), time.process_time()
        yield
        self.times.append(PartTime(label, "main", time.perf_counter() - wall,
                                   time.process_time() - cpu, _peak_mb()))


def _in_worker(label: str, func: Callable[..., Any], *args: Any) -> tuple[Any, PartTime]:
    assert _WORKER is not None, "worker process without a context"
    return _measured(label, "worker", func, _WORKER, *args)


class _Parts:
    """Runs the independent parts in this process (``jobs`` 1) or in this process and
    ``jobs`` - 1 worker processes; either way the results come back in the order they were
    submitted and are the same, since every process computes them from the same explicit
    design.

    Parts go to the workers' queue as they are submitted; :meth:`help` has this process take
    the ones no worker has started yet, the last submitted first, so no process idles while
    work is waiting."""

    def __init__(self, design: Design, equilibrium: Equilibrium, jobs: int) -> None:
        self.local = _Context(design, equilibrium)
        self.jobs = jobs
        self.pool: ProcessPoolExecutor | None = None
        self.tasks: list[_Task] = []
        #: The time of each part, as collected.
        self.times: list[PartTime] = []

    def __enter__(self) -> _Parts:
        if self.jobs > 1:
            import multiprocessing

            # "spawn": a fresh interpreter per worker, safe whatever threads this one runs.
            self.pool = ProcessPoolExecutor(self.jobs - 1,
                                            multiprocessing.get_context("spawn"),
                                            initializer=_start_worker,
                                            initargs=(self.local.design,))
        return self

    def __exit__(self, *exc: object) -> None:
        if self.pool is not None:
            self.pool.shutdown(wait=True, cancel_futures=True)

    def submit(self, label: str, func: Callable[..., Any], *args: Any) -> _Task:
        """Queue ``func(context, *args)`` for a worker, or hold it to run in this process;
        ``label`` names it in the timing."""
        future = (self.pool.submit(_in_worker, label, func, *args) if self.pool is not None
                  else None)
        task = _Task(label, func, args, future)
        self.tasks.append(task)
        return task

    def help(self) -> None:
        """Run here every queued part that no worker has started, the last submitted first
        (a worker takes them from the front)."""
        for task in reversed(self.tasks):
            if task.future is not None and task.future.cancel():
                task.future = None
            if task.future is None and not task.ran:
                task.run(self.local)

    def collect(self, tasks: list[_Task], done: Callable[[int], None]) -> list[Any]:
        """The results of ``tasks`` in order; ``done(i)`` as task ``i`` is collected."""
        out = []
        for i, task in enumerate(tasks):
            value, spent = task.result(self.local)
            out.append(value)
            self.times.append(spent)
            done(i)
        return out


@dataclass
class _Task:
    """A part: queued for a worker (``future``), or to run in this process."""

    label: str
    func: Callable[..., Any]
    args: tuple[Any, ...]
    future: Future[tuple[Any, PartTime]] | None
    ran: bool = False
    value: tuple[Any, PartTime] | None = None

    def run(self, context: _Context) -> None:
        self.value = _measured(self.label, "main", self.func, context, *self.args)
        self.ran = True
        self.args = ()  # drop the inputs (a figure's runs) once used

    def result(self, context: _Context) -> tuple[Any, PartTime]:
        """The part's value and its time."""
        if self.future is not None:
            return self.future.result()
        if not self.ran:
            self.run(context)
        assert self.value is not None
        value, self.value = self.value, None  # collected once; the part's memory goes
        return value
