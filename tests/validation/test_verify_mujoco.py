"""Our vibration models against MuJoCo (issue 5; the paper's Table 2 check against ADAMS).

MuJoCo gets the pod as bodies, joints and element sites from the design (podsim.verify), not
our matrices; it computes the kinematics, the composite inertia, the moment arms, gravity and
the element forces, and we linearise its dynamics by central differences. Both presets, both
views: the asymmetric one (CG off-centre, unequal modules, uneven cushion spacing) makes sure
agreement is not an accident of symmetry.
"""

from __future__ import annotations

import numpy as np
import pytest
from presets import CASES, equilibrium

from podsim.analysis.modal import modes
from podsim.core.constants import G0
from podsim.core.linalg import mac, pair_modes
from podsim.equilibrium import Equilibrium
from podsim.models.views import build
from podsim.verify.pod import describe

pytest.importorskip("mujoco", reason="MuJoCo is the 'verify' extra (podsim[verify])")

from podsim.verify import mujoco_model as mm
from podsim.verify.compare import (
    FREQ_TOL_MUJOCO,
    MAC_MIN,
    RESPONSE_TOL,
    direct_response,
    response_agreement,
)


@pytest.fixture(scope="module", params=CASES, ids=[f"{d}-{v}" for d, v in CASES])
def case(request: pytest.FixtureRequest) -> tuple[Equilibrium, mm.MujocoPod, mm.MujocoModes]:
    eq = equilibrium(request.param[0])
    pod = mm.build(describe(eq, request.param[1]))
    return eq, pod, mm.modes(pod)


def test_frequencies_and_shapes_agree(case: tuple[Equilibrium, mm.MujocoPod, mm.MujocoModes]
                                      ) -> None:
    """Issue 5's targets: 0.5 % and MAC >= 0.99 for every mode (measured: <= 1.1e-6 and
    MAC >= 1 - 2e-10). The residual differences are real: MuJoCo rotates exactly about its
    own exact balance, podsim linearises about a small-angle trim (see test_balance...)."""
    eq, pod, mj = case
    ours = build(eq, pod.description.view, geometric=True, cushions="quasi-static")
    result = modes(ours)
    pair, macs = pair_modes(result.vectors, mj.shapes, ours.M)
    for mode, j, mac_value in zip(result.modes, pair, macs, strict=True):
        assert mac_value >= MAC_MIN, mode.number
        if mode.rigid:
            assert mj.rigid[j]
            continue
        assert mj.frequencies_hz[j] == pytest.approx(mode.frequency_hz, rel=FREQ_TOL_MUJOCO)
    # The pairing is the frequency order: no two modes are so close that they swap.
    assert list(pair) == list(range(len(pair)))


def test_matrices_agree_entry_by_entry(case: tuple[Equilibrium, mm.MujocoPod, mm.MujocoModes]
                                       ) -> None:
    """Much tighter than the issue asks, to catch a wrong lever arm that the frequencies
    could hide: a 1 mm error in a 10 m arm is 2e-4 of K. Measured <= 1.6e-7: MuJoCo turns the
    mass distribution with the trim attitude (angle <= 3e-4 rad times an inertia product
    share of ~5e-4) and linearises 6e-6 rad away in roll (the balance shift below);
    the central differences add ~1e-9. 1e-5 leaves margin for both."""
    eq, pod, mj = case
    ours = build(eq, pod.description.view, geometric=True, cushions="quasi-static")
    lin = mj.linearised
    for name, a, b in (("M", lin.M, ours.M), ("C", lin.C, ours.C), ("K", lin.K, ours.K)):
        assert np.max(np.abs(a - b)) <= 1e-5 * np.max(np.abs(b)), name
    # MuJoCo's K is the Jacobian of conservative forces at a balance point: symmetric to the
    # difference error (~1e-4 N/m in 1e9).
    assert mj.k_asymmetry <= 1e-9


