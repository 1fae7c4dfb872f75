"""``podsim study`` end to end on the default design, and its HTML report in headless Chromium.

One real subprocess run (as ``make study`` does) writes the folder; the tests read it. The
screenshot goes to ``$PODSIM_ARTIFACTS`` when set, else to pytest's temporary folder, and its
path is printed.
"""

from __future__ import annotations

import base64
import io
import json
import os
import re
from pathlib import Path
from typing import Any

import pytest
from clirun import podsim

DOF_KEYS = {"body_surge_m", "body_heave_m", "body_pitch_rad", "front_surge_m", "front_heave_m",
            "rear_surge_m", "rear_heave_m"}
FIGURES = {"layout", "modes", "maneuver-accelerating", "maneuver-braking",
           "magnets-accelerating", "magnets-braking", "gaps", "profiles"}


@pytest.fixture(scope="module")
def study(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("study") / "results"
    res = podsim("study", "--out", str(out))
    assert res.returncode == 0, res.stderr
    assert "written to" in res.stdout
    return out


@pytest.fixture(scope="module")
def summary(study: Path) -> dict[str, Any]:
    data: dict[str, Any] = json.loads((study / "summary.json").read_text())
    return data


def test_study_writes_every_file(study: Path) -> None:
    names = {p.name for p in study.iterdir()}
    assert {"summary.json", "report.md", "report.html", "results.nc", "design.toml",
            "figures"} <= names
    assert {p.stem for p in (study / "figures").glob("*.png")} == FIGURES
    assert not [p for p in study.parent.iterdir() if p.name.startswith(".podsim-")]


def test_summary_has_the_keys_issue_4_asks_for(summary: dict[str, Any]) -> None:
    assert summary["podsim_version"]
    assert summary["design"]["name"] == "industrial-pod"
    assert len(summary["design"]["sha256"]) == 64
    assert {"heave_m", "pitch_rad", "elements"} <= set(summary["equilibrium"])
    assert summary["equilibrium"]["residual"]["force_over_weight"] < 1e-9
    assert [m["number"] for m in summary["modes"]["3dof"]] == [1, 2, 3]
    assert summary["modes"]["3dof"][0]["description"] == "pure roll"
    assert len(summary["modes"]["7dof"]) == 7
    runs = {(m["direction"], m["profile"]) for m in summary["maneuvers"]}
    assert runs == {(d, p) for d in ("accelerating", "braking")
                    for p in ("cruise", "constant", "linear", "scurve")}
    for m in summary["maneuvers"]:
        assert abs(m["mean_accel_m_s2"]) == pytest.approx(
            0.0 if m["profile"] == "cruise" else 4.903325)
        assert m["duration_s"] == 10.0
        for key in ("peak", "dynamic_peak", "settling_time_s"):
            assert set(m[key]) == DOF_KEYS
        assert isinstance(m["min_cushion_gap_m"], float)
        assert isinstance(m["min_magnet_gap_m"], float)


def test_summary_reflects_claims_4_to_6(summary: dict[str, Any]) -> None:
    by = {(m["direction"], m["profile"]): m for m in summary["maneuvers"]}
    for d in ("accelerating", "braking"):
        assert all(v == 0.0 for v in by[(d, "cruise")]["peak"].values())  # claim 4
        const, lin = by[(d, "constant")], by[(d, "linear")]
        for key in DOF_KEYS:  # claim 5a
            assert const["dynamic_peak"][key] < lin["dynamic_peak"][key]
        assert by[(d, "constant")]["peak_time_s"]["front_heave"] < 1.0  # claim 6
    verdicts = {c["claim"].split(":")[0]: c["holds"] for c in summary["claims"]}
    assert verdicts == {"4": True, "5a (accelerating)": True, "5b (accelerating)": False,
                        "6 (accelerating)": True, "5a (braking)": True,
                        "5b (braking)": False, "6 (braking)": True}


def test_summary_has_the_nonlinear_check(summary: dict[str, Any], study: Path) -> None:
    by = {m["name"]: m["nonlinear_check"] for m in summary["maneuvers"]}
    assert by["braking-constant"]["touchdown"] is True
    assert by["braking-constant"]["touchdown_time_s"] < 1.0
    assert by["accelerating-cruise"]["touchdown"] is False
    assert "linear against nonlinear cushion law" in (study / "report.md").read_text()


def test_summary_has_the_verification_table(summary: dict[str, Any]) -> None:
    pytest.importorskip("mujoco", reason="the verify extra is not installed")
    views = summary["verification"]["views"]
    assert set(views) == {"3dof", "7dof"}
    for data in views.values():
        assert data["passed"] is True
        assert data["time_response"]["reference"].startswith("podsim simulate")


def test_results_netcdf_holds_every_run(study: Path, summary: dict[str, Any]) -> None:
    import xarray as xr

    with xr.open_dataset(study / "results.nc", engine="scipy") as ds:
        assert ds.sizes["maneuver"] == len(summary["maneuvers"])
        assert set(ds["maneuver"].values) == {m["name"] for m in summary["maneuvers"]}
        assert ds.attrs["design_sha256"] == summary["design"]["sha256"]
        run = ds.sel(maneuver="braking-linear")
        peak = float(abs(run["displacement"].sel(dof="body_heave")).max())
        entry = next(m for m in summary["maneuvers"] if m["name"] == "braking-linear")
        assert peak == pytest.approx(entry["peak"]["body_heave_m"], rel=1e-12)


def test_markdown_report_links_every_figure(study: Path) -> None:
    text = (study / "report.md").read_text()
    for name in FIGURES:
        assert f"figures/{name}.png" in text
    assert "## Modes: 7dof" in text and "## Maneuvers" in text
    assert "braking-linear" in text


def test_html_report_in_headless_chromium(study: Path) -> None:
    import browser
    from matplotlib.image import imread

    if browser.find_chromium() is None:
        pytest.skip("no Chromium binary; `make system-deps` installs Debian's chromium as root")
    html = (study / "report.html").read_text()
    assert not re.search(r'(src|href)="(?!data:|#)', html)  # self-contained: opens offline
    embedded = re.findall(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', html)
    assert len(embedded) == len(FIGURES)
    for data in embedded:
        assert imread(io.BytesIO(base64.b64decode(data)), format="png").size > 0
    result = browser.probe(study / "report.html")
    assert result.done
    assert len(result.images) == len(FIGURES)
    for img in result.images:
        assert img.src_scheme == "data:image/png"
        assert img.status == "decoded" and img.natural_width > 0
        assert img.opaque == pytest.approx(1.0)  # the whole figure drew: no truncated data
    artifacts = Path(os.environ.get("PODSIM_ARTIFACTS", study.parent))
    artifacts.mkdir(parents=True, exist_ok=True)
    shot = browser.screenshot(study / "report.html", artifacts / "study-report.png")
    assert shot.stat().st_size > 10_000
    print(f"study report screenshot: {shot}")
