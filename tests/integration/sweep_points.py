"""Point functions for the sweep executor and runner tests, module level so that the worker
processes (spawned with this process's path, which holds this folder) can import them; and
the tests' layout and plain-loop reference."""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

import numpy as np
from scipy import linalg
from scipy.integrate import solve_ivp
from threadpoolctl import threadpool_limits

from podsim.sweep.store import Layout, Store, Variable

#: Modes of :func:`physics`.
MODES = 4

#: The measures of :func:`physics` as a sweep stores them.
LAYOUT = Layout(
    parameters=tuple(Variable(n, "1", f"coefficient {n}", "parameter") for n in "abc"),
    measures=(Variable("eig_real", "1", "real parts", "measure", dims=("mode",)),
              Variable("eig_imag", "1", "imaginary parts", "measure", dims=("mode",)),
              Variable("peak", "m", "late peak", "measure"),
              Variable("settle", "m", "final amplitude", "measure")),
    coords={"mode": list(range(MODES))})
MEASURES = [v.name for v in LAYOUT.measures]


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


def logged(x: np.ndarray, log: str, delay: float = 0.0,
           raise_at: float = -1.0) -> dict[str, object]:
    """:func:`faulty` (raising where ``x[0] == raise_at``) after ``delay`` seconds, appending
    ``x[0]`` (exactly, as its hex) and the process id to the file ``log`` first (one short
    line per call, one append)."""
    time.sleep(delay)
    with Path(log).open("a", encoding="utf-8") as fh:
        fh.write(f"{float(x[0]).hex()} {os.getpid()}\n")
    return faulty(x, raise_at=raise_at)


def calls(log: str | Path) -> list[float]:
    """The x[0] of every call :func:`logged` wrote to ``log``, in order."""
    path = Path(log)
    if not path.exists():
        return []
    return [float.fromhex(line.split()[0]) for line in path.read_text().splitlines()]


def misbehaving(x: np.ndarray) -> object:
    """By x[0]: a list (not a mapping) below 0.15, a text value below 0.25, an array of the
    wrong shape below 0.35, else :func:`physics`."""
    if x[0] < 0.15:
        return [1.0]
    if x[0] < 0.25:
        return {"peak": "high"}
    if x[0] < 0.35:
        return {"eig_real": np.zeros(2)}
    return physics(x)


def reference(X: np.ndarray) -> dict[str, np.ndarray]:
    """:func:`physics` at every row of ``X`` by a plain loop in this process (one BLAS
    thread, as in the workers)."""
    out = {v.name: np.full((X.shape[0], *LAYOUT.shape(v)), np.nan) for v in LAYOUT.measures}
    with threadpool_limits(limits=1):
        for i, x in enumerate(X):
            for name, value in physics(x).items():
                out[name][i] = value
    return out


def assert_points_equal(store: Store, expected: dict[str, np.ndarray],
                        points: np.ndarray) -> None:
    """Every measure of ``points`` in ``store`` equals ``expected`` bit for bit (NaN where
    it has NaN)."""
    ds = store.dataset()
    for name in MEASURES:
        assert np.array_equal(ds[name].values[points], expected[name][points],
                              equal_nan=True), name
