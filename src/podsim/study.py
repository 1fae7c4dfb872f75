"""The main job: every analysis podsim has, on one design, written to one folder.

Everything is computed before anything is written, so a bad design leaves no partial output:
the sizing, the static equilibrium, the 3-DOF and 7-DOF modes, the maneuvers (accelerating and
braking x cruise, constant, linear and S-curve at 0.5 g mean over 10 s, on the 7-DOF model,
simulated to 15 s), the paper's claims 4-6 checked on them, the Table 2 check of both views
against MuJoCo and a Kane's-method model (issue 5; skipped, and said so, without the ``verify``
extra), the figures and the reports.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from rich.console import Console

from podsim.analysis.maneuvers import DEFAULT
from podsim.core.files import check_folder, write_folder
from podsim.core.jsonsafe import dumps as dumps_json
from podsim.core.provenance import podsim_version

#: The study's maneuvers (MODEL.md §9 and issue 4): each direction x these profiles.
PROFILES = ("cruise", "constant", "linear", "scurve")
DIRECTIONS = ("accelerating", "braking")
MEAN_ACCEL = DEFAULT.mean_accel  # [m/s^2] MODEL.md §9
DURATION = DEFAULT.duration  # [s]
T_END = DEFAULT.t_end  # [s]


def run_study(design: str, out_dir: Path, console: Console | None = None) -> dict[str, Any]:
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
    con = console or Console(quiet=True)
    runs_wanted = [(d, k) for d in DIRECTIONS for k in PROFILES]
    steps = ["load and size", "sizing report", "static equilibrium", "modes", "maneuvers",
             "nonlinear check", "claims", "verification (MuJoCo, sympy)", "figures",
             "write results"]
    with con.status("") as status:

        def step(i: int, extra: str = "") -> None:
            status.update(f"[{i + 1}/{len(steps)}] {steps[i]}{extra}")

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
            profile = maneuvers.standard(kind, MEAN_ACCEL, DURATION, direction == "braking")
            step(4, f": {profile.name} ({n}/{len(runs_wanted)})")
            ds, entry = run(models["7dof"], profile, t_end=T_END)
            runs[profile.name] = ds
            profiles.append(profile)
            entries.append(entry)
        nonlinear = build_nonlinear(equilibrium, "7dof")
        for n, (profile, entry) in enumerate(zip(profiles, entries, strict=True), start=1):
            step(5, f": {entry['name']} ({n}/{len(entries)})")
            entry["nonlinear_check"] = _nonlinear_check(nonlinear, profile, entry)
        step(6)
        claims = check(runs)
        step(7)
        verification = _verification(equilibrium)
        summary = {
            "podsim_version": podsim_version(),
            "design": {"name": explicit.name, "sha256": design_hash(explicit),
                       "source": design},
            "sizing": sizing,
            "equilibrium": eq,
            "stiffness": stiffness_rows(models["7dof"]),
            "modes": {view: data["modes"] for view, data in modal.items()},
            "modal_analysis": modal,
            "maneuvers": entries,
            "maneuver_settings": {"model": "7dof", "mean_accel_m_s2": MEAN_ACCEL,
                                  "duration_s": DURATION, "t_end_s": T_END,
                                  "jerk_limit_m_s3": maneuvers.DEFAULT_JERK,
                                  "solver": "exact"},
            "claims": claims,
            "maneuver_warnings": warnings(entries),
            "verification": verification,
        }
        step(8)
        figures = study_figures(explicit, equilibrium, modal, runs)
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
    shown = [*sorted(n for n in files if not n.startswith("figures/")),
             f"figures/ ({len(figures)} PNG)"]
    con.print(f"study of '{explicit.name}' written to {out_dir}/ ({', '.join(shown)})",
              highlight=False)
    return summary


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


def _nonlinear_check(model: Any, profile: Any, entry: dict[str, Any]) -> dict[str, Any]:
    """The same maneuver on the nonlinear 7-DOF model (gap force laws kept, speed-dependent
    EDS; :mod:`podsim.models.nonlinear`): does it touch down, and what margin is left."""
    from podsim.analysis.simulation import run

    if entry["profile"] == "cruise":
        return {"touchdown": False, "min_cushion_gap_m": entry["min_cushion_gap_m"],
                "min_magnet_gap_m": entry["min_magnet_gap_m"], "touchdown_time_s": None,
                "touchdown_element": None, "note": "cruise: at rest in both models"}
    _, found = run(model, profile, t_end=T_END)
    keys = ("touchdown", "touchdown_time_s", "touchdown_element", "min_cushion_gap_m",
            "min_magnet_gap_m", "peak")
    return {k: found[k] for k in keys}
