"""The sweep specification: what varies, how it is sampled, what is measured and judged.

A spec is a TOML file or the same mapping in Python (:func:`sweep_spec`)::

    design = "industrial-pod"            # a preset, or a design or intent file (relative to
                                         # the spec file)
    measures = ["trim", "modes", "maneuver"]
    constraints = ["load_reserve", "stiffness_ratio", "cushion_gap"]

    [sample]
    method = "lhs"                       # factorial | list | lhs | sobol | random | saltelli
    points = 2000
    seed = 1

    [[parameter]]
    path = "cushions.pad.inlet_diameter" # any field of the design or intent by its path
    low = "40 mm"
    high = "60 mm"

    [[parameter]]
    path = "maneuver.mean_accel"         # maneuver.* and guideway.* fields too
    values = ["0.3 g", "0.5 g"]

    [maneuver]                           # the maneuver every point runs (default: the check's)
    profile = "scurve"
    braking = true

    [[objective]]
    measure = "compressor_power"
    sense = "min"

Values are SI numbers or strings with units, as in design files; a design field's unit comes
from the design's own schema (its low and high are applied to the base design and read back),
so a length given in kPa is refused. A parameter has ``low`` and ``high`` (a continuous range,
``scale = "log"`` to sample its logarithm, ``levels`` for a factorial), or ``values`` (an
explicit list: numbers, or choices such as profile names), or ``seeds = K`` (Monte Carlo
seeds 0..K-1 of the guideway's irregularity, crossed with every other point). Integer fields
(``cushions.count``) take whole values: a range samples the integers in it uniformly.

Everything here is checked when the spec is read; a bad entry raises
:class:`~podsim.core.errors.ArgumentError` naming it (``parameter[2].low``), its value and the
rule, before any point runs.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from podsim.core.errors import ArgumentError, DesignError, Problem
from podsim.core.units import DIMENSIONS, parse_acceleration, parse_quantity

if TYPE_CHECKING:
    from podsim.design.intent import Intent
    from podsim.design.schema import Design

#: Sampling methods: name -> what it does.
METHODS = {
    "factorial": "every combination of each parameter's values or levels",
    "list": "the rows of the parameters' equal-length value lists",
    "lhs": "Latin hypercube (scipy.stats.qmc), 'points' points",
    "sobol": "scrambled Sobol' sequence (scipy.stats.qmc), 'points' a power of two",
    "random": "independent uniform points (numpy), 'points' points",
    "saltelli": "Saltelli's scheme on a Sobol' sequence (SALib) for Sobol' indices: "
                "'points' (a power of two) x (parameters + 2) points",
}
#: The maneuver fields a parameter or the [maneuver] table may set: name -> (kind, default).
#: Kinds: 'acceleration' (SI or '0.5 g'), 'time', 'jerk', 'bool', 'profile', 'model',
#: 'profiles'.
MANEUVER_FIELDS: dict[str, str] = {
    "profile": "profile", "mean_accel": "acceleration", "duration": "time", "jerk": "jerk",
    "braking": "bool", "t_end": "time", "model": "model",
}
#: The guideway fields: the spectrum of the cruise over a rough guideway and the seed of its
#: realisation.
GUIDEWAY_FIELDS: dict[str, str] = {"spectrum": "spectrum", "seed": "seed"}
#: The maneuver models: 'nonlinear' (the force laws kept, as podsim check runs them) or
#: 'linear' (the exact solution of the 7-DOF view at the trim: some hundred times cheaper).
MODELS = ("nonlinear", "linear")
#: Blocks a sweep is cut into by default (each block is one task and one write of every
#: result variable: a few hundred keep the store's bookkeeping a small share of the work),
#: and the largest default block (what a kill can lose per worker).
BLOCKS = 200
MAX_BLOCK = 256
_TOP = {"design", "name", "description", "measures", "constraints", "sample", "parameter",
        "maneuver", "guideway", "criteria", "objective", "block"}
_PARAMETER_KEYS = {"path", "name", "low", "high", "scale", "levels", "values", "seeds"}
_SAMPLE_KEYS = {"method", "points", "seed"}


def _bad(where: str, value: Any, rule: str) -> ArgumentError:
    return ArgumentError(Problem(where, value, rule))


@dataclass(frozen=True)
class Parameter:
    """One swept field, in SI.

    ``kind`` is 'range' (``low``..``high``, ``scale`` 'linear' or 'log'), 'values' (an
    explicit list; numbers in SI, or choices such as profile names, then the stored value is
    the choice's index) or 'seeds' (Monte Carlo seeds, crossed with every other point).
    """

    name: str
    path: str
    kind: str
    unit: str = "1"
    low: float = math.nan
    high: float = math.nan
    scale: str = "linear"
    levels: int | None = None
    values: tuple[Any, ...] = ()
    integer: bool = False
    base: float = math.nan

    @property
    def target(self) -> str:
        """'design', 'maneuver' or 'guideway': what the path changes."""
        head = self.path.split(".", 1)[0]
        return head if head in ("maneuver", "guideway") else "design"

    @property
    def field(self) -> str:
        """The path inside its target (``mean_accel`` of ``maneuver.mean_accel``)."""
        return self.path if self.target == "design" else self.path.split(".", 1)[1]

    @property
    def choices(self) -> bool:
        """Whether the stored value is an index into ``values`` (non-numeric values)."""
        return self.kind == "values" and not all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in self.values)

    def decode(self, stored: float) -> Any:
        """The field's value for a stored sample value (an index for choices)."""
        if self.kind == "seeds":
            return int(stored)
        if self.choices:
            return self.values[int(stored)]
        if self.integer:
            return round(stored)
        return float(stored)

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        """Map uniform samples on [0, 1) to stored values."""
        if self.kind == "values":
            idx = np.minimum((u * len(self.values)).astype(int), len(self.values) - 1)
            return idx.astype(float) if self.choices else np.asarray(
                [float(self.values[i]) for i in idx])
        if self.integer:
            lo, hi = math.ceil(self.low), math.floor(self.high)
            return np.minimum(np.floor(lo + u * (hi - lo + 1)), hi)
        if self.scale == "log":
            return np.asarray(self.low * (self.high / self.low) ** u)
        return np.asarray(self.low + u * (self.high - self.low))

    def grid(self) -> np.ndarray:
        """The stored values of a factorial: the list, or ``levels`` points over the range."""
        if self.kind in ("values", "seeds"):
            return (np.arange(len(self.values), dtype=float) if self.choices
                    else np.asarray([float(v) for v in self.values]))
        assert self.levels is not None
        if self.integer:
            return np.unique(np.round(np.linspace(self.low, self.high, self.levels)))
        if self.scale == "log":
            return np.geomspace(self.low, self.high, self.levels)
        return np.linspace(self.low, self.high, self.levels)


@dataclass(frozen=True)
class Maneuver:
    """The maneuver of every point (its fields may be swept)."""

    profile: str = "check"
    mean_accel: float = 0.5 * 9.80665
    duration: float = 10.0
    jerk: float = 2.5
    braking: bool = False
    t_end: float = 15.0
    model: str = "nonlinear"


@dataclass(frozen=True)
class Objective:
    """A measure to minimise or maximise."""

    measure: str
    sense: str = "min"


@dataclass(frozen=True)
class SweepSpec:
    """A checked sweep specification (:func:`sweep_spec`, :func:`load_spec`)."""

    design: Design | Intent
    design_source: str
    parameters: tuple[Parameter, ...]
    method: str
    points: int
    seed: int
    measures: tuple[str, ...]
    constraints: tuple[str, ...]
    objectives: tuple[Objective, ...] = ()
    maneuver: Maneuver = field(default_factory=Maneuver)
    spectrum: str = "german-low"
    criteria: Mapping[str, Any] = field(default_factory=dict)
    name: str = "sweep"
    description: str = ""
    block: int = 1
    text: str = ""

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.parameters)

    def digest(self) -> str:
        """sha256 of the spec's content (the base design's content included)."""
        from podsim.design.tree import to_dict

        body = {"spec": _jsonable(self.text_mapping()), "design": to_dict(self.design)}
        return hashlib.sha256(json.dumps(body, sort_keys=True, default=str).encode()
                              ).hexdigest()

    def text_mapping(self) -> dict[str, Any]:
        """The spec as a plain mapping (its TOML file without the base design)."""
        return tomllib.loads(self.text) if self.text else {}


