"""The optimiser on problems whose answer is known in closed form.

- One objective with its optimum on a constraint: min (x - 2)^2 + (y - 1)^2 subject to
  x + y <= 2. The unconstrained minimum (2, 1) is infeasible; the constrained one is the
  projection of (2, 1) on the line x + y = 2, (1.5, 0.5), where the objective is 0.5.
- Two objectives with a known front: ZDT1 (Zitzler, Deb & Thiele 2000) with three variables,
  f1 = x1, f2 = g (1 - sqrt(f1 / g)), g = 1 + 9 (x2 + x3) / 2, and the constraint f1 >= 0.1.
  g >= 1, with g = 1 only at x2 = x3 = 0, so the front is f2 = 1 - sqrt(f1), 0.1 <= f1 <= 1.

Both evaluate functions fail (return NaN) over part of the space, the start point included,
as a pod whose trim does not converge would.
"""

from __future__ import annotations

import numpy as np

from podsim.sweep.optimize import OptimizeProblem, optimize, pareto_front

OPTIMUM = np.array([1.5, 0.5])


def constrained_quadratic(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    f = ((x[:, 0] - 2.0) ** 2 + (x[:, 1] - 1.0) ** 2)[:, None]
    g = (x[:, 0] + x[:, 1] - 2.0)[:, None]
    # Fails beyond x = 4, far from the optimum, where the start point lies; and around the
    # unconstrained minimum its constraint fails while its objective (< 0.25) beats the
    # optimum's 0.5: a check that read NaN as "not violated" would take one of those.
    f[x[:, 0] > 4.0] = np.nan
    g[f[:, 0] < 0.25] = np.nan
    return f, g


def zdt1_constrained(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    f1 = x[:, 0]
    g = 1.0 + 9.0 * np.mean(x[:, 1:], axis=1)
    f = np.column_stack([f1, g * (1.0 - np.sqrt(f1 / g))])
    f[x[:, 1] > 0.8] = np.nan  # fails where x2 > 0.8 (the start point lies there)
    return f, (0.1 - f1)[:, None]


def quadratic_problem() -> OptimizeProblem:
    return OptimizeProblem(names=("x", "y"), bounds=np.array([[-5.0, 5.0], [-5.0, 5.0]]),
                           x0=np.array([4.5, 4.5]), evaluate=constrained_quadratic,
                           n_constr=1)


def zdt1_problem() -> OptimizeProblem:
    return OptimizeProblem(names=("x1", "x2", "x3"), bounds=np.array([[0.0, 1.0]] * 3),
                           x0=np.full(3, 0.9), evaluate=zdt1_constrained, n_obj=2,
                           n_constr=1)


def test_one_objective_reaches_the_optimum_on_the_constraint() -> None:
    res = optimize(quadratic_problem(), seed=0, generations=40, population=20)
    assert res.evaluations == 800 and res.X.shape == (800, 2)
    assert np.array_equal(res.X[0], [4.5, 4.5]) and res.failed[0]  # the search starts at x0
    assert res.best is not None and res.x_best is not None
    # Tolerance: along the constraint line the objective rises as 2 d^2 from the optimum, a
    # flat valley for a population search; 800 evaluations of DE/best/1/bin ended 0.001 to
    # 0.008 from (1.5, 0.5) over seeds 0-7, so 0.03 is almost 4 times the worst seen.
    assert np.linalg.norm(res.x_best - OPTIMUM) < 0.03
    assert res.feasible[res.best] and res.G[res.best, 0] <= 0.0
    assert res.F[res.best, 0] < 0.5 + 2 * 0.03**2
    # It is the best feasible point evaluated, and no failed point is taken.
    assert res.F[res.best, 0] == np.min(res.F[res.feasible, 0])
    assert 0 < res.failed.sum() < res.evaluations
    assert not np.any(res.failed[list(res.front)])
    # The history: one row per generation, never worse from one to the next.
    best = res.best_by_generation[:, 0]
    assert best.shape == (40,) and np.all(np.diff(best[np.isfinite(best)]) <= 0)
    assert best[-1] == res.F[res.best, 0]


def test_two_objectives_find_the_known_front() -> None:
    res = optimize(zdt1_problem(), seed=0, generations=40, population=24)
    assert res.best is None and res.failed.sum() > 0
    front = np.asarray(res.front)
    assert not np.any(res.failed[front]) and np.all(res.feasible[front])
    assert np.array_equal(front, pareto_front(res.F, res.G))
    f1, f2 = res.F[front, 0], res.F[front, 1]
    # Close: f2 - (1 - sqrt f1) ~ (g - 1)(1 - sqrt(f1)/2) >= 0 measures how far x2, x3 are
    # from 0. 0.05 means their mean within 0.006 of it (0.6 % of the range); the largest
    # seen over seeds 0-7 with 960 evaluations was 0.025.
    gap = f2 - (1.0 - np.sqrt(f1))
    assert np.all(gap >= -1e-12) and np.all(gap < 0.05)
    # Spread: the front covers 0.1 <= f1 <= 1 (ends reached within 0.02 and 0.1; the
    # largest step between neighbours was 0.036 over those seeds, 0.1 allowed).
    s = np.sort(f1)
    assert s[0] < 0.12 and s[-1] > 0.9 and np.max(np.diff(s)) < 0.1
    assert len(front) > 50
    assert res.front_by_generation[-1] == len(front)


def test_the_same_seed_gives_the_same_result_bit_for_bit() -> None:
    for problem in (quadratic_problem(), zdt1_problem()):
        a = optimize(problem, seed=3, generations=6, population=12)
        b = optimize(problem, seed=3, generations=6, population=12)
        c = optimize(problem, seed=4, generations=6, population=12)
        for name in ("X", "F", "G", "generation", "best_by_generation",
                     "front_by_generation"):
            assert np.array_equal(getattr(a, name), getattr(b, name), equal_nan=True), name
        assert a.best == b.best and a.front == b.front and a.settings == b.settings
        assert not np.array_equal(a.X[1:], c.X[1:])
