"""Grid convergence of the plenum case on levels 1-2-3 (docs/cfd.md, "Grid error").

``python -m podsim.cfd.studies.plenum_grid --cache-dir DIR --out
src/podsim/cfd/data/plenum_grid.json``
runs (or reads from the cache) the cases of :data:`POINTS` on mesh levels 1, 2 and 3 and
writes lift and mass flow per level, the observed order, the Richardson estimate, the grid
error of the shipped level-1 map and the finite-difference stiffness at 10 kPa (0.9/1.1 mm).
Level 3 is initialised from the converged level-2 field (``PlenumCase(init_level=2)``):
from the ROM field it does not converge (docs/cfd.md, "What did not work").

:func:`grid_summary` does the arithmetic (no OpenFOAM): the unit test recomputes the stored
numbers from the stored lifts with it.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from podsim.cfd.cases.plenum_case import PlenumCase
from podsim.core.jsonsafe import dumps, write_atomic
from podsim.core.provenance import git_revision

#: Refinement ratio between levels (every cell count doubles per direction).
RATIO = 2.0

#: name -> (p_supply [Pa], {level: case overrides}). Gap floats and iteration counts are the
#: ones of the cached level-1/2 runs (the 0.9 mm level-1 point is the shipped map's).
POINTS: dict[str, tuple[float, dict[int, dict[str, Any]]]] = {
    "9.58 kPa / 1 mm": (9580.0, {
        1: {"gap": 1e-3, "iterations": 12000},
        2: {"gap": 1e-3, "iterations": 12000},
        3: {"gap": 1e-3, "iterations": 6000, "init_level": 2},
    }),
    "10 kPa / 0.9 mm": (10000.0, {
        1: {"gap": 0.0009000000000000001, "iterations": 6000},
        2: {"gap": 0.0009, "iterations": 6000},
        3: {"gap": 0.0009, "iterations": 6000, "init_level": 2},
    }),
    "10 kPa / 1.1 mm": (10000.0, {
        1: {"gap": 0.0011, "iterations": 6000},
        2: {"gap": 0.0011, "iterations": 6000},
        3: {"gap": 0.0011, "iterations": 6000, "init_level": 2},
    }),
}
#: The stiffness pair (finite difference at 10 kPa between these two points).
STIFFNESS = ("10 kPa / 0.9 mm", "10 kPa / 1.1 mm")


def specs(points: dict[str, tuple[float, dict[int, dict[str, Any]]]] = POINTS,
          levels: tuple[int, ...] = (1, 2, 3)) -> dict[tuple[str, int], PlenumCase]:
    return {(name, k): PlenumCase(p_supply=ps, level=k, **per[k])
            for name, (ps, per) in points.items() for k in levels if k in per}


def three_grid(values: list[float], ratio: float = RATIO) -> dict[str, float]:
    """Observed order p = ln((f1 - f2)/(f2 - f3))/ln r, Richardson estimate
    f_R = f3 + (f3 - f2)/(r^p - 1) and the relative errors of each level against f_R.

    Non-monotone sequences (the differences change sign) have no order: NaN, and the
    errors are then against the finest grid."""
    f1, f2, f3 = (float(v) for v in values)
    d12, d23 = f1 - f2, f2 - f3
    if d12 * d23 > 0.0 and d23 != 0.0:
        p = math.log(d12 / d23) / math.log(ratio)
        est = f3 + (f3 - f2) / (ratio**p - 1.0)
    else:
        p, est = math.nan, f3
    return {"order": p, "richardson": est, "error_level1": f1 / est - 1.0,
            "error_level2": f2 / est - 1.0, "error_level3": f3 / est - 1.0,
            "convergence_ratio": d23 / d12 if d12 else math.nan}


def grid_summary(points: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """From ``points[name]["levels"][str(k)]`` (lift, mass_flow, gap): per point and quantity
    the three-grid result, and the stiffness -(F(h2) - F(h1))/(h2 - h1) per level."""
    out: dict[str, Any] = {"points": {}, "stiffness": {}}
    for name, pt in points.items():
        lv = pt["levels"]
        if not all(str(k) in lv for k in (1, 2, 3)):
            continue
        out["points"][name] = {q: three_grid([lv[str(k)][q] for k in (1, 2, 3)])
                               for q in ("lift", "mass_flow")}
    a, b = STIFFNESS
    if a in points and b in points:
        ks = []
        for k in (1, 2, 3):
            la, lb = points[a]["levels"].get(str(k)), points[b]["levels"].get(str(k))
            if la and lb:
                ks.append(-(lb["lift"] - la["lift"]) / (lb["gap"] - la["gap"]))
        out["stiffness"] = {"values": ks}
        if len(ks) == 3:
            out["stiffness"].update(three_grid(ks))
    return out


def _block_spread(history: list[float], window: float, blocks: int = 4) -> float:
    """(max - min)/mean of the means of ``blocks`` equal parts of the averaging window (the
    stored, thinned lift history): an estimate of the iterative uncertainty of the window
    mean of a case that settles into a limit cycle."""
    n = max(blocks, round(window * len(history)))
    parts = np.array_split(np.asarray(history[-n:], dtype=np.float64), blocks)
    means = np.array([float(np.mean(q)) for q in parts])
    return float(np.ptp(means) / np.mean(means)) if len(history) >= blocks else math.nan


def main(argv: list[str] | None = None) -> int:
    from podsim.cfd.openfoam.runner import Criteria, run_cases

    ap = argparse.ArgumentParser(prog="python -m podsim.cfd.studies.plenum_grid")
    ap.add_argument("--cache-dir", type=Path, required=True)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=3600.0, help="per case [s]")
    args = ap.parse_args(argv)
    table = specs()
    keys = list(table)
    results = run_cases([table[k] for k in keys], jobs=args.jobs, cache_dir=args.cache_dir,
                        timeout=args.timeout, progress=False)
    points: dict[str, dict[str, Any]] = {}
    for (name, level), res in zip(keys, results, strict=True):
        spec = table[(name, level)]
        row: dict[str, Any] = {
            "status": res.status, "reason": res.reason, "key": res.key,
            "gap": spec.gap, "cells": spec.grid().n_cells,
            "case_overrides": POINTS[name][1][level], "iterations": res.iterations,
            "wall_time_s": res.wall_time, "final_residuals": res.final_residuals,
            "lift_fluctuation": res.extra.get("lift_fluctuation"),
            "lift_block_spread": _block_spread(res.lift_history, spec.window),
            "mass_imbalance": res.mass_imbalance,
            "init": {k: v for k, v in res.extra.items() if k.startswith("init_")},
        }
        if res.converged:
            row.update(lift=res.lift, mass_flow=res.mass_flow_in, pressures=res.pressures)
        points.setdefault(name, {"p_supply": spec.p_supply, "levels": {}})["levels"][
            str(level)] = row
    ok = {n: {**p, "levels": {k: v for k, v in p["levels"].items()
                              if v["status"] == "converged"}} for n, p in points.items()}
    commit = git_revision()
    doc = {
        "kind": "plenum-grid",
        "provenance": {
            "command": "PYTHONPATH=src python -m podsim.cfd.studies.plenum_grid "
                       f"--cache-dir {args.cache_dir} --out {args.out} --jobs {args.jobs} "
                       f"--timeout {args.timeout:g}",
            "date": _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
            "git_commit": commit, "openfoam_version": results[0].openfoam_version,
            "case": "PlenumCase (defaults + case_overrides per level)",
            "base_parameters": PlenumCase(p_supply=1e4, gap=1e-3).params(),
            "criteria": json.loads(json.dumps(
                PlenumCase(p_supply=1e4, gap=1e-3).criteria(Criteria()).__dict__)),
            "refinement_ratio": RATIO,
        },
        "points": points,
        "summary": grid_summary(ok),
    }
    write_atomic(args.out, doc)
    sys.stdout.write(dumps(grid_summary(ok)) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
