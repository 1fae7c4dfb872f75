"""Sizing: the explicit design meets the intent it came from."""

from __future__ import annotations

import math

import numpy as np
import pytest

from podsim.assembly.elements import elements
from podsim.assembly.massprops import mass_properties
from podsim.assembly.statics import array_static
from podsim.core.constants import G0, MU0
from podsim.core.errors import DesignError
from podsim.design import Design, Intent, from_dict, to_dict
from podsim.sizing import cushions_needed, report, size


def test_sized_design_obeys_the_design_rules(design: Design) -> None:
    from podsim.design.checks import check

    assert check(design) == []


def test_sizing_refuses_arrays_beyond_the_outline(intent: Intent) -> None:
    data = to_dict(intent)
    data["magnets"]["front_x"] = "11.5 m"  # the 1.44 m arrays would reach 12.2 m > 12 m
    bad = from_dict(data)
    assert isinstance(bad, Intent)
    with pytest.raises(DesignError, match="beyond the body outline"):
        size(bad)


def test_mass_and_cg_are_the_intents(intent: Intent, design: Design) -> None:
    mp = mass_properties(design)
    v = intent.vehicle
    assert mp.mass == pytest.approx(v.mass, rel=1e-14)
    np.testing.assert_allclose(mp.cg, [v.cg_x, v.cg_y, v.cg_z], atol=1e-12)


def test_cushions_carry_their_share_at_the_nominal_gap(intent: Intent, design: Design) -> None:
    parts = elements(design)
    lift = sum(float(c.model.evaluate(c.supply_pressure, c.ref_gap, parts.ambient).lift)
               for c in parts.cushions)
    need = intent.vehicle.mass * G0 * (1 - intent.magnets.eds_share)
    # brentq on the supply pressure to rtol 1e-13; the lift is smooth in it.
    assert lift == pytest.approx(need, rel=1e-9)


def test_arrays_carry_their_share_at_the_nominal_gap(intent: Intent, design: Design) -> None:
    parts = elements(design)
    total = 0.0
    for m in parts.magnets:
        e, st = array_static(m, 0.0, parts.speed)
        total += float(st.lift)
        # The preloaded link brings the gap to the nominal one (brentq, xtol 1e-15 m).
        assert m.ref_gap + e == pytest.approx(intent.magnets.nominal_gap, abs=1e-12)
    assert total == pytest.approx(intent.magnets.eds_share * intent.vehicle.mass * G0, rel=1e-9)


def test_array_length_from_the_closed_form(intent: Intent, design: Design) -> None:
    """Post & Ryutov per-length lift, written out here from eds.md eq. (1), (5), (12), (14)."""
    a, t, v = intent.magnets.array, intent.magnets.track, intent.operating.speed
    k = 2 * math.pi / a.wavelength
    b0 = a.remanence * (1 - math.exp(-k * a.thickness)) * math.sin(math.pi / a.segments) / (
        math.pi / a.segments)
    assert t.conductor_area is not None and t.resistivity is not None
    ind = MU0 * a.width / (2 * k * t.pitch)
    res = t.resistivity * a.width / t.conductor_area
    r = res / (k * v * ind)
    per_circuit = b0**2 * a.width**2 / (2 * k * ind) * math.exp(
        -2 * k * intent.magnets.nominal_gap) / (1 + r**2)
    per_length = per_circuit / t.pitch
    length = intent.magnets.eds_share * intent.vehicle.mass * G0 / 4 / per_length
    assert design.magnets[0].length == pytest.approx(length, rel=1e-12)


def test_cushion_count_route(intent: Intent, design: Design) -> None:
    p = design.pads["main"].supply_pressure
    assert cushions_needed(intent, p * 1.001) == intent.cushions.count
    assert cushions_needed(intent, p * 0.9) > intent.cushions.count


def test_nominal_gap_too_large_for_the_compressor(intent: Intent) -> None:
    data = to_dict(intent)
    data["cushions"]["nominal_gap"] = 0.01  # 10 mm: the leak needs far more pressure
    bad = from_dict(data)
    assert isinstance(bad, Intent)
    with pytest.raises(DesignError, match="too low") as exc:
        size(bad)
    assert exc.value.problems[0].field == "cushions.max_supply_pressure"


def test_report_numbers_are_consistent(intent: Intent, design: Design) -> None:
    rep = report(design, intent).to_dict()
    assert rep["mass_kg"] == pytest.approx(26000.0)
    assert rep["lift_over_weight"] == pytest.approx(1.0, rel=1e-9)
    assert rep["fits_tube"] is True
    assert rep["lift_to_drag"] == pytest.approx(intent.operating.speed
                                                / rep["transition_speed_m_s"], rel=1e-9)
    assert rep["magnetic_drag_power_W"] == pytest.approx(
        rep["eds_lift_N"] * rep["transition_speed_m_s"], rel=1e-9)  # P = Fx v = Fy v_t
