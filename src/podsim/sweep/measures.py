"""What a sweep can measure at each point, grouped by the computation that gives it.

A measure named after a criterion of ``podsim check`` (``cushion_gap``, ``load_reserve``, ...)
is that criterion's value measured as the check measures it: the worst over its subjects
(cushions, maneuvers), in the criterion's SI unit. The groups, cheapest first:

- ``trim``: the static equilibrium with the nonlinear force laws (always computed): the trim
  criteria and the sizing figures (air flow, magnet mass, EDS share);
- ``modes``: the 7-DOF view's modes at cruise, with the cushions' pressure states;
- ``maneuver``: the gap and comfort criteria under the spec's maneuver (or the check's eight),
  on the nonlinear model as the check runs it, or on the exact linear 7-DOF view;
- ``damping``: the smallest modal damping ratio from lift-off to cruise (the check's sweep
  over speed: a few seconds per design);
- ``guideway``: the cruise over a rough guideway realised with the point's seed;
- ``verdict``: the constraints judged: each one's relative margin, the smallest, and whether
  the point is feasible (every constraint passes).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from podsim.core.errors import ArgumentError, Problem

#: The number of modes the ``modes`` group keeps (the lowest non-rigid ones).
MODES = 6


@dataclass(frozen=True)
class Measure:
    """One measure: its group, SI unit, description, and extra dimension (if any)."""

    name: str
    group: str
    unit: str
    description: str
    dims: tuple[str, ...] = ()


def _m(name: str, group: str, unit: str, text: str, dims: tuple[str, ...] = ()) -> Measure:
    return Measure(name, group, unit, text, dims)


#: Every measure by name, in the order they are stored.
MEASURES: dict[str, Measure] = {m.name: m for m in [
    _m("load_reserve", "trim", "1", "smallest cushion load reserve (largest lift / load)"),
    _m("stiffness_ratio", "trim", "1", "smallest cushion k h / F at the trim"),
    _m("pressure_ratio_high", "trim", "1", "largest cushion pressure ratio"),
    _m("pressure_ratio_low", "trim", "1", "smallest cushion pressure ratio"),
    _m("compressor_power", "trim", "W", "isentropic compressor power of the cushion air"),
    _m("drag_power", "trim", "W", "magnetic drag power at cruise"),
    _m("tube_clearance", "trim", "m", "tube clearance at the body's corners"),
    _m("air_flow", "trim", "kg/s", "cushion air mass flow at the trim"),
    _m("magnet_mass", "trim", "kg", "mass of the magnets of every array (magnets only)"),
    _m("eds_share", "trim", "1", "share of the weight the arrays carry at the trim"),
    _m("trim_cushion_gap", "trim", "m", "smallest cushion gap at the trim"),
    _m("trim_magnet_gap", "trim", "m", "smallest magnetic gap at the trim"),
    _m("frequency", "modes", "Hz", "natural frequencies of the 7-DOF view's lowest non-rigid "
       "modes at cruise", ("mode",)),
    _m("damping_ratio", "modes", "1", "damping ratios of those modes", ("mode",)),
    _m("cruise_damping", "modes", "1", "smallest damping ratio at cruise, the pressure "
       "states' own modes included"),
    _m("cushion_gap", "maneuver", "1", "smallest cushion gap / its trim gap over the "
       "maneuvers"),
    _m("magnet_gap", "maneuver", "1", "smallest magnet gap / its trim gap over the "
       "maneuvers"),
    _m("min_cushion_gap", "maneuver", "m", "smallest cushion gap over the maneuvers"),
    _m("min_magnet_gap", "maneuver", "m", "smallest magnet gap over the maneuvers"),
    _m("comfort_vertical", "maneuver", "m/s^2", "worst cabin point's vertical a_w (ISO 2631-1 "
       "Wk) over the maneuvers"),
    _m("comfort_total", "maneuver", "m/s^2", "worst cabin point's total value a_v over the "
       "maneuvers"),
    _m("comfort_nmv", "maneuver", "1", "worst cabin point's EN 12299 N_MV over the "
       "maneuvers"),
    _m("touchdown", "maneuver", "1", "1 when a gap closed in a maneuver, else 0"),
    _m("peak_heave", "maneuver", "m", "largest body heave from the trim over the maneuvers"),
    _m("peak_pitch", "maneuver", "rad", "largest body pitch from the trim over the "
       "maneuvers"),
    _m("peak_heave_accel", "maneuver", "m/s^2", "largest body heave acceleration over the "
       "maneuvers"),
    _m("peak_pitch_accel", "maneuver", "rad/s^2", "largest body pitch acceleration over the "
       "maneuvers"),
    _m("peak_eds_force", "maneuver", "N", "largest change of an array's EDS force from the "
       "trim over the maneuvers"),
    _m("modal_damping", "damping", "1", "smallest modal damping ratio from lift-off to "
       "cruise"),
    _m("liftoff_speed", "damping", "m/s", "lowest speed at which the pod levitates"),
    _m("guideway_gap", "guideway", "1", "smallest cushion gap / trim gap at cruise over the "
       "rough guideway"),
    _m("guideway_comfort", "guideway", "m/s^2", "worst cabin point's vertical a_w at cruise "
       "over the rough guideway"),
    _m("feasible", "verdict", "1", "1 when every constraint passes, else 0"),
    _m("margin", "verdict", "1", "smallest relative margin over the constraints (negative: "
       "one fails)"),
]}
#: The groups in the order they run.
GROUPS = ("trim", "modes", "maneuver", "damping", "guideway", "verdict")
#: The constraint every check criterion names, and 'check': every required criterion.
CHECK = "check"


def margin_name(criterion: str) -> str:
    """The stored name of a constraint's relative margin."""
    return f"margin_{criterion}"


