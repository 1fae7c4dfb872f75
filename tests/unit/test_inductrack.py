"""Unit tests of the Inductrack (Post & Ryutov) force law: closed forms, identities, derivatives,
signs, limits and input checks. Reference: eds.md §1-2, MODEL.md §4."""

from __future__ import annotations

import math
from decimal import Decimal

import numpy as np
import pytest

from podsim.core.constants import MU0
from podsim.core.errors import ArgumentError
from podsim.forces.inductrack import (
    Circuit,
    EnvelopeCircuit,
    HalbachArray,
    LadderTrack,
    damping,
    drag,
    dynamic_stiffness,
    evaluate,
    lift,
    magnet_mass,
    peak_field,
    stiffness,
    transition_speed,
)

# MagnePlane T1 array and laminated track (eds.md §4), and a second, unrelated configuration
# (short wavelength, M = 8, litz-like rung, Post's inductive loading) so that no identity below
# holds only by accident of one parameter set.
T1_ARRAY = HalbachArray(remanence=1.48, thickness=0.15, segments=4, wavelength=0.6, width=0.75)
T1_TRACK = LadderTrack(pitch=0.0105, conductor_area=0.0005334 * 0.005, resistivity=1.713e-8)
POD_ARRAY = HalbachArray(remanence=1.35, thickness=0.025, segments=8, wavelength=0.1, width=0.4)
POD_TRACK = LadderTrack(
    pitch=0.004, conductor_area=2.0e-6, resistivity=2.65e-8, added_inductance=1.0e-7
)
CONFIGS = [
    pytest.param(T1_ARRAY, T1_TRACK, 22.0, id="magneplane"),
    pytest.param(POD_ARRAY, POD_TRACK, 1.5, id="loaded-pod"),
]


def _half_unit(printed: str) -> float:
    """Half a unit in the last printed digit of ``printed``."""
    exponent = Decimal(printed).as_tuple().exponent
    assert isinstance(exponent, int)
    return 0.5 * 10.0**exponent


# ------------------------------------------------------------------------------------------
# closed forms
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("remanence", "thickness", "wavelength", "printed"),
    [
        (1.48, 0.15, 0.6, "1.055475"),  # MagnePlane BreakPointDrag defaults
        (1.21, 0.012, 4 * 0.012 + 0.007, "0.81281"),  # MagnePlane lev-group test, lambda = M d + s
    ],
)
def test_peak_field_magneplane_arrays(
    remanence: float, thickness: float, wavelength: float, printed: str
) -> None:
    array = HalbachArray(remanence, thickness, 4, wavelength, 0.11)
    # "to the printed digits": within half a unit of the last printed digit
    assert abs(peak_field(array) - float(printed)) <= _half_unit(printed)
    assert array.peak_field == peak_field(array)


def test_peak_field_formula_and_limits() -> None:
    # eds.md §1 "useful numbers", printed to 4 digits: M=4, d=lambda/4 -> 0.7132 Br;
    # M=8, d=lambda/4 -> 0.7719 Br; M=4, d -> inf -> 0.9003 Br
    for segments, thickness, printed in [(4, 0.025, "0.7132"), (8, 0.025, "0.7719")]:
        array = HalbachArray(1.0, thickness, segments, 0.1, 0.1)
        assert abs(array.peak_field - float(printed)) <= _half_unit(printed)
    thick = HalbachArray(1.0, 10.0, 4, 0.1, 0.1)  # exp(-k d) = exp(-628) = 0
    assert abs(thick.peak_field - 0.9003) <= _half_unit("0.9003")
    # the face field cannot exceed Br (sinc < 1, 1 - exp(-kd) < 1)
    assert thick.peak_field < thick.remanence
    assert T1_ARRAY.wavenumber == 2 * math.pi / 0.6


