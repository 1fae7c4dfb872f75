"""Many maneuvers on one or more designs at once: per-run measures in bounded memory.

Every run (one design's linear model under one profile, from rest at equilibrium) is the exact
first-order-hold response of :func:`podsim.analysis.timeresponse.simulate`, computed by the
decoupled recursion of :mod:`podsim.analysis.lti` for a chunk of runs at once (the runs are
one more axis of the same array operations). Each chunk's outputs (displacements,
accelerations, gaps, element forces, the dynamic part) are formed only where a measure asks
for them, reduced over time at once, and dropped; so memory is bounded by the chunk
(:data:`CHUNK_BYTES`), not by the number of runs, unless full traces are asked for.
A chunk's outputs are one real matrix product of its block states
(:meth:`~podsim.analysis.lti.Propagator.outputs`), laid out output by output so that every
reduction over time runs along contiguous memory; its ~O x S x K multiply-adds per run (O
outputs, S block states, K steps) are what a run that is not superposed costs at least. The
products and array operations release the GIL, so ``jobs`` threads share the cores.

The measures follow :mod:`podsim.analysis.measures`: ``peak`` (max |q| and when), the
``acceleration`` peak (max |q''|), the ``gap`` minima (the smallest gap and its element and
time; the smallest cushion and magnet gaps; the smallest share of the trim gap; touchdown),
the ``force`` peak (max |element force change|) and ``settling`` (the dynamic peak and the
settling time with its cut-off, :func:`podsim.analysis.measures.settling_times`).

Stability first: every design's operating point is checked
(:func:`podsim.analysis.stability.require`) before anything runs, and an unstable one is
refused unless ``allow_unstable``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from threadpoolctl import threadpool_limits

from podsim.analysis import stability
from podsim.analysis.lti import Propagator, sample
from podsim.analysis.maneuvers import Profile
from podsim.analysis.measures import FLOOR, FRACTION, settling_times
from podsim.analysis.timeresponse import StateSpace, default_dt, modal_parts
from podsim.core.errors import ArgumentError, Problem
from podsim.core.kinds import ElementKind
from podsim.core.progress import Progress, ProgressCallback, report
from podsim.models.linear import LinearModel

#: The measures a batch can reduce (see the module docstring).
MEASURES = ("peak", "acceleration", "gap", "force", "settling")
#: Working memory per chunk of runs [bytes] (the recursion's arrays and the outputs).
CHUNK_BYTES = 96 * 2**20
#: The most steps a run may have (as :func:`podsim.analysis.timeresponse.simulate`).
MAX_STEPS = 2_000_000


@dataclass(frozen=True)
class BatchResult:
    """The measures of every run (``dataset``, an ``xarray.Dataset`` with a ``run``
    dimension and the design and profile of each run as coordinates) and the stability of
    each design (``stability``, in the order of the designs)."""

    dataset: Any
    stability: list[stability.Stability]

    @property
    def runs(self) -> int:
        return int(self.dataset.sizes["run"])


@dataclass(frozen=True)
class _Task:
    """A chunk of work: ``profiles`` on design ``design`` and grid (steps, dt); per profile
    the runs it stands for (``members``) and, when ``superposed``, their scales of it."""

    design: int
    grid: tuple[int, float]
    profiles: list[Profile]
    members: list[list[int]]
    scales: list[list[float]]
    superposed: bool


@dataclass(frozen=True)
class _Plan:
    """What one design's runs need: the propagator, the output maps and their rows."""

    model: LinearModel
    propagator: Propagator
    maps: np.ndarray
    feed: np.ndarray
    rows: dict[str, slice]
    gap0: np.ndarray


