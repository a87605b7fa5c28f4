"""Orthogonal staircase reductions of a matrix pencil ``sE - A`` (private engine).

Everything here works on raw float arrays that the public functions have validated, with one
absolute rank threshold ``tol`` computed once for the whole problem by
:func:`descriptor.tolerance.rank_tolerance`.

The reduction (Van Dooren 1979; Beelen and Van Dooren 1988) has three stages.

*Standard form.*  The rank ``r`` of ``E`` is decided on its singular values, or certified
by bounds from its QR factorization with column pivoting (:mod:`descriptor.pencil._rank_e`);
that factorization and an RZ factorization (an SVD when the pivoting does not reveal the
rank) give orthogonal ``Q0, Z0`` with::

    Q0' E Z0 = [[0, Et], [0, 0]],      Q0' A Z0 = [[B, At], [D, C]]

where ``Et`` (``r x r``) is upper triangular and nonsingular.  The columns of ``B/D``
(``E``-null columns) come first, the rows of ``D/C`` (``E``-null rows) last.

*Right staircase* (the right Kronecker indices and the infinite elementary divisors).  Each
step takes a pencil in standard form with ``Et`` upper triangular, compresses ``D`` (SVD), then
rotates its pivot rows into the ``E``-rows keeping ``Et`` triangular, compresses the rest of
``B`` (SVD), and restores the triangular ``Et`` of the trailing rows.  Narrow steps do the
rotations with Givens rotations of adjacent rows and the restoration with one RZ
factorization of an upper trapezoidal block (``O(width n^2)`` flops, the structure-preserving
scheme of Beelen and Van Dooren; each sweep of rotations is one LAPACK ``dlasr`` call per
matrix); steps that are wide compared with the remaining pencil use one dense QR and one
dense RQ factorization (BLAS-3).  Step ``i`` peels off a ``nu_i x mu_i`` block of
full row rank whose columns are ``E``-null in the remaining rows; ``mu_i - nu_i`` is the
number of blocks ``L_{i-1}`` and ``nu_i - mu_{i+1}`` the number of Jordan blocks of order
``i`` at infinity.  The reduction stops when no ``E``-null column is left; the remaining
pencil ``[At - s Et; C]`` has ``Et`` upper triangular and nonsingular.

Before the decision on ``D`` of every step the null spaces of ``E`` are tilted within the
threshold (:func:`descriptor.pencil._tilt.tilt_null_spaces`): a small singular value of
``Et`` (a fast finite mode) amplifies the rounding of these null spaces into ``D``, and the
tilt removes what a perturbation of ``E`` of norm at most ``tol`` removes.

*Left staircase.*  The same algorithm applied to the pertransposed remainder ``J M' J``
(``J`` the reversal matrix) extracts the left Kronecker indices and leaves a square regular
pencil with upper triangular nonsingular ``E``: the finite part.  It decides its ranks
itself; only when one of these decisions is fragile are they taken from the right staircase
of the pertransposed data (:func:`_left_ranks`), whose left chains have not seen the rounding
errors of the right staircase.

All rank decisions are singular-value counts against the same absolute threshold ``tol``;
every block of ``A`` that a rank decision declares negligible is set to zero, so that the
returned pencil has exact zero blocks and is orthogonally equivalent to a perturbation of the
data of norm at most about ``tol``.
"""

import ctypes
import math
from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg as sla
from scipy.linalg.blas import drot
from scipy.linalg.lapack import dgehrd, dgeqrf, dlartg, dormqr, dormrz, dtzrzf

from ..tolerance import svd, svd_values  # noqa: F401 - re-exported to the pencil modules
from ._qz import hessenberg_triangular, lapack_routine
from ._rank_e import decide_rank_E, rank_of_E
from ._tilt import tilt_null_spaces
from .decisions import DROP_MARGIN, FLIP_FACTOR, RankDecision, decide, fragile_decisions

__all__: list[str] = []


def svd_full(M):
    """Full SVD ``M = U diag(s) Vt`` (see :func:`svd`)."""
    return svd(M, full_matrices=True)


def count_above(s, tol):
    """Number of singular values strictly larger than ``tol``."""
    return int(np.count_nonzero(s > tol))


def pertranspose(M):
    """``J M^T J`` with ``J`` the reversal matrix (a fresh contiguous array)."""
    return np.ascontiguousarray(M[::-1, ::-1].T)


@dataclass
class Reduction:
    """Result of :func:`reduce_pencil` (mutable, private).

    ``A``, ``E`` are the transformed matrices ``Q' A Z``, ``Q' E Z`` (when accumulated) or
    the working arrays of the structure-only path.  ``right_blocks`` and ``left_blocks`` are
    the staircase dimensions ``(nu_i, mu_i)`` of the right and of the (pertransposed) left
    staircase.  ``rows``/``cols`` give the sizes of the right-infinite, finite and left parts.
    ``finite_A``, ``finite_E`` are the regular finite part (``finite_E`` upper triangular and
    nonsingular); for the structure-only path they may be the pertransposed finite part,
    which has the same eigenvalues.
    """

    A: np.ndarray
    E: np.ndarray
    Q: np.ndarray | None
    Z: np.ndarray | None
    right_blocks: list
    left_blocks: list
    rows: tuple
    cols: tuple
    finite_A: np.ndarray
    finite_E: np.ndarray
    left_done: bool = True
    decisions: list = None
    null_values: np.ndarray | None = None


