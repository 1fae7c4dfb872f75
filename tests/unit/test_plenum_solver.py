"""The plenum cushion's mass-balance solver: Newton on both pressures, the nested fallback."""

from __future__ import annotations

import numpy as np
import pytest

import podsim.forces.plenum as plenum
from podsim.core.errors import SolverError
from podsim.forces.cushion import PlenumCushion
from podsim.forces.gas import Ambient, orifice_mass_flow

AMB = Ambient()  # 100 Pa, 293.15 K

# A paper-like pad, a small restrictive one with no cavity depth, and a wide open one whose
# plate covers the footprint.
PADS = {
    "paper-like": PlenumCushion(body_radius=0.6, plate_radius=0.55, lateral_gap=0.003,
                                inlet_diameter=0.08, body_depth=0.15, cavity_depth=0.003),
    "restrictive": PlenumCushion(body_radius=0.3, plate_radius=0.1, lateral_gap=0.0005,
                                 inlet_diameter=0.01, body_depth=0.1, cavity_depth=0.0),
    "open": PlenumCushion(body_radius=1.0, plate_radius=1.0, lateral_gap=0.02,
                          inlet_diameter=0.3, body_depth=0.1, cavity_depth=0.01),
}


def _points(count: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Log-uniform over the documented range: p_s from 1 % above p_a to 1e5 Pa, h 1e-5-1e-2 m."""
    rng = np.random.default_rng(seed)
    ps = np.exp(rng.uniform(np.log(1.01 * AMB.pressure), np.log(1e5), count))
    h = np.exp(rng.uniform(np.log(1e-5), np.log(1e-2), count))
    return ps, h


def _balance(pad: PlenumCushion, ps: np.ndarray, h: np.ndarray, pb: np.ndarray,
             pc: np.ndarray) -> np.ndarray:
    """Largest mismatch of the three flows relative to the inlet flow, from the public law."""
    t = AMB.temperature
    m_in = orifice_mass_flow(pad.inlet_discharge, pad.inlet_area, ps, pb, t)
    m_l = orifice_mass_flow(pad.lateral_discharge, pad.lateral_area, pb, pc, t)
    m_e = orifice_mass_flow(pad.edge_discharge, pad.perimeter * h, pc, AMB.pressure, t)
    return np.maximum(np.abs(m_in - m_l), np.abs(m_l - m_e)) / m_in


@pytest.mark.parametrize("name", sorted(PADS))
def test_the_flows_balance_over_the_documented_range(name: str) -> None:
    pad = PADS[name]
    ps, h = _points(4000, seed=1)
    pb, pc = pad.trim_pressures(ps, h, AMB)
    assert np.all((AMB.pressure < pc) & (pc < pb) & (pb < ps))
    # The Newton solve stops at a step of 1e-13 (p_s - p_a). Where a restriction takes a tiny
    # share of the drop (p_s -> p_a, or a 10 um gap that leaves the inlet almost no drop), the
    # round-off of the pressures (eps p_s) is a larger share of that drop, and the square-root
    # law passes it on to the flow: up to 2e-9 of the flow on the open pad (measured; a 100x
    # tighter stop leaves it unchanged, so it is conditioning, not convergence). The median is
    # 4e-13 on the open pad, 1e-15 on the others.
    err = _balance(pad, ps, h, pb, pc)
    assert np.max(err) < 1e-8
    assert np.median(err) < 1e-11


@pytest.mark.parametrize("name", sorted(PADS))
def test_newton_and_the_nested_solve_agree_where_both_balance(name: str) -> None:
    pad = PADS[name]
    ps, h = _points(1500, seed=2)
    pb, pc, ok = pad._newton(ps, h, AMB)
    assert np.all(ok)  # from the series estimate Newton converges on the whole range
    nb, nc = pad._nested(ps, h, AMB)
    both = _balance(pad, ps, h, nb, nc) < 1e-9
    assert np.mean(both) > 0.95
    # Two solutions of one well-conditioned 2 x 2 balance, each converged to ~1e-12 of the
    # pressure span: they agree to 1e-9 of it.
    span = ps - AMB.pressure
    assert np.max(np.abs(pb - nb)[both] / span[both]) < 1e-9
    assert np.max(np.abs(pc - nc)[both] / span[both]) < 1e-9


def test_the_solver_balances_where_the_nested_solve_stopped_early() -> None:
    # On the paper-like pad at h ~ 2.6 mm the nested solve's stopping rule (a Newton step
    # below the tolerance) fired with the flows 2 % apart; the joint Newton solve balances.
    pad = PADS["paper-like"]
    ps, h = np.array([1699.4453325667314, 8781.919384018309]), np.array([2.5256e-3, 2.5304e-3])
    nb, nc = pad._nested(ps, h, AMB)
    assert np.min(_balance(pad, ps, h, nb, nc)) > 1e-3  # the premise: the old solve was off
    pb, pc = pad.trim_pressures(ps, h, AMB)
    assert np.max(_balance(pad, ps, h, pb, pc)) < 1e-12


def test_the_fallback_is_used_when_newton_does_not_converge_and_refuses_a_bad_balance(
        monkeypatch: pytest.MonkeyPatch) -> None:
    pad = PADS["restrictive"]
    ps, h = _points(50, seed=3)
    ref = pad.evaluate(ps, h, AMB)
    monkeypatch.setattr(plenum, "NEWTON_STEPS", 0)  # every element goes to the nested solve
    got = pad.evaluate(ps, h, AMB)
    span = ps - AMB.pressure
    assert np.max(np.abs(got.pressures["cavity"] - ref.pressures["cavity"]) / span) < 1e-9
    assert np.allclose(got.lift, ref.lift, rtol=1e-9, atol=0.0)
    paper = PADS["paper-like"]
    with pytest.raises(SolverError, match=r"mass balance did not converge at p_s = 1699"):
        paper.evaluate(1699.4453325667314, 2.5256e-3, AMB)
