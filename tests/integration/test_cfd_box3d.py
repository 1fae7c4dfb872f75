"""OpenFOAM checks of the Reynolds shape solver: square eighth in 3-D, circle wedge (issue 6).

Condition: cushion.md A4 (p_s 3 kPa, p_a 1 kPa, h 0.5 mm, area pi 0.4^2, r0 0.02 m), where the
viscous film model is valid (exit Mach 0.01, unchoked). Skipped only where OpenFOAM's
blockMesh/rhoSimpleFoam are absent.
"""

from __future__ import annotations

import math
from functools import cache
from pathlib import Path

import pytest

from podsim.cfd.cases.axisym import ThinFilmCase
from podsim.cfd.cases.box3d import SquareFilmCase
from podsim.cfd.openfoam.foam import have_openfoam
from podsim.cfd.openfoam.runner import CaseResult, Criteria, run_case
from podsim.cfd.studies.shapestudy import richardson
from podsim.film.reynolds import FilmGrid, solve_film
from podsim.film.shapes import make_shape
from podsim.forces.gas import Ambient
from podsim.forces.thinfilm import ThinFilmPad

needs_foam = pytest.mark.skipif(
    not have_openfoam(), reason="OpenFOAM (blockMesh, rhoSimpleFoam, bashrc) is not installed"
)
AREA = math.pi * 0.4**2
COND = {"p_supply": 3000.0, "gap": 5e-4, "p_ambient": 1000.0}
CRIT = Criteria(settle_min=20)  # cases started from the Reynolds field converge in < 50 its


@cache
def _reynolds(name: str) -> tuple[float, float]:
    res = solve_film(FilmGrid.build(make_shape(name, AREA), 0.02, 400), gap=5e-4,
                     recess_pressure=3000.0, ambient=Ambient(1000.0), exit_choking=False)
    return res.lift, res.mass_flow


def _run(spec: object, tmp: Path, timeout: float = 300.0) -> CaseResult:
    res = run_case(spec, tmp / "case", timeout=timeout, criteria=CRIT)  # type: ignore[arg-type]
    assert res.status == "converged", res.reason
    assert res.mass_imbalance < 1e-6
    return res


def test_block_mesh_dict() -> None:
    spec = SquareFilmCase(**COND)
    text = spec.block_mesh_dict()
    assert text.count("symmetryPlane") == 2
    assert "arc 0 3" in text and "(40 12 4)" in text
    assert spec.n_cells == 40 * 12 * 4
    assert SquareFilmCase(**COND, level=2).counts() == (80, 24, 8)
    with pytest.raises(ValueError):
        SquareFilmCase(**{**COND, "p_supply": 500.0}).block_mesh_dict()


@pytest.fixture(scope="module")
def square_coarse(tmp_path_factory: pytest.TempPathFactory) -> CaseResult:
    if not have_openfoam():
        pytest.skip("OpenFOAM (blockMesh, rhoSimpleFoam, bashrc) is not installed")
    spec = SquareFilmCase(**COND, n_gap=8, residual=1e-10)
    return _run(spec, tmp_path_factory.mktemp("sq"))


@pytest.fixture(scope="module")
def circle_coarse(tmp_path_factory: pytest.TempPathFactory) -> CaseResult:
    if not have_openfoam():
        pytest.skip("OpenFOAM (blockMesh, rhoSimpleFoam, bashrc) is not installed")
    spec = ThinFilmCase(**COND, level=2, radius=0.4, recess_radius=0.02, residual=1e-10)
    return _run(spec, tmp_path_factory.mktemp("wedge"))


@needs_foam
def test_square_eighth_vs_reynolds(square_coarse: CaseResult) -> None:
    """3-D square (eighth, 40 x 12 x 8 = 3,840 cells, ~5 s) against the 2-D Reynolds solver.

    Measured: lift -0.99 %, mass flow +4.1 %. The flow error is the coarse gap resolution
    (8 cells across the Poiseuille profile; it falls to +1.9 % with 12 and +1.1 % with 16,
    docs/cfd-shapes.md), the lift error the totalPressure inlet (entrance loss: the wedge
    shows -0.4 % against the closed form on B2's fine mesh). Tolerances 1.5 % and 6 %.
    """
    lift, flow = _reynolds("square")
    assert square_coarse.lift == pytest.approx(lift, rel=0.015)
    assert square_coarse.mass_flow_in == pytest.approx(flow, rel=0.06)


