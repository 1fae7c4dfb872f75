"""Typed results: frozen dataclasses whose numbers carry their unit, and the one exporter.

A result is a frozen dataclass deriving from :class:`Result`. Each numeric field declares its
unit (and a short description) as field metadata, built by :func:`quantity`::

    @dataclass(frozen=True)
    class CushionResult(Result):
        name: str = field(metadata=note("the cushion's name in the design"))
        gap: float = field(metadata=quantity("m", "gap to the guideway at the equilibrium"))

Values are SI floats inside (MODEL.md), so the unit is the SI unit of the field. Units are
plain ASCII strings as pint reads them (``"m"``, ``"N/m"``, ``"N s/m"``, ``"kg/s"``,
``"m/s^2"``, ``"kg m^2"``); ``"1"`` marks a dimensionless number (a ratio, a share).

**The JSON layout** (:func:`export`, which every ``to_dict()`` calls): a result becomes a dict
keyed by its plain field names, in field order, followed by the values declared with
:func:`derived`; the units of its fields go in one ``"units"`` entry of that same dict, mapping
a field name to its unit. For a field holding a mapping (a value per DOF, per pressure) the
unit is either one string for every value or, where the values differ in unit (a peak per DOF
in m or rad), a mapping key -> unit. Only fields that declare a unit appear in ``"units"``; a
result with none has no ``"units"`` entry. Nested results (and lists and dicts of them) are
exported the same way, each with its own ``"units"``. Numpy scalars become Python numbers,
arrays lists, enums their value, sets sorted lists, and non-finite floats ``None``
(:func:`podsim.core.jsonsafe.plain`), so the output is strict JSON. Fields declared with
:data:`HIDDEN` metadata (the design object, assembled matrices) are left out.

**Tables** (:func:`to_dataset`): a sequence of results of one class, such as the per-cushion
results of an equilibrium, becomes an :class:`xarray.Dataset` along one dimension, with the
``units`` and ``description`` of each field as variable attributes.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from enum import Enum
from functools import cached_property
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from podsim.core.jsonsafe import plain

if TYPE_CHECKING:
    import xarray as xr

T = TypeVar("T")

#: The key of the units mapping in an exported result (no result field may use it).
UNITS_KEY = "units"


def quantity(unit: str | Sequence[str], doc: str) -> dict[str, Any]:
    """Field metadata for a number with a unit: ``unit`` is the SI unit of the value, or of
    every value of a mapping or list; a sequence gives one unit per component of a
    fixed-length array. Use as ``field(metadata=quantity("m", "gap to the guideway"))``."""
    return {"unit": unit if isinstance(unit, str) else tuple(unit), "doc": doc}


def per_key(unit_field: str, doc: str) -> dict[str, Any]:
    """Field metadata for a mapping whose values differ in unit, given key by key by the
    mapping in the result's field ``unit_field`` (e.g. peaks per DOF in m or rad, from
    ``dof_units``)."""
    return {"unit_field": unit_field, "doc": doc}


def note(doc: str) -> dict[str, Any]:
    """Field metadata for a value without a unit (a name, a flag, a description)."""
    return {"doc": doc}


#: Field metadata of a value the exporter leaves out (a design object, matrices): kept for the
#: code that holds the result, not written to JSON.
HIDDEN: Mapping[str, Any] = {"export": False}


class _Derived(cached_property[Any]):
    """A computed value of a result, exported with the fields (see :func:`derived`)."""

    def __init__(self, func: Callable[[Any], Any], unit: str | None, doc: str) -> None:
        super().__init__(func)
        self.unit = unit
        self.doc = doc


def derived(unit: str | None = None, doc: str = "") -> Callable[[Callable[[Any], T]], T]:
    """Decorate a method of a result: a value computed once on first access (like
    :func:`functools.cached_property`) and exported after the fields, with ``unit``."""

    def wrap(func: Callable[[Any], T]) -> T:
        return _Derived(func, unit, doc or (func.__doc__ or "").strip())  # type: ignore[return-value]

    return wrap


class Result:
    """Base of podsim's typed results: :meth:`to_dict` exports one (see the module docstring).

    Subclasses are frozen dataclasses; the base adds no fields.
    """

    def to_dict(self) -> dict[str, Any]:
        """The result as a JSON-safe dict: plain field names, a ``"units"`` mapping."""
        out = export(self)
        assert isinstance(out, dict)
        return out


def _derived_values(cls: type) -> list[tuple[str, _Derived]]:
    seen: dict[str, _Derived] = {}
    for klass in reversed(cls.__mro__):
        for name, attr in vars(klass).items():
            if isinstance(attr, _Derived):
                seen[name] = attr
    return list(seen.items())


def _unit(obj: Any, meta: Mapping[str, Any]) -> Any:
    if "unit_field" in meta:
        return dict(getattr(obj, meta["unit_field"]))
    unit = meta.get("unit")
    return list(unit) if isinstance(unit, tuple) else unit


def fields_of(obj: Any) -> list[tuple[str, Any, Any, str]]:
    """``(name, value, unit, doc)`` of every exported field and derived value of a result,
    in export order (``unit`` None where the field declares none)."""
    out = []
    for f in dataclasses.fields(obj):
        if f.metadata.get("export", True) is False:
            continue
        out.append((f.name, getattr(obj, f.name), _unit(obj, f.metadata),
                    str(f.metadata.get("doc", ""))))
    for name, d in _derived_values(type(obj)):
        out.append((name, getattr(obj, name), d.unit, d.doc))
    return out


def unit_of(obj: Any, name: str) -> Any:
    """The unit a result declares for its field or derived value ``name`` (None if none).

    Raises
    ------
    KeyError
        If ``obj`` exports nothing called ``name``.
    """
    for f in dataclasses.fields(obj):
        if f.name == name:
            return _unit(obj, f.metadata)
    for attr, d in _derived_values(type(obj)):
        if attr == name:
            return d.unit
    raise KeyError(f"{type(obj).__name__} has no field '{name}'")


def export(value: Any) -> Any:
    """A JSON-safe copy of ``value``: results as dicts with their units (see the module
    docstring), objects with a ``to_dict()`` method through it, containers element by
    element, other values through :func:`podsim.core.jsonsafe.plain`.

    Raises
    ------
    ValueError
        If a result has a field named ``"units"`` (the key the units mapping uses).
    """
    if isinstance(value, Result) and dataclasses.is_dataclass(value):
        out: dict[str, Any] = {}
        units: dict[str, Any] = {}
        for name, item, unit, _ in fields_of(value):
            if name == UNITS_KEY:
                raise ValueError(f"{type(value).__name__} has a field named '{UNITS_KEY}', "
                                 "the key of the exported units mapping")
            out[name] = export(item)
            if unit is not None:
                units[name] = unit
        if units:
            out[UNITS_KEY] = units
        return out
    if isinstance(value, Enum):
        return export(value.value)
    to_dict = getattr(value, "to_dict", None)
    if callable(to_dict) and not isinstance(value, type):
        return export(to_dict())
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: export(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, Mapping):
        return {str(k): export(v) for k, v in value.items()}
    if isinstance(value, set | frozenset):
        return [export(v) for v in sorted(value)]
    if isinstance(value, list | tuple):
        return [export(v) for v in value]
    return plain(value)


def _number(value: Any) -> bool:
    return value is None or (isinstance(value, int | float | np.integer | np.floating)
                             and not isinstance(value, bool))


def to_dataset(rows: Sequence[Result], dim: str, index: str = "name") -> xr.Dataset:
    """A table of results of one class as a Dataset along ``dim``.

    Parameters
    ----------
    rows : sequence of Result
        Results of one class (e.g. ``Equilibrium.cushions``).
    dim : str
        The dimension's name (e.g. ``"cushion"``).
    index : str
        The field whose values label the dimension.

    Returns
    -------
    xarray.Dataset
        One variable per numeric field (None as NaN) and per flag, with ``units`` (where the
        field has one) and ``description`` attributes; text fields become coordinates along
        ``dim``. A mapping field (pressures per name, a peak per DOF) becomes a 2-D variable
        over ``dim`` and ``<field>_key``; where its values differ in unit, a coordinate
        ``<field>_unit`` along the key gives each one's. Nested results and lists are left out.

    Raises
    ------
    ValueError
        If ``rows`` is empty or mixes classes.
    """
    import xarray as xr

    if not rows:
        raise ValueError("to_dataset needs at least one result")
    kinds = {type(r) for r in rows}
    if len(kinds) != 1:
        found = sorted(k.__name__ for k in kinds)
        raise ValueError(f"to_dataset needs results of one class, not {found}")
    table = [fields_of(r) for r in rows]
    names = [name for name, *_ in table[0]]
    labels = [str(getattr(r, index)) for r in rows]
    data_vars: dict[str, Any] = {}
    coords: dict[str, Any] = {dim: (dim, labels)}
    for j, name in enumerate(names):
        if name == index:
            continue
        values = [t[j][1] for t in table]
        unit, doc = table[0][j][2], table[0][j][3]
        attrs = {"description": doc} if doc else {}
        if all(_number(v) for v in values):
            if isinstance(unit, str):
                attrs["units"] = unit
            data_vars[name] = (dim, np.array([math.nan if v is None else float(v)
                                              for v in values]), attrs)
        elif all(isinstance(v, bool | np.bool_) for v in values):
            data_vars[name] = (dim, np.array(values, dtype=bool), attrs)
        elif all(isinstance(v, str) or v is None for v in values):
            coords[name] = (dim, ["" if v is None else str(v) for v in values], attrs)
        elif all(isinstance(v, Mapping) for v in values) and all(
                _number(x) for v in values for x in v.values()):
            keys = list(dict.fromkeys(k for v in values for k in v))
            key_dim = f"{name}_key"
            grid = np.array([[math.nan if v.get(k) is None else float(v[k]) for k in keys]
                             for v in values]).reshape(len(values), len(keys))
            coords[key_dim] = (key_dim, [str(k) for k in keys])
            units = [t[j][2] for t in table]
            if isinstance(unit, str):
                attrs["units"] = unit
            elif isinstance(unit, Mapping):
                per = {str(k): str(u.get(k, "")) for u in units for k in keys if k in u}
                if len(set(per.values())) == 1:
                    attrs["units"] = next(iter(per.values()))
                else:
                    coords[f"{name}_unit"] = (key_dim, [per.get(str(k), "") for k in keys])
            data_vars[name] = ((dim, key_dim), grid, attrs)
    return xr.Dataset(data_vars, coords=coords)
