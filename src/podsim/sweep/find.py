"""``podsim optimize``: the best design under the spec's constraints, searched from the base
design, then judged by the full ``podsim check``.

The search (:func:`podsim.sweep.optimize.optimize`: pymoo's differential evolution for one
objective, NSGA-II for two) varies the spec's range parameters between their bounds, starting
from the base design's own values; each generation's designs are measured on the executor as
a sweep's points are (:func:`~podsim.sweep.evaluate.evaluate_point`), so the objectives and
constraints are exactly the sweep's. A constraint is met when its relative margin is >= 0; a
point that fails to build or solve is infeasible, never optimal.

The spec's measures are what the search can afford (a linear maneuver instead of the
nonlinear ones, for instance); the chosen design is then checked with every criterion of
``podsim check`` as the command runs it, and so is the base design, so the report says
whether the design passes and whether its smallest margin is larger than the base's.
"""

from __future__ import annotations

import functools
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from podsim.core.errors import ArgumentError, Problem
from podsim.core.progress import Progress, ProgressCallback, report
from podsim.core.results import Result, note
from podsim.sweep.evaluate import evaluate_point
from podsim.sweep.measures import constraint_names, margin_name
from podsim.sweep.spec import SweepSpec

if TYPE_CHECKING:
    from podsim.fitness.verdict import Verdict

#: Default search effort: generations x population evaluations.
GENERATIONS = 8
POPULATION = 12


@dataclass(frozen=True)
class Candidate(Result):
    """A design the search chose, with what the full check says of it."""

    point: int = field(metadata=note("evaluation index"))
    values: dict[str, float] = field(metadata=note("the parameters (SI)"))
    objectives: dict[str, float] = field(metadata=note("the objectives (SI)"))
    margin: float | None = field(metadata=note("the search's smallest constraint margin"))
    file: str = field(metadata=note("the design file written"))
    outcome: str | None = field(default=None, metadata=note("podsim check's verdict (None: "
                                                            "not checked)"))
    check_margin: float | None = field(default=None, metadata=note(
        "podsim check's smallest relative margin over its required criteria"))


@dataclass(frozen=True)
class OptimizeReport(Result):
    """What ``podsim optimize`` found."""

    name: str = field(metadata=note("the spec's name"))
    design: str = field(metadata=note("the base design"))
    algorithm: str = field(metadata=note("the search method and its settings"))
    evaluations: int = field(metadata=note("designs measured"))
    failed: int = field(metadata=note("of which failed to build or solve"))
    feasible: int = field(metadata=note("of which met every constraint"))
    chosen: list[Candidate] = field(metadata=note("the best design (one objective) or the "
                                                  "feasible Pareto front (two)"))
    reference_outcome: str | None = field(metadata=note("podsim check's verdict on the base"))
    reference_margin: float | None = field(metadata=note("its smallest relative margin"))
    reference_objectives: dict[str, float] = field(metadata=note("the base design's "
                                                                 "objectives"))
    history: list[float] = field(metadata=note("the first objective's best feasible value "
                                               "after each generation"))


def _problem_inputs(spec: SweepSpec) -> tuple[np.ndarray, np.ndarray]:
    """Bounds (P, 2) and the start (P,) of the search; every parameter must be a range."""
    bounds, start = [], []
    for i, p in enumerate(spec.parameters):
        where = f"parameter[{i}]"
        if p.kind != "range":
            raise ArgumentError(Problem(where, p.path, "an optimisation varies ranges: give "
                                        "low and high"))
        if p.target == "design":
            base = p.base
        elif p.target == "maneuver":
            base = float(getattr(spec.maneuver, p.field))
        else:
            raise ArgumentError(Problem(where, p.path, "an optimisation does not vary the "
                                        "guideway"))
        if not p.low <= base <= p.high:
            raise ArgumentError(Problem(f"{where}.low", p.low, f"the range must hold the base "
                                        f"value {base:g} (the search starts from it)"))
        bounds.append((p.low, p.high))
        start.append(base)
    return np.asarray(bounds, dtype=float), np.asarray(start, dtype=float)


