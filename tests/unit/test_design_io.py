"""Design files: load, validate, round-trip, hash, and the errors bad input gets."""

from __future__ import annotations

import os
import stat
import tomllib
from pathlib import Path
from typing import Any

import pytest

from podsim.api import validate
from podsim.core.errors import ArgumentError, DesignError
from podsim.design import (
    Design,
    Intent,
    design_hash,
    dumps,
    from_dict,
    load,
    loads,
    preset_names,
    save,
    to_dict,
)
from podsim.equilibrium import solve
from podsim.sizing import size


def _fields(exc: pytest.ExceptionInfo[DesignError]) -> list[str]:
    return [p.field for p in exc.value.problems]


def test_preset_is_an_intent_with_a_note_for_every_input(intent: Intent) -> None:
    assert intent.name == "industrial-pod-v1"
    assert intent.vehicle.mass == 26000.0
    assert intent.cushions.count == 20
    # The preset's promise: every value carries its source or reason.
    data = to_dict(intent)
    leaves = []

    def walk(node: Any, path: str) -> None:
        if isinstance(node, dict):
            for k, v in node.items():
                walk(v, f"{path}.{k}" if path else k)
        else:
            leaves.append(path)

    walk({k: v for k, v in data.items() if k not in ("kind", "name", "description", "notes")}, "")
    undocumented = [
        leaf for leaf in leaves
        if not any(leaf == key or leaf.startswith(key + ".") for key in intent.notes)
    ]
    assert undocumented == []


def test_round_trip_is_exact(design: Design, tmp_path: Path) -> None:
    path = tmp_path / "pod.toml"
    save(design, path)
    again = load(path)
    assert again == design
    assert dumps(again) == dumps(design)
    assert design_hash(again) == design_hash(design)


def test_intent_round_trip(intent: Intent) -> None:
    assert loads(dumps(intent)) == intent


def test_units_and_numbers_give_the_same_design(intent: Intent) -> None:
    data = to_dict(intent)
    data["cushions"]["nominal_gap"] = "1 mm"
    data["vehicle"]["mass"] = "26000 kg"
    assert from_dict(data) == intent
    assert design_hash(from_dict(data)) == design_hash(intent)


def test_hash_changes_with_content(design: Design) -> None:
    moved = design.replace({"body.cg.x": design.body.cg.x + 0.01})
    assert design_hash(moved) != design_hash(design)


def test_designs_are_immutable(design: Design) -> None:
    with pytest.raises(Exception, match="frozen"):
        design.body.mass = 1.0  # type: ignore[misc]


def _broken(intent: Intent, path: list[Any], value: Any) -> dict[str, Any]:
    data = to_dict(intent)
    node = data
    for key in path[:-1]:
        node = node[key]
    if value is _DELETE:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return data


_DELETE = object()


@pytest.mark.parametrize(
    ("path", "value", "field", "rule"),
    [
        (["vehicle", "mas"], 3.0, "vehicle.mas", "unknown key"),
        (["vehicle", "mass"], _DELETE, "vehicle.mass", "required value is missing"),
        (["cushions", "nominal_gap"], "3 kg", "cushions.nominal_gap", "is not a length"),
        (["vehicle", "mass"], -5.0, "vehicle.mass", "greater than 0"),
        (["vehicle", "mass"], 0.0, "vehicle.mass", "greater than 0"),
        (["cushions", "nominal_gap"], "-1 mm", "cushions.nominal_gap", "greater than 0"),
        (["cushions", "pad", "body_radius"], "0 m", "cushions.pad.body_radius", "greater than 0"),
        (["cushions", "pitch"], "0.5 m", "cushions.pitch", "overlap"),
        (["cushions", "pitch"], "3 m", "cushions.pitch", "exceeds the body length"),
        (["cushions", "pad", "type"], "square", "cushions.pad", "tag"),
        (["kind"], "pod", "kind", "must be 'design' or 'intent'"),
    ],
)
def test_bad_intent_names_field_value_and_rule(
    intent: Intent, path: list[Any], value: Any, field: str, rule: str
) -> None:
    with pytest.raises(DesignError) as exc:
        from_dict(_broken(intent, path, value))
    assert field in _fields(exc), str(exc.value)
    assert rule in str(exc.value)


