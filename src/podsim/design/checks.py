"""Cross-field rules of designs and intents, each reported as a :class:`Problem`.

Single-field rules (types, units, signs) are in the schemas; here: references between parts,
the body outline, overlaps, and whether the pod can levitate at all.
"""

from __future__ import annotations

import math
from collections import Counter
from typing import Any

import numpy as np

from podsim.constants import G0
from podsim.design.intent import Intent
from podsim.design.schema import Design, Envelope
from podsim.errors import Problem

_TOUCH_GAP = 1e-6  # [m] "any gap": lift is evaluated down to a 1 um clearance


def check(obj: Design | Intent) -> list[Problem]:
    if isinstance(obj, Design):
        problems = _design_refs(obj)
        if not problems:
            problems = _design_geometry(obj)
        if not problems:
            problems = _notes(obj) + _design_levitation(obj)
        return problems
    problems = _intent_geometry(obj) + _notes(obj)
    if not problems:
        problems = _intent_levitation(obj)
    return problems


def _duplicates(names: list[str], field: str) -> list[Problem]:
    counts = Counter(names)
    return [
        Problem(f"{field}[{i}].name", n, "names must be unique")
        for i, n in enumerate(names)
        if counts[n] > 1
    ]


def _design_refs(d: Design) -> list[Problem]:
    out = _duplicates([c.name for c in d.cushions], "cushions")
    out += _duplicates([m.name for m in d.modules], "modules")
    out += _duplicates([m.name for m in d.magnets], "magnets")
    modules = {m.name for m in d.modules}
    for i, c in enumerate(d.cushions):
        if c.pad not in d.pads:
            out.append(Problem(f"cushions[{i}].pad", c.pad, f"no such pad (have {sorted(d.pads)})"))
    for i, m in enumerate(d.magnets):
        if m.module not in modules:
            out.append(
                Problem(f"magnets[{i}].module", m.module,
                        f"no such module (have {sorted(modules)})")
            )
        if m.array not in d.arrays:
            out.append(
                Problem(f"magnets[{i}].array", m.array, f"no such array (have {sorted(d.arrays)})")
            )
    if d.magnets and d.track is None:
        out.append(Problem("track", None, "required when the design has magnets"))
    used = {m.module for m in d.magnets}
    for i, mod in enumerate(d.modules):
        if mod.name not in used:
            out.append(Problem(f"modules[{i}].name", mod.name, "module carries no magnet array"))
    return out


def _inside(env: Envelope, x: float, y: float, half_x: float, half_y: float) -> bool:
    eps = 1e-12 * (env.length + env.width)
    return abs(x) + half_x <= env.length / 2 + eps and abs(y) + half_y <= env.width / 2 + eps


def _cg_problems(env: Envelope, x: float, y: float, z: float, fields: tuple[str, str, str]
                 ) -> list[Problem]:
    out = []
    if abs(x) > env.length / 2:
        out.append(Problem(fields[0], x, f"CG must lie within the body length "
                                         f"(|x| <= {env.length / 2} m)"))
    if abs(y) > env.width / 2:
        out.append(Problem(fields[1], y, f"CG must lie within the body width "
                                         f"(|y| <= {env.width / 2} m)"))
    if not 0.0 < z < env.height:
        out.append(Problem(fields[2], z, f"CG height must lie within 0 and the envelope height "
                                         f"{env.height} m"))
    return out


def _circles(
    env: Envelope, xs: list[float], ys: list[float], radii: list[float], field: str
) -> list[Problem]:
    out = []
    for i, (x, y, r) in enumerate(zip(xs, ys, radii, strict=True)):
        if not _inside(env, x, y, r, r):
            out.append(
                Problem(
                    f"{field}[{i}]",
                    {"x": x, "y": y, "radius": r},
                    f"cushion extends beyond the body outline ({env.length} m x {env.width} m)",
                )
            )
    for i in range(len(xs)):
        for j in range(i + 1, len(xs)):
            dist = math.hypot(xs[i] - xs[j], ys[i] - ys[j])
            if dist < radii[i] + radii[j] - 1e-12:
                out.append(
                    Problem(
                        f"{field}[{j}]",
                        {"x": xs[j], "y": ys[j]},
                        f"overlaps {field}[{i}] (centres {dist:.4g} m apart, radii sum "
                        f"{radii[i] + radii[j]:.4g} m)",
                    )
                )
    return out


