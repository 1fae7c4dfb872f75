"""OpenFOAM case I/O, log parsing, convergence judgement and the runner's cache, without
OpenFOAM (a shell script stands in for the solver)."""

from __future__ import annotations

import json
import math
import stat
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from podsim.cfd.cases.blocks import BlockGrid, revolution_factor
from podsim.cfd.openfoam import foam
from podsim.cfd.openfoam.runner import CaseResult, CaseSpec, Criteria, Outputs, judge, run_cases

LOG = """\
Time = 1

DILUPBiCGStab:  Solving for Ux, Initial residual = 0.5, Final residual = 0.001, No Iterations 1
DILUPBiCGStab:  Solving for h, Initial residual = 1, Final residual = 0.01, No Iterations 2
DILUPBiCGStab:  Solving for p, Initial residual = 0.2, Final residual = 1e-05, No Iterations 9
DILUPBiCGStab:  Solving for p, Initial residual = 0.1, Final residual = 1e-05, No Iterations 9
Time = 2

DILUPBiCGStab:  Solving for h, Initial residual = 1e-09, Final residual = 1e-12, No Iterations 2
DILUPBiCGStab:  Solving for p, Initial residual = 3e-09, Final residual = 1e-12, No Iterations 1

SIMPLE solution converged in 2 iterations
"""

CRASH = """\
trapFpe: Floating point exception trapping enabled (FOAM_SIGFPE).
Time = 7

DILUPBiCGStab:  Solving for p, Initial residual = 0.9, Final residual = 0.1, No Iterations 1


--> FOAM FATAL ERROR:
Negative initial temperature T0: -12.5

    From function Foam::species::thermo
"""


def test_foam_format_types_and_nesting() -> None:
    text = foam.foam_format(
        {"a": 1, "b": {"c": True, "d": [1, 2.5, "x", (3, 4)]}, "e": None,
         "f": foam.Raw("u (0 0 0)")}
    )
    assert "a                1;" in text
    assert "c                yes;" in text
    assert "d                (1 2.5 x (3 4));" in text
    assert "e;" in text
    assert "f                u (0 0 0);" in text
    assert text.count("{") == text.count("}") == 1


def test_foam_format_rejects_nan_and_unknown_types() -> None:
    with pytest.raises(ValueError, match="non-finite"):
        foam.foam_format({"x": math.nan})
    with pytest.raises(TypeError, match="cannot write"):
        foam.foam_format({"x": object()})


def test_write_dict_header(tmp_path: Path) -> None:
    path = foam.write_dict(tmp_path / "system" / "controlDict", "dictionary", {"a": 1},
                           location="system")
    text = path.read_text()
    assert text.startswith("FoamFile\n{")
    assert "class       dictionary;" in text and "object      controlDict;" in text
    assert 'location    "system";' in text


def test_write_and_read_fields_round_trip(tmp_path: Path) -> None:
    p = np.array([100.0, 2e3, 9580.123456])
    u = np.array([[1.0, -2.0, 0.0], [0.5, 0.25, 1e-3], [0.0, 0.0, 0.0]])
    bc = {"inlet": {"type": "fixedValue", "value": foam.Raw("uniform 1")}}
    foam.write_field(tmp_path / "p", "[1 -1 -2 0 0 0 0]", p, bc)
    foam.write_field(tmp_path / "U", "[0 1 -1 0 0 0 0]", u, bc)
    foam.write_field(tmp_path / "T", "[0 0 0 1 0 0 0]", 293.15, bc)
    assert "class       volVectorField;" in (tmp_path / "U").read_text()
    np.testing.assert_allclose(foam.read_internal_field(tmp_path / "p"), p, rtol=1e-9)
    np.testing.assert_allclose(foam.read_internal_field(tmp_path / "U"), u, rtol=1e-9)
    assert float(foam.read_internal_field(tmp_path / "T")) == 293.15
    with pytest.raises(ValueError, match="non-finite"):
        foam.write_field(tmp_path / "bad", "[0 0 0 1 0 0 0]", np.array([1.0, np.inf]), bc)


def test_parse_log_residuals_and_convergence() -> None:
    s = foam.parse_log(LOG)
    assert s.iterations == 2 and s.converged and s.error is None
    # the first p solve of each iteration is what residualControl tests
    np.testing.assert_allclose(s.residuals["p"], [0.2, 3e-9])
    assert s.final("h") == 1e-9
    assert math.isnan(s.final("e"))


def test_parse_log_fatal_error_not_the_fpe_banner() -> None:
    s = foam.parse_log(CRASH)
    assert not s.converged and s.iterations == 7
    assert s.error is not None and "Negative initial temperature" in s.error
    assert "trapping" not in s.error


def test_read_surface_values(tmp_path: Path) -> None:
    d = tmp_path / "postProcessing" / "avg" / "0"
    d.mkdir(parents=True)
    (d / "surfaceFieldValue.dat").write_text(
        "# Region type : patch pad\n# Faces  : 4\n# Area   : 1.5e-05\n"
        "# Time          \tareaAverage(p)\n1\t100.5\n2\t101.25\n"
    )
    v = foam.read_surface_values(tmp_path, "avg")
    np.testing.assert_allclose(v["areaAverage(p)"], [100.5, 101.25])
    assert v["Area"][0] == 1.5e-5
    with pytest.raises(FileNotFoundError):
        foam.read_surface_values(tmp_path, "missing")


