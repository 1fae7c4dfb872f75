"""``podsim design``: show is valid TOML, export round-trips, validate agrees with size."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import pytest
from clirun import podsim

from podsim.design import design_hash, dumps, load, loads, preset_names, to_dict

PRESETS = preset_names()


@pytest.mark.parametrize("name", PRESETS)
def test_export_writes_a_file_that_loads_to_the_same_hash(name: str, tmp_path: Path) -> None:
    target = tmp_path / f"{name}.toml"
    res = podsim("design", "export", name, "-o", str(target))
    assert res.returncode == 0, res.stderr
    digest = design_hash(load(name))
    assert design_hash(load(target)) == digest
    assert digest[:16] in res.stdout
    again = podsim("design", "validate", str(target))
    assert again.returncode == 0, again.stderr


@pytest.mark.parametrize("name", PRESETS)
def test_show_prints_the_file_itself(name: str) -> None:
    """Regression: ``podsim design show X > f.toml`` wrapped long notes and appended a
    table, so the file was not TOML."""
    res = podsim("design", "show", name)
    assert res.returncode == 0, res.stderr
    tomllib.loads(res.stdout)  # valid TOML
    assert design_hash(loads(res.stdout)) == design_hash(load(name))
    assert res.stdout == dumps(load(name))
    assert f"podsim design export {name} -o FILE.toml" in res.stderr


def test_show_json_has_the_hash() -> None:
    res = podsim("design", "show", "asymmetric-pod", "--json")
    data = json.loads(res.stdout)
    assert data["sha256"] == design_hash(load("asymmetric-pod")) and data["kind"] == "design"


def _intent_with(tmp_path: Path, field: str, value: object) -> Path:
    import tomli_w

    data = to_dict(load("industrial-pod-v1"))
    table, key = field.split(".")
    data[table][key] = value
    path = tmp_path / "pod.toml"
    path.write_text(tomli_w.dumps(data), encoding="utf-8")
    return path


@pytest.mark.parametrize(("field", "value", "where"), [
    ("cushions.nominal_gap", "1 km", "cushions.max_supply_pressure"),
    ("operating.speed", 0.0, "operating.speed"),  # the arrays give no lift
])
def test_validate_agrees_with_size(tmp_path: Path, field: str, value: object,
                                   where: str) -> None:
    """Regression: an intent that loads but cannot be sized passed ``design validate``."""
    path = _intent_with(tmp_path, field, value)
    sized = podsim("size", str(path))
    checked = podsim("design", "validate", str(path))
    assert sized.returncode == checked.returncode == 2, checked.stdout
    assert where in checked.stderr and where in sized.stderr
    assert "Traceback" not in checked.stderr


def test_validate_an_intent_that_does_not_fit_its_tube(tmp_path: Path) -> None:
    """Sizing only warns about the tube; validation fails on it."""
    path = _intent_with(tmp_path, "tube.diameter", "2 m")
    res = podsim("design", "validate", str(path))
    assert res.returncode == 2 and "does not fit the tube" in res.stderr


def test_validate_a_design_that_does_not_fit_its_tube(tmp_path: Path) -> None:
    data = to_dict(load("asymmetric-pod"))
    data["tube"]["diameter"] = 2.0
    path = tmp_path / "narrow.toml"
    import tomli_w

    path.write_text(tomli_w.dumps(data), encoding="utf-8")
    res = podsim("design", "validate", str(path), "--json")
    assert res.returncode == 2
    doc = json.loads(res.stderr)
    assert doc["error"] == "design" and doc["problems"][0]["field"] == "tube.diameter"


@pytest.mark.parametrize("text", ["a = " + "[" * 5000 + "]" * 5000,
                                  "[" + ".".join(["t"] * 5000) + "]"],
                         ids=["arrays", "tables"])
def test_deeply_nested_file_is_a_clean_error(tmp_path: Path, text: str) -> None:
    path = tmp_path / "deep.toml"
    path.write_text(text, encoding="utf-8")
    res = podsim("design", "validate", str(path))
    assert res.returncode == 2
    assert "nested" in res.stderr and "invalid design" in res.stderr
    assert "Traceback" not in res.stderr and "RecursionError" not in res.stderr


def test_export_checks_its_target_first(tmp_path: Path) -> None:
    res = podsim("design", "export", "industrial-pod-v1", "-o", "")
    assert res.returncode == 2 and "-o = ''" in res.stderr
    res = podsim("design", "export", "no-such-pod", "-o", str(tmp_path / "missing" / "x.toml"))
    assert res.returncode == 2 and "does not exist" in res.stderr  # the target, before loading
    assert list(tmp_path.iterdir()) == []


def test_size_of_a_design_is_an_argument_error(tmp_path: Path) -> None:
    res = podsim("design", "size", "asymmetric-pod", "-o", str(tmp_path / "x.toml"))
    assert res.returncode == 2 and "is an explicit design, not an intent" in res.stderr
    assert "invalid argument" in res.stderr
