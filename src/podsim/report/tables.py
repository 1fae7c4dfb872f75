"""The tables both reports share: a study ``summary`` turned into rows of formatted cells.

Units at the edge happen here: displacements in mm, angles in mrad, gaps in mm; the summary
itself stays SI. A :class:`Table` holds plain text cells; the HTML renderer escapes them, the
Markdown renderer escapes its pipe characters. Missing sections give ``None`` or empty lists,
so a summary from an older study (no maneuvers, no claims) still renders.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

#: The seven 7-DOF output keys of a maneuver's measures (issue 4), in display order.
DOF_KEYS = ("body_surge_m", "body_heave_m", "body_pitch_rad", "front_surge_m",
            "front_heave_m", "rear_surge_m", "rear_heave_m")

#: Unit suffixes of summary keys, longest first (so ``_m_s`` wins over ``_s``).
_SUFFIX_UNITS = (("_N_s_per_m", "N s/m"), ("_N_per_m", "N/m"), ("_kg_m2", "kg m²"),
                 ("_kg_s", "kg/s"), ("_m_s3", "m/s³"), ("_m_s2", "m/s²"), ("_m_s", "m/s"),
                 ("_N_m", "N m"),
                 ("_Pa", "Pa"), ("_kg", "kg"), ("_Hz", "Hz"), ("_rad", "rad"), ("_W", "W"),
                 ("_N", "N"), ("_m", "m"), ("_s", "s"))
#: SI unit -> (factor, display unit) for small motions.
_DISPLAY = {"m": (1e3, "mm"), "rad": (1e3, "mrad"), "s": (1.0, "s")}
_SKIP_SIZING = {"podsim_version", "design", "warnings"}


@dataclass(frozen=True)
class Table:
    """Headers and rows of text cells; ``numeric`` flags the columns to right-align."""

    headers: list[str]
    rows: list[list[str]]
    numeric: list[bool] = field(default_factory=list)
    caption: str = ""


def fmt(value: Any, spec: str = ".4g", scale: float = 1.0) -> str:
    """A cell: numbers formatted with ``spec`` after multiplying by ``scale``; None -> '–'."""
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int | float):
        v = float(value) * scale
        if not math.isfinite(v):
            return "–"
        if isinstance(value, int) and scale == 1.0:
            return str(value)
        return format(v, spec)
    return str(value)


def split_unit(key: str) -> tuple[str, str]:
    """``'transition_speed_m_s'`` -> (``'transition speed'``, ``'m/s'``); dotted parts (a pad
    or module name) go to the label in brackets."""
    head, _, tail = key.partition(".")
    unit = ""
    for suffix, name in _SUFFIX_UNITS:
        if head.endswith(suffix):
            head, unit = head[: -len(suffix)], name
            break
    label = head.replace("_", " ")
    return (f"{label} ({tail})" if tail else label), unit


def dof_heading(key: str) -> tuple[str, float, str]:
    """``'body_pitch_rad'`` -> (``'body pitch'``, 1e3, ``'mrad'``): label, factor, unit."""
    label, unit = split_unit(key)
    factor, shown = _DISPLAY.get(unit, (1.0, unit))
    return label, factor, shown


def sizing_table(summary: Mapping[str, Any], rows: Sequence[Any] | None = None) -> Table:
    """The sizing report: from its labelled rows when given (objects with ``label``, ``value``,
    ``unit``), else from ``summary["sizing"]`` with the unit read from each key's suffix."""
    out: list[list[str]] = []
    if rows is not None:
        out = [[str(r.label).strip(), fmt(r.value, ".6g"), str(r.unit)] for r in rows]
    else:
        for key, value in _flat(summary.get("sizing", {})):
            label, unit = split_unit(key)
            out.append([label, fmt(value, ".6g"), unit])
    return Table(["quantity", "value", "unit"], out, [False, True, False])


def _flat(data: Mapping[str, Any], prefix: str = "") -> Iterable[tuple[str, Any]]:
    for key, value in data.items():
        if not prefix and key in _SKIP_SIZING:
            continue
        if isinstance(value, Mapping):
            yield from _flat(value, f"{prefix}{key}.")
        elif not isinstance(value, list | tuple):
            yield f"{prefix}{key}", value