def constraint_names(constraints: Sequence[str], criteria: Mapping[str, object] | None = None
                     ) -> list[str]:
    """The criteria the constraints name ('check': every criterion that is on and required
    under ``criteria``' overrides of the shipped file)."""
    if CHECK not in constraints:
        return list(constraints)
    from podsim.fitness.criteria import load_criteria

    crit = load_criteria(dict(criteria or {}))
    named = [n for n, c in crit.items() if c.on and not c.advisory]
    return list(dict.fromkeys([*named, *(c for c in constraints if c != CHECK)]))


def groups_for(measures: Sequence[str], constraints: Sequence[str],
               objectives: Sequence[str]) -> list[str]:
    """The groups a spec needs, in run order (``trim`` always)."""
    wanted = {"trim"}
    for name in [*measures, *constraints, *objectives]:
        if name in GROUPS:
            wanted.add(name)
        elif name in MEASURES:
            wanted.add(MEASURES[name].group)
        elif name.startswith("margin_"):
            wanted.add("verdict")
    for name in constraints:
        if name in MEASURES:
            wanted.add(MEASURES[name].group)
    if constraints:
        wanted.add("verdict")
    return [g for g in GROUPS if g in wanted]


def stored(measures: Sequence[str], constraints: Sequence[str],
           objectives: Sequence[str]) -> list[Measure]:
    """The measures a spec stores: every measure of each group it needs (a group costs the
    same whichever of its measures are asked for), and a margin per constraint."""
    groups = groups_for(measures, constraints, objectives)
    out = [m for m in MEASURES.values() if m.group in groups]
    for c in constraints:
        out.append(Measure(margin_name(c), "verdict", "1",
                           f"relative margin of the constraint {c} (negative: it fails)"))
    return out


def check_names(measures: Sequence[str], constraints: Sequence[str],
                objectives: Sequence[str], criteria: Mapping[str, object]) -> None:
    """Refuse unknown measures, constraints that are not criteria, and objectives that are
    not stored.

    Raises
    ------
    ArgumentError
        Naming the entry, the value and what it may be.
    """
    from podsim.fitness.criteria import SPECS, load_criteria

    for name in measures:
        if name not in MEASURES and name not in GROUPS:
            raise ArgumentError(Problem("measures", name, "is not a measure or group; groups: "
                                        + ", ".join(GROUPS) + "; measures: "
                                        + ", ".join(MEASURES)))
    for name in constraints:
        if name != CHECK and name not in SPECS:
            raise ArgumentError(Problem("constraints", name, "is not a criterion of podsim "
                                        "check; criteria: " + ", ".join([CHECK, *SPECS])))
    try:
        load_criteria(dict(criteria))
    except ArgumentError as exc:
        raise ArgumentError(Problem("criteria", dict(criteria), str(exc))) from None
    names = constraint_names(constraints, criteria)
    known = {m.name for m in stored(measures, names, [])}
    for name in objectives:
        if name not in MEASURES and name not in known:
            raise ArgumentError(Problem("objective.measure", name, "is not a measure; "
                                        "measures: " + ", ".join(MEASURES)))


__all__ = ["CHECK", "GROUPS", "MEASURES", "MODES", "Measure", "check_names",
           "constraint_names", "groups_for", "margin_name", "stored"]
