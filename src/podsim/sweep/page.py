"""The reports of a sweep and of an optimisation: the answer first, then the evidence.

A sweep's report says how many designs pass every constraint and which constraints bind, the
best designs (written as design files), which parameters matter most for each measure, and
shows the feasible region, the parallel coordinates of every point, response surfaces and,
with two objectives, the Pareto front. It is written as ``report.html`` (self-contained),
``report.md`` with ``figures/*.png``, and ``summary.json``; it is computed from the stored
results only, so ``podsim sweep report DIR`` writes it again without solving anything.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from podsim.sweep.measures import margin_name
from podsim.sweep.summary import (
    Ranked,
    SweepSummary,
    feasible_mask,
    summarize,
    unit_of,
    write_best,
)

if TYPE_CHECKING:
    import xarray as xr

    from podsim.report.sweep_html import Section, SweepFigure
    from podsim.report.tables import Table
    from podsim.sweep.find import OptimizeReport, _Evaluator
    from podsim.sweep.spec import SweepSpec

SUMMARY_FILE = "summary.json"
#: Parameters shown in the parallel coordinates and the feasible region, at most.
MAX_AXES = 8


def _shown(value: float, unit: str) -> str:
    from podsim.report.sweep_figures import display_unit

    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "n/a"
    factor, shown = display_unit(unit)
    return f"{value * factor:.4g}" + (f" {shown}" if shown else "")


def _ranked_lines(summary: SweepSummary, measures: Sequence[str], top: int = 2) -> list[str]:
    out = []
    for m in measures:
        rows = [r for r in summary.sensitivity if r.measure == m]
        if not rows:
            continue
        parts = []
        for r in rows[:top]:
            idx = r.total if r.total is not None else r.first_order
            label = "ST" if r.total is not None else "S1"
            parts.append(f"{r.parameter} ({label} {idx:.2f})")
        out.append(f"{m} depends most on " + ", then ".join(parts))
    return out


def answer_lines(summary: SweepSummary, ds: xr.Dataset, spec: SweepSpec) -> tuple[str, str,
                                                                                  list[str]]:
    """The headline, its kind ('holds', 'fails', 'unjudged') and the reasons."""
    measured = summary.done
    if summary.feasible is None:
        headline = (f"{measured:,} of {summary.total:,} designs measured (no constraints "
                    "judged)")
        kind = "unjudged"
    elif summary.feasible:
        share = summary.feasible / max(measured, 1)
        headline = (f"{summary.feasible:,} of {measured:,} measured designs "
                    f"({share:.1%}) pass every constraint")
        kind = "holds"
    else:
        headline = f"FAIL: none of the {measured:,} measured designs passes every constraint"
        kind = "fails"
    reasons = []
    if summary.failed:
        reasons.append(f"{summary.failed:,} points failed to build or solve (their errors are "
                       "listed below); they count as not passing")
    binding = sorted(summary.binding.items(), key=lambda kv: -kv[1])
    if binding and binding[0][1]:
        reasons.append("constraints that fail most: " + ", ".join(
            f"{c} ({n:,} points)" for c, n in binding[:3] if n))
    if summary.best:
        b = summary.best[0]
        what = ", ".join(f"{k} = {_shown(v, unit_of(k, ds))}" for k, v in b.objectives.items())
        margin = "" if b.margin is None else f", smallest margin {b.margin:+.3f}"
        params = ", ".join(f"{p.name} = {_shown(b.values[p.name], p.unit)}"
                           for p in spec.parameters)
        reasons.append(f"best: point {b.point} ({params}){': ' + what if what else ''}"
                       f"{margin}" + (f"; written to {b.file}" if b.file else ""))
    keys = [m for m in ("cushion_gap", "min_cushion_gap", "comfort_vertical", "margin")
            if any(r.measure == m for r in summary.sensitivity)]
    reasons += _ranked_lines(summary, keys)
    return headline, kind, reasons


def _table(caption: str, headers: list[str], rows: list[list[str]],
           numeric: list[bool] | None = None) -> Table:
    from podsim.report.tables import Table

    return Table(headers, rows, numeric or [False] * len(headers), caption)


def _figure(name: str, png: bytes, caption: str) -> SweepFigure:
    from podsim.report.sweep_html import SweepFigure

    return SweepFigure(name, png, caption)


def _sections(summary: SweepSummary, ds: xr.Dataset, spec: SweepSpec) -> list[Section]:
    from podsim.report import sweep_figures as sf
    from podsim.report.sweep_html import Section

    ok = feasible_mask(ds)
    params = [p.name for p in spec.parameters][:MAX_AXES]
    measured = [str(n) for n, v in ds.data_vars.items()
                if v.attrs.get("role") == "measure" and v.dims == ("point",)]
    best = [b.point for b in summary.best]
    out: list[Section] = []
    # -- the feasible region
    figs, tables, text = [], [], []
    if summary.constraints:
        rows = [[c, f"{summary.binding[c]:,}", f"{summary.binding[c] / max(summary.done, 1):.1%}",
                 _shown(float(np.nanmin(ds[margin_name(c)].values)) if summary.done else math.nan,
                        "1")]
                for c in summary.constraints]
        tables.append(_table("Constraints: the measured points each one fails",
                             ["constraint", "points failing", "share", "worst margin"], rows,
                             [False, True, True, True]))
        text.append("A constraint's margin is (value - limit) / |limit| of its criterion for "
                    "the worst cushion or maneuver; a point is feasible when every margin is "
                    ">= 0.")
    if len(params) >= 1 and summary.done:
        figs.append(_figure("feasible-region", sf.feasible_region(ds, params, ok),
                            "The parameters of every point: feasible, infeasible, failed."))
    columns = params + [m for m in (*[o.measure for o in spec.objectives], "margin")
                        if m in ds and m not in params]
    if len(columns) >= 2 and summary.done:
        figs.append(_figure("parallel-coordinates",
                            sf.parallel_coordinates(ds, columns, ok,
                                                    highlight={f"best {i + 1}": p
                                                               for i, p in enumerate(best[:3])}),
                            "Every measured point across its parameters and objectives."))
    out.append(Section("Feasible region", text, tables, figs))
    # -- the best designs
    if summary.best:
        headers = ["rank", "point", *[f"{p.name}" for p in spec.parameters],
                   *[f"{o.sense} {o.measure}" for o in spec.objectives], "margin", "file"]
        rows = [[str(k), str(b.point), *[_shown(b.values[p.name], p.unit)
                                         for p in spec.parameters],
                 *[_shown(b.objectives[o.measure], unit_of(o.measure, ds))
                   for o in spec.objectives],
                 "n/a" if b.margin is None else f"{b.margin:+.3f}", b.file or "-"]
                for k, b in enumerate(summary.best, 1)]
        figs = []
        if len(spec.objectives) == 2:
            from podsim.sweep.optimize import pareto_front
            from podsim.sweep.summary import objective_matrix

            front = pareto_front(objective_matrix(ds, spec), np.where(ok, -1.0, 1.0)[:, None])
            figs.append(_pareto(ds, spec, [int(i) for i in front], ok,
                                "The two objectives of every measured point and the feasible "
                                "Pareto front (the designs written are spread along it)."))
        out.append(Section("Best designs", ["Ranked by the objective (one), the feasible "
                                            "Pareto front (two), or by the smallest margin "
                                            "(none). Each is written as a design file that "
                                            "loads in every podsim command."],
                           [_table("The best feasible points", headers, rows)], figs))
    # -- sensitivity
    if summary.sensitivity:
        order = list(dict.fromkeys(r.measure for r in summary.sensitivity))
        rows = [[r.measure, r.parameter, f"{r.first_order:.3f}" + (
            f" ± {r.first_order_conf:.3f}" if r.first_order_conf is not None else ""),
            "n/a" if r.total is None else f"{r.total:.3f}" + (
                f" ± {r.total_conf:.3f}" if r.total_conf is not None else "")]
            for r in summary.sensitivity]
        figs = [_figure("sensitivity", sf.sensitivity_figure(_index_table(
            summary.sensitivity, order[:6])), "The indices of the first measures.")]
        out.append(Section("Which parameters matter", [
            f"{summary.sensitivity_method}. S1 is the share of a measure's variance a "
            "parameter explains alone, ST its share with all its interactions.",
            *_ranked_lines(summary, order, top=3)],
            [_table("Indices per measure, largest first", ["measure", "parameter", "S1",
                                                           "ST"], rows,
                    [False, False, True, True])], figs))
    else:
        out.append(Section("Which parameters matter", [
            f"No sensitivity indices: {summary.sensitivity_method}."]))
    # -- response surfaces over the two most influential parameters
    ranges = [p.name for p in spec.parameters if p.kind == "range" or p.kind == "values"]
    if len(ranges) >= 2 and summary.done:
        figs = []
        for z in [m for m in ("margin", "cushion_gap", "comfort_vertical",
                              *[o.measure for o in spec.objectives]) if m in measured][:3]:
            rows_z = [r for r in summary.sensitivity if r.measure == z]
            pair = [r.parameter for r in rows_z[:2]] if len(rows_z) >= 2 else ranges[:2]
            keep = _distinct(ds, pair[0], pair[1])
            figs.append(_figure(f"surface-{z}", sf.response_surface(
                ds.isel(point=keep), pair[0], pair[1], z, ok[keep]),
                                f"{z} over {pair[0]} and {pair[1]} (the other parameters "
                                "vary too: each sample is one point)."))
        out.append(Section("Response surfaces", [], [], figs))
    # -- failures
    if summary.errors:
        out.append(Section("Failed points", ["A failed point's design could not be built or "
                                             "levitated, or a solve failed; its message is "
                                             "stored whole in the results (variable 'error')."],
                           [_table("Errors, most frequent first", ["error", "points"],
                                   [[e, f"{n:,}"] for e, n in summary.errors.items()],
                                   [False, True])]))
    return out


def _distinct(ds: xr.Dataset, x: str, y: str) -> np.ndarray:
    """The points with the first of each (x, y) pair: a Saltelli sample repeats its pairs
    (its rows share columns), and a surface over x and y takes each pair once."""
    pairs = np.column_stack([np.asarray(ds[x].values), np.asarray(ds[y].values)])
    _, first = np.unique(pairs, axis=0, return_index=True)
    return np.sort(first)


def _pareto(ds: xr.Dataset, spec: SweepSpec, front: list[int], ok: np.ndarray, caption: str,
            reference: tuple[float, ...] | None = None) -> SweepFigure:
    from podsim.report.sweep_figures import pareto_figure

    o1, o2 = spec.objectives
    png = pareto_figure(np.asarray(ds[o1.measure].values), np.asarray(ds[o2.measure].values),
                        front, ok, labels=(o1.measure, o2.measure),
                        units=(unit_of(o1.measure, ds), unit_of(o2.measure, ds)),
                        reference=None if reference is None else (reference[0], reference[1]))
    return _figure("pareto", png, caption)


def _index_table(rows: Sequence[Ranked], measures: Sequence[str]) -> xr.Dataset:
    import xarray as xr

    params = list(dict.fromkeys(r.parameter for r in rows))
    shape = (len(measures), len(params))
    data = {k: np.full(shape, np.nan) for k in ("S1", "ST", "S1_conf", "ST_conf")}
    for r in rows:
        if r.measure not in measures:
            continue
        i, j = measures.index(r.measure), params.index(r.parameter)
        data["S1"][i, j] = r.first_order
        data["S1_conf"][i, j] = np.nan if r.first_order_conf is None else r.first_order_conf
        data["ST"][i, j] = np.nan if r.total is None else r.total
        data["ST_conf"][i, j] = np.nan if r.total_conf is None else r.total_conf
    return xr.Dataset({k: (("measure", "parameter"), v) for k, v in data.items()},
                      coords={"measure": list(measures), "parameter": params})


def _provenance(ds: xr.Dataset, summary: SweepSummary) -> dict[str, Any]:
    a = ds.attrs
    runs = a.get("runs")
    out = {"sweep": summary.name, "base design": f"{a.get('design')} "
           f"(sha256 {str(a.get('design_sha256', ''))[:16]})",
           "spec sha256": str(a.get("spec_sha256", ""))[:16],
           "sample": f"{summary.method}, {summary.total:,} points, seed {a.get('seed')}",
           "maneuver": f"{a.get('maneuver_profile')} on the {a.get('maneuver_model')} model",
           "podsim": a.get("podsim_version"),
           "compute time": f"{summary.seconds:,.0f} s summed over the points"}
    if runs:
        out["runs"] = runs if isinstance(runs, str) else json.dumps(runs, default=str)
    return out


def write_report(directory: str | os.PathLike[str], spec: SweepSpec) -> SweepSummary:
    """Write the sweep folder's report (HTML, Markdown, figures), ``summary.json`` and the best
    designs, from its stored results.

    Returns
    -------
    SweepSummary
    """
    from podsim.core.files import write_file
    from podsim.report.sweep_html import Answer, SweepPage, render_sweep_html, render_sweep_markdown
    from podsim.sweep.store import open_store

    folder = Path(directory)
    ds = open_store(folder).dataset()
    summary = summarize(ds, spec)
    from dataclasses import replace

    summary = replace(summary, best=write_best(folder, ds, spec, summary))
    headline, kind, reasons = answer_lines(summary, ds, spec)
    page = SweepPage(f"Sweep '{spec.name}' of {spec.design.name}",
                     Answer(headline, kind, reasons), _provenance(ds, summary),
                     _sections(summary, ds, spec))
    figures = folder / "figures"
    figures.mkdir(exist_ok=True)
    for section in page.sections:
        for f in section.figures:
            write_file(figures / f"{f.name}.png", f.png)
    write_file(folder / "report.html", render_sweep_html(page))
    write_file(folder / "report.md", render_sweep_markdown(page, "figures"))
    doc = {"answer": [headline, *reasons], **summary.to_dict()}
    write_file(folder / SUMMARY_FILE, json.dumps(doc, indent=2, default=str) + "\n")
    return summary


def read_summary(directory: str | os.PathLike[str]) -> dict[str, Any] | None:
    """The folder's ``summary.json``, None when it has none."""
    path = Path(directory) / SUMMARY_FILE
    if not path.is_file():
        return None
    data: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
    return data