def standard_form(A, E, tol, accumulate, log=None, rank_E=None):
    """Orthogonal reduction of ``E`` to ``[[0, Et], [0, 0]]`` with ``Et`` upper triangular.

    Returns ``(A1, E1, Q, Z, r, smin)`` with ``A1 = Q' A Z``, ``E1 = Q' E Z``, ``r`` the
    numerical rank of ``E`` and ``smin`` a lower bound of ``sigma_r(E)`` (the value itself
    when the decision was made on the singular values).  The first ``n - r`` columns of
    ``E1`` and its last ``m - r`` rows are exactly zero; ``E1[:r, n-r:]`` is upper
    triangular and nonsingular.

    The transformation is a QR factorization with column pivoting ``E P = Q R`` (LAPACK
    ``geqp3``; ``rank_E``, a :class:`~descriptor.pencil._rank_e.RankOfE`, when the caller
    has it) followed by an RZ factorization of the leading ``r`` rows of ``R``; the
    rank is decided by :func:`~descriptor.pencil._rank_e.decide_rank_E` (certified by the
    factor, or on the singular values of ``E``).  The trailing block ``R22 = R[r:, r:]``
    is set to zero, which is a perturbation of ``E`` of norm ``||R22||_2``.  When the
    pivoting does not reveal the rank (``||R22||_2`` above the threshold although the
    singular values are below it: rare, Kahan-like matrices), the transformation is the
    SVD of ``E`` instead (:func:`_svd_standard_form`), whose dropped block has norm
    ``sigma_{r+1} <= tol``.  An ``E`` with at most one nonzero in every row and column
    (``[I, 0]``, say) is brought to the form by permutations
    (:func:`_permutation_standard_form`).
    """
    m, n = A.shape
    if m == 0 or n == 0:
        Q = np.eye(m, order="F") if accumulate else None
        Z = np.eye(n) if accumulate else None
        return A.copy(), np.zeros((m, n)), Q, Z, 0, math.inf
    if rank_E is None:
        rank_E = rank_of_E(E)
    if rank_E.qr is None:
        return _permutation_standard_form(A, E, E != 0, tol, accumulate, log, rank_E.values())
    qr, tau = rank_E.qr, rank_E.tau
    k = min(m, n)
    R = rank_E.R
    r, dec = decide_rank_E(rank_E, tol)
    if log is not None:
        log.append(dec)
    smin = dec.smallest_kept
    if not dec.bounds and r < k and svd_values(R[r:, r:])[0] > tol:
        return (*_svd_standard_form(A, E, r, accumulate), smin)
    perm = rank_E.perm
    lw = max(1, 64 * max(m, n))
    A1 = rank_E.qt_times(A)
    E1 = np.zeros((m, n))
    Q = dormqr("L", "N", qr[:, :k], tau, np.eye(m, order="F"), lw)[0] if accumulate else None
    Z = np.eye(n)[:, perm] if accumulate else None
    if 0 < r < n:
        # [R11, R12] = [T, 0] Zr (RZ), then the n - r columns it no longer touches first
        rz, tau_rz, _ = dtzrzf(R[:r], lwork=lw)
        A1 = dormrz(rz, tau_rz, A1, side="R", trans="T", lwork=lw)[0]
        # the n - r columns first: written into the C-ordered result in one copy
        P = A1
        A1 = np.empty((m, n))
        A1[:, : n - r], A1[:, n - r :] = P[:, r:], P[:, :r]
        E1[:r, n - r :] = np.triu(rz[:, :r])
        if accumulate:
            Z = dormrz(rz, tau_rz, np.asfortranarray(Z), side="R", trans="T", lwork=lw)[0]
            Z = np.concatenate([Z[:, r:], Z[:, :r]], axis=1)
    elif r == n:
        E1[:r] = R[:r]
    A1 = np.ascontiguousarray(A1)
    return A1, E1, (np.asfortranarray(Q) if accumulate else None), Z, r, smin


def _permutation_standard_form(A, E, nz, tol, accumulate, log, svals):
    """:func:`standard_form` of an ``E`` with at most one nonzero in every row and column
    (a scaled partial permutation, such as the ``[I, 0]`` of a controllability pencil).

    Its singular values are the absolute values of its entries, so the rank decision is
    exact, and the transformations are permutations (``O(mn)``, no rounding): the kept
    entries, in the order of their columns, make a diagonal ``Et``; an entry at or below
    the threshold is dropped (set to zero) like any other singular value.  ``svals`` are
    its singular values (:func:`~descriptor.pencil._rank_e.rank_of_E`).
    """
    m, n = A.shape
    rows, cols = np.nonzero(nz)
    vals = E[rows, cols]
    order = np.argsort(cols, kind="stable")
    rows, cols, vals = rows[order], cols[order], vals[order]
    _rank(svals, tol, log, "rank E", 0)
    keep = np.abs(vals) > tol
    rows, cols, vals = rows[keep], cols[keep], vals[keep]
    r = int(rows.size)
    smin = float(svals[r - 1]) if r else math.inf
    colperm = np.concatenate([np.setdiff1d(np.arange(n), cols), cols])
    rowperm = np.concatenate([rows, np.setdiff1d(np.arange(m), rows)])
    A1 = np.ascontiguousarray(A[np.ix_(rowperm, colperm)])
    E1 = np.zeros((m, n))
    E1[np.arange(r), n - r + np.arange(r)] = vals
    if not accumulate:
        return A1, E1, None, None, r, smin
    return A1, E1, np.asfortranarray(np.eye(m)[:, rowperm]), np.eye(n)[:, colperm], r, smin


