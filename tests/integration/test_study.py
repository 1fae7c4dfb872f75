"""The study end to end on the default design, through the library call the command line makes
(:func:`podsim.study.run_study`), and its HTML report in headless Chromium.

One full study writes the folder; the tests read it and the summary object it returns. Two
small studies (two maneuvers, no figures) show that the worker processes give the same
results as one process. The screenshot goes to ``$PODSIM_ARTIFACTS`` when set, else to
pytest's temporary folder, and its path is printed.
"""

from __future__ import annotations

import base64
import dataclasses
import io
import json
import os
import re
from pathlib import Path
from typing import Any

import pytest

from podsim.core.errors import ArgumentError, DesignError
from podsim.core.progress import Progress
from podsim.study import StudySettings, StudySummary, run_study

DOFS = {"body_surge", "body_heave", "body_pitch", "front_surge", "front_heave", "rear_surge",
        "rear_heave"}
FIGURES = {"layout", "modes", "maneuver-accelerating", "maneuver-braking",
           "magnets-accelerating", "magnets-braking", "gaps", "profiles", "transmissibility",
           "guideway-psd", "campbell", "root-locus"}


@pytest.fixture(scope="module")
def events() -> list[Progress]:
    return []


@pytest.fixture(scope="module")
def result(tmp_path_factory: pytest.TempPathFactory, events: list[Progress]
           ) -> tuple[Path, StudySummary]:
    out = tmp_path_factory.mktemp("study") / "results"
    return out, run_study("industrial-pod-v1", out, progress=events.append)


@pytest.fixture(scope="module")
def study(result: tuple[Path, StudySummary]) -> Path:
    return result[0]


@pytest.fixture(scope="module")
def summary(study: Path) -> dict[str, Any]:
    def strict(name: str) -> None:
        raise AssertionError(f"summary.json holds {name}, which is not JSON")

    data: dict[str, Any] = json.loads((study / "summary.json").read_text(),
                                      parse_constant=strict)
    return data


def test_study_writes_every_file(study: Path) -> None:
    names = {p.name for p in study.iterdir()}
    assert {"summary.json", "report.md", "report.html", "results.nc", "design.toml",
            "figures"} <= names
    assert {p.stem for p in (study / "figures").glob("*.png")} == FIGURES
    assert not [p for p in study.parent.iterdir() if p.name.startswith(".podsim-")]


def test_progress_goes_through_the_callback_in_order(events: list[Progress]) -> None:
    assert events and all(isinstance(e, Progress) for e in events)
    steps = [e.index for e in events]
    assert steps == sorted(steps) and steps[0] == 1 and steps[-1] == events[-1].total
    assert [e.detail for e in events if e.step == "maneuvers"][-1] == "braking-scurve (8/8)"
    assert sum(e.step == "nonlinear check" for e in events) == 8


def test_summary_json_is_the_returned_summary(result: tuple[Path, StudySummary],
                                              summary: dict[str, Any]) -> None:
    assert result[1].to_dict() == summary


def test_summary_says_where_the_time_went(summary: dict[str, Any], study: Path) -> None:
    """Every part is timed once, in the process that ran it, in summary.json (not in the
    reports, which it would make differ from run to run)."""
    parts = [t["part"] for t in summary["timing"]]
    assert len(parts) == len(set(parts))
    assert {"load, size, equilibrium and modes", "linear maneuvers", "claims", "verdict",
            "reports", "damping sweep and speed-varying EDS", "stability across speed",
            "ride over rough guideways", "verification 3dof", "verification 7dof"} <= set(parts)
    assert sum(p.startswith("nonlinear check ") for p in parts) == 8
    assert {p.removeprefix("figure ") for p in parts if p.startswith("figure ")} \
        == FIGURES - {"transmissibility", "guideway-psd", "campbell", "root-locus"}
    for t in summary["timing"]:
        assert t["process"] in ("main", "worker")
        assert 0.0 <= t["wall"] and 0.0 <= t["cpu"] and t["peak_memory"] > 10.0
    assert summary["timing"][0]["units"] == {"wall": "s", "cpu": "s", "peak_memory": "MB"}
    assert "peak_memory" not in (study / "report.md").read_text()


