"""Tilting the null spaces of ``E`` before the first decision of the staircase (private).

After the standard form (:func:`descriptor.pencil._staircase.standard_form`) of ``sE - A``::

    Q' E Z = [[0, Et], [0, 0]],      Q' A Z = [[B, At], [D, C]]

the first staircase decision is the rank of ``D``, the block of ``A`` on the null spaces of
``E``.  These null spaces are the exact ones of the data, and they are sensitive to its
rounding: a perturbation ``dE`` of ``E`` moves them by about ``||dE|| / sigma_min(Et)``, and
``D`` by about ``||C Et^-1|| ||dE||`` (columns) or ``||dE|| ||Et^-1 B||`` (rows).  When ``E``
keeps a small singular value (a fast finite mode, ``1e-6 x' = -x``), a ``D`` that is zero in
the exact pencil (a Jordan chain at infinity of order >= 2) is computed as rounding noise
``eps ||E|| ||C Et^-1||``, far above the threshold: the chain is cut to index 1 and an
eigenvalue ``~ 1 / noise`` appears (the pencil ``N_2 (+) (-1, 1e-6)`` of the tests: ``D =
2e-11`` at the threshold ``8e-14``; SLICOT AG08BD does the same).

The rank of ``D`` at the threshold ``t`` should count only what no perturbation of the data
of norm ``<= t`` removes.  Tilting the null columns by ``X`` (the orthonormalized columns of
``[I; X]``) and the null rows by ``Y`` changes ``D`` to ``D + C X + Y B + O(X^2, Y^2)`` at the
price of the blocks ``Et X`` and ``Y Et`` of ``E``, which are then dropped.  With ``W = Et X``
and the SVD ``C Et^-1 = U diag(g) V'``, ``U' D`` changes by ``diag(g) V' W``: its row ``i``
by ``g_i`` times a perturbation of norm ``||W||``.  So the decision is taken on the
*weighted* block ``Dh = diag(1 / max(1, g_i)) U' D`` (a perturbation of ``A`` moves it by
as much as one of ``E`` does): its singular values ``<= t`` are removed by the tilt ``W``
that cancels them, ``X = Et^-1 V W`` (the rows ``Y Et = W'`` likewise, with ``Et^-1 B``),
the tilt is applied as an orthogonal transformation, ``Et`` is made triangular again, and
the tilt is kept only when the dropped block of ``E`` is at most ``t`` and ``D`` then has
the weighted rank.  The result is the exact reduction of a pencil within about ``t`` of the
data.  Columns or rows are tried, then the other side.  The weighted singular values are
recorded as a :class:`~descriptor.pencil.decisions.RankDecision` (stage ``"tilt of the
null spaces of E"``, the cost of the tilt counted as a dropped value), so that plateaus and
fragility see them.  Without small singular values of ``Et`` (``g <= 1``, the common case)
the weights are 1, the cheap test on ``||C|| + ||B||`` over ``sigma_min(Et)`` returns at
once and nothing is done or recorded.

The same tilt is applied before the block ``D`` of every later step of the right staircase
(:func:`descriptor.pencil._staircase.right_staircase`), whose remaining pencil is again in
standard form: there the rounding of the steps before is what the small singular values
of ``Et`` amplify (a chain of order 3 next to the fast mode).

References
----------
P. Van Dooren, "The computation of Kronecker's canonical form of a singular pencil",
Linear Algebra Appl. 27 (1979) 103-140 (the staircase and its backward error).
G. W. Stewart, "Error and perturbation bounds for subspaces associated with certain
eigenvalue problems", SIAM Review 15 (1973) 727-764 (the sensitivity of the null spaces).
"""

import math
from dataclasses import replace

import numpy as np
import scipy.linalg as sla
from scipy.linalg.lapack import dtrcon

from ..tolerance import svd, svd_values
from .decisions import FLIP_FACTOR, decide

__all__ = ["tilt_null_spaces"]

STAGE = "tilt of the null spaces of E"


