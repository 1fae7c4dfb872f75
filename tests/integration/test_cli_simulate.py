"""``podsim simulate`` end to end, as a user runs it (a real subprocess)."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest
from clirun import podsim

#: The first reference pod: these runs test the command on its fixed numbers and modes.
V1 = "industrial-pod-v1"

DOF_KEYS = {"body_surge", "body_heave", "body_pitch", "front_surge", "front_heave",
            "rear_surge", "rear_heave"}


def test_simulate_json_has_the_measures() -> None:
    res = podsim("simulate", V1, "--model", "7dof", "--profile", "linear", "--mean-accel", "0.5g",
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
    assert data["design"]["name"] == "industrial-pod-v1" and len(data["design"]["sha256"]) == 64
    assert data["settings"]["solver"] == "exact"


def test_simulate_out_writes_netcdf_csv_and_summary(tmp_path: Path) -> None:
    import xarray as xr

    out = tmp_path / "run"
    res = podsim("simulate", V1, "--model", "3dof", "--profile", "scurve", "--jerk", "3 m/s^3",
                 "--t-end", "12 s", "--out", str(out), "--keep", "full", "--csv")
    assert res.returncode == 0, res.stderr
    assert "scurve" in res.stdout
    assert {p.name for p in out.iterdir()} == {"results.nc", "results.csv", "summary.json",
                                               "podsim-manifest.json"}
    with xr.open_dataset(out / "results.nc") as ds:
        assert list(ds["dof"].values) == ["heave", "pitch", "roll"]
        assert ds.attrs["design"] == "industrial-pod-v1"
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
    res = podsim("simulate", V1, "--profile", str(f), "--json")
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
    res = podsim("simulate", V1, *args, "--out", str(out))
    assert res.returncode == 2, res.stdout + res.stderr
    assert field in res.stderr
    assert "Traceback" not in res.stderr
    assert "invalid argument" in res.stderr and "invalid design" not in res.stderr
    assert not out.exists()


def test_csv_profile_rejects_mean_accel(tmp_path: Path) -> None:
    f = tmp_path / "p.csv"
    f.write_text("t [s], a [m/s^2]\n0, 0\n1, 1\n")
    res = podsim("simulate", V1, "--profile", str(f), "--mean-accel", "0.3g")
    assert res.returncode == 2
    assert "--mean-accel" in res.stderr and "CSV" in res.stderr


def test_bare_numbers_are_si() -> None:
    res = podsim("simulate", V1, "--model", "3dof", "--duration", "10", "--mean-accel", "4.9",
                 "--speed", "100", "--dt", "0.01", "--json")
    assert res.returncode == 0, res.stderr
    e = json.loads(res.stdout)["maneuver"]
    assert e["mean_accel"] == pytest.approx(4.9) and e["duration"] == 10.0
    eq = json.loads(podsim("equilibrium", V1, "--speed", "100", "--json").stdout)
    assert eq["speed"] == 100.0


@pytest.mark.parametrize(("args", "warning"), [
    (["--profile", "constant", "--jerk", "3"], "--jerk = 3.0: is ignored"),
    (["--t-end", "5"], "--t-end = 5.0: is shorter than the maneuver (10 s)"),
    (["--set", "drive.front_share=0.4", "--set", "drive.front_share=0.5"],
     "--set drive.front_share is given more than once; the last value, '0.5', is used"),
])
def test_ignored_or_overridden_options_say_so(args: list[str], warning: str) -> None:
    res = podsim("simulate", V1, "--model", "3dof", "--dt", "0.01", "--json", *args)
    assert res.returncode == 0, res.stderr
    assert "warning: " + warning in " ".join(res.stderr.split())


def test_last_set_wins() -> None:
    res = podsim("equilibrium", V1, "--json", "--set", "operating.speed=50",
                 "--set", "operating.speed=60")
    assert res.returncode == 0 and json.loads(res.stdout)["speed"] == 60.0


def test_csv_without_a_unit_header_is_rejected(tmp_path: Path) -> None:
    """Regression: the first row of a headerless file was silently read as the header."""
    f = tmp_path / "nohead.csv"
    f.write_text("0, 0\n1, 1\n2, 0\n")
    res = podsim("simulate", V1, "--profile", str(f))
    assert res.returncode == 2
    assert "invalid argument" in res.stderr and "invalid design" not in res.stderr
    assert "must be a header naming each column's unit" in " ".join(res.stderr.split())


def test_csv_in_the_wrong_time_unit_is_refused_before_running(tmp_path: Path) -> None:
    """Hours written in a [min] column: 121 min, 1.5 x at 1 ms, ~7.8 GB of output."""
    f = tmp_path / "hours.csv"
    f.write_text("time [min], accel [g]\n0, 0\n1, 0.1\n120, 0.1\n121, 0\n")
    out = tmp_path / "never"
    res = podsim("simulate", V1, "--profile", str(f), "--out", str(out))
    assert res.returncode == 2
    message = " ".join(res.stderr.split())
    assert "--t-end/--dt" in message and "x 8 bytes = 7.84 GB" in message
    assert "time unit" in message and not out.exists()


def test_large_run_is_announced() -> None:
    # 200,001 samples x 66 signals of the 3-DOF view x 8 bytes = 106 MB > 100 MB.
    res = podsim("simulate", V1, "--model", "3dof", "--profile", "cruise", "--t-end", "2000",
                 "--dt", "0.01", "--json")
    assert res.returncode == 0, res.stderr
    assert "warning: large run: 200,001 samples" in " ".join(res.stderr.split())


def test_json_errors_go_to_stderr_as_json() -> None:
    res = podsim("simulate", V1, "--dt", "0", "--json")
    assert res.returncode == 2 and res.stdout == ""
    doc = json.loads(res.stderr)
    assert doc["error"] == "argument" and doc["exit_code"] == 2
    assert doc["problems"][0]["field"] == "--dt" and doc["problems"][0]["value"] == 0.0


def test_an_empty_out_is_an_argument_error_not_a_design_error() -> None:
    # The other argument errors are checked for the same in the test of bad input above.
    res = podsim("simulate", V1, "--out", "")
    assert res.returncode == 2
    assert "invalid argument" in res.stderr and "invalid design" not in res.stderr


def test_empty_out_is_an_error_not_the_current_folder(tmp_path: Path) -> None:
    """Regression: ``--out ''`` wrote the results into the current folder."""
    import os
    import subprocess
    import sys

    # Absolute source paths: the run happens in tmp_path.
    path = [str(Path(p).resolve()) for p in os.environ.get("PYTHONPATH", "").split(os.pathsep)
            if p]
    res = subprocess.run([sys.executable, "-m", "podsim", "simulate", "--out", ""],
                         capture_output=True, text=True, cwd=tmp_path, timeout=300,
                         check=False, env={**os.environ, "PYTHONPATH": os.pathsep.join(path)})
    assert res.returncode == 2 and "must not be empty" in res.stderr
    assert list(tmp_path.iterdir()) == []


def test_rerun_replaces_the_earlier_results_whole(tmp_path: Path) -> None:
    import os
    import stat

    from podsim.core.files import MANIFEST, write_folder

    out = tmp_path / "run"
    # An earlier podsim run that wrote a file this run does not write.
    write_folder(out, {"summary.json": "{}", "figures/old.png": b"old"})
    old = os.umask(0o022)
    try:
        res = podsim("simulate", V1, "--model", "3dof", "--dt", "0.01", "--out", str(out), "--csv")
    finally:
        os.umask(old)
    assert res.returncode == 0, res.stderr
    assert sorted(p.name for p in out.iterdir()) == [MANIFEST, "results.csv", "results.nc",
                                                    "summary.json"]
    assert stat.S_IMODE(out.stat().st_mode) == 0o755
    assert stat.S_IMODE((out / "results.csv").stat().st_mode) == 0o644
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_a_folder_of_the_users_is_not_touched(tmp_path: Path) -> None:
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    res = podsim("simulate", V1, "--out", str(mine))
    assert res.returncode == 2 and "podsim did not write" in " ".join(res.stderr.split())
    assert [p.name for p in mine.iterdir()] == ["notes.txt"]
