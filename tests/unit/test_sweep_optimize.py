"""The optimiser's plumbing: the Pareto filter, batches, flags, progress, bad arguments."""

from __future__ import annotations

import json
import math
import sys

import numpy as np
import pytest

from podsim.core.errors import ArgumentError, MissingDependency
from podsim.core.progress import Progress
from podsim.sweep.optimize import OptimizeProblem, optimize, pareto_front


def brute_front(f: np.ndarray, g: np.ndarray) -> list[int]:
    """Non-dominated feasible points by the definition, one pair at a time."""
    n = len(f)
    ok = [bool(np.all(np.isfinite(f[i])) and np.all(np.isfinite(g[i])) and np.all(g[i] <= 0))
          for i in range(n)]
    out = []
    for i in range(n):
        if not ok[i]:
            continue
        if not any(ok[j] and all(f[j] <= f[i]) and any(f[j] < f[i]) for j in range(n)):
            out.append(i)
    return out


@pytest.mark.parametrize("n_obj", [1, 2, 3])
def test_pareto_front_matches_brute_force(n_obj: int) -> None:
    rng = np.random.default_rng(n_obj)
    for _ in range(20):
        n = int(rng.integers(1, 120))
        # Rounded to a coarse grid so ties and duplicate points occur.
        f = np.round(rng.random((n, n_obj)) * 6) / 6
        g = rng.normal(-0.5, 1.0, (n, 2))
        f[rng.random(n) < 0.1, 0] = np.nan
        g[rng.random(n) < 0.05, 1] = np.nan
        f[rng.random(n) < 0.03, -1] = np.inf
        assert pareto_front(f, g).tolist() == brute_front(f, g)
    assert pareto_front(np.zeros((0, 2))).tolist() == []
    # Without constraints, a 1-D objective: every point at the minimum, ties included.
    assert pareto_front(np.array([3.0, 1.0, 2.0, 1.0])).tolist() == [1, 3]


def test_pareto_front_checks_shapes() -> None:
    with pytest.raises(ArgumentError, match="G"):
        pareto_front(np.zeros((4, 2)), np.zeros((3, 1)))


