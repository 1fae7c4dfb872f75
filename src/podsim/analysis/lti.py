"""Exact first-order-hold propagation of x' = A x + B a(t) on a uniform grid, with no Python
per time step, for one input or many at once.

The exact solution over a step of length h on which a(t) = a0 + s tau is a straight line is
x(t + h) = Phi x(t) + G0 a0 + G1 s, with Phi = e^{A h} and G0, G1 the Van Loan blocks
(:mod:`podsim.analysis.timeresponse`). Run step by step this is a Python loop of matrix-vector
products. Here the same recursion is decoupled and evaluated in closed sums:

1. **Reachable states.** States that neither x0 nor B reaches through the non-zero pattern of
   A stay exactly 0 (a symmetric pod's roll under a longitudinal maneuver); they are left out,
   so they come out as exact zeros, as the step-by-step recursion gives them.
2. **Balancing** (:func:`scipy.linalg.matrix_balance`, powers of 2, so exact) evens the scales
   of metres, radians and pascals.
3. **Spectral decoupling.** A = sum_k X_k T_k Y_k^H over spectral blocks: a 1 x 1 block for
   every simple eigenvalue whose condition number kappa = |x| |y| / |y^H x| is at most
   :data:`KAPPA_MAX`, and a small coupled block (an invariant subspace from an ordered Schur
   form, left and right) for each cluster of ill-conditioned eigenvalues: the rigid modes'
   Jordan blocks (lambda = 0 double: x = x0 + v0 t) and near-repeated eigenvalues. Each block
   carries z_k = Y_k^H x: z' = T_k z + (Y_k^H B) a, exactly the modal form of the original
   system, and x = sum_k X_k z_k. A conjugate pair is run once and counted twice (2 Re).
   The decomposition is checked (A and the identity rebuilt to 1e-10); when the check fails,
   the whole reachable system is one coupled block, which is still exact, only slower.
4. **Blocked recursion.** For a block, z[k+1] = P z[k] + w[k] with P = e^{T h} and
   w[k] = G0 a0[k] + G1 s[k]. The K steps are cut into windows of :data:`WINDOW` steps, laid
   out so that step i of every window (of every mode and run) is one contiguous slab: the
   zero-start response inside all windows is then :data:`WINDOW` vector steps of the plain
   recursion; the window ends are joined by a doubling scan with P^(L 2^j); then each window
   adds P^(i+1) times the state entering it. That is the same sum z[k] = P^k z0 +
   sum_j P^(k-1-j) w[j] as the step-by-step recursion, grouped differently, with ~3 complex
   multiply-adds per step and mode. Round-off: a stable recursion (|P| <= 1) adds ~eps of
   its own size per step and never amplifies it, so the window's part is within ~L eps, the
   scan's within ~log2(K / L) eps, each power is one exponential (a few eps): ~(L + log K)
   kappa eps of the response (kappa the eigenvector condition), ~1e-13 here, not the K eps a
   recursion over all K steps would allow.
5. **Knots inside a step** (a jump or a slope change off the grid): the step's forced term is
   the exact sum over its straight pieces, sum_i e^{T (h - tau_i1)} (G0(l_i) a_i + G1(l_i) s_i),
   so the grid stays uniform and the result is exact for every piecewise-linear input.

The block states are held in one real array (R, K + 1, S) (:attr:`Propagator.width`
columns S): a real group's modes, and each complex state as its (real, imaginary) pair, which
is the memory of the complex array. An output y = Re(M z) is then one real matrix product over
all blocks, runs and times at once (:meth:`Propagator.outputs`; the pair (Re m, -Im m) of each
complex column m), with half the flops of the complex product and no real part to copy out;
and it comes out time-major, (R, K + 1, O), as a trace is labelled.

Everything is linear in the input, with no constant added: a negated input gives exactly the
negated states (IEEE arithmetic is symmetric under negation).
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from podsim.analysis.maneuvers import Profile

#: Largest eigenvalue condition number (after balancing) run as its own first-order mode; the
#: modal round-off is ~kappa eps, so 1e4 keeps it below 1e-11 of the response.
KAPPA_MAX = 1e4
#: Steps per window of the blocked recursion (the plain recursion runs inside the windows, all
#: windows at once, so the round-off stays ~WINDOW eps; see the module docstring).
WINDOW = 32
#: A coupled block's drive below this many eps of |y| |b| is round-off (2e-12 relative: the
#: error of a left vector is ~eps ||A|| / separation, ~300 eps for the presets' rigid modes).
DRIVE_ROUNDOFF = 1e4
#: The decomposition must rebuild A and the identity to this share of their norms.
REBUILD_TOL = 1e-10
#: Propagators kept for reuse (keyed on the bytes of A, B, the start support and the
#: decomposition's settings).
CACHE_SIZE = 16

_CACHE: OrderedDict[bytes, Propagator] = OrderedDict()
_LOCK = threading.Lock()


@dataclass(frozen=True)
class Block:
    """One spectral block: z' = T z + beta a, x += weight * X z (balanced coordinates).

    ``T`` is None for a group of uncoupled first-order modes with eigenvalues ``lam``;
    otherwise the coupled block matrix (p x p, complex). ``X`` (N_r x p), ``Y`` (N_r x p) with
    Y^H X = I; ``weight`` 2 for a block that stands for itself and its conjugate, else 1.
    """

    lam: np.ndarray
    X: np.ndarray
    Y: np.ndarray
    T: np.ndarray | None
    weight: float

    @property
    def size(self) -> int:
        return int(self.X.shape[1])

    @property
    def complex(self) -> bool:
        """Whether the block's states are complex (two real rows each in the layout)."""
        return self.T is not None or np.iscomplexobj(self.lam)

    @property
    def width(self) -> int:
        """Real rows of the block's states in the layout (see the module docstring)."""
        return 2 * self.size if self.complex else self.size


