"""Orthogonal reductions of a descriptor realization to irreducible and minimal order.

Matrices in, matrices out: the kernels behind :func:`descriptor.minimal_realization` and
:func:`descriptor.irreducible_realization`.  For ``G(s) = C (sE - A)^{-1} B + D`` with a
regular pencil ``sE - A``:

* :func:`controllable_part` -- the orthogonal controllability staircase of
  ``[B, A - sE]`` (finite eigenvalues) or of ``[B, E - mu A]`` (``mu = 1/s``, infinite
  eigenvalues) and its leading, controllable part;
* :func:`observable_part` -- the same on the dual ``[A - sE; C]``;
* :func:`irreducible_reduction` -- the four of them in turn (Varga 1990): the result is
  finite and infinite controllable and observable, ``rank [A - sE, B] = rank [E, B] = n``
  and ``rank [A - sE; C] = rank [E; C] = n`` for every finite ``s``;
* :func:`remove_nondynamic_modes` -- the residualization of the non-dynamic modes (simple
  infinite eigenvalues) of an irreducible realization, which leaves a minimal one
  (Verghese, Lévy and Kailath 1981);
* :func:`transfer_values` -- ``G`` at a few points by LU solves, for the residual checks.

Every rank decision is a singular-value count against one absolute threshold ``tol`` (the
caller's, from :func:`descriptor.tolerance.rank_tolerance` on the whole problem) and is
recorded as a :class:`RankDecision`: the threshold, the smallest singular value kept and
the largest dropped.  Blocks declared negligible are set to zero, so each reduction is the
exact reduction of a perturbation of the data of norm at most the sum of the largest
dropped singular values.
"""

import math

import numpy as np
import scipy.linalg as sla
from scipy.linalg.blas import drot
from scipy.linalg.lapack import dgeqrf, dormqr

from ..tolerance import svd, svd_values
from .decisions import DROP_MARGIN, FLIP_FACTOR, RankDecision

__all__ = [
    "RankDecision",
    "FLIP_FACTOR",
    "DROP_MARGIN",
    "controllable_part",
    "observable_part",
    "irreducible_reduction",
    "remove_nondynamic_modes",
    "transfer_values",
]


def _decide(s, tol, stage, step, states_removed):
    """Rank of the singular values ``s`` at ``tol`` and its :class:`RankDecision`."""
    s = np.asarray(s, dtype=float)
    r = int(np.count_nonzero(s > tol))
    kept = float(s[r - 1]) if r else float("inf")
    dropped = float(s[r]) if r < s.size else 0.0
    return r, RankDecision(stage, step, float(tol), r, int(s.size), kept, dropped, states_removed)


#: Orders above which the staircase uses Givens rotations (``O(n^3)``) instead of dense
#: SVD / RQ steps (``O(n^4 / m)`` in BLAS-3 operations, faster for small orders).
GIVENS_ABOVE = 60


def _staircase_dense(F, G, B, C, tol, stage, decisions):
    """Dense staircase steps: SVD of the pivot on the rows, RQ of ``G`` on the columns."""
    n = F.shape[0]
    r0, prev, step = 0, None, 0
    while r0 < n:
        M = B[r0:] if prev is None else F[r0:, prev]
        if M.shape[1] == 0:
            break
        U, s, _ = svd(M)
        rho, dec = _decide(s, tol, stage, step, 0)
        decisions.append(dec)
        step += 1
        if rho == 0:
            break
        F[r0:] = U.T @ F[r0:]
        G[r0:, r0:] = U.T @ G[r0:, r0:]
        B[r0:] = U.T @ B[r0:]
        if prev is None:
            B[r0 + rho :] = 0.0
        else:
            F[r0 + rho :, prev] = 0.0
        if r0 + rho < n:
            R, W = sla.rq(G[r0:, r0:], check_finite=False)
            F[:, r0:] = F[:, r0:] @ W.T
            G[:r0, r0:] = G[:r0, r0:] @ W.T
            G[r0:, r0:] = np.triu(R)
            C[:, r0:] = C[:, r0:] @ W.T
        prev = slice(r0, r0 + rho)
        r0 += rho
    return F, G, B, C, r0


