"""What a finished sweep says: how many points pass, which are best, which parameters matter.

:func:`summarize` reads a sweep's results and its spec and computes, without solving anything
again: the feasible points (every constraint passes), the best ones by the objectives (one:
ranked; two: the feasible Pareto front), the global sensitivity of every scalar measure to
every parameter (Sobol' indices for a Saltelli sample, first-order RBD-FAST indices for any
other), and the base design's place among them. :func:`write_report` turns it into the
folder's report (HTML and Markdown with figures), ``summary.json`` and the best designs as
design files.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from podsim.core.errors import ArgumentError
from podsim.core.results import Result, note
from podsim.sweep.measures import MEASURES, constraint_names, margin_name

if TYPE_CHECKING:
    import xarray as xr

    from podsim.design.intent import Intent
    from podsim.design.schema import Design
    from podsim.sweep.spec import SweepSpec

#: Best designs written as files, at most.
BEST_FILES = 10
#: Measures whose sensitivity is shown first when they were measured: the smallest gaps and
#: the ride comfort, then the margins.
KEY_MEASURES = ("cushion_gap", "min_cushion_gap", "comfort_vertical", "magnet_gap",
                "guideway_gap", "guideway_comfort", "margin")


@dataclass(frozen=True)
class Ranked(Result):
    """One parameter's share of a measure's variance."""

    measure: str = field(metadata=note("the measure"))
    parameter: str = field(metadata=note("the parameter"))
    first_order: float = field(metadata=note("S1: the share of the variance it explains "
                                             "alone"))
    total: float | None = field(metadata=note("ST: its share with every interaction (None: "
                                              "not estimated by this sample)"))
    first_order_conf: float | None = field(default=None, metadata=note(
        "half-width of S1's confidence interval"))
    total_conf: float | None = field(default=None, metadata=note(
        "half-width of ST's confidence interval"))


@dataclass(frozen=True)
class Best(Result):
    """A chosen point: its index, parameter values and objectives."""

    point: int = field(metadata=note("index in the sweep"))
    values: dict[str, float] = field(metadata=note("the parameters' stored values (SI)"))
    objectives: dict[str, float] = field(metadata=note("the objectives' values (SI)"))
    margin: float | None = field(metadata=note("smallest relative margin over the "
                                               "constraints"))
    file: str | None = field(default=None, metadata=note("the design file written for it"))


@dataclass(frozen=True)
class SweepSummary(Result):
    """A sweep's answer and its evidence."""

    name: str = field(metadata=note("the sweep's name"))
    design: str = field(metadata=note("the base design"))
    method: str = field(metadata=note("the sampling method"))
    total: int = field(metadata=note("points in the sweep"))
    done: int = field(metadata=note("points measured"))
    failed: int = field(metadata=note("points whose design or solve failed"))
    feasible: int | None = field(metadata=note("points that pass every constraint (None: no "
                                               "constraints)"))
    constraints: list[str] = field(metadata=note("the criteria judged"))
    binding: dict[str, int] = field(metadata=note("per constraint, the measured points it "
                                                  "fails"))
    best: list[Best] = field(metadata=note("the best feasible points (ranked, or the Pareto "
                                           "front)"))
    sensitivity: list[Ranked] = field(metadata=note("per measure, each parameter's indices, "
                                                    "largest first"))
    sensitivity_method: str = field(metadata=note("how the indices were estimated"))
    errors: dict[str, int] = field(metadata=note("failed points by the first line of their "
                                                 "error"))
    seconds: float = field(metadata=note("summed compute time of the points [s]"))


def _scalars(ds: xr.Dataset) -> list[str]:
    return [str(n) for n, v in ds.data_vars.items()
            if v.attrs.get("role") == "measure" and v.dims == ("point",)]


def _parameters(ds: xr.Dataset) -> list[str]:
    return [str(n) for n, v in ds.data_vars.items() if v.attrs.get("role") == "parameter"]


def feasible_mask(ds: xr.Dataset) -> np.ndarray:
    """Which points are measured and pass every constraint (all measured points when the
    sweep has no constraints)."""
    done = np.asarray(ds["status"].values) == 1
    if "feasible" not in ds:
        return done
    return done & (np.asarray(ds["feasible"].values) == 1.0)


