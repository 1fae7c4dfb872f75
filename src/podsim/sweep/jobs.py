"""Run, resume and inspect a sweep: the spec sampled, every point measured on an executor,
the results in the folder's Zarr store as they arrive.

A sweep folder holds ``spec.toml`` (the spec as given), ``design.toml`` (the base design, so
a resume does not depend on the original file), ``sweep.zarr`` (the results) and, once every
point has run, the report (:mod:`podsim.sweep.summary`).
"""

from __future__ import annotations

import functools
import os
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from podsim.core.errors import ArgumentError, Problem
from podsim.sweep.evaluate import evaluate_point
from podsim.sweep.measures import MODES, constraint_names, stored
from podsim.sweep.spec import SweepSpec, load_spec, sample, sweep_spec

if TYPE_CHECKING:
    from podsim.core.progress import ProgressCallback
    from podsim.sweep.store import Layout, Status, Store

SPEC_FILE = "spec.toml"
DESIGN_FILE = "design.toml"
#: The executors by name.
EXECUTORS = ("local", "dask")


def as_spec(spec: SweepSpec | Mapping[str, Any] | str | os.PathLike[str]) -> SweepSpec:
    """A spec object from a spec, a mapping or a file path."""
    if isinstance(spec, SweepSpec):
        return spec
    if isinstance(spec, Mapping):
        return sweep_spec(spec)
    return load_spec(spec)


def layout(spec: SweepSpec) -> Layout:
    """The store's variables: every parameter and every stored measure, with units."""
    from podsim.sweep.store import Layout, Variable

    names = constraint_names(spec.constraints, spec.criteria)
    measures = stored(spec.measures, names, [o.measure for o in spec.objectives])
    params = tuple(Variable(p.name, p.unit, f"{p.path} ({p.kind})", "parameter",
                            attrs={"path": p.path, "kind": p.kind,
                                   "choices": ",".join(map(str, p.values)) if p.choices
                                   else ""})
                   for p in spec.parameters)
    return Layout(params, tuple(Variable(m.name, m.unit, m.description, "measure", m.dims)
                                for m in measures),
                  {"mode": list(range(1, MODES + 1))})


def provenance(spec: SweepSpec) -> dict[str, Any]:
    """What the results depend on: podsim's version, the spec's and the base design's
    hashes, the sampling and the constraints."""
    from podsim.core.provenance import podsim_version
    from podsim.design.io import design_hash

    return {"podsim_version": podsim_version(), "spec_sha256": spec.digest(),
            "design": spec.design.name, "design_source": spec.design_source,
            "design_sha256": design_hash(spec.design), "method": spec.method,
            "points": spec.points, "seed": spec.seed, "name": spec.name,
            "constraints": ",".join(constraint_names(spec.constraints, spec.criteria)),
            "objectives": ",".join(f"{o.sense}:{o.measure}" for o in spec.objectives),
            "maneuver_model": spec.maneuver.model, "maneuver_profile": spec.maneuver.profile}


def executor(kind: str = "local", *, workers: int = 2, scheduler: str | None = None) -> Any:
    """The executor: a local process pool, or Dask distributed (a scheduler's address, or a
    LocalCluster of ``workers`` processes).

    Raises
    ------
    ArgumentError
        For an unknown kind or a bad number of workers.
    """
    from podsim.sweep.executors import DaskExecutor, LocalExecutor

    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ArgumentError(Problem("workers", workers, "must be a whole number >= 1"))
    if scheduler is not None:
        kind = "dask"
    if kind not in EXECUTORS:
        raise ArgumentError(Problem("executor", kind, "must be one of " + ", ".join(EXECUTORS)))
    if kind == "dask":
        return DaskExecutor(scheduler, workers)
    return LocalExecutor(workers)