def test_ladder_circuit_width_convention() -> None:
    c = T1_TRACK.circuit(T1_ARRAY)
    k, w, dc = T1_ARRAY.wavenumber, T1_ARRAY.width, T1_TRACK.pitch
    # one or two roundings in each product: 1e-15 relative is a few ulp
    assert c.inductance == pytest.approx(MU0 * w / (2 * k * dc), rel=1e-15)
    assert c.resistance == pytest.approx(1.713e-8 * w / (0.0005334 * 0.005), rel=1e-15)
    assert c.pitch == dc
    loaded = POD_TRACK.circuit(POD_ARRAY)
    w2, k2 = POD_ARRAY.width, POD_ARRAY.wavenumber
    expected = MU0 * w2 / (2 * k2 * POD_TRACK.pitch) + POD_TRACK.added_inductance
    assert loaded.inductance == pytest.approx(expected, rel=1e-15)


def test_ladder_circuit_perimeter_convention() -> None:
    track = LadderTrack(0.0105, 0.0005334 * 0.005, 1.713e-8, inductance_convention="perimeter")
    c = track.circuit(T1_ARRAY)
    k, w, dc = T1_ARRAY.wavenumber, T1_ARRAY.width, track.pitch
    assert c.inductance == pytest.approx(MU0 * 2 * (w + dc) / (2 * k * dc), rel=1e-15)
    # R keeps the rung length w in both conventions
    assert c.resistance == T1_TRACK.circuit(T1_ARRAY).resistance


def test_transition_speed_is_thin_sheet_speed() -> None:
    # eds.md eq. 15: width convention, no loading -> v_t = 2 rho dc / (mu0 A_c), length cancels
    c = T1_TRACK.circuit(T1_ARRAY)
    expected = 2 * 1.713e-8 * 0.0105 / (MU0 * 0.0005334 * 0.005)
    assert transition_speed(T1_ARRAY, c) == pytest.approx(expected, rel=1e-14)  # few ulp
    # eds.md prints the MagnePlane value as 107.3 m/s
    assert abs(transition_speed(T1_ARRAY, c) - 107.3) <= _half_unit("107.3")


# ------------------------------------------------------------------------------------------
# v >> v_t asymptote: image pressure (width) and its perimeter counterpart
# ------------------------------------------------------------------------------------------
GAP = np.array([0.005, 0.02, 0.05])


def _asymptotic_pressure(array: HalbachArray, track: LadderTrack, length: float) -> np.ndarray:
    c = track.circuit(array)
    # r^2 = 1e-12 at v = 1e6 v_t: the speed factor 1/(1+r^2) differs from 1 by 1e-12
    v = 1.0e6 * transition_speed(array, c)
    return lift(array, c, length, GAP, v) / (array.width * length)


def test_width_convention_tends_to_image_pressure() -> None:
    image = T1_ARRAY.peak_field**2 / MU0 * np.exp(-2 * T1_ARRAY.wavenumber * GAP)
    # 1e-12 from the finite speed plus roundoff ~1e-15: rtol 1e-11
    np.testing.assert_allclose(_asymptotic_pressure(T1_ARRAY, T1_TRACK, 22.0), image, rtol=1e-11)


def test_perimeter_convention_asymptote() -> None:
    track = LadderTrack(0.0105, 0.0005334 * 0.005, 1.713e-8, inductance_convention="perimeter")
    w, dc = T1_ARRAY.width, track.pitch
    image = T1_ARRAY.peak_field**2 / MU0 * np.exp(-2 * T1_ARRAY.wavenumber * GAP)
    # exactly (B0^2/mu0) e^{-2ky} w / (2 (w + dc)): "half" only up to dc/(w + dc) = 1.4 %
    factor = w / (2 * (w + dc))
    pressure = _asymptotic_pressure(T1_ARRAY, track, 22.0)
    np.testing.assert_allclose(pressure, factor * image, rtol=1e-11)
    assert abs(pressure[0] / image[0] - 0.5) > 1e-3  # not exactly half (0.4930)
    # and the transition speed scales by the same factor (R unchanged, L / factor)
    vt_w = transition_speed(T1_ARRAY, T1_TRACK.circuit(T1_ARRAY))
    vt_p = transition_speed(T1_ARRAY, track.circuit(T1_ARRAY))
    assert vt_p == pytest.approx(factor * vt_w, rel=1e-14)


