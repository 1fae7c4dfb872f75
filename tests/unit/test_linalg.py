"""podsim.core.linalg against closed forms: chain frequencies, the rigid-mode test, MAC,
Hungarian pairing and the first-order form of a damped single DOF."""

from __future__ import annotations

import math

import numpy as np
import pytest

from podsim.core.linalg import (
    RIGID_TOL,
    damped_modes,
    mac,
    mac_table,
    pair_modes,
    rigid,
    state_input,
    state_matrix,
    undamped_modes,
)

# The eigen-solvers and 2x2 solves are backward stable: every result below is exact to a few
# units of round-off (~1e-16 relative); 1e-12 leaves room for the conditioning of the
# 2-DOF problems (stiffness ratio 2) and still fails for any wrong formula.
TOL = 1e-12


def chain(m1: float, m2: float, k1: float, k2: float) -> tuple[np.ndarray, np.ndarray]:
    """Ground -k1- m1 -k2- m2 (k1 = 0: free-free)."""
    return np.diag([m1, m2]), np.array([[k1 + k2, -k2], [-k2, k2]])


@pytest.mark.parametrize("symmetric", [True, False])
def test_two_mass_chain_frequencies_and_shapes(symmetric: bool) -> None:
    """Equal masses m, equal springs k: omega^2 = (3 -+ sqrt 5)/2 k/m, shapes (1, phi) with
    phi = (1 + sqrt 5)/2 and (1, 1 - phi) scaled so the largest component is +1."""
    m, k = 3.0, 1.2e5
    sol = undamped_modes(*chain(m, m, k, k), symmetric=symmetric)
    expected = np.array([(3 - math.sqrt(5)) / 2, (3 + math.sqrt(5)) / 2]) * k / m
    np.testing.assert_allclose(sol.omega2, expected, rtol=TOL)
    np.testing.assert_allclose(sol.frequencies_hz, np.sqrt(expected) / (2 * math.pi), rtol=TOL)
    golden = (1 + math.sqrt(5)) / 2
    np.testing.assert_allclose(sol.shapes[:, 0], [1 / golden, 1.0], rtol=TOL)
    np.testing.assert_allclose(sol.shapes[:, 1], [1.0, 1 - golden], rtol=TOL)
    assert not sol.rigid.any()


def test_free_free_chain_has_one_rigid_mode() -> None:
    """No ground spring: one rigid translation (both masses equal, omega^2 set to exactly 0)
    and the elastic mode omega^2 = k (1/m1 + 1/m2) with the masses moving against each other
    in the ratio -m1/m2."""
    m1, m2, k = 2.0, 5.0, 8e4
    sol = undamped_modes(*chain(m1, m2, 0.0, k))
    assert sol.rigid.tolist() == [True, False]
    assert sol.omega2[0] == 0.0 and sol.frequencies_hz[0] == 0.0
    np.testing.assert_allclose(sol.shapes[:, 0], [1.0, 1.0], rtol=TOL)
    assert sol.omega2[1] == pytest.approx(k * (1 / m1 + 1 / m2), rel=TOL)
    np.testing.assert_allclose(sol.shapes[:, 1], [1.0, -m1 / m2], rtol=TOL)


def test_rigid_test_is_relative_to_the_largest_mode() -> None:
    """The threshold is RIGID_TOL of the largest |omega^2|, on either side of zero."""
    w2 = np.array([-0.5 * RIGID_TOL, 0.5 * RIGID_TOL, 2 * RIGID_TOL, 1.0])
    assert rigid(w2).tolist() == [True, True, False, False]
    assert rigid(1e6 * w2).tolist() == [True, True, False, False]  # scale-free


