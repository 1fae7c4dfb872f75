"""Run OpenFOAM cases: one at a time or in parallel, cached, with a convergence judgement.

Stable API (extend, do not change):

- :class:`CaseSpec` -- abstract case: ``params()`` (JSON-able; defines the cache ``key()``),
  ``write(dir)`` (every input file), ``initialise(dir, timeout)`` (after the mesh, e.g.
  analytic initial fields), ``extract(dir) -> Outputs`` (results from postProcessing).
- :class:`Outputs` -- what a case reports: lift and its history, mass flows in/out,
  pressures, extra numbers.
- :class:`Criteria` -- residuals, mass balance, lift settling.
- :class:`CaseResult` -- status ``converged`` / ``unconverged`` / ``failed`` with the reason,
  the outputs, iterations, wall time, residual history; JSON round trip for the cache.
- :func:`run_case` (one case in a work directory) and :func:`run_cases` (a thread pool of
  ``jobs`` cases, each one serial OpenFOAM process; cache directory of ``<key>.json``; rich
  progress bar).

Convergence (all three must hold, else ``unconverged`` with every failed test named):
(1) the last initial residual of every field in ``Criteria.residual_fields`` that the solver
solved is <= ``residual_tol`` (or the solver's own residualControl stopped the run);
(2) ``|mdot_in - mdot_out| / mdot_in <= mass_tol`` (1 %);
(3) the lift varied by <= ``settle_tol`` (relative, max - min) over the last
``settle_fraction`` of the iterations (at least ``settle_min`` iterations).
A crash, a timeout or missing output is ``failed``. Only converged results may be fitted.
"""

from __future__ import annotations

import hashlib
import json
import math
import shutil
import tempfile
import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np

from podsim.cfd.openfoam.foam import foam_version, parse_log, run_utility
from podsim.core.files import write_file
from podsim.core.jsonsafe import plain

Status = Literal["converged", "unconverged", "failed"]
#: Bump when the case files written for the same parameters change (invalidates the cache).
CASE_FORMAT = 1

__all__ = [
    "CaseResult",
    "CaseSpec",
    "Criteria",
    "Outputs",
    "judge",
    "run_case",
    "run_cases",
]


@dataclass(frozen=True)
class Outputs:
    """Results read from a finished case (SI; the full revolution / full domain).

    ``lift_history`` is the lift per iteration (for the settling test); ``pressures`` holds
    named mean pressures [Pa absolute]; ``extra`` any other numbers (JSON-able floats).
    """

    lift: float
    mass_flow_in: float
    mass_flow_out: float
    lift_history: tuple[float, ...] = ()
    pressures: dict[str, float] = field(default_factory=dict)
    extra: dict[str, float] = field(default_factory=dict)


class CaseSpec(ABC):
    """One OpenFOAM case. Subclasses are frozen dataclasses holding the parameters."""

    #: The solver binary run after :meth:`initialise`.
    solver: str = "rhoSimpleFoam"
    #: Mesh utilities run (in order) after :meth:`write`.
    mesh_commands: tuple[tuple[str, ...], ...] = (("blockMesh",),)

    @abstractmethod
    def params(self) -> dict[str, Any]:
        """Every parameter that changes the result (JSON-able). Defines :meth:`key`."""

    @property
    def label(self) -> str:
        """Short human-readable name (progress bars, work-directory prefix)."""
        return type(self).__name__

    def key(self) -> str:
        """sha256 (first 20 hex) of the class name, :data:`CASE_FORMAT` and :meth:`params`."""
        blob = json.dumps(
            {"kind": type(self).__name__, "format": CASE_FORMAT, "params": self.params()},
            sort_keys=True,
            default=float,
        )
        return hashlib.sha256(blob.encode()).hexdigest()[:20]

    @abstractmethod
    def write(self, case_dir: Path) -> None:
        """Write every input file (system/, constant/, 0/) into ``case_dir``."""

    def initialise(self, case_dir: Path, timeout: float) -> None:  # noqa: B027
        """Hook run after the mesh and before the solver (default: nothing)."""

    def criteria(self, base: Criteria) -> Criteria:
        """The convergence tests for this case (default: ``base`` unchanged).

        Override e.g. for a solver without meaningful steady residuals (local time stepping)."""
        return base

    @abstractmethod
    def extract(self, case_dir: Path) -> Outputs:
        """Read the results of a finished run (raise if output is missing)."""