def _staircase_identity(F, G, B, C, tol, stage, decisions):
    """Staircase steps for ``G = g I``: each row transformation is applied as a similarity.

    The rows of the pivot are compressed by the ``rho`` Householder reflectors that map its
    leading left singular vectors to the leading coordinates (LAPACK ``dgeqrf`` /
    ``dormqr``), applied on both sides, so ``G = I`` is kept: ``O(n^2 rho)`` flops per step,
    ``O(n^3)`` in all (the standard staircase of SLICOT TB01PD).
    """
    n = F.shape[0]
    r0, prev, step = 0, None, 0
    while r0 < n:
        M = B[r0:] if prev is None else F[r0:, prev]
        if M.shape[1] == 0:
            break
        U, s, _ = svd(M, full_matrices=False)
        rho, dec = _decide(s, tol, stage, step, 0)
        decisions.append(dec)
        step += 1
        if rho == 0:
            break
        N = n - r0
        if rho < N:
            qr, tau, _, info = dgeqrf(U[:, :rho])
            lwork = max(1, 64 * n)
            F[r0:] = dormqr("L", "T", qr, tau, F[r0:], lwork)[0]
            F[:, r0:] = dormqr("R", "N", qr, tau, F[:, r0:], lwork)[0]
            B[r0:] = dormqr("L", "T", qr, tau, B[r0:], max(1, 64 * B.shape[1]))[0]
            if C.shape[0]:
                C[:, r0:] = dormqr("R", "N", qr, tau, C[:, r0:], max(1, 64 * C.shape[0]))[0]
            if prev is None:
                B[r0 + rho :] = 0.0
            else:
                F[r0 + rho :, prev] = 0.0
        prev = slice(r0, r0 + rho)
        r0 += rho
    return F, G, B, C, r0


def _staircase_givens(F, G, B, C, tol, stage, decisions):
    """Staircase steps by rotations that keep ``G`` upper triangular (SLICOT TG01HD style).

    Each step rotates the columns of the pivot block by the right singular vectors of its
    SVD (the input columns for the first step, undone at the end), so that its leading
    ``rho`` columns have full column rank and the others are dropped, then annihilates
    those columns below the pivot rows by rotations of adjacent rows, bottom up; each
    row rotation makes one entry below the diagonal of ``G``, removed at once by a
    rotation of the two adjacent state columns.  ``O(n)`` flops per rotation and about
    ``n * nc`` rotations: ``O(n^2 nc)`` in all.
    """
    n, m = B.shape
    X = np.ascontiguousarray(np.hstack([B, F]))  # pivot blocks: column blocks of [B, F]
    G = np.ascontiguousarray(G)
    Vin = np.eye(m)
    r0, pc, step = 0, slice(0, m), 0
    while r0 < n:
        M = X[r0:, pc]
        if M.shape[1] == 0:
            break
        # the full V (w x w); thin U unless the pivot is wider than tall (then small)
        _, s, Vt = svd(M, full_matrices=M.shape[0] < M.shape[1])
        rho, dec = _decide(s, tol, stage, step, 0)
        decisions.append(dec)
        step += 1
        if rho == 0:
            break
        X[:, pc] = X[:, pc] @ Vt.T
        if pc.start == 0:
            Vin = Vt @ Vin
        else:
            st = slice(pc.start - m, pc.stop - m)
            G[:, st] = G[:, st] @ Vt.T
            C[:, st] = C[:, st] @ Vt.T
        X[r0:, pc.start + rho : pc.stop] = 0.0
        c0 = pc.start
        for j in range(rho):
            col = c0 + j
            for i in range(n - 1, r0 + j, -1):
                b = X[i, col]
                if b == 0.0:
                    continue
                a = X[i - 1, col]
                r = math.hypot(a, b)
                c, sn = a / r, b / r
                # rows are contiguous (C order): BLAS drot in place
                drot(X[i - 1, c0:], X[i, c0:], c, sn, overwrite_x=1, overwrite_y=1)
                X[i, col] = 0.0
                drot(G[i - 1, i - 1 :], G[i, i - 1 :], c, sn, overwrite_x=1, overwrite_y=1)
                g1, g2 = G[i, i - 1], G[i, i]
                if g1 == 0.0:
                    continue
                r2 = math.hypot(g1, g2)
                c2, s2 = g2 / r2, g1 / r2
                crot = np.array([[c2, s2], [-s2, c2]])
                G[: i + 1, i - 1 : i + 1] = G[: i + 1, i - 1 : i + 1] @ crot
                G[i, i - 1] = 0.0
                X[:, m + i - 1 : m + i + 1] = X[:, m + i - 1 : m + i + 1] @ crot
                C[:, i - 1 : i + 1] = C[:, i - 1 : i + 1] @ crot
        pc = slice(m + r0, m + r0 + rho)
        r0 += rho
    B = X[:, :m] @ Vin
    return X[:, m:], G, B, C, r0


