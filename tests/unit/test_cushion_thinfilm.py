"""ThinFilmPad: quadrature, restrictor balance, exit choking, slip, derivatives, validity."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from podsim.core.constants import R_AIR
from podsim.core.errors import ArgumentError
from podsim.forces.cushion import GAP_RANGE, RestrictorKind, ThinFilmPad
from podsim.forces.gas import Ambient, orifice_mass_flow

AMB = Ambient()  # 100 Pa, 293.15 K
R, R0 = 0.4, 0.02


def _pad(
    restrictor: RestrictorKind, d: float = 0.0, length: float = 0.0, slip: bool = True
) -> ThinFilmPad:
    return ThinFilmPad(
        R, R0, restrictor, restrictor_diameter=d, restrictor_length=length, slip=slip
    )


@pytest.mark.parametrize(
    ("pad", "ps", "h"),
    [
        (_pad("none"), 10e3, 1e-3),  # choked exit, p_e = 663 Pa
        (_pad("none", slip=False), 100e3, 1e-5),  # p_e/p_r = 1e-3: sharpest exit layer
        (_pad("orifice", 2e-3), 10e3, 1e-3),  # unchoked exit, p_r = 860 Pa
        (_pad("capillary", 4e-3, 0.05), 10e3, 0.5e-3),
    ],
)
def test_lift_quadrature_matches_adaptive_quad(pad: ThinFilmPad, ps: float, h: float) -> None:
    st = pad.evaluate(ps, h, AMB)
    pa = AMB.pressure

    def integrand(r: float) -> float:
        return float((pad.pressure_profile(ps, h, AMB, [r])[0] - pa) * r)

    film, _ = quad(integrand, R0, R, epsabs=0.0, epsrel=1e-12, limit=200)
    ref = math.pi * R0**2 * (float(st.pressures["recess"]) - pa) + 2 * math.pi * film
    # 64 graded Gauss-Legendre nodes resolve the sqrt-like exit layer to ~1e-12 (quad's own
    # tolerance is 1e-12): 1e-10 leaves margin and would catch a node or weight error.
    assert float(st.lift) == pytest.approx(ref, rel=1e-10)


def test_pressure_profile_end_values() -> None:
    pad = _pad("orifice", 8e-3)
    st = pad.evaluate(10e3, 0.5e-3, AMB)
    p = pad.pressure_profile(10e3, 0.5e-3, AMB, [0.0, R0, R])
    np.testing.assert_allclose(p[:2], float(st.pressures["recess"]), rtol=1e-14)
    assert p[2] == pytest.approx(float(st.pressures["exit"]), rel=1e-12)
    assert bool(st.choked["exit"])  # the exit of this case is choked, p_e > p_a
    assert float(st.pressures["exit"]) > AMB.pressure


@pytest.mark.parametrize(
    ("restrictor", "d", "length", "h"),
    [
        ("orifice", 2e-3, 0.0, 1e-3),
        ("orifice", 8e-3, 0.0, 0.5e-3),
        ("inherent", 4e-2, 0.0, 5e-4),
        ("capillary", 2e-3, 0.05, 1e-3),
        ("capillary", 6e-3, 0.05, 1e-3),
    ],
)
def test_restrictor_flow_equals_film_flow(
    restrictor: RestrictorKind, d: float, length: float, h: float
) -> None:
    pad = _pad(restrictor, d, length)
    st = pad.evaluate(10e3, h, AMB)
    pr = float(st.pressures["recess"])
    t = AMB.temperature
    if restrictor == "orifice":
        m = float(orifice_mass_flow(0.61, math.pi * d**2 / 4, 10e3, pr, t))
    elif restrictor == "inherent":
        m = float(orifice_mass_flow(0.61, math.pi * d * h, 10e3, pr, t))
    else:
        m = math.pi * d**4 * (10e3**2 - pr**2) / (256 * AMB.viscosity * R_AIR * t * length)
    # Root tolerance 1e-12 of the bracket [p_a, p_s] in p_r.
    assert float(st.mass_flow) == pytest.approx(m, rel=1e-9)


def test_exit_choking_closure() -> None:
    pad = _pad("none")
    h = np.array([0.3e-3, 1e-3])
    st = pad.evaluate(np.array([600.0, 10e3]), h, AMB)
    choked = st.choked["exit"]
    assert not choked[0] and choked[1]
    c_t = AMB.isothermal_sound_speed
    pe = st.pressures["exit"]
    # Unchoked: exit at tube pressure and the flow below the isothermal sonic capacity.
    assert pe[0] == AMB.pressure
    assert st.mass_flow[0] < AMB.pressure / c_t**2 * c_t * 2 * math.pi * R * h[0]
    # Choked: mdot = rho_e sqrt(R T) 2 pi R h exactly (closed-form quadratic for p_e).
    rho_e = pe[1] / (R_AIR * AMB.temperature)
    assert st.mass_flow[1] == pytest.approx(rho_e * c_t * 2 * math.pi * R * h[1], rel=1e-13)
    # ... which is exit Mach 1/sqrt(gamma) with the adiabatic sound speed.
    assert st.exit_mach[1] == pytest.approx(1 / math.sqrt(1.4), rel=1e-12)


def test_no_restrictor_lift_is_nearly_gap_independent_at_100_pa() -> None:
    """Restrictor 'none': with p_r fixed, only slip and exit choking make F depend on h."""
    h = np.linspace(0.5e-3, 1.3e-3, 9)
    st = _pad("none").evaluate(9.4e3, h, AMB)  # Hyperloop Alpha's 9.4 kPa
    spread = float(st.lift.max() / st.lift.min() - 1)
    # Measured: +6.1 % from 0.5 to 1.3 mm, rising with h because the choked exit pressure
    # grows (p_e = 148 -> 982 Pa as the film conductance ~h^3 outgrows the exit area ~h).
    assert 0.02 < spread < 0.08
    assert np.all(np.diff(st.lift) > 0)  # negative stiffness
    assert np.all(st.stiffness < 0)
    # Without choking (1 kPa tube, unchoked) and without slip the lift is exactly constant.
    amb = Ambient(pressure=1e3)
    flat = _pad("none", slip=False).evaluate(3e3, h, amb)
    assert not np.any(flat.choked["exit"])
    np.testing.assert_allclose(flat.lift, flat.lift[0], rtol=1e-13)
    np.testing.assert_array_equal(flat.stiffness, 0.0)
    # Slip alone: a few per mille at Kn ~ 0.007-0.013 (the profile becomes more linear).
    slip = _pad("none").evaluate(3e3, h, amb)
    assert 1e-4 < float(slip.lift.max() / slip.lift.min() - 1) < 1e-2


def test_slip_flow_factor() -> None:
    """Slip multiplies the film flow by 1 + 6 Kn(p_mean) exactly (p_r fixed, exit unchoked)."""
    amb = Ambient(pressure=1e3)
    for h in (0.3e-3, 0.5e-3, 1e-3):
        with_slip = _pad("none").evaluate(3e3, h, amb)
        no_slip = _pad("none", slip=False).evaluate(3e3, h, amb)
        kn_mean = float(amb.mean_free_path_at(2e3)) / h
        ratio = float(with_slip.mass_flow / no_slip.mass_flow)
        # G(p_r) - G(p_e) = (p_r^2 - p_e^2)/2 (1 + 6 Lambda/(h p_mean)): exact, to rounding.
        assert ratio == pytest.approx(1 + 6 * kn_mean, rel=1e-12)


STIFFNESS_CASES = [
    # (id, pad, p_s, h, expected (restrictor choked, exit choked))
    ("orifice choked, exit free", _pad("orifice", 2e-3), 10e3, 1e-3, (True, False)),
    ("orifice free, exit choked", _pad("orifice", 8e-3), 10e3, 0.5e-3, (False, True)),
    ("orifice no slip", _pad("orifice", 2e-3, slip=False), 10e3, 1e-3, (True, False)),
    ("inherent choked, exit free", _pad("inherent", 2e-3), 10e3, 1e-3, (True, False)),
    ("inherent free, exit choked", _pad("inherent", 0.1), 10e3, 1e-3, (False, True)),
    ("inherent free, exit free", _pad("inherent", 0.1), 3e3, 1e-4, (False, False)),
    ("capillary, exit free", _pad("capillary", 2e-3, 0.05), 10e3, 1e-3, (False, False)),
    ("capillary, exit choked", _pad("capillary", 4e-3, 0.05), 10e3, 1e-3, (False, True)),
    ("none, exit choked", _pad("none"), 10e3, 1e-3, (False, True)),
    ("none, exit free (slip only)", _pad("none"), 300.0, 0.5e-3, (False, False)),
    ("none no slip, choked", _pad("none", slip=False), 10e3, 1e-3, (False, True)),
]


@pytest.mark.parametrize(
    ("pad", "ps", "h", "choked"),
    [c[1:] for c in STIFFNESS_CASES],
    ids=[c[0] for c in STIFFNESS_CASES],
)
def test_stiffness_matches_central_difference(
    pad: ThinFilmPad, ps: float, h: float, choked: tuple[bool, bool]
) -> None:
    st = pad.evaluate(ps, h, AMB)
    assert (bool(st.choked["restrictor"]), bool(st.choked["exit"])) == choked
    d = 1e-5 * h
    fd = -(pad.evaluate(ps, h + d, AMB).lift - pad.evaluate(ps, h - d, AMB).lift) / (2 * d)
    # Relative step 1e-5: truncation ~1e-10, root noise 1e-12 F/(1e-5 k h) <= 1e-6 for the
    # weakest case (k h / F ~ 0.15); measured agreement is 1e-10 to 1e-9.
    assert float(st.stiffness) == pytest.approx(float(fd), rel=1e-6)


def test_restrictor_makes_the_spring() -> None:
    """Orifice-fed pads stiffen at small gaps (inherent curtain area weakens it)."""
    h = np.array([0.5e-3, 1e-3])
    orifice = _pad("orifice", 2e-3).evaluate(10e3, h, AMB)
    inherent = _pad("inherent", 2e-3).evaluate(10e3, h, AMB)
    assert np.all(orifice.stiffness > 0) and np.all(inherent.stiffness > 0)
    assert orifice.lift[0] > orifice.lift[1]


def test_squeeze_film_damping_estimate() -> None:
    st = _pad("orifice", 2e-3).evaluate(10e3, np.array([0.5e-3, 1e-3]), AMB)
    # 3 pi mu R^4 / (2 h^3) with mu(293.15 K) = 1.8133e-5: 2187.5 N s/m at 1 mm (hand value).
    assert float(st.damping[1]) == pytest.approx(2187.5, rel=1e-4)
    assert float(st.damping[0] / st.damping[1]) == pytest.approx(8.0, rel=1e-12)  # ~ h^-3


def test_max_lift_is_supremum_over_gap_range() -> None:
    h = np.geomspace(*GAP_RANGE, 400)
    for pad in (_pad("orifice", 4e-3), _pad("capillary", 2e-3, 0.05), _pad("none")):
        dense = pad.evaluate(10e3, h, AMB).lift
        f_max = float(pad.max_lift(10e3, AMB))
        # Golden-section refinement is at least as good as a 400-point scan, and not above
        # the true supremum: it is a lift the model actually produces (within rounding).
        assert f_max >= float(dense.max()) * (1 - 1e-12)
        assert f_max <= float(dense.max()) * (1 + 1e-3)
    vec = _pad("orifice", 4e-3).max_lift(np.array([5e3, 10e3]), AMB)
    assert vec.shape == (2,)
    assert vec[1] > vec[0]


def test_validity_warnings() -> None:
    # The cushion.md validation case (p_a = 1 kPa, 3 kPa, 0.5 mm) is inside every limit.
    ok = _pad("none").evaluate(3e3, 0.5e-3, Ambient(pressure=1e3))
    assert ok.validity() == []
    # At 100 Pa, restrictor 'none' and 10 kPa the exit chokes and inertia matters.
    bad = _pad("none").evaluate(10e3, 1e-3, AMB).validity()
    text = "\n".join(bad)
    for key in ("exit_choked", "exit_mach", "reynolds", "entrance_mach"):
        assert key in text
    # No slip at Kn = 0.13 (100 Pa, 0.5 mm) warns about rarefaction.
    assert any(
        "knudsen" in w for w in _pad("none", slip=False).evaluate(300.0, 5e-4, AMB).validity()
    )


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"radius": 0.4, "recess_radius": 0.5, "restrictor": "none"},
         "recess_radius = 0.5: must be < radius"),
        ({"radius": -0.4, "recess_radius": 0.02, "restrictor": "none"},
         "radius = -0.4: must be > 0 m"),
        ({"radius": 0.4, "recess_radius": 0.02, "restrictor": "porous"},
         "restrictor = 'porous': must be one of"),
        ({"radius": 0.4, "recess_radius": 0.02, "restrictor": "orifice"}, "restrictor_diameter"),
        (
            {
                "radius": 0.4,
                "recess_radius": 0.02,
                "restrictor": "capillary",
                "restrictor_diameter": 1e-3,
            },
            "restrictor_length",
        ),
        (
            {
                "radius": 0.4,
                "recess_radius": 0.02,
                "restrictor": "orifice",
                "restrictor_diameter": 1e-3,
                "discharge": 0.0,
            },
            "discharge",
        ),
    ],
)
def test_bad_pad_raises(kwargs: dict[str, object], match: str) -> None:
    with pytest.raises(ArgumentError, match=match):
        ThinFilmPad(**kwargs)  # type: ignore[arg-type]


def test_bad_operating_inputs_raise() -> None:
    pad = _pad("orifice", 2e-3)
    with pytest.raises(ArgumentError, match=r"gap = -0.001: must be > 0 m"):
        pad.evaluate(10e3, -1e-3, AMB)
    with pytest.raises(ArgumentError, match="p_supply"):
        pad.evaluate(90.0, 1e-3, AMB)
    with pytest.raises(ArgumentError, match=r"radius = 0.5: must be in \[0, 0.4\] m"):
        pad.pressure_profile(10e3, 1e-3, AMB, [0.5])