def run_sweep(spec: SweepSpec | Mapping[str, Any] | str | os.PathLike[str],
              out: str | os.PathLike[str], *, executor_kind: str = "local", workers: int = 2,
              scheduler: str | None = None, progress: ProgressCallback | None = None,
              report: bool = True) -> Status:
    """Sample the spec, create the folder's store and measure every point.

    Parameters
    ----------
    spec : SweepSpec, mapping or path
    out : path
        The sweep folder (new, or empty).
    executor_kind : str
        'local' (a process pool) or 'dask'.
    workers : int
        Worker processes (local pool or LocalCluster).
    scheduler : str, optional
        A Dask scheduler's address (then the cluster's own workers run the points).
    progress : callable, optional
        Called with a Progress as points complete.
    report : bool
        Write the report when every point has run.

    Returns
    -------
    Status
        Points done, failed and pending.

    Raises
    ------
    ArgumentError
        For a bad spec or folder (named) before any point runs.

    Examples
    --------
    >>> import podsim
    >>> spec = podsim.sweep_spec({
    ...     "design": "industrial-pod-v1", "measures": ["trim"],
    ...     "constraints": ["load_reserve"],
    ...     "sample": {"method": "factorial"},
    ...     "parameter": [{"path": "cushions.pad.inlet_diameter",
    ...                    "values": ["60 mm", "120 mm"]}]})
    >>> status = podsim.run_sweep(spec, "sweep", workers=1)
    >>> status.done, status.failed, status.pending
    (2, 0, 0)
    >>> podsim.sweep_status("sweep").finished
    True
    """
    from podsim.design.io import dumps
    from podsim.sweep.store import create_store

    s = as_spec(spec)
    ex = executor(executor_kind, workers=workers, scheduler=scheduler)
    store = create_store(out, sample(s), layout(s), provenance(s), block=s.block,
                         files={SPEC_FILE: s.text, DESIGN_FILE: dumps(s.design)})
    return _run(store, s, ex, progress, report, retry_failed=False)


def folder_spec(out: str | os.PathLike[str]) -> SweepSpec:
    """The spec of a sweep folder, with its base design from the folder's own copy.

    Raises
    ------
    ArgumentError
        When the folder's spec or design is missing or no longer matches its results.
    """
    from podsim.sweep.store import open_store

    folder = Path(out)
    store = open_store(folder)
    try:
        text = (folder / SPEC_FILE).read_text(encoding="utf-8")
        data = dict(tomllib.loads(text))
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise ArgumentError(Problem("DIR", str(folder), f"has no readable {SPEC_FILE} "
                                    f"({exc})")) from None
    data["design"] = str(folder / DESIGN_FILE)
    s = sweep_spec(data, text=text)
    from dataclasses import replace

    s = replace(s, design_source=str(store.dataset().attrs.get("design_source", "")))
    if s.digest() != store.dataset().attrs.get("spec_sha256"):
        raise ArgumentError(Problem("DIR", str(folder), f"its {SPEC_FILE} or {DESIGN_FILE} "
                                    "changed since the sweep started; start a new sweep"))
    return s


def resume_sweep(out: str | os.PathLike[str], *, executor_kind: str = "local",
                 workers: int = 2, scheduler: str | None = None, retry_failed: bool = False,
                 progress: ProgressCallback | None = None, report: bool = True) -> Status:
    """Measure the points of a sweep folder that are not done (and, with ``retry_failed``,
    those that failed); finished points are kept, never recomputed.

    Parameters
    ----------
    out : path
        A sweep folder.
    executor_kind, workers, scheduler, progress, report
        As :func:`run_sweep`.
    retry_failed : bool
        Measure the failed points again.

    Returns
    -------
    Status

    Examples
    --------
    >>> import podsim
    >>> spec = podsim.sweep_spec({
    ...     "design": "industrial-pod-v1", "measures": ["trim"],
    ...     "constraints": ["load_reserve"],
    ...     "sample": {"method": "factorial"},
    ...     "parameter": [{"path": "cushions.pad.inlet_diameter",
    ...                    "values": ["60 mm", "120 mm"]}]})
    >>> _ = podsim.run_sweep(spec, "sweep", workers=1, report=False)
    >>> podsim.resume_sweep("sweep", workers=1).done  # nothing left: nothing recomputed
    2
    """
    from podsim.sweep.store import open_store

    s = folder_spec(out)
    ex = executor(executor_kind, workers=workers, scheduler=scheduler)
    return _run(open_store(out), s, ex, progress, report, retry_failed=retry_failed)