@dataclass(frozen=True)
class Propagator:
    """The decoupled form of x' = A x + B a (see the module docstring).

    ``states``: the reachable states (the others stay 0); ``scale``: the balancing, x_r =
    scale * x_b; ``beta`` per block: Y^H B_b; ``method``: "modal" (every block first-order),
    "modal+blocks" (with coupled blocks) or "matrix" (one coupled block: the check failed).
    """

    size: int
    states: np.ndarray
    scale: np.ndarray
    blocks: tuple[Block, ...]
    betas: tuple[np.ndarray, ...]
    method: str

    @classmethod
    def of(cls, a: np.ndarray, b: np.ndarray, start: np.ndarray | None = None) -> Propagator:
        """Decouple ``a``, ``b`` for runs from states with the support of ``start``.

        Parameters
        ----------
        a : numpy.ndarray
            The state matrix A (N x N).
        b : numpy.ndarray
            The input vector B (N).
        start : numpy.ndarray, optional
            An initial state (N), or a boolean mask of the states that may start non-zero;
            default all zero.

        Returns
        -------
        Propagator
            The same (shared, read-only) object for the same ``a``, ``b`` and start support
            as one of the last :data:`CACHE_SIZE` calls: the decomposition is the cost of a
            single run, and repeated runs of one model need it once.
        """
        a = np.ascontiguousarray(a, dtype=float)
        b = np.ascontiguousarray(b, dtype=float)
        seed = b != 0.0
        if start is not None:
            seed = seed | (np.asarray(start) != 0)
        # The settings the decomposition reads are part of the key.
        settings = repr((a.shape, KAPPA_MAX, DRIVE_ROUNDOFF, REBUILD_TOL)).encode()
        key = b"|".join([settings, a.tobytes(), b.tobytes(), seed.tobytes()])
        with _LOCK:
            found = _CACHE.get(key)
            if found is not None:
                _CACHE.move_to_end(key)
                return found
        made = cls._decoupled(a, b, seed)
        with _LOCK:
            _CACHE[key] = made
            while len(_CACHE) > CACHE_SIZE:
                _CACHE.popitem(last=False)
        return made

    @classmethod
    def _decoupled(cls, a: np.ndarray, b: np.ndarray, seed: np.ndarray) -> Propagator:
        size = a.shape[0]
        states = _reachable(a, seed)
        if states.size == 0:
            return cls(size, states, np.ones(0), (), (), "modal")
        ar = a[np.ix_(states, states)]
        br = b[states]
        ab, (scale, _) = sla.matrix_balance(ar, permute=False, separate=True)
        bb = br / scale
        blocks, method = _decouple(ab)
        betas = tuple(_drive(blk, bb) for blk in blocks)
        # Shared from the cache: nothing may change it in place.
        for arr in [states, scale, *betas, *(x for blk in blocks
                                             for x in (blk.lam, blk.X, blk.Y, blk.T)
                                             if x is not None)]:
            arr.flags.writeable = False
        return cls(size, states, np.asarray(scale, dtype=float), blocks, betas, method)

    @property
    def width(self) -> int:
        """Real rows S of the block states (see the module docstring)."""
        return sum(blk.width for blk in self.blocks)

    def solve(self, h: float, inputs: Inputs, x0: np.ndarray | None = None) -> np.ndarray:
        """The block states at every grid time for every input, in the real layout.

        Parameters
        ----------
        h : float
            The uniform step [s].
        inputs : Inputs
            R inputs on K steps (:func:`sample`).
        x0 : numpy.ndarray, optional
            Initial state (N) shared by every run; default zero.

        Returns
        -------
        numpy.ndarray
            (R, K + 1, S), S = :attr:`width`: per block its real states, or its complex
            states as (real, imaginary) pairs.
        """
        r, k = inputs.start.shape
        out = np.empty((r, k + 1, self.width))
        windows = _windowed_inputs(inputs)
        col = 0
        start = x0 is not None and bool(np.any(x0 != 0.0))
        for blk, beta in zip(self.blocks, self.betas, strict=True):
            z0 = None
            if start and x0 is not None:
                z0 = np.conj(blk.Y).T @ (x0[self.states] / self.scale)
            buf = _forced(blk, beta, h, inputs, windows)
            if blk.T is None:
                _diagonal(blk.lam, h, buf, z0)
            else:
                _coupled(blk.T, h, buf, z0)
            _store(buf, k, z0, out[:, :, col:col + blk.width])
            col += blk.width
        return out

    def run(self, h: float, inputs: Inputs, x0: np.ndarray | None = None) -> list[np.ndarray]:
        """:meth:`solve` as a one-element list (block states of runs on one decomposition add
        up element by element before one map back, as :mod:`podsim.analysis.track` does).

        Parameters
        ----------
        h : float
            The uniform step [s].
        inputs : Inputs
            R inputs on K steps (:func:`sample`).
        x0 : numpy.ndarray, optional
            Initial state (N) shared by every run; default zero.

        Returns
        -------
        list of numpy.ndarray
            ``[solve(h, inputs, x0)]``.
        """
        return [self.solve(h, inputs, x0)]

    def states_of(self, zs: np.ndarray | list[np.ndarray]) -> np.ndarray:
        """The states x (R, K + 1, N) from the block states of :meth:`solve` or :meth:`run`.

        Parameters
        ----------
        zs : numpy.ndarray or list of numpy.ndarray
            From :meth:`solve`, or the list from :meth:`run`.

        Returns
        -------
        numpy.ndarray
        """
        z = _one(zs)
        c = np.zeros((self.states.size, self.size))
        c[np.arange(self.states.size), self.states] = 1.0
        reached = self.outputs(z, self.output_map(c))  # (R, K + 1, N_r)
        if self.states.size == self.size:
            return reached
        out = np.zeros((reached.shape[0], reached.shape[1], self.size))
        out[:, :, self.states] = reached
        return out

    def output_map(self, c: np.ndarray) -> np.ndarray:
        """The real map (O x S) from the block states to outputs y = c x (c: O x N), the
        blocks' weights folded in: per complex state the pair (Re m, -Im m) of its column m
        of M_k = weight c X_k, since Re(m z) = Re m Re z - Im m Im z.

        Parameters
        ----------
        c : numpy.ndarray
            Output matrix (O x N) of the original states.

        Returns
        -------
        numpy.ndarray
        """
        cr = c[:, self.states] * self.scale[None, :]
        parts = []
        for blk in self.blocks:
            m = blk.weight * (cr @ blk.X)
            parts.append(np.stack([m.real, -m.imag], axis=-1).reshape(m.shape[0], -1)
                         if blk.complex else m.real)
        return np.ascontiguousarray(np.hstack(parts)) if parts \
            else np.zeros((c.shape[0], 0))

    def outputs(self, zs: np.ndarray | list[np.ndarray], m: np.ndarray,
                time_major: bool = True) -> np.ndarray:
        """y = m z for every run and time: one real matrix product over all blocks.

        Parameters
        ----------
        zs : numpy.ndarray or list of numpy.ndarray
            From :meth:`solve` (or :meth:`run`), (R, K + 1, S).
        m : numpy.ndarray
            From :meth:`output_map` (O x S).
        time_major : bool
            (R, K + 1, O), as a trace is labelled; else (O, R, K + 1), each output's trace
            contiguous (for reductions over time). The same product either way (BLAS reads
            the transposed operand as it is).

        Returns
        -------
        numpy.ndarray
        """
        z = _one(zs)
        r, k, s = z.shape
        if s == 0:
            raise ValueError("no reachable state: every output is zero")
        flat = z.reshape(r * k, s)
        if time_major:
            return (flat @ m.T).reshape(r, k, m.shape[0])
        return (m @ flat.T).reshape(m.shape[0], r, k)