def _plan(model: LinearModel, wanted: Sequence[str], traces: bool) -> _Plan:
    """Output rows y = C x + d a(t) for the measures wanted (and the traces)."""
    out = model.outputs()
    n, big = model.size, model.state_size
    eye = np.eye(n, big)
    parts: list[tuple[str, np.ndarray, np.ndarray]] = []
    if "peak" in wanted or traces:
        parts.append(("displacement", eye, np.zeros(n)))
    if "acceleration" in wanted or traces:
        parts.append(("acceleration", out.accel_map, out.accel_input))
    if "gap" in wanted or traces:
        parts.append(("gap", out.gap_map, np.zeros(out.gap_map.shape[0])))
    if "force" in wanted or traces:
        parts.append(("force", out.force_map, np.zeros(out.force_map.shape[0])))
    if "settling" in wanted or traces:
        flex, projector = modal_parts(model)
        # dynamic = q - flex a - q @ projector = q @ (I - projector) - flex a
        parts.append(("dynamic", (np.eye(n) - projector).T @ eye, -flex))
    rows: dict[str, slice] = {}
    start = 0
    for name, c, _ in parts:
        rows[name] = slice(start, start + c.shape[0])
        start += c.shape[0]
    c_all = np.vstack([c for _, c, _ in parts])
    feed = np.concatenate([d for _, _, d in parts])
    ss = StateSpace.from_model(model)
    prop = Propagator.of(ss.A, ss.B)
    return _Plan(model, prop, prop.output_map(c_all), feed, rows, out.gap0)