def _svd_standard_form(A, E, r, accumulate):
    """:func:`standard_form` of rank ``r`` by the full SVD of ``E`` (``Et`` diagonal)."""
    m, n = A.shape
    U, s, Vt = svd_full(E)
    V = np.empty((n, n))
    V[:, : n - r] = Vt[r:].T
    V[:, n - r :] = Vt[:r].T
    A1 = U.T @ A @ V
    E1 = np.zeros((m, n))
    E1[np.arange(r), n - r + np.arange(r)] = s[:r]
    if accumulate:
        return A1, E1, np.asfortranarray(U), V, r
    return A1, E1, None, None, r


#: Narrow steps (few columns compressed into many E-rows) use structure-preserving Givens
#: rotations (O(width * n) rotations, no factorization of the whole pencil); wide steps use
#: dense QR / RQ factorizations (O(n^3) but BLAS-3).  A step of width ``w`` on ``nE``
#: E-rows is narrow when ``w * GIVENS_COST <= nE``.  With the sweeps done by ``dlasr``
#: (measured on the 800 x 800 pencil with 40 Jordan blocks at infinity of
#: ``benchmarks/bench_pencil.py``: 2.6 s with dense steps of width > 16, 0.84 s with
#: rotations up to width nE / 2) the rotations win up to about half the remaining order.
GIVENS_COST = 2


#: Widest step done by rotations (no limit: ``GIVENS_COST`` decides).
GIVENS_MAX_WIDTH = 10**9


def _narrow(width, nE):
    return width <= GIVENS_MAX_WIDTH and width * GIVENS_COST <= nE


def _rotate_rows(X, i, k, c, s, cols):
    """Apply the rotation ``[[c, s], [-s, c]]`` to rows ``i`` and ``k`` of ``X[:, cols]``."""
    x, y = X[i, cols], X[k, cols]
    if x.flags.c_contiguous and y.flags.c_contiguous:
        drot(x, y, c, s, overwrite_x=1, overwrite_y=1)
    else:  # pragma: no cover - every array here is C-contiguous
        X[i, cols], X[k, cols] = c * x + s * y, c * y - s * x


def _rotate_cols(X, i, k, c, s):
    """Apply the rotation to columns ``i`` and ``k`` of ``X`` (``X @ G.T`` on them)."""
    x, y = X[:, i], X[:, k]
    if x.flags.c_contiguous and y.flags.c_contiguous:  # Fortran-ordered X
        drot(x, y, c, s, overwrite_x=1, overwrite_y=1)
    else:
        x = x.copy()
        X[:, i] = c * x + s * y
        X[:, k] = c * y - s * x


def _sweep_rotations(x):
    """Cosines and sines of the rotations of adjacent entries that zero ``x[1:]``, bottom
    up, and the resulting first entry ``||x||``.

    The rotation of the plane ``(k, k+1)`` is ``[[c_k, s_k], [-s_k, c_k]]`` with
    ``c_k = x_k / r_k``, ``s_k = g_k / r_k``, ``r_k = ||x[k:]||`` and ``g_k`` the entry
    below after the rotations beneath (``g_k = r_{k+1}``, ``g_{L-2} = x_{L-1}``): the
    recurrence of a sweep of ``dlartg`` calls, computed from cumulative sums of squares of
    the scaled column (orthogonal to rounding).
    """
    scale = float(np.max(np.abs(x))) if x.size else 0.0
    L = x.size
    if scale == 0.0:
        return np.ones(L - 1), np.zeros(L - 1), 0.0
    y = x / scale
    cum = np.cumsum((y * y)[::-1])[::-1]  # cum[k] = ||y[k:]||^2
    r = np.sqrt(cum[:-1])
    g = np.sqrt(cum[1:])
    g[-1] = y[-1]
    # r is nonincreasing: its zeros (a zero tail of y) are a suffix, where the rotations
    # are the identity
    k = int(np.count_nonzero(r))
    if k < r.size:
        r[k:] = 1.0
    c = y[:-1] / r
    s = g / r
    if k < r.size:
        c[k:], s[k:] = 1.0, 0.0
    return c, s, scale * math.sqrt(cum[0])


_DLASR = []


def _dlasr_rows(X, top, bottom, c0, c1, c, s):
    """Rotate the rows ``top..bottom`` of the C-ordered ``X`` in its columns ``c0:c1`` by
    the backward sequence of adjacent-row rotations ``(c, s)`` (LAPACK ``dlasr`` on the
    Fortran-ordered transpose, side ``R``); no-op for an empty range."""
    if c1 <= c0:
        return
    _dlasr_call(b"R", X[top:, c0:].ctypes.data, c1 - c0, bottom - top + 1, X.shape[1], c, s)


#: Column chunk of :func:`_dlasr_band`, and the fewest rows of a sweep for which it is used
#: (below, one ``dlasr`` call over all the columns costs less than the calls it saves).
BAND_CHUNK = 96
BAND_FROM = 160


def _dlasr_band(E, top, bottom, c0, c1, c, s):
    """:func:`_dlasr_rows` on the columns ``c0:c1`` of an ``E`` whose rows ``top..bottom``
    vanish to the left of a staircase: ``E[i, c0 + j] == 0`` for ``j < i - top``.

    The rotation of the rows ``(i, i + 1)`` then acts on zeros in the columns
    ``c0 + j`` with ``j < i - top``, so each chunk of ``BAND_CHUNK`` columns gets only the
    rotations of the rows that are nonzero in it (the last ones of the backward sequence,
    in the same order): about half of the flops of a sweep over a triangular ``E``.
    """
    L = bottom - top + 1
    if L < BAND_FROM or c1 - c0 < 2 * BAND_CHUNK:
        _dlasr_rows(E, top, bottom, c0, c1, c, s)
        return
    for a in range(c0, c1, BAND_CHUNK):
        b = min(c1, a + BAND_CHUNK)
        k = min(L - 1, b - c0)  # rotations of the planes top .. top + k - 1
        if k > 0:
            ptr = E[top:, a:].ctypes.data
            _dlasr_call(b"R", ptr, b - a, k + 1, E.shape[1], c[:k], s[:k])


