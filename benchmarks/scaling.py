"""(e) How the exact linear path's cost grows: with the number of time steps (the 7-DOF
industrial pod, 15 s of the constant maneuver at ever finer steps) and with the number of
DOFs (a generated chain of masses, springs and dampers), each size timed as a ratio to the
smallest and the exponent fitted by least squares on log-log axes.

Expected growth of the modal first-order hold (the fastest exact method for one long run):
an eigen-decomposition O(N^3) once, then O(N) per step in modal coordinates and O(N n) per
sample to map back to the n DOFs and the outputs, so linear in the steps and, for a fixed
number of steps, quadratic in the DOFs once the per-step work dominates (the N^3 set-up
only shows for few steps). The targets follow from it: exponent <= 1.1 in steps, <= 2.0 in
DOFs.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from common import Row, Side, timed

STEPS_TARGET = 1.1
DOFS_TARGET = 2.0


def chain(n: int) -> Any:
    """A LinearModel of ``n`` point masses in a row along x, each joined to the next by a
    spring-damper and the first to the guideway (100 kg, 1 MN/m, 1 kN s/m: 5 % damping of
    the single pair, modes up to 32 Hz), built by ``podsim.models.linear.assemble`` (there
    is no public route from a design to an arbitrary chain). The maneuver loads each mass
    with its inertia -m a (assemble adds it)."""
    from podsim.core.kinds import ElementKind
    from podsim.models.kinematics import X_AXIS, Dof, RigidBody, SpringDamper
    from podsim.models.linear import assemble

    bodies = [RigidBody(f"m{i}", 100.0, np.array([float(i), 0.0, 0.0])) for i in range(n)]
    dofs = [Dof(f"m{i}_x", f"m{i}", "x") for i in range(n)]
    els = [SpringDamper("ground", ElementKind.LINK_LONGITUDINAL, "m0", bodies[0].cg, X_AXIS,
                        1e6, 1e3)]
    els += [SpringDamper(f"s{i}", ElementKind.LINK_LONGITUDINAL, f"m{i + 1}", bodies[i + 1].cg,
                         X_AXIS, 1e6, 1e3, body_b=f"m{i}", point_b=bodies[i].cg)
            for i in range(n - 1)]
    return assemble("chain", bodies, dofs, els, [], 0, {"design": f"chain-{n}"})


def fit(sizes: list[float], seconds: list[float]) -> float:
    """Slope of log(seconds) against log(size)."""
    return float(np.polyfit(np.log(sizes), np.log(seconds), 1)[0])


def _series(item: str, case: str, sizes: list[int], run: Any, target: float, text: str,
            note: str) -> Row:
    seconds = []
    run(sizes[0])  # warm: the first call imports and caches what every call uses
    for size in sizes:
        took = timed(lambda s=size: run(s))[1]
        if took < 1.0:  # short: the best of three, less exposed to the machine's load
            took = min(took, *(timed(lambda s=size: run(s))[1] for _ in range(2)))
        seconds.append(took)
    return series_row(item, case, sizes, seconds, target, text, note)


def series_row(item: str, case: str, sizes: list[int], seconds: list[float], target: float,
               text: str, note: str) -> Row:
    """The row of a timed series. Measured: the exponent between the two largest sizes, the
    growth once fixed costs (imports, set-up, packaging) no longer hide it; the least-squares
    fit over every size is stored beside it (it understates the growth when the smallest
    sizes are mostly fixed cost)."""
    local = fit([float(s) for s in sizes[-2:]], seconds[-2:])
    overall = fit([float(s) for s in sizes], seconds)
    base = Side(f"smallest ({sizes[0]})", seconds[0])
    cand = Side(f"largest ({sizes[-1]})", seconds[-1], extra={
        "sizes": sizes, "seconds": seconds, "exponent_fit_all_sizes": overall,
        "exponent_two_largest": local, "ratio_to_smallest": [s / seconds[0] for s in seconds]})
    return Row(item, case, cand, base, local, "exponent", target, True, text,
               note=f"{note}; fit over every size {overall:.3g}")


def rows(quick: bool) -> list[Row]:
    import podsim
    from podsim.maneuvers import DEFAULT, standard

    profile = standard("constant", DEFAULT.mean_accel, DEFAULT.duration, False)
    model = podsim.linear_model("industrial-pod", "7dof")
    t_end = 0.5 if quick else DEFAULT.t_end
    steps = [100, 1000] if quick else [1_000, 10_000, 100_000, 1_000_000]
    out = [_series("e", f"podsim.simulate, 7-DOF, {t_end:g} s, steps {steps[0]:.0e}.."
                   f"{steps[-1]:.0e}", steps,
                   lambda s: podsim.simulate(model, profile, t_end=t_end, dt=t_end / s),
                   STEPS_TARGET, f"<= {STEPS_TARGET} (linear)",
                   "seconds of each size in candidate.extra (best of 3 when under 1 s)")]
    sizes = [3, 6] if quick else [10, 30, 100, 300]
    t_chain, dt = (0.1, 1e-3) if quick else (10.0, 1e-3)
    models = {n: chain(n) for n in sizes}
    out.append(_series("e", f"podsim.simulate, chain of N DOFs, N {sizes[0]}..{sizes[-1]}, "
                       f"{round(t_chain / dt)} steps", sizes,
                       lambda n: podsim.simulate(models[n], profile, t_end=t_chain, dt=dt),
                       DOFS_TARGET, f"<= {DOFS_TARGET} (modal path: N^2 per step)",
                       "a chain LinearModel from podsim.models.linear.assemble"))
    return out