def controllable_part(A, E, B, C, tol, *, infinite=False, stage=None):
    """Leading controllable part of the orthogonal staircase of ``[B, A - sE]``.

    Computes orthogonal ``Q``, ``Z`` with

    .. code-block:: text

        Q' [B, F - lambda G] diag(I, Z) = [[B1, F11 - lambda G11, F12 - lambda G12],
                                           [0,  0,                F22 - lambda G22]]

    where ``(F, G) = (A, E)`` and ``lambda = s`` (finite controllability) or, with
    ``infinite=True``, ``(F, G) = (E, A)`` and ``lambda = mu = 1/s`` (controllability at
    infinity).  ``G11`` is upper triangular and the sub-diagonal blocks of ``F11`` in the
    staircase have full row rank, so ``[B1, F11 - lambda G11]`` has full row rank for
    every finite ``lambda``.  Since the trailing block is not reached by the input,
    ``C Z[:, :nc] (s E11 - A11)^{-1} B1 = C (sE - A)^{-1} B``.

    Parameters
    ----------
    A, E : (n, n) ndarray
        A regular pencil ``sE - A``.
    B : (n, m) ndarray
    C : (p, n) ndarray
    tol : float
        Absolute rank threshold of the whole problem.
    infinite : bool, optional
        Separate the part controllable at infinity (default: the finite eigenvalues).
    stage : str, optional
        Name recorded in the decisions.

    Returns
    -------
    A1, E1, B1, C1 : ndarray
        The controllable part (order ``nc``).
    decisions : list of RankDecision
        One per staircase step.

    Notes
    -----
    Generalized controllability staircase of Varga (1990) (SLICOT TG01HD): after one QR
    factorization of ``G``, each step compresses the current block (``B``, then the
    sub-diagonal block of ``F``) by an SVD (the rank decision) and restores the upper
    triangular ``G`` by transformations of the columns.  Three implementations of the
    same step: for ``G = g I`` the compression is applied as a similarity (Householder
    reflectors, ``O(n^2 m)`` per step, ``O(n^3)`` in all, as SLICOT TB01PD); for orders
    above ``GIVENS_ABOVE`` the pivot is annihilated by rotations of adjacent rows, each
    followed by one rotation of two columns that restores the triangular ``G``
    (``O(n)`` flops per rotation, ``O(n^2 nc)`` in all); for small orders one dense SVD and
    one RQ factorization per step (BLAS-3, ``O(n^4 / m)``).

    References
    ----------
    A. Varga, "Computation of irreducible generalized state-space realizations",
    Kybernetika 26 (1990) 89-106.
    """
    if stage is None:
        stage = "infinite controllability" if infinite else "finite controllability"
    F, G = (E, A) if infinite else (A, E)
    n, m = B.shape
    decisions = []
    if n == 0:
        return A[:0, :0], E[:0, :0], B[:0], C[:, :0], decisions
    C = np.array(C, dtype=float)
    if G[0, 0] != 0.0 and np.array_equal(G, G[0, 0] * np.eye(n)):
        # G = g I: a similarity staircase keeps it (Householder reflectors, O(n^3))
        F, B, G = np.array(F, dtype=float), np.array(B, dtype=float), np.array(G, dtype=float)
        kernel = _staircase_identity
    else:
        Q0, R0 = sla.qr(G, check_finite=False)
        F, G, B = Q0.T @ F, np.triu(R0), Q0.T @ B
        kernel = _staircase_dense if n <= GIVENS_ABOVE else _staircase_givens
    F, G, B, C, r0 = kernel(F, G, B, C, tol, stage, decisions)
    nc = r0
    # which states hinge on each decision
    done = 0
    for k, dec in enumerate(decisions):
        hinge = (nc - done) if dec.fragile_kept else (n - nc if dec.fragile_dropped else 0)
        decisions[k] = RankDecision(
            dec.stage,
            dec.step,
            dec.threshold,
            dec.rank,
            dec.size,
            dec.smallest_kept,
            dec.largest_dropped,
            int(hinge),
        )
        done += dec.rank
    F1, G1 = F[:nc, :nc], G[:nc, :nc]
    A1, E1 = (G1, F1) if infinite else (F1, G1)
    return A1, E1, B[:nc], C[:, :nc], decisions


