"""Benchmarks, run on demand (`make bench`; `--quick` in CI for a smoke run).

Each benchmark reports its time as a ratio to a baseline measured in the same run on the same
machine, so the numbers compare across machines: the baseline is one vectorised evaluation of
the design's 20 cushions (the unit of work of every force balance).
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections.abc import Callable

import numpy as np


def _time(func: Callable[[], object], repeat: int) -> float:
    runs = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        func()
        runs.append(time.perf_counter() - t0)
    return statistics.median(runs)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="few repeats (smoke run)")
    args = parser.parse_args()
    repeat = 3 if args.quick else 20

    from podsim.analysis import maneuvers
    from podsim.analysis.modal import modes
    from podsim.analysis.timeresponse import simulate
    from podsim.assembly.elements import elements
    from podsim.design import load
    from podsim.equilibrium import solve
    from podsim.models.nonlinear import build_nonlinear
    from podsim.models.views import build
    from podsim.sizing import size

    intent = load("industrial-pod")
    design = size(intent)  # type: ignore[arg-type]
    parts = elements(design)
    c0 = parts.cushions[0]
    gaps = np.array([c.ref_gap for c in parts.cushions])

    eq = solve(design)
    model7 = build(eq, "7dof")
    profile = maneuvers.constant(0.5 * 9.80665, 10.0)
    base = _time(lambda: c0.model.evaluate(c0.supply_pressure, gaps, parts.ambient), repeat * 5)
    cases = {
        "size(intent)": lambda: size(intent),  # type: ignore[arg-type]
        "equilibrium.solve(design)": lambda: solve(design),
        "build(eq, '7dof')": lambda: build(eq, "7dof"),
        "modes(7dof model)": lambda: modes(model7),
        # A study maneuver: 15 s at 1 ms on the 7-DOF model, exact (expm first-order hold).
        "simulate(7dof, constant, 15 s, exact)": lambda: simulate(model7, profile, t_end=15.0),
    }
    if not args.quick:  # the ODE paths are ~50x slower; full runs only
        cases["simulate(7dof, constant, 15 s, ode Radau)"] = lambda: simulate(
            model7, profile, t_end=15.0, solver="ode")
        nonlinear = build_nonlinear(eq, "7dof")
        scurve = maneuvers.scurve(0.5 * 9.80665, 10.0)
        cases["simulate(nonlinear 7dof, scurve, 15 s, lsoda)"] = lambda: simulate(
            nonlinear, scurve, t_end=15.0)
    results = {"baseline_s": base, "baseline": "20-cushion vectorised evaluate"}
    for name, func in cases.items():
        t = _time(func, 1 if "ode" in name else repeat)
        results[name] = {"seconds": t, "ratio_to_baseline": t / base}
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