def test_mac_of_identical_scaled_and_orthogonal_shapes() -> None:
    weight = np.diag([2.0, 1.0, 4.0])
    phi = np.array([1.0, -0.3, 0.5])
    assert mac(phi, phi, weight) == pytest.approx(1.0, abs=TOL)
    assert mac(phi, -7.5 * phi, weight) == pytest.approx(1.0, abs=TOL)
    assert mac(phi, (2 - 1j) * phi, weight) == pytest.approx(1.0, abs=TOL)  # complex scale
    # psi W-orthogonal to phi: phi^T W psi = 2 - 0.3 * 0 + 4 * 0.5 * (-1) = 0.
    psi = np.array([1.0, 0.0, -1.0])
    assert mac(phi, psi, weight) == pytest.approx(0.0, abs=TOL)
    # Orthogonal in the plain sense is not orthogonal with the weight: the weight matters.
    plain = np.array([0.0, 0.5, 0.3])  # phi . plain = 0
    assert mac(phi, plain, np.eye(3)) == pytest.approx(0.0, abs=TOL)
    assert mac(phi, plain, weight) > 0.01
    assert mac(phi, np.zeros(3), weight) == 0.0  # no norm: 0, not NaN


def test_pairing_undoes_a_shuffle() -> None:
    """Shuffled, sign-flipped and slightly perturbed shapes of a 5-DOF chain are paired back
    to their own modes with MAC ~1; the nearest-frequency or column-order guess would not."""
    rng = np.random.default_rng(7)
    n = 5
    m = np.diag(rng.uniform(1.0, 3.0, n))
    k = np.diag(np.full(n, 2.0)) - np.diag(np.ones(n - 1), 1) - np.diag(np.ones(n - 1), -1)
    shapes = undamped_modes(m, 1e4 * k).shapes
    perm = rng.permutation(n)
    other = shapes[:, perm] * rng.choice([-1.0, 1.0], n) + 1e-6 * rng.standard_normal((n, n))
    order, macs = pair_modes(shapes, other, m)
    np.testing.assert_array_equal(perm[order], np.arange(n))
    assert np.all(macs > 1 - 1e-9)
    # Fewer columns than shapes: the left-over shape gets -1 and MAC 0.
    order, macs = pair_modes(shapes, other[:, :3], m)
    assert sorted(order[order >= 0].tolist()) == [0, 1, 2] and (order == -1).sum() == 2
    assert np.all(macs[order == -1] == 0.0)
    assert mac_table(shapes, other, m).shape == (n, n)


def test_state_matrix_of_a_damped_single_dof() -> None:
    """m x'' + c x' + k x = f: eigenvalues -zeta omega +- i omega sqrt(1 - zeta^2) with
    omega = sqrt(k/m), zeta = c / (2 sqrt(k m)); B = [0, f/m]."""
    m, k, zeta = 4.0, 9e4, 0.07
    omega = math.sqrt(k / m)
    c = 2 * zeta * math.sqrt(k * m)
    a = state_matrix(np.array([[m]]), np.array([[c]]), np.array([[k]]))
    np.testing.assert_allclose(a, [[0.0, 1.0], [-k / m, -c / m]], rtol=TOL)
    lam = np.sort_complex(np.linalg.eigvals(a))
    expected = -zeta * omega + np.array([-1j, 1j]) * omega * math.sqrt(1 - zeta**2)
    np.testing.assert_allclose(lam, expected, rtol=TOL)
    np.testing.assert_allclose(state_input(np.array([[m]]), np.array([3.0])), [0.0, 3.0 / m],
                               rtol=TOL)
    # damped_modes keeps one of the pair (Im > 0) and its displacement part.
    kept, shapes = damped_modes(np.array([[m]]), np.array([[c]]), np.array([[k]]))
    assert kept.size == 1 and kept[0] == pytest.approx(expected[1], rel=TOL)
    assert shapes.shape == (1, 1)


def test_damped_modes_keep_both_real_roots_of_an_overdamped_dof() -> None:
    """zeta = 2: two real eigenvalues -omega (zeta -+ sqrt(zeta^2 - 1)), both kept."""
    m, k, zeta = 1.0, 100.0, 2.0
    c = 2 * zeta * math.sqrt(k * m)
    kept, _ = damped_modes(np.array([[m]]), np.array([[c]]), np.array([[k]]))
    roots = -10.0 * (zeta + np.array([-1.0, 1.0]) * math.sqrt(zeta**2 - 1))
    np.testing.assert_allclose(np.sort(kept.real), np.sort(roots), rtol=TOL)