def equilibrium_overview(summary: Mapping[str, Any]) -> Table:
    """Trim and load split at the static equilibrium."""
    e = summary["equilibrium"]
    res = e.get("residual", {})
    rows = [
        ["heave", fmt(e.get("heave_m"), ".5g", 1e3), "mm (+ up)"],
        ["pitch", fmt(e.get("pitch_rad"), ".5g", 1e3), "mrad (+ nose down)"],
        ["roll", fmt(e.get("roll_rad"), ".5g", 1e3), "mrad (+ right side down)"],
        ["force residual / weight", fmt(res.get("force_over_weight"), ".2e"), ""],
        ["cushion force", fmt(e.get("cushion_force_N"), ".6g"), "N"],
        ["EDS force", fmt(e.get("eds_force_N"), ".6g"), "N"],
        ["EDS load share", fmt(e.get("eds_load_share"), ".4g"), ""],
        ["air mass flow", fmt(e.get("air_mass_flow_kg_s"), ".4g"), "kg/s"],
        ["transition speed", fmt(e.get("transition_speed_m_s"), ".4g"), "m/s"],
    ]
    return Table(["quantity", "value", "unit"], rows, [False, True, False])


def element_table(summary: Mapping[str, Any]) -> Table:
    """Every cushion and magnet array at the equilibrium."""
    rows = [[el["name"], el["kind"], fmt(el["x_m"], ".3f"), fmt(el["y_m"], ".3f"),
             fmt(el["gap_m"], ".4f", 1e3), fmt(el["force_N"], ".1f"),
             fmt(el["stiffness_N_per_m"], ".4g"), fmt(el["damping_N_s_per_m"], ".4g")]
            for el in summary["equilibrium"]["elements"]]
    return Table(["element", "kind", "x [m]", "y [m]", "gap [mm]", "force [N]", "k [N/m]",
                  "c [N s/m]"], rows, [False, False] + [True] * 6)


def stiffness_rows(model: Any) -> list[dict[str, Any]]:
    """Per element kind of a linear model: count, summed and extreme k [N/m], summed c [N s/m].

    For the study to put in ``summary["stiffness"]`` (e.g. from the 7-DOF view, which holds
    every kind: cushion, eds, link-vertical, link-longitudinal, drive).
    """
    kinds: dict[str, list[Any]] = {}
    for el in model.elements:
        kinds.setdefault(el.kind, []).append(el)
    return [{"kind": kind, "count": len(els),
             "stiffness_N_per_m": float(sum(e.stiffness for e in els)),
             "stiffness_min_N_per_m": float(min(e.stiffness for e in els)),
             "stiffness_max_N_per_m": float(max(e.stiffness for e in els)),
             "damping_N_s_per_m": float(sum(e.damping for e in els))}
            for kind, els in kinds.items()]


def _shape(value: float) -> str:
    """A mode-shape component to 3 decimals; a value that rounds to zero prints as +0.000."""
    text = f"{value:+.3f}"
    return "+0.000" if text == "-0.000" else text


def stiffness_table(summary: Mapping[str, Any]) -> Table:
    """``summary["stiffness"]`` (see :func:`stiffness_rows`) or, without it, the same figures
    from the equilibrium's cushions and arrays."""
    given = summary.get("stiffness")
    if given is None:
        by_kind: dict[str, list[Mapping[str, Any]]] = {}
        for el in summary["equilibrium"]["elements"]:
            by_kind.setdefault(el["kind"], []).append(el)
        given = [{"kind": kind, "count": len(els),
                  "stiffness_N_per_m": sum(e["stiffness_N_per_m"] for e in els),
                  "stiffness_min_N_per_m": min(e["stiffness_N_per_m"] for e in els),
                  "stiffness_max_N_per_m": max(e["stiffness_N_per_m"] for e in els),
                  "damping_N_s_per_m": sum(e["damping_N_s_per_m"] for e in els)}
                 for kind, els in by_kind.items()]
    rows = [[str(r["kind"]), fmt(r.get("count")), fmt(r.get("stiffness_N_per_m")),
             fmt(r.get("stiffness_min_N_per_m")), fmt(r.get("stiffness_max_N_per_m")),
             fmt(r.get("damping_N_s_per_m"))] for r in given]
    return Table(["kind", "count", "k total [N/m]", "k min [N/m]", "k max [N/m]",
                  "c total [N s/m]"], rows, [False] + [True] * 5)