def test_added_inductance_lowers_asymptote_by_inductance_ratio() -> None:
    c = POD_TRACK.circuit(POD_ARRAY)
    ls = c.inductance - POD_TRACK.added_inductance
    image = POD_ARRAY.peak_field**2 / MU0 * np.exp(-2 * POD_ARRAY.wavenumber * GAP)
    np.testing.assert_allclose(
        _asymptotic_pressure(POD_ARRAY, POD_TRACK, 1.5), image * ls / c.inductance, rtol=1e-11
    )


# ------------------------------------------------------------------------------------------
# identities (eds.md eqs. 7, 10, 11, 16)
# ------------------------------------------------------------------------------------------
def _grid(array: HalbachArray, circuit: Circuit) -> tuple[np.ndarray, np.ndarray, float]:
    vt = transition_speed(array, circuit)
    speed = vt * np.concatenate([np.logspace(-3, 3, 25), [1.0]])
    gap = np.array([[0.003], [0.01], [0.03]])
    return gap, speed, vt


@pytest.mark.parametrize(("array", "track", "length"), CONFIGS)
def test_lift_to_drag_and_power_identities(
    array: HalbachArray, track: LadderTrack, length: float
) -> None:
    c = track.circuit(array)
    gap, speed, vt = _grid(array, c)
    st = evaluate(array, c, length, gap, speed)
    # a handful of roundings in each closed form: 1e-13 relative
    np.testing.assert_allclose(
        st.lift / st.drag, np.broadcast_to(speed / vt, st.lift.shape), rtol=1e-13
    )
    np.testing.assert_allclose(
        st.lift_to_drag, np.broadcast_to(speed / vt, st.lift.shape), rtol=1e-15
    )
    np.testing.assert_allclose(st.loss_ratio * st.lift_to_drag, 1.0, rtol=1e-15)
    # Fx v = Fy v_t exactly (energy balance, eds.md eq. 11)
    np.testing.assert_allclose(st.drag_power, st.drag * speed, rtol=1e-15)
    np.testing.assert_allclose(st.drag * speed, st.lift * vt, rtol=1e-13)
    np.testing.assert_allclose(st.transition_speed, vt, rtol=0)
    np.testing.assert_allclose(st.circuits, length / track.pitch, rtol=0)


@pytest.mark.parametrize(("array", "track", "length"), CONFIGS)
def test_lift_at_transition_speed_is_half_asymptote(
    array: HalbachArray, track: LadderTrack, length: float
) -> None:
    c = track.circuit(array)
    vt = transition_speed(array, c)
    k, w = array.wavenumber, array.width
    n = length / c.pitch
    f_inf = n * array.peak_field**2 * w**2 / (2 * k * c.inductance)  # eds.md eq. 10
    st = evaluate(array, c, length, GAP, vt)
    np.testing.assert_allclose(st.lift, f_inf * np.exp(-2 * k * GAP) / 2, rtol=1e-13)
    # at v_t the drag equals the lift (r = 1)
    np.testing.assert_allclose(st.drag, st.lift, rtol=1e-14)


@pytest.mark.parametrize(("array", "track", "length"), CONFIGS)
def test_drag_is_maximal_at_transition_speed(
    array: HalbachArray, track: LadderTrack, length: float
) -> None:
    c = track.circuit(array)
    vt = transition_speed(array, c)
    speed = vt * np.logspace(-2, 2, 4001)  # v_t is grid point 2000
    d = drag(array, c, length, 0.02, speed)
    assert int(np.argmax(d)) == 2000
    d_vt = drag(array, c, length, 0.02, vt)
    assert np.all(d <= d_vt * (1 + 1e-15))  # nothing on the grid beats the peak
    # the peak is strict: 0.1 % either side is lower (by ~1e-6 relative, far above roundoff)
    assert drag(array, c, length, 0.02, 0.999 * vt) < d_vt
    assert drag(array, c, length, 0.02, 1.001 * vt) < d_vt


