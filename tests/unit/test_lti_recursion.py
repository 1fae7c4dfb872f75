"""The pieces of the decoupled exact path (podsim.analysis.lti) against plain loops: the
windowed first-order and coupled recursions, the real layout of complex block states and its
output map, and the batch's peaks taken from the extremes.

Tolerances: the windowed recursion sums the same terms as the loop in another grouping, so
they differ by round-off only: a stable recursion adds ~eps of its size per step and the
grouping keeps the chain to ~(WINDOW + log2 K) steps, so 1e-13 of the largest |z| holds with
a margin of ~10 (measured ~1e-15). The real output product and the complex one differ in
summation order only: 1e-13 of the output's scale.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla

from podsim.analysis import lti
from podsim.analysis import maneuvers as mv
from podsim.analysis.batch import _peaks


def loop(step: np.ndarray, w: np.ndarray, z0: np.ndarray) -> np.ndarray:
    """z[k + 1] = P z[k] + w[k], one step at a time; w (R, K, p); P (p,) or (p, p)."""
    r, k, p = w.shape
    out = np.empty((r, k + 1, p), dtype=complex)
    out[:, 0] = z0
    for i in range(k):
        prev = out[:, i] * step if step.ndim == 1 else out[:, i] @ step.T
        out[:, i + 1] = prev + w[:, i]
    return out


def as_complex(real: np.ndarray, complex_states: bool) -> np.ndarray:
    """The real layout (R, K + 1, width) back to the complex states."""
    return real[..., 0::2] + 1j * real[..., 1::2] if complex_states else real.astype(complex)


@pytest.mark.parametrize("k", [1, 7, lti.WINDOW, lti.WINDOW + 1, 1000])
@pytest.mark.parametrize("kind", ["real", "complex"])
def test_windowed_first_order_recursion_is_the_loop(k: int, kind: str) -> None:
    rng = np.random.default_rng(3)
    p, r, h = 5, 3, 1e-3
    lam = -rng.uniform(0.1, 3e3, p)  # slow to very fast decays
    if kind == "complex":
        lam = lam + 1j * rng.uniform(1.0, 6e3, p)
    w = rng.standard_normal((r, k, p)) * (1 + (1j if kind == "complex" else 0))
    z0 = rng.standard_normal(p) + (1j * rng.standard_normal(p) if kind == "complex" else 0)
    ref = loop(np.exp(lam * h), w, z0)
    buf = lti._windowed(w)
    lti._diagonal(lam, h, buf, z0)
    out = np.empty((r, k + 1, 2 * p if kind == "complex" else p))
    lti._store(buf, k, z0, out)
    got = as_complex(out, kind == "complex")
    assert np.abs(got - ref).max() <= 1e-13 * np.abs(ref).max()


@pytest.mark.parametrize("k", [5, 3 * lti.WINDOW + 2, 700])
def test_windowed_coupled_recursion_is_the_loop(k: int) -> None:
    """A Jordan block at 0 (a rigid mode: x = x0 + v0 t) and a damped pair, coupled."""
    t = np.array([[0.0, 1.0, 0.3], [0.0, 0.0, 0.2], [0.0, 0.0, -40.0 + 300j]])
    rng = np.random.default_rng(5)
    r, h = 2, 2e-3
    w = rng.standard_normal((r, k, 3)) + 1j * rng.standard_normal((r, k, 3))
    z0 = np.array([0.1, -0.2j, 0.3])
    ref = loop(sla.expm(t * h), w, z0)
    buf = lti._windowed(w)
    lti._coupled(t, h, buf, z0)
    out = np.empty((r, k + 1, 6))
    lti._store(buf, k, z0, out)
    assert np.abs(as_complex(out, True) - ref).max() <= 1e-13 * np.abs(ref).max()


def test_the_real_output_product_is_the_real_part_of_the_complex_one() -> None:
    """A damped 3-mass chain (complex pairs) and a rigid pair (a coupled block): the one real
    product of :meth:`Propagator.outputs` against sum_k Re(weight c X_k z_k) block by block."""
    k_s, c_s = 4e4, 30.0
    m = np.diag([2.0, 1.0, 1.5])
    stiff = k_s * np.array([[1.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 1.0]])
    a = np.block([[np.zeros((3, 3)), np.eye(3)],
                  [-np.linalg.solve(m, stiff), -np.linalg.solve(m, stiff * c_s / k_s)]])
    b = np.concatenate([np.zeros(3), np.linalg.solve(m, [1.0, 0.0, -0.5])])
    prop = lti.Propagator.of(a, b)
    # two damped pairs, each run once (2 x 2 reals), and the rigid pair as one coupled
    # block of two complex states (4 reals)
    assert prop.method == "modal+blocks" and prop.width == 8
    times = np.linspace(0.0, 0.4, 401)
    inputs = lti.sample([mv.scurve(1.0, 0.2, jerk=40.0)], times)
    z = prop.solve(0.001, inputs)
    c = np.random.default_rng(1).standard_normal((4, 6))
    got = prop.outputs(z, prop.output_map(c))[0]
    cr = c[:, prop.states] * prop.scale
    ref = np.zeros((times.size, 4))
    col = 0
    for blk in prop.blocks:
        zk = as_complex(z[0, :, col:col + blk.width], blk.complex)
        ref += (zk @ (blk.weight * (cr @ blk.X)).T).real
        col += blk.width
    assert np.abs(got - ref).max() <= 1e-13 * np.abs(ref).max()
    other = prop.outputs(z, prop.output_map(c), time_major=False)
    np.testing.assert_allclose(other[:, 0].T, got, rtol=0, atol=1e-13 * np.abs(ref).max())
    # and they are the states: c x with x from the states' own map
    x = prop.states_of(z)[0]
    np.testing.assert_allclose(got, x @ c.T, rtol=0, atol=1e-12 * np.abs(ref).max())


def test_peaks_from_the_extremes_are_argmax_of_the_magnitude() -> None:
    """Ties between +max and -min go to the earlier step, as argmax of |y| does."""
    y = np.array([[[0.0, 2.0, -1.0, -2.0]], [[0.0, -3.0, 3.0, 1.0]], [[0.0, 0.0, 0.0, 0.0]],
                  [[1.0, -0.5, 0.5, -4.0]]])  # (O, R, K + 1)
    rng = np.random.default_rng(2)
    y = np.concatenate([y, rng.standard_normal((6, 1, 4))])
    size, at = _peaks(y)
    np.testing.assert_array_equal(size, np.abs(y).max(axis=2).T)
    np.testing.assert_array_equal(at, np.argmax(np.abs(y), axis=2).T)