def observable_part(A, E, B, C, tol, *, infinite=False, stage=None):
    """Leading observable part of the staircase of ``[A - sE; C]`` (dual of
    :func:`controllable_part`).

    Parameters
    ----------
    A, E, B, C, tol, infinite
        As in :func:`controllable_part`.
    stage : str, optional
        Name recorded in the decisions (default ``"finite observability"`` or
        ``"infinite observability"``).

    Returns
    -------
    A1, E1, B1, C1 : ndarray
        The observable part.
    decisions : list of RankDecision

    References
    ----------
    A. Varga, Kybernetika 26 (1990) 89-106.
    """
    if stage is None:
        stage = "infinite observability" if infinite else "finite observability"
    At, Et, Ct, Bt, dec = controllable_part(A.T, E.T, C.T, B.T, tol, infinite=infinite, stage=stage)
    return At.T, Et.T, Bt.T, Ct.T, dec


#: The four stages of :func:`irreducible_reduction`, in order.
STAGES = (
    ("finite controllability", False, False),
    ("infinite controllability", False, True),
    ("finite observability", True, False),
    ("infinite observability", True, True),
)


def irreducible_reduction(A, E, B, C, tol, *, check=None):
    """Irreducible (finite and infinite controllable and observable) part of a realization.

    Parameters
    ----------
    A, E, B, C : ndarray
        The realization (regular pencil).
    tol : float
        Absolute rank threshold.
    check : callable, optional
        ``check(stage, A, E, B, C, decisions)`` called after each stage with the stage's
        decisions (the residual checks of the system layer).

    Returns
    -------
    (A, E, B, C) : tuple of ndarray
        The irreducible realization.
    removed : list of (str, int)
        States removed by each stage.
    decisions : list of RankDecision

    References
    ----------
    A. Varga, Kybernetika 26 (1990) 89-106 (the order of the stages and their proof).
    """
    removed, decisions = [], []
    data = (A, E, B, C)
    for stage, dual, infinite in STAGES:
        n0 = data[0].shape[0]
        if infinite and n0:
            # no infinite eigenvalue when E is nonsingular: nothing to remove at infinity
            r, dec = _decide(svd_values(data[1]), tol, stage + " (rank E)", 0, 0)
            if r == n0:
                decisions.append(dec)
                removed.append((stage, 0))
                if check is not None:
                    check(stage, *data, [dec])
                continue
        kernel = observable_part if dual else controllable_part
        *data, dec = kernel(*data, tol, infinite=infinite, stage=stage)
        data = tuple(data)
        decisions += dec
        removed.append((stage, n0 - data[0].shape[0]))
        if check is not None:
            check(stage, *data, dec)
    return data, removed, decisions


