"""Benchmarks, run on demand (`make bench`; `--quick` in CI for a smoke run).

Two tables (docs/benchmarks.md says how to read them):

* **Start-up and load times** of what a user does first: the ``podsim`` command (``--help``,
  ``equilibrium --json``) and a script's import, load, size, replace and equilibrium, each in a
  fresh Python process (wall time of the process, or the operation's own time inside it, cold:
  the first call, with the imports it triggers; warm: the median of later calls). They are
  measured on this tree and, in the same run and interleaved with it, on an earlier commit
  (``--before``, default the commit before the restructure), and reported as ratios to it,
  with the machine's load average.
* **Results files**: size, write and read time of each way of writing the study's runs.
* **Compute**: the numerics in-process, each as a ratio to a baseline measured in the same run
  (one vectorised evaluation of the design's 20 cushions, the unit of work of every force
  balance), so the numbers compare across machines.

* **Targets** (rows (a) to (h), one module each beside this file: lti, batch, nonlinear,
  this file's compute table for (d), scaling, study, suite, sweep): every row a ratio or a measure
  against a baseline measured in the same run, with the accuracy of both sides, the target,
  pass/miss and the machine's load average when it ran.

Results go to ``--out`` (default ``benchmarks/results.json`` for a full run, nothing for
``--quick``), the Markdown tables beside it (``results.md``) and to stdout. ``--quick`` runs
every row at tiny sizes as a smoke test (no verdicts); ``--suite`` adds (g), the test suite
in a fresh clone (minutes).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))  # the row modules beside this file
from common import loadavg

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
#: The commit before the restructure into layers: the "before" of the start-up table.
BEFORE = "ed431dd"

#: The script of the in-process rows: the same user-visible calls run in both trees (the
#: public names ``podsim.load``, ``podsim.size``, ``podsim.solve_equilibrium`` and
#: ``Design.replace`` exist in both). It prints, for each step, [wall, CPU] seconds of its
#: first call (cold) and the medians of REPEAT later calls (warm).
OPERATIONS = r"""
import json, statistics, time
def timed(call):
    w, c = time.perf_counter(), time.process_time()
    value = call()
    return value, [time.perf_counter() - w, time.process_time() - c]
cold = {}
podsim, cold["import podsim"] = timed(lambda: __import__("podsim"))
intent, cold["podsim.load('industrial-pod')"] = timed(lambda: podsim.load("industrial-pod"))
design, cold["podsim.size(intent)"] = timed(lambda: podsim.size(intent))
calls = {"podsim.load('industrial-pod')": lambda: podsim.load("industrial-pod"),
         "podsim.size(intent)": lambda: podsim.size(intent),
         "design.replace({'operating.speed': 300.0})":
             lambda: design.replace({"operating.speed": 300.0}),
         "podsim.solve_equilibrium(design)": lambda: podsim.solve_equilibrium(design)}
for name in list(calls)[2:]:
    _, cold[name] = timed(calls[name])
warm = {}
for name, call in calls.items():
    runs = [timed(call)[1] for _ in range(REPEAT)]
    warm[name] = [statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs)]
print(json.dumps({"cold": cold, "warm": warm}))
"""

#: Whole processes, timed from outside: (row name, arguments after the interpreter).
PROCESSES: list[tuple[str, list[str]]] = [
    ("python -c pass (the interpreter alone)", ["-c", "pass"]),
    ("podsim --help", ["-m", "podsim", "--help"]),
    ("podsim equilibrium --json", ["-m", "podsim", "equilibrium", "--json"]),
    ("from podsim import load, size, solve_equilibrium",
     ["-c", "from podsim import load, size, solve_equilibrium"]),
]


def _time(func: Callable[[], object], repeat: int) -> float:
    runs = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        func()
        runs.append(time.perf_counter() - t0)
    return statistics.median(runs)


def _env(src: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(src)
    env.pop("PYTHONSTARTUP", None)
    return env


def _run(src: Path, args: list[str], cwd: Path) -> tuple[list[float], str]:
    """[wall, CPU] seconds of one process (CPU: user + system, its children included) and
    what it printed."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    res = subprocess.run([sys.executable, *args], env=_env(src), cwd=cwd, capture_output=True,
                         text=True, timeout=600, check=False)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if res.returncode != 0:
        raise RuntimeError(f"{' '.join(args)[:200]} failed with {src}:\n{res.stderr[-2000:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return [wall, cpu], res.stdout


def _checkout(rev: str) -> Path | None:
    """The ``src`` of ``rev`` unpacked into a temporary folder (``git archive``, which leaves
    the repository as it is), or None when the history does not have it (a shallow clone)."""
    try:
        ok = subprocess.run(["git", "-C", str(ROOT), "cat-file", "-e", f"{rev}^{{commit}}"],
                            capture_output=True, check=False, timeout=60).returncode == 0
    except (OSError, subprocess.SubprocessError):
        return None
    if not ok:
        return None
    where = Path(tempfile.mkdtemp(prefix="podsim-before-"))
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "src"],
                             capture_output=True, check=True, timeout=120).stdout
    subprocess.run(["tar", "-x", "-C", str(where)], input=archive, check=True, timeout=120)
    return where / "src"