def test_rigid_surge_is_a_rigid_translation_in_mujoco() -> None:
    """The force-driven 7-DOF view has one zero-frequency mode: body and both modules surging
    together. MuJoCo has exactly one mode with omega^2 <= 1e-9 max omega^2, and it is that
    translation (MAC 1 to round-off)."""
    for name in ("industrial-pod-v1", "asymmetric-pod"):
        pod = mm.build(describe(equilibrium(name), "7dof"))
        mj = mm.modes(pod)
        assert int(np.sum(mj.rigid)) == 1
        shape = mj.shapes[:, int(np.argmax(mj.rigid))]
        translation = np.array([1.0, 0, 0, 1.0, 0, 1.0, 0])
        assert mac(shape, translation, mj.linearised.M) >= 1 - 1e-9
        # and the next mode is a real vibration, 4-5 Hz
        assert mj.frequencies_hz[1] > 1.0


def test_geometric_stiffness_is_what_mujoco_sees() -> None:
    """MuJoCo with gravity and the static element forces matches ``geometric=True``; without
    them (``static_loads=False``) it matches ``geometric=False``. The two differ by 1.2 % in
    the roll frequency of the default pod (docs/model-notes.md), 100 times the MuJoCo
    tolerance used here (1e-4: measured <= 1e-6), so the test tells them apart."""
    eq = equilibrium("industrial-pod-v1")
    desc = describe(eq, "3dof")
    loaded = mm.modes(mm.build(desc)).frequencies_hz
    plain = mm.modes(mm.build(desc, mm.MujocoSettings(static_loads=False))).frequencies_hz
    with_g = modes(build(eq, "3dof", geometric=True)).frequencies_hz
    without = modes(build(eq, "3dof", geometric=False)).frequencies_hz
    np.testing.assert_allclose(loaded, with_g, rtol=1e-4)
    np.testing.assert_allclose(plain, without, rtol=1e-4)
    assert abs(without[0] / with_g[0] - 1) > 0.01


def test_balance_at_the_trim_and_cruise_gives_no_motion(
        case: tuple[Equilibrium, mm.MujocoPod, mm.MujocoModes]) -> None:
    """podsim's trim balances moments with first-order lever arms; MuJoCo's exact kinematics
    also shift the force points sideways by z theta (pitch) and -z phi (roll), a moment
    theta W z_bar (~6 N m on the default pod, 2.3e-5 of W x 1 m). MuJoCo's own balance is then
    the trim angle times the geometric share of the stiffness away: <= 2.5 % of the trim
    angle (the roll geometric share is 2.3 %, docs/model-notes.md; measured 2.1 % for the
    asymmetric pod's roll), and < 1 um in heave. From that balance, cruise (a = 0) gives no
    motion in MuJoCo (MODEL.md §10 claim 4)."""
    _, pod, _ = case
    static = mm.static_residual(pod)
    assert max(abs(v) for v in static["residual"].values()) <= 1e-3
    shift = static["shift"]
    desc = pod.description
    for label, trim in (("pitch", desc.pitch), ("roll", desc.roll), ("body_pitch", desc.pitch)):
        if label in shift:
            assert abs(shift[label]) <= 0.025 * abs(trim) + 1e-12, label
    translations = [d.label for d in desc.dofs if d.freedom in ("x", "z")]
    assert max(abs(shift[label]) for label in translations) <= 1e-6  # 1e-3 of a cushion gap
    still = mm.time_response(pod, lambda t: 0.0, 2.0, sample_dt=0.1)
    assert np.max(np.abs(still.q)) <= 1e-12
    assert np.max(np.abs(still.v)) <= 1e-12


def test_constant_acceleration_response_agrees_with_our_matrices(
        case: tuple[Equilibrium, mm.MujocoPod, mm.MujocoModes]) -> None:
    """Issue 5: MuJoCo's response to the constant-acceleration maneuver (0.5 g for 10 s, to
    15 s; MODEL.md §9) within 2 % of the peak of every excited DOF of our M q'' + C q' + K q =
    b a(t) (solved directly with solve_ivp). Measured <= 0.16 %: the maneuver loads turn with
    the pitched body in MuJoCo (a load stiffness a sum m_i x_i that MODEL.md's constant K
    leaves out, see the next test), RK4 at 5e-4 s adds < 1e-6."""
    eq, pod, _ = case
    ours = build(eq, pod.description.view, geometric=True, cushions="quasi-static")
    out = response_agreement(pod, ours, lambda t: 0.5 * G0 if t < 10.0 else 0.0, 15.0,
                             breakpoints=[10.0])
    assert out["max_rel_difference"] <= RESPONSE_TOL
    assert out["quiet_ok"]