def _dlasr_cols(Q, top, bottom, c, s):
    """Rotate the columns ``top..bottom`` of the Fortran-ordered ``Q`` the same way."""
    _dlasr_call(b"R", Q[:, top:].ctypes.data, Q.shape[0], bottom - top + 1, Q.shape[0], c, s)


def _dlasr_call(side, ptr, m, n, lda, c, s):
    if not _DLASR:
        ch, i, v = ctypes.c_char_p, ctypes.POINTER(ctypes.c_int), ctypes.c_void_p
        _DLASR.append(lapack_routine("dlasr", ch, ch, ch, i, i, v, v, v, i))
    if not (c.dtype == np.float64 and c.flags.c_contiguous):
        c = np.ascontiguousarray(c, dtype=float)
    if not (s.dtype == np.float64 and s.flags.c_contiguous):
        s = np.ascontiguousarray(s, dtype=float)
    ci, byref = ctypes.c_int, ctypes.byref
    _DLASR[0](
        side, b"V", b"B", byref(ci(m)), byref(ci(n)), c.ctypes.data, s.ctypes.data, ptr,
        byref(ci(max(lda, 1))),
    )  # fmt: skip


#: A sweep over at least this many rows is done by one LAPACK ``dlasr`` call per matrix
#: (the rotations computed at once by :func:`_sweep_rotations`) instead of rotation by
#: rotation.
DLASR_FROM = 8


def _givens_sweep(A, E, Q, col, top, bottom, j0, cE):
    """Zero ``A[top+1:bottom+1, col]`` by rotations of adjacent rows, bottom up.

    Rows ``top..bottom`` are rotated in the columns ``j0:`` of ``A``, ``cE`` of ``E`` and the
    corresponding columns of ``Q``.  Applied to an ``E`` whose rows ``top..bottom`` are upper
    triangular with ``b`` subdiagonals (in the columns ``cE``), it leaves ``b + 1`` of them.
    """
    L = bottom - top + 1
    if (
        L >= DLASR_FROM
        and A.flags.c_contiguous
        and E.flags.c_contiguous
        and (Q is None or Q.flags.f_contiguous)
    ):
        c, s, r = _sweep_rotations(A[top : bottom + 1, col].copy())
        _dlasr_rows(A, top, bottom, j0, A.shape[1], c, s)
        _dlasr_band(E, top, bottom, cE.start, cE.stop, c, s)
        if Q is not None:
            _dlasr_cols(Q, top, bottom, c, s)
        A[top, col] = r
        A[top + 1 : bottom + 1, col] = 0.0
        return
    for i in range(bottom, top, -1):
        g = A[i, col]
        if g == 0.0:
            continue
        c, s, r = dlartg(A[i - 1, col], g)
        _rotate_rows(A, i - 1, i, c, s, slice(j0, None))
        _rotate_rows(E, i - 1, i, c, s, cE)
        if Q is not None:
            _rotate_cols(Q, i - 1, i, c, s)
        A[i - 1, col] = r
        A[i, col] = 0.0


def _rank(s, tol, log, stage, step):
    """``count_above(s, tol)``, recorded as a :class:`RankDecision` in ``log`` (a list)."""
    if log is None:
        return count_above(s, tol)
    r, dec = decide(s, tol, stage, step)
    log.append(dec)
    return r


def _one_value_decisions(values, tol, stage, first_step):
    """The :class:`RankDecision` of each value of ``values`` against ``tol`` (steps
    ``first_step, first_step + 1, ...``): the decisions of one-column staircase steps,
    as :func:`decide` makes them, without its per-call overhead."""
    tol = float(tol)
    lo, hi = tol / DROP_MARGIN, FLIP_FACTOR * tol
    out = []
    for i, v in enumerate(values.tolist()):
        kept = v > tol
        states = 1 if lo < v <= hi else 0
        out.append(
            RankDecision(
                stage,
                first_step + i,
                tol,
                int(kept),
                1,
                v if kept else math.inf,
                0.0 if kept else v,
                states,
            )
        )
    return out


def _compress_rows_of(A, rows, cols, j0, tol, Q, log=None, stage="", step=0):
    """Row compression of the block ``A[rows, cols]`` for rows whose ``E`` part vanishes.

    Returns ``(rank, s, Vt)``: the block is transformed (on the columns ``j0:``) to
    ``U' A[rows, cols]``, whose rows ``rank:`` are set to zero; ``s`` and ``Vt`` are the
    singular values and right singular vectors of the block.
    """
    D = A[rows, cols]
    p, k = D.shape
    if p > 2 * k:
        # QR first (k reflectors, applied in O(p k n)), then the SVD of the k x k factor
        qr, tau_qr, _, _ = dgeqrf(D)
        A[rows, j0:] = dormqr("L", "T", qr, tau_qr, A[rows, j0:], max(1, A.shape[1] * 64))[0]
        if Q is not None:
            Q[:, rows] = dormqr("R", "N", qr, tau_qr, Q[:, rows], max(1, Q.shape[0] * 64))[0]
        r0 = rows.start
        rows = slice(r0, r0 + k)
        D = A[rows, cols]
    U, s, Vt = svd_full(D)
    rank = _rank(s, tol, log, stage, step)
    A[rows, j0:] = U.T @ A[rows, j0:]
    if Q is not None:
        Q[:, rows] = Q[:, rows] @ U
    return rank, s, Vt


