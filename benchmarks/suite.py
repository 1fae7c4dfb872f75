"""(g) The test suite's wall time in a fresh clone: what a contributor waits for.

The committed tree (HEAD) is cloned into a temporary folder (``git clone``, so no caches,
no build products, no uncommitted files) and its tests run there with this interpreter and
its packages (``python -m pytest``, this tree's ``src`` first on the path) in the processes
``make test`` uses (:data:`JOBS` pytest-xdist workers, each test file whole in one), then the
benchmarks' quick mode, as ``make test`` runs them after its lint step. The slowest items
(pytest's ``--durations``) are kept with the result. Long (minutes): only with
``run.py --suite``.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from common import ROOT, Row, Side, loadavg, unavailable

TARGET_S = 600.0
#: Worker processes, as the Makefile's TEST_JOBS default.
JOBS = 2
#: How many of the slowest items to keep.
SLOWEST = 30


def _summary(text: str) -> str:
    """pytest's last summary line ("1274 passed, 3 skipped in 912.3s")."""
    found = re.findall(r"=+ (.*? in [0-9.]+s.*?) =+", text)
    return found[-1] if found else text.strip().splitlines()[-1] if text.strip() else ""


def _slowest(text: str) -> list[str]:
    """pytest's ``--durations`` lines ("221.40s setup tests/integration/test_study.py::...")."""
    return re.findall(r"^\s*[0-9.]+s (?:call|setup|teardown) +\S+.*$", text, re.M)[:SLOWEST]


def rows(quick: bool, run_suite: bool) -> list[Row]:
    case = "pytest tests/ + benchmarks --quick, fresh clone"
    if quick or not run_suite:
        return [unavailable("g", case, "skipped: only with --suite (takes minutes)",
                            "< 600 s")]
    where = Path(tempfile.mkdtemp(prefix="podsim-suite-"))
    try:
        clone = where / "podsim"
        subprocess.run(["git", "clone", "--quiet", str(ROOT), str(clone)], check=True,
                       timeout=600)
        head = subprocess.run(["git", "-C", str(clone), "rev-parse", "--short", "HEAD"],
                              capture_output=True, text=True, check=True).stdout.strip()
        env = dict(os.environ)
        env["PYTHONPATH"] = str(clone / "src")
        load0 = loadavg()
        t0 = time.perf_counter()
        tests = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                                "-n", str(JOBS), "--dist", "loadfile",
                                f"--durations={SLOWEST}", "tests"], cwd=clone, env=env,
                               capture_output=True, text=True, check=False, timeout=7200)
        t_tests = time.perf_counter() - t0
        t1 = time.perf_counter()
        smoke = subprocess.run([sys.executable, "benchmarks/run.py", "--quick"], cwd=clone,
                               env=env, capture_output=True, text=True, check=False,
                               timeout=1200)
        t_smoke = time.perf_counter() - t1
    finally:
        shutil.rmtree(where, ignore_errors=True)
    total = t_tests + t_smoke
    ok = tests.returncode == 0 and smoke.returncode == 0
    cand = Side(f"clone of {head}", total, extra={
        "pytest_s": t_tests, "pytest_returncode": tests.returncode,
        "pytest_summary": _summary(tests.stdout), "pytest_jobs": JOBS,
        "pytest_slowest": _slowest(tests.stdout), "quick_benchmarks_s": t_smoke,
        "quick_benchmarks_returncode": smoke.returncode, "loadavg_start": load0})
    row = Row("g", case, cand, None, total, "s wall", TARGET_S, True, "< 600 s",
              note="lint (ruff, mypy, lint-imports) not included; pytest: "
                   + cand.extra["pytest_summary"])
    if not ok:
        row.status = "failed: " + ("tests" if tests.returncode else "quick benchmarks")
        row.note += "\n" + (tests.stdout[-2000:] if tests.returncode else smoke.stderr[-2000:])
    return [row]