def test_constant_acceleration_response_agrees_with_podsim_simulate(
        case: tuple[Equilibrium, mm.MujocoPod, mm.MujocoModes]) -> None:
    """The same maneuver against podsim's own time solver (the exact expm path that
    ``podsim simulate`` and the study use), as ``podsim verify`` reports it. Same 2 % target;
    the solver is exact, so the difference is the one explained in the test above."""
    from podsim.analysis.maneuvers import constant
    from podsim.verify.compare import simulated

    eq, pod, _ = case
    ours = build(eq, pod.description.view, geometric=True, cushions="quasi-static")
    profile = constant(0.5 * G0, 10.0)
    out = response_agreement(pod, ours, lambda t: float(profile.accel(t)), 15.0,
                             breakpoints=[10.0], reference=simulated(profile))
    direct = response_agreement(pod, ours, lambda t: float(profile.accel(t)), 15.0,
                                breakpoints=[10.0])
    assert out["max_rel_difference"] <= RESPONSE_TOL
    assert out["reference"].startswith("podsim simulate")
    # Two integrators of our equations (exact expm, DOP853 at rtol 1e-10) see the same
    # MuJoCo difference to 1e-6 of the peak.
    assert out["max_rel_difference"] == pytest.approx(direct["max_rel_difference"], abs=1e-6)


def test_the_response_difference_is_the_load_turning_with_the_body() -> None:
    """The MuJoCo-ours difference on the asymmetric pod scales with the acceleration (a 10
    times smaller maneuver gives a 10 times smaller relative difference): it is the
    second-order effect of the maneuver loads acting at points that turn with the pitching
    body, not an error in M, C, K or b (those would give the same relative difference at any
    amplitude). Measured ratio 0.100; 0.15 allows for the part that does not scale."""
    eq = equilibrium("asymmetric-pod")
    pod = mm.build(describe(eq, "7dof"))
    ours = build(eq, "7dof", geometric=True, cushions="quasi-static")
    rel = [response_agreement(pod, ours, lambda t, a=a: a * G0 if t < 3.0 else 0.0, 3.0,
                              breakpoints=[3.0])["max_rel_difference"] for a in (0.5, 0.05)]
    assert rel[1] <= 0.15 * rel[0]
    assert rel[0] > 1e-4  # the effect is there to be measured


def test_rk4_step_converges() -> None:
    """Halving MuJoCo's step changes the 3-DOF response by less than 1e-6 of its peak: the
    default 5e-4 s is converged for these 3-5 Hz modes (RK4: error ~ (omega dt)^4)."""
    pod = mm.build(describe(equilibrium("asymmetric-pod"), "3dof"))
    fine = mm.build(describe(equilibrium("asymmetric-pod"), "3dof"),
                    mm.MujocoSettings(timestep=2.5e-4))

    def accel(t: float) -> float:
        return 0.5 * G0 if t < 1.0 else 0.0

    a = mm.time_response(pod, accel, 2.0, sample_dt=0.01)
    b = mm.time_response(fine, accel, 2.0, sample_dt=0.01)
    np.testing.assert_allclose(a.t, b.t, atol=1e-12)
    assert np.max(np.abs(a.q - b.q)) <= 1e-6 * np.max(np.abs(b.q))


def test_direct_response_reference_is_exact_for_a_single_dof() -> None:
    """The stand-in reference (solve_ivp) against the closed form of a step on one mass:
    x(t) = (F/k)(1 - cos w t) for an undamped oscillator from rest, to 1e-9 of F/k."""
    from podsim.models.kinematics import Z_AXIS, Dof, RigidBody, SpringDamper
    from podsim.models.linear import assemble

    body = RigidBody("b", 2.0, np.zeros(3), np.eye(3))
    model = assemble("1dof", [body], [Dof("heave", "b", "z")],
                     [SpringDamper("s", "cushion", "b", np.zeros(3), Z_AXIS, 800.0, 0.0)],
                     [("b", np.zeros(3), Z_AXIS, 3.0)], 0, {})
    times = np.linspace(0.0, 2.0, 201)
    q = direct_response(model, lambda t: 1.0, times, [])[:, 0]
    w = np.sqrt(800.0 / 2.0)
    np.testing.assert_allclose(q, 3.0 / 800.0 * (1 - np.cos(w * times)), rtol=0,
                               atol=1e-9 * 3.0 / 800.0)