@pytest.mark.parametrize(("array", "track", "length"), CONFIGS)
def test_stiffness_is_2k_lift(array: HalbachArray, track: LadderTrack, length: float) -> None:
    c = track.circuit(array)
    gap, speed, _ = _grid(array, c)
    st = evaluate(array, c, length, gap, speed)
    np.testing.assert_allclose(st.stiffness, 2 * array.wavenumber * st.lift, rtol=1e-15)


# ------------------------------------------------------------------------------------------
# analytic derivatives against central differences
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize(("array", "track", "length"), CONFIGS)
def test_stiffness_against_central_difference_in_gap(
    array: HalbachArray, track: LadderTrack, length: float
) -> None:
    c = track.circuit(array)
    gap, speed, _ = _grid(array, c)
    k = array.wavenumber
    # F ~ exp(-2ky): the central difference has truncation error (2kh)^2/6 and roundoff
    # ~eps/(2kh). With 2kh = 1e-4: 1.7e-9 and 2e-12, both far below rtol 1e-7.
    h = 1.0e-4 / (2 * k)
    fd = -(lift(array, c, length, gap + h, speed) - lift(array, c, length, gap - h, speed)) / (
        2 * h
    )
    np.testing.assert_allclose(stiffness(array, c, length, gap, speed), fd, rtol=1e-7)


@pytest.mark.parametrize(("array", "track", "length"), CONFIGS)
@pytest.mark.parametrize("speed_ratio", [0.0, 0.3, 3.0, 30.0])
def test_damping_is_slope_of_dynamic_stiffness(
    array: HalbachArray, track: LadderTrack, length: float, speed_ratio: float
) -> None:
    c = track.circuit(array)
    vt = transition_speed(array, c)
    v = speed_ratio * vt
    gap = np.array([0.004, 0.02])
    # K(s) is rational with poles at -p, -conj(p), p = R/L + j k v. A central difference with
    # h = 1e-4 |p| has relative truncation error (h/|p|)^2 / |cos 2 arg p| <= 1.3e-8 at these
    # speeds (|cos 2 arg p| >= 0.8) and roundoff < 1e-10: rtol 1e-7.
    h = 1.0e-4 * abs(complex(c.resistance / c.inductance, array.wavenumber * v))
    kp = dynamic_stiffness(array, c, length, gap, v, h)
    km = dynamic_stiffness(array, c, length, gap, v, -h)
    slope = (kp - km) / (2 * h)
    np.testing.assert_allclose(slope.imag, 0.0, atol=0)  # K is real on the real axis
    np.testing.assert_allclose(damping(array, c, length, gap, v), slope.real, rtol=1e-7)


@pytest.mark.parametrize(("array", "track", "length"), CONFIGS)
def test_dynamic_stiffness_at_zero_is_static_stiffness(
    array: HalbachArray, track: LadderTrack, length: float
) -> None:
    c = track.circuit(array)
    gap, speed, _ = _grid(array, c)
    k0 = dynamic_stiffness(array, c, length, gap, speed, 0.0)
    np.testing.assert_allclose(k0.real, stiffness(array, c, length, gap, speed), rtol=1e-13)
    np.testing.assert_array_equal(k0.imag, 0.0)