@needs_foam
def test_square_to_circle_ratio(square_coarse: CaseResult, circle_coarse: CaseResult) -> None:
    """Lift and flow ratios square/circle from OpenFOAM (3-D eighth vs 5-degree wedge, both
    8 cells across the gap) against the Reynolds ratios (0.940 and 1.015).

    Measured: lift ratio -0.5 %, flow ratio +0.8 %; the grid errors of the two CFD meshes
    largely cancel. Tolerance 1 %.
    """
    f_sq, m_sq = _reynolds("square")
    f_c, m_c = _reynolds("circle")
    assert square_coarse.lift / circle_coarse.lift == pytest.approx(f_sq / f_c, rel=0.01)
    ratio = square_coarse.mass_flow_in / circle_coarse.mass_flow_in
    assert ratio == pytest.approx(m_sq / m_c, rel=0.01)
    assert square_coarse.lift < circle_coarse.lift  # the circle wins in CFD too


@needs_foam
@pytest.mark.slow
def test_wedge_grid_convergence(tmp_path: Path) -> None:
    """Circle wedge on three meshes (50x4, 100x8, 200x16; ~25 s): observed order and
    Richardson estimate of the mass flow against the closed form.

    Measured: flow errors +12.9, +3.3, +0.72 % (order 1.9), Richardson -0.2 %; lift -0.73,
    -0.53, -0.41 % (converging to the entrance loss of the totalPressure inlet, ~-0.3 %).
    Tolerances: order in (1.5, 2.5), Richardson flow within 0.5 %, finest lift within 0.6 %.
    """
    pad = ThinFilmPad(radius=0.4, recess_radius=0.02, restrictor="none", slip=False)
    st = pad.evaluate(3000.0, 5e-4, Ambient(1000.0))
    runs = [_run(ThinFilmCase(**COND, level=lv, radius=0.4, recess_radius=0.02,
                              residual=1e-10), tmp_path / f"L{lv}") for lv in (1, 2, 3)]
    est = richardson([r.mass_flow_in for r in runs], [1.0, 0.5, 0.25])
    assert 1.5 < est["order"] < 2.5
    assert est["estimate"] == pytest.approx(float(st.mass_flow), rel=5e-3)
    assert runs[-1].lift == pytest.approx(float(st.lift), rel=6e-3)


@needs_foam
@pytest.mark.slow
def test_square_two_meshes(square_coarse: CaseResult, tmp_path: Path) -> None:
    """Second square mesh (60 x 18 x 12, 12,960 cells, ~50 s): the grid error of the coarse
    mesh, estimated by Richardson with order 2 (the wedge's observed order), is what separates
    it from the Reynolds value. Measured: flow 6.052e-5 -> 5.927e-5 kg/s, estimate 5.83e-5
    (+0.3 % vs Reynolds); lift 223.6 -> 224.2 N, estimate 224.7 N (-0.5 %). Tolerances:
    flow estimate within 1.5 %, lift estimate within 1 %.
    """
    fine = _run(SquareFilmCase(**COND, n_radial=60, n_around=18, n_gap=12, residual=1e-10),
                tmp_path, timeout=600.0)
    lift, flow = _reynolds("square")
    sizes = [1.0, 2.0 / 3.0]
    m = richardson([square_coarse.mass_flow_in, fine.mass_flow_in], sizes)
    f = richardson([square_coarse.lift, fine.lift], sizes)
    assert m["estimate"] == pytest.approx(flow, rel=0.015)
    assert f["estimate"] == pytest.approx(lift, rel=0.01)
    assert abs(fine.mass_flow_in / flow - 1) < abs(square_coarse.mass_flow_in / flow - 1)
