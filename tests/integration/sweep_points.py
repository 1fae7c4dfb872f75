"""Point functions for the sweep executor and runner tests: module level, so the worker
processes (spawned, with this folder on their path) can import them."""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

import numpy as np
from scipy import linalg
from scipy.integrate import solve_ivp

#: Modes of :func:`physics`.
MODES = 4


def physics(x: np.ndarray) -> dict[str, object]:
    """Real floating-point work on a point x = (a, b, c) in [0, 1]^3: the eigenvalues of a
    non-symmetric 4x4 matrix built from x (LAPACK's geev) and a damped Duffing oscillator
    solved by RK45. ``settle`` is left out (NaN) where ``a > 0.8``, so NaN positions are
    compared too."""
    a, b, c = (float(v) for v in x)
    matrix = np.array([[1.0 + a, b, 0.3, c],
                       [-b, 2.0 + c, a * b, 0.1],
                       [0.2, -a, 3.0 - b, c * c],
                       [c, 0.5, -a * c, 4.0 + a]])
    eig = np.sort_complex(linalg.eigvals(matrix))

    def rhs(t: float, y: np.ndarray) -> list[float]:
        return [y[1], -(0.1 + b) * y[1] - (1.0 + a) * y[0] - c * y[0] ** 3]

    sol = solve_ivp(rhs, (0.0, 5.0), [1.0, 0.0], rtol=1e-7, atol=1e-10,
                    t_eval=np.linspace(0.0, 5.0, 101))
    out: dict[str, object] = {"eig_real": eig.real, "eig_imag": eig.imag,
                              "peak": float(np.max(np.abs(sol.y[0][50:])))}
    if a <= 0.8:
        out["settle"] = float(np.abs(sol.y[0][-1]))
    return out


def faulty(x: np.ndarray, raise_at: float = -1.0, die_at: float = -1.0,
           how: str = "exit", message_length: int = 40) -> dict[str, object]:
    """:func:`physics`, except that it raises ValueError with a message of
    ``message_length`` characters where ``x[0] == raise_at``, and kills its own process
    (``how``: "exit" for os._exit, "kill" for SIGKILL) where ``x[0] == die_at``."""
    if x[0] == raise_at:
        raise ValueError(("bad point " + "x" * message_length)[:message_length])
    if x[0] == die_at:
        if how == "kill":
            os.kill(os.getpid(), signal.SIGKILL)
        os._exit(3)
    return physics(x)


def logged(x: np.ndarray, log: str, delay: float = 0.0) -> dict[str, object]:
    """:func:`physics` after ``delay`` seconds, appending ``x[0]`` (exactly, as its hex) and the
    process id to the file ``log`` (one short line per call: an append of one write)."""
    time.sleep(delay)
    with Path(log).open("a", encoding="utf-8") as fh:
        fh.write(f"{float(x[0]).hex()} {os.getpid()}\n")
    return physics(x)


def calls(log: str | Path) -> list[float]:
    """The x[0] of every call :func:`logged` wrote to ``log``, in order."""
    path = Path(log)
    if not path.exists():
        return []
    return [float.fromhex(line.split()[0]) for line in path.read_text().splitlines()]
