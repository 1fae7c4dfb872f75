"""``podsim sweep run|resume|status|report`` and ``podsim optimize``.

Thin layer over :mod:`podsim.sweep`: parses, calls, prints the answer first (how many points
pass, the best ones, which parameters matter), then the evidence. A progress bar runs while
points are measured (a line per few percent when stderr is not a terminal). Exit 0 when the
sweep finished (failed points are results, recorded with their errors), 1 when ``optimize``'s
design does not pass ``podsim check`` or no point is feasible, 2 for bad input, 3 when a
solver fails outside a point.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Annotated, Any

import typer

from podsim.cli import common
from podsim.core.errors import ArgumentError

if TYPE_CHECKING:
    from podsim.core.progress import Progress
    from podsim.sweep.store import Status

JsonOpt = Annotated[bool, typer.Option("--json", help="Machine-readable output on stdout "
                                                      "(errors as JSON on stderr).")]
WorkersOpt = Annotated[int, typer.Option(
    "--workers", help="Worker processes: of the local pool, or of a Dask LocalCluster with "
                      "--dask.")]
DaskOpt = Annotated[bool, typer.Option(
    "--dask", help="Run the points on Dask distributed: a LocalCluster of --workers "
                   "processes on this machine (default: a local process pool).")]
SchedulerOpt = Annotated[str | None, typer.Option(
    "--scheduler", help="Address of a running Dask scheduler (tcp://host:8786): its workers "
                        "run the points (default: none: this machine's processes).")]
DirArg = Annotated[str, typer.Argument(help="The sweep folder.")]

OPTIONS = {"workers": "--workers", "scheduler": "--scheduler", "out": "--out",
           "executor": "--dask", "generations": "--generations",
           "population": "--population"}


@contextmanager
def progress_bar() -> Iterator[Callable[[Progress], None]]:
    """A progress bar on a terminal (points done of all, failed, rate, time left); else a line
    on stderr every 5 % of the points."""
    console = common.err()
    if console.is_terminal:
        from rich import progress as rp

        columns = (rp.TextColumn("{task.description}"), rp.BarColumn(),
                   rp.MofNCompleteColumn(), rp.TextColumn("{task.fields[detail]}"),
                   rp.TimeElapsedColumn(), rp.TimeRemainingColumn())
        with rp.Progress(*columns, console=console, transient=False) as bar:
            task = bar.add_task("points", total=None, detail="")

            def update(event: Progress) -> None:
                bar.update(task, completed=event.index, total=event.total,
                           description=event.step, detail=event.detail)

            yield update
        return
    shown = [-1]

    def line(event: Progress) -> None:
        step = max(1, event.total // 20)
        if event.index // step != shown[0] or event.index == event.total:
            shown[0] = event.index // step
            console.print(str(event), markup=False, highlight=False)

    yield line


@contextmanager
def _interruptible(folder: str) -> Iterator[None]:
    """Ctrl-C stops the sweep (what was written stays): say how far it got and how to go on,
    exit 130 as an interrupted command does."""
    try:
        yield
    except KeyboardInterrupt:
        from podsim.sweep.jobs import sweep_status

        common.err().print("interrupted", style="bold red")
        try:
            _print_status(sweep_status(folder), folder)
        except ArgumentError:  # interrupted before the store was created
            pass
        raise typer.Exit(130) from None


def _executor(dask: bool, scheduler: str | None) -> str:
    return "dask" if dask or scheduler is not None else "local"


def _print_status(status: Status, folder: str, seconds: float | None = None) -> None:
    done, failed, pending = status.done, status.failed, status.pending
    word = "finished" if pending == 0 else "not finished"
    common.say(f"{word}: {done:,} of {status.total:,} points done, {failed:,} failed, "
               f"{pending:,} pending ({folder})")
    if seconds is not None and seconds > 0:
        common.say(f"this run: {seconds:.1f} s wall")
    for index, message in status.errors[:5]:
        first = message.splitlines()[0] if message else ""
        common.say(f"  point {index}: {first}")
    if pending:
        common.say(f"resume with: podsim sweep resume {folder}")


def run_cmd(
    spec: Annotated[str, typer.Argument(help="The sweep spec (TOML).")],
    out: Annotated[str, typer.Option("--out", help="The sweep folder (new or empty).")],
    workers: WorkersOpt = 2, dask: DaskOpt = False, scheduler: SchedulerOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Sample the spec and measure every point, the results written as they arrive; then the
    report (report.html, report.md, figures, the best designs as files)."""
    from podsim.sweep.jobs import run_sweep

    with common.options_named(OPTIONS), _interruptible(out):
        start = time.perf_counter()
        with progress_bar() as progress:
            status = run_sweep(spec, out, executor_kind=_executor(dask, scheduler),
                               workers=workers, scheduler=scheduler, progress=progress)
        wall = time.perf_counter() - start
    _finish(out, status, wall, as_json)