def _chunk_size(plan: _Plan, steps: int) -> int:
    """Runs per chunk: the block states (S), one complex block's windows (its 2p reals) and
    the outputs (O) with their per-measure temporaries (~2 O), per step and run."""
    prop = plan.propagator
    widest = max((b.width for b in prop.blocks), default=0)
    per_step = 8 * (prop.width + 2 * widest + 3 * len(plan.feed))
    return max(1, int(CHUNK_BYTES // max(per_step * (steps + 1), 1)))


def _outputs(plan: _Plan, profiles: list[Profile], times: np.ndarray) -> np.ndarray:
    """The plan's output rows (O, R, K + 1) of the runs of ``profiles`` (the gaps as changes
    from the trim gap): each output's trace contiguous, for the reductions over time."""
    h = float(times[-1] - times[0]) / (times.size - 1)
    prop = plan.propagator
    if prop.states.size:
        y = prop.outputs(prop.solve(h, sample(profiles, times)), plan.maps, time_major=False)
    else:
        y = np.zeros((len(plan.feed), len(profiles), times.size))
    fed = np.flatnonzero(plan.feed)
    if fed.size:
        a_in = np.stack([p.accel(times, side="right") for p in profiles])  # (R, K + 1)
        for lo, hi in _spans(fed):
            y[lo:hi] += plan.feed[lo:hi, None, None] * a_in
    return y


def _spans(index: np.ndarray) -> list[tuple[int, int]]:
    """The runs of consecutive values in the sorted ``index`` as (first, last + 1)."""
    cuts = np.flatnonzero(np.diff(index) != 1) + 1
    return [(int(part[0]), int(part[-1]) + 1) for part in np.split(index, cuts)]


def _extremes(y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per output and run of y (O, R, K + 1): the largest and smallest value over time and
    their first steps."""
    high_at, low_at = np.argmax(y, axis=2), np.argmin(y, axis=2)  # (O, R)
    high = np.take_along_axis(y, high_at[:, :, None], axis=2)[:, :, 0]
    low = np.take_along_axis(y, low_at[:, :, None], axis=2)[:, :, 0]
    return high, high_at, low, low_at


def _peaks(y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """max |y| over time per run and output (R, O), and its first step (as argmax of |y|
    gives it), from the extremes without forming |y|."""
    high, high_at, low, low_at = _extremes(y)
    size = np.maximum(high, -low)
    at = np.where(high > -low, high_at, np.where(-low > high, low_at,
                                                 np.minimum(high_at, low_at)))
    return size.T, at.T


def _evaluate(plan: _Plan, profiles: list[Profile], times: np.ndarray, wanted: Sequence[str],
              traces: bool) -> dict[str, np.ndarray]:
    """The measures (and traces) of the runs of ``profiles`` on one design, one grid."""
    y = _outputs(plan, profiles, times)
    found: dict[str, np.ndarray] = {}
    rows = plan.rows
    if "peak" in wanted:
        found["peak"], at = _peaks(y[rows["displacement"]])
        found["peak_time"] = times[at]
    if "acceleration" in wanted:
        found["peak_acceleration"] = _peaks(y[rows["acceleration"]])[0]
    if "gap" in wanted:
        dgap = y[rows["gap"]]
        at = np.argmin(dgap, axis=2)  # (G, R)
        low = np.take_along_axis(dgap, at[:, :, None], axis=2)[:, :, 0] + plan.gap0[:, None]
        # The trim gap: the first sample, at rest at equilibrium.
        _gaps(plan, low, at, dgap[:, :, 0] + plan.gap0[:, None], times, found)
    if "force" in wanted:
        found["peak_force"] = _peaks(y[rows["force"]])[0]
    if "settling" in wanted:
        dyn = np.abs(np.moveaxis(y[rows["dynamic"]], 0, -1))  # (R, K + 1, n)
        found["dynamic_peak"] = dyn.max(axis=1)
        found["settling_time"], found["settling_cut_off"] = settling_times(
            times, dyn, plan.model.units, FRACTION, FLOOR)
    if traces:
        for name in ("displacement", "acceleration", "gap", "force", "dynamic"):
            found[f"trace_{name}"] = np.moveaxis(y[rows[name]], 0, -1).copy()
        found["trace_gap"] += plan.gap0
    return found


def _gaps(plan: _Plan, low: np.ndarray, at: np.ndarray, trim: np.ndarray, times: np.ndarray,
          found: dict[str, np.ndarray]) -> None:
    """The gap measures of :func:`podsim.analysis.measures.measures` for a linear run, from each
    gap element's smallest gap ``low`` (G, R), its step ``at`` (G, R) and the trim gap
    ``trim`` (G, R): the smallest gap (its element and time), per kind, and as a share of the
    trim gap."""
    runs = low.shape[1]
    if low.shape[0] == 0:
        for key in ("min_gap", "min_gap_time", "min_cushion_gap", "min_magnet_gap",
                    "min_gap_ratio"):
            found[key] = np.full(runs, np.nan)
        found["min_gap_element"] = np.full(runs, -1)
        found["min_gap_ratio_element"] = np.full(runs, -1)
        found["touchdown"] = np.zeros(runs, dtype=bool)
        return
    which = np.argmin(low, axis=0)
    found["min_gap"] = low[which, np.arange(runs)]
    found["min_gap_element"] = which
    found["min_gap_time"] = times[at[which, np.arange(runs)]]
    gaps = plan.model.gap_elements()
    kinds = [ElementKind(plan.model.elements[i].kind) for i in gaps]
    mins = []
    for cols in ([i for i, k in enumerate(kinds) if k is ElementKind.CUSHION],
                 [i for i, k in enumerate(kinds) if k.is_magnet]):
        mins.append(low[cols].min(axis=0) if cols else np.full(runs, np.nan))
    found["min_cushion_gap"], found["min_magnet_gap"] = mins
    found["touchdown"] = np.nan_to_num(np.fmin(mins[0], mins[1]), nan=np.inf) <= 0.0
    share = low / trim
    ratio_at = np.argmin(share, axis=0)
    found["min_gap_ratio"] = share[ratio_at, np.arange(runs)]
    found["min_gap_ratio_element"] = ratio_at


def _family(profile: Profile) -> tuple[tuple[tuple[float, ...], ...], float]:
    """(key, scale): ``profile`` is ``scale`` times its unit profile (:func:`_unit`), whose
    largest |a| is 1, and two profiles with one key have the same knot times and unit values
    to the bit (so they are scales of one shape, to round-off of their values). A profile
    with no acceleration is its own unit (scale 1). (Plain floats: a few microseconds.)"""
    times, before, after = (np.asarray(x, dtype=float).tolist()
                            for x in (profile.times, profile.before, profile.after))
    scale = max(before + after, key=abs, default=0.0)
    if scale == 0.0 or not math.isfinite(scale):
        scale = 1.0
    return (tuple(times), tuple(v / scale for v in before),
            tuple(v / scale for v in after)), scale


def _unit(profile: Profile, scale: float) -> Profile:
    """``profile`` / ``scale`` (see :func:`_family`)."""
    return replace(profile, before=profile.before / scale, after=profile.after / scale)


def _stats(plan: _Plan, units: list[Profile], times: np.ndarray,
           wanted: Sequence[str]) -> dict[str, np.ndarray]:
    """What the measures of any scale of each unit profile are made of: the extremes of each
    output and their steps (the gaps' as changes from the trim gap, both ways), and the
    settling times (which do not depend on the scale)."""
    y = _outputs(plan, units, times)
    rows = plan.rows
    got: dict[str, np.ndarray] = {}
    if "peak" in wanted:
        got["peak"], got["peak_step"] = _peaks(y[rows["displacement"]])
    if "acceleration" in wanted:
        got["peak_acceleration"] = _peaks(y[rows["acceleration"]])[0]
    if "gap" in wanted:
        high, high_at, low, low_at = _extremes(y[rows["gap"]])  # (G, R)
        got["gap_low_step"], got["gap_high_step"] = low_at, high_at
        got["gap_low"], got["gap_high"] = low, high
    if "force" in wanted:
        got["peak_force"] = _peaks(y[rows["force"]])[0]
    if "settling" in wanted:
        dyn = np.abs(np.moveaxis(y[rows["dynamic"]], 0, -1))  # (R, K + 1, n)
        got["dynamic_peak"] = dyn.max(axis=1)
        got["settling_time"], got["settling_cut_off"] = settling_times(
            times, dyn, plan.model.units, FRACTION, FLOOR)
    return got


def _scaled(plan: _Plan, got: dict[str, np.ndarray], family: np.ndarray, scale: np.ndarray,
            times: np.ndarray, wanted: Sequence[str]) -> dict[str, np.ndarray]:
    """The measures of the runs ``scale`` x unit profile ``family`` from :func:`_stats`.

    From rest at equilibrium every output is linear in the input with no constant, so a run
    s x u has the outputs s x those of u: peaks |s| x the unit's at the same steps; each
    gap's smallest value trim + s x its smallest change (s > 0) or its largest (s < 0); the
    settling times and cut-offs unchanged (every band is a share of the run's own peak)."""
    size = np.abs(scale)[:, None]
    found: dict[str, np.ndarray] = {}
    if "peak" in wanted:
        found["peak"] = size * got["peak"][family]
        found["peak_time"] = times[got["peak_step"][family]]
    if "acceleration" in wanted:
        found["peak_acceleration"] = size * got["peak_acceleration"][family]
    if "gap" in wanted:
        up = scale[None, :] > 0.0
        change = np.where(up, got["gap_low"][:, family], got["gap_high"][:, family])
        at = np.where(up, got["gap_low_step"][:, family], got["gap_high_step"][:, family])
        trim = np.broadcast_to(plan.gap0[:, None], change.shape)
        _gaps(plan, trim + scale[None, :] * change, at, trim, times, found)
    if "force" in wanted:
        found["peak_force"] = size * got["peak_force"][family]
    if "settling" in wanted:
        found["dynamic_peak"] = size * got["dynamic_peak"][family]
        found["settling_time"] = got["settling_time"][family]
        found["settling_cut_off"] = got["settling_cut_off"][family]
    return found


def _check_args(models: Any, profiles: Any, t_end: Any, dt: Any, measures: Any, traces: Any,
                jobs: Any, progress: Any) -> tuple[list[LinearModel], list[Profile], list[str]]:
    from podsim.models.nonlinear import NonlinearModel

    models = [models] if isinstance(models, LinearModel | NonlinearModel) else list(models) \
        if isinstance(models, Sequence) else models
    if not isinstance(models, list) or not models:
        raise ArgumentError(Problem("models", type(models).__name__,
                                    "must be a LinearModel or a non-empty list of them"))
    for i, m in enumerate(models):
        if isinstance(m, NonlinearModel):
            raise ArgumentError(Problem(f"models[{i}]", m.view, "is a nonlinear model: a batch "
                                        "runs linear models (run a nonlinear model with "
                                        "simulate)"))
        if not isinstance(m, LinearModel):
            raise ArgumentError(Problem(f"models[{i}]", type(m).__name__,
                                        "must be a LinearModel"))
        if m.labels != models[0].labels:
            raise ArgumentError(Problem(f"models[{i}]", m.labels, "must have the DOFs of "
                                        f"models[0] ({', '.join(models[0].labels)}): the "
                                        "designs of a batch share one DOF layout"))
    profiles = [profiles] if isinstance(profiles, Profile) else list(profiles) \
        if isinstance(profiles, Sequence) else profiles
    if not isinstance(profiles, list) or not profiles:
        raise ArgumentError(Problem("profiles", type(profiles).__name__,
                                    "must be a Profile or a non-empty list of them"))
    for i, p in enumerate(profiles):
        if not isinstance(p, Profile):
            raise ArgumentError(Problem(f"profiles[{i}]", type(p).__name__,
                                        "must be a podsim.maneuvers Profile"))
    for name, value in (("t_end", t_end), ("dt", dt)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, int | float)
                                  or not (math.isfinite(value) and value > 0.0)):
            raise ArgumentError(Problem(name, value, "must be a finite time > 0 s"))
    wanted = [measures] if isinstance(measures, str) else list(measures) \
        if isinstance(measures, Sequence) else measures
    if not isinstance(wanted, list) or not wanted or any(m not in MEASURES for m in wanted):
        raise ArgumentError(Problem("measures", measures,
                                    f"must be a non-empty list of {', '.join(MEASURES)}"))
    if not isinstance(traces, bool):
        raise ArgumentError(Problem("traces", traces, "must be True or False"))
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ArgumentError(Problem("jobs", jobs, "must be a whole number >= 1"))
    if progress is not None and not callable(progress):
        raise ArgumentError(Problem("progress", type(progress).__name__,
                                    "must be a callable taking a Progress, or None"))
    return models, profiles, wanted


def _grid(profile: Profile, t_end: float | None, step: float) -> tuple[int, float]:
    """(steps, dt) of a run as :func:`podsim.analysis.timeresponse.simulate` sets them (``step``
    the given dt or the design's default)."""
    end = 1.5 * profile.duration if t_end is None else float(t_end)
    if step > end:
        raise ArgumentError(Problem("dt", step, f"must be a time in (0, t_end = {end:g} s]"))
    steps = round(end / step)
    if steps > MAX_STEPS:
        raise ArgumentError(Problem("dt", step, f"gives {steps} steps to {end:g} s; use at "
                                    f"most {MAX_STEPS:,}"))
    return steps, step


def simulate_batch(models: LinearModel | Sequence[LinearModel],
                   profiles: Profile | Sequence[Profile], t_end: float | None = None,
                   dt: float | None = None, *, measures: Sequence[str] = MEASURES,
                   traces: bool = False, jobs: int = 1,
                   progress: ProgressCallback | None = None,
                   allow_unstable: bool = False, superpose: bool = True) -> BatchResult:
    """Every design under every profile: the runs' measures, computed in chunks of runs.

    Run ``i`` is design ``i // len(profiles)`` under profile ``i % len(profiles)``, each as
    :func:`podsim.analysis.timeresponse.simulate` runs it (exact solver, from rest).

    Parameters
    ----------
    models : LinearModel or sequence of LinearModel
        The designs, all with the same DOF labels.
    profiles : Profile or sequence of Profile
        The maneuvers.
    t_end : float, optional
        Simulated time [s]; default 1.5 T of each profile.
    dt : float, optional
        Output step [s]; default :func:`~podsim.analysis.timeresponse.default_dt` of each
        design.
    measures : sequence of str
        Which of :data:`MEASURES` to reduce (default all).
    traces : bool
        Also return every run's outputs against time (``trace_*`` variables, dimensions
        ``run, time, ...``): memory grows with runs x steps; needs one time grid for all runs.
    jobs : int
        Threads working on chunks at once (>= 1), each with one BLAS thread; the results do
        not depend on it.
    progress : callable, optional
        Called with a :class:`~podsim.core.progress.Progress` after each chunk.
    allow_unstable : bool
        Run unstable operating points anyway (their runs are marked ``stable`` = False).
    superpose : bool
        Solve once for all the runs of one design and grid whose profiles are scales of one
        shape (the same knot times, values in one ratio: constant and linear profiles at
        any mean, accelerating or braking; S-curves only where their knots coincide), and
        take each run's measures from that solve scaled (exact: every run starts from rest
        at equilibrium, where the outputs are linear in the input with no constant; equal to
        separate solves to round-off). Not with ``traces``. False solves every run.

    Returns
    -------
    BatchResult
        ``dataset``: per run the measures (``peak``, ``peak_time``, ``peak_acceleration``
        per DOF; ``min_gap``, ``min_gap_element``, ``min_gap_time``, ``min_cushion_gap``,
        ``min_magnet_gap``, ``min_gap_ratio``, ``min_gap_ratio_element``, ``touchdown``;
        ``peak_force`` per element; ``dynamic_peak``, ``settling_time`` (NaN: not settled)
        and ``settling_cut_off`` per DOF), with the design, profile and grid of each run as
        coordinates; ``stability`` per design.

    Raises
    ------
    ArgumentError
        For a bad argument, naming it, its value and the rule.
    UnstableError
        For an unstable design without ``allow_unstable``, naming its growing modes.
    """
    model_list, profile_list, wanted = _check_args(models, profiles, t_end, dt, measures,
                                                   traces, jobs, progress)
    if not isinstance(superpose, bool):
        raise ArgumentError(Problem("superpose", superpose, "must be True or False"))
    checked = [stability.require(m, allow_unstable) for m in model_list]
    runs = [(d, p) for d in range(len(model_list)) for p in range(len(profile_list))]
    steps = [default_dt(m) if dt is None else float(dt) for m in model_list]  # once each
    grids = [_grid(profile_list[p], t_end, steps[d]) for d, p in runs]
    if traces and len(set(grids)) > 1:
        raise ArgumentError(Problem("traces", traces, "needs one time grid for every run "
                                    "(give t_end and dt, and designs with one default dt)"))
    plans = [_plan(m, wanted, traces) for m in model_list]
    tasks: list[_Task] = []
    groups: dict[tuple[int, tuple[int, float]], list[int]] = {}
    for i, (d, _) in enumerate(runs):
        groups.setdefault((d, grids[i]), []).append(i)
    for (d, grid), members in groups.items():
        size = _chunk_size(plans[d], grid[0])
        if not (superpose and not traces):
            tasks += [_Task(d, grid, [profile_list[runs[i][1]] for i in members[j:j + size]],
                            [[i] for i in members[j:j + size]], [], False)
                      for j in range(0, len(members), size)]
            continue
        families: dict[Any, tuple[Profile, list[int], list[float]]] = {}
        for i in members:
            key, scale = _family(profile_list[runs[i][1]])
            if key not in families:
                families[key] = (_unit(profile_list[runs[i][1]], scale), [], [])
            families[key][1].append(i)
            families[key][2].append(scale)
        found_families = list(families.values())
        tasks += [_Task(d, grid, [f[0] for f in part], [f[1] for f in part],
                        [f[2] for f in part], True)
                  for j in range(0, len(found_families), size)
                  for part in [found_families[j:j + size]]]

    def work(task: _Task) -> dict[str, np.ndarray]:
        steps, step = task.grid
        times = np.linspace(0.0, steps * step, steps + 1)
        if not task.superposed:
            return _evaluate(plans[task.design], task.profiles, times, wanted, traces)
        got = _stats(plans[task.design], task.profiles, times, wanted)
        family = np.repeat(np.arange(len(task.members)), [len(m) for m in task.members])
        return _scaled(plans[task.design], got, family, np.concatenate(task.scales), times,
                       wanted)

    results: list[dict[str, np.ndarray]] = []
    done = _progress(progress, len(tasks))
    # One BLAS thread per worker: jobs threads use jobs cores (not jobs x BLAS threads), and
    # every chunk is computed by the same single-threaded kernels whatever jobs is.
    with threadpool_limits(limits=1, user_api="blas"):
        if jobs == 1 or len(tasks) == 1:
            for task in tasks:
                results.append(work(task))
                done()
        else:
            with ThreadPoolExecutor(max_workers=jobs) as pool:
                for found in pool.map(work, tasks):
                    results.append(found)
                    done()
    order = np.array([i for t in tasks for m in t.members for i in m], dtype=int)
    return BatchResult(_dataset(model_list, profile_list, runs, grids, order, results,
                                checked, traces), checked)


def _progress(callback: ProgressCallback | None, total: int) -> Callable[[], None]:
    count = [0]

    def done() -> None:
        count[0] += 1
        report(callback, Progress("batch", count[0], total, "chunk of runs"))

    return done


def _mean(profile: Profile) -> float:
    """``profile.mean`` by the same sums on plain floats (its array form costs ~0.3 ms, the
    whole share of a superposed run)."""
    if profile.duration <= 0.0:
        return 0.0
    v = 0.0
    times, before, after = (np.asarray(x, dtype=float).tolist()
                            for x in (profile.times, profile.before, profile.after))
    for k in range(len(times) - 1):
        h = times[k + 1] - times[k]
        if h <= 0.0 or times[k] >= profile.duration:
            continue
        tau = min(profile.duration - times[k], h)
        j = (before[k + 1] - after[k]) / h
        v_here = v + after[k] * tau + 0.5 * j * tau**2
        v += after[k] * h + 0.5 * j * h**2
        if times[k + 1] >= profile.duration:
            return v_here / profile.duration + 0.0
    return v / profile.duration + 0.0


def _dataset(models: list[LinearModel], profiles: list[Profile], runs: list[tuple[int, int]],
             grids: list[tuple[int, float]], order: np.ndarray,
             results: list[dict[str, np.ndarray]], checked: list[stability.Stability],
             traces: bool) -> Any:
    import xarray as xr

    first = models[0]
    keys = results[0].keys() if results else []
    merged = {k: np.empty_like(np.concatenate([r[k] for r in results]))
              for k in keys}
    for k in keys:
        merged[k][order] = np.concatenate([r[k] for r in results])
    gap_names = [first.elements[i].name for i in first.gap_elements()]
    dims = {"peak": ("run", "dof"), "peak_time": ("run", "dof"),
            "peak_acceleration": ("run", "dof"), "peak_force": ("run", "element"),
            "dynamic_peak": ("run", "dof"), "settling_time": ("run", "dof"),
            "settling_cut_off": ("run", "dof"),
            "trace_displacement": ("run", "time", "dof"),
            "trace_acceleration": ("run", "time", "dof"),
            "trace_gap": ("run", "time", "gap_element"),
            "trace_force": ("run", "time", "element"), "trace_dynamic": ("run", "time", "dof")}
    data: dict[str, Any] = {}
    for k, v in merged.items():
        if k in ("min_gap_element", "min_gap_ratio_element"):
            data[k] = ("run", np.array([gap_names[i] if i >= 0 else "" for i in v]))
        else:
            data[k] = (dims.get(k, ("run",)), v)
    d_of = np.array([d for d, _ in runs])
    p_of = np.array([p for _, p in runs])
    coords: dict[str, Any] = {
        "design_index": ("run", d_of),
        "design": ("run", [str(models[d].operating_point.get("design", "")) for d in d_of]),
        "profile_index": ("run", p_of),
        "profile": ("run", [profiles[p].name for p in p_of]),
        "mean_accel": ("run", np.array([_mean(p) for p in profiles])[p_of], {"units": "m/s^2"}),
        "duration": ("run", [profiles[p].duration for p in p_of], {"units": "s"}),
        "t_end": ("run", [g[0] * g[1] for g in grids], {"units": "s"}),
        "dt": ("run", [g[1] for g in grids], {"units": "s"}),
        "stable": ("run", [checked[d].stable for d in d_of]),
        "dof": ("dof", first.labels),
        "dof_unit": ("dof", first.units),
        "element": ("element", [el.name for el in first.elements]),
        "gap_element": ("gap_element", gap_names),
    }
    if traces:
        steps, step = grids[0]
        coords["time"] = ("time", np.linspace(0.0, steps * step, steps + 1), {"units": "s"})
    return xr.Dataset(data, coords=coords, attrs={"model": first.view, "solver": "exact",
                                                  "settling_fraction": FRACTION})
