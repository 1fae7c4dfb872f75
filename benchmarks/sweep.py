"""(h) Sweep throughput: points per second of ``podsim.run_sweep`` on one and two workers of
the local process pool and on a two-worker Dask LocalCluster, the same spec each time.

The spec is the reference pod's trim criteria over five design fields (a Latin hypercube; the
measures of `podsim check`'s trim: the sizing and the equilibrium with the nonlinear force
laws at every point). The candidate is two local workers, the baseline one; the ratio is the
speed-up on this 2-core machine. The Dask row's ratio is its rate over the local pool's with
the same two workers (its scheduler's start and its tasks' round trips are the difference).
Every run's wall time includes creating the store and starting its executor, as a user's
`podsim sweep run` does, but not the report at the end (a fixed few seconds: the figures);
the rate is over the points measured (done or failed).
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

from common import Row, Side, child

#: Points of the full run (the quick one runs 4).
COUNT = 2000

SPEC = """
name = "bench"
design = "industrial-pod"
measures = ["trim"]
constraints = ["load_reserve", "stiffness_ratio", "compressor_power", "drag_power",
               "tube_clearance"]
[sample]
method = "lhs"
points = COUNT
seed = 5
[[parameter]]
path = "cushions.pad.inlet_diameter"
low = "35 mm"
high = "70 mm"
[[parameter]]
path = "cushions.nominal_gap"
low = "0.5 mm"
high = "1.2 mm"
[[parameter]]
path = "magnets.eds_share"
low = 0.2
high = 0.42
[[parameter]]
path = "magnets.array.wavelength"
low = "0.08 m"
high = "0.14 m"
[[parameter]]
path = "cushions.pad.plate_radius"
low = "0.45 m"
high = "0.58 m"
"""

RUN = """
import json, time
import podsim
t0 = time.perf_counter()
status = podsim.run_sweep("SPEC", "OUT", executor_kind="KIND", workers=WORKERS,
                          report=False)
print(json.dumps({"seconds": time.perf_counter() - t0, "done": status.done,
                  "failed": status.failed}))
"""


def _run(spec: Path, out: Path, kind: str, workers: int) -> dict[str, Any]:
    got = child(RUN.replace("SPEC", str(spec)).replace("OUT", str(out))
                .replace("KIND", kind).replace("WORKERS", str(workers)))
    value: dict[str, Any] = got["value"]
    value["rate"] = (value["done"] + value["failed"]) / value["seconds"]
    return value


def rows(quick: bool) -> list[Row]:
    count = 4 if quick else COUNT
    with tempfile.TemporaryDirectory() as tmp:
        spec = Path(tmp) / "spec.toml"
        spec.write_text(SPEC.replace("COUNT", str(count)))
        one = _run(spec, Path(tmp) / "one", "local", 1)
        two = _run(spec, Path(tmp) / "two", "local", 2)
        dask = _run(spec, Path(tmp) / "dask", "dask", 2)

    def side(name: str, v: dict[str, Any]) -> Side:
        return Side(name, v["seconds"], extra={"points_per_s": v["rate"], "done": v["done"],
                                               "failed": v["failed"]})

    case = f"industrial-pod: {count} points, trim criteria"
    local1, local2 = side("local pool, 1 worker", one), side("local pool, 2 workers", two)
    return [
        Row("h", case + ", 2 local workers over 1", local2, local1, two["rate"] / one["rate"],
            "x the rate of 1 worker",
            note=f"{one['rate']:.3g} and {two['rate']:.3g} points/s "
                 f"({two['failed']} failed points, as many on each)"),
        Row("h", case + ", Dask LocalCluster 2 workers over the local pool's 2",
            side("Dask LocalCluster, 2 workers", dask), local2, dask["rate"] / two["rate"],
            "x the rate of the local pool", note=f"{dask['rate']:.3g} points/s"),
    ]
