"""Unit strings at the edges: parse "0.8 mm", "26 t", "11.2 kPa" into SI floats.

Only the design loader and the CLI call this module; the physics works in SI floats. A bare
number is taken to be in SI units already. pint is imported lazily so that ``import podsim``
stays cheap.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

#: Quantity kinds used in design files -> (pint dimensionality string, example, SI unit).
DIMENSIONS: dict[str, tuple[str, str, str]] = {
    "length": ("[length]", "0.8 mm", "m"),
    "area": ("[length]**2", "50 mm^2", "m^2"),
    "mass": ("[mass]", "26 t", "kg"),
    "time": ("[time]", "10 s", "s"),
    "pressure": ("[pressure]", "11.2 kPa", "Pa"),
    "temperature": ("[temperature]", "293.15 K", "K"),
    "speed": ("[length]/[time]", "1220 km/h", "m/s"),
    "acceleration": ("[length]/[time]**2", "4.9 m/s^2", "m/s^2"),
    "jerk": ("[length]/[time]**3", "2.5 m/s^3", "m/s^3"),
    "force": ("[force]", "12 kN", "N"),
    "stiffness": ("[force]/[length]", "5 MN/m", "N/m"),
    "damping": ("[force]*[time]/[length]", "20 kN*s/m", "N s/m"),
    "inertia": ("[mass]*[length]**2", "1.2e5 kg*m^2", "kg m^2"),
    "flux_density": ("[magnetic_flux_density]", "1.3 T", "T"),
    "resistance": ("[resistance]", "2 mohm", "ohm"),
    "inductance": ("[inductance]", "4 uH", "H"),
    "resistivity": ("[resistance]*[length]", "1.72e-8 ohm*m", "ohm m"),
    "mass_flow": ("[mass]/[time]", "0.2 kg/s", "kg/s"),
    "density": ("[mass]/[length]**3", "7500 kg/m^3", "kg/m^3"),
}


def _a(kind: str) -> str:
    return ("an " if kind[0] in "aeiou" else "a ") + kind


@lru_cache(maxsize=1)
def _registry() -> Any:
    import pint

    ureg: Any = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    # "g" is the gram in pint; acceleration in multiples of standard gravity is written "g0".
    ureg.define("g0 = 9.80665 * meter / second ** 2")
    return ureg


def parse_quantity(value: Any, kind: str) -> float:
    """Return ``value`` as an SI float of the given quantity kind.

    Parameters
    ----------
    value : float, int or str
        A number (taken as SI) or a string with units such as ``"0.8 mm"``.
    kind : str
        A key of :data:`DIMENSIONS`.

    Raises
    ------
    ValueError
        With a message that names the expected kind, an example and what was found.
    """
    _dim, example, si = DIMENSIONS[kind]
    if isinstance(value, bool):
        raise ValueError(f"expected {_a(kind)} (a number in {si} or a string like '{example}')")
    if isinstance(value, int | float):
        number = float(value)
    elif isinstance(value, str):
        number = _parse_string(value, kind)
    else:
        raise ValueError(
            f"expected {_a(kind)} (a number in {si} or a string like '{example}'), "
            f"got {type(value).__name__}"
        )
    if not math.isfinite(number):
        raise ValueError(f"must be a finite {kind}")
    return number


def _parse_string(text: str, kind: str) -> float:
    _dim, example, si = DIMENSIONS[kind]
    ureg = _registry()
    try:
        q = ureg.Quantity(text.strip())
    except Exception as exc:  # pint raises many unrelated types for bad strings
        raise ValueError(f"cannot read {text!r} as {_a(kind)} (like '{example}'): {exc}") from None
    try:
        if not hasattr(q, "dimensionality"):
            raise TypeError
        want = ureg.Quantity(1.0, si.replace(" ", "*")).dimensionality
        if q.dimensionality != want:
            got = "dimensionless" if q.dimensionless else str(q.dimensionality)
            raise ValueError(
                f"{text!r} is not {_a(kind)}: it has dimension {got}, expected {want} "
                f"(like '{example}')"
            )
        return float(q.to(si.replace(" ", "*")).magnitude)
    except ValueError:
        raise
    except Exception as exc:
        raise ValueError(f"cannot read {text!r} as {_a(kind)} (like '{example}'): {exc}") from None


def parse_acceleration(text: str) -> float:
    """Parse an acceleration such as ``"0.5g"`` (multiples of standard gravity) or ``"4.9 m/s^2"``.

    A trailing ``g`` after a number means standard gravity here (CLI convenience), not grams.
    """
    s = text.strip()
    if s.endswith("g") and not s.endswith("kg"):
        head = s[:-1].strip()
        try:
            return float(head) * 9.80665
        except ValueError:
            pass
    return parse_quantity(s, "acceleration")
