"""How results look on the terminal: rich tables of sizing, equilibrium, modes, runs and
verification. Reads result objects; computes nothing."""

from __future__ import annotations

import sys
from typing import Any

from rich.console import Console
from rich.table import Table
from rich.text import Text

# Wide tables when piped (rich would fold them to 80 columns).
out = Console(width=None if sys.stdout.isatty() else 140)


def _fmt(value: Any) -> str:
    if isinstance(value, bool) or value is None:
        return str(value)
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def print_modes(data: dict[str, Any]) -> None:
    op = data["operating_point"]
    table = Table(title=f"Modes of the {data['model']} model of '{op['design']}' "
                        f"at {op['speed_m_s']:.4g} m/s")
    for col in ("#", "f [Hz]", "f_d [Hz]", "zeta"):
        table.add_column(col, justify="right")
    table.add_column("description")
    for m in data["modes"]:
        zeta = "-" if m["damping_ratio"] is None else f"{m['damping_ratio']:.4f}"
        fd = "-" if m["damped_frequency_hz"] is None else f"{m['damped_frequency_hz']:.4g}"
        table.add_row(str(m["number"]), f"{m['frequency_hz']:.4g}", fd, zeta, m["description"])
    out.print(table)
    for title, key, fmt in (("Mode shapes (largest component +1)", "shape", "{:+.3f}"),
                            ("Kinetic energy share per DOF", "energy", "{:.1%}")):
        grid = Table(title=title)
        grid.add_column("#", justify="right")
        for dof, unit in data["units"].items():
            grid.add_column(f"{dof} [{unit}]" if key == "shape" else dof, justify="right")
        for m in data["modes"]:
            grid.add_row(str(m["number"]), *(fmt.format(m[key][d]) for d in data["dofs"]))
        out.print(grid)
    for w in data["warnings"]:
        out.print(Text.assemble(("warning: ", "yellow"), w), highlight=False)


def print_equilibrium(data: dict[str, Any]) -> None:
    head = Table(title=f"Static equilibrium of '{data['design']['name']}'")
    head.add_column("quantity")
    head.add_column("value", justify="right")
    head.add_column("unit")
    rows = [
        ("mass", data["mass_kg"], "kg"), ("weight", data["weight_N"], "N"),
        ("heave (from the reference position)", data["heave_m"], "m"),
        ("pitch (+ nose down)", data["pitch_rad"], "rad"),
        ("roll (+ right side down)", data["roll_rad"], "rad"),
        ("force residual / weight", data["residual"]["force_over_weight"], ""),
        ("cushion force", data["cushion_force_N"], "N"),
        ("EDS force", data["eds_force_N"], "N"), ("EDS load share", data["eds_load_share"], ""),
        ("transition speed", data["transition_speed_m_s"], "m/s"),
        ("air mass flow", data["air_mass_flow_kg_s"], "kg/s"),
        ("air flow / Alpha 0.2 kg/s budget", data["air_flow_over_budget"], ""),
    ]
    for label, value, unit in rows:
        head.add_row(label, _fmt(value), unit)
    out.print(head)
    table = Table(title="Elements (positions from the CG)")
    for col in ("name", "kind", "x [m]", "y [m]", "gap [mm]", "force [N]", "k [N/m]",
                "c [N s/m]"):
        table.add_column(col, justify="left" if col in ("name", "kind") else "right")
    for e in data["elements"]:
        table.add_row(e["name"], e["kind"], f"{e['x_m']:.3f}", f"{e['y_m']:.3f}",
                      f"{e['gap_m'] * 1e3:.4f}", f"{e['force_N']:.1f}",
                      f"{e['stiffness_N_per_m']:.4g}", f"{e['damping_N_s_per_m']:.4g}")
    out.print(table)
    for w in data["warnings"]:
        out.print(Text.assemble(("warning: ", "yellow"), w), highlight=False)


