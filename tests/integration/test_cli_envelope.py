"""``podsim envelope`` end to end."""

from __future__ import annotations

import json

from clirun import podsim


def test_envelope_json() -> None:
    done = podsim("envelope", "industrial-pod-v1", "--json", "--samples", "3", "--tol", "2")
    assert done.returncode == 0, done.stderr
    data = json.loads(done.stdout)
    assert data["levitates"] is True and 20.0 < data["liftoff_speed"] < 40.0
    assert data["units"]["liftoff_speed"] == "m/s"
    assert len(data["points"]) == 3


def test_envelope_table_and_bad_option() -> None:
    done = podsim("envelope", "--samples", "2", "--tol", "5", "--cushion-gap", "0.4 mm")
    assert done.returncode == 0, done.stderr
    assert "lift-off speed" in done.stdout
    bad = podsim("envelope", "--cushion-gap", "-1 mm")
    assert bad.returncode == 2
    assert "--cushion-gap" in bad.stderr