def modes_tables(summary: Mapping[str, Any]) -> dict[str, Table]:
    """One table per view of ``summary["modal_analysis"]``: f, ζ, shape per DOF, description."""
    out = {}
    for view, data in summary.get("modal_analysis", {}).items():
        dofs = list(data["dofs"])
        rows = []
        for m in data["modes"]:
            zeta = "–" if m["damping_ratio"] is None else f"{m['damping_ratio']:.4f}"
            rows.append([str(m["number"]), f"{m['frequency_hz']:.4g}", zeta,
                         *(_shape(m["shape"][d]) for d in dofs), str(m["description"])])
        out[view] = Table(["#", "f [Hz]", "zeta", *dofs, "description"], rows,
                          [True] * (len(dofs) + 3) + [False])
    return out


#: Optional columns of the maneuver overview: (entry key, heading, format, scale).
_OVERVIEW_EXTRA = (("peak_accel_m_s2", "peak a [m/s²]", ".4g", 1.0),
                   ("touchdown", "touchdown", "", 1.0),
                   ("touchdown_free_mean_accel_m_s2", "touchdown-free mean a [m/s²]", ".3g", 1.0),
                   ("limiting_element", "limiting gap", "", 1.0))


def maneuver_tables(summary: Mapping[str, Any]) -> list[Table]:
    """The maneuver measures: an overview (profile, mean, duration, minimum gaps and, where the
    entries have them, peak acceleration and touchdown) and one table each for peak |q|,
    dynamic peak and settling time, rows maneuvers, columns the seven DOFs."""
    runs = summary.get("maneuvers") or []
    if not runs:
        return []
    extra = [c for c in _OVERVIEW_EXTRA if any(c[0] in r for r in runs)]
    overview = Table(
        ["maneuver", "direction", "profile", "mean a [m/s²]", "duration [s]",
         "min cushion gap [mm]", "min magnet gap [mm]", *(c[1] for c in extra)],
        [[str(r["name"]), str(r["direction"]), str(r["profile"]),
          fmt(r.get("mean_accel_m_s2"), ".4g"), fmt(r.get("duration_s"), ".4g"),
          fmt(r.get("min_cushion_gap_m"), ".4f", 1e3), fmt(r.get("min_magnet_gap_m"), ".3f", 1e3),
          *(fmt(r.get(k), f or ".4g", sc) for k, _, f, sc in extra)]
         for r in runs],
        [False, False, False, True, True, True, True, *(bool(c[2]) for c in extra)],
        "maneuvers and touchdown margins (a negative gap is a touchdown the linear model "
        "does not stop)")
    out = [overview]
    for measure, what in (("peak", "peak |q| (from the static equilibrium)"),
                          ("dynamic_peak", "dynamic peak (q minus its quasi-static part)"),
                          ("settling_time_s", "settling time: after it the dynamic part stays "
                                              "within 5 % of its peak")):
        settling = measure == "settling_time_s"
        headers = ["maneuver"]
        for k in DOF_KEYS:
            label, _, unit = dof_heading(k)
            headers.append(f"{label} [{'s' if settling else unit}]")
        rows = []
        for r in runs:
            values = r.get(measure) or {}
            cells = [str(r["name"])]
            for k in DOF_KEYS:
                if settling:
                    value = values.get(k)
                    cells.append("not settled" if value is None and k in values
                                 else fmt(value, ".3g"))
                else:
                    cells.append(fmt(values.get(k), ".4g", dof_heading(k)[1]))
            rows.append(cells)
        out.append(Table(headers, rows, [False] + [True] * len(DOF_KEYS), what))
    return out


