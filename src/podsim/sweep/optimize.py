"""Search a design space for the best design: one objective, or the Pareto front of two.

The problem is generic (:class:`OptimizeProblem`): named parameters with bounds, a start
point, and a function that evaluates a whole batch of points at once, so the caller runs a
generation on its process pool or on Dask. Objectives are minimised (negate one to maximise);
constraints are ``G <= 0`` when satisfied (pymoo's convention). A point that failed to
evaluate comes back with NaN (or infinite) objectives or constraints: it counts as infeasible,
behind every point that evaluated, and is never the optimum nor on the front.

The algorithms (pymoo, imported on first use; the ``sweep`` extra):

- one objective: differential evolution, DE/best/1/bin with CR = 0.9 and F = 0.8. It needs
  only function values (the measures of a pod come from simulations, without gradients),
  each generation is one batch of independent points, and Deb's feasibility rules (a
  feasible point beats an infeasible one; two infeasible points compare by their summed
  violation) handle constraints without a penalty weight to tune. A pattern search from the
  start point would use fewer evaluations on a smooth problem but proposes its points one
  by one; a genetic algorithm with pymoo's defaults ended about ten times farther from the
  optimum of a two-variable problem with an active constraint, for the same evaluations.
- two objectives: NSGA-II (pymoo's defaults: binary tournament, SBX crossover, polynomial
  mutation), the standard for two or three objectives.

Both start from a population holding the start point ``x0`` and a Latin hypercube over the
bounds for the rest. For expensive evaluations use a small population (10 to 30) and few
generations; the evaluations are ``population x generations``. The same seed gives the same
result, bit for bit: the points proposed depend only on the seed and the values returned so
far, so an ``evaluate`` that returns the stored values of points already run (looked up by
their exact values) replays a stopped optimisation up to where it stopped, then continues.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from podsim.core.errors import ArgumentError, MissingDependency, Problem
from podsim.core.progress import Progress, ProgressCallback, report
from podsim.core.results import Result, note

#: The summed constraint violation a failed point is given inside the algorithm: above any
#: real violation, finite so the algorithm's arithmetic stays clean.
FAILED_VIOLATION = 1e100
#: Fewest individuals in a population: DE/best/1/bin draws the target and three other
#: distinct members.
MIN_POPULATION = 4
#: Differential evolution's settings (see the module docstring): CR the crossover rate, F
#: the differential weight.
DE_SETTINGS: dict[str, Any] = {"variant": "DE/best/1/bin", "crossover_rate": 0.9,
                               "differential_weight": 0.8,
                               "mutation": "polynomial, probability 0.1, eta 20 (pymoo's)"}
#: NSGA-II's settings (pymoo's defaults): binary tournament on rank and crowding, simulated
#: binary crossover, polynomial mutation (probability 1/P per variable).
NSGA2_SETTINGS: dict[str, Any] = {"selection": "binary tournament", "crossover": "SBX",
                                  "crossover_probability": 0.9, "sbx_eta": 15.0,
                                  "mutation": "polynomial", "mutation_eta": 20.0}

Evaluate = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]


def _bad(where: str, value: Any, rule: str) -> ArgumentError:
    return ArgumentError(Problem(where, value, rule))


@dataclass(frozen=True, eq=False)
class OptimizeProblem:
    """What to optimise: parameters, bounds, start point and the batch evaluation.

    ``evaluate(X)`` takes ``X`` of shape ``(n, P)`` (physical values, integer parameters
    already rounded) and returns ``(F, G)``: ``F`` ``(n, n_obj)`` objectives to minimise and
    ``G`` ``(n, n_constr)`` constraints, satisfied where ``G <= 0``. A row with any NaN or
    infinite entry in ``F`` or ``G`` is a failed evaluation: infeasible, never chosen. An
    exception raised by ``evaluate`` stops the run and reaches the caller (nothing is
    returned), so a point's own failure should come back as NaN instead.

    ``log`` marks parameters searched on the logarithm of their range (positive bounds; for
    values spanning decades), ``integer`` those that take whole values (rounded before each
    evaluation).

    Raises
    ------
    ArgumentError
        On construction, if the names, bounds, start point, flags or counts are inconsistent:
        bounds not finite increasing pairs, ``x0`` outside them, ``n_obj`` not 1 or 2.
    """

    names: tuple[str, ...]
    bounds: np.ndarray
    x0: np.ndarray
    evaluate: Evaluate
    n_obj: int = 1
    n_constr: int = 0
    log: tuple[bool, ...] | None = None
    integer: tuple[bool, ...] | None = None

    def __post_init__(self) -> None:
        names = tuple(self.names)
        b = np.asarray(self.bounds, dtype=float)
        x0 = np.asarray(self.x0, dtype=float)
        p = len(names)
        if p < 1 or len(set(names)) != p:
            raise _bad("names", list(names), "must name at least one parameter, each once")
        if b.shape != (p, 2) or not np.all(np.isfinite(b)):
            raise _bad("bounds", b.tolist(), f"must be {p} finite (low, high) pairs")
        for j in range(p):
            if not b[j, 1] > b[j, 0]:
                raise _bad(f"bounds[{names[j]}]", tuple(b[j]), "high must be above low")
        if x0.shape != (p,) or not np.all(np.isfinite(x0)):
            raise _bad("x0", x0.tolist(), f"must be {p} finite values")
        for j in range(p):
            if not b[j, 0] <= x0[j] <= b[j, 1]:
                raise _bad(f"x0[{names[j]}]", float(x0[j]), f"must lie in its bounds "
                           f"{tuple(b[j])}")
        if self.n_obj not in (1, 2):
            raise _bad("n_obj", self.n_obj, "must be 1 (a best design) or 2 (a front)")
        if isinstance(self.n_constr, bool) or not isinstance(self.n_constr, int) \
                or self.n_constr < 0:
            raise _bad("n_constr", self.n_constr, "must be a whole number >= 0")
        if not callable(self.evaluate):
            raise _bad("evaluate", self.evaluate, "must be a function of the points")
        flags = {}
        for name in ("log", "integer"):
            value = getattr(self, name)
            flag = (False,) * p if value is None else tuple(bool(v) for v in value)
            if len(flag) != p:
                raise _bad(name, list(flag), f"must give one flag for each of the {p} "
                           "parameters")
            flags[name] = flag
        for j in range(p):
            if flags["log"][j] and not b[j, 0] > 0:
                raise _bad(f"bounds[{names[j]}]", tuple(b[j]), "must be positive on a log "
                           "scale")
            if flags["integer"][j] and math.floor(b[j, 1]) < math.ceil(b[j, 0]):
                raise _bad(f"bounds[{names[j]}]", tuple(b[j]), "holds no whole number")
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "bounds", b)
        object.__setattr__(self, "x0", x0)
        object.__setattr__(self, "log", flags["log"])
        object.__setattr__(self, "integer", flags["integer"])

    def _logged(self) -> np.ndarray:
        return np.asarray(self.log, dtype=bool)

    def to_search(self, x: np.ndarray) -> np.ndarray:
        """Physical values -> the space the algorithm moves in (the log of log parameters)."""
        u = np.array(x, dtype=float)
        u[..., self._logged()] = np.log(u[..., self._logged()])
        return u

    def to_physical(self, u: np.ndarray) -> np.ndarray:
        """The algorithm's coordinates -> physical values, integer parameters rounded into
        their bounds."""
        x = np.array(u, dtype=float)
        x[..., self._logged()] = np.exp(x[..., self._logged()])
        whole = np.asarray(self.integer, dtype=bool)
        if whole.any():
            low = np.ceil(self.bounds[whole, 0])
            high = np.floor(self.bounds[whole, 1])
            x[..., whole] = np.clip(np.round(x[..., whole]), low, high)
        return x


@dataclass(frozen=True)
class OptimizeResult(Result):
    """Every point an optimisation evaluated, and the best of them (:func:`optimize`)."""

    names: tuple[str, ...] = field(metadata=note("the parameters, the columns of X"))
    X: np.ndarray = field(metadata=note("(evaluations, P) every point evaluated, in order"))
    F: np.ndarray = field(metadata=note("(evaluations, n_obj) their objectives, as returned "
                                        "(NaN where the evaluation failed)"))
    G: np.ndarray = field(metadata=note("(evaluations, n_constr) their constraints, as "
                                        "returned; G <= 0 is satisfied"))
    generation: np.ndarray = field(metadata=note("(evaluations,) the generation (1-based) "
                                                 "of each point"))
    failed: np.ndarray = field(metadata=note("(evaluations,) the evaluation failed (NaN or "
                                             "infinite F or G)"))
    feasible: np.ndarray = field(metadata=note("(evaluations,) evaluated and every G <= 0"))
    best: int | None = field(metadata=note("one objective: the index of the best feasible "
                                           "point (the first if tied); None without one"))
    front: tuple[int, ...] = field(metadata=note("indices of the feasible non-dominated "
                                                 "points, in evaluation order"))
    evaluations: int = field(metadata=note("points evaluated"))
    best_by_generation: np.ndarray = field(metadata=note(
        "(generations, n_obj) after each generation: the best feasible objective so far "
        "(one objective) or each objective's least feasible value so far (two); NaN before "
        "the first feasible point"))
    front_by_generation: np.ndarray = field(metadata=note(
        "(generations,) size of the feasible non-dominated set after each generation"))
    algorithm: str = field(metadata=note("the algorithm (pymoo)"))
    settings: dict[str, Any] = field(metadata=note("population, generations, seed and the "
                                                   "algorithm's parameters"))

    @property
    def x_best(self) -> np.ndarray | None:
        """The best point's parameter values (one objective), None without one."""
        return None if self.best is None else self.X[self.best]