def test_summary_has_the_measures_with_their_units(summary: dict[str, Any]) -> None:
    assert summary["podsim_version"]
    assert summary["design"] == {"name": "industrial-pod-v1", "sha256": summary["design"]["sha256"],
                                 "source": "industrial-pod-v1"}
    assert len(summary["design"]["sha256"]) == 64
    eq = summary["equilibrium"]
    assert {"heave", "pitch", "cushions", "magnets"} <= set(eq)
    assert eq["units"]["heave"] == "m" and eq["units"]["pitch"] == "rad"
    assert eq["residual_over_weight"] < 1e-9
    assert [m["number"] for m in summary["modes"]["3dof"]["modes"]] == [1, 2, 3]
    assert summary["modes"]["3dof"]["modes"][0]["description"] == "pure roll"
    assert len(summary["modes"]["7dof"]["modes"]) == 7
    runs = {(m["direction"], m["profile"]) for m in summary["maneuvers"]}
    assert runs == {(d, p) for d in ("accelerating", "braking")
                    for p in ("cruise", "constant", "linear", "scurve")}
    for m in summary["maneuvers"]:
        assert abs(m["mean_accel"]) == pytest.approx(
            0.0 if m["profile"] == "cruise" else 4.903325)
        assert m["duration"] == 10.0 and m["units"]["duration"] == "s"
        for key in ("peak", "dynamic_peak", "settling_time", "settling_cut_off"):
            assert set(m[key]) == DOFS
        assert m["units"]["peak"]["body_pitch"] == "rad"
        assert m["units"]["peak"]["body_heave"] == "m"
        assert isinstance(m["min_cushion_gap"], float)
        assert isinstance(m["min_magnet_gap"], float)
    assert summary["settings"]["profiles"] == ["cruise", "constant", "linear", "scurve"]
    assert summary["settings"]["units"]["mean_accel"] == "m/s^2"


def test_summary_has_the_ride_stability_and_speed_parts(summary: dict[str, Any],
                                                        study: Path) -> None:
    ride = summary["ride"]
    assert [r["spectrum"] for r in ride["runs"]] == ["german-low", "german-high"]
    for r in ride["runs"]:
        assert {p["point"] for p in r["comfort"]} == {"front", "middle", "rear"}
        assert r["agreement"] and all(a["ratio"] > 0 for a in r["agreement"])
    for m in summary["maneuvers"]:
        assert {p["point"] for p in m["comfort"]} == {"front", "middle", "rear"}
    stab = summary["stability"]
    assert [v["variant"] for v in stab["variants"]] == ["hybrid", "eds-only"]
    assert isinstance(stab["stable"], bool) and "critical_speeds" in stab
    models = {r["model"] for r in summary["speed_models"]["runs"]}
    assert models == {"linear-fixed", "ltv", "nonlinear-varying"}
    text = (study / "report.md").read_text()
    for heading in ("## Ride comfort and rough guideways", "## Stability across the speed range",
                    "## Fixed against speed-varying EDS"):
        assert heading in text


def test_summary_reflects_claims_4_to_6(summary: dict[str, Any]) -> None:
    by = {(m["direction"], m["profile"]): m for m in summary["maneuvers"]}
    for d in ("accelerating", "braking"):
        assert all(v == 0.0 for v in by[(d, "cruise")]["peak"].values())  # claim 4
        const, lin = by[(d, "constant")], by[(d, "linear")]
        for key in DOFS:  # claim 5a
            assert const["dynamic_peak"][key] < lin["dynamic_peak"][key]
        assert by[(d, "constant")]["peak_time"]["front_heave"] < 1.0  # claim 6
    verdicts = {c["claim"].split(":")[0]: c["holds"] for c in summary["claims"]}
    # 5b judged within the maneuver against one band (MODEL.md §12) holds; the step off after
    # T is a finding beside it, not judged.
    assert verdicts == {"4": True, "5a (accelerating)": True, "5b (accelerating)": True,
                        "5b after T (accelerating)": None, "6 (accelerating)": True,
                        "5a (braking)": True, "5b (braking)": True,
                        "5b after T (braking)": None, "6 (braking)": True}
    assert [c["finding"] for c in summary["claims"]].count(True) == 2