def nonlinear_table(summary: Mapping[str, Any]) -> Table | None:
    """Each maneuver's touchdown margin in the linear model against the nonlinear one (gap
    force laws kept: ``maneuvers[i]["nonlinear_check"]``); None when the study has none."""
    runs = [r for r in summary.get("maneuvers") or [] if r.get("nonlinear_check")]
    if not runs:
        return None
    rows = []
    for r in runs:
        c = r["nonlinear_check"]
        rows.append([str(r["name"]), fmt(r.get("min_cushion_gap_m"), ".4f", 1e3),
                     fmt(c.get("min_cushion_gap_m"), ".4f", 1e3),
                     fmt(c.get("touchdown")), fmt(c.get("touchdown_time_s"), ".3f"),
                     str(c.get("touchdown_element") or "–")])
    return Table(["maneuver", "linear: min cushion gap [mm]", "nonlinear: min cushion gap [mm]",
                  "nonlinear: touchdown", "at [s]", "element"], rows,
                 [False, True, True, False, True, False],
                 "linear against nonlinear cushion law (the plenum cushion softens as its gap "
                 "closes, so the linear model is optimistic; the nonlinear run stops at a 1 um "
                 "gap)")


def verification_tables(summary: Mapping[str, Any]) -> list[Table]:
    """The paper's Table 2 check per view (``summary["verification"]["views"]``, each as
    :meth:`podsim.verify.compare.Verification.to_dict`): per mode our frequency, MuJoCo's and
    the symbolic model's, their relative errors and MACs; then the targets. Empty when the
    study has no verification."""
    views = (summary.get("verification") or {}).get("views") or {}
    out = []
    for view, data in views.items():
        rows = [[str(m["mode"]), fmt(m["f_ours_hz"], ".6g"), fmt(m["f_mujoco_hz"], ".6g"),
                 fmt(m["f_symbolic_hz"], ".6g"), fmt(m["rel_error_mujoco"], ".2e"),
                 fmt(m["rel_error_symbolic"], ".2e"), fmt(m["mac_mujoco"], ".6f"),
                 fmt(m["mac_symbolic"], ".6f"), str(m["description"])]
                for m in data["modes"]]
        out.append(Table(["#", "f ours [Hz]", "f MuJoCo [Hz]", "f symbolic [Hz]",
                          "MuJoCo / ours − 1", "symbolic / ours − 1", "MAC MuJoCo",
                          "MAC symbolic", "mode"], rows, [True] * 8 + [False],
                         f"{view}: our matrices against MuJoCo and the Kane-method model"))
        checks = [[str(c["name"]), fmt(c["value"], ".3g"), fmt(c["limit"], "g"),
                   "pass" if c["passed"] else "FAIL"] for c in data["checks"]]
        out.append(Table(["target", "measured", "limit", "result"], checks,
                         [False, True, True, False], f"{view}: issue 5's targets"))
    return out


def settings_table(summary: Mapping[str, Any]) -> Table | None:
    """``summary["maneuver_settings"]`` (model, mean, duration, end time, jerk limit, solver),
    units read off the keys; None when absent."""
    settings = summary.get("maneuver_settings")
    if not settings:
        return None
    rows = []
    for k, value in _flat(settings):
        label, unit = split_unit(k)
        rows.append([label, fmt(value, ".6g"), unit])
    return Table(["setting", "value", "unit"], rows, [False, True, False],
                 "settings of every maneuver run")


def claims_table(summary: Mapping[str, Any]) -> Table | None:
    """The paper's claims as judged by the study: ``summary["claims"]``, a list of
    {``claim``, ``holds`` (True/False/None), ``evidence``}; None when absent."""
    claims = summary.get("claims")
    if not claims:
        return None
    rows = [[str(c.get("claim", "")), verdict(c.get("holds")), str(c.get("evidence", ""))]
            for c in claims]
    return Table(["claim", "verdict", "evidence"], rows, [False, False, False])


def verdict(holds: Any) -> str:
    """'holds', 'does not hold' or 'not judged' for True, False, None."""
    if holds is None:
        return "not judged"
    return "holds" if holds else "does not hold"


def warnings(summary: Mapping[str, Any]) -> list[str]:
    """Every warning of the study, in order and without repeats."""
    found: list[str] = list(summary.get("warnings", []))
    found += list(summary.get("maneuver_warnings", []))
    for key in ("sizing", "equilibrium"):
        found += list(summary.get(key, {}).get("warnings", []))
    for data in summary.get("modal_analysis", {}).values():
        found += list(data.get("warnings", []))
    return list(dict.fromkeys(found))
