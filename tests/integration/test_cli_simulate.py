"""``podsim simulate`` end to end, as a user runs it (a real subprocess)."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest
from clirun import podsim

DOF_KEYS = {"body_surge", "body_heave", "body_pitch", "front_surge", "front_heave",
            "rear_surge", "rear_heave"}


def test_simulate_json_has_the_measures() -> None:
    res = podsim("simulate", "--model", "7dof", "--profile", "linear", "--mean-accel", "0.5g",
                 "--duration", "10s", "--braking", "--json")
    assert res.returncode == 0, res.stderr
    data = json.loads(res.stdout)
    e = data["maneuver"]
    assert e["name"] == "braking-linear" and e["direction"] == "braking"
    assert e["mean_accel"] == pytest.approx(-4.903325)
    assert e["t_end"] == pytest.approx(15.0)
    for key in ("peak", "dynamic_peak", "settling_time"):
        assert set(e[key]) == DOF_KEYS
    assert e["units"]["peak"]["body_pitch"] == "rad" and e["units"]["t_end"] == "s"
    assert e["min_cushion_gap"] < 0  # the default design touches down here; see the warning
    assert any("closes" in w for w in data["warnings"])
    assert data["design"]["name"] == "industrial-pod" and len(data["design"]["sha256"]) == 64
    assert data["settings"]["solver"] == "exact"


def test_simulate_out_writes_netcdf_csv_and_summary(tmp_path: Path) -> None:
    import xarray as xr

    out = tmp_path / "run"
    res = podsim("simulate", "--model", "3dof", "--profile", "scurve", "--jerk", "3 m/s^3",
                 "--t-end", "12 s", "--out", str(out))
    assert res.returncode == 0, res.stderr
    assert "scurve" in res.stdout
    assert {p.name for p in out.iterdir()} == {"results.nc", "results.csv", "summary.json"}
    with xr.open_dataset(out / "results.nc", engine="scipy") as ds:
        assert list(ds["dof"].values) == ["heave", "pitch", "roll"]
        assert ds.attrs["design"] == "industrial-pod"
        assert ds.attrs["profile"] == "scurve"
        assert json.loads(ds.attrs["profile_settings"])["jerk_limit_m_s3"] == 3.0
        q = ds["displacement"].values
        t = ds["time"].values
    with open(out / "results.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    header = rows[0]
    assert header[:3] == ["time [s]", "profile_accel [m/s^2]", "profile_speed [m/s]"]
    assert "pitch [rad]" in header and "gap_c01 [m]" in header and "force_c01 [N]" in header
    table = np.array(rows[1:], dtype=float)
    np.testing.assert_array_equal(table[:, 0], t)  # repr() round-trips floats exactly
    np.testing.assert_array_equal(table[:, header.index("pitch [rad]")], q[:, 1])
    summary = json.loads((out / "summary.json").read_text())
    assert summary["maneuver"]["profile"] == "scurve"


def test_simulate_a_csv_profile(tmp_path: Path) -> None:
    f = tmp_path / "brake.csv"
    f.write_text("time [s], accel [g]\n0, 0\n1, 0.2\n3, 0.2\n4, 0\n")
    res = podsim("simulate", "--profile", str(f), "--json")
    assert res.returncode == 0, res.stderr
    e = json.loads(res.stdout)["maneuver"]
    assert e["profile"] == "table" and e["duration"] == 4.0
    assert e["mean_accel"] == pytest.approx(0.15 * 9.80665)
    assert e["t_end"] == pytest.approx(6.0)


@pytest.mark.parametrize(("args", "field"), [
    (["--profile", "zigzag"], "--profile"),
    (["--mean-accel", "-0.5g"], "--mean-accel"),
    (["--mean-accel", "fast"], "--mean-accel"),
    (["--duration", "10 kg"], "--duration"),
    (["--profile", "scurve", "--jerk", "0.5 m/s^3"], "--jerk"),
    (["--dt", "0 s"], "--dt"),
    (["--t-end", "-3 s"], "--t-end"),
    (["--model", "9dof"], "--model"),
    (["--solver", "euler"], "--solver"),
])
def test_simulate_bad_input_exits_2_naming_the_option(tmp_path: Path, args: list[str],
                                                      field: str) -> None:
    out = tmp_path / "never"
    res = podsim("simulate", *args, "--out", str(out))
    assert res.returncode == 2, res.stdout + res.stderr
    assert field in res.stderr
    assert "Traceback" not in res.stderr
    assert not out.exists()


def test_csv_profile_rejects_mean_accel(tmp_path: Path) -> None:
    f = tmp_path / "p.csv"
    f.write_text("t, a\n0, 0\n1, 1\n")
    res = podsim("simulate", "--profile", str(f), "--mean-accel", "0.3g")
    assert res.returncode == 2
    assert "--mean-accel" in res.stderr and "CSV" in res.stderr