def test_cushion_outside_outline_and_overlap_in_design(design: Design) -> None:
    data = to_dict(design)
    data["cushions"][0]["x"] = 11.8  # radius 0.6 m reaches past the 12 m half-length
    with pytest.raises(DesignError) as exc:
        from_dict(data)
    assert "cushions[0]" in _fields(exc)
    assert "beyond the body outline" in str(exc.value)

    data = to_dict(design)
    data["cushions"][1]["x"] = data["cushions"][0]["x"] + 0.1
    data["cushions"][1]["y"] = data["cushions"][0]["y"]
    with pytest.raises(DesignError, match="overlaps cushions") as exc:
        from_dict(data)
    assert "cushions[1]" in _fields(exc)


def test_intent_whose_cushions_cannot_carry_their_share(intent: Intent) -> None:
    """A physics rule: loading accepts the file, validation and sizing both refuse it."""
    obj = from_dict(_broken(intent, ["cushions", "max_supply_pressure"], "150 Pa"))
    assert isinstance(obj, Intent)
    for judge in (validate, size):
        with pytest.raises(DesignError, match="cannot carry") as exc:
            judge(obj)
        assert "cushions.max_supply_pressure" in _fields(exc)


def test_design_that_cannot_levitate_at_any_gap(design: Design) -> None:
    data = to_dict(design)
    data["body"]["mass"] = 1e7
    heavy = from_dict(data)  # a consistent file: loading does not run the force laws
    with pytest.raises(DesignError, match="cannot levitate at any gap") as exc:
        validate(heavy)
    assert "pads" in _fields(exc)
    with pytest.raises(DesignError, match="cannot levitate at any gap"):
        solve(heavy)  # the equilibrium explains its failure by the same rule


def test_arrays_far_from_their_track_do_not_hide_a_touchdown(design: Design) -> None:
    """Regression: the arrays' lift at a 1 um gap once counted although the cushions touch
    down while the arrays are still ~13 mm above the track."""
    data = to_dict(design)
    data["pads"]["main"]["supply_pressure"] = 200.0
    with pytest.raises(DesignError, match="cannot levitate at any gap"):
        validate(from_dict(data))


def test_dangling_references(design: Design) -> None:
    data = to_dict(design)
    data["cushions"][3]["pad"] = "nope"
    data["magnets"][0]["module"] = "middle"
    with pytest.raises(DesignError) as exc:
        from_dict(data)
    assert {"cushions[3].pad", "magnets[0].module"} <= set(_fields(exc))


def test_note_for_a_missing_field(intent: Intent) -> None:
    data = to_dict(intent)
    data["notes"]["vehicle.colour"] = "red"
    with pytest.raises(DesignError, match="note refers to no field"):
        from_dict(data)