def _run(store: Store, spec: SweepSpec, ex: Any, progress: ProgressCallback | None,
         report: bool, retry_failed: bool) -> Status:
    from podsim.sweep.runner import run

    status = run(store, functools.partial(evaluate_point, spec), ex,
                 retry_failed=retry_failed, progress=progress)
    if report and status.pending == 0:
        from podsim.sweep.page import write_report

        write_report(store.directory, spec)
    return status


def sweep_status(out: str | os.PathLike[str]) -> Status:
    """Points done, failed and pending of a sweep folder, with the first errors.

    Parameters
    ----------
    out : path
        A sweep folder (it may be running: the store is read as it stands).

    Returns
    -------
    Status

    Examples
    --------
    >>> import podsim
    >>> spec = podsim.sweep_spec({
    ...     "design": "industrial-pod-v1", "measures": ["trim"],
    ...     "constraints": ["load_reserve"],
    ...     "sample": {"method": "factorial"},
    ...     "parameter": [{"path": "cushions.pad.inlet_diameter",
    ...                    "values": ["60 mm", "120 mm"]}]})
    >>> _ = podsim.run_sweep(spec, "sweep", workers=1, report=False)
    >>> status = podsim.sweep_status("sweep")
    >>> status.total, status.pending
    (2, 0)
    """
    from podsim.sweep.store import open_store

    return open_store(out).status()


def run_optimize(spec: SweepSpec | Mapping[str, Any] | str | os.PathLike[str],
                 out: str | os.PathLike[str], *, generations: int = 8, population: int = 12,
                 executor_kind: str = "local", workers: int = 2, scheduler: str | None = None,
                 check: bool = True, progress: ProgressCallback | None = None) -> Any:
    """Search the spec's ranges for the best design (:mod:`podsim.sweep.find`), write it and
    judge it, with the base design, by the full ``podsim check``.

    Parameters
    ----------
    spec : SweepSpec, mapping or path
        One objective (or two: a Pareto front); every parameter a range holding the base
        design's value.
    out : path
        Folder for ``best.toml`` (or ``front/NN.toml``), the report and ``evaluations.nc``.
    generations, population : int
        The search's effort (population >= 4).
    executor_kind, workers, scheduler
        As :func:`run_sweep`; the checks run in ``workers`` processes.
    check : bool
        Run the full check on the chosen designs and the base design.
    progress : callable, optional

    Returns
    -------
    OptimizeReport

    Examples
    --------
    >>> import podsim
    >>> spec = podsim.sweep_spec({
    ...     "design": "industrial-pod-v1", "measures": ["trim"],
    ...     "constraints": ["tube_clearance"], "sample": {"method": "lhs", "points": 4},
    ...     "parameter": [{"path": "cushions.pad.inlet_diameter",
    ...                    "low": "60 mm", "high": "130 mm"}],
    ...     "objective": [{"measure": "compressor_power", "sense": "min"}]})
    >>> found = podsim.optimize(spec, "search", generations=1, population=4, workers=1,
    ...                         check=False)
    >>> found.evaluations, found.chosen[0].file
    (4, 'best.toml')
    """
    from podsim.sweep.find import optimize_design

    s = as_spec(spec)
    ex = executor(executor_kind, workers=workers, scheduler=scheduler)
    return optimize_design(s, out, generations=generations, population=population,
                           executor=ex, check=check, jobs=workers, progress=progress)


__all__ = ["EXECUTORS", "as_spec", "executor", "folder_spec", "layout", "provenance",
           "resume_sweep", "run_optimize", "run_sweep", "sweep_status"]
