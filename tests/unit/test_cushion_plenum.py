"""PlenumCushion: network solution, analytic derivatives, damping, validity, input checks."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from numpy.typing import ArrayLike

from podsim.core.constants import R_AIR
from podsim.core.errors import ArgumentError
from podsim.forces.cushion import CushionState, PlenumCushion
from podsim.forces.gas import Ambient, orifice_mass_flow

AMB = Ambient()  # 100 Pa, 293.15 K

# The paper-like operating geometry of the brief (a 0.6 m cushion, a few-mm cavity).
PAD = PlenumCushion(
    body_radius=0.6,
    plate_radius=0.55,
    lateral_gap=0.003,
    inlet_diameter=0.08,
    body_depth=0.15,
    cavity_depth=0.003,
)


def _fd_stiffness(pad: PlenumCushion, ps: float, h: float, amb: Ambient) -> float:
    d = 1e-5 * h
    return float(-(pad.evaluate(ps, h + d, amb).lift - pad.evaluate(ps, h - d, amb).lift) / (2 * d))


def _mass_balance_error(pad: PlenumCushion, st: CushionState, ps: ArrayLike, h: ArrayLike) -> float:
    """Largest relative mismatch of the three restriction flows, from the public orifice law."""
    t = AMB.temperature
    pb, pc = st.pressures["body"], st.pressures["cavity"]
    m_in = orifice_mass_flow(pad.inlet_discharge, pad.inlet_area, ps, pb, t)
    m_l = orifice_mass_flow(pad.lateral_discharge, pad.lateral_area, pb, pc, t)
    m_e = orifice_mass_flow(pad.edge_discharge, pad.perimeter * np.asarray(h), pc, AMB.pressure, t)
    return float(
        np.max(np.abs(np.stack([m_in, m_l, m_e]) - st.mass_flow) / st.mass_flow, initial=0.0)
    )


def test_operating_point_solution_is_consistent() -> None:
    st = PAD.evaluate(13e3, 1e-3, AMB)
    pb, pc = float(st.pressures["body"]), float(st.pressures["cavity"])
    assert AMB.pressure < pc < pb < 13e3
    # The three restrictions carry the same flow (root tolerance 1e-12 of the bracket).
    assert _mass_balance_error(PAD, st, 13e3, 1e-3) < 1e-10
    # Lift = p_b on the annulus outside the plate + p_c under the plate (gauge), by definition.
    a_b, a_p = PAD.footprint_area, PAD.plate_area
    assert float(st.lift) == pytest.approx((pb - 100) * (a_b - a_p) + (pc - 100) * a_p, rel=1e-14)
    # At 100 Pa the edge is choked and (for this inlet) the inlet and slot are not.
    assert st.choked["edge"] and not st.choked["inlet"] and not st.choked["lateral"]
    assert float(st.exit_mach) == 1.0
    # Reported indicators follow their stated definitions.
    assert float(st.reynolds) == pytest.approx(
        float(st.mass_flow) / (PAD.perimeter * AMB.viscosity), rel=1e-14
    )
    lam = float(AMB.mean_free_path_at(0.528282 * pc))
    assert float(st.knudsen) == pytest.approx(lam / 1e-3, rel=1e-5)


# Each case fixes which restrictions are choked, so both branches of every psi are exercised.
STIFFNESS_CASES = [
    # (description, pad, p_s, h, ambient, expected choked (inlet, lateral, edge))
    ("operating point", PAD, 13e3, 1e-3, AMB, (False, False, True)),
    ("small gap", PAD, 20e3, 0.5e-3, AMB, (False, False, True)),
    ("large gap", PAD, 10e3, 5e-3, AMB, (True, False, True)),
    ("inlet choked", replace(PAD, inlet_diameter=0.02), 13e3, 1e-3, AMB, (True, False, True)),
    ("slot choked", replace(PAD, lateral_gap=1e-4), 13e3, 1e-3, AMB, (False, True, True)),
    ("none choked", PAD, 160.0, 1e-3, AMB, (False, False, False)),
    ("atmosphere", PAD, 1.1e5, 1e-3, Ambient(pressure=1e5), (False, False, False)),
]


@pytest.mark.parametrize(
    ("pad", "ps", "h", "amb", "choked"),
    [c[1:] for c in STIFFNESS_CASES],
    ids=[c[0] for c in STIFFNESS_CASES],
)
def test_stiffness_matches_central_difference(
    pad: PlenumCushion, ps: float, h: float, amb: Ambient, choked: tuple[bool, bool, bool]
) -> None:
    st = pad.evaluate(ps, h, amb)
    assert (bool(st.choked["inlet"]), bool(st.choked["lateral"]), bool(st.choked["edge"])) == (
        choked
    )
    fd = _fd_stiffness(pad, ps, h, amb)
    # Relative step 1e-5: truncation ~ 1e-10; root noise ~ 1e-13 F / (1e-5 h k) <= 1e-7 (F/(k h)
    # is 1-10 here). None of the cases sits within 1e-5 h of a choking transition.
    assert float(st.stiffness) == pytest.approx(fd, rel=1e-6)
    assert float(st.stiffness) > 0.0


def test_damping_is_the_slope_of_dynamic_stiffness() -> None:
    for ps, h in [(13e3, 1e-3), (20e3, 0.5e-3), (10e3, 1.3e-3)]:
        st = PAD.evaluate(ps, h, AMB)
        tau = float(st.indicators["pressure_time_constant"])
        eps = 1e-3 / tau
        k_p, k_m = PAD.dynamic_stiffness(ps, h, AMB, np.array([eps, -eps]))
        slope = (k_p - k_m) / (2 * eps)
        # Central difference in s: error (eps tau)^2 ~ 1e-6 of the second-order term.
        assert float(st.damping) == pytest.approx(slope.real, rel=1e-5)
        assert abs(slope.imag) == 0.0
        # K(0) is the static stiffness (same linear algebra, rounding only).
        k0 = complex(PAD.dynamic_stiffness(ps, h, AMB, 0.0))
        assert k0.real == pytest.approx(float(st.stiffness), rel=1e-12)


def test_damping_sign_and_its_origin() -> None:
    """The paper-like volumes give negative damping; the analysis behind it, checked exactly."""
    st = PAD.evaluate(13e3, 1e-3, AMB)
    assert float(st.damping) < 0.0  # pneumatic hammer, reported as computed
    assert any("pneumatic hammer" in w for w in st.validity())
    # No cavity depth and a vanishing body: only the squeeze and the cavity's own h-volume
    # remain; p_c falls more slowly than 1/h (inlet not choked), so the squeeze wins.
    thin = replace(PAD, cavity_depth=0.0, body_depth=1e-9)
    assert float(thin.evaluate(13e3, 1e-3, AMB).damping) > 0.0
    # Doubly choked single cavity (plate = body, inlet choked, body volume ~ 0): p_c ~ 1/h, so
    # w + E dp/dh = -(p_c A_p/(R T)) cavity_depth/h and c = -c_w cavity_depth/h with the pure
    # squeeze value c_w = A_p^2 p_c^2 / (R T mdot) (since dmdot_e/dp_c = mdot/p_c).
    dc = PlenumCushion(
        body_radius=0.6,
        plate_radius=0.6,
        lateral_gap=0.003,
        inlet_diameter=0.02,
        body_depth=1e-9,
        cavity_depth=0.003,
    )
    for depth in (0.003, 0.0):
        s2 = replace(dc, cavity_depth=depth).evaluate(13e3, 1e-3, AMB)
        assert s2.choked["inlet"] and s2.choked["edge"]
        pc = float(s2.pressures["cavity"])
        c_w = dc.plate_area**2 * pc**2 / (R_AIR * AMB.temperature * float(s2.mass_flow))
        # The 1e-9 m body adds a term ~1e-6 c_w (its volume is 1e-6 of the cavity's).
        assert float(s2.damping) == pytest.approx(-c_w * depth / 1e-3, abs=1e-5 * c_w)


def test_dynamic_stiffness_broadcasts_over_s() -> None:
    s = 1j * np.array([0.1, 1.0, 10.0])
    k = PAD.dynamic_stiffness(np.array([12e3, 13e3])[:, None], 1e-3, AMB, s)
    assert k.shape == (2, 3)
    assert k.dtype == np.complex128
    one = PAD.dynamic_stiffness(13e3, 1e-3, AMB, 1j)
    assert complex(k[1, 1]) == pytest.approx(complex(one), rel=1e-12)


def test_lift_decreases_with_gap_and_max_lift_is_its_supremum() -> None:
    h = np.geomspace(1e-5, 1e-2, 40)
    st = PAD.evaluate(13e3, h, AMB)
    assert np.all(np.diff(st.lift) < 0.0)
    f_max = float(PAD.max_lift(13e3, AMB))
    assert f_max == pytest.approx((13e3 - 100.0) * PAD.footprint_area, rel=1e-14)
    assert np.all(st.lift < f_max)
    # h -> 0+: the edge conductance vanishes, the cushion pressure tends to p_s
    # (at h = 1e-8 m the edge area is 1e-3 of the 1e-5 m case; 1e-3 covers it).
    assert float(PAD.evaluate(13e3, 1e-8, AMB).lift) == pytest.approx(f_max, rel=1e-3)


def test_robust_over_the_documented_range() -> None:
    ps = AMB.pressure + np.geomspace(1.0, 1e5, 25)
    h = np.geomspace(1e-5, 1e-2, 25)
    pp, hh = np.meshgrid(ps, h, indexing="ij")
    for pad in (PAD, replace(PAD, plate_radius=0.6, inlet_diameter=0.02, cavity_depth=0.0)):
        st = pad.evaluate(pp, hh, AMB)
        pb, pc = st.pressures["body"], st.pressures["cavity"]
        assert np.all((AMB.pressure < pc) & (pc <= pb) & (pb < pp))
        assert np.all(st.stiffness > 0.0)
        assert np.all(np.isfinite(st.damping))
        # p_s - p_a = 1 Pa at 100 Pa puts the slot drop near rounding; 1e-6 still resolves it.
        assert _mass_balance_error(pad, st, pp, hh) < 1e-6


def test_validity_warnings() -> None:
    st = PAD.evaluate(13e3, np.array([1e-5, 1e-3, 1.5e-2]), AMB)
    text = "\n".join(st.validity())
    assert "knudsen" in text  # lambda(6.9 kPa)/10 um = 0.1 > 0.01
    assert "reynolds" in text  # tiny flow through a 10 um gap
    assert "gap_ratio" in text  # 15 mm / 0.6 m > 0.02
    # The rule message counts the points it concerns (1 of 3 for the Knudsen limit).
    kn = next(w for w in st.validity() if w.startswith("knudsen"))
    assert "1 of 3" in kn


def test_geometry_properties() -> None:
    assert PAD.footprint_area == pytest.approx(math.pi * 0.36)
    assert PAD.plate_area == pytest.approx(math.pi * 0.55**2)
    assert PAD.perimeter == pytest.approx(2 * math.pi * 0.6)
    assert PAD.inlet_area == pytest.approx(math.pi * 0.04**2)
    assert PAD.lateral_area == pytest.approx(2 * math.pi * 0.55 * 0.003)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"body_radius": -0.6}, "body_radius = -0.6: must be > 0 m"),
        ({"plate_radius": 0.7}, "plate_radius = 0.7: must be <= body_radius"),
        ({"lateral_gap": 0.0}, "lateral_gap"),
        ({"inlet_diameter": math.nan}, "inlet_diameter"),
        ({"body_depth": 0.0}, "body_depth"),
        ({"cavity_depth": -1e-3}, "cavity_depth = -0.001: must be >= 0 m"),
        ({"edge_discharge": 1.2}, r"edge_discharge = 1.2: must be in \(0, 1\]"),
        ({"inlet_discharge": 0.0}, "inlet_discharge"),
    ],
)
def test_bad_geometry_raises(kwargs: dict[str, float], match: str) -> None:
    with pytest.raises(ArgumentError, match=match):
        replace(PAD, **kwargs)


def test_bad_operating_inputs_raise() -> None:
    with pytest.raises(ArgumentError, match=r"gap = -0.001: must be > 0 m"):
        PAD.evaluate(13e3, -1e-3, AMB)
    with pytest.raises(ArgumentError, match=r"p_supply = 50\.0: must be > the ambient pressure"):
        PAD.evaluate(50.0, 1e-3, AMB)
    with pytest.raises(ArgumentError, match="p_supply"):
        PAD.max_lift(100.0, AMB)
    with pytest.raises(ArgumentError, match="gap = inf: must be finite"):
        PAD.evaluate(13e3, math.inf, AMB)
    with pytest.raises(ArgumentError, match=r"s = \(nan\+0j\): must be finite"):
        PAD.dynamic_stiffness(13e3, 1e-3, AMB, math.nan)
