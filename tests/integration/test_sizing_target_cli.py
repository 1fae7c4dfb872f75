"""The command line with a pressure-ratio target: podsim size sizes the inlet, a target out of
reach is a design error naming the field; podsim equilibrium exports the figures of merit."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from clirun import podsim

from podsim.design import Intent, dumps, load, to_dict
from podsim.design.io import from_dict


def _intent_file(tmp_path: Path, ratio: float) -> Path:
    base = load("industrial-pod-v1")
    assert isinstance(base, Intent)
    data = to_dict(base)
    data["cushions"]["pad"]["inlet_diameter"] = "auto"
    data["cushions"]["pressure_ratio"] = ratio
    path = tmp_path / f"target-{ratio}.toml"
    path.write_text(dumps(from_dict(data)))
    return path


def test_size_chooses_the_inlet_for_the_target(tmp_path: Path) -> None:
    run = podsim("size", str(_intent_file(tmp_path, 0.7)), "--json")
    assert run.returncode == 0, run.stderr
    data = json.loads(run.stdout)
    # Solved to 1e-13 of the inlet bracket: the ratio to ~1e-11 (see test_sizing_target).
    assert data["pressure_ratio.main"] == pytest.approx(0.7, rel=1e-10)
    assert data["restrictor.main"].startswith("inlet 60.")
    assert "cushions.pressure_ratio" in data["restrictor.main"]


def test_target_out_of_reach_names_the_field(tmp_path: Path) -> None:
    run = podsim("size", str(_intent_file(tmp_path, 0.3)))
    assert run.returncode == 2
    assert "cushions.pressure_ratio = 0.3" in run.stderr
    assert "Traceback" not in run.stderr


def test_equilibrium_json_has_the_figures_of_merit() -> None:
    run = podsim("equilibrium", "industrial-pod-v1", "--json")
    assert run.returncode == 0, run.stderr
    data = json.loads(run.stdout)
    c = data["cushions"][0]
    for key in ("pressure_ratio", "cavity_ratio", "stiffness_ratio", "load_reserve"):
        assert c["units"][key] == "1" and c[key] > 0
    assert c["pad_displacement"] == 0.0 and c["mount_force"] is None
    pad = data["pads"][0]
    assert pad["stiffness_ratio_min"] <= c["stiffness_ratio"] <= pad["stiffness_ratio_max"]
