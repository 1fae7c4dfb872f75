"""The typed-results base: one exporter to JSON-safe dicts with units, one to xarray."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import numpy as np
import pytest

from podsim.core.jsonsafe import dumps, plain
from podsim.core.kinds import ElementKind
from podsim.core.results import (
    HIDDEN,
    Result,
    derived,
    export,
    fields_of,
    note,
    per_key,
    quantity,
    to_dataset,
    unit_of,
)
from podsim.design import Design
from podsim.equilibrium import Equilibrium, solve


@dataclass(frozen=True)
class Leaf(Result):
    name: str = field(metadata=note("a name"))
    length: float = field(metadata=quantity("m", "a length"))
    share: float | None = field(metadata=quantity("1", "a share"))


@dataclass(frozen=True)
class Tree(Result):
    units_of_dofs: dict[str, str] = field(metadata=note("per DOF"))
    peak: dict[str, float] = field(metadata=per_key("units_of_dofs", "per DOF"))
    kind: ElementKind = field(metadata=note("a kind"))
    leaves: list[Leaf] = field(metadata=note("children"))
    by_name: dict[str, Leaf] = field(metadata=note("children by name"))
    vector: np.ndarray = field(metadata=quantity(("N", "N m"), "force and moment"))
    secret: object = field(metadata=HIDDEN)
    count: np.int64 = field(default=np.int64(3), metadata=note("a numpy integer"))

    @derived("m", "twice the first leaf")
    def double(self) -> float:
        return 2 * self.leaves[0].length


def _tree() -> Tree:
    leaf = Leaf("a", np.float64(1.5), math.inf)  # type: ignore[arg-type]
    return Tree({"z": "m", "theta": "rad"}, {"z": 1e-3, "theta": math.nan}, ElementKind.EDS,
                [leaf], {"a": leaf}, np.array([1.0, -2.0]), object())


def test_export_uses_plain_names_and_one_units_mapping_per_object() -> None:
    out = _tree().to_dict()
    assert list(out) == ["units_of_dofs", "peak", "kind", "leaves", "by_name", "vector", "count",
                         "double", "units"]
    assert out["units"] == {"peak": {"z": "m", "theta": "rad"}, "vector": ["N", "N m"],
                            "double": "m"}
    assert out["leaves"][0] == {"name": "a", "length": 1.5, "share": None,
                                "units": {"length": "m", "share": "1"}}
    assert out["by_name"]["a"] == out["leaves"][0]
    assert out["kind"] == "eds" and type(out["kind"]) is str
    assert out["vector"] == [1.0, -2.0] and out["count"] == 3 and type(out["count"]) is int
    assert out["peak"] == {"z": 1e-3, "theta": None}  # NaN has no JSON: None
    assert out["double"] == 3.0
    assert "secret" not in out


def test_export_is_strict_json() -> None:
    text = dumps(_tree())  # jsonsafe goes through to_dict()

    def refuse(name: str) -> None:
        raise AssertionError(name)

    assert json.loads(text, parse_constant=refuse) == _tree().to_dict()
    assert plain({"x": _tree()}) == {"x": _tree().to_dict()}


def test_a_field_named_units_is_refused() -> None:
    @dataclass(frozen=True)
    class Bad(Result):
        units: str = field(metadata=note("clashes"))

    with pytest.raises(ValueError, match="units"):
        Bad("x").to_dict()


def test_units_are_read_back_by_name() -> None:
    t = _tree()
    assert unit_of(t, "double") == "m"
    assert unit_of(t, "peak") == {"z": "m", "theta": "rad"}
    assert unit_of(t, "kind") is None
    with pytest.raises(KeyError, match="no field 'mass'"):
        unit_of(t, "mass")
    assert [name for name, *_ in fields_of(t)][-1] == "double"
    assert export({1, 3, 2}) == [1, 2, 3]


@pytest.fixture(scope="module")
def eq(design: Design) -> Equilibrium:
    return solve(design)


def test_equilibrium_exports_its_elements_with_units(eq: Equilibrium) -> None:
    data = json.loads(dumps(eq))
    assert len(data["cushions"]) == len(eq.cushions) and len(data["magnets"]) == len(eq.magnets)
    c = data["cushions"][0]
    assert c["kind"] == "cushion" and c["gap"] == eq.cushions[0].gap
    assert c["units"]["gap"] == "m" and c["units"]["stiffness"] == "N/m"
    assert c["units"]["pressures"] == "Pa"
    m = data["magnets"][0]
    assert m["kind"] == "magnet" and m["units"]["link_deflection"] == "m"
    assert data["units"]["residual"] == ["N", "N m", "N m"]
    assert data["weight"] == pytest.approx(eq.mass * 9.80665, rel=1e-15)
    assert data["eds_load_share"] == pytest.approx(eq.eds_force / eq.weight, rel=1e-15)
    assert "design" not in data and "parts" not in data
    assert data["design_name"] == eq.design.name and len(data["design_sha256"]) == 64
    assert {e.kind for e in eq.elements} == {ElementKind.CUSHION, ElementKind.MAGNET}


def test_a_table_of_results_becomes_a_dataset_with_units(eq: Equilibrium) -> None:
    ds = to_dataset(eq.cushions, "cushion")
    assert list(ds["cushion"].values) == [c.name for c in eq.cushions]
    np.testing.assert_array_equal(ds["gap"].values, [c.gap for c in eq.cushions])
    assert ds["gap"].attrs["units"] == "m" and ds["stiffness"].attrs["units"] == "N/m"
    assert ds["gap"].attrs["description"] == "gap to the guideway"
    assert list(ds["pad"].values) == [c.pad for c in eq.cushions]  # text: a coordinate
    assert ds["pressures"].dims == ("cushion", "pressures_key")
    assert ds["pressures"].attrs["units"] == "Pa"
    first = eq.cushions[0].pressures
    np.testing.assert_array_equal(ds["pressures"].values[0], [first[k] for k in
                                                              ds["pressures_key"].values])
    arrays = to_dataset(eq.magnets, "array")
    assert arrays["link_force"].attrs["units"] == "N" and arrays.sizes["array"] == 4


def test_a_table_with_units_per_key_names_them(eq: Equilibrium) -> None:
    t = _tree()
    ds = to_dataset([t, t], "row", index="kind")
    assert list(ds["peak_unit"].values) == ["m", "rad"]
    assert "units" not in ds["peak"].attrs
    assert ds["double"].attrs["units"] == "m"
    with pytest.raises(ValueError, match="at least one"):
        to_dataset([], "row")
    with pytest.raises(ValueError, match="one class"):
        to_dataset([eq.cushions[0], eq.magnets[0]], "element")  # type: ignore[list-item]