def _one(zs: np.ndarray | list[np.ndarray]) -> np.ndarray:
    if isinstance(zs, np.ndarray):
        return zs
    if len(zs) != 1:
        raise ValueError("expected the one array of block states from Propagator.run")
    return zs[0]


def _drive(blk: Block, b: np.ndarray) -> np.ndarray:
    """beta = Y^H b; for a coupled block, a component within round-off of zero is zero.

    A coupled block holds eigenvalues near 0 (the rigid modes): it integrates its drive, so a
    round-off drive would grow into a drift (like t^2). A rigid mode that the maneuver does
    not push (the drive force balances the inertial loads) has beta = 0 up to the round-off
    of Y (~eps ||A|| / separation, in any direction) times b; below :data:`DRIVE_ROUNDOFF`
    x eps x |y| |b| it is set to 0.
    """
    beta = np.conj(blk.Y).T @ b
    if blk.T is None:
        return beta
    bound = DRIVE_ROUNDOFF * np.finfo(float).eps * np.linalg.norm(blk.Y, axis=0) \
        * np.linalg.norm(b)
    return np.where(np.abs(beta) <= bound, 0.0, beta)


def _reachable(a: np.ndarray, seed: np.ndarray) -> np.ndarray:
    """Indices of the states reached from ``seed`` through the non-zero pattern of ``a``
    (x_j is driven by x_i when a[j, i] != 0)."""
    pattern = a != 0.0
    reach = np.asarray(seed, dtype=bool).copy()
    while True:
        grown = reach | pattern[:, reach].any(axis=1)
        if np.array_equal(grown, reach):
            return np.flatnonzero(reach)
        reach = grown