def startup(trees: dict[str, Path], runs: int, repeat: int) -> dict[str, Any]:
    """Median [wall, CPU] start-up and load times per tree and row; the trees' processes
    interleaved so that a change in the machine's load falls on both alike."""
    cwd = Path(tempfile.mkdtemp(prefix="podsim-bench-"))  # no stray files, no local imports
    samples: dict[str, dict[str, list[list[float]]]] = {t: {} for t in trees}
    code = OPERATIONS.replace("REPEAT", str(repeat))
    load_start = os.getloadavg()
    try:
        for _ in range(runs):
            for tree, src in trees.items():
                for name, args in PROCESSES:
                    samples[tree].setdefault(f"{name} [process]", []).append(
                        _run(src, args, cwd)[0])
                printed = json.loads(_run(src, ["-c", code], cwd)[1].strip().splitlines()[-1])
                for phase in ("cold", "warm"):
                    for name, pair in printed[phase].items():
                        samples[tree].setdefault(f"{name} [{phase}]", []).append(pair)
    finally:
        shutil.rmtree(cwd, ignore_errors=True)
    load_end = os.getloadavg()
    rows = {tree: {name: [statistics.median(p[0] for p in pairs),
                          statistics.median(p[1] for p in pairs)]
                   for name, pairs in by_name.items()} for tree, by_name in samples.items()}
    return {"runs": runs, "warm_repeats": repeat, "loadavg_start": load_start,
            "loadavg_end": load_end, "columns": ["wall_s", "cpu_s"], "rows": rows}


def compute(quick: bool) -> dict[str, Any]:
    """The numerics, in-process, as ratios to the cushion-evaluation baseline."""
    repeat = 3 if quick else 20
    from podsim.analysis import maneuvers
    from podsim.analysis.modal import modes
    from podsim.analysis.timeresponse import simulate
    from podsim.assembly.elements import elements
    from podsim.design import load
    from podsim.equilibrium import solve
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
    cases: dict[str, Callable[[], object]] = {
        "load('industrial-pod')": lambda: load("industrial-pod"),
        "size(intent)": lambda: size(intent),  # type: ignore[arg-type]
        "design.replace(operating.speed)": lambda: design.replace({"operating.speed": 300.0}),
        "equilibrium.solve(design)": lambda: solve(design),
        "build(eq, '3dof')": lambda: build(eq, "3dof"),
        "build(eq, '4dof')": lambda: build(eq, "4dof"),
        "build(eq, '7dof')": lambda: build(eq, "7dof"),
        "modes(7dof model)": lambda: modes(model7),
        # A study maneuver: 15 s at 1 ms on the 7-DOF model, exact (expm first-order hold).
        "simulate(7dof, constant, 15 s, exact)": lambda: simulate(model7, profile, t_end=15.0),
    }
    # The ODE and nonlinear paths are rows (a) and (c), against their baselines.
    results: dict[str, Any] = {"baseline_s": base, "baseline": "20-cushion vectorised evaluate"}
    for name, func in cases.items():
        t = _time(func, repeat)
        results[name] = {"seconds": t, "ratio_to_baseline": t / base}
    return results