def test_block_grid_patches_and_wedge_factor() -> None:
    grid = BlockGrid(r=(0.01, 0.02, 0.03), y=(0.0, 1e-3, 2e-3), nr=(4, 2), ny=(2, 3),
                     fluid=frozenset({(0, 0), (1, 0), (1, 1)}))
    assert grid.n_cells == 4 * 2 + 2 * 2 + 2 * 3

    def patch_of(c: int, w: int, side: str) -> str:
        return f"{side}{c}{w}"

    text = grid.block_mesh_dict(patch_of, {n: "wall" for n in grid.patch_names(patch_of)})
    assert text.count("hex (") == 3
    assert "top00" in text and "left11" in text and "right00" not in text  # internal face
    assert "type wedge;" in text
    # x = r exactly, z = +-r tan(a/2): every area is the revolution's / (pi/tan(a/2))
    assert revolution_factor(5.0) == pytest.approx(math.pi / math.tan(math.radians(2.5)))
    with pytest.raises(ValueError, match="r\\[0\\] > 0"):
        BlockGrid(r=(0.0, 1.0), y=(0.0, 1.0), nr=(1,), ny=(1,), fluid=frozenset({(0, 0)}))


# --------------------------------------------------------------------------------------------
# convergence judgement
# --------------------------------------------------------------------------------------------
def _out(m_in: float = 1.0, m_out: float = 1.0, hist: tuple[float, ...] = (5.0,) * 100
         ) -> Outputs:
    return Outputs(lift=hist[-1], mass_flow_in=m_in, mass_flow_out=m_out, lift_history=hist)


def test_judge_all_met() -> None:
    status, reason = judge(_out(), {"p": 1e-9, "h": 1e-9, "Ux": 0.1}, True, Criteria())
    assert status == "converged", reason


def test_judge_reports_each_failed_test() -> None:
    hist = tuple(np.linspace(4.0, 5.0, 100))
    status, reason = judge(_out(1.0, 0.98, hist), {"p": 1e-3, "h": 1e-9}, False, Criteria())
    assert status == "unconverged"
    assert "residuals above" in reason and "p 1.00e-03" in reason
    assert "mass imbalance 2.00 %" in reason
    assert "lift not settled" in reason


def test_judge_mass_balance_limit_is_one_percent() -> None:
    assert judge(_out(1.0, 0.991), {}, True, Criteria())[0] == "converged"
    assert judge(_out(1.0, 0.989), {}, True, Criteria())[0] == "unconverged"


# --------------------------------------------------------------------------------------------
# runner with a stand-in solver script
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class FakeCase(CaseSpec):
    """Writes ``fake.sh`` (the 'solver') that prints a log; outputs from the parameters."""

    lift: float = 10.0
    imbalance: float = 0.0
    script: str = "ok"

    mesh_commands = ()

    @property
    def solver(self) -> str:  # type: ignore[override]
        return "./fake.sh"

    @property
    def label(self) -> str:
        return f"fake-{self.script}"

    def params(self) -> dict[str, Any]:
        return asdict(self)

    def write(self, case_dir: Path) -> None:
        body = {
            "ok": f"printf '{LOG}'",
            "crash": f"printf '{CRASH}'; exit 1",
            "hang": "sleep 30",
        }[self.script]
        path = case_dir / "fake.sh"
        path.write_text("#!/bin/sh\n" + body + "\n")
        path.chmod(path.stat().st_mode | stat.S_IEXEC)

    def extract(self, case_dir: Path) -> Outputs:
        return Outputs(lift=self.lift, mass_flow_in=1.0, mass_flow_out=1.0 - self.imbalance,
                       lift_history=(self.lift,) * 60)


def test_cache_key_depends_on_parameters_only() -> None:
    assert FakeCase(lift=1.0).key() == FakeCase(lift=1.0).key()
    assert FakeCase(lift=1.0).key() != FakeCase(lift=2.0).key()
    assert len(FakeCase().key()) == 20


def test_run_cases_statuses_and_cache(tmp_path: Path) -> None:
    specs = [FakeCase(lift=3.0), FakeCase(script="crash"), FakeCase(imbalance=0.05)]
    res = run_cases(specs, jobs=2, cache_dir=tmp_path / "cache", timeout=20, progress=False,
                    work_root=tmp_path)
    assert [r.status for r in res] == ["converged", "failed", "unconverged"]
    assert res[0].lift == 3.0 and res[0].iterations == 2
    assert "Negative initial temperature" in res[1].reason
    assert "mass imbalance 5.00 %" in res[2].reason
    assert not any(p.name.startswith("podsim-") for p in tmp_path.iterdir())  # cleaned
    entry = json.loads((tmp_path / "cache" / f"{specs[0].key()}.json").read_text())
    assert entry["status"] == "converged"
    again = run_cases(specs, jobs=2, cache_dir=tmp_path / "cache", timeout=20, progress=False)
    assert all(r.cached for r in again)
    assert [r.status for r in again] == ["converged", "failed", "unconverged"]
    assert CaseResult.from_dict(entry).lift == 3.0


def test_timeout_is_a_failure_with_reason(tmp_path: Path) -> None:
    res = run_cases([FakeCase(script="hang")], jobs=1, timeout=1.0, progress=False,
                    work_root=tmp_path, keep=True)[0]
    assert res.status == "failed"
    assert "wall-time limit 1 s" in res.reason
    assert res.wall_time < 10
    assert res.case_dir is not None and Path(res.case_dir).exists()  # kept on request