def objective_matrix(ds: xr.Dataset, spec: SweepSpec) -> np.ndarray:
    """The objectives as minimised, (points, objectives): a maximised one negated; NaN where a
    point was not measured."""
    cols = []
    for o in spec.objectives:
        v = np.asarray(ds[o.measure].values, dtype=float)
        cols.append(-v if o.sense == "max" else v)
    return np.column_stack(cols) if cols else np.empty((ds.sizes["point"], 0))


def choose_best(ds: xr.Dataset, spec: SweepSpec, count: int = BEST_FILES) -> list[int]:
    """The best feasible points: ranked by the one objective, the feasible Pareto front of
    two (in the first objective's order), or by the largest margin without objectives."""
    ok = feasible_mask(ds)
    idx = np.flatnonzero(ok)
    if idx.size == 0:
        return []
    f = objective_matrix(ds, spec)
    if f.shape[1] == 0:
        if "margin" not in ds:
            return []
        m = np.asarray(ds["margin"].values, dtype=float)[idx]
        return [int(i) for i in idx[np.argsort(-m, kind="stable")][:count]]
    if f.shape[1] == 1:
        order = np.argsort(f[idx, 0], kind="stable")
        return [int(i) for i in idx[order][:count]]
    from podsim.sweep.optimize import pareto_front

    g = np.where(ok, -1.0, 1.0)[:, None]
    front = np.asarray(pareto_front(f, g), dtype=int)
    front = front[np.argsort(f[front, 0], kind="stable")]
    if front.size > count:  # evenly along the front, both ends kept
        front = front[np.unique(np.round(np.linspace(0, front.size - 1, count)).astype(int))]
    return [int(i) for i in front]


def sensitivity(ds: xr.Dataset, spec: SweepSpec) -> tuple[list[Ranked], str]:
    """Every scalar measure's indices for every range parameter, largest first.

    A Saltelli sample gives Sobol' first-order and total indices with bootstrap confidence
    intervals (groups with a failed point dropped); any other sample of ranges gives
    first-order indices by RBD-FAST (failed points dropped). Measures that do not vary are
    left out.
    """
    from podsim.sweep import sensitivity as sens

    params = [p for p in spec.parameters if p.kind == "range"]
    if not params or spec.method in ("factorial", "list"):
        return [], "none (a factorial or list sample: see the response surfaces)"
    names = [p.name for p in params]
    cols = [spec.names.index(n) for n in names]
    bounds = np.asarray([[p.low, p.high] for p in params])
    x = np.column_stack([np.asarray(ds[n].values, dtype=float) for n in names])
    out: list[Ranked] = []
    skipped: list[str] = []
    dropped: dict[str, int] = {}
    measures = [m for m in _scalars(ds) if m not in ("feasible", "touchdown")]
    measures.sort(key=lambda m: (KEY_MEASURES.index(m) if m in KEY_MEASURES
                                 else len(KEY_MEASURES), m))
    for m in measures:
        y = np.asarray(ds[m].values, dtype=float)
        finite = y[np.isfinite(y)]
        if finite.size < 8 or np.ptp(finite) <= 1e-12 * max(1.0, float(np.abs(finite).max())):
            continue
        try:
            if spec.method == "saltelli" and len(cols) == len(spec.parameters):
                res = sens.sobol_indices(names, bounds, y, seed=spec.seed, X=x,
                                         log=[p.scale == "log" for p in params])
                dropped[m] = res.groups_dropped
                rows = [Ranked(m, n, float(res.S1[j]), float(res.ST[j]),
                               float(res.S1_conf[j]), float(res.ST_conf[j]))
                        for j, n in enumerate(names)]
            else:
                res1 = sens.first_order_indices(names, bounds, x, y, seed=spec.seed)
                dropped[m] = res1.rows_dropped
                rows = [Ranked(m, n, float(res1.S1[j]), None, float(res1.S1_conf[j]))
                        for j, n in enumerate(names)]
        except ArgumentError as exc:  # too few valid points for this measure: say why
            skipped.append(f"{m}: {exc.problems[0].rule}")
            continue
        rows.sort(key=lambda r: -(r.total if r.total is not None else r.first_order))
        out += rows
    method = ("Sobol' indices (Saltelli sample, SALib), bootstrap 95 % intervals"
              if spec.method == "saltelli" else "first-order indices by RBD-FAST (SALib)")
    if skipped and not out:
        method = f"none: {skipped[0]}"
    lost = max(dropped.values(), default=0)
    if lost:
        method += (f"; up to {lost} Saltelli groups with a failed point left out"
                   if spec.method == "saltelli" else
                   f"; up to {lost} points without a value (failed) left out")
    return out, method


