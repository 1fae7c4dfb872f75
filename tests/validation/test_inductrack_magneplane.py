"""Published cases T1 and T2 of eds.md §4: NASA Glenn MagnePlane's BreakPointDrag / MagMass and
MagDrag components (jcchin/MagnePlane, ``pod/magnetic_levitation/breakpoint_levitation.py``,
``magnetic_drag.py``; tests ``test_breakpoint_levitation.py``, ``test_levitation_group.py``).

MagnePlane's inputs are mapped explicitly to podsim's parameters below. MagnePlane's own tests
assert with rtol = 1 %; here every output is held to the digits MagnePlane printed: within half a
unit of the last printed digit.

MagnePlane fixes ``MU0 = 4 pi 1e-7`` (pre-2019 SI); podsim uses CODATA's measured mu0, which
differs by ``delta = mu0 / (4 pi 1e-7) - 1`` (~1e-10). The case is therefore run twice:
with podsim's ``MU0`` replaced by MagnePlane's value (must match every printed digit), and with
podsim's own ``MU0``, where each output may additionally move by at most ``2 |delta|`` relative
(the largest sensitivity |d ln X / d ln mu0| among these outputs is that of the drag,
``2 / (1 + r^2) <= 2``; the lift's is ``|r^2 - 1| / (r^2 + 1) <= 1``; ``R``, ``B0``, ``omega`` and
the mass do not depend on mu0).
"""

from __future__ import annotations

import math
from decimal import Decimal

import numpy as np
import pytest

from podsim.core.constants import MU0
from podsim.forces import inductrack
from podsim.forces.inductrack import HalbachArray, LadderTrack, evaluate, magnet_mass

MAGNEPLANE_MU0 = 4.0e-7 * math.pi

# MagnePlane T1 inputs (test_breakpoint_levitation.py), SI
M_POD = 3000.0  # kg
B_RES = 1.48  # T
NUM_MAG_HAL = 4  # magnets per wavelength
MAG_THK = 0.15  # m
L_POD = 22.0  # m
GAMMA = 1.0  # area fraction
SPACING = 0.0  # m
D_POD = 1.0  # m
TRACK_FACTOR = 0.75
W_STRIP = 0.005  # m, rung (strip) width
NUM_SHEETS = 1.0
DELTA_C = 0.0005334  # m, lamination thickness
STRIP_C = 0.0105  # m, strip centre spacing = circuit pitch
RC = 1.713e-8  # ohm m
VEL_B = 23.0  # m/s, "breakpoint" speed
H_LEV = 0.01  # m
G_MAGNEPLANE = 9.81  # m/s^2 (MagnePlane's g, not standard gravity)
RHO_MAG = 7500.0  # kg/m^3


def magneplane_case() -> tuple[HalbachArray, LadderTrack, float]:
    """MagnePlane's inputs as podsim parameters."""
    w = D_POD * TRACK_FACTOR  # w_track = w_mag = rung length
    array = HalbachArray(
        remanence=B_RES,
        thickness=MAG_THK,
        segments=NUM_MAG_HAL,
        wavelength=NUM_MAG_HAL * MAG_THK + SPACING,  # lam = M d + spacing
        width=w,
    )
    track = LadderTrack(
        pitch=STRIP_C,
        conductor_area=DELTA_C * W_STRIP * NUM_SHEETS,  # R = rc w / (delta_c w_strip n)
        resistivity=RC,
        added_inductance=0.0,  # MagnePlane: no inductive loading
        inductance_convention="width",  # track_ind = MU0 w / (4 pi strip_c / lam)
    )
    length = L_POD * GAMMA  # mag_area = w l_pod gamma
    return array, track, length


def _assert_printed(value: float, printed: str, mu0_sensitivity: float, delta: float) -> None:
    """``value`` equals ``printed`` to its last digit, widened by the documented mu0 shift."""
    exponent = Decimal(printed).as_tuple().exponent
    assert isinstance(exponent, int)
    half_unit = 0.5 * 10.0**exponent
    allowed = half_unit + mu0_sensitivity * abs(delta) * abs(float(printed))
    assert abs(value - float(printed)) <= allowed, (value, printed, allowed)


@pytest.fixture(params=["magneplane-mu0", "codata-mu0"])
def mu0_shift(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> float:
    """Run with MagnePlane's mu0 (shift 0) or podsim's own (shift = relative difference)."""
    if request.param == "magneplane-mu0":
        monkeypatch.setattr(inductrack, "MU0", MAGNEPLANE_MU0)
        return 0.0
    return MU0 / MAGNEPLANE_MU0 - 1.0


def test_t1_breakpoint_drag(mu0_shift: float) -> None:
    array, track, length = magneplane_case()
    circuit = track.circuit(array)
    state = evaluate(array, circuit, length, H_LEV, VEL_B)
    d = mu0_shift
    _assert_printed(circuit.resistance, "0.004817", 0.0, d)  # track_res [ohm]
    _assert_printed(circuit.inductance, "4.28571e-6", 1.0, d)  # track_ind [H]
    _assert_printed(array.peak_field, "1.055475", 0.0, d)  # b0 [T]
    _assert_printed(array.wavenumber * VEL_B, "240.855437", 0.0, d)  # omegab [rad/s]
    _assert_printed(float(state.lift), "520814.278077", 1.0, d)  # fyu [N]
    _assert_printed(float(state.drag), "2430517.899848", 2.0, d)  # fxu [N]
    _assert_printed(float(state.lift_to_drag), "0.214281", 1.0, d)  # ld_ratio [-]
    _assert_printed(magnet_mass(array, length, density=RHO_MAG), "18562.500000", 0.0, d)  # m_mag
    _assert_printed(array.width * length, "16.500000", 0.0, d)  # mag_area [m^2]
    # derived in eds.md §4: v_t = 107.34 m/s (and ld = v / v_t, asserted in the unit tests)
    _assert_printed(float(state.transition_speed), "107.34", 1.0, d)


def test_t2_magnetic_drag_at_cruise(mu0_shift: float) -> None:
    """MagDrag: D = W R / (omega L) at 350 m/s, i.e. the drag where the lift equals W."""
    array, track, length = magneplane_case()
    circuit = track.circuit(array)
    weight = M_POD * G_MAGNEPLANE  # pod_weight = 29430 N
    speed = 350.0
    # find the gap where our lift carries W exactly (F ~ exp(-2ky)), then read our drag there
    f_ref = float(evaluate(array, circuit, length, H_LEV, speed).lift)
    gap = H_LEV + math.log(f_ref / weight) / (2.0 * array.wavenumber)
    state = evaluate(array, circuit, length, gap, speed)
    assert float(state.lift) == pytest.approx(weight, rel=1e-12)  # log/exp roundtrip
    # mag_drag: sensitivity to mu0 is 1 (R/(omega L) ~ 1/L)
    _assert_printed(float(state.drag), "9025.39", 1.0, mu0_shift)
    _assert_printed(weight * float(state.loss_ratio), "9025.39", 1.0, mu0_shift)
    np.testing.assert_allclose(state.drag, weight * state.loss_ratio, rtol=1e-12)