def _design_geometry(d: Design) -> list[Problem]:
    env = d.body.envelope
    out = _cg_problems(env, d.body.cg.x, d.body.cg.y, d.body.cg.z,
                       ("body.cg.x", "body.cg.y", "body.cg.z"))
    radii = [d.pads[c.pad].footprint_radius for c in d.cushions]
    out += _circles(env, [c.x for c in d.cushions], [c.y for c in d.cushions], radii, "cushions")
    modules = {m.name: m for m in d.modules}
    for i, m in enumerate(d.magnets):
        x = modules[m.module].x
        half_w = d.arrays[m.array].width / 2
        if not _inside(env, x, m.y, m.length / 2, half_w):
            out.append(
                Problem(f"magnets[{i}]", {"x": x, "y": m.y, "length": m.length},
                        "magnet array extends beyond the body outline")
            )
    for i, a in enumerate(d.magnets):
        for j in range(i):
            b = d.magnets[j]
            if a.module == b.module and abs(a.y - b.y) < (
                    d.arrays[a.array].width + d.arrays[b.array].width) / 2:
                out.append(Problem(f"magnets[{i}].y", a.y, f"overlaps magnets[{j}] of the same "
                                                           "module"))
    for i, mod in enumerate(d.modules):
        if not 0.0 <= mod.z <= env.height:
            out.append(Problem(f"modules[{i}].z", mod.z, "link attachment must lie within the "
                                                       "envelope height"))
    return out


def _intent_geometry(it: Intent) -> list[Problem]:
    env = it.vehicle.envelope
    out = _cg_problems(env, it.vehicle.cg_x, it.vehicle.cg_y, it.vehicle.cg_z,
                       ("vehicle.cg_x", "vehicle.cg_y", "vehicle.cg_z"))
    lay = it.cushions
    r = lay.pad.footprint_radius
    per_row = lay.count // lay.rows
    if per_row > 1 and lay.pitch < 2 * r:
        out.append(Problem("cushions.pitch", lay.pitch,
                           f"must be at least the cushion diameter {2 * r} m (cushions overlap)"))
    if lay.rows > 1 and lay.row_spacing < 2 * r:
        out.append(Problem("cushions.row_spacing", lay.row_spacing,
                           f"must be at least the cushion diameter {2 * r} m (cushions overlap)"))
    half_x = (per_row - 1) * lay.pitch / 2 + r
    half_y = (lay.rows - 1) * lay.row_spacing / 2 + r
    if half_x > env.length / 2:
        out.append(Problem("cushions.pitch", lay.pitch,
                           f"the cushion grid ({2 * half_x:.4g} m long) exceeds the body length "
                           f"{env.length} m"))
    if half_y > env.width / 2:
        out.append(Problem("cushions.row_spacing", lay.row_spacing,
                           f"the cushion grid ({2 * half_y:.4g} m wide) exceeds the body width "
                           f"{env.width} m"))
    mag = it.magnets
    if not 0.0 <= mag.attach_z <= env.height:
        out.append(Problem("magnets.attach_z", mag.attach_z,
                           f"link attachment must lie within 0 and the envelope height "
                           f"{env.height} m"))
    if mag.lateral_y < mag.array.width / 2:
        out.append(Problem("magnets.lateral_y", mag.lateral_y,
                           f"left and right arrays overlap: must be at least half the array "
                           f"width ({mag.array.width / 2} m)"))
    for field, x in (("magnets.front_x", mag.front_x), ("magnets.rear_x", mag.rear_x)):
        if not _inside(env, x, mag.lateral_y, 0.0, mag.array.width / 2):
            out.append(Problem(field, x, "magnet module lies outside the body outline"))
    return out


def _notes(obj: Design | Intent) -> list[Problem]:
    from podsim.design.io import to_dict

    data = to_dict(obj)
    out = []
    for key in obj.notes:
        if not _has_path(data, key):
            out.append(Problem(f"notes.{key}", obj.notes[key], "note refers to no field"))
    return out


def _has_path(data: Any, path: str) -> bool:
    node = data
    for token in path.replace("]", "").split("."):
        head, *indices = token.split("[")
        parts: list[Any] = ([head] if head else []) + [int(i) for i in indices if i.isdigit()]
        for part in parts:
            if isinstance(part, int):
                if not isinstance(node, list) or part >= len(node):
                    return False
            elif not isinstance(node, dict) or part not in node:
                return False
            node = node[part]
    return True


