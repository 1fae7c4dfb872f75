"""(f) ``podsim study`` as a user runs it (the industrial pod, every default), in a child
process: its wall time and its peak resident memory (ru_maxrss of the study process and of
its own worker processes, the largest of them; read by a wrapper process so that nothing
else of this run counts), with the CPU time of the study and its workers and, from the
study's own ``summary.json``, the wall and CPU time of each part (where the time went).
``--quick``: one maneuver of 1 s, no nonlinear rerun, verification or figures.
"""

from __future__ import annotations

import json
import shutil
import sys
import tempfile
from pathlib import Path

from common import Row, Side, child

TARGET_S = 15.0
TARGET_MB = 400.0


def rows(quick: bool, baseline_s: float | None = None) -> list[Row]:
    """``baseline_s``: the compute table's cushion-evaluation baseline, to state the study
    as a ratio to it as well."""
    where = Path(tempfile.mkdtemp(prefix="podsim-study-"))
    args = [sys.executable, "-m", "podsim", "study", "--out", str(where / "out")]
    if quick:
        args += ["--profiles", "constant", "--directions", "braking", "--duration", "1",
                 "--t-end", "1.5", "--skip", "nonlinear,verification,figures"]
    code = ("import json, resource, subprocess, time\n"
            f"t0 = time.perf_counter()\nres = subprocess.run({args!r}, capture_output=True, "
            "text=True)\n"
            "use = resource.getrusage(resource.RUSAGE_CHILDREN)\n"
            "print(json.dumps({'seconds': time.perf_counter() - t0, 'rc': res.returncode, "
            "'cpu': use.ru_utime + use.ru_stime, 'err': res.stderr[-2000:]}))\n")
    try:
        got = child(code, cwd=where)
        found = where / "out" / "summary.json"
        timing = json.loads(found.read_text())["timing"] if found.is_file() else None
    finally:
        shutil.rmtree(where, ignore_errors=True)
    value = got["value"]
    case = "podsim study" + (" (one 1 s maneuver, parts skipped)" if quick else " (defaults)")
    extra: dict[str, object] = {"returncode": value["rc"], "cpu_s": value["cpu"]}
    if timing:
        extra["parts"] = {t["part"]: {"process": t["process"], "wall_s": round(t["wall"], 2),
                                      "cpu_s": round(t["cpu"], 2),
                                      "peak_MB": round(t["peak_memory"])} for t in timing}
    if baseline_s:
        extra["ratio_to_cushion_baseline"] = value["seconds"] / baseline_s
    cand = Side("podsim study", value["seconds"], cpu_s=value["cpu"], extra=extra)
    out = [Row("f", case + ": wall time", cand, None, value["seconds"], "s", TARGET_S, True,
               "< 15 s"),
           Row("f", case + ": peak memory", cand, None, got["children_MB"], "MB", TARGET_MB,
               True, "< 400 MB", note="ru_maxrss of the study process or its largest worker")]
    if value["rc"] != 0:
        for row in out:
            row.status = "failed"
            row.note = value["err"]
    return out