def test_summary_has_the_nonlinear_check(summary: dict[str, Any], study: Path) -> None:
    by = {m["name"]: m["nonlinear_check"] for m in summary["maneuvers"]}
    assert by["braking-constant"]["touchdown"] is True
    assert by["braking-constant"]["touchdown_time"] < 1.0
    assert by["accelerating-cruise"]["touchdown"] is False
    assert "linear against nonlinear cushion law" in (study / "report.md").read_text()


def test_summary_has_the_verification_table(summary: dict[str, Any]) -> None:
    pytest.importorskip("mujoco", reason="the verify extra is not installed")
    views = summary["verification"]
    assert set(views) == {"3dof", "7dof"} and summary["verification_skipped"] is None
    for data in views.values():
        assert data["passed"] is True
        assert data["time_response"]["reference"].startswith("podsim simulate")


def test_results_netcdf_holds_every_run(study: Path, summary: dict[str, Any]) -> None:
    """The default study keeps the summary of each run (a few MB at most), not its traces."""
    import xarray as xr

    assert (study / "results.nc").stat().st_size < 3e6
    with xr.open_dataset(study / "results.nc") as ds:
        assert ds.sizes["maneuver"] == len(summary["maneuvers"])
        assert set(ds["maneuver"].values) == {m["name"] for m in summary["maneuvers"]}
        assert ds.attrs["design_sha256"] == summary["design"]["sha256"]
        assert "time" not in ds.dims
        run = ds.sel(maneuver="braking-linear")
        peak = float(run["peak"].sel(dof="body_heave"))
        entry = next(m for m in summary["maneuvers"] if m["name"] == "braking-linear")
        assert peak == pytest.approx(entry["peak"]["body_heave"], rel=1e-12)


def test_markdown_report_links_every_figure_and_holds_no_html(study: Path) -> None:
    text = (study / "report.md").read_text()
    for name in FIGURES:
        assert f"figures/{name}.png" in text
    assert "## Modes: 7dof" in text and "## Maneuvers" in text
    assert "braking-linear" in text
    assert not re.search(r"(?<!\\)&(#\d+|#x[0-9a-fA-F]+|[A-Za-z]\w*);", text)  # no entities
    assert not re.search(r"(?<!\\)<", text)  # no tags
    assert "(\\> 0.1)" in text  # the warnings' "> 0.1", escaped for Markdown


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


#: Plumbing, not physics: two short maneuvers (the module's study has the full ones).
SMALL = StudySettings(profiles=("cruise", "constant"), directions=("braking",), duration=2.0,
                      t_end=3.0, skip=frozenset({"figures", "ride", "stability", "speed"}),
                      jobs=1)


def _same(a: Any, b: Any, path: str = "") -> list[str]:
    """Where two summaries differ: text, flags and structure exactly, numbers to 1e-12."""
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys():
            return [f"{path}: keys {sorted(a)} != {sorted(b)}"]
        return [d for k in a for d in _same(a[k], b[k], f"{path}.{k}")]
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{path}: lengths {len(a)} != {len(b)}"]
        return [d for i, (x, y) in enumerate(zip(a, b, strict=True))
                for d in _same(x, y, f"{path}[{i}]")]
    if isinstance(a, float) and isinstance(b, float):
        return [] if a == pytest.approx(b, rel=1e-12, abs=1e-300) else [f"{path}: {a!r} != {b!r}"]
    return [] if a == b else [f"{path}: {a!r} != {b!r}"]


