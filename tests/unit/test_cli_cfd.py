"""``podsim cfd`` option errors are argument errors, named, before any case runs (in-process;
none of these needs OpenFOAM)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from podsim.cli.app import app


@pytest.mark.parametrize(("args", "option"), [
    (["case", "--kind", "square"], "--kind"),
    (["case", "--level", "9"], "--level"),
    (["case", "--p-supply", "50 Pa"], "--p-supply"),
    (["case", "--gap", "1 parsec"], "--gap"),
    (["case", "--iterations", "-1"], "--iterations"),
    (["case", "--guard"], "--guard"),
    (["case", "--timeout", "0 s"], "--timeout"),
    (["map", "--degree", "7"], "--degree"),
    (["map", "--gaps", "1 mm,1 mm"], "--gaps"),
    (["shapes", "--point", "everywhere"], "--point"),
    (["shapes", "--jobs", "0"], "--jobs"),
    (["shapes", "--pressure", "-5 kPa"], "--pressure"),
])
def test_cfd_option_errors_are_argument_errors(args: list[str], option: str) -> None:
    res = CliRunner().invoke(app, ["cfd", *args])
    assert res.exit_code == 2, res.output
    assert f"{option} = " in res.stderr
    assert "invalid argument" in res.stderr and "invalid design" not in res.stderr


def test_cfd_errors_as_json(tmp_path: Path) -> None:
    out = tmp_path / "case.json"
    res = CliRunner().invoke(app, ["cfd", "case", "--level", "9", "--json", "--out", str(out)])
    assert res.exit_code == 2
    doc = json.loads(res.stderr)
    assert doc["error"] == "argument" and doc["problems"][0]["field"] == "--level"
    assert not out.exists()


def test_cfd_out_is_checked_first(tmp_path: Path) -> None:
    res = CliRunner().invoke(app, ["cfd", "map", "--out", str(tmp_path / "no" / "map.json")])
    assert res.exit_code == 2 and "does not exist" in res.stderr


def test_shapes_runs_and_records_its_provenance(tmp_path: Path) -> None:
    out = tmp_path / "shapes.json"
    res = CliRunner().invoke(app, ["cfd", "shapes", "--point", "validation", "--cells", "40",
                                   "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert "regime (Reynolds film): Kn" in res.stdout
    doc = json.loads(out.read_text())
    assert list(doc["studies"]) == ["validation"] and len(doc["studies"]["validation"]["rows"])
    assert doc["provenance"]["regenerate"].startswith("podsim cfd shapes")
    assert doc["provenance"]["podsim_version"]