class StaircaseMismatch(Exception):
    """Prescribed staircase ranks that the pencil cannot have (internal)."""


def right_staircase(
    A, E, i0, j0, mB, nE, tol, Q=None, Z=None, full=True, ranks=None, log=None, side="right"
):
    """Right staircase reduction of the trailing pencil ``A[i0:, j0:] - s E[i0:, j0:]``.

    On entry the trailing pencil must be in standard form: ``E[i0:, j0:j0+mB] == 0``,
    ``E[i0:i0+nE, j0+mB:]`` upper triangular and nonsingular, ``E[i0+nE:, j0:] == 0`` and
    ``j0 + mB + nE == A.shape[1]``.  ``A`` and ``E`` (C-contiguous) are overwritten; row
    transformations are accumulated into ``Q`` and column transformations into ``Z`` when
    these are given.  With ``full=False`` the rows above the working pencil are not updated
    (structure-only path).

    Returns ``(blocks, i0, j0, nE)``: the staircase dimensions ``[(nu_1, mu_1), ...]`` and the
    position and order of the remaining pencil ``[At - s Et; C]`` (``Et`` upper triangular).

    ``ranks`` (only for a pencil without ``E``-null rows) prescribes the rank of the ``B``
    compression of every step instead of deciding it against ``tol``; a prescription that
    the dimensions cannot satisfy raises :class:`StaircaseMismatch`.

    Each step: (1) compress ``D`` (the rows where ``E`` vanishes; free with respect to
    ``E``), (2) rotate its ``tau`` pivot rows into the ``E``-rows keeping ``Et`` triangular,
    (3) compress the remaining ``B`` columns in the ``E``-rows and restore the triangular
    ``Et`` of the trailing rows.  Steps (2) and (3) use Givens rotations of adjacent rows
    (and one RZ factorization of an upper trapezoidal matrix) when they are narrow, dense QR
    and RQ factorizations otherwise.
    """
    m, n = A.shape
    blocks = []
    if ranks is not None and m - i0 - nE > 0:
        raise StaircaseMismatch("prescribed ranks need a pencil without E-null rows")
    while mB > 0:
        step = len(blocks) + 1
        r0 = 0 if full else i0
        p = m - i0 - nE
        if step > 1 and p > 0 and ranks is None:
            # the null spaces of the remaining E, tilted within the threshold (as those of
            # the standard form by reduce_pencil): the rounding of the steps before, seen
            # through a small singular value of Et, must not decide the next block D
            tilt_null_spaces(A, E, Q, Z, i0, j0, mB, nE, tol, full=full, log=log, step=step)
        cB = slice(j0, j0 + mB)
        cE = slice(j0 + mB, n)
        # Step 1: compress D (rows where E vanishes) by an SVD; free w.r.t. E.
        tau = 0
        if p > 0:
            rD = slice(i0 + nE, m)
            tau, s, Vt = _compress_rows_of(
                A, rD, cB, j0, tol, Q, log, f"{side} staircase, rows where E vanishes", step
            )
            if tau > 0:
                V = Vt.T
                A[r0:, cB] = A[r0:, cB] @ V
                if full and i0 > 0:
                    E[:i0, cB] = E[:i0, cB] @ V
                if Z is not None:
                    Z[:, cB] = Z[:, cB] @ V
            blk = np.zeros((p, mB))
            blk[np.arange(tau), np.arange(tau)] = s[:tau]
            A[rD, cB] = blk
        # Step 2: rotate the tau pivot rows of D into the E-rows, keeping Et triangular.
        if tau > 0 and nE > 0:
            if _narrow(tau, nE):
                for j in range(tau):
                    _givens_sweep(A, E, Q, j0 + j, i0 + j, i0 + nE + j, j0, cE)
            else:
                # one QR of Y = [[B_a, Et], [D1, 0]] (square, nonsingular)
                rY = slice(i0, i0 + nE + tau)
                Y = np.empty((nE + tau, tau + nE))
                Y[:, :tau] = A[rY, j0 : j0 + tau]
                Y[:, tau:] = E[rY, cE]
                W, R = sla.qr(Y, check_finite=False)
                A[rY, j0:] = W.T @ A[rY, j0:]
                A[rY, j0 : j0 + tau] = R[:, :tau]
                E[rY, cE] = R[:, tau:]
                if Q is not None:
                    Q[:, rY] = Q[:, rY] @ W
        # Step 3: compress the remaining B columns in the E-rows, then restore the
        # triangular Et of the trailing rows.
        rho = 0
        kb = mB - tau
        if nE > 0 and kb > 0:
            rB = slice(i0 + tau, i0 + tau + nE)
            cBb = slice(j0 + tau, j0 + mB)
            Bb = A[rB, cBb]
            narrow = _narrow(kb, nE)
            if narrow:  # economy SVD (no left vectors needed), but a square V2
                _, s2, V2t = svd(Bb, full_matrices=kb > nE)
            else:
                U2, s2, V2t = svd_full(Bb)
            if ranks is None:
                stage = f"{side} staircase, columns where E vanishes"
                rho = _rank(s2, tol, log, stage, step)
            else:
                rho = ranks[len(blocks)] if len(blocks) < len(ranks) else 0
                if rho > min(nE, kb):
                    raise StaircaseMismatch(f"rank {rho} prescribed for a {nE} x {kb} block")
            if rho > 0:
                V2 = V2t.T
                A[r0:, cBb] = A[r0:, cBb] @ V2
                if full and i0 > 0:
                    E[:i0, cBb] = E[:i0, cBb] @ V2
                if Z is not None:
                    Z[:, cBb] = Z[:, cBb] @ V2
            if narrow:
                # discarded directions (singular values <= tol) are set to zero; the rho
                # kept columns are triangularized by rotations that leave rho subdiagonals
                # in Et, and the trailing rows are restored by one RZ factorization.
                A[rB, j0 + tau + rho : j0 + mB] = 0.0
                for j in range(rho):
                    _givens_sweep(A, E, Q, j0 + tau + j, i0 + tau + j, i0 + tau + nE - 1, j0, cE)
                if 0 < rho < nE:
                    _rz_restore(A, E, Z, i0 + tau + rho, i0 + tau + nE, cE, rho, r0)
            else:
                if rho > 0:
                    A[rB, j0:] = U2.T @ A[rB, j0:]
                    E[rB, cE] = U2.T @ E[rB, cE]
                    if Q is not None:
                        Q[:, rB] = Q[:, rB] @ U2
                blk = np.zeros((nE, kb))
                blk[np.arange(rho), np.arange(rho)] = s2[:rho]
                A[rB, cBb] = blk
                if 0 < rho < nE:
                    rG = slice(i0 + tau + rho, i0 + tau + nE)
                    Rg, Qr = sla.rq(E[rG, cE], check_finite=False)
                    QrT = Qr.T
                    A[r0:, cE] = A[r0:, cE] @ QrT
                    E[r0:, cE] = E[r0:, cE] @ QrT
                    E[rG, cE] = Rg
                    if Z is not None:
                        Z[:, cE] = Z[:, cE] @ QrT
        blocks.append((tau + rho, mB))
        i0 += tau + rho
        j0 += mB
        mB = rho
        nE -= rho
    return blocks, i0, j0, nE


