"""``podsim simulate`` refuses an unstable operating point, or runs it marked with
``--allow-unstable`` (a real subprocess).

The unstable design: the first reference pod (industrial-pod-v1) without the links' vertical
damping. Its EDS arrays are negatively damped above their transition speed (MODEL.md §4), and
without the links nothing else damps the magnet modules' heave in the 7-DOF view: those two
modes grow (slowly).
"""

from __future__ import annotations

import json

from clirun import podsim

#: The first reference pod: these runs test the command on its fixed numbers and modes.
V1 = "industrial-pod-v1"

UNDAMPED = ("--set", "modules[0].links.vertical_damping=0",
            "--set", "modules[1].links.vertical_damping=0")


def test_an_unstable_operating_point_is_refused_naming_its_modes() -> None:
    res = podsim("simulate", V1, *UNDAMPED, "--t-end", "0.2")
    assert res.returncode == 2, res.stderr
    assert "Traceback" not in res.stderr
    err = " ".join(res.stderr.split())
    assert "unstable operating point" in err
    assert "pure front magnet heave" in err and "pure rear magnet heave" in err
    assert "damping ratio -" in err and "--allow-unstable" in err
    assert res.stdout == ""


def test_allow_unstable_runs_and_marks_the_result(tmp_path: str) -> None:
    out = f"{tmp_path}/run"
    res = podsim("simulate", V1, *UNDAMPED, "--t-end", "0.2", "--allow-unstable", "--json",
                 "--out", out)
    assert res.returncode == 0, res.stderr
    data = json.loads(res.stdout)
    assert data["stability"]["stable"] is False
    assert any("front magnet heave" in m for m in data["stability"]["growing_modes"])
    assert data["maneuver"]["stable"] is False
    assert any("UNSTABLE" in w for w in data["warnings"])
    with open(f"{out}/summary.json", encoding="utf-8") as fh:
        assert json.load(fh)["stability"]["stable"] is False
    import xarray as xr

    with xr.open_dataset(f"{out}/results.nc") as ds:
        assert int(ds.attrs["stable"]) == 0 and "unstable" in ds.attrs["stability"]
    text = podsim("simulate", V1, *UNDAMPED, "--t-end", "0.2", "--allow-unstable")
    assert text.returncode == 0, text.stderr
    assert "UNSTABLE" in text.stdout and "stability: UNSTABLE" in text.stdout


def test_the_stable_reference_pod_says_so() -> None:
    res = podsim("simulate", V1, "--t-end", "0.2", "--json")
    assert res.returncode == 0, res.stderr
    data = json.loads(res.stdout)
    assert data["stability"] == {"stable": True, "growing_modes": []}
    names = [p["point"] for p in data["maneuver"]["passengers"]]
    assert names == ["front", "middle", "rear"]
    assert data["maneuver"]["units"]["settling_limit"] == "s"