def bowl(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return (np.sum((x - 0.3) ** 2, axis=1))[:, None], np.zeros((len(x), 0))


def test_one_batch_per_generation_and_progress() -> None:
    calls: list[int] = []
    events: list[Progress] = []

    def counted(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        calls.append(len(x))
        return bowl(x)

    problem = OptimizeProblem(("a", "b"), np.array([[0.0, 1.0], [0.0, 1.0]]),
                              np.array([0.9, 0.9]), counted)
    res = optimize(problem, seed=1, generations=5, population=8, progress=events.append)
    assert calls == [8] * 5 and res.evaluations == 40
    assert res.generation.tolist() == [g for g in range(1, 6) for _ in range(8)]
    assert [(e.index, e.total) for e in events] == [(i, 5) for i in range(1, 6)]
    assert events[-1].detail == f"best {res.F[res.best, 0]:.6g}"
    assert res.settings["population"] == 8 and res.settings["seed"] == 1
    assert res.settings["variant"] == "DE/best/1/bin" and "differential" in res.algorithm
    assert res.settings["crossover_rate"] == 0.9
    out = json.loads(json.dumps(res.to_dict()))
    assert out["best"] == res.best and len(out["X"]) == 40


def test_integer_and_log_parameters() -> None:
    seen: list[np.ndarray] = []

    def evaluate(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        seen.append(x.copy())
        f = (x[:, 0] - 3.4) ** 2 + (np.log10(x[:, 1]) - 1.0) ** 2
        return f[:, None], np.zeros((len(x), 0))

    problem = OptimizeProblem(("count", "k"), np.array([[0.5, 9.5], [1.0, 1000.0]]),
                              np.array([9.0, 900.0]), evaluate, integer=(True, False),
                              log=(False, True))
    res = optimize(problem, seed=2, generations=25, population=12)
    x = np.vstack(seen)
    assert np.array_equal(x, res.X)
    assert np.all(x[:, 0] == np.round(x[:, 0])) and set(x[:, 0]) <= set(range(1, 10))
    assert np.all((x[:, 1] >= 1.0) & (x[:, 1] <= 1000.0))
    # Half the first generation's Latin hypercube lies below k = sqrt(1000) ~ 32 (uniform
    # in log k), where a uniform sample would put 3 %.
    assert np.sum(x[1:12, 1] < math.sqrt(1000.0)) >= 4
    assert res.x_best is not None and res.x_best[0] == 3.0
    # 300 evaluations of a smooth 2-D bowl: log10 k within 0.01 of the optimum (seen: below
    # 1e-4 over seeds 0-4).
    assert abs(math.log10(res.x_best[1]) - 1.0) < 0.01


def test_a_stopped_run_replays_from_stored_values() -> None:
    store: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}
    misses: list[int] = []

    def stored(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        new = [row for row in x if row.tobytes() not in store]
        misses.append(len(new))
        if new:
            f, g = bowl(np.array(new))
            store.update({row.tobytes(): (f[i], g[i]) for i, row in enumerate(new)})
        return (np.array([store[row.tobytes()][0] for row in x]),
                np.array([store[row.tobytes()][1] for row in x]))

    problem = OptimizeProblem(("a", "b"), np.array([[0.0, 1.0], [0.0, 1.0]]),
                              np.array([0.9, 0.9]), stored)
    optimize(problem, seed=5, generations=4, population=6)  # "stopped" after 4
    misses.clear()
    res = optimize(problem, seed=5, generations=7, population=6)
    assert misses[:4] == [0, 0, 0, 0] and sum(misses[4:]) > 0
    fresh = optimize(OptimizeProblem(("a", "b"), problem.bounds, problem.x0, bowl), seed=5,
                     generations=7, population=6)
    assert np.array_equal(res.X, fresh.X) and np.array_equal(res.F, fresh.F)


def test_nothing_feasible_gives_no_best() -> None:
    def broken(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return np.full((len(x), 2), np.nan), np.zeros((len(x), 1))

    problem = OptimizeProblem(("a",), np.array([[0.0, 1.0]]), np.array([0.5]), broken,
                              n_obj=2, n_constr=1)
    events: list[Progress] = []
    res = optimize(problem, seed=0, generations=3, population=6, progress=events.append)
    assert res.best is None and res.front == () and res.failed.all()
    assert np.all(np.isnan(res.best_by_generation)) and events[-1].detail.startswith("no")


def test_bad_problems_are_refused() -> None:
    b = np.array([[0.0, 1.0], [0.0, 1.0]])
    with pytest.raises(ArgumentError, match=r"x0\[b\].*bounds"):
        OptimizeProblem(("a", "b"), b, np.array([0.5, 1.5]), bowl)
    with pytest.raises(ArgumentError, match="n_obj"):
        OptimizeProblem(("a", "b"), b, np.array([0.5, 0.5]), bowl, n_obj=3)
    with pytest.raises(ArgumentError, match=r"bounds\[a\].*positive on a log scale"):
        OptimizeProblem(("a", "b"), b, np.array([0.5, 0.5]), bowl, log=(True, False))
    with pytest.raises(ArgumentError, match=r"bounds\[a\].*no whole number"):
        OptimizeProblem(("a", "b"), np.array([[0.2, 0.8], [0.0, 1.0]]),
                        np.array([0.5, 0.5]), bowl, integer=(True, False))
    with pytest.raises(ArgumentError, match="names"):
        OptimizeProblem(("a", "a"), b, np.array([0.5, 0.5]), bowl)
    good = OptimizeProblem(("a", "b"), b, np.array([0.5, 0.5]), bowl)
    with pytest.raises(ArgumentError, match=r"population.*>= 4"):
        optimize(good, seed=0, generations=2, population=3)
    with pytest.raises(ArgumentError, match="generations"):
        optimize(good, seed=0, generations=0, population=8)
    wrong = OptimizeProblem(("a", "b"), b, np.array([0.5, 0.5]), bowl, n_constr=1)
    with pytest.raises(ArgumentError, match=r"G of shape \(8, 0\).*\(8, 1\)"):
        optimize(wrong, seed=0, generations=2, population=8)


def test_missing_pymoo_says_how_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "pymoo.algorithms.moo.nsga2", None)
    problem = OptimizeProblem(("a",), np.array([[0.0, 1.0]]), np.array([0.5]), bowl)
    with pytest.raises(MissingDependency, match=r"podsim\[sweep\]"):
        optimize(problem, seed=0, generations=2, population=4)
