"""OpenFOAM end to end: a coarse plenum cushion, the failure path, the CLI, the cache.

Skipped (with the reason) only where OpenFOAM is absent. Meshes are the coarsest level (about
1,000 cells for the plenum), so the whole file runs in about a minute on 2 cores.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from podsim.cfd.cases.axisym import ThinFilmCase
from podsim.cfd.cases.plenum_case import PlenumCase
from podsim.cfd.openfoam.foam import have_openfoam
from podsim.cfd.openfoam.runner import run_cases
from podsim.cfd.studies.liftmap import build_map
from podsim.cli.app import app as podsim_app
from podsim.forces.gas import Ambient
from podsim.forces.tables import shipped_map

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not have_openfoam(), reason="OpenFOAM (blockMesh, rhoSimpleFoam) absent"),
]


@pytest.fixture(scope="module")
def plenum_and_failures(tmp_path_factory: pytest.TempPathFactory) -> tuple:
    root = tmp_path_factory.mktemp("plenum")
    good = PlenumCase(p_supply=9580.0, gap=1e-3, level=1)
    diverging = PlenumCase(p_supply=9580.0, gap=1e-3, level=1, limit_u=0.0)  # no start guard
    results = run_cases([good, diverging], jobs=2, timeout=300, progress=False,
                        work_root=root, cache_dir=Path(root) / "cache")
    return good, diverging, results, root


def test_coarse_plenum_end_to_end(plenum_and_failures: tuple) -> None:
    good, _, results, _ = plenum_and_failures
    res = results[0]
    assert res.status == "converged", res.reason
    assert abs(res.mass_imbalance) < 0.01  # mass balance in vs out
    # Lift is below the supply pressure over the footprint, and well above half of it (the
    # cavity is within ~15 % of p_s; the 47 mm lip land carries its falling film pressure).
    area = 3.141592653589793 * good.body_radius**2
    assert 0.6 * (good.p_supply - 100.0) * area < res.lift < (good.p_supply - 100.0) * area
    # This run reproduces the shipped map (same mesh and settings): the fit there is within
    # 0.8 % of its points; 1.5 % allows for interpolation to 9.58 kPa / 1 mm.
    assert res.lift == pytest.approx(float(shipped_map("cfd-circle").lift(9580.0, 1e-3)),
                                     rel=0.015)
    assert good.p_ambient < res.pressures["cavity"] < res.pressures["body"] < good.p_supply
    # the start-up guard is not active inside the cushion in the final field
    assert res.extra["cells_t_clipped_inside_body"] == 0
    rom = good.rom().evaluate(good.p_supply, good.gap, Ambient())
    assert 0.5 < res.mass_flow_in / float(rom.mass_flow) < 1.5


def test_diverging_case_is_reported_and_not_fitted(plenum_and_failures: tuple) -> None:
    good, diverging, results, _ = plenum_and_failures
    bad = results[1]
    assert bad.status == "failed"
    assert "solver crashed" in bad.reason and "temperature" in bad.reason
    report = build_map("plenum", [good, diverging], results, degree=1)
    assert [p["status"] for p in report.points] == ["converged", "failed"]
    assert report.fit is None  # one converged point cannot be fitted; the failure never is
    assert [r["p_supply"] for r in report.rom] == [9580.0]


def test_timeout_is_reported(tmp_path: Path) -> None:
    spec = PlenumCase(p_supply=9580.0, gap=1e-3, level=2)
    res = run_cases([spec], jobs=1, timeout=3.0, progress=False, work_root=tmp_path)[0]
    assert res.status == "failed" and "wall-time limit 3 s" in res.reason


def test_cli_case_json_and_cache(tmp_path: Path) -> None:
    runner = CliRunner()
    args = ["case", "--kind", "film", "--p-supply", "6 kPa", "--gap", "0.5 mm", "--json",
            "--cache-dir", str(tmp_path / "cache"), "--out", str(tmp_path / "case.json")]
    first = runner.invoke(podsim_app, ["cfd", *args])
    assert first.exit_code == 0, first.output
    data = json.loads(first.stdout)
    assert data["status"] == "converged" and data["lift"] > 0
    assert json.loads((tmp_path / "case.json").read_text())["key"] == data["key"]
    again = runner.invoke(podsim_app, ["cfd", *args])
    assert again.exit_code == 0
    assert json.loads(again.stdout)["lift"] == data["lift"]
    assert len(list((tmp_path / "cache").glob("*.json"))) == 1  # nothing recomputed


def test_cli_map_tiny(tmp_path: Path) -> None:
    out = tmp_path / "map.json"
    res = CliRunner().invoke(podsim_app, ["cfd",
        "map", "--kind", "film", "--pressures", "6 kPa,8 kPa", "--gaps", "0.5 mm,0.7 mm",
        "--degree", "1", "--cache-dir", str(tmp_path / "cache"), "--out", str(out)])
    assert res.exit_code == 0, res.output
    doc = json.loads(out.read_text())
    assert doc["provenance"]["command"].startswith("podsim cfd map --kind film")
    assert len(doc["points"]) == 4
    assert doc["fit"] is None or doc["fit"]["degree"] == 1


def test_film_baseline_point(tmp_path: Path) -> None:
    """cushion.md B4: 239.31 N at p_s 3 kPa, p_a 1 kPa, h 0.5 mm on 200 x 16 cells."""
    spec = ThinFilmCase(p_supply=3000.0, p_ambient=1000.0, gap=5e-4, level=3)
    res = run_cases([spec], jobs=1, timeout=240, progress=False, work_root=tmp_path)[0]
    assert res.status == "converged", res.reason
    assert res.lift == pytest.approx(239.31, rel=2e-3)
