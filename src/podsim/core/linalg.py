"""Linear algebra of vibration models: modes, their comparison and the first-order form.

Pure functions of the matrices of ``M q'' + C q' + K q = b a(t)`` (SI floats, no model
objects), so that podsim's modal analysis and time response and the independent verification
engines (which must not build anything with :mod:`podsim.models`) solve the same numerical
problems the same way:

- :func:`undamped_modes`: the generalised eigenproblem ``K phi = omega^2 M phi``, frequencies
  ascending, the one rigid-mode test (:func:`rigid`: ``omega^2 <= RIGID_TOL * max |omega^2|``,
  those ``omega^2`` set to exactly 0) and the one shape convention (largest component +1);
- :func:`mac` / :func:`mac_table`: the mass-weighted modal assurance criterion
  ``|phi^H W psi|^2 / ((phi^H W phi)(psi^H W psi))`` (the components mix metres and radians;
  weighting by M makes it unit-free), real or complex shapes;
- :func:`pair_modes`: one-to-one pairing of two sets of shapes by the assignment that maximises
  the total MAC (Hungarian, :func:`scipy.optimize.linear_sum_assignment`), so that close modes
  cannot be swapped by a small frequency error;
- :func:`state_matrix`, :func:`state_input`: the first-order form ``x' = A x + B a(t)``,
  ``x = [q, q']``, ``A = [[0, I], [-M^-1 K, -M^-1 C]]``, ``B = [0; M^-1 b]``, and
  :func:`damped_modes`, the eigenvalues of A.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

#: A mode is rigid when ``omega^2 <= RIGID_TOL * max |omega^2|``. Round-off leaves a rigid
#: mode at ~1e-17 of the largest ``omega^2`` (the 7-DOF presets' surge: 1e-19, 1e-17), and the
#: softest elastic mode of the presets is ~6e-3 of it (4-DOF), so 1e-9 is far from both.
RIGID_TOL = 1e-9
#: Shape components below this (after the largest is scaled to 1) are round-off in freedoms
#: the mode does not move, and are set to 0.
SHAPE_ROUNDOFF = 1e-12


@dataclass(frozen=True)
class UndampedModes:
    """Solution of ``K phi = omega^2 M phi``: ``omega2`` [rad^2/s^2] ascending (rigid ones
    exactly 0), ``shapes`` as columns (largest component +1), ``rigid`` flags."""

    omega2: np.ndarray
    shapes: np.ndarray
    rigid: np.ndarray

    @property
    def frequencies_hz(self) -> np.ndarray:
        """``sqrt(max(omega^2, 0)) / 2 pi`` [Hz] (0 for rigid modes)."""
        return np.sqrt(np.clip(self.omega2, 0.0, None)) / (2 * math.pi)


def rigid(omega2: np.ndarray) -> np.ndarray:
    """Which modes are rigid: ``|omega^2| <= RIGID_TOL * max |omega^2|`` (see :data:`RIGID_TOL`).

    Parameters
    ----------
    omega2 : squared circular frequencies [rad^2/s^2].

    Returns
    -------
    numpy.ndarray
        Boolean flags, one per mode.
    """
    w2 = np.asarray(omega2, dtype=float)
    top = max(float(np.max(np.abs(w2))), 1e-300) if w2.size else 1e-300
    return np.asarray(np.abs(w2) <= RIGID_TOL * top)


def unit_max(shapes: np.ndarray) -> np.ndarray:
    """Each column divided by its component of largest magnitude (which becomes +1), then
    components below :data:`SHAPE_ROUNDOFF` set to 0.

    Parameters
    ----------
    shapes : real shapes as columns (n x p).

    Returns
    -------
    numpy.ndarray
        A new array of the normalised shapes.
    """
    out = np.array(shapes, dtype=float)
    for j in range(out.shape[1]):
        out[:, j] = out[:, j] / out[int(np.argmax(np.abs(out[:, j]))), j]
    out[np.abs(out) < SHAPE_ROUNDOFF] = 0.0
    return out


def undamped_modes(m: np.ndarray, k: np.ndarray, *, symmetric: bool = True) -> UndampedModes:
    """Undamped modes ``K phi = omega^2 M phi`` of a mass and a stiffness matrix.

    Parameters
    ----------
    m : mass matrix (n x n) [kg, kg m^2], symmetric positive definite.
    k : stiffness matrix (n x n) [N/m, N m/rad, ...].
    symmetric : True: K is symmetric and scipy's symmetric solver ``eigh`` is used. False:
        K is symmetric only to a small error (a finite-difference Jacobian), so the general
        solver ``eig`` is used and the real parts kept (the imaginary parts are of the order
        of that error).

    Returns
    -------
    UndampedModes
        ``omega^2`` ascending with the rigid ones (:func:`rigid`) set to 0, the shapes
        normalised by :func:`unit_max`, the rigid flags.
    """
    if symmetric:
        w2, vecs = sla.eigh(k, m)
    else:
        w2c, vecc = sla.eig(k, m)
        order = np.argsort(np.real(w2c))
        w2, vecs = np.real(w2c)[order], np.real(vecc)[:, order]
    flags = rigid(w2)
    w2 = np.where(flags, 0.0, w2)
    return UndampedModes(w2, unit_max(vecs), flags)


def mac_table(a: np.ndarray, b: np.ndarray, weight: np.ndarray) -> np.ndarray:
    """Weighted modal assurance criterion of every column of ``a`` with every column of ``b``.

    ``MAC_ij = |a_i^H W b_j|^2 / (Re(a_i^H W a_i) Re(b_j^H W b_j))``, 0 where a shape has no
    weighted norm.

    Parameters
    ----------
    a, b : shapes as columns (n x p, n x r), real or complex.
    weight : W (n x n), symmetric positive definite (the mass matrix).

    Returns
    -------
    numpy.ndarray
        The p x r table, each entry in [0, 1].
    """
    a2 = np.asarray(a).reshape(len(weight), -1)
    b2 = np.asarray(b).reshape(len(weight), -1)
    cross = np.abs(np.conj(a2).T @ weight @ b2) ** 2
    na = np.real(np.einsum("ip,ij,jp->p", np.conj(a2), weight, a2))
    nb = np.real(np.einsum("ip,ij,jp->p", np.conj(b2), weight, b2))
    den = np.outer(na, nb)
    return np.asarray(np.divide(cross, den, out=np.zeros_like(den), where=den > 0))


def mac(phi: np.ndarray, psi: np.ndarray, weight: np.ndarray) -> float:
    """Weighted modal assurance criterion of two shapes (:func:`mac_table` of one pair).

    Parameters
    ----------
    phi, psi : shapes (n), real or complex.
    weight : W (n x n), the mass matrix.

    Returns
    -------
    float
        1 for proportional shapes, 0 for W-orthogonal ones.
    """
    return float(mac_table(phi, psi, weight)[0, 0])


def pair_modes(ours: np.ndarray, other: np.ndarray, weight: np.ndarray, *,
               scale: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Pair each of our shapes with one of the other set's, maximising the total MAC.

    Parameters
    ----------
    ours : our shapes as columns (n x p).
    other : the other set (n x r), real or complex.
    weight : W (n x n), the mass matrix.
    scale : optional weight per column of ``other`` (r) multiplying its MACs in the
        assignment (the mechanical participation of a state-space mode); the returned MACs
        are the scaled ones.

    Returns
    -------
    order : numpy.ndarray
        For each of our shapes the column of ``other`` paired with it (-1 when ``other`` has
        fewer columns and this one is left over).
    macs : numpy.ndarray
        The MAC of each pair (0 for one left over).
    """
    table = mac_table(ours, other, weight)
    if scale is not None:
        table = table * np.asarray(scale, dtype=float)[None, :]
    from scipy.optimize import linear_sum_assignment  # scipy.optimize: ~0.3 s to import

    rows, cols = linear_sum_assignment(-table)
    order = np.full(table.shape[0], -1, dtype=int)
    order[rows] = cols
    macs = np.zeros(table.shape[0])
    macs[rows] = table[rows, cols]
    return order, macs


