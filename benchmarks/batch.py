"""(b) Batch throughput and peak memory: 10,000 maneuvers on the 7-DOF view of each reference
pod (``industrial-pod``, mounted pads, and ``industrial-pod-v1``, rigid pads, on which the
targets were set), with ``podsim.simulate_batch`` (per-run measures, no traces), jobs 1 and
2, against a loop of ``podsim.simulate`` + ``podsim.measures`` (what a user writes without
the batch call) timed on a subset and stated per maneuver.

The maneuvers: constant, linear and S-curve profiles, accelerating and braking, with mean
accelerations spread evenly over 0.1 g to 0.5 g, T = 10 s, 15 s at the model's default
step. The constant and linear profiles at different means (accelerating or braking) are
scales of two shapes, which the batch solves once each (``superpose``); the S-curves' knots
move with the mean, so each of them is its own solve, and the rate is mostly theirs: an
S-curve's outputs (every displacement, acceleration, gap, element force and dynamic part, at
every step) are one real matrix product of ~O x S x K multiply-adds (153 x 96 x 30,001 on
``industrial-pod``), which sets the floor of ~10 S-curves per second per core here. The four
batch runs take about ten minutes together; with a third of them S-curves the rate hardly
depends on the count (the superposed two thirds cost next to nothing), and the memory is
bounded by the chunk, not the count (the measures held per run are a few kB). Each
side runs in a fresh child process, so its peak resident memory is its own: the child's
VmHWM (ru_maxrss would not do: on Linux a child started from a large process reads that
process's high-water mark, measured 425 MB for a child of a 425 MB parent whose own VmHWM
was 9 MB).

Written against ``podsim.simulate_batch(models, profiles, t_end=None, dt=None, *,
traces=False, jobs=1)`` with one model for every profile (or, if the call refuses that, a
list of the same model per profile; ``call_form`` says which); where the tree has no
``podsim.simulate_batch`` the row says so.
"""

from __future__ import annotations

from typing import Any

from common import Row, Side, child, unavailable

TARGET_RATE = 2000.0
#: Maneuvers per batch run.
COUNT = 10_000
TARGET_MB = 1024.0

SETUP = """
import json, time
import numpy as np
import podsim
from podsim.maneuvers import DEFAULT, standard
model = podsim.linear_model("POD", "7dof")
kinds = [(k, b) for k in ("constant", "linear", "scurve") for b in (False, True)]
means = np.linspace(0.1, 0.5, -(-COUNT // len(kinds))) * 9.80665
profiles = [standard(k, float(m), DEFAULT.duration, b) for m in means for k, b in kinds][:COUNT]


def HWM():  # this process's own peak resident memory [MB] (VmHWM: reset by exec), or None
    try:
        with open("/proc/self/status") as f:
            return next(int(ln.split()[1]) / 1024.0 for ln in f if ln.startswith("VmHWM:"))
    except (OSError, StopIteration):
        return None
"""

BATCH = SETUP + """
if not hasattr(podsim, "simulate_batch"):
    print(json.dumps({"available": False}))
else:
    t0 = time.perf_counter()
    try:  # one model for every profile
        res = podsim.simulate_batch(model, profiles, t_end=T_END, traces=False, jobs=JOBS)
        form = "one model"
    except (TypeError, podsim.ArgumentError):  # the call wants a model per profile
        t0 = time.perf_counter()
        res = podsim.simulate_batch([model] * len(profiles), profiles, t_end=T_END,
                                    traces=False, jobs=JOBS)
        form = "a model per profile"
    took = time.perf_counter() - t0
    runs = int(res.sizes["run"]) if hasattr(res, "sizes") else len(profiles)
    print(json.dumps({"available": True, "seconds": took, "runs": runs, "form": form,
                      "hwm_MB": HWM()}))
"""

LOOP = SETUP + """
podsim.measures(podsim.simulate(model, profiles[0], t_end=1.0))  # warm
t0 = time.perf_counter()
for p in profiles:
    podsim.measures(podsim.simulate(model, p, t_end=T_END))
print(json.dumps({"seconds": time.perf_counter() - t0, "runs": len(profiles)}))
"""


def rows(quick: bool) -> list[Row]:
    import podsim

    count, subset, t_end = (12, 2, 1.0) if quick else (COUNT, 24, 15.0)
    available = hasattr(podsim, "simulate_batch")
    out: list[Row] = []
    for pod in ("industrial-pod", "industrial-pod-v1"):
        out += _pod_rows(pod, count, subset, t_end, available)
    return out


def _pod_rows(pod: str, count: int, subset: int, t_end: float, available: bool) -> list[Row]:
    loop = child(LOOP.replace("COUNT", str(subset)).replace("T_END", str(t_end))
                 .replace("POD", pod))
    per_run = loop["value"]["seconds"] / loop["value"]["runs"]
    base = Side(f"loop of podsim.simulate + measures ({subset} runs, per-run time x "
                f"{count})", per_run * count, extra={
                    "subset_runs": subset, "subset_seconds": loop["value"]["seconds"],
                    "rate_per_s": 1.0 / per_run, "peak_MB": loop["self_MB"]})
    out: list[Row] = []
    for jobs in (1, 2):
        case = f"{pod}: {count} maneuvers, 7-DOF, {t_end:g} s, jobs {jobs}"
        if not available:
            got: dict[str, Any] = {"value": {"available": False}}
        else:
            got = child(BATCH.replace("COUNT", str(count)).replace("JOBS", str(jobs))
                        .replace("T_END", str(t_end)).replace("POD", pod))
        if not got["value"].get("available"):
            for what, target in (("", ">= 2000/s"), (": peak memory", "< 1024 MB")):
                row = unavailable("b", case + what, "not available in this tree "
                                  "(no podsim.simulate_batch)", target)
                row.baseline = base
                out.append(row)
            continue
        seconds = got["value"]["seconds"]
        rate = got["value"]["runs"] / seconds
        # ru_maxrss keeps the forking parent's high-water mark across exec on Linux (every
        # child of a large benchmark process would read the parent's size), so the child's
        # own VmHWM is the measure where there is one. The batch's workers are threads.
        hwm = got["value"].get("hwm_MB")
        peak = hwm if hwm is not None else got["self_MB"]
        cand = Side(f"podsim.simulate_batch jobs={jobs}", seconds, extra={
            "rate_per_s": rate, "self_MB": got["self_MB"], "children_MB": got["children_MB"],
            "call_form": got["value"]["form"]})
        out.append(Row("b", case, cand, base, rate, "maneuvers/s", TARGET_RATE, False,
                       ">= 2000/s", note=f"{base.seconds / seconds:.3g}x the loop "
                                         f"({1.0 / per_run:.3g}/s)"))
        out.append(Row("b", case + ": peak memory", cand, base, peak, "MB", TARGET_MB, True,
                       "< 1024 MB", note="peak resident memory of the child (VmHWM; its "
                                         "jobs are threads of it)"))
    return out