def _pad_models(d: Design) -> tuple[dict[str, Any], list[Problem]]:
    """Each pad's force law, or the rule its parameters break."""
    from podsim.design.build import pad_model

    models, out = {}, []
    for name, pad in d.pads.items():
        if pad.supply_pressure <= d.tube.pressure:
            out.append(Problem(f"pads.{name}.supply_pressure", pad.supply_pressure,
                               f"must exceed the tube pressure {d.tube.pressure} Pa"))
            continue
        try:
            with np.errstate(all="ignore"):
                models[name] = pad_model(pad, d.tube)
        except (ValueError, ArithmeticError) as exc:
            if pad.type == "map":
                field, value = ((f"pads.{name}.table", pad.table) if pad.table is not None
                                else (f"pads.{name}.points", "<table>"))
            else:
                field, value = f"pads.{name}", pad.type
            out.append(Problem(field, value, str(exc)))
    return models, out


def _smallest_gap(model: Any, default: float) -> float:
    from podsim.forces.cushion_map import CushionMap

    return float(model.h_range[0]) if isinstance(model, CushionMap) else default


def _design_levitation(d: Design) -> list[Problem]:
    """Can the pod carry its weight at all? The rigid pod is lowered until a cushion reaches
    the smallest gap its model covers (``GAP_RANGE[0]``, or a fitted map's smallest tabulated
    gap: a fit says nothing below its table); the total lift there (cushions at their gaps,
    arrays on their loaded links) is the largest heave alone can give, since every lift falls
    with the gap. Less than the weight: no equilibrium exists."""
    from podsim.elements import elements
    from podsim.equilibrium import array_static
    from podsim.errors import SolverError
    from podsim.forces import inductrack
    from podsim.forces.cushion import GAP_RANGE

    _, out = _pad_models(d)
    if out:
        return out
    try:
        with np.errstate(all="ignore"):
            parts = elements(d)
            z = max(_smallest_gap(c.model, GAP_RANGE[0]) - c.ref_gap for c in parts.cushions)
            lowest = min(c.ref_gap + z for c in parts.cushions)
            lift = 0.0
            for c in parts.cushions:
                lift += float(c.model.evaluate(c.supply_pressure, c.ref_gap + z,
                                               parts.ambient).lift)
            for m in parts.magnets:
                try:
                    lift += float(array_static(m, z, parts.speed)[1].lift)
                except SolverError:  # the array would touch first: bound by its largest lift
                    lift += float(inductrack.lift(m.array, m.circuit, m.length, _TOUCH_GAP,
                                                  parts.speed))
    except (ValueError, ArithmeticError) as exc:
        return [Problem("pads", "<design>", f"force laws cannot be evaluated: {exc}")]
    weight = d.total_mass * G0
    if not math.isfinite(lift) or lift <= weight:
        return [Problem("pads", {k: p.supply_pressure for k, p in d.pads.items()},
                        f"the design cannot levitate at any gap: lowered until a cushion gap is "
                        f"{lowest:g} m it lifts {lift:.6g} N, less than its weight "
                        f"{weight:.6g} N (raise the supply pressure or the speed)")]
    return []


def _intent_levitation(it: Intent) -> list[Problem]:
    from podsim.design.build import ambient, pad_model

    lay = it.cushions
    if lay.max_supply_pressure <= it.tube.pressure:
        return [Problem("cushions.max_supply_pressure", lay.max_supply_pressure,
                        f"must exceed the tube pressure {it.tube.pressure} Pa")]
    try:
        with np.errstate(all="ignore"):
            per = float(pad_model(lay.pad, it.tube).max_lift(lay.max_supply_pressure,
                                                             ambient(it.tube)))
    except (ValueError, ArithmeticError) as exc:
        return [Problem("cushions.pad", lay.pad.type, f"force law cannot be evaluated: {exc}")]
    need = it.vehicle.mass * G0 * (1.0 - it.magnets.eds_share)
    if not math.isfinite(per) or per * lay.count <= need:
        return [Problem("cushions.max_supply_pressure", lay.max_supply_pressure,
                        f"the cushions cannot carry their share at any gap: {lay.count} x "
                        f"{per:.6g} N < {need:.6g} N")]
    return []