def state_matrix(m: np.ndarray, c: np.ndarray, k: np.ndarray) -> np.ndarray:
    """``A = [[0, I], [-M^-1 K, -M^-1 C]]`` of ``x' = A x + B a``, ``x = [q, q']``.

    Parameters
    ----------
    m, c, k : mass, damping and stiffness matrices (n x n).

    Returns
    -------
    numpy.ndarray
        A (2n x 2n); ``M^-1`` is applied by solving with M, never by inverting it.
    """
    n = len(m)
    return np.block([[np.zeros((n, n)), np.eye(n)],
                     [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])


def state_input(m: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``B = [0; M^-1 b]`` of ``x' = A x + B a`` for the load vector ``b`` (n).

    Parameters
    ----------
    m : mass matrix (n x n).
    b : generalised force per unit input (n).

    Returns
    -------
    numpy.ndarray
        B (2n).
    """
    return np.concatenate([np.zeros(len(m)), np.linalg.solve(m, b)])


def damped_modes(m: np.ndarray, c: np.ndarray, k: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues of :func:`state_matrix` and the displacement parts of their eigenvectors.

    A lightly damped mode is a conjugate pair ``lambda = -zeta omega +- i omega sqrt(1 -
    zeta^2)``; only the member with ``Im(lambda) > 0`` is kept, with every real eigenvalue
    (rigid and overdamped modes), where "real" is ``|Im| <= 1e-9 max |lambda|``.

    Parameters
    ----------
    m, c, k : mass, damping and stiffness matrices (n x n).

    Returns
    -------
    lam : numpy.ndarray
        The kept eigenvalues [1/s] (complex).
    shapes : numpy.ndarray
        Their eigenvectors' first n components (n x len(lam), complex).
    """
    n = len(m)
    lam, vec = sla.eig(state_matrix(m, c, k))
    scale = max(float(np.max(np.abs(lam))), 1e-300)
    keep = (lam.imag > 1e-9 * scale) | (np.abs(lam.imag) <= 1e-9 * scale)
    return lam[keep], vec[:n, keep]


def state_modes(a: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eigenvalues of a state matrix whose first 2n states are [q, q'], the displacement parts
    of their eigenvectors and the participation of every state in each.

    The participation of state i in mode k is ``|w_ik v_ik| / sum_i |w_ik v_ik|`` (left and
    right eigenvectors w, v; unit-free, Perez-Arriaga, Verghese & Schweppe 1982); the
    mechanical participation is its sum over the first 2n states. Eigenvalues are kept as in
    :func:`damped_modes` (one per conjugate pair, every real one).

    Parameters
    ----------
    a : the state matrix (N x N), N >= 2n.
    n : number of DOFs.

    Returns
    -------
    lam : numpy.ndarray
        The kept eigenvalues [1/s].
    shapes : numpy.ndarray
        Their eigenvectors' first n components (n x len(lam), complex).
    participation : numpy.ndarray
        (N x len(lam)): each column sums to 1; ``participation[:2 * n].sum(axis=0)`` is the
        mechanical participation.
    """
    lam, left, right = sla.eig(a, left=True, right=True)
    scale = max(float(np.max(np.abs(lam))), 1e-300)
    keep = (lam.imag > 1e-9 * scale) | (np.abs(lam.imag) <= 1e-9 * scale)
    part = np.abs(np.conj(left) * right)
    total = part.sum(axis=0)
    part = np.divide(part, total, out=np.full_like(part, 1.0 / len(a)), where=total > 0)
    lam_k = lam[keep]
    real = np.abs(lam_k.imag) <= 1e-9 * scale
    lam_k = np.where(real, lam_k.real + 0j, lam_k)
    return lam_k, right[:n, keep], part[:, keep]