def _rz_restore(A, E, Z, g0, g1, cE, rho, r0):
    """Column-compress the upper trapezoidal rows ``E[g0:g1, cE]`` (RZ factorization).

    ``G = E[g0:g1, cE]`` (``(nE - rho) x nE``, zero below its diagonal) is factored as
    ``G = [R, 0] Zr``; the columns ``cE`` of ``A``, ``E`` (rows ``r0:``) and ``Z`` are
    multiplied by ``Zr'`` and then cyclically permuted so that the ``rho`` columns that
    ``G`` no longer touches come first: ``E[g0:g1, cE] = [0, R]``.
    """
    G = E[g0:g1, cE]
    # The reflectors touch one column each plus the last rho columns: for a small rho the
    # unblocked code (minimal workspace) is the fast one, for a larger rho the blocked one.
    k = G.shape[0]
    if rho >= 8:
        rz, tau_rz, _ = dtzrzf(G, lwork=max(1, 64 * k))
        kw = {"lwork": max(1, 64 * max(A.shape[0], 1 if Z is None else Z.shape[0]))}
    else:
        rz, tau_rz, _ = dtzrzf(G)
        kw = {}
    R = np.triu(rz[:, :k])
    # each product is written back with its last rho columns first (the cyclic permutation)
    c0, c1 = cE.start, cE.stop
    split = c1 - c0 - rho
    for X, rows in ((A, slice(r0, None)), (E, slice(r0, None)), (Z, slice(None))):
        if X is None:
            continue
        P = dormrz(rz, tau_rz, X[rows, cE], side="R", trans="T", **kw)[0]
        X[rows, c0 : c0 + rho] = P[:, split:]
        X[rows, c0 + rho : c1] = P[:, :split]
    E[g0:g1, cE] = 0.0
    E[g0:g1, cE.start + rho : cE.stop] = R


