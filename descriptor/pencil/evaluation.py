"""Evaluation of a transfer matrix on a real generalized Schur form (shared kernel of
:meth:`descriptor.DescriptorStateSpace.__call__`).

With ``Q^T A Z = T_A`` (quasi-upper triangular) and ``Q^T E Z = T_E`` (upper triangular),
``G(x) = (C Z) (x T_E - T_A)^{-1} (Q^T B) + D``: :func:`shifted_schur_solve` solves the
block triangular systems for all points at once by a vectorised, blocked back substitution
(``O(n^2 m)`` per point, backward stable, no inverse formed), and
:func:`diagonal_blocks` lists the 1 x 1 and 2 x 2 diagonal blocks of ``T_A``.

References
----------
C. B. Moler and G. W. Stewart, "An algorithm for generalized matrix eigenvalue problems",
SIAM J. Numer. Anal. 10 (1973) 241-256.
"""

import numpy as np
import scipy.linalg as sla

from ..tolerance import default_rtol
from ._scaling import log_balance

__all__ = ["diagonal_blocks", "schur_form", "shifted_schur_solve", "transfer_at"]

_PANEL = 32  # rows per panel of the blocked back substitution


def diagonal_blocks(TA):
    """The diagonal blocks ``(first row, size)`` of a real quasi-upper triangular ``TA``
    (size 2 where the subdiagonal entry is nonzero, else 1)."""
    n = TA.shape[0]
    blocks, i = [], 0
    while i < n:
        size = 2 if i + 1 < n and TA[i + 1, i] != 0 else 1
        blocks.append((i, size))
        i += size
    return tuple(blocks)


def _panels(blocks, size=_PANEL):
    """Group consecutive diagonal blocks into panels of about ``size`` rows."""
    panels, current, rows = [], [], 0
    for block in blocks:
        current.append(block)
        rows += block[1]
        if rows >= size:
            panels.append(tuple(current))
            current, rows = [], 0
    if current:
        panels.append(tuple(current))
    return panels


def _couple(TA, TE, rows, cols, X, x, rhs):
    """``rhs -= (x TE[rows, cols] - TA[rows, cols]) X[cols]`` over all points at once.

    One real matrix product (complex data seen as pairs of reals) of the stacked
    ``[TE; TA]`` rows with the solved unknowns.
    """
    (r0, r1), (c0, c1) = rows, cols
    if c1 <= c0:
        return
    m, npts = X.shape[1:]
    tail = X[c0:c1].reshape(c1 - c0, m * npts).view(float)
    W = np.vstack([TE[r0:r1, c0:c1], TA[r0:r1, c0:c1]])
    prod = (W @ tail).view(complex).reshape(2, r1 - r0, m, npts)
    rhs -= x * prod[0] - prod[1]


