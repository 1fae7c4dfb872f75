"""The main job: every analysis podsim has, on one design, written to one folder.

Everything is computed before anything is written, so a bad design leaves no partial output:
the sizing, the static equilibrium, the 3-DOF and 7-DOF modes, the maneuvers (accelerating and
braking x cruise, constant, linear and S-curve at 0.5 g mean over 10 s, on the 7-DOF model,
simulated to 15 s), the paper's claims 4-6 checked on them, the Table 2 check of both views
against MuJoCo and a Kane's-method model (issue 5; skipped, and said so, without the ``verify``
extra), the figures and the reports.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from podsim.analysis.maneuvers import DEFAULT
from podsim.core.errors import ArgumentError, Problem
from podsim.core.files import check_folder, write_folder
from podsim.core.jsonsafe import dumps as dumps_json
from podsim.core.jsonsafe import plain
from podsim.core.progress import Progress
from podsim.core.progress import report as send
from podsim.core.provenance import podsim_version

#: The study's maneuvers (MODEL.md §9 and issue 4): each direction x these profiles.
PROFILES = ("cruise", "constant", "linear", "scurve")
DIRECTIONS = ("accelerating", "braking")
MEAN_ACCEL = DEFAULT.mean_accel  # [m/s^2] MODEL.md §9
DURATION = DEFAULT.duration  # [s]
T_END = DEFAULT.t_end  # [s]
SKIPPABLE = ("nonlinear", "verification", "figures")
KEEPS = ("summary", "signals", "full")


# TEMP: a stub of the study settings for the CLI branch (to be replaced at merge by the study
# helper's StudySettings). jobs and keep are checked but not used by this stub.
@dataclass(frozen=True)
class StudySettings:
    mean_accel: float = DEFAULT.mean_accel
    duration: float = DEFAULT.duration
    t_end: float = DEFAULT.t_end
    jerk: float = DEFAULT.jerk
    profiles: tuple[str, ...] = PROFILES
    directions: tuple[str, ...] = DIRECTIONS
    skip: frozenset[str] = field(default_factory=frozenset)
    jobs: int = 1
    keep: str = "summary"

    def __post_init__(self) -> None:
        problems = []
        for name in ("mean_accel", "duration", "t_end", "jerk"):
            v = getattr(self, name)
            least = 0.0 if name == "mean_accel" else 1e-300
            if not (math.isfinite(v) and v >= least):
                problems.append(Problem(name, v, "must be finite and > 0 (>= 0 for mean_accel)"))
        for name, allowed in (("profiles", PROFILES), ("directions", DIRECTIONS),
                              ("skip", SKIPPABLE)):
            bad = [x for x in getattr(self, name) if x not in allowed]
            if bad or (name != "skip" and not getattr(self, name)):
                problems.append(Problem(name, sorted(getattr(self, name)),
                                        f"must be some of {', '.join(allowed)}"))
        if self.jobs < 1:
            problems.append(Problem("jobs", self.jobs, "must be >= 1"))
        if self.keep not in KEEPS:
            problems.append(Problem("keep", self.keep, f"must be one of {', '.join(KEEPS)}"))
        if problems:
            raise ArgumentError(problems)


class StudySummary:
    def __init__(self, data: dict[str, Any]) -> None:
        self.data = data

    def to_dict(self) -> dict[str, Any]:
        return dict(plain(self.data))


def run_study(design: Any, out_dir: Path, settings: StudySettings = StudySettings(),
              progress: Callable[[Progress], None] | None = None) -> StudySummary:
    from podsim.analysis import maneuvers
    from podsim.analysis.claims import check
    from podsim.analysis.export import combine, to_netcdf
    from podsim.analysis.modal import modes
    from podsim.analysis.simulation import run, warnings
    from podsim.api import explicit as load_explicit
    from podsim.design import design_hash, dumps
    from podsim.equilibrium import solve
    from podsim.models.nonlinear import build_nonlinear
    from podsim.models.views import build
    from podsim.report.figures import study_figures
    from podsim.report.html import render_html
    from podsim.report.markdown import render_markdown
    from podsim.report.tables import stiffness_rows
    from podsim.sizing import report

    check_folder(out_dir)
    MEAN_ACCEL, DURATION, T_END = settings.mean_accel, settings.duration, settings.t_end
    runs_wanted = [(d, k) for d in settings.directions for k in settings.profiles]
    steps = ["load and size", "sizing report", "static equilibrium", "modes", "maneuvers",
             "nonlinear check", "claims", "verification (MuJoCo, sympy)", "figures",
             "write results"]
    if True:

        def step(i: int, extra: str = "") -> None:
            send(progress, Progress(steps[i], i + 1, len(steps), extra.lstrip(": ")))

        step(0)
        explicit, intent = load_explicit(design)
        step(1)
        rep = report(explicit, intent)
        sizing = rep.to_dict()
        step(2)
        equilibrium = solve(explicit)
        eq = equilibrium.to_dict()
        step(3)
        models = {view: build(equilibrium, view) for view in ("3dof", "7dof")}
        modal = {view: modes(lm).to_dict() for view, lm in models.items()}
        runs: dict[str, Any] = {}
        entries = []
        profiles = []
        for n, (direction, kind) in enumerate(runs_wanted, start=1):
            profile = maneuvers.standard(kind, MEAN_ACCEL, DURATION, direction == "braking",
                                         settings.jerk)
            step(4, f": {profile.name} ({n}/{len(runs_wanted)})")
            ds, entry = run(models["7dof"], profile, t_end=T_END)
            runs[profile.name] = ds
            profiles.append(profile)
            entries.append(entry)
        nonlinear = build_nonlinear(equilibrium, "7dof")
        for n, (profile, entry) in enumerate(zip(profiles, entries, strict=True), start=1):
            if "nonlinear" in settings.skip:
                break
            step(5, f": {entry['name']} ({n}/{len(entries)})")
            entry["nonlinear_check"] = _nonlinear_check(nonlinear, profile, entry, T_END)
        step(6)
        claims = check(runs)
        step(7)
        verification = ({"skipped": "--skip verification"} if "verification" in settings.skip
                        else _verification(equilibrium))
        summary = {
            "podsim_version": podsim_version(),
            "design": {"name": explicit.name, "sha256": design_hash(explicit),
                       "source": str(design)},
            "sizing": sizing,
            "equilibrium": eq,
            "stiffness": stiffness_rows(models["7dof"]),
            "modes": {view: data["modes"] for view, data in modal.items()},
            "modal_analysis": modal,
            "maneuvers": entries,
            "maneuver_settings": {"model": "7dof", "mean_accel_m_s2": MEAN_ACCEL,
                                  "duration_s": DURATION, "t_end_s": T_END,
                                  "jerk_limit_m_s3": settings.jerk,
                                  "solver": "exact"},
            "claims": claims,
            "maneuver_warnings": warnings(entries),
            "verification": verification,
        }
        step(8)
        figures = ({} if "figures" in settings.skip
                   else study_figures(explicit, equilibrium, modal, runs))
        step(9)
        results = combine(runs)
        files: dict[str, Any] = {
            "design.toml": dumps(explicit),
            "summary.json": dumps_json(summary),
            "report.md": render_markdown(summary, rep.rows, figures),
            "report.html": render_html(summary, figures, sizing_rows=rep.rows),
            "results.nc": lambda path: to_netcdf(results, path),
            **{f"figures/{name}.png": data for name, data in figures.items()},
        }
        write_folder(out_dir, files)
    return StudySummary(summary)


def _verification(equilibrium: Any) -> dict[str, Any]:
    """The paper's Table 2 check (issue 5) for the 3-DOF and 7-DOF views, or why it was not
    run (MuJoCo or sympy missing: the ``verify`` extra)."""
    from podsim.core.errors import MissingDependency

    try:
        from podsim.verify.compare import verify

        return {"views": {view: verify(equilibrium, view).to_dict()
                          for view in ("3dof", "7dof")}}
    except MissingDependency as exc:
        return {"skipped": str(exc)}


def _nonlinear_check(model: Any, profile: Any, entry: dict[str, Any],
                     t_end: float = T_END) -> dict[str, Any]:
    """The same maneuver on the nonlinear 7-DOF model (gap force laws kept, speed-dependent
    EDS; :mod:`podsim.models.nonlinear`): does it touch down, and what margin is left."""
    from podsim.analysis.simulation import run

    if entry["profile"] == "cruise":
        return {"touchdown": False, "min_cushion_gap_m": entry["min_cushion_gap_m"],
                "min_magnet_gap_m": entry["min_magnet_gap_m"], "touchdown_time_s": None,
                "touchdown_element": None, "note": "cruise: at rest in both models"}
    _, found = run(model, profile, t_end=t_end)
    keys = ("touchdown", "touchdown_time_s", "touchdown_element", "min_cushion_gap_m",
            "min_magnet_gap_m", "peak")
    return {k: found[k] for k in keys}