def test_bad_toml_and_missing_file(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("kind = [", encoding="utf-8")
    with pytest.raises(DesignError, match="not valid TOML"):
        load(bad)
    with pytest.raises(DesignError, match="neither a readable file nor a preset"):
        load(tmp_path / "absent.toml")


def test_failed_save_leaves_no_file(design: Design, tmp_path: Path) -> None:
    target = tmp_path / "missing-dir" / "pod.toml"
    with pytest.raises(ArgumentError, match="cannot be written") as exc:
        save(design, target, "-o")
    assert [p.field for p in exc.value.problems] == ["-o"]
    assert not target.exists()
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(ArgumentError, match="is a folder"):
        save(design, tmp_path)  # a folder, not a file
    assert list(tmp_path.iterdir()) == []


def test_saved_file_honours_the_umask(design: Design, tmp_path: Path) -> None:
    """Regression: tempfile.mkstemp made every saved design private (0600)."""
    old = os.umask(0o022)
    try:
        path = save(design, tmp_path / "pod.toml")
    finally:
        os.umask(old)
    assert stat.S_IMODE(path.stat().st_mode) == 0o644


@pytest.mark.parametrize("name", preset_names())
def test_every_preset_saves_and_loads_to_the_same_hash(name: str, tmp_path: Path) -> None:
    obj = load(name)
    again = load(save(obj, tmp_path / f"{name}.toml"))
    assert design_hash(again) == design_hash(obj) and again == obj
    assert validate(again) == again


@pytest.mark.parametrize("text", [
    "a = " + "[" * 5000 + "]" * 5000,
    "a = " + "{b = " * 5000 + "1" + "}" * 5000,
    "[" + ".".join(["t"] * 5000) + "]",
    "kind = 'design'\nx = " + "[" * 40 + "]" * 40,
], ids=["arrays", "inline-tables", "dotted-tables", "just-too-deep"])
def test_deep_nesting_is_a_design_error_not_a_recursion_error(text: str) -> None:
    with pytest.raises(DesignError, match="nested") as exc:
        loads(text, "deep.toml")
    assert len(str(exc.value)) < 400  # the path is shortened, not 5000 levels long


def test_pad_named_like_a_pad_type_keeps_its_name(design: Design) -> None:
    data = to_dict(design)
    data["pads"] = {"plenum": {**data["pads"]["main"], "body_radius": -0.6}}
    for c in data["cushions"]:
        c["pad"] = "plenum"
    with pytest.raises(DesignError) as exc:
        from_dict(data)
    assert "pads.plenum.body_radius" in _fields(exc)


@pytest.mark.parametrize(("key", "value"), [("cg_x", "13 m"), ("cg_y", "2 m"), ("cg_z", "2.5 m")])
def test_cg_problems_name_their_coordinate(intent: Intent, key: str, value: str) -> None:
    data = to_dict(intent)
    data["vehicle"][key] = value
    with pytest.raises(DesignError) as exc:
        from_dict(data)
    assert _fields(exc) == [f"vehicle.{key}"]


def test_integers_are_not_read_from_strings(intent: Intent) -> None:
    data = to_dict(intent)
    data["cushions"]["count"] = "20"
    with pytest.raises(DesignError) as exc:
        from_dict(data)
    assert "cushions.count" in _fields(exc)


def test_saved_file_is_plain_si_toml(design: Design, tmp_path: Path) -> None:
    path = tmp_path / "pod.toml"
    save(design, path)
    data = tomllib.loads(path.read_text("utf-8"))
    assert data["kind"] == "design"
    assert isinstance(data["body"]["mass"], float)


def test_supply_below_tube_pressure(design: Design) -> None:
    data = to_dict(design)
    data["pads"]["main"]["supply_pressure"] = "50 Pa"
    with pytest.raises(DesignError, match="must exceed the tube pressure") as exc:
        from_dict(data)
    assert "pads.main.supply_pressure" in _fields(exc)


def test_map_with_unusable_points(design: Design) -> None:
    data = to_dict(design)
    data["pads"]["main"] = {"type": "map", "radius": 0.6, "supply_pressure": 9000.0, "degree": 2,
                            "damping": 1000.0, "points": [[9000.0, 1e-3, 1e4]] * 6}
    obj = from_dict(data)  # a consistent file; its table cannot be fitted
    for judge in (validate, solve):
        with pytest.raises(DesignError) as exc:
            judge(obj)
        assert "pads.main.points" in _fields(exc)


def test_overlapping_arrays(intent: Intent) -> None:
    data = to_dict(intent)
    data["magnets"]["lateral_y"] = 0.1
    with pytest.raises(DesignError, match="arrays overlap") as exc:
        from_dict(data)
    assert "magnets.lateral_y" in _fields(exc)


def test_replace_with_a_path_that_does_not_exist_names_it(design: Design) -> None:
    for path in ("cushions[99].gap", "body.cg.x.y", "nothing.here"):
        with pytest.raises(DesignError) as info:
            design.replace({path: 1.0})
        assert info.value.problems[0].field == path
    with pytest.raises(DesignError, match="unknown key"):
        design.replace({"drive.bogus": 1})
