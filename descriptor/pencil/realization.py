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
* :func:`state_space_reduction` -- for ``E = g I``, the controllable and observable part
  by SLICOT TB01PD, accepted only when its staircase forms certify the decisions that the
  threshold ``tol`` makes (else None: the caller runs the staircases above);
* :func:`transfer_values` -- ``G`` at a few points by LU solves, for the residual checks.

Every rank decision is a singular-value count against one absolute threshold ``tol`` (the
caller's, from :func:`descriptor.tolerance.rank_tolerance` on the whole problem) and is
recorded as a :class:`RankDecision`: the threshold, the smallest singular value kept and
the largest dropped.  Blocks declared negligible are set to zero, so each reduction is the
exact reduction of a perturbation of the data of norm at most the sum of the largest
dropped singular values.
"""

import numpy as np
import scipy.linalg as sla
from scipy.linalg.blas import dgemm
from scipy.linalg.lapack import dgeqrf, dgesvd, dgetrf, dgetrs, zgetrf, zgetrs

from ..exceptions import SlycotError
from ..tolerance import svd, svd_values
from ._slicot import tb01pd
from .decisions import DROP_MARGIN, FLIP_FACTOR, RankDecision

__all__ = [
    "RankDecision",
    "FLIP_FACTOR",
    "DROP_MARGIN",
    "controllable_part",
    "observable_part",
    "irreducible_reduction",
    "MODE_KINDS",
    "remove_nondynamic_modes",
    "state_space_reduction",
    "transfer_values",
]


def _scalar_multiple_of_identity(G):
    """``g`` if ``G = g I`` exactly with ``g != 0``, else None."""
    n = G.shape[0]
    g = G[0, 0] if n else 0.0
    if g != 0.0 and np.count_nonzero(G) == n and np.all(np.diagonal(G) == g):
        return float(g)
    return None


def _singular_values(M):
    """Singular values of ``M`` (exactly ``|g|`` for ``M = g I``, else an SVD)."""
    g = _scalar_multiple_of_identity(M)
    return np.full(M.shape[0], abs(g)) if g is not None else svd_values(M)


def _decide(s, tol, stage, step, states_removed):
    """Rank of the singular values ``s`` at ``tol`` and its :class:`RankDecision`."""
    s = np.asarray(s, dtype=float)
    r = int(np.count_nonzero(s > tol))
    kept = float(s[r - 1]) if r else float("inf")
    dropped = float(s[r]) if r < s.size else 0.0
    return r, RankDecision(stage, step, float(tol), r, int(s.size), kept, dropped, states_removed)


def _pivot_svd(M):
    """Singular values and right singular vectors (full ``Vt``) of a pivot block ``M``.

    A tall pivot is first reduced by a Householder QR, ``M = Q R``, and the SVD is taken of
    the small ``R`` (same singular values and right vectors): ``O(N w^2)`` for an
    ``N x w`` pivot.  Returns ``(qr, tau, k, Ur, s, Vt)`` with the LAPACK ``dgeqrf``
    factors (``k = min(N, w)`` reflectors) and the left singular vectors ``Ur`` of ``R``.
    """
    qr, tau, _, _ = dgeqrf(M)
    k = min(M.shape)
    R = qr[:k].copy()
    for i in range(1, k):
        R[i, :i] = 0.0
    Ur, s, Vt, info = dgesvd(R, compute_uv=1, full_matrices=1)
    if info != 0 or not np.isfinite(s).all():  # pragma: no cover - LAPACK failure
        Ur, s, Vt = svd(R, full_matrices=True)
    return qr, tau, k, Ur, s, Vt


def _compact_wy(qr, tau, k):
    """``V`` and ``T`` with ``H_1 ... H_k = I - V T V'`` (LAPACK ``dlarft``, forward)."""
    V = qr[:, :k].copy()
    for i in range(k):
        V[:i, i] = 0.0
        V[i, i] = 1.0
    VtV = V.T @ V
    T = np.zeros((k, k))
    for i in range(k):
        T[i, i] = tau[i]
        if i:
            T[:i, i] = -tau[i] * (T[:i, :i] @ VtV[:i, i])
    return V, T


def _staircase_identity(F, G, B, C, tol, stage, decisions):
    """Staircase steps for ``G = g I``: each row transformation is applied as a similarity.

    Each step factors the pivot ``M = Q R`` (Householder, LAPACK ``dgeqrf``) and takes the
    SVD ``R = U_r S V_r'`` of the small triangular factor (the rank decision); the
    transformation ``Q diag(U_r, I)`` is applied on both sides, so ``G = g I`` is kept.
    The data are held in one Fortran-ordered array ``[[F, B], [C, 0]]``: the reflectors
    (compact WY form ``I - V T V'``) act on its columns by one in-place BLAS ``dgemm``
    (``F`` and ``C`` together) and on the rows of the trailing block (the rows of ``F``
    and ``B`` below the staircase are zero to the left of the pivot) by two matrix
    products; ``O(n N w)`` flops per step and ``O(n^3)`` in all (the staircase of SLICOT
    TB01PD in BLAS-3 operations).
    """
    n, m = B.shape
    p = C.shape[0]
    X = np.zeros((n + p, n + m), order="F")
    X[:n, :n], X[:n, n:], X[n:, :n] = F, B, C
    r0, prev, step = 0, None, 0
    while r0 < n:
        piv = slice(n, n + m) if prev is None else prev
        M = X[r0:n, piv]
        if M.shape[1] == 0:
            break
        qr, tau, k, Ur, s, _ = _pivot_svd(M)
        rho, dec = _decide(s, tol, stage, step, 0)
        decisions.append(dec)
        step += 1
        if rho == 0:
            break
        if rho < n - r0:
            V, T = _compact_wy(qr, tau, k)
            rows = slice(r0, r0 + k)
            # rows r0: of F are zero left of the pivot, those of B after the first step
            cs = slice(0, n + m) if prev is None else slice(piv.start, n)
            # rows: (I - V T' V') then U_r'; columns: (I - V T V') then U_r
            Xr = X[r0:n, cs]
            Xr -= V @ (T.T @ (V.T @ Xr))
            Xc = X[:, r0:n]
            out = dgemm(-1.0, Xc @ V, T @ V.T, 1.0, Xc, overwrite_c=1)
            if not np.shares_memory(out, X):  # pragma: no cover - a copying BLAS wrapper
                Xc[...] = out
            X[rows, cs] = Ur.T @ X[rows, cs]
            X[:, rows] = X[:, rows] @ Ur
            X[r0 + rho : n, piv] = 0.0
        prev = slice(r0, r0 + rho)
        r0 += rho
    return X[:n, :n], G, X[:n, n:], X[n:, :n], r0


#: Rows of the windows of :func:`_staircase_windows`: each window compresses the pivot
#: over this many rows (at least twice the pivot rank) by one Householder QR and restores
#: the triangular ``G`` on its diagonal block by one RQ.
WINDOW = 32


def _staircase_windows(F, G, B, C, tol, stage, decisions, window=None):
    """Staircase steps that keep the trailing ``G`` upper triangular, in BLAS-3 windows.

    Each step rotates the columns of the pivot block by the right singular vectors of its
    SVD (the input columns for the first step, undone at the end), so that its leading
    ``rho`` columns have full column rank and the others are dropped.  Those ``rho``
    columns are then annihilated below the pivot rows bottom up, a window of ``h``
    adjacent rows at a time: a Householder QR of the pivot rows of the window maps them to
    its top ``rho`` rows, which fills the ``h x h`` diagonal block of ``G``; an RQ
    factorization of that block restores it to triangular form by a transformation of the
    ``h`` state columns.  The next window overlaps the top ``rho`` rows of this one.
    Both transformations are applied by matrix products: ``O(n N h)`` flops per step and
    ``O(n^2 nc h / rho)`` in all, with ``N / (h - rho)`` windows per step (SLICOT TG01HD
    does the same with Givens rotations, ``h = 2``).
    """
    n, m = B.shape
    h0 = WINDOW if window is None else int(window)
    X = np.ascontiguousarray(np.hstack([B, F]))  # pivot blocks: column blocks of [B, F]
    G = np.ascontiguousarray(G)
    C = np.ascontiguousarray(C)
    Vin = np.eye(m)
    r0, pc, step = 0, slice(0, m), 0
    while r0 < n:
        M = X[r0:, pc]
        if M.shape[1] == 0:
            break
        *_, s, Vt = _pivot_svd(M)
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
        piv = slice(c0, c0 + rho)
        h = max(h0, 2 * rho)
        hi = n
        while hi - r0 > rho:
            lo = max(r0, hi - h)
            rows = slice(lo, hi)
            Q, _ = sla.qr(X[rows, piv], check_finite=False)
            X[rows, c0:] = Q.T @ X[rows, c0:]
            X[lo + rho : hi, piv] = 0.0
            G[rows, lo:] = Q.T @ G[rows, lo:]
            Rg, W = sla.rq(G[rows, rows], check_finite=False)
            G[rows, rows] = np.triu(Rg)
            G[:lo, rows] = G[:lo, rows] @ W.T
            X[:, m + lo : m + hi] = X[:, m + lo : m + hi] @ W.T
            C[:, rows] = C[:, rows] @ W.T
            hi = lo + rho
        pc = slice(m + r0, m + r0 + rho)
        r0 += rho
    B = X[:, :m] @ Vin
    return X[:, m:], G, B, C, r0


def controllable_part(A, E, B, C, tol, *, infinite=False, stage=None, trailing=False):
    """Leading controllable part of the orthogonal staircase of ``[B, A - sE]``.

    Computes orthogonal ``Q``, ``Z`` with

    .. code-block:: text

        Q' [B, F - lambda G] diag(I, Z) = [[B1, F11 - lambda G11, F12 - lambda G12],
                                           [0,  0,                F22 - lambda G22]]

    where ``(F, G) = (A, E)`` and ``lambda = s`` (finite controllability) or, with
    ``infinite=True``, ``(F, G) = (E, A)`` and ``lambda = mu = 1/s`` (controllability at
    infinity).  ``G11`` is block upper triangular in the partition of the staircase (its
    sub-diagonal blocks are zero) and the sub-diagonal blocks of ``F11`` have full row
    rank, so ``[B1, F11 - lambda G11]`` has full row rank for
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
    trailing : bool, optional
        Also return the removed block ``(A2, E2)`` (the pencil ``F22 - lambda G22``).

    Returns
    -------
    A1, E1, B1, C1 : ndarray
        The controllable part (order ``nc``).
    decisions : list of RankDecision
        One per staircase step.
    (A2, E2) : tuple of ndarray
        The removed, uncontrollable block (only with ``trailing=True``).

    Notes
    -----
    Generalized controllability staircase of Varga (1990) (SLICOT TG01HD): after one QR
    factorization of ``G``, each step compresses the current block (``B``, then the
    sub-diagonal block of ``F``) by an SVD (the rank decision) and restores the upper
    triangular ``G`` by transformations of the columns.  Two implementations of the
    same step, both in BLAS-3 operations: for ``G = g I`` the compression is applied as
    a similarity (Householder reflectors in compact WY form, ``O(n N m)`` per step,
    ``O(n^3)`` in all, as SLICOT TB01PD); otherwise the pivot is annihilated in windows
    of ``WINDOW`` adjacent rows, each by one Householder QR followed by one RQ of the
    diagonal block of ``G`` that it filled (``O(n^2 nc)`` flops in all, the blocked
    form of the rotations of TG01HD).  The rank of each pivot is the number of its
    singular values above ``tol`` (SVD of the triangular factor of its QR).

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
        if trailing:
            return A[:0, :0], E[:0, :0], B[:0], C[:, :0], decisions, (A[:0, :0], E[:0, :0])
        return A[:0, :0], E[:0, :0], B[:0], C[:, :0], decisions
    C = np.array(C, dtype=float)
    if _scalar_multiple_of_identity(G) is not None:
        # G = g I: a similarity staircase keeps it (Householder reflectors, O(n^3))
        F, B, G = np.array(F, dtype=float), np.array(B, dtype=float), np.array(G, dtype=float)
        kernel = _staircase_identity
    else:
        Q0, R0 = sla.qr(G, check_finite=False)
        F, G, B = Q0.T @ F, np.triu(R0), Q0.T @ B
        kernel = _staircase_windows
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
    if trailing:
        F2, G2 = F[nc:, nc:], G[nc:, nc:]
        return A1, E1, B[:nc], C[:, :nc], decisions, ((G2, F2) if infinite else (F2, G2))
    return A1, E1, B[:nc], C[:, :nc], decisions


def observable_part(A, E, B, C, tol, *, infinite=False, stage=None, trailing=False):
    """Leading observable part of the staircase of ``[A - sE; C]`` (dual of
    :func:`controllable_part`).

    Parameters
    ----------
    A, E, B, C, tol, infinite, trailing
        As in :func:`controllable_part` (the removed block is the unobservable one).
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
    out = controllable_part(
        A.T, E.T, C.T, B.T, tol, infinite=infinite, stage=stage, trailing=trailing
    )
    At, Et, Ct, Bt, dec = out[:5]
    if trailing:
        return At.T, Et.T, Bt.T, Ct.T, dec, (out[5][0].T, out[5][1].T)
    return At.T, Et.T, Bt.T, Ct.T, dec


#: The four stages of :func:`irreducible_reduction`, in order.
STAGES = (
    ("finite controllability", False, False),
    ("infinite controllability", False, True),
    ("finite observability", True, False),
    ("infinite observability", True, True),
)


def irreducible_reduction(A, E, B, C, tol, *, check=None, kinds=False):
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
    kinds : bool, optional
        Also return the kinds of the removed modes (default False).

    Returns
    -------
    (A, E, B, C) : tuple of ndarray
        The irreducible realization.
    removed : list of (str, int)
        States removed by each stage.  A stage removes the whole block that its staircase
        does not reach: the finite controllability stage can remove infinite eigenvalues
        too (an unreachable block with finite and infinite eigenvalues), so the stage
        names are not the kinds of the removed modes.
    decisions : list of RankDecision
    kinds : list of (str, int)
        Only with ``kinds=True``: the number of removed eigenvalues of each kind of
        :data:`MODE_KINDS`, from the pencil structure of each removed block
        (:func:`descriptor.pencil.pencil_structure` at the threshold ``tol``).

    References
    ----------
    A. Varga, Kybernetika 26 (1990) 89-106 (the order of the stages and their proof).
    """
    removed, decisions, modes = [], [], []
    data = (A, E, B, C)
    for stage, dual, infinite in STAGES:
        n0 = data[0].shape[0]
        if infinite and n0:
            # no infinite eigenvalue when E is nonsingular: nothing to remove at infinity
            r, dec = _decide(_singular_values(data[1]), tol, stage + " (rank E)", 0, 0)
            if r == n0:
                decisions.append(dec)
                removed.append((stage, 0))
                if check is not None:
                    check(stage, *data, [dec])
                continue
        kernel = observable_part if dual else controllable_part
        *data, dec, (A2, E2) = kernel(*data, tol, infinite=infinite, stage=stage, trailing=True)
        data = tuple(data)
        decisions += dec
        removed.append((stage, n0 - data[0].shape[0]))
        modes.append((dual, A2, E2))
        if check is not None:
            check(stage, *data, dec)
    if kinds:
        return data, removed, decisions, _removed_kinds(modes, tol)
    return data, removed, decisions


#: Kinds of removed modes, in the order of :func:`irreducible_reduction`'s count.
MODE_KINDS = (
    "uncontrollable finite",
    "uncontrollable infinite",
    "unobservable finite",
    "unobservable infinite",
)


def _removed_kinds(blocks, tol):
    """``[(kind, count)]`` of the eigenvalues of the removed blocks (finite or infinite,
    by the pencil structure of each block at the same threshold; an uncontrollable block
    found by the observability stages counts as unobservable)."""
    from .structure import pencil_structure

    counts = dict.fromkeys(MODE_KINDS, 0)
    for dual, A2, E2 in blocks:
        k = A2.shape[0]
        if k == 0:
            continue
        g = _scalar_multiple_of_identity(E2)
        if np.count_nonzero(E2) == 0 or (g is not None and abs(g) <= tol):
            n_fin = 0
        elif g is not None:
            n_fin = k
        else:
            n_fin = pencil_structure(A2, E2, atol=tol, rtol=0.0).n_finite
        side = "unobservable" if dual else "uncontrollable"
        counts[side + " finite"] += n_fin
        counts[side + " infinite"] += k - n_fin
    return list(counts.items())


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
    g = _scalar_multiple_of_identity(E)
    if g is not None:  # E = g I: its singular values are |g|, no SVD needed
        _, dec_e = _decide(np.full(n, abs(g)), tol, "rank E (non-dynamic modes)", 0, 0)
        if dec_e.rank == n:
            return (A, E, B, C, D), [dec_e], 1.0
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


def _staircase_blocks(F, B, n):
    """Blocks ``(r0, c0, k, w, size)`` of a controllability staircase form ``(F, B)`` of
    order ``nc`` (of a system of order ``n``) returned by TB01PD, or None.

    Pivot ``i`` is the ``k x w`` block of ``[B, F]`` at rows ``r0``, columns ``c0``, read
    from the exact zeros of the form (the last nonzero row of each block column); ``size =
    min(n - r0, w)`` is the number of singular values the staircase decides on, so
    ``k < size`` is a step that dropped part of its pivot.
    """
    nc, m = F.shape[0], B.shape[1]
    nz = np.hstack([B, F]) != 0.0
    last = nc - 1 - np.argmax(nz[::-1], axis=0) if nc else np.zeros(m + nc, dtype=int)
    last[~nz.any(axis=0)] = -1  # the last nonzero row of every column (-1: none)
    last = last.tolist()
    blocks, r0, c0, width = [], 0, 0, m
    while r0 < nc:
        k = max(last[c0 : c0 + width]) + 1 - r0
        size = min(n - r0, width)
        if k <= 0 or k > size:  # pragma: no cover - not a staircase form
            return None
        blocks.append((r0, c0, k, width, size))
        r0, c0, width = r0 + k, m + r0, k
    return blocks


def _stage_decisions(form, blocks, n, tol, bound, stage, dropped_norm):
    """Decisions of a TB01PD staircase stage, or None when they are not certified.

    Kept: the smallest singular value of every pivot (SVD, batched by shape) must lie
    above ``FLIP_FACTOR * tol``.  Dropped: the part of a pivot that a step dropped, and the
    last pivot of an incomplete staircase, measured by ``dropped_norm(r, c0, w)`` (its
    2-norm) when the transformation is known, else (only for the last pivot) TB01PD's
    column-norm bound ``bound sqrt(w)``; each must be at most ``tol / DROP_MARGIN``.
    """
    F, B = form
    M = np.hstack([B, F])
    smallest = np.empty(len(blocks))
    groups = {}
    for i, (_, _, k, w, _) in enumerate(blocks):
        groups.setdefault((k, w), []).append(i)
    for (k, w), idx in groups.items():
        stack = np.stack([M[r : r + k, c : c + w] for r, c, *_ in (blocks[i] for i in idx)])
        smallest[idx] = np.linalg.svd(stack, compute_uv=False)[:, k - 1]
    if not np.all(smallest > FLIP_FACTOR * tol):
        return None
    decisions = []
    for step, (r0, c0, k, w, size) in enumerate(blocks):
        lost = dropped_norm(r0 + k, c0, w) if k < size else 0.0
        if lost is None:
            return None
        decisions.append(
            RankDecision(stage, step, float(tol), k, size, float(smallest[step]), lost, 0)
        )
    nc = F.shape[0]
    if nc < n:  # TB01PD found the next pivot negligible: the last kept block's columns
        c0, w = (B.shape[1] + blocks[-1][0], blocks[-1][2]) if blocks else (0, B.shape[1])
        lost = dropped_norm(nc, c0, w)
        if lost is None:  # <= tol / DROP_MARGIN but for rounding (bound sqrt(max(m, p)))
            lost = float(min(bound * np.sqrt(w), tol / DROP_MARGIN))
        decisions.append(
            RankDecision(stage, len(blocks), float(tol), 0, min(n - nc, w), np.inf, lost, 0)
        )
    if any(d.largest_dropped > tol / DROP_MARGIN for d in decisions):
        return None
    return decisions


def _tb01pd_stage(A, B, C, job, rcond, tol, bound, stage):
    """One certified TB01PD stage: ``job="C"`` (controllable part of ``(A, B, C)``) or
    ``"O"`` (observable part, read as the controllability staircase of the dual).

    Returns ``(Ar, Br, Cr, decisions)`` or None.  When a step dropped part of a pivot,
    TB01PD runs again with ``C`` (``"C"``) or ``B`` (``"O"``) augmented by the identity,
    which carries the leading columns ``Z1`` of its orthogonal transformation; the dropped
    part is then measured: the 2-norm of ``(I - Z1[:, :r] Z1[:, :r]') W`` for the pivot
    column block ``W`` of ``[B, A Z1]`` (``[C', A' Z1]`` for the dual) and ``r`` the kept
    rows -- the norm of the rows the staircase did not keep, in any orthonormal basis.
    """
    n, m = B.shape
    p = C.shape[0]
    F0, B0 = (A, B) if job == "C" else (A.T, C.T)

    def form(Ar, Br, Cr):
        return (Ar, Br) if job == "C" else (Ar[::-1, ::-1].T, Cr[:, ::-1].T)

    Ar, Br, Cr = tb01pd(A, B, C, job=job, tol=rcond)
    blocks = _staircase_blocks(*form(Ar, Br, Cr), n)
    if blocks is None:  # pragma: no cover - not a staircase form
        return None
    Z1 = None
    if any(k < size for _, _, k, _, size in blocks):
        eye = np.eye(n)
        if job == "C":
            Ar, Br, Ca = tb01pd(A, B, np.vstack([C, eye]), job="C", tol=rcond)
            Cr, Z1 = Ca[:p], Ca[p:]
        else:
            Ar, Ba, Cr = tb01pd(A, np.hstack([B, eye]), C, job="O", tol=rcond)
            Br, Z1 = Ba[:, :m], Ba[::-1, m:].T
        if _staircase_blocks(*form(Ar, Br, Cr), n) != blocks:  # pragma: no cover
            return None

    def dropped_norm(r, c0, w):
        if Z1 is None:
            return None
        mi = B0.shape[1]
        W = B0 if c0 < mi else F0 @ Z1[:, c0 - mi : c0 - mi + w]
        Zr = Z1[:, :r]
        return float(np.linalg.norm(W - Zr @ (Zr.T @ W), 2))

    decisions = _stage_decisions(form(Ar, Br, Cr), blocks, n, tol, bound, stage, dropped_norm)
    if decisions is None:
        return None
    return Ar, Br, Cr, decisions


def state_space_reduction(A, E, B, C, tol):
    """Controllable and observable part of a realization with ``E = g I`` by SLICOT TB01PD,
    certified against the threshold ``tol``; None when it cannot be certified.

    TB01PD (``job="C"``, then ``job="O"`` on the result, no balancing) is called with the
    relative tolerance ``rcond = tol / (DROP_MARGIN sqrt(w) nu)``, ``w = max(m, p)`` and
    ``nu = max(||A||_F, ||B||_F, ||C||_F)``, so that a pivot it finds negligible (every
    column norm below ``rcond`` times the norm of ``B``, ``C`` or ``A``) has singular
    values at most ``tol / DROP_MARGIN``: a decision the threshold makes the same way,
    and not fragile.  Each stage is then certified on the staircase form it returns
    (exact zeros below the pivots, read by ``_staircase_blocks``): the singular values of
    every pivot, computed by SVD, must lie above ``FLIP_FACTOR * tol``; a step that
    dropped part of its pivot (rank below ``min(rows left, width)``) makes TB01PD run
    again with the identity appended to ``C`` (``B`` for the dual), which returns the
    leading columns of its transformation, and the dropped part is measured (its 2-norm,
    at most ``tol / DROP_MARGIN``).  The kept rows bound the kept singular value of our
    staircase from below and the dropped part bounds the dropped one from above, so the
    decisions are those of :func:`controllable_part` and :func:`observable_part` at
    ``tol`` (the staircase is unique up to orthogonal transformations within its
    blocks), in ``O(n^3)`` Fortran operations.  Otherwise (a fragile decision, a SLICOT
    failure, ``E`` not a multiple of ``I``) the result is None.  The last pivot of an
    incomplete staircase is recorded with TB01PD's bound ``rcond nu sqrt(w)`` as
    ``largest_dropped`` when no transformation was needed (TB01PD does not return the
    block).  The transfer matrix is not checked here (the caller's residual check).

    Parameters
    ----------
    A, E, B, C : ndarray
        The realization.
    tol : float
        Absolute rank threshold.

    Returns
    -------
    None or tuple
        ``((A, E, B, C), removed, decisions, kinds)`` as
        :func:`irreducible_reduction` with ``kinds=True``.

    References
    ----------
    P. Van Dooren, IEEE Trans. Automat. Control 26 (1981) 111-129 (Algorithm 1; SLICOT
    TB01PD).  M. M. Konstantinov, P. Hr. Petkov and N. D. Christov, "Orthogonal invariants
    and canonical forms for linear controllable systems", Proc. 8th IFAC World Congress,
    1981 (the invariance of the staircase).
    """
    n, m = B.shape
    p = C.shape[0]
    g = _scalar_multiple_of_identity(E)
    if g is None or n == 0 or m == 0 or p == 0 or not abs(g) > FLIP_FACTOR * tol:
        return None
    nu = max(np.linalg.norm(A), np.linalg.norm(B), np.linalg.norm(C))
    test = tol / (DROP_MARGIN * np.sqrt(max(m, p)))
    rcond = test / nu if nu > 0 else 0.0
    if not 0.0 < rcond < 1.0:
        return None
    try:
        out_c = _tb01pd_stage(A, B, C, "C", rcond, tol, test, "finite controllability")
        if out_c is None:
            return None
        Ac, Bc, Cc, dec_c = out_c
        nc = Ac.shape[0]
        out_o = _tb01pd_stage(Ac, Bc, Cc, "O", rcond, tol, test, "finite observability")
        if out_o is None:
            return None
        Ao, Bo, Co, dec_o = out_o
    except SlycotError:
        return None
    nr = Ao.shape[0]
    rank_e = [
        _decide(np.full(k, abs(g)), tol, stage + " (rank E)", 0, 0)[1]
        for k, stage in ((nc, "infinite controllability"), (nr, "infinite observability"))
    ]
    decisions = dec_c + [rank_e[0]] + dec_o + [rank_e[1]]
    removed = [
        ("finite controllability", n - nc),
        ("infinite controllability", 0),
        ("finite observability", nc - nr),
        ("infinite observability", 0),
    ]
    kinds = dict.fromkeys(MODE_KINDS, 0)
    kinds["uncontrollable finite"], kinds["unobservable finite"] = n - nc, nc - nr
    return (Ao, g * np.eye(nr), Bo, Co), removed, decisions, list(kinds.items())


def transfer_values(A, E, B, C, D, points):
    """``G(s_k)``, ``X_k = (s_k E - A)^{-1} B`` and ``Y_k = C (s_k E - A)^{-1}`` norms.

    Returns ``(values, xnorms, ynorms)``: ``values`` of shape ``(len(points), p, m)``
    (complex), and the Frobenius norms of ``X_k`` and ``Y_k`` (for first-order error
    bounds).  LU factorizations with partial pivoting (LAPACK ``getrf``/``getrs``), in
    real arithmetic at a real point; a point where ``s E - A`` is exactly singular gives
    ``inf``.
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
        # a real point: real arithmetic (a quarter of the flops of a complex LU)
        real = np.imag(z) == 0
        getrf, getrs = (dgetrf, dgetrs) if real else (zgetrf, zgetrs)
        M = (z.real if real else z) * E - A
        lu, piv, info = getrf(M, overwrite_a=1)
        if info == 0:
            kind = float if real else complex
            X, info = getrs(lu, piv, B.astype(kind))
            if info == 0:
                Yt, info = getrs(lu, piv, C.T.astype(kind), trans=1)
        if info != 0 or not (np.isfinite(X).all() and np.isfinite(Yt).all()):
            values[i] = np.inf  # exactly singular at the point (or overflow)
            xn[i] = yn[i] = np.inf
            continue
        Y = Yt.T
        values[i] = C @ X + D
        xn[i] = np.linalg.norm(X)
        yn[i] = np.linalg.norm(Y)
    return values, xn, yn