# ------------------------------------------------------------------------------------------
# damping: signs and the v -> 0 limit
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize(("array", "track", "length"), CONFIGS)
def test_damping_sign_change_at_transition_speed(
    array: HalbachArray, track: LadderTrack, length: float
) -> None:
    c = track.circuit(array)
    vt = transition_speed(array, c)
    c_zero = damping(array, c, length, 0.02, 0.0)
    # exactly zero in the closed form (v_t^2 - v^2 = 0); allow roundoff of the scale c(0)
    assert abs(float(damping(array, c, length, 0.02, vt))) <= 1e-14 * float(c_zero)
    below = damping(array, c, length, 0.02, vt * np.linspace(0.01, 0.99, 50))
    above = damping(array, c, length, 0.02, vt * np.linspace(1.01, 1000.0, 50))
    assert np.all(below > 0)
    assert np.all(above < 0)
    # v >> v_t: c -> -F v_t / v^2 (eds.md §2.7); relative correction 2 r^2 = 2e-6 at r = 1e-3
    f = lift(array, c, length, 0.02, 1000 * vt)
    assert float(above[-1]) == pytest.approx(float(-f * vt / (1000 * vt) ** 2), rel=1e-5)


@pytest.mark.parametrize(("array", "track", "length"), CONFIGS)
def test_damping_at_rest_is_eddy_current_limit(
    array: HalbachArray, track: LadderTrack, length: float
) -> None:
    c = track.circuit(array)
    vt = transition_speed(array, c)
    n = length / c.pitch
    expected = (
        n
        * array.peak_field**2
        * array.width**2
        * np.exp(-2 * array.wavenumber * GAP)
        / (2 * c.resistance)
    )  # N k^2 Phi_a^2 / (2 R), see evaluate() notes
    np.testing.assert_allclose(damping(array, c, length, GAP, 0.0), expected, rtol=1e-13)
    # continuous at v -> 0: c(v)/c(0) = (1 - x^2)/(1 + x^2)^2 = 1 - 3 x^2, x = v/v_t = 1e-6
    np.testing.assert_allclose(damping(array, c, length, GAP, 1e-6 * vt), expected, rtol=1e-11)


def test_zero_speed_state() -> None:
    c = T1_TRACK.circuit(T1_ARRAY)
    st = evaluate(T1_ARRAY, c, 22.0, GAP, 0.0)
    for field in (st.lift, st.drag, st.stiffness, st.drag_power, st.lift_to_drag):
        np.testing.assert_array_equal(field, 0.0)
    assert np.all(np.isposinf(st.loss_ratio))
    assert np.all(st.damping > 0)


# ------------------------------------------------------------------------------------------
# shapes, wrappers, mass, envelope basics
# ------------------------------------------------------------------------------------------
def test_broadcasting_and_wrappers() -> None:
    c = T1_TRACK.circuit(T1_ARRAY)
    gap = np.array([[0.005], [0.01], [0.02]])
    speed = np.array([0.0, 10.0, 100.0, 400.0])
    st = evaluate(T1_ARRAY, c, 22.0, gap, speed)
    for name in (
        "lift",
        "drag",
        "stiffness",
        "damping",
        "transition_speed",
        "loss_ratio",
        "lift_to_drag",
        "circuits",
        "drag_power",
    ):
        assert getattr(st, name).shape == (3, 4), name
    np.testing.assert_array_equal(lift(T1_ARRAY, c, 22.0, gap, speed), st.lift)
    np.testing.assert_array_equal(drag(T1_ARRAY, c, 22.0, gap, speed), st.drag)
    np.testing.assert_array_equal(stiffness(T1_ARRAY, c, 22.0, gap, speed), st.stiffness)
    np.testing.assert_array_equal(damping(T1_ARRAY, c, 22.0, gap, speed), st.damping)
    # scalar in, 0-d out; one element of the grid equals the scalar evaluation
    one = evaluate(T1_ARRAY, c, 22.0, 0.01, 100.0)
    assert one.lift.shape == ()
    assert float(one.lift) == float(st.lift[1, 2])
    k = dynamic_stiffness(T1_ARRAY, c, 22.0, gap, speed, np.array([0.0, 1j, 10j, 100j]))
    assert k.shape == (3, 4)


