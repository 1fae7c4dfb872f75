"""The main job: every analysis podsim has, on one design, written to one folder.

Everything is computed before anything is written, so a bad design leaves no partial output.
Today the study runs the sizing, the static equilibrium and the 3-DOF and 7-DOF modes; the
maneuvers and the HTML report join it as they are built (see the issues).
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Any

from rich.console import Console

from podsim import __version__
from podsim.errors import DesignError, Problem
from podsim.jsonsafe import dumps as dumps_json


def run_study(design: str, out_dir: Path, console: Console | None = None) -> dict[str, Any]:
    from podsim.analysis.modal import modes
    from podsim.cli import load_explicit
    from podsim.design import design_hash, dumps
    from podsim.equilibrium import solve
    from podsim.models.views import build
    from podsim.sizing import report

    con = console or Console(quiet=True)
    steps = ["load and size", "sizing report", "static equilibrium", "modes", "write results"]
    with con.status("") as status:
        status.update(f"[1/{len(steps)}] {steps[0]}")
        explicit, intent = load_explicit(design)
        status.update(f"[2/{len(steps)}] {steps[1]}")
        rep = report(explicit, intent)
        sizing = rep.to_dict()
        status.update(f"[3/{len(steps)}] {steps[2]}")
        equilibrium = solve(explicit)
        eq = equilibrium.to_dict()
        status.update(f"[4/{len(steps)}] {steps[3]}")
        modal = {view: modes(build(equilibrium, view)).to_dict() for view in ("3dof", "7dof")}
        summary = {
            "podsim_version": __version__,
            "design": {"name": explicit.name, "sha256": design_hash(explicit),
                       "source": design},
            "sizing": sizing,
            "equilibrium": eq,
            "modes": {view: data["modes"] for view, data in modal.items()},
            "modal_analysis": modal,
        }
        status.update(f"[5/{len(steps)}] {steps[4]}")
        files = {
            "design.toml": dumps(explicit),
            "summary.json": dumps_json(summary),
            "report.md": _markdown(summary, rep.rows),
        }
        _write_all(out_dir, files)
    con.print(f"study of '{explicit.name}' written to {out_dir}/ "
              f"({', '.join(sorted(files))})", highlight=False)
    return summary


def _write_all(out_dir: Path, files: dict[str, str]) -> None:
    """Write into a fresh temporary folder, then move the files into place."""
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise DesignError(Problem("--out", str(out_dir), "exists and is not a folder"))
    try:
        out_dir.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=".podsim-", dir=out_dir.parent))
    except OSError as exc:
        raise DesignError(Problem("--out", str(out_dir), f"cannot be written: {exc}")) from None
    try:
        for name, text in files.items():
            (tmp / name).write_text(text, encoding="utf-8")
        out_dir.mkdir(exist_ok=True)
        for name in files:
            os.replace(tmp / name, out_dir / name)
    except OSError as exc:
        raise DesignError(Problem("--out", str(out_dir), f"cannot be written: {exc}")) from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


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