def summarize(ds: xr.Dataset, spec: SweepSpec) -> SweepSummary:
    """The answer of a sweep's results (see the module docstring)."""
    status = np.asarray(ds["status"].values)
    done, failed = int((status == 1).sum()), int((status == 2).sum())
    names = constraint_names(spec.constraints, spec.criteria)
    feasible = int(feasible_mask(ds).sum()) if names else None
    binding = {}
    for c in names:
        v = np.asarray(ds[margin_name(c)].values, dtype=float)
        binding[c] = int(((v < 0) & (status == 1)).sum())
    best = []
    f = objective_matrix(ds, spec)
    for i in choose_best(ds, spec):
        obj = {o.measure: float(ds[o.measure].values[i]) for o in spec.objectives}
        margin = float(ds["margin"].values[i]) if "margin" in ds else None
        best.append(Best(i, {n: float(ds[n].values[i]) for n in spec.names}, obj,
                         None if margin is None or math.isnan(margin) else margin))
    del f
    errors: dict[str, int] = {}
    if failed:
        for e in np.asarray(ds["error"].values)[status == 2]:
            head = str(e).splitlines()[0] if str(e) else "(no message)"
            errors[head] = errors.get(head, 0) + 1
    ranked, method = sensitivity(ds, spec) if done else ([], "none (no point measured)")
    seconds = float(np.nansum(np.asarray(ds["seconds"].values, dtype=float)))
    return SweepSummary(spec.name, spec.design.name, spec.method, int(status.size), done,
                        failed, feasible, names, binding, best, ranked, method,
                        dict(sorted(errors.items(), key=lambda kv: -kv[1])), seconds)


def point_design(spec: SweepSpec, x: Any, point: int) -> Design | Intent:
    """The design (or intent) of a point, with notes saying where its changed values came
    from (the sweep and the point). The notes of the values it keeps are the base's: one
    that quotes a sized quantity (a supply pressure, say) quotes the base's, and the
    description says so."""
    from podsim.design.io import from_dict
    from podsim.design.tree import to_dict
    from podsim.sweep.evaluate import point_inputs

    obj, maneuver, _spectrum, _seed = point_inputs(spec, x)
    data = to_dict(obj)
    notes = dict(data.get("notes", {}))
    for p, v in zip(spec.parameters, x, strict=True):
        if p.target == "design":
            notes[p.path] = (f"Sweep '{spec.name}', point {point}: {p.decode(float(v))!r} "
                             f"(SI; the base {spec.design.name} has {p.base!r}).")
    data["notes"] = notes
    data["name"] = f"{spec.design.name}-{spec.name}-{point}"
    data["description"] = (f"{spec.design.name} as point {point} of the sweep '{spec.name}' "
                           f"changed it (maneuver: {maneuver.profile}, "
                           f"{maneuver.mean_accel / 9.80665:.3g} g mean); its other values "
                           f"and their notes are {spec.design.name}'s, and a note that quotes "
                           f"a sized value quotes {spec.design.name}'s")
    return from_dict(data, f"sweep point {point}")


def write_best(directory: str | os.PathLike[str], ds: xr.Dataset, spec: SweepSpec,
               summary: SweepSummary) -> list[Best]:
    """Write the best points' designs to ``best/NN-point-K.toml``; the entries with their file
    names."""
    from dataclasses import replace

    from podsim.design.io import save

    folder = Path(directory) / "best"
    out = []
    for rank, b in enumerate(summary.best, 1):
        x = [float(ds[n].values[b.point]) for n in spec.names]
        name = f"{rank:02d}-point-{b.point}.toml"
        if any(p.target == "design" for p in spec.parameters):
            folder.mkdir(exist_ok=True)
            save(point_design(spec, x, b.point), folder / name)
            out.append(replace(b, file=f"best/{name}"))
        else:
            out.append(b)
    return out


def unit_of(name: str, ds: xr.Dataset) -> str:
    """A variable's SI unit."""
    if name in ds:
        return str(ds[name].attrs.get("units", "1"))
    return MEASURES[name].unit if name in MEASURES else "1"


__all__ = ["Best", "Ranked", "SweepSummary", "choose_best", "feasible_mask",
           "objective_matrix", "point_design", "sensitivity", "summarize", "write_best"]