def _jsonable(value: Any) -> Any:
    return json.loads(json.dumps(value, default=str))


# ------------------------------------------------------------- reading


def load_spec(path: str | os.PathLike[str]) -> SweepSpec:
    """Read and check a sweep spec file (TOML).

    Parameters
    ----------
    path : str or path

    Returns
    -------
    SweepSpec

    Raises
    ------
    ArgumentError
        For a missing or unreadable file, bad TOML, or an entry that breaks a rule (named).

    Examples
    --------
    >>> from pathlib import Path
    >>> import podsim
    >>> _ = Path("gaps.toml").write_text(
    ...     'design = "industrial-pod-v1"\\n[sample]\\nmethod = "factorial"\\n'
    ...     '[[parameter]]\\npath = "cushions.nominal_gap"\\nvalues = ["0.8 mm", "1 mm"]\\n')
    >>> spec = podsim.load_spec("gaps.toml")
    >>> spec.points, spec.parameters[0].values
    (2, (0.0008, 0.001))
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise _bad("SPEC", str(p), f"cannot be read ({exc.strerror or exc})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise _bad("SPEC", str(p), f"is not valid TOML ({exc})") from None
    return sweep_spec(data, base_dir=p.parent, text=text)


def sweep_spec(data: Mapping[str, Any], *, base_dir: str | os.PathLike[str] | None = None,
               text: str | None = None) -> SweepSpec:
    """Check a spec given as a mapping (the content of a spec file).

    Parameters
    ----------
    data : mapping
        As the TOML file would hold it (see the module docstring).
    base_dir : path, optional
        Where a relative design path is looked up (default: the working folder).
    text : str, optional
        The file's text, kept in the sweep's folder; default the mapping written as TOML.

    Returns
    -------
    SweepSpec

    Raises
    ------
    ArgumentError
        Naming the entry, its value and the rule.

    Examples
    --------
    >>> import podsim
    >>> spec = podsim.sweep_spec({
    ...     "design": "industrial-pod",
    ...     "sample": {"method": "lhs", "points": 100, "seed": 1},
    ...     "parameter": [{"path": "cushions.pad.inlet_diameter", "low": "44 mm",
    ...                    "high": "56 mm"}]})
    >>> p = spec.parameters[0]
    >>> p.name, p.unit, p.low, p.base
    ('inlet_diameter', 'm', 0.044, 0.05)
    >>> podsim.sweep_spec({"design": "industrial-pod", "parameter": [
    ...     {"path": "cushions.pad.inlet_diameter", "low": "44 kPa", "high": "56 mm"}]})
    Traceback (most recent call last):
    ...
    podsim.core.errors.ArgumentError: invalid argument: parameter[0].low = '44 kPa': ...
    """
    import tomli_w

    if not isinstance(data, Mapping):
        raise _bad("spec", type(data).__name__, "must be a mapping (a TOML table)")
    unknown = sorted(set(data) - _TOP)
    if unknown:
        raise _bad(unknown[0], data[unknown[0]], "is not a spec entry; entries: "
                   + ", ".join(sorted(_TOP)))
    design, source = _design(data.get("design"), base_dir)
    sample = _table(data, "sample")
    _known(sample, _SAMPLE_KEYS, "sample")
    method = sample.get("method", "lhs")
    if method not in METHODS:
        raise _bad("sample.method", method, "must be one of " + ", ".join(METHODS))
    seed = _whole(sample.get("seed", 0), "sample.seed", 0)
    maneuver = _maneuver(_table(data, "maneuver"))
    gw = _table(data, "guideway")
    _known(gw, {"spectrum"}, "guideway")
    spectrum = _spectrum(gw.get("spectrum", "german-low"), "guideway.spectrum")
    raw = data.get("parameter", [])
    if not isinstance(raw, list) or not raw:
        raise _bad("parameter", raw, "must be a non-empty list of [[parameter]] tables")
    params = tuple(_named(_parameter(p, i, design, method), p, i) for i, p in enumerate(raw))
    names = [p.name for p in params]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise _bad("parameter.name", dup[0], "is given to two parameters; names must differ")
    points = _points(sample, method, params)
    from podsim.sweep.measures import check_names

    measures = _names(data.get("measures", ["trim"]), "measures")
    constraints = _names(data.get("constraints", []), "constraints")
    criteria = data.get("criteria", {})
    if not isinstance(criteria, Mapping):
        raise _bad("criteria", criteria, "must be a table of criteria (as a criteria file)")
    objectives = tuple(_objective(o, i) for i, o in enumerate(
        _list(data.get("objective", []), "objective")))
    check_names(measures, constraints, [o.measure for o in objectives], criteria)
    total = points * int(np.prod([len(p.values) for p in params if p.kind == "seeds"]))
    if method == "saltelli":
        total = points * (len(params) + 2)
    block = (_whole(data["block"], "block", 1) if "block" in data
             else max(1, min(MAX_BLOCK, -(-total // BLOCKS))))
    return SweepSpec(design, source, params, method, points, seed, measures, constraints,
                     objectives, maneuver, spectrum, dict(criteria),
                     str(data.get("name", "sweep")), str(data.get("description", "")), block,
                     text if text is not None else tomli_w.dumps(_jsonable(dict(data))))


def _table(data: Mapping[str, Any], key: str) -> Mapping[str, Any]:
    value = data.get(key, {})
    if not isinstance(value, Mapping):
        raise _bad(key, value, "must be a table")
    return value


def _list(value: Any, where: str) -> list[Any]:
    if not isinstance(value, list):
        raise _bad(where, value, "must be a list")
    return value


def _known(table: Mapping[str, Any], keys: set[str], where: str) -> None:
    extra = sorted(set(table) - keys)
    if extra:
        raise _bad(f"{where}.{extra[0]}", table[extra[0]],
                   "is not a key here; keys: " + ", ".join(sorted(keys)))


def _names(value: Any, where: str) -> tuple[str, ...]:
    items = _list(value, where)
    if not all(isinstance(v, str) for v in items):
        raise _bad(where, value, "must be a list of names")
    return tuple(dict.fromkeys(items))


def _whole(value: Any, where: str, least: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < least:
        raise _bad(where, value, f"must be a whole number >= {least}")
    return int(value)


def _design(value: Any, base_dir: str | os.PathLike[str] | None) -> tuple[Design | Intent, str]:
    from podsim.design.io import load, preset_names

    presets = preset_names()
    if value is None:
        raise _bad("design", None, "is required: a preset name or a design or intent file")
    if not isinstance(value, str):
        raise _bad("design", value, "must be a preset name or a file path")
    if value in presets:
        return load(value), value
    path = Path(value)
    if not path.is_absolute() and base_dir is not None:
        path = Path(base_dir) / path
    if not path.is_file():
        raise _bad("design", value, "is neither a preset (" + ", ".join(presets)
                   + ") nor a file")
    try:
        return load(path), str(path)
    except DesignError as exc:
        raise _bad("design", value, f"is not a valid design: {exc}") from None


def _spectrum(value: Any, where: str) -> str:
    from podsim.guideway import SPECTRA

    if value not in SPECTRA:
        raise _bad(where, value, "must be one of " + ", ".join(SPECTRA))
    return str(value)


def _maneuver_value(name: str, value: Any, where: str) -> Any:
    kind = MANEUVER_FIELDS[name]
    if kind == "bool":
        if not isinstance(value, bool):
            raise _bad(where, value, "must be true or false")
        return value
    if kind == "profile":
        from podsim.analysis.maneuvers import STANDARD

        if value != "check" and value not in STANDARD:
            raise _bad(where, value, "must be 'check' (the eight maneuvers of podsim check) "
                       "or one of " + ", ".join(STANDARD))
        return value
    if kind == "model":
        if value not in MODELS:
            raise _bad(where, value, "must be one of " + ", ".join(MODELS))
        return value
    try:
        number = parse_acceleration(value) if kind == "acceleration" and isinstance(
            value, str) else parse_quantity(value, kind)
    except ValueError as exc:
        raise _bad(where, value, str(exc)) from None
    if not number > 0:
        raise _bad(where, value, "must be positive")
    return number


def _maneuver(table: Mapping[str, Any]) -> Maneuver:
    _known(table, set(MANEUVER_FIELDS), "maneuver")
    values = {k: _maneuver_value(k, v, f"maneuver.{k}") for k, v in table.items()}
    m = Maneuver(**values)
    _check_maneuver(m, "maneuver")
    return m


def _check_maneuver(m: Maneuver, where: str) -> None:
    if m.t_end < m.duration:
        raise _bad(f"{where}.t_end", m.t_end, f"must be at least the duration {m.duration:g} s")


def _objective(o: Any, i: int) -> Objective:
    where = f"objective[{i}]"
    if not isinstance(o, Mapping):
        raise _bad(where, o, "must be a table with 'measure' and 'sense'")
    _known(o, {"measure", "sense"}, where)
    sense = o.get("sense", "min")
    if sense not in ("min", "max"):
        raise _bad(f"{where}.sense", sense, "must be 'min' or 'max'")
    if not isinstance(o.get("measure"), str):
        raise _bad(f"{where}.measure", o.get("measure"), "must be a measure's name")
    return Objective(o["measure"], sense)


# ------------------------------------------------------------- parameters


def _parameter(raw: Any, i: int, design: Design | Intent, method: str) -> Parameter:
    where = f"parameter[{i}]"
    if not isinstance(raw, Mapping):
        raise _bad(where, raw, "must be a table with a 'path'")
    _known(raw, _PARAMETER_KEYS, where)
    path = raw.get("path")
    if not isinstance(path, str) or not path:
        raise _bad(f"{where}.path", path, "must be a field's dotted path")
    name = raw.get("name", path.rsplit(".", 1)[-1].replace("[", "_").replace("]", ""))
    if not isinstance(name, str) or not name.isidentifier():
        raise _bad(f"{where}.name", name, "must be a plain name (letters, digits, _)")
    given = [k for k in ("values", "seeds") if k in raw] + (
        ["range"] if "low" in raw or "high" in raw else [])
    if len(given) != 1:
        raise _bad(where, path, "needs exactly one of: low and high, values, seeds")
    kind = given[0]
    if kind == "seeds":
        if path != "guideway.seed":
            raise _bad(f"{where}.seeds", raw["seeds"], "applies only to path "
                       "'guideway.seed' (the irregularity's realisation)")
        k = _whole(raw["seeds"], f"{where}.seeds", 1)
        return Parameter(name, path, "seeds", values=tuple(range(k)), integer=True)
    if "scale" in raw and raw["scale"] not in ("linear", "log"):
        raise _bad(f"{where}.scale", raw["scale"], "must be 'linear' or 'log'")
    head = path.split(".", 1)[0]
    field_name = path.split(".", 1)[1] if "." in path else ""
    if head == "maneuver":
        if field_name not in MANEUVER_FIELDS or field_name == "model":
            raise _bad(f"{where}.path", path, "is not a maneuver field; fields: maneuver."
                       + ", maneuver.".join(k for k in MANEUVER_FIELDS if k != "model"))
        convert = lambda v, w: _maneuver_value(field_name, v, w)  # noqa: E731
        unit = _maneuver_unit(field_name)
        integer, base = False, math.nan
    elif head == "guideway":
        if field_name == "seed":
            convert = lambda v, w: _whole(v, w, 0)  # noqa: E731
        elif field_name == "spectrum":
            convert = _spectrum
        else:
            raise _bad(f"{where}.path", path, "is not a guideway field; fields: "
                       "guideway.seed, guideway.spectrum")
        unit, integer, base = "1", field_name == "seed", math.nan
    else:
        convert, unit, integer, base = _design_field(design, path, f"{where}.path")
    if kind == "values":
        values = _list(raw["values"], f"{where}.values")
        if not values:
            raise _bad(f"{where}.values", values, "must not be empty")
        conv = tuple(convert(v, f"{where}.values[{j}]") for j, v in enumerate(values))
        if method == "saltelli":
            raise _bad(f"{where}.values", values, "Sobol' indices need ranges: give low "
                       "and high")
        return Parameter(name, path, "values", unit, values=conv, integer=integer, base=base)
    if "low" not in raw or "high" not in raw:
        raise _bad(where, path, "a range needs both low and high")
    low = convert(raw["low"], f"{where}.low")
    high = convert(raw["high"], f"{where}.high")
    if not isinstance(low, int | float) or isinstance(low, bool):
        raise _bad(f"{where}.low", raw["low"], "a range needs numbers; give 'values' for "
                   "choices")
    if not high > low:
        raise _bad(f"{where}.high", raw["high"], f"must be above low ({raw['low']})")
    scale = raw.get("scale", "linear")
    if scale == "log" and not low > 0:
        raise _bad(f"{where}.low", raw["low"], "must be positive on a log scale")
    levels = raw.get("levels")
    if levels is not None:
        levels = _whole(levels, f"{where}.levels", 2)
    elif method == "factorial":
        raise _bad(f"{where}.levels", None, "a factorial needs 'levels' for a range (or "
                   "give 'values')")
    return Parameter(name, path, "range", unit, float(low), float(high), scale, levels,
                     integer=integer, base=base)


#: Names the results use for their own variables: a parameter may not take one.
RESERVED = ("point", "mode", "status", "error", "seconds")


def _named(p: Parameter, raw: Mapping[str, Any], i: int) -> Parameter:
    """A parameter whose default name (its path's last part) is a measure's or a reserved
    name is named by its whole path (``magnets_eds_share``); a given name may not be one."""
    from dataclasses import replace

    from podsim.sweep.measures import MEASURES

    taken = p.name in MEASURES or p.name in RESERVED or p.name.startswith("margin_")
    if not taken:
        return p
    if "name" in raw:
        raise _bad(f"parameter[{i}].name", p.name, "is the name of a measure or of a results "
                   "variable; choose another")
    return replace(p, name=p.path.replace(".", "_").replace("[", "_").replace("]", ""))


def _maneuver_unit(name: str) -> str:
    kind = MANEUVER_FIELDS[name]
    return {"acceleration": "m/s^2", "time": "s", "jerk": "m/s^3"}.get(kind, "1")


def _design_field(design: Design | Intent, path: str, where: str) -> tuple[Any, str, bool, float]:
    """The converter, SI unit, integer flag and base value of a design field: its values are
    applied to the base design and read back, so the schema parses the units."""
    from podsim.design.schema import replaced
    from podsim.design.tree import has_path, to_dict

    data = to_dict(design)
    if not has_path(data, path):
        raise _bad(where, path, f"is not a field of {design.name} (see podsim design show "
                   f"{design.name})")
    current = _get(data, path)
    if isinstance(current, bool) or not isinstance(current, int | float):
        raise _bad(where, path, "is not a numeric field (a sweep varies numbers)")
    integer = isinstance(current, int)

    def convert(value: Any, w: str) -> float | int:
        try:
            changed = replaced(design, {path: value})
        except DesignError as exc:
            raise _bad(w, value, f"is not a valid {path}: {exc}") from None
        got = _get(to_dict(changed), path)
        return int(got) if integer else float(got)

    return convert, _unit_of(design, path, current), integer, float(current)


def _get(data: Any, path: str) -> Any:
    from podsim.design.tree import parse_path

    node = data
    for part in parse_path(path):
        node = node[part]
    return node


def _unit_of(design: Design | Intent, path: str, current: float) -> str:
    """The SI unit of a design field: the first quantity kind whose example the schema takes
    for it ('1' when it takes none: a plain number)."""
    from podsim.design.schema import replaced

    if isinstance(current, int):
        return "1"
    for _dim, example, si in DIMENSIONS.values():
        try:
            replaced(design, {path: example})
        except DesignError:
            continue
        return str(si)
    return "1"


def _points(sample: Mapping[str, Any], method: str, params: Sequence[Parameter]) -> int:
    crossed = [p for p in params if p.kind == "seeds"]
    free = [p for p in params if p.kind != "seeds"]
    if method == "factorial":
        if "points" in sample:
            raise _bad("sample.points", sample["points"], "a factorial's size is the product "
                       "of the parameters' levels; leave it out")
        return int(np.prod([len(p.grid()) for p in free])) if free else 1
    if method == "list":
        lengths = {len(p.values) for p in free}
        if any(p.kind != "values" for p in free) or len(lengths) > 1:
            raise _bad("sample.method", method, "a list needs every parameter to give "
                       "'values' of one length")
        return lengths.pop() if lengths else 1
    n = _whole(sample.get("points", 0), "sample.points", 1)
    if method in ("sobol", "saltelli") and n & (n - 1):
        raise _bad("sample.points", n, f"must be a power of two for method '{method}' "
                   f"(e.g. {1 << n.bit_length()})")
    if method == "saltelli" and crossed:
        raise _bad("sample.method", method, "Sobol' indices over seeds: sweep the seed "
                   "separately")
    return n


# ------------------------------------------------------------- the sample


def sample(spec: SweepSpec) -> np.ndarray:
    """The stored values of every point, (points, parameters), in the spec's order.

    Seeds parameters are crossed with the rest (each point under every seed, the seed
    fastest). The same spec gives the same array (seeded generators only).
    """
    params = spec.parameters
    free = [i for i, p in enumerate(params) if p.kind != "seeds"]
    crossed = [i for i, p in enumerate(params) if p.kind == "seeds"]
    core = _core(spec, [params[i] for i in free])
    seeds = [np.asarray(params[i].values, dtype=float) for i in crossed]
    if not seeds:
        out = core
    else:
        grid = np.asarray(list(itertools.product(*seeds)), dtype=float)
        out = np.empty((len(core) * len(grid), len(params)))
        rows = np.repeat(np.arange(len(core)), len(grid))
        out[:, free] = core[rows]
        out[:, crossed] = np.tile(grid, (len(core), 1))
    return np.ascontiguousarray(out, dtype=float)


def _core(spec: SweepSpec, params: Sequence[Parameter]) -> np.ndarray:
    n, d = spec.points, len(params)
    if d == 0:
        return np.empty((1, 0))
    if spec.method == "factorial":
        return np.asarray(list(itertools.product(*[p.grid() for p in params])), dtype=float)
    if spec.method == "list":
        return np.column_stack([p.grid() for p in params])
    if spec.method == "saltelli":
        from podsim.sweep.sensitivity import saltelli_points

        bounds = np.asarray([[p.low, p.high] for p in params])
        return np.asarray(saltelli_points(bounds, n, spec.seed,
                                          log=[p.scale == "log" for p in params]))
    u = _unit_sample(spec.method, n, d, spec.seed)
    return np.column_stack([p.from_unit(u[:, j]) for j, p in enumerate(params)])


def _unit_sample(method: str, n: int, d: int, seed: int) -> np.ndarray:
    from scipy.stats import qmc

    rng = np.random.default_rng(seed)
    if method == "lhs":
        return np.asarray(qmc.LatinHypercube(d, rng=rng).random(n))
    if method == "sobol":
        return np.asarray(qmc.Sobol(d, rng=rng).random_base2(int(math.log2(n))))
    return rng.random((n, d))


__all__ = ["METHODS", "Maneuver", "Objective", "Parameter", "SweepSpec", "load_spec",
           "sample", "sweep_spec"]