def storage(quick: bool) -> dict[str, Any]:
    """Sizes and times of the results files for the study's eight runs (cruise, constant,
    linear, S-curve x accelerating, braking; 7-DOF, 15 s at 1 ms), built as the study builds
    them; ``--quick``: two of them, 2 s long."""
    import xarray as xr

    import podsim.api
    import podsim.maneuvers
    from podsim.analysis.export import combine, csv_text, to_netcdf, write_results
    from podsim.analysis.maneuvers import DEFAULT

    model = podsim.api.linear_model("industrial-pod", "7dof")
    kinds = ("constant",) if quick else ("cruise", "constant", "linear", "scurve")
    t_end = 2.0 if quick else 15.0
    runs = {}
    for braking in (False, True):
        for kind in kinds:
            p = podsim.maneuvers.standard(kind, DEFAULT.mean_accel, DEFAULT.duration, braking)
            runs[p.name] = podsim.simulate(model, p, t_end=t_end)
    folder = Path(tempfile.mkdtemp(prefix="podsim-store-"))
    one = runs["braking-constant"]
    files: dict[str, Callable[[Path], object]] = {
        "netCDF-3, every trace (the earlier writer)": lambda f: to_netcdf(combine(runs), f),
        **{f"write_results keep={k}": (lambda f, k=k: write_results(runs, f, keep=k))
           for k in ("summary", "signals", "full")},
        **{f"csv_text keep={k}, one run": (lambda f, k=k: f.write_text(csv_text(one, keep=k)))
           for k in ("summary", "signals", "full")},
    }
    rows: dict[str, dict[str, float]] = {}
    try:
        for n, (name, write) in enumerate(files.items()):
            path = folder / f"{n}.{'csv' if 'csv' in name else 'nc'}"
            t0 = time.perf_counter()
            write(path)
            took = time.perf_counter() - t0
            row = {"MB": path.stat().st_size / 1e6, "write_s": took}
            if path.suffix == ".nc":
                t0 = time.perf_counter()
                with xr.open_dataset(path) as ds:
                    ds.load()
                row["open_and_load_s"] = time.perf_counter() - t0
            rows[name] = row
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    return {"runs": list(runs), "t_end_s": t_end, "samples": one.sizes["time"],
            "in_memory_MB": sum(ds.nbytes for ds in runs.values()) / 1e6, "files": rows}


ITEMS = ("a", "b", "c", "d", "e", "f", "g", "h")


def model_rows(comp: dict[str, Any]) -> list[Any]:
    """(d) assembly, equilibrium and modes as ratios to the cushion-evaluation baseline of
    the compute table (no targets: they are the units the other costs are read in)."""
    from common import Row, Side

    base = Side(comp["baseline"], comp["baseline_s"])
    names = ("size(intent)", "build(eq, '3dof')", "build(eq, '4dof')", "build(eq, '7dof')",
             "equilibrium.solve(design)", "modes(7dof model)")
    return [Row("d", name, Side(name, comp[name]["seconds"]), base,
                comp[name]["ratio_to_baseline"], "x the baseline's time")
            for name in names if name in comp]


def targets(quick: bool, items: set[str], suite: bool, comp: dict[str, Any] | None,
            previous: dict[str, Any] | None) -> list[dict[str, Any]]:
    """Rows (a)-(g), judged; (g) carried over from ``previous`` when not run now."""
    import batch
    import lti
    import nonlinear
    import scaling
    import study
    import suite as suite_rows
    import sweep

    makers: dict[str, Callable[[], list[Any]]] = {
        "a": lambda: lti.rows(quick),
        "b": lambda: batch.rows(quick),
        "c": lambda: nonlinear.rows(quick),
        "d": lambda: model_rows(comp) if comp else [],
        "e": lambda: scaling.rows(quick),
        "f": lambda: study.rows(quick, comp["baseline_s"] if comp else None),
        "g": lambda: suite_rows.rows(quick, suite),
        "h": lambda: sweep.rows(quick),
    }
    out: list[dict[str, Any]] = []
    for item in ITEMS:
        if item not in items:
            continue
        t0 = time.perf_counter()
        made = [r.judge(quick).to_dict() for r in makers[item]()]
        if item == "g" and not suite and previous:
            old = [r for r in previous.get("rows", []) if r["item"] == "g"
                   and r["status"] == "measured"]
            if old:
                for r in old:
                    when = r.get("measured_at", "date not recorded")
                    r["note"] = f"from an earlier run ({when}); {r['note']}".strip()
                made = old
        print(f"({item}) {time.perf_counter() - t0:.1f} s", file=sys.stderr)
        out.extend(made)
    return out