def test_lift_scales_with_length_and_decays_with_gap() -> None:
    c = T1_TRACK.circuit(T1_ARRAY)
    f1 = lift(T1_ARRAY, c, 11.0, 0.01, 200.0)
    f2 = lift(T1_ARRAY, c, 22.0, 0.01, 200.0)
    assert float(f2 / f1) == pytest.approx(2.0, rel=1e-15)
    # decay length 1/(2k) = lambda/(4 pi): F(y + lambda/(4 pi)) = F(y)/e
    f3 = lift(T1_ARRAY, c, 22.0, 0.01 + 0.6 / (4 * math.pi), 200.0)
    assert float(f3 / f2) == pytest.approx(math.exp(-1.0), rel=1e-14)


def test_magnet_mass() -> None:
    # rho w l d (1 + s): 7500 * 0.75 * 22 * 0.15 = 18562.5 kg (MagnePlane MagMass)
    assert magnet_mass(T1_ARRAY, 22.0) == pytest.approx(18562.5, rel=1e-15)
    assert magnet_mass(T1_ARRAY, 22.0, density=7400.0, structure_factor=0.25) == pytest.approx(
        7400.0 * 0.75 * 22.0 * 0.15 * 1.25, rel=1e-15
    )


def test_envelope_steady_state_is_a_fixed_point() -> None:
    c = POD_TRACK.circuit(POD_ARRAY)
    env = EnvelopeCircuit(POD_ARRAY, c, 1.5)
    speed = np.array([0.0, 1.0, 30.0, 300.0])
    i0 = env.steady_state(0.015, speed)
    rate = env.derivative(0.0, i0, 0.015, 0.0, speed)
    # |dI/dt| vs the size of either term of the balance, (R/L)|I| and omega |Phi_a| / L
    scale = (
        env.flux_amplitude(0.015)
        * (c.resistance + POD_ARRAY.wavenumber * speed)
        / (c.inductance**2)
    )
    assert np.all(np.abs(rate) <= 1e-14 * scale)
    # closed form eds.md eq. 4: I = -(Phi_a/L)(1 + j r)/(1 + r^2)
    r = transition_speed(POD_ARRAY, c) / speed[1:]
    expected = -(env.flux_amplitude(0.015) / c.inductance) * (1 + 1j * r) / (1 + r**2)
    np.testing.assert_allclose(i0[1:], expected, rtol=1e-14)
    assert i0[0] == 0
    assert env.circuits == pytest.approx(1.5 / POD_TRACK.pitch, rel=1e-15)


def test_envelope_gap_rate_drives_current() -> None:
    # at v = 0 the only source is -dPhi_a/dt = k ydot Phi_a: dI/dt = k ydot Phi_a / L
    c = T1_TRACK.circuit(T1_ARRAY)
    env = EnvelopeCircuit(T1_ARRAY, c, 22.0)
    rate = env.derivative(0.0, 0.0, 0.01, 0.1, 0.0)
    expected = T1_ARRAY.wavenumber * 0.1 * env.flux_amplitude(0.01) / c.inductance
    assert complex(rate) == pytest.approx(complex(expected), rel=1e-15)


# ------------------------------------------------------------------------------------------
# input checks: ArgumentError naming argument, value and rule
# ------------------------------------------------------------------------------------------
GOOD_ARRAY = {"remanence": 1.4, "thickness": 0.02, "segments": 4, "wavelength": 0.1, "width": 0.3}
GOOD_TRACK = {"pitch": 0.005, "conductor_area": 1e-6, "resistivity": 1.7e-8}


@pytest.mark.parametrize(
    ("field", "value", "match"),
    [
        ("remanence", -1.2, r"remanence = -1\.2: must be > 0 T"),
        ("thickness", 0.0, r"thickness = 0\.0: must be > 0 m"),
        ("segments", 1, r"segments = 1: must be an integer >= 2"),
        ("segments", 4.0, r"segments = 4\.0: must be an integer >= 2"),
        ("segments", True, r"segments = True: must be an integer >= 2"),
        ("wavelength", float("nan"), r"wavelength = nan: must be finite"),
        ("width", -0.3, r"width = -0\.3: must be > 0 m"),
    ],
)
def test_bad_halbach_array(field: str, value: object, match: str) -> None:
    with pytest.raises(ArgumentError, match=match):
        HalbachArray(**{**GOOD_ARRAY, field: value})


