"""Quick measurements of the exact LTI path and of batch simulation (not a test, not a benchmark).

    PYTHONPATH=src python scripts/measure_lti.py single          # one maneuver, old loop vs new
    PYTHONPATH=src python scripts/measure_lti.py batch N JOBS [MEASURES]  # N maneuvers

Each batch measurement should run in its own process: peak memory is the process's maxrss.
"""

from __future__ import annotations

import resource
import sys
import time

import numpy as np
import scipy.linalg as sla

import podsim
from podsim.analysis import maneuvers as mv
from podsim.analysis.batch import MEASURES
from podsim.analysis.timeresponse import ExactSolver, StateSpace, simulate

G = 9.80665


def step_by_step(system: StateSpace, profile: mv.Profile, times: np.ndarray,
                 x0: np.ndarray) -> np.ndarray:
    """The exact path as it was: expm first-order hold, one Python step per grid step."""
    knots = profile.breakpoints()
    knots = knots[(knots > times[0]) & (knots < times[-1])]
    grid = np.union1d(times, knots)
    keep = np.searchsorted(grid, times)
    a0 = profile.accel(grid[:-1], side="right")
    a1 = profile.accel(grid[1:], side="left")
    h = np.diff(grid)
    n2 = system.A.shape[0]
    cache: dict[float, tuple[np.ndarray, ...]] = {}
    out = np.empty((grid.size, x0.size))
    out[0] = x = x0
    for i in range(h.size):
        key = round(float(h[i]), 15)
        if key not in cache:
            z = np.zeros((n2 + 2, n2 + 2))
            z[:n2, :n2], z[:n2, n2], z[n2, n2 + 1] = system.A, system.B, 1.0
            e = sla.expm(z * h[i])
            cache[key] = (e[:n2, :n2], e[:n2, n2], e[:n2, n2 + 1])
        phi, g0, g1 = cache[key]
        x = phi @ x + g0 * a0[i] + g1 * (a1[i] - a0[i]) / h[i]
        out[i + 1] = x
    return out[keep]


def best(f, n: int = 5) -> float:
    times = []
    for _ in range(n):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def single() -> None:
    model = podsim.linear_model("industrial-pod", "7dof")
    p = mv.constant(0.5 * G, 10.0)
    ss = StateSpace.from_model(model)
    times = np.linspace(0.0, 15.0, 15001)
    x0 = np.zeros(ss.A.shape[0])
    new = ExactSolver().solve(ss, p, times, x0)[0]
    old = step_by_step(ss, p, times, x0)
    scale = np.abs(old).max(axis=0)
    moving = scale > 1e-9 * scale[:model.size].max()
    err = float((np.abs(new - old)[:, moving].max(axis=0) / scale[moving]).max())
    t_new = best(lambda: ExactSolver().solve(ss, p, times, x0))
    t_old = best(lambda: step_by_step(ss, p, times, x0), 3)
    t_sim = best(lambda: simulate(model, p, t_end=15.0, dt=1e-3))
    print(f"7dof {model.state_size} states, 15001 steps: solver new {t_new * 1e3:.1f} ms, "
          f"old {t_old * 1e3:.1f} ms ({t_old / t_new:.1f}x), max rel. difference {err:.2e}; "
          f"simulate() {t_sim * 1e3:.1f} ms")


def batch(count: int, jobs: int, wanted: tuple[str, ...]) -> None:
    model = podsim.linear_model("industrial-pod", "7dof")
    rng = np.random.default_rng(0)
    means = rng.uniform(0.1, 0.5, count) * G
    kinds = ("constant", "linear", "scurve")
    profiles = [mv.standard(kinds[i % 3], float(means[i]), 10.0, bool(i % 2)) for i in
                range(count)]
    t = time.perf_counter()
    res = podsim.simulate_batch(model, profiles, t_end=15.0, dt=1e-3, jobs=jobs,
                                measures=list(wanted))
    wall = time.perf_counter() - t
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"{count} maneuvers (7dof, 15 s at 1 ms, {'+'.join(wanted)}), jobs {jobs}: {wall:.2f} s, "
          f"{count / wall:.0f} maneuvers/s, peak RSS {rss:.0f} MiB, runs {res.runs}")


if __name__ == "__main__":
    if sys.argv[1] == "single":
        single()
    else:
        batch(int(sys.argv[2]), int(sys.argv[3]),
              tuple(sys.argv[4].split(",")) if len(sys.argv) > 4 else MEASURES)
