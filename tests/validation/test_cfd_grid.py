"""Grid convergence and the closed-form check of the OpenFOAM thin-film case (cushion.md B2/B4).

Case: centrally fed radial film, R = 0.4 m, r0 = 0.02 m, h = 0.5 mm, p_s = 3 kPa (the recess
at stagnation p_s), p_a = 1 kPa; meshes 50 x 4, 100 x 8, 200 x 16 cells (refinement ratio 2 in
both directions, radial grading 8 kept). Closed form: the isothermal viscous film
(:class:`podsim.forces.thinfilm.ThinFilmPad`, no slip, recess at p_s), valid here: exit Mach
~0.1, Kn = 0.013 at 1 kPa, modified Reynolds number << 1.

Tolerances. The sequence must converge monotonically (|F2 - F3| < |F1 - F2|) with an observed
order p = ln((F1 - F2)/(F2 - F3))/ln 2 in [0.5, 3]. Measured here: p = 0.68, below the formal
second order of the Laplacian and linearUpwind U: first-order upwind convection of h, K and p
(``div(phid,p)``) and the singular entrance corner at the feed (the flow starts from rest at
r0) dominate on these grids (docs/cfd.md). The grid error of the finest mesh,
|F3 - F_R|/F_R with the Richardson estimate F_R = F3 + (F3 - F2)/(2^p - 1), must be below
0.5 %; F_R and F3 must match the closed form within 1 % (cushion.md B4 measured -0.42 % on the
finest mesh: the remainder is physics the closed form lacks, the entrance loss and inertia).
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from podsim.cfd.cases.axisym import ThinFilmCase
from podsim.cfd.openfoam.foam import have_openfoam
from podsim.cfd.openfoam.runner import run_cases
from podsim.forces.gas import Ambient
from podsim.forces.thinfilm import ThinFilmPad

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not have_openfoam(), reason="OpenFOAM (blockMesh, rhoSimpleFoam) absent"),
]


@pytest.fixture(scope="module")
def grid_results(tmp_path_factory: pytest.TempPathFactory) -> list:
    specs = [ThinFilmCase(p_supply=3000.0, p_ambient=1000.0, gap=5e-4, level=k)
             for k in (1, 2, 3)]
    root = tmp_path_factory.mktemp("grid")
    return run_cases(specs, jobs=2, timeout=240, progress=False, work_root=root,
                     cache_dir=Path(root) / "cache")


def test_every_mesh_converges_with_mass_balance(grid_results: list) -> None:
    for res in grid_results:
        assert res.status == "converged", res.reason
        assert abs(res.mass_imbalance) < 0.01


def test_observed_order_and_richardson(grid_results: list) -> None:
    f1, f2, f3 = (r.lift for r in grid_results)
    assert abs(f2 - f3) < abs(f1 - f2), (f1, f2, f3)
    order = math.log(abs(f1 - f2) / abs(f2 - f3)) / math.log(2.0)
    assert 0.5 <= order <= 3.0, (f1, f2, f3, order)
    f_rich = f3 + (f3 - f2) / (2.0**order - 1.0)
    exact = float(ThinFilmPad(radius=0.4, recess_radius=0.02, restrictor="none", slip=False)
                  .evaluate(3000.0, 5e-4, Ambient(pressure=1000.0)).lift)
    assert abs(f3 / f_rich - 1.0) < 0.005
    assert abs(f_rich / exact - 1.0) < 0.01
    assert abs(f3 / exact - 1.0) < 0.01  # cushion.md B4: -0.42 %


def test_mass_flow_matches_closed_form(grid_results: list) -> None:
    exact = float(ThinFilmPad(radius=0.4, recess_radius=0.02, restrictor="none", slip=False)
                  .evaluate(3000.0, 5e-4, Ambient(pressure=1000.0)).mass_flow)
    assert abs(grid_results[-1].mass_flow_in / exact - 1.0) < 0.02  # B4: +0.77 %