@dataclass(frozen=True)
class Criteria:
    """Convergence tests of :func:`judge` (see the module docstring)."""

    residual_tol: float = 1e-5
    residual_fields: tuple[str, ...] = ("p", "h", "e")
    mass_tol: float = 0.01
    settle_tol: float = 1e-3
    settle_fraction: float = 0.1
    settle_min: int = 50
    #: "spread": (max - min)/last over the window; "mean": |mean of the window / mean of
    #: the window before it - 1| (for a solution that settles into a small limit cycle; the
    #: case then reports the window mean and the cycle's amplitude).
    settle_on: str = "spread"


@dataclass(frozen=True)
class CaseResult:
    """Outcome of one case (what is cached, as JSON)."""

    key: str
    label: str
    params: dict[str, Any]
    status: Status
    reason: str
    lift: float = math.nan
    mass_flow_in: float = math.nan
    mass_flow_out: float = math.nan
    pressures: dict[str, float] = field(default_factory=dict)
    extra: dict[str, float] = field(default_factory=dict)
    iterations: int = 0
    wall_time: float = 0.0
    final_residuals: dict[str, float] = field(default_factory=dict)
    residual_history: dict[str, list[float]] = field(default_factory=dict)
    lift_history: list[float] = field(default_factory=list)
    openfoam_version: str = "unknown"
    case_dir: str | None = None
    cached: bool = False

    @property
    def converged(self) -> bool:
        return self.status == "converged"

    @property
    def mass_imbalance(self) -> float:
        """(mdot_in - mdot_out)/mdot_in [-] (NaN without flows)."""
        if not (math.isfinite(self.mass_flow_in) and self.mass_flow_in != 0.0):
            return math.nan
        return (self.mass_flow_in - self.mass_flow_out) / self.mass_flow_in

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d.pop("cached")
        return plain(d)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> CaseResult:
        kw: dict[str, Any] = {k: (math.nan if v is None else v) for k, v in d.items()
                              if k != "cached"}
        kw["case_dir"] = d.get("case_dir")
        return cls(**kw)


def _thin(values: Sequence[float], n: int = 200) -> list[float]:
    """At most ``n`` evenly spaced samples (always including the last)."""
    arr = list(values)
    if len(arr) <= n:
        return [float(v) for v in arr]
    idx = np.unique(np.linspace(0, len(arr) - 1, n).round().astype(int))
    return [float(arr[i]) for i in idx]


