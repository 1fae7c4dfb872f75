"""Every pad type and both track descriptions work through sizing and equilibrium, and agree
with each other where they describe the same physics."""

from __future__ import annotations

import numpy as np
import pytest

from podsim.assembly.elements import elements
from podsim.core.constants import G0
from podsim.design import Design, Intent, from_dict, to_dict
from podsim.equilibrium import solve
from podsim.sizing import report, size


def _balanced(design: Design) -> None:
    eq = solve(design)
    w, length = eq.weight, design.body.envelope.length
    assert abs(sum(e.force for e in eq.elements) - w) <= 1e-9 * w
    assert abs(sum(-e.x * e.force for e in eq.elements)) <= 1e-9 * w * length
    assert abs(sum(e.y * e.force for e in eq.elements)) <= 1e-9 * w * length


def test_thin_film_pod_sizes_and_balances(intent: Intent) -> None:
    data = to_dict(intent)
    data["notes"] = {}
    data["cushions"]["pad"] = {
        "type": "thin-film", "radius": 0.6, "recess_radius": 0.05, "restrictor": "orifice",
        "restrictor_diameter": 0.01, "restrictor_length": 0.0, "discharge": 0.61, "slip": True,
    }
    data["cushions"]["nominal_gap"] = "0.5 mm"
    data["cushions"]["max_supply_pressure"] = "300 kPa"
    film = from_dict(data)
    assert isinstance(film, Intent)
    design = size(film)
    rep = report(design, film).to_dict()
    assert rep["lift_over_weight"] == pytest.approx(1.0, rel=1e-9)
    # MODEL.md §3a: the thin film needs far less air than the plenum cushion.
    plenum = report(size(intent), intent).to_dict()
    assert rep["air_mass_flow_kg_s"] < 0.2 * plenum["air_mass_flow_kg_s"]
    _balanced(design)


def test_fitted_map_reproduces_the_plenum_equilibrium(design: Design) -> None:
    """A map fitted to the plenum model over the operating box must give the same trim within
    what its fit error allows: |d gap| <= (max relative lift error) x F / k."""
    parts = elements(design)
    c0 = parts.cushions[0]
    p0 = c0.supply_pressure
    ps = np.linspace(0.8 * p0, 1.2 * p0, 6)
    hs = np.linspace(0.5e-3, 1.5e-3, 7)
    P, H = np.meshgrid(ps, hs, indexing="ij")
    lift = c0.model.evaluate(P, H, parts.ambient).lift
    damping = float(c0.model.evaluate(p0, c0.ref_gap, parts.ambient).damping)
    data = to_dict(design)
    data["pads"]["main"] = {
        "type": "map", "radius": 0.6, "supply_pressure": p0, "degree": 3, "damping": damping,
        "points": np.column_stack([P.ravel(), H.ravel(), lift.ravel()]).tolist(),
    }
    mapped = from_dict(data)
    assert isinstance(mapped, Design)
    eq_map, eq_ref = solve(mapped), solve(design)
    fit = elements(mapped).cushions[0].model
    err = fit.max_relative_error  # type: ignore[union-attr]
    assert err < 1e-3
    k_min = min(c.stiffness for c in eq_ref.cushions)
    f_max = max(c.force for c in eq_ref.cushions)
    bound = 3 * err * f_max / k_min  # factor 3: errors of several cushions add up in the trim
    for a, b in zip(eq_map.cushions, eq_ref.cushions, strict=True):
        assert abs(a.gap - b.gap) <= bound
    _balanced(mapped)


def test_track_given_as_r_and_l_equals_track_from_geometry(design: Design) -> None:
    parts = elements(design)
    circ = parts.magnets[0].circuit
    data = to_dict(design)
    data["track"] = {"pitch": circ.pitch, "resistance": circ.resistance,
                     "inductance": circ.inductance}
    direct = from_dict(data)
    assert isinstance(direct, Design)
    a, b = solve(direct), solve(design)
    assert a.pitch == pytest.approx(b.pitch, rel=1e-12)
    assert a.heave == pytest.approx(b.heave, rel=1e-12)


def test_track_needs_one_description(design: Design) -> None:
    from podsim.core.errors import DesignError

    data = to_dict(design)
    data["track"]["resistance"] = 1e-3
    with pytest.raises(DesignError, match="either conductor_area and resistivity"):
        from_dict(data)


def test_weight_is_carried_whatever_the_share(intent: Intent) -> None:
    for share in (0.05, 0.35):
        data = to_dict(intent)
        data["magnets"]["eds_share"] = share
        variant = from_dict(data)
        assert isinstance(variant, Intent)
        eq = solve(size(variant))
        # The trim moves the magnet gaps a little off nominal: the share shifts by < 1 %.
        assert eq.eds_load_share == pytest.approx(share, rel=0.01)
        assert sum(e.force for e in eq.elements) == pytest.approx(26000 * G0, rel=1e-9)