def _decouple(a: np.ndarray) -> tuple[tuple[Block, ...], str]:
    """Spectral blocks of the balanced ``a`` (see the module docstring), or one coupled block
    when the decomposition does not rebuild ``a``."""
    n = a.shape[0]
    lam, left, right = sla.eig(a, left=True, right=True)
    dots = np.sum(np.conj(left) * right, axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        kappa = np.linalg.norm(left, axis=0) * np.linalg.norm(right, axis=0) / np.abs(dots)
    bad = ~(kappa <= KAPPA_MAX)
    clusters = _clusters(lam, bad)
    try:
        blocks = _blocks(a, lam, left, right, dots, clusters)
    except (np.linalg.LinAlgError, ValueError):
        blocks = None
    if blocks is not None and _rebuilds(a, blocks):
        coupled = any(b.T is not None for b in blocks)
        return blocks, "modal+blocks" if coupled else "modal"
    eye = np.eye(n, dtype=complex)
    return (Block(lam, eye, eye, a.astype(complex), 1.0),), "matrix"


def _clusters(lam: np.ndarray, bad: np.ndarray) -> list[np.ndarray]:
    """Groups of eigenvalues run as one coupled block: each ill-conditioned eigenvalue with
    its nearest neighbour, merged where they share members. (A real matrix's eigenvalues
    come in exact conjugates, so the clusters do too: a cluster is its own mirror image, run
    in full with the real part taken, or has a mirror cluster, and one of the two runs, counted
    twice; :func:`_blocks` checks it.)"""
    n = lam.size
    parent = list(range(n))

    def find(i: int) -> int:
        while parent[i] != i:
            i = parent[i]
        return i

    def union(i: int, j: int) -> None:
        parent[find(i)] = find(j)

    for worst in np.flatnonzero(bad).tolist():
        dist = np.abs(lam - lam[worst])
        dist[worst] = np.inf
        if n > 1:
            union(worst, int(np.argmin(dist)))
    roots: dict[int, list[int]] = {}
    for member in range(n):
        roots.setdefault(find(member), []).append(member)
    return [np.array(v) for v in roots.values() if len(v) > 1]


def _conjugate(lam: np.ndarray) -> np.ndarray:
    """For each eigenvalue the index of its exact conjugate (LAPACK returns real matrices'
    pairs exactly conjugate), or -1."""
    out = np.full(lam.size, -1)
    for i, value in enumerate(lam):
        hit = np.flatnonzero(lam == np.conj(value))
        if hit.size:
            out[i] = int(hit[0])
    return out


def _blocks(a: np.ndarray, lam: np.ndarray, left: np.ndarray, right: np.ndarray,
            dots: np.ndarray, clusters: list[np.ndarray]) -> tuple[Block, ...]:
    in_cluster = np.zeros(lam.size, dtype=bool)
    for c in clusters:
        in_cluster[c] = True
    conj = _conjugate(lam)
    single = np.flatnonzero(~in_cluster)
    real = single[lam[single].imag == 0.0]
    upper = single[(lam[single].imag > 0.0) & (conj[single] >= 0)]
    lone = single[(lam[single].imag < 0.0) & ~np.isin(conj[single], upper)]
    blocks = []
    y = left / np.conj(dots)[None, :]  # y^H x = 1
    if real.size:
        blocks.append(Block(lam[real].real.copy(), right[:, real].real.copy(),
                            y[:, real].real.copy(), None, 1.0))
    if upper.size:
        blocks.append(Block(lam[upper], right[:, upper], y[:, upper], None, 2.0))
    if lone.size:  # a complex eigenvalue without its conjugate (a complex A): run in full
        blocks.append(Block(lam[lone], right[:, lone], y[:, lone], None, 1.0))
    done: set[int] = set()
    for idx, c in enumerate(clusters):
        if idx in done:
            continue
        members = set(c.tolist())
        mirror = {int(conj[i]) for i in c}
        twin = next((j for j, d in enumerate(clusters) if j != idx and
                     set(d.tolist()) == mirror), None)
        blocks.append(_cluster_block(a, lam[c], np.delete(lam, c),
                                     2.0 if twin is not None else 1.0))
        done.add(idx)
        if twin is not None:
            done.add(twin)
        if twin is None and mirror - members and -1 not in mirror:
            raise ValueError("a cluster's conjugates are split between clusters")
    return tuple(blocks)


def _cluster_block(a: np.ndarray, values: np.ndarray, others: np.ndarray,
                   weight: float) -> Block:
    """The invariant subspaces (right and left) of the eigenvalues ``values`` of ``a`` from
    ordered complex Schur forms, and the block matrix T = Y^H A X with Y^H X = I. A Schur
    eigenvalue belongs to the block when it is nearer its centre than half the distance to
    the nearest other eigenvalue (``others``)."""
    p = values.size
    centre = values.mean()
    gap = float(np.abs(others - centre).min()) if others.size else np.inf
    radius = 0.5 * gap if np.isfinite(gap) else np.inf
    if not float(np.abs(values - centre).max()) < radius:
        raise ValueError("the cluster is not separated from the other eigenvalues")

    def chosen(x: complex) -> bool:
        return bool(abs(x - centre) <= radius)

    def chosen_conj(x: complex) -> bool:
        return bool(abs(np.conj(x) - centre) <= radius)

    zr, kr = _sorted_schur(a, chosen)
    zl, kl = _sorted_schur(np.conj(a.T), chosen_conj)
    if kr != p or kl != p:
        raise ValueError("the cluster's eigenvalues are not separated")
    x, yl = zr[:, :p], zl[:, :p]
    y = yl @ np.linalg.inv(np.conj(yl.T) @ x).conj().T  # so that y^H x = I
    t = np.conj(y.T) @ a @ x
    return Block(values, x, y, t, weight)


def _sorted_schur(a: np.ndarray, chosen: Callable[[complex], bool]) -> tuple[np.ndarray, int]:
    """Unitary Z of the complex Schur form of ``a`` with the ``chosen`` eigenvalues first, and
    their count. The Hessenberg reduction is done first, in real arithmetic when ``a`` is real:
    LAPACK's complex Schur of the full 94-state matrix of a pod with mounted pads took 1.6 s
    (its own reduction), against 25 ms from the Hessenberg form; same subspace to 1e-15."""
    h, q = sla.hessenberg(a, calc_q=True)
    _, z, k = sla.schur(h.astype(complex), output="complex", sort=chosen)
    return q @ z, int(k)


def _rebuilds(a: np.ndarray, blocks: tuple[Block, ...]) -> bool:
    n = a.shape[0]
    rebuilt = np.zeros((n, n), dtype=complex)
    eye = np.zeros((n, n), dtype=complex)
    for blk in blocks:
        t = np.diag(blk.lam) if blk.T is None else blk.T
        x, yh = blk.X, np.conj(blk.Y).T
        part_a = x @ t @ yh
        part_i = x @ yh
        if blk.weight == 2.0:
            part_a = part_a + np.conj(part_a)
            part_i = part_i + np.conj(part_i)
        rebuilt += part_a
        eye += part_i
    scale = max(float(np.linalg.norm(a)), 1e-300)
    return bool(np.linalg.norm(rebuilt - a) <= REBUILD_TOL * scale
                and np.linalg.norm(eye - np.eye(n)) <= REBUILD_TOL * n
                and np.abs(rebuilt.imag).max(initial=0.0) <= REBUILD_TOL * scale)


@dataclass(frozen=True)
class Inputs:
    """R piecewise-linear inputs on a uniform grid of K steps.

    ``start[r, k]`` = a(t_k+), ``slope[r, k]`` = (a(t_{k+1}-) - a(t_k+)) / h on every step
    without a knot inside; the steps with knots inside are listed piece by piece: ``run``,
    ``step``, ``rest`` (time from the piece's end to the step's end), ``length``, ``value``
    (a at the piece's start) and ``rate`` (its slope).
    """

    start: np.ndarray
    slope: np.ndarray
    run: np.ndarray
    step: np.ndarray
    rest: np.ndarray
    length: np.ndarray
    value: np.ndarray
    rate: np.ndarray


def sample(profiles: list[Profile], times: np.ndarray) -> Inputs:
    """The inputs of ``profiles`` on the uniform grid ``times`` (see :class:`Inputs`).

    Parameters
    ----------
    profiles : list of Profile
    times : numpy.ndarray
        The grid (K + 1 times, uniform).

    Returns
    -------
    Inputs
    """
    k = times.size - 1
    h = (times[-1] - times[0]) / k
    start = np.empty((len(profiles), k))
    slope = np.empty((len(profiles), k))
    cols: list[list[float]] = [[], [], [], [], [], [], []]
    for r, p in enumerate(profiles):
        a0 = p.accel(times[:-1], side="right")
        a1 = p.accel(times[1:], side="left")
        start[r] = a0
        slope[r] = (a1 - a0) / h
        knots = p.breakpoints()
        knots = knots[(knots > times[0]) & (knots < times[-1])]
        if not knots.size:
            continue
        at = np.searchsorted(times, knots, side="right") - 1
        inside = knots > times[at]  # a knot on a grid time needs no piece
        for s in np.unique(at[inside]):
            edges = np.concatenate([[times[s]], knots[inside & (at == s)], [times[s + 1]]])
            lo, hi = edges[:-1], edges[1:]
            v0 = p.accel(lo, side="right")
            v1 = p.accel(hi, side="left")
            length = hi - lo
            for col, vals in zip(cols, (np.full(lo.size, r), np.full(lo.size, s),
                                        times[s + 1] - hi, length, v0,
                                        np.divide(v1 - v0, length, out=np.zeros_like(v0),
                                                  where=length > 0)), strict=False):
                col.extend(vals.tolist())
    return Inputs(start, slope, np.asarray(cols[0], dtype=int), np.asarray(cols[1], dtype=int),
                  *(np.asarray(c, dtype=float) for c in cols[2:6]))


def _phi(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """phi1(z) = (e^z - 1) / z and phi2(z) = (e^z - 1 - z) / z^2, accurate for every z
    (their Taylor series where |z| < 1/2, whose cancellation-free terms converge fast: 18
    terms leave < 1e-22; the closed forms elsewhere, off by a few eps at most)."""
    small = np.abs(z) < 0.5
    zs = np.where(small, z, 0.0)
    p1 = np.zeros_like(zs)
    p2 = np.zeros_like(zs)
    fact = [float(np.prod(np.arange(1, k + 1))) for k in range(22)]
    for k in range(18, -1, -1):
        p1 = p1 * zs + 1.0 / fact[k + 1]
        p2 = p2 * zs + 1.0 / fact[k + 2]
    zb = np.where(small, 1.0, z)
    e = np.exp(zb)
    return np.where(small, p1, (e - 1.0) / zb), np.where(small, p2, (e - 1.0 - zb) / zb**2)


def _hold(t: np.ndarray | None, lam: np.ndarray, beta: np.ndarray,
          lengths: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """P = e^{T l}, g0 = int_0^l e^{T (l - u)} beta du, g1 = int_0^l e^{T (l - u)} beta u du for
    every length l: closed forms per first-order mode when ``t`` is None, else Van Loan's
    expm of [[T, I, 0], [0, 0, I], [0, 0, 0]] l (beta applied after, so that a large beta does
    not enter the exponential's scaling).

    Returns arrays (L, p) or (L, p, p) for P, and (L, p) for g0 and g1.
    """
    ls = np.asarray(lengths, dtype=float)
    if t is None:
        z = lam[None, :] * ls[:, None]
        p1, p2 = _phi(z)
        return np.exp(z), beta * ls[:, None] * p1, beta * ls[:, None] ** 2 * p2
    p = t.shape[0]
    z = np.zeros((ls.size, 3 * p, 3 * p), dtype=complex)
    eye = np.eye(p)
    z[:, :p, :p] = t[None] * ls[:, None, None]
    z[:, :p, p:2 * p] = eye[None] * ls[:, None, None]
    z[:, p:2 * p, 2 * p:] = eye[None] * ls[:, None, None]
    e = sla.expm(z)
    return e[:, :p, :p], e[:, :p, p:2 * p] @ beta, e[:, :p, 2 * p:] @ beta


def _windows(k: int) -> int:
    """Windows of :data:`WINDOW` steps that cover k steps."""
    return -(-k // WINDOW)


def _windowed(x: np.ndarray) -> np.ndarray:
    """x (R, K, ...) into windows (R, L, nb, ...): step i of window b at [:, i, b], zero past
    K."""
    r, k = x.shape[:2]
    nb, length = _windows(k), WINDOW
    buf = np.zeros((r, length, nb, *x.shape[2:]), dtype=x.dtype)
    view = np.swapaxes(buf, 1, 2)  # (R, nb, L, ...)
    full = k // length
    view[:, :full] = x[:, :full * length].reshape(r, full, length, *x.shape[2:])
    if k > full * length:
        view[:, full, :k - full * length] = x[:, full * length:]
    return buf


def _windowed_inputs(inputs: Inputs) -> np.ndarray:
    """(a0, s) of every step in windows, (R, L, nb, 2)."""
    return _windowed(np.stack([inputs.start, inputs.slope], axis=-1))


def _forced(blk: Block, beta: np.ndarray, h: float, inputs: Inputs,
            windows: np.ndarray) -> np.ndarray:
    """w[k] = G0 a0[k] + G1 s[k] per step, exact on the steps with knots inside, in windows
    (R, L, nb, p) (:func:`_windowed`): one product of the (a0, s) pairs with (G0, G1), in
    real arithmetic (the (re, im) pairs of a complex w are its memory)."""
    _, g0, g1 = _hold(blk.T, blk.lam, beta, np.array([h]))
    r, length, nb, _ = windows.shape
    p = blk.size
    gains = np.stack([g0[0], g1[0]])  # (2, p)
    if blk.complex:
        real = np.stack([gains.real, gains.imag], axis=-1).reshape(2, 2 * p)
        w = (windows.reshape(-1, 2) @ real).view(complex).reshape(r, length, nb, p)
    else:
        w = (windows.reshape(-1, 2) @ gains.real).reshape(r, length, nb, p)
    if inputs.run.size:
        _, pg0, pg1 = _hold(blk.T, blk.lam, beta, inputs.length)
        decay, _, _ = _hold(blk.T, blk.lam, beta, inputs.rest)
        piece = pg0 * inputs.value[:, None] + pg1 * inputs.rate[:, None]  # (n, p)
        piece = piece * decay if blk.T is None else np.einsum("nij,nj->ni", decay, piece)
        at = (inputs.run, inputs.step % length, inputs.step // length)
        w[at] = 0.0
        np.add.at(w, at, piece)
    return w


def _diagonal(lam: np.ndarray, h: float, buf: np.ndarray, z0: np.ndarray | None) -> None:
    """z[:, k + 1] = e^{lam h} z[:, k] + w[:, k] for first-order modes, in place on the
    windows ``buf`` (R, L, nb, p) of w (:func:`_forced`).

    The start enters as part of the first step's drive (z[1] = P z0 + w[0]), so the windows
    all start from rest. Each of the L vector steps reads and writes contiguous slabs (every
    window of every run and mode at once)."""
    nb, length = buf.shape[2], buf.shape[1]
    step = np.exp(lam * h)
    if z0 is not None:
        buf[:, 0, 0] += step * z0
    tmp = np.empty_like(buf[:, 0])
    for i in range(1, length):
        np.multiply(buf[:, i - 1], step, out=tmp)
        buf[:, i] += tmp
    # The state leaving each window, s_b = P^L s_{b-1} + (window b's end), by doubling.
    ends = buf[:, -1].copy()  # (R, nb, p)
    d = 1
    while d < nb:
        ends[:, d:] = ends[:, d:] + np.exp(lam * (h * length * d)) * ends[:, :-d]
        d *= 2
    grow = np.exp(lam[None, :] * (h * (np.arange(length) + 1))[:, None])  # P^(i+1), (L, p)
    for i in range(length):
        np.multiply(ends[:, :-1], grow[i], out=tmp[:, 1:])
        buf[:, i, 1:] += tmp[:, 1:]


def _coupled(t: np.ndarray, h: float, buf: np.ndarray, z0: np.ndarray | None) -> None:
    """z[:, k + 1] = e^{T h} z[:, k] + w[:, k] for one coupled block, in place on the windows
    ``buf`` (R, L, nb, p) of w.

    As :func:`_diagonal`, with the powers P^j of P = expm(T h) by products (j <= L: a few eps
    each; the doubling scan's P^(L 2^j) by squaring P^L)."""
    nb, length, p = buf.shape[2], buf.shape[1], buf.shape[3]
    powers = np.empty((length + 1, p, p), dtype=complex)  # P^j, j = 0..L
    powers[0] = np.eye(p)
    powers[1] = sla.expm(t * h)
    for j in range(2, length + 1):
        powers[j] = powers[j - 1] @ powers[1]
    if z0 is not None:
        buf[:, 0, 0] += powers[1] @ z0
    for i in range(1, length):
        buf[:, i] += buf[:, i - 1] @ powers[1].T
    ends = buf[:, -1].copy()  # (R, nb, p)
    jump = powers[length]
    d = 1
    while d < nb:
        ends[:, d:] = ends[:, d:] + ends[:, :-d] @ jump.T
        jump = jump @ jump
        d *= 2
    for i in range(length):
        buf[:, i, 1:] += ends[:, :-1] @ powers[i + 1].T


def _store(buf: np.ndarray, k: int, z0: np.ndarray | None, out: np.ndarray) -> None:
    """Windows (R, L, nb, p) of block states into ``out`` (R, K + 1, p or 2p), a view: the
    start at time 0, then every step; a complex state as its (real, imaginary) pair."""
    r, length = buf.shape[:2]
    flat = buf.view(float) if np.iscomplexobj(buf) else buf  # (R, L, nb, width)
    first = np.zeros(buf.shape[-1], dtype=buf.dtype) if z0 is None else z0
    out[:, 0] = np.atleast_1d(first).view(float) if np.iscomplexobj(buf) else first
    view = np.swapaxes(flat, 1, 2)  # (R, nb, L, width)
    full = k // length
    if full:
        out[:, 1:1 + full * length].reshape(r, full, length, out.shape[-1])[...] = view[:, :full]
    if k > full * length:
        out[:, 1 + full * length:] = view[:, full, :k - full * length]