def test_worker_processes_and_the_cache_give_the_same_results(tmp_path: Path) -> None:
    """The nonlinear reruns, the damping sweep and the verification in a worker process (it
    rebuilds the equilibrium from the explicit design) give the same summary as one process;
    a third run reads the verification from the cache the second stored, says so, and gives
    the second's verification exactly.

    Numbers agree to 1e-12, not always to the bit: run after other tests in one process, the
    verification's eigen-solutions have differed in their last bits from a fresh worker's
    (LAPACK's SIMD paths depend on memory alignment). The linear runs, computed in this process
    both times, give a byte-identical results file."""
    folder = tmp_path / "cache"
    one = run_study("industrial-pod-v1", tmp_path / "one", SMALL, cache=False)
    two = run_study("industrial-pod-v1", tmp_path / "two", dataclasses.replace(SMALL, jobs=2),
                    cache=folder)
    # The third needs only the verification: one linear run, no nonlinear reruns.
    three = run_study("industrial-pod-v1", tmp_path / "three", dataclasses.replace(
        SMALL, profiles=("constant",),
        skip=frozenset({"figures", "nonlinear", "ride", "stability", "speed"})), cache=folder)
    # Only the setting itself and where the verification came from differ.
    if one.verification is not None:  # None: MuJoCo or sympy missing, nothing to cache
        assert one.verification_source == {v: "computed (no cache)" for v in ("3dof", "7dof")}
        assert two.verification_source is not None and three.verification_source is not None
        assert all(s.startswith("computed and stored")
                   for s in two.verification_source.values())
        assert all(s.startswith("read from the verification cache")
                   for s in three.verification_source.values())
        assert "read from the verification cache" in (tmp_path / "three" / "report.md"
                                                       ).read_text()
    assert _same(dataclasses.replace(two, settings=SMALL, verification_source=None,
                                     timing=None).to_dict(),
                 dataclasses.replace(one, verification_source=None, timing=None).to_dict()) == []
    # the same parts were timed, in the same order; with jobs 2 some ran in the worker
    assert one.timing is not None and two.timing is not None
    assert [t.part for t in one.timing] == [t.part for t in two.timing]
    assert {t.process for t in one.timing} == {"main"}
    assert "worker" in {t.process for t in two.timing}
    assert three.verification is not None or one.verification is None
    assert ({v: r.to_dict() for v, r in (three.verification or {}).items()}
            == {v: r.to_dict() for v, r in (two.verification or {}).items()})
    for name in ("report.md", "results.nc"):
        assert (tmp_path / "one" / name).read_bytes() != b""
    assert ((tmp_path / "one" / "results.nc").read_bytes()
            == (tmp_path / "two" / "results.nc").read_bytes())
    assert [m.nonlinear_check is not None for m in one.maneuvers] == [True, True]
    assert not (tmp_path / "one" / "figures").exists()


def test_skipped_parts_are_said_so(tmp_path: Path) -> None:
    found = run_study("industrial-pod-v1", tmp_path / "out", dataclasses.replace(
        SMALL, profiles=("constant",),
        skip=frozenset({"figures", "nonlinear", "verification", "ride", "stability", "speed"})))
    assert found.verification is None
    assert found.verification_skipped == "skipped by the study's settings"
    assert all(m.nonlinear_check is None for m in found.maneuvers)
    assert "Not run: skipped by the study's settings" in (tmp_path / "out" / "report.md"
                                                           ).read_text()


def test_bad_input_writes_nothing(tmp_path: Path) -> None:
    from podsim.design import dumps, load

    broken = tmp_path / "broken.toml"
    broken.write_text(dumps(load("industrial-pod-v1")).replace("nominal_gap = 0.001\n",
                                                             'nominal_gap = "3 kg"\n', 1))
    with pytest.raises(DesignError, match="nominal_gap"):
        run_study(broken, tmp_path / "never")
    assert not (tmp_path / "never").exists()
    afile = tmp_path / "afile"
    afile.write_text("keep me", encoding="utf-8")
    with pytest.raises(ArgumentError, match="not a folder"):  # an argument, not the design
        run_study("industrial-pod-v1", afile, SMALL)
    assert afile.read_text(encoding="utf-8") == "keep me"
    with pytest.raises(ArgumentError, match="settings"):
        run_study("industrial-pod-v1", tmp_path / "never", {"jobs": 2})  # type: ignore[arg-type]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile", "broken.toml"]
