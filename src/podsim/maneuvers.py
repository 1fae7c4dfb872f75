"""Maneuver profiles a(t), importable as ``podsim.maneuvers`` (MODEL.md §9).

The same objects as :mod:`podsim.analysis.maneuvers`: ``cruise``, ``constant``, ``linear``,
``scurve``, ``table`` (a CSV file), ``standard`` (by name) and the :class:`Profile` they build;
:data:`DEFAULT` is the default maneuver (0.5 g mean over 10 s, simulated to 15 s).

Examples
--------
>>> from podsim import maneuvers
>>> brake = maneuvers.linear(4.903325, 10.0, braking=True)
>>> brake.name, round(brake.peak, 5)
('braking-linear', -9.80665)
"""

from podsim.analysis.maneuvers import (
    DEFAULT,
    DEFAULT_JERK,
    KINDS,
    STANDARD,
    ManeuverDefaults,
    Profile,
    constant,
    cruise,
    linear,
    scurve,
    standard,
    table,
)

__all__ = ["DEFAULT", "DEFAULT_JERK", "KINDS", "STANDARD", "ManeuverDefaults", "Profile",
           "constant", "cruise", "linear", "scurve", "standard", "table"]
