"""What every benchmark row shares: timing, child processes with their peak memory, and the
row itself (target, measured, baseline, ratio, pass/miss, accuracy of both sides, load).

A row compares a *candidate* (podsim) with a *baseline* measured in the same run, so the
ratio, not the seconds, is what carries across machines and loads.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent


def loadavg() -> list[float]:
    """The machine's 1-, 5- and 15-minute load averages now."""
    return [round(x, 2) for x in os.getloadavg()]


def timed(func: Callable[[], Any]) -> tuple[Any, float, float]:
    """(value, wall seconds, CPU seconds of this process) of one call."""
    w, c = time.perf_counter(), time.process_time()
    value = func()
    return value, time.perf_counter() - w, time.process_time() - c


def interleaved(funcs: dict[str, Callable[[], Any]], repeat: int) -> dict[str, dict[str, float]]:
    """Median wall and CPU seconds of each function, called in turn ``repeat`` times so that a
    change of the machine's load falls on all of them alike."""
    walls: dict[str, list[float]] = {k: [] for k in funcs}
    cpus: dict[str, list[float]] = {k: [] for k in funcs}
    for _ in range(repeat):
        for name, func in funcs.items():
            _, w, c = timed(func)
            walls[name].append(w)
            cpus[name].append(c)
    return {k: {"wall_s": statistics.median(walls[k]), "cpu_s": statistics.median(cpus[k]),
                "repeats": repeat} for k in funcs}


def child(code: str, *, env_extra: dict[str, str] | None = None, timeout: float = 3600.0,
          cwd: Path | None = None) -> dict[str, Any]:
    """Run ``code`` in a fresh Python process with this tree's ``src`` first on the path.

    The child prints one JSON line last; it is returned with the child's wall time and peak
    resident memory: ``self_MB`` is the child's own ru_maxrss, ``children_MB`` the largest of
    its own (waited-for) children's, read by the child itself at its end so that earlier
    processes of this run do not count.
    """
    wrapper = (code + "\nimport resource as _r, json as _j\n"
               "print(_j.dumps({'__rss_self_kb': _r.getrusage(_r.RUSAGE_SELF).ru_maxrss, "
               "'__rss_children_kb': _r.getrusage(_r.RUSAGE_CHILDREN).ru_maxrss}))\n")
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT / "src")
    env.update(env_extra or {})
    t0 = time.perf_counter()
    res = subprocess.run([sys.executable, "-c", wrapper], env=env, capture_output=True,
                         text=True, timeout=timeout, check=False, cwd=cwd)
    wall = time.perf_counter() - t0
    if res.returncode != 0:
        raise RuntimeError(f"benchmark child failed:\n{res.stderr[-3000:]}")
    lines = [ln for ln in res.stdout.strip().splitlines() if ln.startswith("{")]
    rss = json.loads(lines[-1])
    value = json.loads(lines[-2]) if len(lines) >= 2 else {}
    return {"value": value, "wall_s": wall, "self_MB": rss["__rss_self_kb"] / 1024.0,
            "children_MB": rss["__rss_children_kb"] / 1024.0}


@dataclass
class Side:
    """One side of a comparison: what ran, how long, how accurate."""

    name: str
    seconds: float | None = None
    cpu_s: float | None = None
    error: float | None = None  # max error relative to the peak (see the row's accuracy note)
    extra: dict[str, Any] = field(default_factory=dict)


@dataclass
class Row:
    """One benchmark row. ``ratio`` is baseline over candidate (a speed-up) unless ``unit``
    says otherwise; ``target`` is the minimum ratio (or, with ``at_most``, the maximum
    measured value) it must reach; ``passed`` is None where there is no target or nothing
    was measured (``status`` says why)."""

    item: str
    case: str
    candidate: Side
    baseline: Side | None = None
    measured: float | None = None
    unit: str = "x faster"
    target: float | None = None
    at_most: bool = False
    target_text: str = "-"
    accuracy: str = ""
    status: str = "measured"
    note: str = ""
    loadavg: list[float] = field(default_factory=loadavg)
    passed: bool | None = None

    def judge(self, quick: bool) -> Row:
        if self.measured is None or self.target is None or self.status != "measured":
            self.passed = None
        elif self.at_most:
            self.passed = self.measured <= self.target
        else:
            self.passed = self.measured >= self.target
        if quick and self.status == "measured":
            self.status = "quick (tiny sizes: no verdict)"
            self.passed = None
        return self

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def speedup(item: str, case: str, cand: Side, base: Side, target: float | None,
            target_text: str, accuracy: str = "", note: str = "") -> Row:
    """A row whose measure is baseline seconds over candidate seconds."""
    ratio = None if not (cand.seconds and base.seconds) else base.seconds / cand.seconds
    return Row(item, case, cand, base, ratio, "x faster", target, False, target_text,
               accuracy, note=note)


def unavailable(item: str, case: str, why: str, target_text: str = "-") -> Row:
    return Row(item, case, Side("-"), None, None, target_text=target_text, status=why)


def fmt(x: float | None, digits: int = 3) -> str:
    if x is None:
        return "-"
    if x == 0 or 1e-3 <= abs(x) < 1e5:
        return f"{x:.{digits}g}"
    return f"{x:.{max(digits - 1, 1)}e}"


def markdown(rows: list[dict[str, Any]]) -> str:
    """The targets table: one line per row."""
    head = ["item", "case", "podsim", "s", "error", "baseline", "s", "error", "measured",
            "target", "verdict", "load (1 min)"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        c, b = r["candidate"], r["baseline"] or {}
        verdict = {True: "pass", False: "MISS", None: "-"}[r["passed"]]
        if r["status"] != "measured":
            verdict = r["status"] if r["passed"] is None else verdict
        measured = "-" if r["measured"] is None else f"{fmt(r['measured'])} {r['unit']}"
        cells = [r["item"], r["case"], c["name"], fmt(c.get("seconds")), fmt(c.get("error"), 2),
                 b.get("name", "-"), fmt(b.get("seconds")), fmt(b.get("error"), 2), measured,
                 r["target_text"], verdict, fmt(r["loadavg"][0])]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