def _column_tilt(T, F, k, r, X):
    """Null columns ``[I; X]`` (orthonormalized) of the trailing pencil ``(T, F)``, ``Et``
    triangular again: ``(T Zc, F Zc, Zc, cost)`` with the dropped block zeroed."""
    M = np.eye(k + r)
    M[k:, :k] = X
    M[:k, k:] = -X.T
    Zc = np.linalg.qr(M)[0]
    F = F @ Zc
    cost = float(svd_values(F[:, :k])[0])
    F[:, :k] = 0.0
    Rg, Qr = sla.rq(F[:r, k:], check_finite=False)
    Zc[:, k:] = Zc[:, k:] @ Qr.T
    F[:, k:] = F[:, k:] @ Qr.T
    F[:r, k:] = np.triu(Rg)
    return T @ Zc, F, Zc, cost


def _row_tilt(T, F, k, r, Y):
    """Null rows ``[Y, I]`` (orthonormalized) of the trailing pencil ``(T, F)``, ``Et``
    triangular again: ``(Qc T, Qc F, Qc, cost)`` with the dropped block zeroed."""
    p = T.shape[0] - r
    M = np.eye(r + p)
    M[r:, :r] = -Y
    M[:r, r:] = Y.T
    Qc = np.linalg.qr(M)[0].T
    F = Qc @ F
    cost = float(svd_values(F[r:, :])[0])
    F[r:, :] = 0.0
    Qr, Rg = sla.qr(F[:r, k:], check_finite=False)
    Qc[:r] = Qr.T @ Qc[:r]
    F[:r] = Qr.T @ F[:r]
    F[:r, k:] = np.triu(Rg)
    return Qc @ T, F, Qc, cost


def _weighted(D, G, side):
    """``(Dh, basis, g)``: ``D`` in the singular basis of ``G`` on ``side`` (``"columns"``:
    ``G = C Et^-1``, left basis; ``"rows"``: ``G = Et^-1 B``, right basis), each row
    (column) divided by ``max(1, g_i)``: a perturbation of ``E`` of norm ``w`` changes it
    by at most about ``w`` (first order), as a perturbation of ``A`` does."""
    if side == "columns":
        U, g, Vt = svd(G, full_matrices=True)
        gg = np.zeros(U.shape[0])
        gg[: g.size] = g
        Dh = (U.T @ D) / np.maximum(1.0, gg)[:, None]
        return Dh, (U, Vt), gg
    U, g, Vt = svd(G, full_matrices=True)
    gg = np.zeros(Vt.shape[0])
    gg[: g.size] = g
    Dh = (D @ Vt.T) / np.maximum(1.0, gg)[None, :]
    return Dh, (U, Vt), gg


def _try_side(T, F, Et, D, G, side, k, r, tol, sD):
    """The tilt on ``side`` that drops the weighted singular values ``<= tol``: ``(ranks,
    weighted values, result or None)`` with ``result = (T1, F1, M, cost)``.  A tilt that
    keeps the rank of ``D`` is tried only to remove dropped values near the threshold
    (above ``tol / FLIP_FACTOR``: their zeroing is a perturbation of ``A`` of that size,
    which the next steps would see), and taken only when it makes them smaller."""
    above = int(np.count_nonzero(sD > tol))
    dropped = float(sD[above]) if above < sD.size else 0.0
    Dh, (U, Vt), g = _weighted(D, G, side)
    Us, sh, Vs = svd(Dh, full_matrices=False)
    rho = int(np.count_nonzero(sh > tol))
    if rho > above or (rho == above and dropped <= tol / FLIP_FACTOR):
        return rho, sh, None
    low = Dh - (Us[:, :rho] * sh[:rho]) @ Vs[:rho]
    big = g >= 1.0
    if side == "columns":
        dD = -low * np.maximum(1.0, g)[:, None]  # in the basis U: U' dD
        Wt = np.zeros((Vt.shape[0], D.shape[1]))
        q = min(g.size, Vt.shape[0])
        Wt[:q][big[:q]] = dD[:q][big[:q]] / g[:q][big[:q], None]
        X = sla.solve_triangular(Et, Vt.T @ Wt, check_finite=False)
        out = _column_tilt(T, F.copy(), k, r, X)
    else:
        dD = -low * np.maximum(1.0, g)[None, :]  # dD V
        Wt = np.zeros((D.shape[0], U.shape[0]))
        q = min(g.size, U.shape[0])
        Wt[:, :q][:, big[:q]] = dD[:, :q][:, big[:q]] / g[:q][None, big[:q]]
        Y = sla.solve_triangular(Et, (Wt @ U.T).T, trans="T", check_finite=False).T
        out = _row_tilt(T, F.copy(), k, r, Y)
    if not np.all(np.isfinite(out[0])):
        return rho, sh, None
    s1 = svd_values(out[0][r:, :k])
    left = int(np.count_nonzero(s1 > tol))
    if left != rho or (rho == above and (s1[rho] if rho < s1.size else 0.0) >= dropped):
        return rho, sh, None
    return rho, sh, out


