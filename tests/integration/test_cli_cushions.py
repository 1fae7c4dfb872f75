"""``--cushions`` on ``podsim modes`` and ``podsim simulate`` end to end (a real subprocess)."""

from __future__ import annotations

import json

import pytest
from clirun import podsim

#: The first reference pod: these runs test the command on its fixed numbers and modes.
V1 = "industrial-pod-v1"


def test_modes_with_both_cushion_options() -> None:
    """The reference pod relaxes in ~1 ms: both options give the same body modes to 1e-3
    (omega tau ~ 0.03; see tests/validation/test_dynamic_cushions.py), the dynamic one has the
    pressure relaxation modes as well."""
    dyn = podsim("modes", V1, "--model", "3dof", "--cushions", "dynamic", "--json")
    qs = podsim("modes", V1, "--model", "3dof", "--cushions", "quasi-static", "--json")
    assert dyn.returncode == 0 and qs.returncode == 0, dyn.stderr + qs.stderr
    a, b = json.loads(dyn.stdout), json.loads(qs.stdout)
    assert a["cushions"] == "dynamic" and b["cushions"] == "quasi-static"
    assert len(a["internal_modes"]) == 40 and b["internal_modes"] == []
    for ma, mb in zip(a["modes"], b["modes"], strict=True):
        assert ma["damped_natural_frequency_hz"] == pytest.approx(
            mb["damped_natural_frequency_hz"], rel=1e-3)
    table = podsim("modes", V1, "--model", "3dof")
    assert "Internal modes" in table.stdout and "pressure relaxation" in table.stdout


@pytest.mark.parametrize("command", ["modes", "simulate"])
def test_unknown_cushion_option_exits_2_naming_it(command: str) -> None:
    res = podsim(command, "--cushions", "slow")
    assert res.returncode == 2
    assert "--cushions" in res.stderr and "'slow'" in res.stderr
    assert "Traceback" not in res.stderr


def test_simulate_takes_the_cushion_option() -> None:
    runs = {}
    for option in ("dynamic", "quasi-static"):
        res = podsim("simulate", V1, "--model", "3dof", "--t-end", "2", "--cushions", option,
                     "--json")
        assert res.returncode == 0, res.stderr
        runs[option] = json.loads(res.stdout)["maneuver"]
    # the same pod either way to 1e-3 (omega tau ~ 0.03 at its body modes)
    for dof, peak in runs["dynamic"]["peak"].items():
        assert peak == pytest.approx(runs["quasi-static"]["peak"][dof], rel=1e-3)
