"""Verification of the 2-D Reynolds film solver and the shape-study ranking (issue 6).

Checks, cheapest first: closed-form radial film for the circle (grid convergence, observed
order); the film conductance of the square and the triangle against their exact conformal
radii (Schwarz-Christoffel); slip + choked exit and the orifice feed against the ROM
(:class:`podsim.forces.ThinFilmPad`, the same closure in closed form); a manufactured
harmonic solution on the square (corners); the shape ranking at cushion.md A4's condition.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy.special import gamma
from scipy.stats import spearmanr

from podsim.cfd.studies.shapestudy import run_study, validation_point
from podsim.core.constants import R_AIR
from podsim.film.reynolds import FilmGrid, Orifice, solve_fed, solve_film
from podsim.film.shapes import make_shape, shape_names
from podsim.forces.gas import Ambient
from podsim.forces.thinfilm import ThinFilmPad

AREA = math.pi * 0.4**2
A4 = {"gap": 5e-4, "recess_pressure": 3000.0, "ambient": Ambient(1000.0)}


def _closed_form() -> tuple[float, float]:
    pad = ThinFilmPad(radius=0.4, recess_radius=0.02, restrictor="none", slip=False)
    st = pad.evaluate(3000.0, 5e-4, Ambient(1000.0))
    return float(st.lift), float(st.mass_flow)


def test_circle_grid_convergence() -> None:
    """Lift and flow converge to the closed form at second order (Gibou et al. 2002).

    Measured errors (lift): -0.149 %, -0.052 %, -0.0127 % at 100, 200, 400 cells (observed
    order 1.5 then 2.0; the coarsest grid puts only 2.5 cells across the recess radius).
    Tolerances: order >= 1.7 on the two finer pairs, finest error < 0.03 %, Richardson
    estimate within 0.01 % of the exact value.
    """
    f_exact, m_exact = _closed_form()
    cells = (100, 200, 400)
    lifts, flows = [], []
    for n in cells:
        res = solve_film(FilmGrid.build(make_shape("circle", AREA), 0.02, n), **A4)
        lifts.append(res.lift)
        flows.append(res.mass_flow)
        assert res.mass_flow_out == pytest.approx(res.mass_flow, rel=1e-9)  # conservative
        assert res.choked_fraction == 0.0
    for values, exact in ((lifts, f_exact), (flows, m_exact)):
        err = [v / exact - 1.0 for v in values]
        assert all(e < 0 for e in err)
        order = math.log2(err[1] / err[2])
        assert order > 1.7
        assert abs(err[2]) < 3e-4
        rich = values[2] + (values[2] - values[1]) / (2.0**order - 1.0)
        assert rich == pytest.approx(exact, rel=1e-4)


@pytest.mark.parametrize(
    ("name", "ratio"),
    [
        # Square of side a: r_c = 4 sqrt(pi) a / Gamma(1/4)^2 (Schwarz-Christoffel map
        # f' = C (1 + w^4)^(-1/2); vertex at C e^{i pi/4} Int_0^1 (1 - s^4)^(-1/2) ds).
        ("square", 4.0 * math.sqrt(math.pi) / gamma(0.25) ** 2),
        # Equilateral triangle of side s: r_c = sqrt(3) Gamma(2/3) / Gamma(1/3)^2 s.
        ("triangle", math.sqrt(3.0) * gamma(2.0 / 3.0) / gamma(1.0 / 3.0) ** 2),
    ],
)
def test_conformal_radius(name: str, ratio: float) -> None:
    """Film conductance of a non-circular pad with a small central recess.

    For r0 << size, ``mdot = 2 pi K (G_r - G_a) / ln(r_c/r0)`` with r_c the conformal radius
    of the pad at the feed (the correction is O((r0/r_c)^6) for 3- and 4-fold symmetry).
    Measured at 300 cells: +0.08 % (both). Tolerance 0.2 % (~2.5 x the measured grid error,
    which is the same as the circle's and so comes from resolving the recess).
    """
    shape = make_shape(name, AREA)
    side = shape.perimeter / (4 if name == "square" else 3)
    res = solve_film(FilmGrid.build(shape, 0.02, 300), exit_choking=False, **A4)
    amb = A4["ambient"]
    assert isinstance(amb, Ambient)
    k = 5e-4**3 / (12.0 * amb.viscosity * R_AIR * amb.temperature)
    r_c = 0.02 * math.exp(2.0 * math.pi * k * (3000.0**2 - 1000.0**2) / 2.0 / res.mass_flow)
    assert r_c == pytest.approx(ratio * side, rel=2e-3)
    # Isoperimetric (Polya-Szego): inner radius < conformal radius < area radius.
    assert shape.inner_radius < r_c < math.sqrt(AREA / math.pi)


@pytest.mark.parametrize("slip", [False, True])
def test_choked_exit_matches_rom(slip: bool) -> None:
    """100 Pa tube: the choked-exit closure and slip against ThinFilmPad's closed form.

    Measured at 200 cells: lift -0.017 %, flow -0.020 %. Tolerance 0.1 %.
    """
    amb = Ambient(100.0)
    pad = ThinFilmPad(radius=0.6, recess_radius=0.06, restrictor="none", slip=slip)
    st = pad.evaluate(5000.0, 1e-3, amb)
    grid = FilmGrid.build(make_shape("circle", math.pi * 0.36), 0.06, 200)
    res = solve_film(grid, gap=1e-3, recess_pressure=5000.0, ambient=amb, slip=slip)
    assert res.choked_fraction == 1.0
    assert res.lift == pytest.approx(float(st.lift), rel=1e-3)
    assert res.mass_flow == pytest.approx(float(st.mass_flow), rel=1e-3)
    assert res.exit_pressure_max == pytest.approx(float(st.pressures["exit"]), rel=2e-2)
    assert res.exit_mach == pytest.approx(1.0 / math.sqrt(1.4), rel=1e-9)
    assert any("choked" in w for w in res.warnings())


@pytest.mark.parametrize("diameter", [0.12, 0.005])
def test_orifice_feed_matches_rom(diameter: float) -> None:
    """Orifice feed (the ROM's inlet law) into the film: 120 mm (film-limited, choked exit) and
    5 mm (orifice-limited, unchoked). Measured at 100 cells: lift -0.06 % / -0.013 %.
    Tolerance 0.2 %."""
    amb = Ambient(100.0)
    pad = ThinFilmPad(radius=0.6, recess_radius=0.06, restrictor="orifice",
                      restrictor_diameter=diameter, discharge=0.61, slip=True)
    st = pad.evaluate(9584.0, 1e-3, amb)
    grid = FilmGrid.build(make_shape("circle", math.pi * 0.36), 0.06, 100)
    res = solve_fed(grid, gap=1e-3, supply_pressure=9584.0, orifice=Orifice(diameter),
                    ambient=amb, slip=True)
    assert res.recess_pressure == pytest.approx(float(st.pressures["recess"]), rel=1e-3)
    assert res.lift == pytest.approx(float(st.lift), rel=2e-3)
    assert res.mass_flow == pytest.approx(float(st.mass_flow), rel=2e-3)


@pytest.mark.parametrize("name", ["square", "triangle", "circle"])
def test_manufactured_solution(name: str) -> None:
    """Harmonic G = x^2 - y^2 + 3 x y + 5 imposed on the edge and the recess (corners
    included): the max error falls at second order over 50 -> 200 cells.

    The boundary's position relative to the cells changes with the grid, so the pairwise order
    of a grid-aligned square scatters (measured 2.5, 1.6, 1.8 per doubling up to 400 cells);
    the test takes the order over two doublings (measured 2.07, 1.64, 1.97 for
    square/triangle/circle); tolerance > 1.5.
    """
    import scipy.sparse as sp
    from scipy.sparse.linalg import spsolve

    def exact(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return np.asarray(x**2 - y**2 + 3.0 * x * y + 5.0)

    errs = []
    for n in (50, 100, 200):
        g = FilmGrid.build(make_shape(name, AREA), 0.02, n)
        n_u = g.unknowns
        c = 1.0 / g.edge_theta
        mat = g.laplacian() + sp.diags(np.bincount(g.edge_cell, c, minlength=n_u))
        rhs = np.bincount(g.rec_cell, exact(*g.rec_point.T) / g.rec_theta, minlength=n_u)
        rhs += np.bincount(g.edge_cell, c * exact(*g.edge_point.T), minlength=n_u)
        sol = spsolve(mat.tocsc(), rhs)
        xx, yy = np.meshgrid(g.x, g.y)
        film = g.index >= 0
        errs.append(float(np.abs(sol[g.index[film]] - exact(xx[film], yy[film])).max()))
    assert 0.5 * math.log2(errs[0] / errs[2]) > 1.5
    assert errs[2] < 1e-5  # G ~ 5: relative error < 2e-6


@pytest.fixture(scope="module")
def a4_study() -> dict[str, object]:
    return run_study(validation_point(cells=200))


def test_shape_ranking_a4(a4_study: dict[str, object]) -> None:
    """Paper claim 1 at cushion.md A4's condition: the circle gives the highest lift.

    Why: with a central feed the film pressure falls from p_r at the recess to p_a at the
    edge; the lift is governed by how far the edge is from the feed. At equal area the disc
    has the largest inner radius and conformal radius (Polya-Szego) and the least perimeter,
    so its high-pressure core is the largest and its leak the smallest. The ranking follows
    the inner radius (Spearman rho > 0.95; the only inversions, ellipse vs triangle, differ by
    < 1 % in lift), not the perimeter (the circle-square oval has less perimeter than the
    square but 11 % less lift). Ratios agree with cushion.md A4's independent staircase
    numbers within 0.5 % (its grid error was 0.6 %).
    """
    rows = a4_study["rows"]
    assert isinstance(rows, list)
    assert rows[0]["shape"] == "circle"
    lift = np.array([r["lift"] for r in rows])
    assert np.all(np.diff(lift) <= 0.0)
    ri = [r["inner_radius_ratio"] for r in rows]
    per = [r["perimeter_ratio"] for r in rows]
    rho_ri = spearmanr(lift, ri).statistic
    rho_per = spearmanr(lift, per).statistic
    assert rho_ri > 0.95
    assert abs(rho_per) < rho_ri
    for i, r in enumerate(rows):
        for s in rows[i + 1:]:
            if s["inner_radius_ratio"] > r["inner_radius_ratio"]:  # inversion: must be a near tie
                assert r["lift"] / s["lift"] - 1.0 < 0.01
    by = {r["shape"]: r for r in rows}
    for name, ratio in {"hexagon": 0.983, "square": 0.939, "ellipse": 0.850,
                        "triangle": 0.846, "rectangle": 0.786}.items():
        assert by[name]["lift_ratio"] == pytest.approx(ratio, abs=5e-3)
    assert by["circle-square-oval"]["perimeter_ratio"] < by["square"]["perimeter_ratio"]
    assert by["circle-square-oval"]["lift"] < 0.9 * by["square"]["lift"]
    assert all(r["mass_flow_ratio"] >= 1.0 for r in rows)  # the circle also leaks least
    # Regime: unchoked, low exit Mach; Kn = 0.013 is just above the no-slip limit 0.01.
    assert all(r["choked_fraction"] == 0.0 and r["exit_mach"] < 0.05 for r in rows)
    assert all(0.01 < r["knudsen"] < 0.02 for r in rows)


def test_all_shapes_listed(a4_study: dict[str, object]) -> None:
    rows = a4_study["rows"]
    assert isinstance(rows, list)
    assert sorted(r["shape"] for r in rows) == sorted(shape_names())


@pytest.mark.slow
def test_design_point_ranking() -> None:
    """Industrial-pod design point (9.58 kPa, 1 mm, 100 Pa; ~30 s at 100 cells).

    Both models put the circle first. Plenum network: the shape enters only through the edge
    and slot perimeters, so its lift falls monotonically with the perimeter ratio, by at most
    1.6 % (triangle): the cavity is near the supply pressure and the big inlet barely
    throttles. Reynolds film through the 120 mm inlet: outside its validity (exit choked,
    Re* ~ 17, entrance Mach ~ 0.5), the ranking is geometric as at A4; the circle keeps its
    lead (next: hexagon at -1.3 %).
    """
    from podsim.cfd.studies.shapestudy import design_point

    pt = design_point(cells=100)
    assert pt.pressure == pytest.approx(9584.3, rel=1e-3) and pt.gap == 1e-3
    rows = run_study(pt, jobs=2)["rows"]
    assert rows[0]["shape"] == "circle"
    assert rows[0]["plenum_lift"] == pytest.approx(26000 * 9.80665 * 0.8 / 20, rel=1e-3)
    by_perimeter = sorted(rows, key=lambda r: r["perimeter_ratio"])
    plenum = [r["plenum_lift"] for r in by_perimeter]
    assert by_perimeter[0]["shape"] == "circle"
    assert all(a > b for a, b in itertools.pairwise(plenum))
    assert min(r["plenum_lift_ratio"] for r in rows) > 0.98
    assert all(r["choked_fraction"] > 0.9 and r["reynolds"] > 1.0 for r in rows)
    assert all(r["warnings"] for r in rows)  # every film result is flagged out of validity


def test_shipped_data_regenerates() -> None:
    """The shipped validation study is reproduced by re-running it (deterministic solver),
    circle first in every shipped study, and the provenance names the regenerating command."""
    from podsim.cfd.studies.shapestudy import shipped_study

    data = shipped_study()
    prov = data["provenance"]
    assert prov["regenerate"].startswith("podsim cfd shapes") and "--out" in prov["regenerate"]
    for study in data["studies"].values():
        assert study["rows"][0]["shape"] == "circle"
    shipped = data["studies"]["validation"]
    again = run_study(validation_point(cells=shipped["point"]["cells"]))
    for old, new in zip(shipped["rows"], again["rows"], strict=True):
        assert old["shape"] == new["shape"]
        assert new["lift"] == pytest.approx(old["lift"], rel=1e-9)
        assert new["mass_flow"] == pytest.approx(old["mass_flow"], rel=1e-9)
    runs = data.get("openfoam", {}).get("runs", [])
    assert all(r["status"] == "converged" for r in runs)
