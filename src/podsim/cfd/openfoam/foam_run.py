"""Running OpenFOAM utilities and reading what they wrote (part of :mod:`podsim.cfd.openfoam.foam`).

Everything here is re-exported by :mod:`podsim.cfd.openfoam.foam`; import it from there.
"""

from __future__ import annotations

import math
import os
import re
import shutil
import signal
import subprocess
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
BASHRC = "/usr/share/openfoam/etc/bashrc"

# --------------------------------------------------------------------------------------------
# running
# --------------------------------------------------------------------------------------------
def have_openfoam() -> bool:
    """True if the OpenFOAM binaries (blockMesh, rhoSimpleFoam) and the bashrc are present."""
    return all(shutil.which(b) for b in ("blockMesh", "rhoSimpleFoam")) and Path(BASHRC).exists()


def foam_version() -> str:
    """``WM_PROJECT_VERSION`` after sourcing the bashrc (e.g. ``v1912``), or ``unknown``."""
    if not Path(BASHRC).exists():
        return "unknown"
    try:
        out = subprocess.run(
            ["bash", "-c", f"source {BASHRC} >/dev/null 2>&1; echo $WM_PROJECT_VERSION"],
            capture_output=True,
            text=True,
            timeout=30,
            check=False,
        )
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"
    return out.stdout.strip() or "unknown"


@dataclass(frozen=True)
class UtilityRun:
    """Outcome of :func:`run_utility`: exit code (None on timeout), wall time [s], log file."""

    command: tuple[str, ...]
    returncode: int | None
    timed_out: bool
    wall_time: float
    log: Path

    @property
    def ok(self) -> bool:
        return self.returncode == 0 and not self.timed_out


def run_utility(
    args: Sequence[str], case: Path, timeout: float, log_name: str | None = None
) -> UtilityRun:
    """Run ``args`` (an OpenFOAM binary and its options) in ``case`` with the bashrc sourced.

    stdout and stderr go to ``case/log.<binary>`` (or ``log_name``). On timeout the whole
    process group is killed and ``timed_out`` is set; the call never raises for a failing
    utility (check :attr:`UtilityRun.ok`).
    """
    if not args:
        raise ValueError("run_utility needs a command")
    log = case / (log_name or f"log.{Path(args[0]).name}")
    script = f'source {BASHRC} >/dev/null 2>&1; exec "$0" "$@"'
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    start = time.monotonic()
    with log.open("w") as fh:
        proc = subprocess.Popen(
            ["bash", "-c", script, *args],
            cwd=case,
            stdout=fh,
            stderr=subprocess.STDOUT,
            env=env,
            start_new_session=True,
        )
        try:
            rc: int | None = proc.wait(timeout=timeout)
            timed_out = False
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            rc, timed_out = None, True
    return UtilityRun(tuple(args), rc, timed_out, time.monotonic() - start, log)


# --------------------------------------------------------------------------------------------
# parsing
# --------------------------------------------------------------------------------------------
_TIME = re.compile(r"^Time = (\S+)\s*$")
_RESIDUAL = re.compile(
    r"Solving for (\w+), Initial residual = ([-+\deE.naif]+), Final residual = ([-+\deE.naif]+)"
)
_FATAL = re.compile(
    r"(FOAM FATAL (?:IO )?ERROR.*|Floating point exception(?! trapping).*|"
    r"Maximum number of iterations exceeded.*|Negative initial temperature.*|sigFpe.*)"
)


@dataclass(frozen=True)
class LogSummary:
    """What a SIMPLE solver log says.

    ``residuals[field]`` holds the first initial residual of each iteration (what
    residualControl tests) for every iteration in which the field was solved;
    ``iterations`` is the last ``Time =`` value; ``converged`` is True if the solver printed
    "SIMPLE solution converged"; ``error`` is the first fatal message (with the next line of
    detail), if any.
    """

    iterations: int
    residuals: dict[str, FloatArray] = field(default_factory=dict)
    converged: bool = False
    error: str | None = None

    def final(self, name: str) -> float:
        """Last initial residual of ``name`` (NaN if never solved)."""
        r = self.residuals.get(name)
        return float(r[-1]) if r is not None and r.size else math.nan