def judge(
    out: Outputs,
    final_residuals: dict[str, float],
    solver_converged: bool,
    criteria: Criteria,
) -> tuple[Status, str]:
    """Apply the three convergence tests; returns (status, reason). Never ``failed``."""
    problems: list[str] = []
    if not solver_converged:
        bad = {
            k: v
            for k, v in final_residuals.items()
            if k in criteria.residual_fields and not (v <= criteria.residual_tol)
        }
        if bad:
            shown = ", ".join(f"{k} {v:.2e}" for k, v in sorted(bad.items()))
            problems.append(f"residuals above {criteria.residual_tol:g}: {shown}")
    if not (math.isfinite(out.mass_flow_in) and out.mass_flow_in > 0.0):
        problems.append(f"no positive inlet mass flow ({out.mass_flow_in:g} kg/s)")
    else:
        imb = abs(out.mass_flow_in - out.mass_flow_out) / out.mass_flow_in
        if not imb <= criteria.mass_tol:
            problems.append(
                f"mass imbalance {100 * imb:.2f} % > {100 * criteria.mass_tol:g} % "
                f"(in {out.mass_flow_in:.5g}, out {out.mass_flow_out:.5g} kg/s)"
            )
    hist = np.asarray(out.lift_history, dtype=np.float64)
    n = max(criteria.settle_min, int(criteria.settle_fraction * hist.size))
    if solver_converged and criteria.settle_on == "spread" and 10 <= hist.size < n:
        n = max(10, hist.size // 5)  # residualControl stopped a short run: its last fifth
    if hist.size < n:
        problems.append(f"lift history too short to judge settling ({hist.size} < {n})")
    elif criteria.settle_on == "mean":
        if hist.size < 2 * n:
            problems.append(f"lift history too short for two windows ({hist.size} < {2 * n})")
        else:
            drift = abs(float(np.mean(hist[-n:]) / np.mean(hist[-2 * n : -n])) - 1.0)
            if not drift <= criteria.settle_tol:
                problems.append(
                    f"lift not settled: mean of the last {n} iterations differs by "
                    f"{100 * drift:.3f} % from the {n} before (> {100 * criteria.settle_tol:g} %)"
                )
    else:
        tail = hist[-n:]
        spread = float(np.ptp(tail) / max(abs(float(tail[-1])), 1e-30))
        if not spread <= criteria.settle_tol:
            problems.append(
                f"lift not settled: {100 * spread:.3f} % spread over the last {n} iterations "
                f"(> {100 * criteria.settle_tol:g} %)"
            )
    if not math.isfinite(out.lift):
        problems.append("lift is not finite")
    if problems:
        return "unconverged", "; ".join(problems)
    how = "solver residualControl" if solver_converged else "residuals"
    return "converged", f"{how}, mass balance and lift settling met"


def run_case(
    spec: CaseSpec,
    workdir: Path,
    timeout: float,
    criteria: Criteria | None = None,
    version: str | None = None,
) -> CaseResult:
    """Write, mesh, initialise and solve ``spec`` in ``workdir`` (created; left in place).

    ``timeout`` [s] bounds the whole case (mesh + solver). Never raises for a failing case:
    problems are returned as ``status="failed"`` with the reason.
    """
    criteria = spec.criteria(criteria or Criteria())
    start = time.monotonic()
    base: dict[str, Any] = {
        "key": spec.key(),
        "label": spec.label,
        "params": spec.params(),
        "openfoam_version": version or foam_version(),
        "case_dir": str(workdir),
    }

    def failed(reason: str, iterations: int = 0, **kw: Any) -> CaseResult:
        return CaseResult(
            **base,
            status="failed",
            reason=reason,
            iterations=iterations,
            wall_time=time.monotonic() - start,
            **kw,
        )

    def left() -> float:
        return max(1.0, timeout - (time.monotonic() - start))

    workdir.mkdir(parents=True, exist_ok=True)
    try:
        spec.write(workdir)
        for cmd in spec.mesh_commands:
            run = run_utility(cmd, workdir, left())
            if run.timed_out:
                return failed(f"wall-time limit {timeout:g} s reached in {cmd[0]} (the mesh)")
            if not run.ok:
                tail = run.log.read_text()[-400:].strip().splitlines()[-3:]
                return failed(f"{cmd[0]} failed (rc {run.returncode}): {' | '.join(tail)}")
        spec.initialise(workdir, left())
    except Exception as exc:  # a case that cannot be set up is a failed case, with the reason
        if time.monotonic() - start >= timeout:  # a set-up step ran out of the case's time
            return failed(f"wall-time limit {timeout:g} s reached while setting the case up "
                          f"({type(exc).__name__}: {exc})")
        return failed(f"case set-up failed: {type(exc).__name__}: {exc}")

    run = run_utility((spec.solver,), workdir, left())
    summary = parse_log(run.log.read_text(errors="replace"))
    finals = {k: summary.final(k) for k in summary.residuals}
    hist = {k: _thin(v.tolist()) for k, v in summary.residuals.items()}
    extra_kw: dict[str, Any] = {"final_residuals": finals, "residual_history": hist}
    if run.timed_out:
        return failed(
            f"wall-time limit {timeout:g} s reached at iteration {summary.iterations}",
            summary.iterations,
            **extra_kw,
        )
    if not run.ok or summary.error:
        why = summary.error or f"{spec.solver} exited with code {run.returncode}"
        return failed(f"solver crashed at iteration {summary.iterations}: {why}",
                      summary.iterations, **extra_kw)
    try:
        out = spec.extract(workdir)
    except Exception as exc:
        return failed(f"no results: {type(exc).__name__}: {exc}", summary.iterations, **extra_kw)
    status, reason = judge(out, finals, summary.converged, criteria)
    return CaseResult(
        **base,
        status=status,
        reason=reason,
        lift=out.lift,
        mass_flow_in=out.mass_flow_in,
        mass_flow_out=out.mass_flow_out,
        pressures=dict(out.pressures),
        extra=dict(out.extra),
        iterations=summary.iterations,
        wall_time=time.monotonic() - start,
        lift_history=_thin(out.lift_history),
        **extra_kw,
    )


ProgressHook = Callable[[CaseResult], None]


def run_cases(
    specs: Sequence[CaseSpec],
    *,
    jobs: int = 2,
    cache_dir: Path | None = None,
    timeout: float = 600.0,
    progress: bool = True,
    keep: bool = False,
    work_root: Path | None = None,
    criteria: Criteria | None = None,
    retry_failed: bool = False,
    on_result: ProgressHook | None = None,
) -> list[CaseResult]:
    """Run ``specs`` with ``jobs`` concurrent cases; results in the order of ``specs``.

    A result cached in ``cache_dir/<key>.json`` is returned without running (``cached=True``);
    cached ``failed`` results are re-run only with ``retry_failed``. Every new result is
    written to the cache at once (an interrupted map resumes where it stopped). Case
    directories are made under ``work_root`` (default: the system temp dir) and deleted
    unless ``keep``. ``on_result`` is called in the main thread as each case finishes.
    """
    if jobs < 1:
        raise ValueError(f"jobs must be >= 1, got {jobs}")
    version = foam_version()
    results: dict[int, CaseResult] = {}
    todo: list[int] = []
    if cache_dir is not None:
        cache_dir.mkdir(parents=True, exist_ok=True)
    for i, spec in enumerate(specs):
        hit = _cache_read(cache_dir, spec.key())
        if hit is not None and (hit.status != "failed" or not retry_failed):
            results[i] = hit
        else:
            todo.append(i)

    def one(i: int) -> CaseResult:
        spec = specs[i]
        root = Path(tempfile.mkdtemp(prefix=f"podsim-{spec.label}-", dir=work_root))
        try:
            res = run_case(spec, root / "case", timeout, criteria, version)
        finally:
            if not keep:
                shutil.rmtree(root, ignore_errors=True)
        if not keep:
            res = CaseResult(**{**res.__dict__, "case_dir": None})
        _cache_write(cache_dir, res)
        return res

    bar = _progress(progress)
    with bar:
        task = bar.add_task("OpenFOAM cases", total=len(specs), completed=len(results))
        for i in sorted(results):
            if on_result:
                on_result(results[i])
        with ThreadPoolExecutor(max_workers=jobs) as pool:
            futures = {pool.submit(one, i): i for i in todo}
            for fut in as_completed(futures):
                i = futures[fut]
                results[i] = fut.result()
                bar.advance(task)
                if on_result:
                    on_result(results[i])
    return [results[i] for i in range(len(specs))]


def _progress(enabled: bool) -> Any:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    return Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        disable=not enabled,
        transient=False,
    )


def _cache_read(cache_dir: Path | None, key: str) -> CaseResult | None:
    if cache_dir is None:
        return None
    path = cache_dir / f"{key}.json"
    if not path.exists():
        return None
    try:
        res = CaseResult.from_dict(json.loads(path.read_text()))
    except (ValueError, TypeError, KeyError):
        return None  # unreadable cache entry: recompute
    return CaseResult(**{**res.__dict__, "cached": True})


def _cache_write(cache_dir: Path | None, res: CaseResult) -> None:
    if cache_dir is None:
        return
    # Atomic, with a unique temporary name: parallel jobs never see half-written entries.
    write_file(cache_dir / f"{res.key}.json", json.dumps(res.to_dict(), indent=1))
