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
(``W' = Y Et``) the cheapest tilt that removes the singular directions ``D_J = U_J S_J V_J'``
of ``D`` is ``W = -(C Et^-1)^+ D_J`` (or ``W' = -D_J (Et^-1 B)^+``): when its norm is at most
``t`` those directions are dropped like any singular value below the threshold, the
transformation is orthogonal and the result is the exact reduction of a pencil within ``t``
of the data.  The tilt is recorded as a :class:`~descriptor.pencil.decisions.RankDecision`
(stage ``"tilt of the null spaces of E"``: the cost of the tilt taken as the largest
dropped value, the cost of the one refused as the smallest kept), so that plateaus and
fragility see it.  Without small singular values of ``Et`` the window ``(t, t (1 + ||C
Et^-1|| + ||Et^-1 B||)]`` is empty and nothing is done.

References
----------
P. Van Dooren, "The computation of Kronecker's canonical form of a singular pencil",
Linear Algebra Appl. 27 (1979) 103-140 (the staircase and its backward error).
G. W. Stewart, "Error and perturbation bounds for subspaces associated with certain
eigenvalue problems", SIAM Review 15 (1973) 727-764 (the sensitivity of the null spaces).
"""

import math

import numpy as np
import scipy.linalg as sla

from ..tolerance import svd, svd_values
from .decisions import RankDecision

__all__ = ["tilt_null_spaces"]

STAGE = "tilt of the null spaces of E"


def _column_tilt(A1, E1, Z, r, X):
    """Null columns ``[I; X]`` (orthonormalized), ``Et`` triangular again; the cost."""
    m, n = A1.shape
    k = n - r
    M = np.eye(n)
    M[k:, :k] = X
    M[:k, k:] = -X.T
    Zt = np.linalg.qr(M)[0]
    A1 = A1 @ Zt
    E1 = E1 @ Zt
    cost = float(svd_values(E1[:, :k])[0])
    E1[:, :k] = 0.0
    Rg, Qr = sla.rq(E1[:r, k:], check_finite=False)
    E1[:r, k:] = np.triu(Rg)
    A1[:, k:] = A1[:, k:] @ Qr.T
    if Z is not None:
        Z = Z @ Zt
        Z[:, k:] = Z[:, k:] @ Qr.T
    return A1, E1, Z, cost


def _row_tilt(A1, E1, Q, r, Y):
    """Null rows ``[Y, I]`` (orthonormalized), ``Et`` triangular again; the cost."""
    m, n = A1.shape
    k = n - r
    M = np.eye(m)
    M[r:, :r] = -Y
    M[:r, r:] = Y.T
    Qt = np.linalg.qr(M)[0]
    A1 = Qt.T @ A1
    E1 = Qt.T @ E1
    cost = float(svd_values(E1[r:, :])[0])
    E1[r:, :] = 0.0
    Qr, Rg = sla.qr(E1[:r, k:], check_finite=False)
    E1[:r, k:] = np.triu(Rg)
    A1[:r] = Qr.T @ A1[:r]
    if Q is not None:
        Q = Q @ Qt
        Q[:, :r] = Q[:, :r] @ Qr
    return A1, E1, Q, cost


def tilt_null_spaces(A1, E1, Q, Z, r, tol, svals=None, log=None):
    """The standard form ``(A1, E1, Q, Z)`` of rank ``r`` with the null spaces of ``E``
    tilted to remove the directions of ``D = A1[r:, :n-r]`` that a perturbation of ``E``
    of norm ``<= tol`` removes (see the module docstring); the input unchanged when there
    are none.  A tilt (taken or refused) is recorded in ``log``.
    """
    m, n = A1.shape
    k, p = n - r, m - r
    if r == 0 or k == 0 or p == 0:
        return A1, E1, Q, Z
    D = A1[r:, :k]
    sD = svd_values(D)
    above = int(np.count_nonzero(sD > tol))
    if above == 0:
        return A1, E1, Q, Z
    B, C, Et = A1[:r, :k], A1[r:, k:], E1[:r, k:]
    if svals is not None and svals.size >= r and svals[r - 1] > 0:
        # a cheap bound of the reach ||C Et^-1|| + ||Et^-1 B|| (Frobenius >= spectral)
        bound = (np.linalg.norm(C) + np.linalg.norm(B)) / svals[r - 1]
        if not np.any((sD > tol) & (sD <= tol * (1.0 + bound))):
            return A1, E1, Q, Z
    Gc = sla.solve_triangular(Et, C.T, trans="T", check_finite=False).T  # C Et^-1
    Gb = sla.solve_triangular(Et, B, check_finite=False)  # Et^-1 B
    if not (np.all(np.isfinite(Gc)) and np.all(np.isfinite(Gb))):
        return A1, E1, Q, Z
    reach = tol * (1.0 + np.linalg.norm(Gc, 2) + np.linalg.norm(Gb, 2))
    cand = int(np.count_nonzero((sD > tol) & (sD <= reach)))
    if cand == 0:
        return A1, E1, Q, Z
    U, s, Vt = svd(D, full_matrices=False)
    refused = math.inf
    for j in range(cand, 0, -1):  # drop the j smallest kept directions
        J = slice(above - j, above)
        DJ = (U[:, J] * s[J]) @ Vt[J]
        best = None
        for side in ("columns", "rows"):
            if side == "columns":
                W = -np.linalg.lstsq(Gc, DJ, rcond=None)[0]
                X = sla.solve_triangular(Et, W, check_finite=False)
                out = _column_tilt(A1, E1, Z, r, X)
                out = (out[0], out[1], Q, out[2], out[3])
            else:
                Wp = -np.linalg.lstsq(Gb.T, DJ.T, rcond=None)[0].T
                Y = sla.solve_triangular(Et, Wp.T, trans="T", check_finite=False).T
                out = _row_tilt(A1, E1, Q, r, Y)
                out = (out[0], out[1], out[2], Z, out[3])
            if not np.all(np.isfinite(out[0])):
                continue
            left = int(np.count_nonzero(svd_values(out[0][r:, :k]) > tol))
            if left == above - j and (best is None or out[4] < best[4]):
                best = out
        if best is not None and best[4] <= tol:
            if log is not None:
                log.append(RankDecision(STAGE, 0, float(tol), cand - j, cand, refused, best[4]))
            return best[0], best[1], best[2], best[3]
        if best is not None:
            refused = min(refused, best[4])
    if log is not None and math.isfinite(refused):
        log.append(RankDecision(STAGE, 0, float(tol), cand, cand, refused, 0.0))
    return A1, E1, Q, Z