def print_run(data: dict[str, Any]) -> None:
    e = data["maneuver"]
    kind = "nonlinear " if e.get("nonlinear") else ""
    table = Table(title=f"{e['name']} on the {kind}{e['model']} model of "
                        f"'{data['design']['name']}': "
                        f"mean {e['mean_accel_m_s2']:.4g} m/s^2 over {e['duration_s']:.4g} s, "
                        f"simulated to {e['t_end_s']:.4g} s")
    for col in ("signal", "peak", "dynamic peak", "settling [s]", "peak at [s]"):
        table.add_column(col, justify="left" if col == "signal" else "right")
    for key, peak in e["peak"].items():
        settle = e["settling_time_s"][key]
        dof = key.rsplit("_", 1)[0]
        table.add_row(key, f"{peak:.4g}", f"{e['dynamic_peak'][key]:.4g}",
                      "not settled" if settle is None else f"{settle:.3f}",
                      f"{e['peak_time_s'][dof]:.3f}")
    out.print(table)
    for label, value in (("min cushion gap", e["min_cushion_gap_m"]),
                         ("min magnet gap", e["min_magnet_gap_m"])):
        out.print(f"{label}: {'-' if value is None else f'{value * 1e3:.4f} mm'}",
                  highlight=False)
    for w in data["warnings"]:
        out.print(Text.assemble(("warning: ", "yellow"), w), highlight=False)


def _num(value: Any, fmt: str) -> str:
    return "-" if value is None else format(value, fmt)


def print_verification(data: dict[str, Any]) -> None:
    """The table, the checks, the time response and the provenance, as rich tables."""
    table = Table(title=f"Verification of the {data['model']} model of "
                        f"'{data['design']['name']}' (sha256 {data['design']['sha256'][:12]})")
    for col in ("#", "f ours [Hz]", "f MuJoCo [Hz]", "f symbolic [Hz]", "MuJoCo/ours-1",
                "symbolic/ours-1", "MAC MuJoCo", "MAC symbolic"):
        table.add_column(col, justify="right")
    table.add_column("mode")
    for r in data["modes"]:
        table.add_row(str(r["mode"]), f"{r['f_ours_hz']:.6g}", f"{r['f_mujoco_hz']:.6g}",
                      f"{r['f_symbolic_hz']:.6g}", _num(r["rel_error_mujoco"], ".2e"),
                      _num(r["rel_error_symbolic"], ".2e"), f"{r['mac_mujoco']:.6f}",
                      f"{r['mac_symbolic']:.6f}", r["description"])
    out.print(table)
    checks = Table(title="Targets (issue 5)")
    for col in ("check", "value", "limit", "result"):
        checks.add_column(col, justify="left" if col == "check" else "right")
    for c in data["checks"]:
        checks.add_row(c["name"], _num(c["value"], ".3g"), f"{c['limit']:g}",
                       "pass" if c["passed"] else "FAIL")
    out.print(checks)
    tr = data.get("time_response")
    if tr:
        grid = Table(title=f"Constant-acceleration maneuver: MuJoCo against {tr['reference']}")
        for col in ("DOF", "peak", "max difference", "difference / peak"):
            grid.add_column(col, justify="right")
        for label, row in tr["per_dof"].items():
            if row.get("quiet"):
                grid.add_row(label, f"{row['peak']:.3g}", f"MuJoCo peak {row['mujoco_peak']:.2g}",
                             "quiet by symmetry")
            else:
                grid.add_row(label, f"{row['peak']:.4g}", f"{row['max_difference']:.3g}",
                             f"{row['rel']:.2e}")
        out.print(grid)
    static = data["mujoco_static"]
    shift = ", ".join(f"{k} {v:+.3g}" for k, v in static["shift"].items())
    out.print(f"MuJoCo's balance minus podsim's trim [m, rad]: {shift}", highlight=False,
              markup=False)
    versions = ", ".join(f"{k} {v}" for k, v in data["versions"].items())
    out.print(f"versions: {versions}", highlight=False, markup=False)
