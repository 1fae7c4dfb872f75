"""The industrial pod with its cushions described by the shipped CFD map (preset
``industrial-pod-cfd``) against the same pod with the reduced-order cushion law.

Documents a finding rather than a target: the OpenFOAM map of the circular plenum cushion
gives less lift and much more stiffness than the orifice network (docs/cfd.md), so the pod
needs a higher supply pressure and its body modes roughly double in frequency.
"""

from __future__ import annotations

import pytest

from podsim.analysis.modal import modes
from podsim.design import Design, Intent, load
from podsim.equilibrium import solve
from podsim.forces.cushion_map import CushionMap
from podsim.models.views import build
from podsim.sizing import size


@pytest.fixture(scope="module")
def cfd_design() -> Design:
    intent = load("industrial-pod-v1-cfd")
    assert isinstance(intent, Intent)
    return size(intent)


def test_cfd_pod_trims_inside_the_map(cfd_design: Design) -> None:
    eq = solve(cfd_design)
    model = eq.parts.cushions[0].model
    assert isinstance(model, CushionMap)
    p_lo, p_hi = model.p_range
    h_lo, h_hi = model.h_range
    supply = cfd_design.pads["main"].supply_pressure
    assert p_lo <= supply <= p_hi
    assert all(h_lo <= c.gap <= h_hi for c in eq.cushions)
    assert eq.warnings == []


def test_cfd_law_needs_more_pressure_and_is_stiffer(cfd_design: Design, design: Design) -> None:
    """Measured: 11.67 kPa against 9.58 kPa; 73.6 MN/m against 19.7 MN/m summed stiffness; the
    3-DOF modes move from 3.3-4.7 Hz to 6.0-8.6 Hz. Bounds are loose on purpose: they pin the
    direction and rough size of the CFD-vs-ROM discrepancy, whose numbers docs/cfd.md gives."""
    rom, cfd = solve(design), solve(cfd_design)
    assert cfd_design.pads["main"].supply_pressure > 1.1 * design.pads["main"].supply_pressure
    k_rom = sum(c.stiffness for c in rom.cushions)
    k_cfd = sum(c.stiffness for c in cfd.cushions)
    assert 2.5 < k_cfd / k_rom < 5.0
    f_rom = modes(build(rom, "3dof")).frequencies_hz
    f_cfd = modes(build(cfd, "3dof")).frequencies_hz
    assert all(f_cfd > 1.4 * f_rom)