def resume_cmd(
    directory: DirArg, workers: WorkersOpt = 2, dask: DaskOpt = False,
    scheduler: SchedulerOpt = None,
    retry_failed: Annotated[bool, typer.Option(
        "--retry-failed", help="Measure the failed points again too.")] = False,
    as_json: JsonOpt = False,
) -> None:
    """Measure what a stopped sweep has not: finished points are kept, never recomputed."""
    from podsim.sweep.jobs import resume_sweep

    with common.options_named(OPTIONS), _interruptible(directory):
        start = time.perf_counter()
        with progress_bar() as progress:
            status = resume_sweep(directory, executor_kind=_executor(dask, scheduler),
                                  workers=workers, scheduler=scheduler,
                                  retry_failed=retry_failed, progress=progress)
        wall = time.perf_counter() - start
    _finish(directory, status, wall, as_json)


def _finish(folder: str, status: Status, wall: float, as_json: bool) -> None:
    from podsim.sweep.page import read_summary

    summary = read_summary(folder) if status.pending == 0 else None
    if as_json:
        common.print_json({"status": _status_dict(status), "wall_seconds": wall,
                           "summary": summary})
        return
    if summary is not None:
        for line in summary.get("answer", []):
            common.say(line)
    _print_status(status, folder, wall)
    if summary is not None:
        common.say(f"report: {folder}/report.html")


def _status_dict(status: Status) -> dict[str, Any]:
    return {"total": status.total, "done": status.done, "failed": status.failed,
            "pending": status.pending, "errors": [list(e) for e in status.errors],
            "seconds": status.seconds, "runs": list(status.runs)}


def status_cmd(directory: DirArg, as_json: JsonOpt = False) -> None:
    """How far a sweep got: points done, failed and pending, the first errors."""
    from podsim.sweep.jobs import sweep_status

    status = sweep_status(directory)
    if as_json:
        common.print_json(_status_dict(status))
        return
    _print_status(status, directory)


def report_cmd(directory: DirArg) -> None:
    """Write the report of a sweep folder again (from its results: nothing is recomputed)."""
    from podsim.sweep.jobs import folder_spec
    from podsim.sweep.page import read_summary, write_report

    write_report(directory, folder_spec(directory))
    for line in (read_summary(directory) or {}).get("answer", []):
        common.say(line)
    common.say(f"report: {directory}/report.html")


__all__ = ["progress_bar", "report_cmd", "resume_cmd", "run_cmd", "status_cmd"]


def optimize_cmd(
    spec: Annotated[str, typer.Argument(help="The sweep spec (TOML) with one objective, or "
                                              "two for a Pareto front; its parameters' "
                                              "ranges must hold the base design's values.")],
    out: Annotated[str, typer.Option("--out", help="Folder for the chosen design files and "
                                                   "the report (new or empty).")],
    generations: Annotated[int, typer.Option("--generations",
                                             help="Generations of the search.")] = 8,
    population: Annotated[int, typer.Option("--population",
                                            help="Designs per generation.")] = 12,
    workers: WorkersOpt = 2, dask: DaskOpt = False, scheduler: SchedulerOpt = None,
    no_check: Annotated[bool, typer.Option(
        "--no-check", help="Do not run the full podsim check on the chosen designs and the "
                           "base design.")] = False,
    as_json: JsonOpt = False,
) -> None:
    """Search the spec's ranges from the base design for the best design under its
    constraints, write it as a design file, and judge it (and the base) by podsim check."""
    from podsim.sweep.find import optimize_design
    from podsim.sweep.jobs import as_spec, executor

    with common.options_named(OPTIONS):
        s = as_spec(spec)
        ex = executor(_executor(dask, scheduler), workers=workers, scheduler=scheduler)
        with common.progress_line() as progress:
            rep = optimize_design(s, out, generations=generations, population=population,
                                  executor=ex, check=not no_check, jobs=workers,
                                  progress=progress)
    if as_json:
        common.print_json(rep.to_dict())
    else:
        _print_optimum(rep, out)
    if not rep.chosen or (not no_check and any(c.outcome != "PASS" for c in rep.chosen)):
        raise common.CheckFailed("no design found passes podsim check" if not rep.chosen
                                 else "a chosen design does not pass podsim check")


def _print_optimum(rep: Any, out: str) -> None:
    if not rep.chosen:
        common.say(f"FAIL: none of the {rep.evaluations} designs searched meets every "
                   "constraint")
        return
    for c in rep.chosen:
        verdict = c.outcome or "not checked"
        margin = ("" if c.check_margin is None
                  else f", smallest margin {c.check_margin:+.3f}")
        ref = ("" if rep.reference_margin is None
               else f" (the base {rep.design}: {rep.reference_outcome}, "
                    f"{rep.reference_margin:+.3f})")
        common.say(f"{verdict}: {out}/{c.file}{margin}{ref}")
        for name, value in c.objectives.items():
            base = rep.reference_objectives.get(name)
            common.say(f"  {name} = {value:.6g}" + ("" if base is None
                                                     else f" (base {base:.6g})"))
    common.say(f"{rep.evaluations} designs measured ({rep.failed} failed, {rep.feasible} "
               f"feasible); {rep.algorithm}")
    common.say(f"report: {out}/report.html")