def write_optimize_report(folder: Path, spec: SweepSpec, rep: OptimizeReport,
                          ev: _Evaluator) -> None:
    """An optimisation's report: the chosen designs and the check's verdicts beside the
    base's, the search's convergence, and every evaluation (``evaluations.nc``)."""
    import xarray as xr

    from podsim.core.files import write_file
    from podsim.report import sweep_figures as sf
    from podsim.report.sweep_html import (
        Answer,
        Section,
        SweepPage,
        render_sweep_html,
        render_sweep_markdown,
    )

    n = len(ev.X)
    X = np.asarray(ev.X) if n else np.empty((0, len(spec.parameters)))
    scalar = sorted({k for v in ev.values if v is not None for k, a in v.items()
                     if np.ndim(a) == 0})
    data: dict[str, Any] = {p.name: ("point", X[:, j], {"role": "parameter", "units": p.unit,
                                                         "path": p.path})
                            for j, p in enumerate(spec.parameters)}
    for k in scalar:
        col = np.array([float(v[k]) if v is not None and k in v else np.nan
                        for v in ev.values])
        data[k] = ("point", col, {"role": "measure", "units": unit_of(k, xr.Dataset())})
    status = np.array([1 if v is not None else 2 for v in ev.values], dtype=np.int8)
    ds = xr.Dataset({k: (d, v, a) for k, (d, v, a) in data.items()})
    ds["status"] = ("point", status)
    ds["error"] = ("point", np.array(ev.errors, dtype=object))
    ok = feasible_mask(ds)
    if rep.chosen:
        c = rep.chosen[0]
        ref = ("" if rep.reference_margin is None else
               f"; the base {rep.design}: {rep.reference_outcome}, smallest margin "
               f"{rep.reference_margin:+.3f}")
        mine = "" if c.check_margin is None else f", smallest margin {c.check_margin:+.3f}"
        headline = (f"{c.outcome or 'not checked'}: {c.file} under podsim check{mine}{ref}")
        kind = ("holds" if c.outcome == "PASS" else "unjudged" if c.outcome is None
                else "fails")
    else:
        headline, kind = f"FAIL: none of {rep.evaluations} designs meets every constraint", \
            "fails"
    reasons = [f"{rep.evaluations} designs measured ({rep.failed} failed, {rep.feasible} "
               f"feasible) by {rep.algorithm}"]
    for c in rep.chosen:
        reasons.append(f"{c.file}: " + ", ".join(
            f"{k} = {_shown(v, unit_of(k, ds))}" for k, v in c.objectives.items())
            + ", ".join([""] + [f"{p.name} = {_shown(c.values[p.name], p.unit)}"
                                for p in spec.parameters]))
    figs = []
    if rep.history:
        o = spec.objectives[0]
        figs.append(_figure("convergence", sf.convergence_figure(
            {f"{o.sense} {o.measure}": rep.history}),
            "The best feasible objective after each generation."))
    chosen = [c.point for c in rep.chosen]
    columns = [p.name for p in spec.parameters][:MAX_AXES] + [
        o.measure for o in spec.objectives if o.measure in ds]
    if len(columns) >= 2 and n:
        figs.append(_figure("parallel-coordinates", sf.parallel_coordinates(
            ds, columns, ok, highlight={f"chosen {i + 1}": p for i, p in enumerate(chosen[:3])}),
            "Every design the search measured."))
    if len(spec.objectives) == 2 and n:
        base = rep.reference_objectives
        figs.append(_pareto(ds, spec, chosen, ok, "Both objectives of every design measured; "
                            "the feasible front joined; the base design marked.",
                            reference=tuple(base[o.measure] for o in spec.objectives)
                            if len(base) == 2 else None))
    rows = [[c.file, c.outcome or "not checked",
             "n/a" if c.check_margin is None else f"{c.check_margin:+.3f}",
             "n/a" if c.margin is None else f"{c.margin:+.3f}"] for c in rep.chosen]
    rows.append([f"base: {rep.design}", rep.reference_outcome or "not checked",
                 "n/a" if rep.reference_margin is None else f"{rep.reference_margin:+.3f}",
                 "-"])
    section = Section("The chosen designs", [
        "podsim check's smallest margin is the smallest relative margin over its required "
        "criteria, each judged on the nonlinear maneuvers as the command runs them; the "
        "search's margin is over the spec's constraints as the spec measures them."],
        [_table("Chosen designs against the base", ["design", "podsim check",
                                                    "check's smallest margin",
                                                    "search's margin"], rows,
                [False, False, True, True])], figs)
    page = SweepPage(f"Optimisation '{spec.name}' of {spec.design.name}",
                     Answer(headline, kind, reasons),
                     {"base design": spec.design.name, "algorithm": rep.algorithm,
                      "spec sha256": spec.digest()[:16]}, [section])
    (folder / "figures").mkdir(exist_ok=True)
    for f in section.figures:
        write_file(folder / "figures" / f"{f.name}.png", f.png)
    write_file(folder / "report.html", render_sweep_html(page))
    write_file(folder / "report.md", render_sweep_markdown(page, "figures"))
    ds.attrs.update({"spec_sha256": spec.digest(), "design": spec.design.name})
    ds["error"] = ds["error"].astype(str)
    ds.to_netcdf(folder / "evaluations.nc")
    write_file(folder / SUMMARY_FILE, json.dumps({"answer": [headline, *reasons],
                                                   **rep.to_dict()}, indent=2,
                                                  default=str) + "\n")


__all__ = ["answer_lines", "read_summary", "write_optimize_report", "write_report"]
