"""The podsim command end to end, as a user runs it (a real subprocess)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from clirun import podsim


@pytest.fixture(scope="module")
def broken(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from podsim.design import dumps, load

    path = tmp_path_factory.mktemp("bad") / "broken.toml"
    toml = dumps(load("industrial-pod-v1")).replace("nominal_gap = 0.001\n",
                                                   'nominal_gap = "3 kg"\n', 1)
    assert '"3 kg"' in toml
    path.write_text(toml, encoding="utf-8")
    return path


def test_validate_broken_file_exits_2_and_names_the_field(broken: Path) -> None:
    res = podsim("design", "validate", str(broken))
    assert res.returncode == 2
    assert "cushions.nominal_gap" in res.stderr
    assert "3 kg" in res.stderr
    assert "Traceback" not in res.stderr


def test_validate_preset() -> None:
    res = podsim("design", "validate", "industrial-pod-v1")
    assert res.returncode == 0, res.stderr
    assert "valid intent" in res.stdout


@pytest.fixture(scope="module")
def trim() -> dict[str, Any]:
    """``podsim equilibrium --json`` of the default pod, run once for the tests that read it."""
    res = podsim("equilibrium", "--json")
    assert res.returncode == 0, res.stderr
    data: dict[str, Any] = json.loads(res.stdout)
    return data


def test_equilibrium_json_balances(trim: dict[str, Any]) -> None:
    data = trim
    elements = data["cushions"] + data["magnets"]
    total = sum(e["force"] for e in elements)
    assert abs(total - data["weight"]) <= 1e-9 * data["weight"]
    kinds = {e["kind"] for e in elements}
    assert kinds == {"cushion", "magnet"}
    for key in ("mass", "inertia", "heave", "pitch", "roll"):
        assert key in data
    assert set(data["inertia"]) == {"xx", "yy", "zz"}
    assert data["units"]["inertia"] == "kg m^2" and data["units"]["heave"] == "m"
    for e in elements:
        assert set(e) >= {"name", "kind", "x", "y", "gap", "force", "stiffness", "damping"}
        assert e["units"]["gap"] == "m" and e["units"]["damping"] == "N s/m"


def test_size_json_reports_the_budget() -> None:
    res = podsim("size", "industrial-pod-v1", "--json")
    assert res.returncode == 0, res.stderr
    data = json.loads(res.stdout)
    assert data["air_flow_over_alpha_budget"] == pytest.approx(
        data["air_mass_flow_kg_s"] / 0.2, rel=1e-12)
    assert data["eds_load_share"] == pytest.approx(0.2, rel=1e-6)


def test_design_size_writes_a_valid_design(tmp_path: Path) -> None:
    out = tmp_path / "pod.toml"
    res = podsim("design", "size", "industrial-pod-v1", "-o", str(out))
    assert res.returncode == 0, res.stderr
    again = podsim("design", "validate", str(out))
    assert again.returncode == 0, again.stderr
    assert "valid design" in again.stdout


def test_bad_input_writes_nothing(broken: Path, tmp_path: Path) -> None:
    out = tmp_path / "never.toml"
    res = podsim("design", "size", str(broken), "-o", str(out))
    assert res.returncode == 2
    assert not out.exists()
    study_dir = tmp_path / "study"
    res = podsim("study", str(broken), "--out", str(study_dir))
    assert res.returncode == 2
    assert not study_dir.exists()
    assert list(tmp_path.iterdir()) == []


def test_off_design_speed(trim: dict[str, Any]) -> None:
    slow = json.loads(podsim("equilibrium", "--json", "--speed", "100 km/h").stdout)
    fast = trim
    # Below cruise the arrays lift less (Post: v^2/(v^2 + v_t^2)), the cushions more.
    assert slow["eds_force"] < fast["eds_force"]
    assert slow["speed"] == pytest.approx(100 / 3.6)
    res = podsim("equilibrium", "--speed", "3 kg")
    assert res.returncode == 2
    assert "--speed" in res.stderr


def test_unwritable_outputs_exit_2(tmp_path: Path) -> None:
    res = podsim("design", "size", "industrial-pod-v1", "-o", str(tmp_path / "no" / "x.toml"))
    assert res.returncode == 2
    assert "cannot be written" in res.stderr
    afile = tmp_path / "afile"
    afile.write_text("keep me", encoding="utf-8")
    res = podsim("study", "--out", str(afile))
    assert res.returncode == 2
    assert "not a folder" in " ".join(res.stderr.split())  # messages wrap
    assert afile.read_text(encoding="utf-8") == "keep me"
    assert "Traceback" not in res.stderr


def test_presets_are_listed_and_valid() -> None:
    import podsim as lib

    names = podsim("design", "list").stdout.split()
    assert {"industrial-pod-v1", "asymmetric-pod"} <= set(names)
    # Every listed preset through the function `design validate` calls (one process instead of
    # one per preset); the command itself on one of them here and in test_validate_preset.
    for name in names:
        assert lib.validate(name).name == name
    res = podsim("design", "validate", "asymmetric-pod", "--json")
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout)["valid"] is True
    res = podsim("size", "asymmetric-pod", "--json")
    assert res.returncode == 0, res.stderr


@pytest.mark.parametrize("view", ["3dof", "4dof", "7dof"])
def test_modes_json_has_the_issue_keys(view: str) -> None:
    res = podsim("modes", "--model", view, "--json")
    assert res.returncode == 0, res.stderr
    data = json.loads(res.stdout)
    assert data["view"] == view
    assert len(data["modes"]) == len(data["dofs"])
    freqs = [m["frequency_hz"] for m in data["modes"]]
    assert freqs == sorted(freqs)
    for m in data["modes"]:
        assert set(m) >= {"frequency_hz", "damped_natural_frequency_hz", "damped_frequency_hz",
                          "damping_ratio", "rigid", "shape", "node_x_m", "sense"}
        assert set(m["shape"]) == set(data["dofs"])
        assert max(m["shape"].values(), key=abs) == 1.0
    if view == "7dof":
        assert data["modes"][0]["rigid"] and data["modes"][0]["description"] == "rigid surge"


def test_modes_table_describes_the_modes() -> None:
    res = podsim("modes", "industrial-pod-v1", "--model", "3dof")
    assert res.returncode == 0, res.stderr
    assert "pure roll" in res.stdout and "heave–pitch, opposite sense" in res.stdout


def test_modes_rejects_an_unknown_view() -> None:
    res = podsim("modes", "--model", "5dof")
    assert res.returncode == 2
    assert "model = '5dof'" in res.stderr and "Traceback" not in res.stderr


def test_set_changes_the_design_for_one_run() -> None:
    res = podsim("modes", "--model", "7dof", "--json", "--set", "drive.mode=coupled",
                 "--set", "drive.stiffness=5 MN/m", "--set", "drive.damping=100 kN s/m")
    assert res.returncode == 0, res.stderr
    first = json.loads(res.stdout)["modes"][0]
    assert not first["rigid"] and first["description"] == "pure body surge"
    for bad, where in ((["--set", "drive"], "--set = 'drive'"),
                       (["--set", "cushions[99].gap=1 mm"], "cushions[99].gap"),
                       (["--set", "drive.mode=coupled"], "needs stiffness and damping")):
        res = podsim("equilibrium", *bad)
        assert res.returncode == 2 and where in res.stderr and "Traceback" not in res.stderr