class _Evaluator:
    """Measures populations on an executor and keeps every evaluation (X, F, G, measures)."""

    def __init__(self, spec: SweepSpec, ex: Any) -> None:
        self.spec, self.ex = spec, ex
        self.names = constraint_names(spec.constraints, spec.criteria)
        self.X: list[np.ndarray] = []
        self.values: list[dict[str, Any] | None] = []
        self.errors: list[str] = []

    def progress(self, callback: ProgressCallback | None) -> ProgressCallback | None:
        """The search's progress in the objective's own sense: the best feasible value so
        far and the designs measured."""
        if callback is None:
            return None
        o = self.spec.objectives[0]

        def event(e: Progress) -> None:
            best = [float(v[o.measure]) for v in self.values if v is not None
                    and float(v.get("feasible", 1.0)) == 1.0]
            shown = "none feasible yet" if not best else (
                f"best {o.measure} {(max(best) if o.sense == 'max' else min(best)):.6g}")
            callback(Progress("optimise", e.index, e.total,
                              f"{shown}, {len(self.values)} designs measured"))

        return event

    def __call__(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        func = functools.partial(evaluate_point, self.spec)
        got: dict[int, Any] = {}
        for start, results in self.ex.map_blocks(func, [(i, X[i:i + 1])
                                                        for i in range(len(X))]):
            got[start] = results[0]
        F = np.full((len(X), len(self.spec.objectives)), np.nan)
        G = np.full((len(X), len(self.names)), np.nan)
        for i in range(len(X)):
            r = got[i]
            self.X.append(np.array(X[i], dtype=float))
            if not r.ok:
                self.values.append(None)
                self.errors.append(r.message)
                continue
            vals = {k: np.asarray(v) for k, v in r.values.items()}
            self.values.append(vals)
            self.errors.append("")
            for j, o in enumerate(self.spec.objectives):
                v = float(vals[o.measure])
                F[i, j] = -v if o.sense == "max" else v
            for j, c in enumerate(self.names):
                G[i, j] = -float(vals[margin_name(c)])
        return F, G


def optimize_design(spec: SweepSpec, out: str | os.PathLike[str], *,
                    generations: int = GENERATIONS, population: int = POPULATION,
                    executor: Any, check: bool = True, jobs: int = 2,
                    progress: ProgressCallback | None = None) -> OptimizeReport:
    """Search the spec's ranges for the best design, write it, and check it.

    Parameters
    ----------
    spec : SweepSpec
        With one or two objectives; its constraints are the search's.
    out : path
        Folder for the chosen designs and the report (new, or one this command wrote).
    generations, population : int
        The search's effort.
    executor : LocalExecutor or DaskExecutor
        Where each generation's designs are measured.
    check : bool
        Run the full ``podsim check`` on the chosen designs and on the base design.
    jobs : int
        Worker processes of those checks.
    progress : callable, optional

    Returns
    -------
    OptimizeReport

    Raises
    ------
    ArgumentError
        Without one or two objectives, for a parameter that is not a range holding the base
        value, or a bad effort.
    """
    from podsim.core.files import check_folder
    from podsim.sweep.optimize import MIN_POPULATION, OptimizeProblem, optimize

    if len(spec.objectives) not in (1, 2):
        raise ArgumentError(Problem("objective", len(spec.objectives), "an optimisation "
                                    "needs one objective (or two for a Pareto front)"))
    for name, value, least in (("generations", generations, 1),
                               ("population", population, MIN_POPULATION)):
        if isinstance(value, bool) or not isinstance(value, int) or value < least:
            raise ArgumentError(Problem(name, value, f"must be a whole number >= {least}"))
    folder = check_folder(out, "--out")
    bounds, start = _problem_inputs(spec)
    ev = _Evaluator(spec, executor)
    with executor:
        problem = OptimizeProblem(spec.names, bounds, start, ev, len(spec.objectives),
                                  len(ev.names), log=tuple(p.scale == "log"
                                                           for p in spec.parameters),
                                  integer=tuple(p.integer for p in spec.parameters))
        result = optimize(problem, seed=spec.seed, generations=generations,
                          population=population, progress=ev.progress(progress))
    found = ([int(result.best)] if len(spec.objectives) == 1 and result.best is not None
             else [int(i) for i in result.front] if len(spec.objectives) == 2 else [])
    # the result's indices, as the evaluations this module kept (the same points, by value)
    picked = [next(j for j, x in enumerate(ev.X) if np.array_equal(x, result.X[i]))
              for i in found]
    folder.mkdir(parents=True, exist_ok=True)  # written only once the search is done
    chosen = _write_chosen(folder, spec, ev, picked)
    ref_outcome = ref_margin = None
    if check:
        chosen, ref_outcome, ref_margin = _checked(spec, chosen, folder, jobs, progress)
    ref_obj: dict[str, float] = {}
    at_start = [i for i, x in enumerate(ev.X) if np.array_equal(x, start)]
    first = ev.values[at_start[0]] if at_start else None
    if first is not None:
        ref_obj = {o.measure: float(first[o.measure]) for o in spec.objectives}
    failed = sum(v is None for v in ev.values)
    feasible = sum(v is not None and float(v.get("feasible", 1.0)) == 1.0 for v in ev.values)
    settings = ", ".join(f"{k} {v}" for k, v in result.settings.items())
    rep = OptimizeReport(spec.name, spec.design.name, f"{result.algorithm}: {settings}",
                         len(ev.values), failed, feasible, chosen, ref_outcome, ref_margin,
                         ref_obj, [(-1.0 if spec.objectives[0].sense == "max" else 1.0)
                                   * float(h) for h in result.best_by_generation[:, 0]])
    from podsim.sweep.page import write_optimize_report

    write_optimize_report(folder, spec, rep, ev)
    return rep


def _write_chosen(folder: Path, spec: SweepSpec, ev: _Evaluator, picked: list[int]
                  ) -> list[Candidate]:
    from podsim.design.io import save
    from podsim.sweep.summary import point_design

    out = []
    for rank, i in enumerate(picked, 1):
        vals = ev.values[i]
        assert vals is not None
        name = "best.toml" if len(picked) == 1 else f"front/{rank:02d}.toml"
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        save(point_design(spec, ev.X[i], i), folder / name)
        margin = float(vals["margin"]) if "margin" in vals else math.nan
        out.append(Candidate(i, dict(zip(spec.names, map(float, ev.X[i]), strict=True)),
                             {o.measure: float(vals[o.measure]) for o in spec.objectives},
                             None if math.isnan(margin) else margin, name))
    return out


def _checked(spec: SweepSpec, chosen: list[Candidate], folder: Path, jobs: int,
             progress: ProgressCallback | None
             ) -> tuple[list[Candidate], str | None, float | None]:
    """The full check of every chosen design and of the base design."""
    from dataclasses import replace

    from podsim import api

    criteria: Mapping[str, Any] = dict(spec.criteria)
    total = len(chosen) + 1
    report(progress, Progress("podsim check", 1, total, f"the base design {spec.design.name}"))
    ref: Verdict = api.check(spec.design, criteria, jobs=jobs)
    out = []
    for k, c in enumerate(chosen, 2):
        report(progress, Progress("podsim check", k, total, c.file))
        v = api.check(folder / c.file, criteria, jobs=jobs)
        out.append(replace(c, outcome=v.outcome, check_margin=v.smallest_margin))
    return out, ref.outcome, ref.smallest_margin


__all__ = ["Candidate", "OptimizeReport", "optimize_design"]