def tilt_null_spaces(A, E, Q, Z, i0, j0, mB, nE, tol, *, full=True, smin=None, log=None, step=0):
    """Tilt the null spaces of ``E`` of the trailing pencil ``(A[i0:, j0:], E[i0:, j0:])``
    in standard form (``mB`` ``E``-null columns first, ``nE`` ``E``-rows with ``Et``
    upper triangular) to remove the directions of ``D = A[i0+nE:, j0:j0+mB]`` that a
    perturbation of ``E`` of norm ``<= tol`` removes (see the module docstring).

    ``A``, ``E`` are overwritten (with ``full``, also the rows above ``i0``; ``Q``, ``Z``
    accumulate the transformations when given).  The weighted decision is recorded in
    ``log`` with the step ``step``.  ``smin`` (a lower bound of the smallest singular value
    of ``Et``, when known) gives a cheap test of whether a tilt can matter.  Returns True
    when a tilt was taken.
    """
    m, n = A.shape
    k, r = mB, nE
    p = m - i0 - nE
    if r == 0 or k == 0 or p == 0:
        return False
    taken = False
    for _ in range(2):  # columns or rows, then possibly the other side
        T = A[i0:, j0:]
        D = T[r:, :k]
        sD = svd_values(D)
        if not np.any(sD > tol / FLIP_FACTOR):
            return taken
        B, C, Et = T[:r, :k], T[r:, k:], E[i0 : i0 + r, j0 + k :]
        if smin is not None and not taken and 0 < smin < math.inf:
            low = smin
        else:
            # a lower bound of sigma_min(Et) from the 1-norm estimate of ||Et^-1|| (dtrcon)
            rcond, info = dtrcon(Et, norm="1", uplo="U", diag="N")
            low = rcond * np.abs(Et).sum(axis=0).max() / (10.0 * math.sqrt(r))
            low = low if info == 0 and low > 0 else 0.0
        if low > 0:
            bound = (np.linalg.norm(C) + np.linalg.norm(B)) / low
            if not np.any((sD > tol / FLIP_FACTOR) & (sD <= tol * (1.0 + bound))):
                return taken
        Gc = sla.solve_triangular(Et, C.T, trans="T", check_finite=False).T  # C Et^-1
        Gb = sla.solve_triangular(Et, B, check_finite=False)  # Et^-1 B
        if not (np.all(np.isfinite(Gc)) and np.all(np.isfinite(Gb))):
            return taken
        F = E[i0:, j0:]
        tries = [(side, *_try_side(T, F, Et, D, G, side, k, r, tol, sD))
                 for side, G in (("columns", Gc), ("rows", Gb))]  # fmt: skip
        ok = [t for t in tries if t[3] is not None and t[3][3] <= tol]
        if not ok:
            if log is not None:
                sh = min(tries, key=lambda t: t[1])[2]
                log.append(decide(sh, tol, STAGE, step)[1])
            return taken
        side, rho, sh, (T1, F1, M, cost) = min(ok, key=lambda t: (t[1], t[3][3]))
        if side == "columns":
            r0 = 0 if full else i0
            if r0 < i0:
                A[r0:i0, j0:] = A[r0:i0, j0:] @ M
                E[r0:i0, j0:] = E[r0:i0, j0:] @ M
            if Z is not None:
                Z[:, j0:] = Z[:, j0:] @ M
        elif Q is not None:
            Q[:, i0:] = Q[:, i0:] @ M.T
        A[i0:, j0:] = T1
        E[i0:, j0:] = F1
        if log is not None:
            d = decide(sh, tol, STAGE, step)[1]
            log.append(replace(d, largest_dropped=max(d.largest_dropped, cost)))
        taken = True
    return taken
