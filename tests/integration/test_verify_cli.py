"""``podsim verify`` end to end through typer, on the main app (in-process, so the tests can
patch the engines)."""

from __future__ import annotations

import json
import sys

import pytest
import typer
from typer.testing import CliRunner

from podsim.cli.app import app as podsim_app

pytest.importorskip("mujoco", reason="MuJoCo is the 'verify' extra (podsim[verify])")
pytest.importorskip("sympy", reason="sympy is the 'verify' extra (podsim[verify])")


@pytest.fixture(scope="module")
def app() -> typer.Typer:
    return podsim_app


def run(app: typer.Typer, *args: str) -> object:
    return CliRunner().invoke(app, ["verify", *args])


@pytest.mark.parametrize("args", [(), ("asymmetric-pod", "--model", "7dof")],
                         ids=["default", "asymmetric-7dof"])
def test_json_table_passes_the_targets(app: typer.Typer, args: tuple[str, ...]) -> None:
    res = run(app, *args, "--json")
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["passed"] is True
    assert data["design"]["name"] == (args[0] if args else "industrial-pod-v1")
    assert len(data["design"]["sha256"]) == 64
    assert data["model"] == (args[2] if args else "3dof")
    assert len(data["modes"]) == len(data["dofs"])
    for row in data["modes"]:
        assert row["mac_mujoco"] >= 0.99 and row["mac_symbolic"] >= 0.99
        if not row["rigid"]:
            assert abs(row["rel_error_mujoco"]) <= 5e-3
            assert abs(row["rel_error_symbolic"]) <= 1e-9
        else:
            assert row["rel_error_mujoco"] is None and row["f_mujoco_hz"] == 0.0
    assert {"mujoco", "sympy", "podsim"} <= set(data["versions"])
    assert data["settings"]["geometric_stiffness"] is True
    assert data["time_response"]["max_rel_difference"] <= 0.02
    assert {c["name"] for c in data["checks"]} >= {"frequency, ours vs MuJoCo (relative)",
                                                    "MAC, ours vs symbolic (lowest)"}
    b_checks = [c for c in data["checks"] if c["name"].startswith("maneuver input b")]
    assert len(b_checks) == 2 and all(c["passed"] for c in b_checks)


def test_table_output(app: typer.Typer) -> None:
    res = run(app, "asymmetric-pod")
    assert res.exit_code == 0, res.output
    assert "Verification of the 3dof model of 'asymmetric-pod'" in res.stdout
    assert "pure roll" in res.stdout and "FAIL" not in res.stdout
    assert "[m, rad]" in res.stdout


def test_bad_model_exits_2_naming_option_value_and_rule(app: typer.Typer) -> None:
    res = run(app, "--model", "4dof")
    assert res.exit_code == 2
    assert "--model" in res.stderr and "4dof" in res.stderr and "3dof, 7dof" in res.stderr
    assert "Traceback" not in res.output


def test_unknown_design_exits_2(app: typer.Typer) -> None:
    res = run(app, "no-such-pod")
    assert res.exit_code == 2
    assert "no-such-pod" in res.stderr


def test_missing_engine_exits_2_and_names_the_extra(app: typer.Typer,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "mujoco", None)  # import mujoco now raises ImportError
    res = run(app)
    assert res.exit_code == 2
    assert "MuJoCo is not installed" in res.stderr and "podsim[verify]" in res.stderr


def test_missed_target_exits_1_after_the_table(app: typer.Typer,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    from podsim.verify import compare

    monkeypatch.setattr(compare, "MAC_MIN", 1.5)  # no MAC can reach it
    res = run(app, "--json")
    assert res.exit_code == 1
    assert json.loads(res.stdout)["passed"] is False
    doc = json.loads(res.stderr)  # with --json the failure is JSON on stderr too
    assert doc["error"] == "check-failed" and doc["exit_code"] == 1
    assert "verification failed" in doc["message"] and "MAC" in doc["message"]
    res = run(app)
    assert res.exit_code == 1
    assert "verification failed" in res.stderr and "MAC" in res.stderr