def shifted_schur_solve(TA, TE, blocks, R, x, level):
    """Solve ``(x_k TE - TA) X_k = R`` for all points ``x_k`` at once.

    ``(TA, TE)`` is a real generalized Schur form (``TA`` quasi-upper triangular with the
    diagonal ``blocks`` of size 1 or 2, ``TE`` upper triangular), ``R`` is real (n x m),
    ``x`` complex (npts,).  Blocked back substitution from the bottom: for each panel of
    about 32 rows the coupling with the rows already solved is one real matrix product over
    all points and columns (BLAS 3), then the panel's 1 x 1 and 2 x 2 diagonal blocks are
    solved in turn, a 2 x 2 block by Gaussian elimination with partial pivoting.  A pivot
    of modulus at most ``level`` (per point) marks the point singular.

    Returns
    -------
    X : (n, m, npts) complex ndarray
    singular : (npts,) bool ndarray
    """
    n, m = R.shape
    npts = x.size
    X = np.empty((n, m, npts), dtype=complex)
    singular = np.zeros(npts, dtype=bool)
    for panel in reversed(_panels(blocks)):
        p0 = panel[0][0]
        p1 = panel[-1][0] + panel[-1][1]
        rhs_panel = np.broadcast_to(R[p0:p1, :, None], (p1 - p0, m, npts)).astype(complex)
        _couple(TA, TE, (p0, p1), (p1, n), X, x, rhs_panel)
        for r0, size in reversed(panel):
            r1 = r0 + size
            rhs = rhs_panel[r0 - p0 : r1 - p0]
            _couple(TA, TE, (r0, r1), (r1, p1), X, x, rhs)
            if size == 1:
                d = x * TE[r0, r0] - TA[r0, r0]
                bad = np.abs(d) <= level
                X[r0] = rhs[0] / np.where(bad, 1.0, d)
            else:
                i, j = r0, r0 + 1
                a11, a12 = x * TE[i, i] - TA[i, i], x * TE[i, j] - TA[i, j]
                a21, a22 = x * TE[j, i] - TA[j, i], x * TE[j, j] - TA[j, j]
                swap = np.abs(a21) > np.abs(a11)
                p11, p12 = np.where(swap, a21, a11), np.where(swap, a22, a12)
                q21, q22 = np.where(swap, a11, a21), np.where(swap, a12, a22)
                top = np.where(swap, rhs[1], rhs[0])
                bottom = np.where(swap, rhs[0], rhs[1])
                bad1 = np.abs(p11) <= level
                p11 = np.where(bad1, 1.0, p11)
                ell = q21 / p11
                u22 = q22 - ell * p12
                bad2 = np.abs(u22) <= level
                bad = bad1 | bad2
                X[j] = (bottom - ell * top) / np.where(bad2, 1.0, u22)
                X[i] = (top - p12 * X[j]) / p11
            singular |= bad
    return X, singular


def schur_form(A, E, B, C, balanced=False):
    """``(T_A, T_E, Q^T Dl B, C Dr Z, blocks, ||A_b||_1, ||E_b||_1)``: the real generalized
    Schur form of ``(A_b, E_b) = (Dl A Dr, Dl E Dr)`` with ``G(x) = (C Dr Z)
    (x T_E - T_A)^{-1} (Q^T Dl B) + D``.

    ``Dl = Dr = I`` unless ``balanced``: then powers of two from Ward's least squares on the
    logarithms of the entries of ``A`` and ``E``
    (:func:`~descriptor.pencil._scaling.log_balance`), leaving out the entries at the
    rounding level of their matrix (``default_rtol(n)`` times its largest).  A diagonal
    change of the units of the states or of the equations gives (up to the rounding to
    powers of two) the same balanced pencil, so a singularity test on it does not depend
    on those units.  It is not the default: the rounding noise that a reduction leaves in a
    realization (a minimal realization in staircase form) can be magnified by the
    balancing far beyond the accuracy of the values (errors of order 1 were measured).
    """
    n = A.shape[0]
    dl = dr = np.ones(n)
    if balanced:
        r, c, _ = log_balance(n, n, [(E, 0, 0, None), (A, 0, 0, None)], noise=default_rtol(n))
        dl, dr = np.exp2(np.round(r)), np.exp2(np.round(c))
    Ab = (dl[:, None] * A) * dr
    Eb = (dl[:, None] * E) * dr
    TA, TE, Q, Z = sla.qz(Ab, Eb, output="real")
    return (
        TA,
        TE,
        Q.T @ (dl[:, None] * B),
        (C * dr) @ Z,
        diagonal_blocks(TA),
        np.linalg.norm(Ab, 1),
        np.linalg.norm(Eb, 1),
    )


def transfer_at(schur, D, x):
    """``(G(x_k), singular)`` for a 1-D complex array ``x`` from a :func:`schur_form`:
    values of shape ``(p, m, len(x))``, and which points are poles by the threshold
    ``default_rtol(n) (|x| ||E_b||_1 + ||A_b||_1)`` on the pivots."""
    TA, TE, Bt, Ct, blocks, normA, normE = schur
    n, m = Bt.shape
    p = Ct.shape[0]
    level = default_rtol(n) * (np.abs(x) * normE + normA)
    X, singular = shifted_schur_solve(TA, TE, blocks, Bt, x, level)
    Xr = X.reshape(n, m * x.size)
    out = (Ct @ Xr.view(float)).view(complex).reshape(p, m, x.size) + D[:, :, None]
    return out, singular