def parse_log(text: str) -> LogSummary:
    """Parse a rhoSimpleFoam (or any SIMPLE solver) log; see :class:`LogSummary`."""
    hist: dict[str, list[float]] = {}
    seen: set[str] = set()
    iterations = 0
    error: str | None = None
    lines = text.splitlines()
    for k, line in enumerate(lines):
        m = _TIME.match(line)
        if m:
            try:
                iterations = round(float(m.group(1)))
            except ValueError:
                pass
            seen = set()
            continue
        m2 = _RESIDUAL.search(line)
        if m2 and m2.group(1) not in seen:
            seen.add(m2.group(1))
            try:
                value = float(m2.group(2))
            except ValueError:
                value = math.nan
            hist.setdefault(m2.group(1), []).append(value)
            continue
        if error is None:
            m3 = _FATAL.search(line)
            if m3:
                detail = next((s.strip() for s in lines[k + 1 : k + 4] if s.strip()), "")
                error = (m3.group(1).strip() + (f" -- {detail}" if detail else ""))[:300]
    return LogSummary(
        iterations=iterations,
        residuals={k: np.asarray(v, dtype=np.float64) for k, v in hist.items()},
        converged="SIMPLE solution converged" in text,
        error=error,
    )


def latest_time(case: Path) -> str | None:
    """Name of the latest numeric time directory other than ``0`` (None if there is none)."""
    times: list[tuple[float, str]] = []
    for d in case.iterdir():
        if d.is_dir():
            try:
                t = float(d.name)
            except ValueError:
                continue
            if t > 0:
                times.append((t, d.name))
    return max(times)[1] if times else None


def read_surface_values(case: Path, name: str) -> dict[str, FloatArray]:
    """Columns of ``postProcessing/<name>/<start>/surfaceFieldValue.dat`` as arrays.

    Keys are the column titles (``Time``, ``areaAverage(p)``, ``sum(phi)`` ...) plus
    ``"Area"`` (a 1-element array, the patch area of the computational domain [m^2]) when
    the header states it. Raises ``FileNotFoundError`` if the function object wrote nothing.
    """
    root = case / "postProcessing" / name
    files = sorted(root.glob("*/surfaceFieldValue.dat"), key=lambda p: float(p.parent.name))
    if not files:
        raise FileNotFoundError(f"no surfaceFieldValue output under {root}")
    titles: list[str] = []
    rows: list[list[float]] = []
    area = math.nan
    for f in files:
        for line in f.read_text().splitlines():
            if line.startswith("#"):
                body = line[1:].strip()
                if body.startswith("Area"):
                    area = float(body.split(":")[1])
                elif body.startswith("Time"):
                    titles = body.split()
                continue
            parts = line.split()
            if parts:
                rows.append([float(v) for v in parts])
    if not titles:
        raise ValueError(f"{files[0]}: no column header")
    data = np.asarray(rows, dtype=np.float64).reshape(-1, len(titles))
    out = {t: data[:, i] for i, t in enumerate(titles)}
    out["Area"] = np.array([area])
    return out


_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


def read_internal_field(path: Path) -> FloatArray:
    """The internalField of an ASCII field file: (n,) for scalars, (n, 3) for vectors.

    A ``uniform`` value is returned as a 0-d (scalar) or (3,) array.
    """
    text = path.read_text()
    start = text.find("internalField")
    if start < 0:
        raise ValueError(f"{path}: no internalField")
    head = text[start : start + 200]
    if "nonuniform" not in head:
        m = re.search(r"uniform\s+(\(([^)]*)\)|" + _NUMBER + ")", head)
        if not m:
            raise ValueError(f"{path}: cannot read the uniform internalField")
        if m.group(2) is not None:
            return np.array([float(v) for v in m.group(2).split()])
        return np.array(float(m.group(1)))
    m = re.search(r"List<(scalar|vector)>\s*(\d+)\s*\(", text[start:])
    if not m:
        raise ValueError(f"{path}: cannot read the nonuniform internalField")
    n = int(m.group(2))
    body_start = start + m.end()
    end = text.find("\n)", body_start)
    values = np.array(
        text[body_start:end].replace("(", " ").replace(")", " ").split(), dtype=np.float64
    )
    if m.group(1) == "vector":
        values = values.reshape(-1, 3)
    if values.shape[0] != n:
        raise ValueError(f"{path}: expected {n} values, read {values.shape[0]}")
    return values