def remove_nondynamic_modes(A, E, B, C, D, tol):
    """Residualize the non-dynamic modes (simple infinite eigenvalues) of a realization.

    With the SVD ``E = U diag(S, 0) V^T`` (rank ``r``) and the SVD
    ``U2^T A V2 = P diag(S2, 0) W^T`` of the block on the null spaces of ``E`` (rank
    ``rho``), the states are ``[x1 (r), x2 (rho), x3]`` and the equations of the rows
    ``P1^T U2^T`` read ``0 = A21 x1 + S2 x2 + B2 u``: ``x2`` is eliminated,

    .. math::

        A' = \\begin{bmatrix} A_{11} - A_{12} S_2^{-1} A_{21} & A_{13} \\\\ A_{31} & 0
        \\end{bmatrix}, \\quad
        B' = \\begin{bmatrix} B_1 - A_{12} S_2^{-1} B_2 \\\\ B_3 \\end{bmatrix}, \\quad
        C' = [C_1 - C_2 S_2^{-1} A_{21}, C_3], \\quad
        D' = D - C_2 S_2^{-1} B_2,

    ``E' = diag(S, 0)``: the same transfer matrix with ``rho`` fewer states and no
    non-dynamic mode left (the block of ``A'`` on the null spaces of ``E'`` is zero).  The
    elimination is a Schur complement by a diagonal block of singular values, so it
    preserves controllability and observability at finite and infinite eigenvalues: an
    irreducible realization becomes a minimal one (Verghese, Lévy and Kailath 1981).

    Parameters
    ----------
    A, E, B, C, D : ndarray
    tol : float
        Absolute rank threshold.

    Returns
    -------
    (A, E, B, C, D) : tuple of ndarray
    decisions : list of RankDecision
        The decision on ``rank E`` and the one on ``rank U2^T A V2``.
    condition : float
        ``||A||_2 / sigma_min(S2)``, the growth factor of the elimination (1 when nothing
        was eliminated).

    References
    ----------
    G. C. Verghese, B. C. Lévy and T. Kailath, IEEE Trans. Automat. Control 26 (1981)
    811-831.  A. Varga, *Descriptor System Techniques and Software Tools*, 2017, Sec. 10.3
    (DescriptorSystems.jl ``gminreal``).
    """
    n = A.shape[0]
    if n == 0:
        return (A, E, B, C, D), [], 1.0
    U, s, Vt = svd(E)
    r, dec_e = _decide(s, tol, "rank E (non-dynamic modes)", 0, 0)
    decisions = [dec_e]
    if r == n:
        return (A, E, B, C, D), decisions, 1.0
    V = Vt.T
    At, Bt, Ct = U.T @ A @ V, U.T @ B, C @ V
    P, s2, Wt = svd(At[r:, r:])
    rho, dec_a = _decide(s2, tol, "non-dynamic modes", 1, 0)
    decisions.append(
        RankDecision(
            dec_a.stage,
            dec_a.step,
            dec_a.threshold,
            dec_a.rank,
            dec_a.size,
            dec_a.smallest_kept,
            dec_a.largest_dropped,
            int(rho if dec_a.fragile_kept else (n - r - rho if dec_a.fragile_dropped else 0)),
        )
    )
    if rho == 0:
        return (A, E, B, C, D), decisions, 1.0
    # rows [U1, U2 P], columns [V1, V2 W]
    At[r:] = P.T @ At[r:]
    Bt[r:] = P.T @ Bt[r:]
    At[:, r:] = At[:, r:] @ Wt.T
    Ct[:, r:] = Ct[:, r:] @ Wt.T
    i1, i2 = slice(0, r), slice(r, r + rho)
    S2 = s2[:rho]
    X_A = At[i2, i1] / S2[:, None]  # S2^{-1} A21
    X_B = Bt[i2] / S2[:, None]  # S2^{-1} B2
    keep = np.r_[np.arange(r), np.arange(r + rho, n)]
    A_new = At[np.ix_(keep, keep)].copy()
    A_new[:r, :r] -= At[i1, i2] @ X_A
    A_new[r:, r:] = 0.0  # the rows i3 of the block are zero by the rank decision
    B_new = Bt[keep].copy()
    B_new[:r] -= At[i1, i2] @ X_B
    C_new = Ct[:, keep].copy()
    C_new[:, :r] -= Ct[:, i2] @ X_A
    D_new = D - Ct[:, i2] @ X_B
    E_new = np.zeros((n - rho, n - rho))
    E_new[np.arange(r), np.arange(r)] = s[:r]
    condition = float(np.linalg.norm(A, 2) / S2[-1])
    return (A_new, E_new, B_new, C_new, D_new), decisions, condition


def transfer_values(A, E, B, C, D, points):
    """``G(s_k)``, ``X_k = (s_k E - A)^{-1} B`` and ``Y_k = C (s_k E - A)^{-1}`` norms.

    Returns ``(values, xnorms, ynorms)``: ``values`` of shape ``(len(points), p, m)``,
    and the Frobenius norms of ``X_k`` and ``Y_k`` (for first-order error bounds).  LU
    factorizations with partial pivoting; a point where ``s E - A`` is exactly singular
    gives ``inf``.
    """
    n = A.shape[0]
    p, m = D.shape
    k = len(points)
    values = np.empty((k, p, m), dtype=complex)
    xn, yn = np.zeros(k), np.zeros(k)
    for i, z in enumerate(points):
        if n == 0:
            values[i] = D
            continue
        M = z * E - A
        try:
            lu = sla.lu_factor(M, check_finite=False)
            X = sla.lu_solve(lu, B.astype(complex), check_finite=False)
            Y = sla.lu_solve(lu, C.T.astype(complex), trans=1, check_finite=False).T
        except (np.linalg.LinAlgError, ValueError):
            values[i] = np.inf
            xn[i] = yn[i] = np.inf
            continue
        values[i] = C @ X + D
        xn[i] = np.linalg.norm(X)
        yn[i] = np.linalg.norm(Y)
    return values, xn, yn