@pytest.mark.parametrize(
    ("field", "value", "match"),
    [
        ("pitch", 0.0, r"pitch = 0\.0: must be > 0 m"),
        ("conductor_area", -1e-6, r"conductor_area = -1e-06: must be > 0 m\^2"),
        ("resistivity", float("inf"), r"resistivity = inf: must be finite"),
        ("added_inductance", -1e-9, r"added_inductance = -1e-09: must be >= 0 H"),
        ("inductance_convention", "loop",
         r"inductance_convention = 'loop': must be one of 'width', 'perim"),
    ],
)
def test_bad_ladder_track(field: str, value: object, match: str) -> None:
    with pytest.raises(ArgumentError, match=match):
        LadderTrack(**{**GOOD_TRACK, field: value})


@pytest.mark.parametrize(
    ("field", "value", "match"),
    [
        ("resistance", 0.0, r"resistance = 0\.0: must be > 0 ohm"),
        ("inductance", -1e-6, r"inductance = -1e-06: must be > 0 H"),
        ("pitch", "abc", r"pitch = 'abc': must be a real number"),
    ],
)
def test_bad_circuit(field: str, value: object, match: str) -> None:
    good = {"resistance": 1e-3, "inductance": 1e-6, "pitch": 0.01}
    with pytest.raises(ArgumentError, match=match):
        Circuit(**{**good, field: value})


def test_bad_evaluation_inputs() -> None:
    c = T1_TRACK.circuit(T1_ARRAY)
    with pytest.raises(ArgumentError, match=r"gap = -0\.001: must be > 0 m"):
        evaluate(T1_ARRAY, c, 22.0, [0.01, -0.001, 0.02], 100.0)
    with pytest.raises(ArgumentError, match=r"gap = 0\.0: must be > 0 m"):
        lift(T1_ARRAY, c, 22.0, 0.0, 100.0)
    with pytest.raises(ArgumentError, match=r"gap = nan: must be finite"):
        stiffness(T1_ARRAY, c, 22.0, float("nan"), 100.0)
    with pytest.raises(ArgumentError, match=r"speed = -5\.0: must be >= 0 m/s"):
        drag(T1_ARRAY, c, 22.0, 0.01, [10.0, -5.0])
    with pytest.raises(ArgumentError, match=r"length = -22\.0: must be > 0 m"):
        damping(T1_ARRAY, c, -22.0, 0.01, 10.0)
    with pytest.raises(ArgumentError, match=r"gap = -0\.01: must be > 0 m"):
        dynamic_stiffness(T1_ARRAY, c, 22.0, -0.01, 10.0, 1j)
    with pytest.raises(ArgumentError, match=r"density = 0\.0: must be > 0 kg/m\^3"):
        magnet_mass(T1_ARRAY, 22.0, density=0.0)
    with pytest.raises(ArgumentError, match=r"structure_factor = -0\.1: must be >= 0"):
        magnet_mass(T1_ARRAY, 22.0, structure_factor=-0.1)
    with pytest.raises(ArgumentError, match=r"length = 0\.0: must be > 0 m"):
        EnvelopeCircuit(T1_ARRAY, c, 0.0)
    env = EnvelopeCircuit(T1_ARRAY, c, 22.0)
    with pytest.raises(ArgumentError, match=r"speed = -1\.0: must be >= 0 m/s"):
        env.steady_state(0.01, -1.0)
    with pytest.raises(ArgumentError, match=r"gap_rate = inf: must be finite"):
        env.derivative(0.0, 0.0, 0.01, float("inf"), 10.0)
    with pytest.raises(ArgumentError, match=r"gap = -0\.02: must be > 0 m"):
        env.forces(0.0, -0.02)