def reduce_pencil(A, E, tol, *, accumulate=False, left=True, order="right_first", rank_E=None):
    """Kronecker-like reduction of ``sE - A`` (validated float arrays, ``m x n``).

    Parameters
    ----------
    A, E : ndarray
        The pencil (not modified).
    tol : float
        Absolute rank threshold of the whole problem.
    accumulate : bool
        Compute ``Q``, ``Z`` and the fully transformed matrices.
    left : bool
        Also run the left staircase (needed for the left indices and the finite part of a
        pencil with left blocks; a square pencil without right blocks has none).
    order : {"right_first", "finite_first"}
        ``"finite_first"`` reduces the pertransposed pencil and pertransposes back, which for
        a regular pencil puts the finite part first and the infinite part last.  Then the
        staircase dimensions describe the pertransposed pencil: ``right_blocks`` carry the
        infinite and the *left* structure of ``sE - A``, ``left_blocks`` its right structure,
        and the layout is (right part, finite part, infinite and left part).
    rank_E : RankOfE, optional
        What the rank of ``E`` is decided from (:func:`~descriptor.pencil._rank_e.rank_of_E`
        of this ``E``) when the caller has it.

    Returns
    -------
    Reduction
    """
    if order == "finite_first":
        red = reduce_pencil(pertranspose(A), pertranspose(E), tol, accumulate=accumulate, left=left)
        # the staircases of the pertransposed pencil: its right staircase is the left one
        # of sE - A and conversely
        decisions = [_swap_side(d) for d in red.decisions]
        # the pertranspose of [[Ri, *, *], [0, F, *], [0, 0, L]] is [[L', *, *], [0, F', *],
        # [0, 0, Ri']]: left part first, then finite, then right/infinite part.
        Q = red.Z[::-1, ::-1].copy() if red.Z is not None else None
        Z = red.Q[::-1, ::-1].copy() if red.Q is not None else None
        return Reduction(
            A=pertranspose(red.A) if accumulate else red.A,
            E=pertranspose(red.E) if accumulate else red.E,
            Q=Q,
            Z=Z,
            right_blocks=red.right_blocks,
            left_blocks=red.left_blocks,
            rows=red.cols[::-1],
            cols=red.rows[::-1],
            finite_A=pertranspose(red.finite_A),
            finite_E=pertranspose(red.finite_E),
            left_done=red.left_done,
            decisions=decisions,
            null_values=red.null_values,
        )

    m, n = A.shape
    log = []
    A1, E1, Q, Z, r, smin = standard_form(A, E, tol, accumulate, log, rank_E)
    # the null spaces of E tilted within the threshold when the rounding of the data, seen
    # through a small singular value of E, is all that makes D = A1[r:, :n-r] nonzero
    tilt_null_spaces(A1, E1, Q, Z, 0, 0, n - r, r, tol, smin=smin, log=log)
    # singular values of A on the null spaces of E (the block D of the standard form)
    null_values = svd_values(A1[r:, : n - r]) if m > r and n > r else np.zeros(0)
    # the standard form of the pertransposed pencil is the pertranspose of this one
    saved = (A1.copy(), E1.copy()) if left and m > r and n > r else None
    rblocks, i0, j0, nE, A1, E1 = _right_part(A1, E1, r, tol, Q, Z, accumulate, log)
    p = m - i0 - nE
    if p == 0 or not left:
        fin = (slice(i0, i0 + nE), slice(j0, n))
        return Reduction(
            A1,
            E1,
            Q,
            Z,
            rblocks,
            [],
            (i0, nE, p),
            (j0, nE, 0),
            A1[fin],
            E1[fin],
            left_done=(p == 0),
            decisions=log,
            null_values=null_values,
        )
    # Left staircase: the right staircase of the pertransposed remainder, which is in
    # standard form with mB = p columns where E vanishes and no E-null rows.  It decides
    # its ranks itself; when one of these decisions is fragile (a singular value near the
    # threshold: the rounding errors of the right staircase may have moved it), the ranks
    # are taken from the right staircase of the pertransposed *data* instead (a chain of
    # left blocks is then decided before any other reduction has added its rounding
    # errors, as the right chains are), provided that staircase agrees with this one on
    # the infinite structure.

    def left_run(ranks):
        PA = pertranspose(A1[i0:, j0:])
        PE = pertranspose(E1[i0:, j0:])
        Q2 = np.eye(nE, order="F") if accumulate else None
        Z2 = np.eye(nE + p) if accumulate else None
        own = []
        dims = right_staircase(
            PA, PE, 0, 0, p, nE, tol, Q2, Z2, full=accumulate, ranks=ranks, log=own, side="left"
        )
        return PA, PE, Q2, Z2, dims, own

    PA, PE, Q2, Z2, (lblocks, i2, j2, nF), decided = left_run(None)
    if saved is not None and fragile_decisions(decided):
        ranks, left_log = _left_ranks(saved, r, tol, rblocks, p)
        if ranks is not None:
            try:
                PA, PE, Q2, Z2, (lblocks, i2, j2, nF), _ = left_run(ranks)
                decided = left_log
            except StaircaseMismatch:
                pass
    finite_A = PA[i2:, j2:]
    finite_E = PE[i2:, j2:]
    if accumulate:
        A1[i0:, j0:] = pertranspose(PA)
        E1[i0:, j0:] = pertranspose(PE)
        Lq = Z2[::-1, ::-1]  # rows of the remainder: new = Lq' old
        Rz = Q2[::-1, ::-1]  # columns of the remainder: new = old Rz
        if i0 > 0:
            A1[:i0, j0:] = A1[:i0, j0:] @ Rz
            E1[:i0, j0:] = E1[:i0, j0:] @ Rz
        Q[:, i0:] = Q[:, i0:] @ Lq
        Z[:, j0:] = Z[:, j0:] @ Rz
        finite_A = A1[i0 : i0 + nF, j0 : j0 + nF]
        finite_E = E1[i0 : i0 + nF, j0 : j0 + nF]
    rows = (i0, nF, m - i0 - nF)
    cols = (j0, nF, n - j0 - nF)
    log.extend(decided)
    return Reduction(
        A1,
        E1,
        Q,
        Z,
        rblocks,
        lblocks,
        rows,
        cols,
        finite_A,
        finite_E,
        decisions=log,
        null_values=null_values,
    )


#: A chain of one-column steps of at least this order is reduced by one Hessenberg-triangular
#: reduction (LAPACK ``dgghrd``) instead of rotations driven from Python.
HESSENBERG_FROM = 24