def pareto_front(F: np.ndarray, G: np.ndarray | None = None) -> np.ndarray:
    """Indices of the feasible points that no other feasible point dominates.

    A point is feasible when its objectives and constraints are finite and every ``G <= 0``.
    Point ``j`` dominates ``i`` when it is no worse in every objective and better in one
    (minimising); equal points do not dominate each other, so duplicates stay together.

    Parameters
    ----------
    F : numpy.ndarray
        ``(n, n_obj)`` objectives (``(n,)`` for one).
    G : numpy.ndarray, optional
        ``(n, n_constr)`` constraints; None: no constraints.

    Returns
    -------
    numpy.ndarray
        The indices, ascending (int).

    Raises
    ------
    ArgumentError
        If ``F`` and ``G`` do not have one row per point.
    """
    f = np.asarray(F, dtype=float)
    f = f[:, None] if f.ndim == 1 else f
    if f.ndim != 2:
        raise _bad("F", f.shape, "must be (points, objectives)")
    g = np.zeros((len(f), 0)) if G is None else np.asarray(G, dtype=float)
    g = g[:, None] if g.ndim == 1 else g
    if g.ndim != 2 or len(g) != len(f):
        raise _bad("G", g.shape, f"must be ({len(f)}, constraints)")
    ok = _feasible(f, g)
    cand = np.flatnonzero(ok)
    fc = f[cand]
    keep = np.ones(len(cand), dtype=bool)
    block = max(1, 2_000_000 // max(1, len(cand) * f.shape[1]))
    for start in range(0, len(cand), block):
        part = fc[start:start + block]
        no_worse = np.all(fc[None, :, :] <= part[:, None, :], axis=2)
        better = np.any(fc[None, :, :] < part[:, None, :], axis=2)
        keep[start:start + block] = ~np.any(no_worse & better, axis=1)
    return cand[keep]


def _failed(f: np.ndarray, g: np.ndarray) -> np.ndarray:
    return ~(np.all(np.isfinite(f), axis=1) & np.all(np.isfinite(g), axis=1))


def _feasible(f: np.ndarray, g: np.ndarray) -> np.ndarray:
    return ~_failed(f, g) & np.all(np.nan_to_num(g, nan=1.0) <= 0.0, axis=1)


def _pymoo() -> dict[str, Any]:
    try:
        from pymoo.algorithms.moo.nsga2 import NSGA2, RankAndCrowding, binary_tournament
        from pymoo.algorithms.soo.nonconvex.de import DE
        from pymoo.config import Config
        from pymoo.core.problem import Problem as PymooProblem
        from pymoo.operators.crossover.sbx import SBX
        from pymoo.operators.mutation.pm import PM
        from pymoo.operators.selection.tournament import TournamentSelection
        from pymoo.problems.static import StaticProblem
    except ImportError as exc:
        raise MissingDependency("optimisation needs the pymoo package: pip install "
                                f"'podsim[sweep]' ({exc})") from exc
    # pymoo prints a hint to stdout when its compiled modules are missing; a library must
    # not write on the caller's terminal (the results are the same either way).
    Config.warnings["not_compiled"] = False

    def nsga2(population: int, sampling: np.ndarray) -> Any:
        # Fresh operators for every run (pymoo's defaults are instances shared between runs):
        # its defaults, named so the result can say what ran.
        return NSGA2(pop_size=population, sampling=sampling,
                     selection=TournamentSelection(func_comp=binary_tournament),
                     crossover=SBX(eta=NSGA2_SETTINGS["sbx_eta"],
                                   prob=NSGA2_SETTINGS["crossover_probability"]),
                     mutation=PM(eta=NSGA2_SETTINGS["mutation_eta"]),
                     survival=RankAndCrowding())

    def de(population: int, sampling: np.ndarray) -> Any:
        return DE(pop_size=population, sampling=sampling, variant=DE_SETTINGS["variant"],
                  CR=DE_SETTINGS["crossover_rate"], F=DE_SETTINGS["differential_weight"])

    return {"DE": de, "NSGA2": nsga2, "Problem": PymooProblem, "Static": StaticProblem}


def _start(problem: OptimizeProblem, population: int, seed: int) -> np.ndarray:
    """The first generation in search coordinates: x0, then a Latin hypercube."""
    from scipy.stats import qmc

    low, high = problem.to_search(problem.bounds.T)
    rng = np.random.default_rng(np.random.SeedSequence([seed, 0]))
    cube = qmc.LatinHypercube(len(problem.names), rng=rng).random(population - 1)
    return np.vstack([problem.to_search(problem.x0)[None, :], low + cube * (high - low)])


def _check_run(seed: int, generations: int, population: int) -> None:
    for name, value, low in (("seed", seed, 0), ("generations", generations, 1),
                             ("population", population, MIN_POPULATION)):
        if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < low:
            raise _bad(name, value, f"must be a whole number >= {low}")


def _evaluate(problem: OptimizeProblem, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    out = problem.evaluate(x)
    if not (isinstance(out, tuple) and len(out) == 2):
        raise _bad("evaluate", type(out).__name__, "must return a pair (F, G)")
    f, g = (np.asarray(v, dtype=float) for v in out)
    n = len(x)
    if f.shape != (n, problem.n_obj):
        raise _bad("evaluate", f"F of shape {f.shape}", f"must return F of shape "
                   f"({n}, {problem.n_obj}) for {n} points")
    if g.shape != (n, problem.n_constr):
        raise _bad("evaluate", f"G of shape {g.shape}", f"must return G of shape "
                   f"({n}, {problem.n_constr}) for {n} points")
    return f, g


def optimize(problem: OptimizeProblem, *, seed: int, generations: int, population: int,
             progress: ProgressCallback | None = None) -> OptimizeResult:
    """Minimise one objective, or find the Pareto front of two, under constraints.

    Each generation calls ``problem.evaluate`` once with all its points (``population`` of
    them; NSGA-II may send fewer when its offspring repeat earlier points). The first
    generation is ``x0`` and a Latin hypercube; the algorithms are described in the module
    docstring.

    Parameters
    ----------
    problem : OptimizeProblem
        The parameters, bounds, start point and evaluation.
    seed : int
        Seeds the first generation and the algorithm (whole number >= 0); the same seed
        gives an identical result.
    generations : int
        Generations to run, the first one included (>= 1).
    population : int
        Points per generation (>= 4).
    progress : callable, optional
        Receives a :class:`~podsim.core.progress.Progress` after each generation: its number
        of the total and the best so far.

    Returns
    -------
    OptimizeResult
        Every point evaluated with its objectives and constraints, the best feasible point
        (one objective) and the feasible non-dominated front.

    Raises
    ------
    ArgumentError
        If the seed, generations or population are not whole numbers in range, or
        ``evaluate`` returns arrays of the wrong shape.
    MissingDependency
        If pymoo is not installed.
    """
    _check_run(seed, generations, population)
    seed, generations, population = int(seed), int(generations), int(population)
    lib = _pymoo()
    low, high = problem.to_search(problem.bounds.T)
    inner = lib["Problem"](n_var=len(problem.names), n_obj=problem.n_obj,
                           n_ieq_constr=problem.n_constr + 1, xl=low, xu=high)
    start = _start(problem, population, seed)
    if problem.n_obj == 1:
        algorithm = lib["DE"](population, start)
        name = f"differential evolution {DE_SETTINGS['variant']} (pymoo DE)"
        settings: dict[str, Any] = dict(DE_SETTINGS)
    else:
        algorithm = lib["NSGA2"](population, start)
        name = "NSGA-II (pymoo NSGA2)"
        settings = dict(NSGA2_SETTINGS)
    settings.update(population=population, generations=generations, seed=seed)
    algorithm.setup(inner, termination=("n_gen", generations), seed=seed)
    xs: list[np.ndarray] = []
    fs: list[np.ndarray] = []
    gs: list[np.ndarray] = []
    gens: list[np.ndarray] = []
    best_by: list[np.ndarray] = []
    front_by: list[int] = []
    front_rows = np.zeros(0, dtype=int)
    offset = 0
    for gen in range(1, generations + 1):
        pop = algorithm.ask()
        x = problem.to_physical(pop.get("X"))
        pop.set("X", problem.to_search(x))
        f, g = _evaluate(problem, x)
        bad = _failed(f, g)
        f_in = np.where(bad[:, None], 0.0, f)
        g_in = np.column_stack([np.where(bad[:, None], 0.0, g),
                                np.where(bad, FAILED_VIOLATION, 0.0)])
        algorithm.evaluator.eval(lib["Static"](inner, F=f_in, G=g_in), pop)
        algorithm.tell(infills=pop)
        xs.append(x)
        fs.append(f)
        gs.append(g)
        gens.append(np.full(len(x), gen))
        # The front of everything so far is the front of the last one and the new points
        # (a point once dominated stays dominated), so each generation sorts only those.
        pool = np.concatenate([front_rows, offset + np.arange(len(x))])
        offset += len(x)
        all_f, all_g = np.vstack(fs), np.vstack(gs)
        front_rows = pool[pareto_front(all_f[pool], all_g[pool])]
        best_by.append(np.min(all_f[front_rows], axis=0) if len(front_rows)
                       else np.full(problem.n_obj, math.nan))
        front_by.append(len(front_rows))
        report(progress, Progress("optimise", gen, generations,
                                  _detail(problem.n_obj, best_by[-1], front_by[-1])))
    X, F, G = np.vstack(xs), np.vstack(fs), np.vstack(gs)
    front = np.sort(front_rows)
    best = None
    if problem.n_obj == 1 and len(front):
        best = int(front[np.argmin(F[front, 0])])
    return OptimizeResult(
        names=problem.names, X=X, F=F, G=G, generation=np.concatenate(gens),
        failed=_failed(F, G), feasible=_feasible(F, G), best=best,
        front=tuple(int(i) for i in front), evaluations=len(X),
        best_by_generation=np.vstack(best_by), front_by_generation=np.asarray(front_by),
        algorithm=name, settings=settings)


def _detail(n_obj: int, best: np.ndarray, front: int) -> str:
    if not np.all(np.isfinite(best)):
        return "no feasible point yet"
    if n_obj == 1:
        return f"best {best[0]:.6g}"
    return f"front of {front} points"


__all__ = ["DE_SETTINGS", "FAILED_VIOLATION", "NSGA2_SETTINGS", "OptimizeProblem",
           "OptimizeResult", "optimize", "pareto_front"]
