"""The main job: every analysis podsim has, on one design, written to one folder.

Everything is computed before anything is written, so a bad design leaves no partial output:
the sizing, the static equilibrium, the 3-DOF and 7-DOF modes, the maneuvers (accelerating and
braking x cruise, constant, linear and S-curve at 0.5 g mean over 10 s, on the 7-DOF model,
simulated to 15 s) and the paper's claims 4-6 checked on them.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from rich.console import Console

from podsim import __version__
from podsim.jsonsafe import dumps as dumps_json
from podsim.outputs import write_folder

#: The study's maneuvers (MODEL.md §9 and issue 4): each direction x these profiles.
PROFILES = ("cruise", "constant", "linear", "scurve")
DIRECTIONS = ("accelerating", "braking")
MEAN_ACCEL = 0.5 * 9.80665  # [m/s^2] Hyperloop Alpha's passenger limit (MODEL.md §9)
DURATION = 10.0  # [s]
T_END = 15.0  # [s]


def run_study(design: str, out_dir: Path, console: Console | None = None) -> dict[str, Any]:
    from podsim.analysis import maneuvers
    from podsim.analysis.claims import check
    from podsim.analysis.export import combine, to_netcdf
    from podsim.analysis.modal import modes
    from podsim.cli import load_explicit
    from podsim.design import design_hash, dumps
    from podsim.equilibrium import solve
    from podsim.models.views import build
    from podsim.simulation import run, warnings
    from podsim.sizing import report

    con = console or Console(quiet=True)
    runs_wanted = [(d, k) for d in DIRECTIONS for k in PROFILES]
    steps = ["load and size", "sizing report", "static equilibrium", "modes", "maneuvers",
             "claims", "write results"]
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
        for n, (direction, kind) in enumerate(runs_wanted, start=1):
            profile = maneuvers.standard(kind, MEAN_ACCEL, DURATION, direction == "braking")
            step(4, f": {profile.name} ({n}/{len(runs_wanted)})")
            ds, entry = run(models["7dof"], profile, t_end=T_END)
            runs[profile.name] = ds
            entries.append(entry)
        step(5)
        claims = check(runs)
        summary = {
            "podsim_version": __version__,
            "design": {"name": explicit.name, "sha256": design_hash(explicit),
                       "source": design},
            "sizing": sizing,
            "equilibrium": eq,
            "modes": {view: data["modes"] for view, data in modal.items()},
            "modal_analysis": modal,
            "maneuvers": entries,
            "maneuver_settings": {"model": "7dof", "mean_accel_m_s2": MEAN_ACCEL,
                                  "duration_s": DURATION, "t_end_s": T_END,
                                  "jerk_limit_m_s3": maneuvers.DEFAULT_JERK,
                                  "solver": "exact"},
            "claims": claims,
            "maneuver_warnings": warnings(entries),
        }
        step(6)
        results = combine(runs)
        files: dict[str, Any] = {
            "design.toml": dumps(explicit),
            "summary.json": dumps_json(summary),
            "report.md": _markdown(summary, rep.rows),
            "results.nc": lambda path: to_netcdf(results, path),
        }
        write_folder(out_dir, files)
    con.print(f"study of '{explicit.name}' written to {out_dir}/ "
              f"({', '.join(sorted(files))})", highlight=False)
    return summary


def _markdown(summary: dict[str, Any], rows: list[Any]) -> str:
    s, e = summary["sizing"], summary["equilibrium"]
    lines = [
        f"# podsim study: {summary['design']['name']}",
        "",
        f"podsim {summary['podsim_version']}, design sha256 `{summary['design']['sha256']}`.",
        "",
        "## Sizing",
        "",
        "| quantity | value | unit |",
        "|---|---|---|",
    ]
    for row in rows:
        lines.append(f"| {row.label.strip()} | {_cell(row.value)} | {row.unit} |")
    lines += [
        "",
        "## Static equilibrium",
        "",
        f"Heave {e['heave_m']:.6g} m, pitch {e['pitch_rad']:.6g} rad (+ nose down), "
        f"roll {e['roll_rad']:.6g} rad; force residual {e['residual']['force_over_weight']:.2e}"
        " of the weight.",
        "",
        "| element | kind | x [m] | y [m] | gap [mm] | force [N] | k [N/m] | c [N s/m] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for el in e["elements"]:
        lines.append(
            f"| {el['name']} | {el['kind']} | {el['x_m']:.3f} | {el['y_m']:.3f} | "
            f"{el['gap_m'] * 1e3:.4f} | {el['force_N']:.1f} | {el['stiffness_N_per_m']:.4g} | "
            f"{el['damping_N_s_per_m']:.4g} |")
    for view, data in summary["modal_analysis"].items():
        lines += ["", f"## Modes: {view}", "",
                  "| # | f [Hz] | zeta | " + " | ".join(data["dofs"]) + " | description |",
                  "|---" * (len(data["dofs"]) + 4) + "|"]
        for m in data["modes"]:
            zeta = "-" if m["damping_ratio"] is None else f"{m['damping_ratio']:.4f}"
            shape = " | ".join(f"{m['shape'][d]:+.3f}" for d in data["dofs"])
            lines.append(f"| {m['number']} | {m['frequency_hz']:.4g} | {zeta} | {shape} | "
                         f"{m['description']} |")
    modal_warnings = [w for data in summary["modal_analysis"].values() for w in data["warnings"]]
    warnings = list(dict.fromkeys(s.get("warnings", []) + e.get("warnings", []) + modal_warnings))
    if warnings:
        lines += ["", "## Warnings", ""] + [f"- {w}" for w in warnings]
    return "\n".join(lines) + "\n"


def _cell(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)
