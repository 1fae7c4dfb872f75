"""The stored plenum grid study (src/podsim/cfd/data/plenum_grid.json) and the fine-mesh /
guard options of the cases, without OpenFOAM.

The observed order and Richardson estimate are recomputed from the stored lifts (levels 1-2-3,
refinement ratio 2) and must equal the stored numbers; the new case options must leave the
cache keys of the shipped maps unchanged (they enter ``params()`` only when not default).
"""

from __future__ import annotations

import json
import math
from importlib import resources
from pathlib import Path

import pytest

from podsim.cfd.cases.axisym import ThinFilmCase
from podsim.cfd.cases.plenum_case import PlenumCase
from podsim.cfd.studies.plenum_grid import POINTS, grid_summary, specs, three_grid
from podsim.cfd.studies.shapestudy import richardson


def _doc() -> dict:
    path = resources.files("podsim.cfd") / "data" / "plenum_grid.json"
    return json.loads(path.read_text())


def test_three_grid_recovers_a_known_order() -> None:
    f = [10.0 + 4.0 * h**1.5 for h in (1.0, 0.5, 0.25)]
    r = three_grid(f)
    assert r["order"] == pytest.approx(1.5, rel=1e-12)
    assert r["richardson"] == pytest.approx(10.0, rel=1e-12)
    assert math.isnan(three_grid([1.0, 2.0, 1.5])["order"])  # oscillating: no order


def test_stored_order_and_richardson_recompute_from_the_stored_lifts() -> None:
    doc = _doc()
    ok = {n: {**p, "levels": {k: v for k, v in p["levels"].items()
                              if v["status"] == "converged"}} for n, p in doc["points"].items()}
    again = grid_summary(ok)
    assert again["points"], "no point converged on all three levels"
    for name, per in again["points"].items():
        for q, res in per.items():
            stored = doc["summary"]["points"][name][q]
            for key, value in res.items():
                if value is None or (isinstance(value, float) and math.isnan(value)):
                    assert stored[key] is None
                else:
                    assert stored[key] == pytest.approx(value, rel=1e-12), (name, q, key)
        lifts = [ok[name]["levels"][str(k)]["lift"] for k in (1, 2, 3)]
        ref = richardson(lifts, [1.0, 0.5, 0.25])  # the shape study's general formula
        if math.isfinite(per["lift"]["order"]):
            assert per["lift"]["order"] == pytest.approx(ref["order"], rel=1e-6)
            assert per["lift"]["richardson"] == pytest.approx(ref["estimate"], rel=1e-9)
    stiff = doc["summary"]["stiffness"]
    assert stiff.get("values", []) == pytest.approx(again["stiffness"].get("values", []))


def test_stored_study_matches_its_case_table() -> None:
    doc = _doc()
    table = specs()
    for name, pt in doc["points"].items():
        for level, row in pt["levels"].items():
            spec = table[(name, int(level))]
            assert row["key"] == spec.key(), (name, level)
            assert row["cells"] == spec.grid().n_cells
    assert set(doc["points"]) == set(POINTS)


def test_new_plenum_options_keep_the_shipped_cache_keys() -> None:
    base = PlenumCase(p_supply=9580.0, gap=1e-3, iterations=12000)
    for name in ("init_level", "init_iterations", "p_linear_solver", "p_max_iter", "p_rel_tol"):
        assert name not in base.params()
    # the cached level-1 trim-point run behind docs/cfd.md ("Grid error")
    assert base.key() == "1a2361d6a77110684535"
    fine = PlenumCase(p_supply=9580.0, gap=1e-3, level=3, init_level=2, p_max_iter=5000)
    assert fine.params()["init_level"] == 2 and fine.params()["p_max_iter"] == 5000
    longer = PlenumCase(p_supply=9580.0, gap=1e-3, level=3, init_level=2, init_iterations=4000)
    assert longer.params()["init_iterations"] == 4000
    assert fine.key() != PlenumCase(p_supply=9580.0, gap=1e-3, level=3).key()


def test_film_guard_is_opt_in_and_keeps_the_keys() -> None:
    plain = ThinFilmCase(p_supply=3000.0, gap=5e-4)
    assert "guard" not in plain.params() and "relax" not in plain.params()
    guarded = ThinFilmCase(p_supply=3000.0, gap=5e-4, guard=True, relax=0.3)
    assert guarded.key() != plain.key()


def test_options_reach_the_case_files(tmp_path: Path) -> None:
    PlenumCase(p_supply=9580.0, gap=1e-3, p_max_iter=5000, p_linear_solver="GAMG",
               p_rel_tol=0.01).write(tmp_path / "p")
    sol = (tmp_path / "p" / "system" / "fvSolution").read_text()
    p_block = sol[sol.index("    p\n"):sol.index("}", sol.index("    p\n"))]
    assert "maxIter          5000;" in p_block and "GAMG" in p_block
    assert "preconditioner" not in p_block and "relTol           0.01;" in p_block
    PlenumCase(p_supply=9580.0, gap=1e-3).write(tmp_path / "d")
    assert "maxIter" not in (tmp_path / "d" / "system" / "fvSolution").read_text()
    ThinFilmCase(p_supply=3000.0, gap=5e-4).write(tmp_path / "f0")
    assert not (tmp_path / "f0" / "system" / "fvOptions").exists()
    ThinFilmCase(p_supply=3000.0, gap=5e-4, guard=True, relax=0.3).write(tmp_path / "f1")
    opts = (tmp_path / "f1" / "system" / "fvOptions").read_text()
    assert "limitVelocity" in opts and "limitTemperature" in opts
    assert "U                0.3;" in (tmp_path / "f1" / "system" / "fvSolution").read_text()
    with pytest.raises(ValueError, match="p_linear_solver"):
        PlenumCase(p_supply=9580.0, gap=1e-3, p_linear_solver="PCG").write(tmp_path / "x")