def markdown(data: dict[str, Any]) -> str:
    from common import markdown as target_table

    top = ""
    if data.get("rows"):
        la = data["loadavg"]
        top = (f"Targets ({'quick: tiny sizes, no verdicts; ' if data['quick'] else ''}"
                f"load average {la['start'][0]:.2f} at the start, {la['end'][0]:.2f} at the "
                f"end, {data['machine']['cpus']} CPUs)\n\n" + target_table(data["rows"]) + "\n")
    if "startup" not in data:
        return top + _compute_table(data["compute"])
    st = data["startup"]
    trees = list(st["rows"])
    if data.get("tables_from_earlier_run"):
        top += "(The start-up and results-file tables are from an earlier run.)\n\n"
    both = "before" in trees
    head = ["operation", *(f"{t} wall [s]" for t in trees)]
    head += ["after / before (wall)"] if both else []
    head += [f"{t} CPU [s]" for t in trees]
    head += ["after / before (CPU)"] if both else []
    lines = [f"Start-up and load times: median of {st['runs']} fresh processes "
             f"(warm: median of {st['warm_repeats']} calls); load average (1 min) "
             f"{st['loadavg_start'][0]:.2f} at the start, {st['loadavg_end'][0]:.2f} at the end, "
             f"{data['machine']['cpus']} CPUs.", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row, after in st["rows"]["after"].items():
        cells = [row]
        for k in (0, 1):
            cells += [f"{st['rows'][t][row][k]:.3f}" for t in trees]
            if both:
                cells.append(f"{after[k] / st['rows']['before'][row][k]:.2f}")
        lines.append("| " + " | ".join(cells) + " |")
    sto = data["storage"]
    lines += ["", f"Results files: {len(sto['runs'])} runs of {sto['samples']} samples "
              f"({sto['in_memory_MB']:.1f} MB in memory); CSV: the braking-constant run.", "",
              "| file | MB | write [s] | open and load [s] |", "|---|---|---|---|"]
    for name, row in sto["files"].items():
        read = f"{row['open_and_load_s']:.3f}" if "open_and_load_s" in row else "-"
        lines.append(f"| {name} | {row['MB']:.3f} | {row['write_s']:.3f} | {read} |")
    return top + "\n".join(lines) + "\n\n" + _compute_table(data["compute"])


def _compute_table(comp: dict[str, Any]) -> str:
    lines = [f"Compute (in-process; baseline: {comp['baseline']}, "
              f"{comp['baseline_s'] * 1e6:.1f} us)", "",
              "| case | seconds | ratio to baseline |", "|---|---|---|"]
    for name, value in comp.items():
        if isinstance(value, dict):
            lines.append(f"| {name} | {value['seconds']:.4g} | {value['ratio_to_baseline']:.4g} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true",
                        help="smoke run: one process per row, no 'before' tree, fewer repeats")
    parser.add_argument("--before", default=BEFORE,
                        help=f"commit to compare the start-up times with (default {BEFORE})")
    parser.add_argument("--no-before", action="store_true", help="skip the 'before' column")
    parser.add_argument("--runs", type=int, default=7, help="processes per start-up row")
    parser.add_argument("--out", type=Path, default=None,
                        help="JSON results file (default benchmarks/results.json; none with "
                             "--quick)")
    parser.add_argument("--suite", action="store_true",
                        help="also run (g): the test suite in a fresh clone (minutes); without "
                             "it (g) is carried over from the results file when it has it")
    parser.add_argument("--only", default=",".join(ITEMS),
                        help="target rows to run, comma-separated (default: a,b,c,d,e,f,g)")
    parser.add_argument("--targets-only", action="store_true",
                        help="leave out the start-up and results-file tables")
    args = parser.parse_args()
    items = {x.strip() for x in args.only.split(",") if x.strip()}
    if not items <= set(ITEMS):
        parser.error(f"--only: {args.only!r} must name rows from {', '.join(ITEMS)}")
    runs = 1 if args.quick else args.runs
    trees = {"after": ROOT / "src"}
    before_src = None if (args.quick or args.no_before) else _checkout(args.before)
    note = None
    if before_src is not None:
        trees = {"before": before_src, "after": ROOT / "src"}
    elif not (args.quick or args.no_before):
        note = f"commit {args.before} not in this clone's history: no 'before' column"
        print(note, file=sys.stderr)
    out = args.out if args.out is not None else (None if args.quick else HERE / "results.json")
    previous = None
    if out is not None and out.exists():
        try:
            previous = json.loads(out.read_text(encoding="utf-8"))
        except ValueError:
            previous = None
    load_start = loadavg()
    try:
        data: dict[str, Any] = {
            "machine": {"cpus": os.cpu_count(), "python": platform.python_version(),
                        "platform": platform.platform()},
            "quick": args.quick,
            "before": None if before_src is None else args.before,
        }
        if not args.targets_only:
            data["startup"] = startup(trees, runs, 2 if args.quick else 5)
            data["storage"] = storage(args.quick)
        elif previous and "startup" in previous and "storage" in previous:
            # Kept from the earlier run so that the file keeps every table; marked as such.
            data["startup"], data["storage"] = previous["startup"], previous["storage"]
            data["before"] = previous.get("before")
            data["tables_from_earlier_run"] = True
        data["compute"] = compute(args.quick)
        data["rows"] = targets(args.quick, items, args.suite, data["compute"], previous)
        data["loadavg"] = {"start": load_start, "end": loadavg()}
    finally:
        if before_src is not None:
            shutil.rmtree(before_src.parent, ignore_errors=True)
    if note:
        data["note"] = note
    table = markdown(data)
    if out is not None:
        out.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
        out.with_suffix(".md").write_text(table, encoding="utf-8")
    sys.stdout.write(table)


if __name__ == "__main__":
    main()
