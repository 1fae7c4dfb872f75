"""The shipped CFD map, its fit, the design hook and the map bookkeeping (no OpenFOAM)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from podsim.assembly.build import pad_model
from podsim.cfd.cases.axisym import ThinFilmCase
from podsim.cfd.openfoam.runner import CaseResult
from podsim.cfd.studies.liftmap import build_map, stiffness_check
from podsim.cli.app import app as podsim_app
from podsim.core.errors import DesignError
from podsim.design import Design
from podsim.forces.cushion_map import CushionMap
from podsim.forces.tables import SHIPPED, shipped_document, shipped_map


@pytest.fixture(params=sorted(SHIPPED))
def name(request: pytest.FixtureRequest) -> str:
    return str(request.param)


def test_shipped_map_has_provenance_and_per_point_status(name: str) -> None:
    doc = shipped_document(name)
    prov = doc["provenance"]
    for key in ("openfoam_version", "podsim_version", "date", "command", "case_parameters",
                "status_counts"):
        assert prov.get(key), key
    assert prov["command"].startswith("podsim cfd map")
    assert len(doc["points"]) >= 20  # a map small enough to fit, large enough for degree 2
    assert {p["status"] for p in doc["points"]} <= {"converged", "unconverged", "failed"}
    for p in doc["points"]:
        assert p["reason"]  # every point says why it has its status


def test_fit_uses_only_converged_points(name: str) -> None:
    doc = shipped_document(name)
    good = {(p["p_supply"], p["gap"]): p["lift"] for p in doc["points"]
            if p["status"] == "converged"}
    table = doc["fit"]["table"]
    fitted = dict(zip(zip(table["p_supply"], table["gap"], strict=True), table["lift"],
                      strict=True))
    assert fitted == good


def test_fitted_model_reproduces_the_shipped_map_within_its_stated_error(name: str) -> None:
    doc = shipped_document(name)
    model = shipped_map(name)
    stated = doc["fit"]["max_relative_error"]
    assert stated < 0.05  # the map is smooth: a quadratic in logs fits it to a few percent
    for p in doc["points"]:
        if p["status"] == "converged":
            rel = float(model.lift(p["p_supply"], p["gap"])) / p["lift"] - 1.0
            assert abs(rel) <= stated * (1 + 1e-9) + 1e-12


def test_fit_stiffness_is_its_derivative(name: str) -> None:
    model = shipped_map(name)
    p, h, dh = 9580.0, 1.0e-3, 1e-7
    fd = -(float(model.lift(p, h + dh)) - float(model.lift(p, h - dh))) / (2 * dh)
    assert float(model.stiffness(p, h)) == pytest.approx(fd, rel=1e-6)


def test_design_selects_the_shipped_model(design: Design, name: str) -> None:
    from podsim.design.schema import MapGeometry

    pad = MapGeometry(type="map", radius=0.6, table=name, degree=2, damping=1e4)  # type: ignore[arg-type]
    model = pad_model(pad, design.tube)
    assert isinstance(model, CushionMap)
    ref = shipped_map(name, degree=2)
    assert float(model.lift(9580.0, 1e-3)) == float(ref.lift(9580.0, 1e-3))
    with pytest.raises(ValueError, match="exactly one of points"):
        MapGeometry(type="map", radius=0.6, degree=2, damping=1e4)  # type: ignore[call-arg]
    with pytest.raises(ValueError, match="tube pressure"):
        pad_model(pad, design.tube.model_copy(update={"pressure": 1000.0}))


def _result(spec: ThinFilmCase, status: str, lift: float) -> CaseResult:
    return CaseResult(key=spec.key(), label=spec.label, params=spec.params(),
                      status=status, reason="test", lift=lift, mass_flow_in=1e-3,  # type: ignore[arg-type]
                      mass_flow_out=1e-3)


def test_build_map_never_fits_failed_or_unconverged_points() -> None:
    specs = [ThinFilmCase(p_supply=p, gap=h, dump=True)
             for p in (6e3, 8e3, 10e3) for h in (5e-4, 7e-4, 9e-4)]
    status = ["converged"] * 9
    status[4], status[7] = "failed", "unconverged"
    lifts = [100.0 * (s.p_supply / 6e3) * (7e-4 / s.gap) ** 0.2 for s in specs]
    lifts[4] = lifts[7] = 1e9  # would wreck the fit if used
    results = [_result(s, st, f) for s, st, f in zip(specs, status, lifts, strict=True)]
    report = build_map("film", specs, results, degree=2)
    assert report.fit is not None
    assert len(report.fit.table_lift) == 7 and max(report.fit.table_lift) < 1e3
    assert report.fit.max_relative_error < 1e-6  # the data is an exact power law
    assert len(report.rom) == 7
    rows = stiffness_check(report.fit, [(s, r) for s, r in zip(specs, results, strict=True)
                                        if r.converged])
    assert rows and all(math.isfinite(r["k_fd"]) for r in rows)


def test_power_law_stiffness_check_agrees() -> None:
    ps, hs = np.meshgrid([6e3, 8e3, 1e4], [5e-4, 7e-4, 9e-4, 1.1e-3])
    lift = 1e4 * (ps / 1e4) / (hs / 1e-3)  # F ~ p/h: k = F/h exactly
    fit = CushionMap.fit(ps, hs, lift, ambient_pressure=0.5, degree=2)
    assert float(fit.stiffness(8e3, 7e-4)) == pytest.approx(
        float(fit.lift(8e3, 7e-4)) / 7e-4, rel=1e-3)


@pytest.mark.parametrize(
    ("args", "field"),
    [
        (["case", "--gap", "1 banana"], "--gap"),
        (["case", "--gap", "-1 mm"], "--gap"),
        (["case", "--gap", "1 parsec"], "--gap"),
        (["map", "--pressures", "6 kPa,2 MPa"], "--pressures"),
        (["case", "--p-supply", "3 m"], "--p-supply"),
        (["case", "--p-supply", "50 Pa"], "--p-supply"),
        (["case", "--kind", "square"], "--kind"),
        (["case", "--level", "9"], "--level"),
        (["map", "--gaps", "1 mm,1 mm"], "--gaps"),
        (["map", "--pressures", ""], "--pressures"),
        (["map", "--jobs", "0"], "--jobs"),
    ],
)
def test_cli_bad_input_names_the_option(args: list[str], field: str) -> None:
    res = CliRunner().invoke(podsim_app, ["cfd", *args])
    assert res.exit_code == 2, res.output
    assert field in res.output and "error" in res.output


def test_design_error_is_a_value_error() -> None:
    assert issubclass(DesignError, ValueError)


def test_cli_bad_input_writes_no_output(tmp_path: Path) -> None:
    out = tmp_path / "map.json"
    res = CliRunner().invoke(podsim_app, ["cfd", "map", "--gaps", "1 mm,x", "--out", str(out)])
    assert res.exit_code == 2
    assert not out.exists() and not list(tmp_path.iterdir())