def _single_column_chain(A1, E1, tol, log):
    """The right staircase of a pencil in standard form with one ``E``-null column and no
    ``E``-null rows (a single-input controllability pencil ``[b, At - s Et]``).

    One Householder reflection makes ``b = beta e_1``, one RQ factorization restores a
    triangular ``Et`` and one Hessenberg-triangular reduction (``dgghrd``, whose left
    rotations do not touch the first row) gives ``[beta e_1, H - s T]``: the staircase
    steps are ``|beta|`` and the subdiagonal ``|h_{k+1,k}|`` in turn, up to the first below
    the threshold (the same decisions as the one-column steps of :func:`right_staircase`,
    in ``O(n^3)`` LAPACK flops).  Returns ``(blocks, i0, j0, nE, A, E)`` as
    :func:`right_staircase` with the reduced working arrays.
    """
    r = A1.shape[0]
    b = A1[:, 0]
    stage = "right staircase, columns where E vanishes"
    beta = float(np.linalg.norm(b))
    if _rank(np.array([beta]), tol, log, stage, 1) == 0:
        A1[:, 0] = 0.0
        return [(0, 1)], 0, 1, r, A1, E1
    # Householder reflection P = I - 2 v v' / (v' v) with P b = -sign(b_0) beta e_1
    v = b.copy()
    v[0] += np.copysign(beta, b[0])
    vv = float(v @ v)
    At = np.asfortranarray(A1[:, 1:])
    Et = np.triu(E1[:, 1:]).astype(float)
    alpha = Et[0, 0]
    if np.count_nonzero(Et) == r and np.all(np.diagonal(Et) == alpha):
        # Et = alpha I (a state-space E = I): P (At - s alpha I) P with the reflection P
        # from both sides, then one Hessenberg reduction (LAPACK gehrd, whose reflectors
        # act on rows and columns 2..n only) keeps T = alpha I
        if vv > 0:
            At -= np.outer(v, (2.0 / vv) * (v @ At))
            At -= np.outer((2.0 / vv) * (At @ v), v)
        hq, _, info = dgehrd(At, overwrite_a=1)
        if info != 0:  # pragma: no cover - gehrd only fails on bad arguments
            raise np.linalg.LinAlgError(f"LAPACK dgehrd failed (info={info})")
        H = np.triu(hq, -1)
        T = alpha * np.eye(r)
    else:
        if vv > 0:
            At -= np.outer(v, (2.0 / vv) * (v @ At))
            Et -= np.outer(v, (2.0 / vv) * (v @ Et))
        Rt, Qr = sla.rq(Et, check_finite=False)
        H = np.asfortranarray(At @ Qr.T)
        T = np.asfortranarray(np.triu(Rt))
        hessenberg_triangular(H, T)
    sub = np.abs(np.diagonal(H, -1))
    # step k + 1 keeps |h_{k+1,k}| when it exceeds tol; the chain stops at the first dropped
    below = np.flatnonzero(sub <= tol)
    k = 1 + (int(below[0]) if below.size else r - 1)
    if log is not None:
        log.extend(_one_value_decisions(sub[: min(k, r - 1)], tol, stage, 2))
    blocks = [(1, 1)] * k + [(0, 1)]
    # working arrays in the layout of right_staircase: columns [b, H], rows of H
    A2 = np.zeros((r, r + 1))
    E2 = np.zeros((r, r + 1))
    A2[0, 0] = -np.copysign(beta, b[0])
    A2[:, 1:] = H
    E2[:, 1:] = T
    if k < r:
        A2[k, k] = 0.0  # the dropped subdiagonal entry h_{k+1,k}
    return blocks, k, k + 1, r - k, A2, E2


def _swap_side(d):
    """A decision of a pertransposed pencil, named for the pencil itself."""
    if d.stage.startswith("right "):
        return replace(d, stage="left " + d.stage[6:])
    if d.stage.startswith("left "):
        return replace(d, stage="right " + d.stage[5:])
    return d


def _right_part(A1, E1, r, tol, Q, Z, accumulate, log):
    """The right staircase of a pencil in standard form (:func:`standard_form`, rank ``r``):
    ``(blocks, i0, j0, nE, A, E)`` as :func:`right_staircase` with the working arrays."""
    m, n = A1.shape
    if not accumulate and m == r and n - r == 1 and r >= HESSENBERG_FROM:
        return _single_column_chain(A1, E1, tol, log)
    blocks, i0, j0, nE = right_staircase(
        A1, E1, 0, 0, n - r, r, tol, Q, Z, full=accumulate, log=log
    )
    return blocks, i0, j0, nE, A1, E1


def _left_ranks(saved, r, tol, rblocks, p):
    """Ranks of the left staircase steps from the right staircase of ``J (A, E)' J``.

    ``saved`` is the standard form ``(A1, E1)`` of ``(A, E)`` (of rank ``r``), whose
    pertranspose is a standard form of the pertransposed pencil; None when ``E`` has no
    null column (then the right staircase did nothing, and the left staircase of the
    remainder is this staircase already).

    Returns ``(ranks, decisions)``: ``ranks`` is ``None`` when that staircase disagrees
    with ``rblocks`` on the infinite divisors or on the number of left blocks (then the
    left staircase decides itself); ``decisions`` are the rank decisions of the
    pertransposed staircase on the left structure (named for ``sE - A``).
    """
    if saved is None:
        return None, []
    log = []
    PA, PE = pertranspose(saved[0]), pertranspose(saved[1])
    blocks = _right_part(PA, PE, r, tol, None, None, False, log)[0]
    decisions = [_swap_side(d) for d in log]
    if infinite_divisors_from(blocks) != infinite_divisors_from(rblocks):
        return None, decisions
    left = right_indices_from(blocks)
    if len(left) != p:
        return None, decisions
    kmax = max(left, default=0)
    return [sum(1 for k in left if k >= i) for i in range(1, kmax + 1)], decisions


def right_indices_from(blocks):
    """Right Kronecker indices from the right staircase dimensions."""
    out = []
    for i, (nu, mu) in enumerate(blocks):
        out.extend([i] * (mu - nu))
    return tuple(sorted(out))


def infinite_divisors_from(blocks):
    """Orders of the infinite elementary divisors from the right staircase dimensions."""
    out = []
    for i, (nu, _mu) in enumerate(blocks):
        mu_next = blocks[i + 1][1] if i + 1 < len(blocks) else 0
        out.extend([i + 1] * (nu - mu_next))
    return tuple(sorted(out))
