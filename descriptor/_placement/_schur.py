"""Varga's Schur method for pole assignment, on a pencil with nonsingular ``E``.

The generalized real Schur form ``Q' (A - B F) Z = S``, ``Q' E Z = T`` (quasi-triangular
``S``, triangular ``T``) is updated one diagonal block at a time: a feedback ``f Z_k'``
acting on the last one or two columns changes only the last block column of ``S``, so the
form stays quasi-triangular and the eigenvalues of the last block ``(S_kk - b f, T_kk)``
(``b`` the last rows of ``Q' B``) become the chosen ones; the block is then moved to the
top by the generalized reordering (LAPACK ``dtgexc``) and the next unassigned block comes
last.  Every eigenvalue is assigned by a rank-one or rank-two update of minimum (or near
minimum) norm, in any multiplicity: eigenvector methods are not involved.  A complex pair
needs a 2 x 2 block: two trailing real eigenvalues are merged into one when necessary.

References
----------
A. Varga, "A Schur method for pole assignment", IEEE Trans. Autom. Control 26 (1981)
517-519 (SLICOT SB01BD).
A. Varga, "On stabilization methods of descriptor systems", Systems & Control Letters 24
(1995) 133-138 (the generalized Schur form version).
"""

import numpy as np
import scipy.linalg as sla
from scipy.linalg import lapack

from ..tolerance import EPS

__all__ = ["SchurBreakdown", "schur_place"]


class SchurBreakdown(Exception):
    """A block that the Schur method cannot move (numerically uncontrollable)."""


def _place_1(a, bhat, lam):
    """Minimum-norm ``f`` (m x 1) with ``a - bhat f = lam`` (``bhat`` a 1 x m row)."""
    nb = float(bhat @ bhat)
    return (bhat.reshape(-1, 1) * (a - lam)) / nb


def _place_2(Ahat, Bhat, s, p):
    """``f`` (m x 2) with ``trace(Ahat - Bhat f) = s`` and ``det(Ahat - Bhat f) = p``.

    In singular value coordinates of ``Bhat = U diag(b1, b2) V'`` the closed-loop matrix is
    ``M = U' Ahat U - diag(b1, b2) g``.  Rank one: ``g`` (first row only) is unique.  Rank
    two: the diagonal of ``M`` is fixed by the minimum-norm trace correction, and the
    off-diagonal pair ``m12 = r``, ``m21 = c / r`` (``c = m11 m22 - p``) minimises
    ``(r - a12)^2 / b1^2 + (c / r - a21)^2 / b2^2``, a quartic in ``r``.
    """
    m = Bhat.shape[1]
    U, bs, Vt = sla.svd(Bhat, full_matrices=True)
    b1 = bs[0]
    b2 = bs[1] if bs.size > 1 else 0.0
    A1 = U.T @ Ahat @ U
    a11, a12, a21, a22 = A1[0, 0], A1[0, 1], A1[1, 0], A1[1, 1]
    g = np.zeros((m, 2))
    scale = np.linalg.norm(A1) + abs(s) + np.sqrt(abs(p))
    rank2 = b2 > 1e-8 * b1
    done = False
    if rank2:
        z = (a11 + a22 - s) / (b1 * b1 + b2 * b2)
        m11, m22 = a11 - b1 * b1 * z, a22 - b2 * b2 * z
        c = m11 * m22 - p
        cands = []
        if c == 0.0:
            cands = [(a12, 0.0), (0.0, a21)]
        else:
            roots = np.roots([b2 * b2, -b2 * b2 * a12, 0.0, c * a21 * b1 * b1, -c * c * b1 * b1])
            for r in roots:
                if abs(r.imag) <= 1e-8 * max(abs(r), 1e-300) and r.real != 0.0:
                    cands.append((r.real, c / r.real))
        if cands:
            m12, m21 = min(
                cands, key=lambda t: (t[0] - a12) ** 2 / b1**2 + (t[1] - a21) ** 2 / b2**2
            )
            g[0, 0] = b1 * z
            g[1, 1] = b2 * z
            g[0, 1] = (a12 - m12) / b1
            g[1, 0] = (a21 - m21) / b2
            done = True
    if not done:
        if abs(a21) <= 100 * EPS * scale or b1 <= 0:
            raise SchurBreakdown("2 x 2 block not controllable through one input direction")
        g1 = (a11 + a22 - s) / b1
        g[0, 0] = g1
        g[0, 1] = (a12 - ((a11 - b1 * g1) * a22 - p) / a21) / b1
    return Vt.T @ g @ U.T


def _tgexc(S, T, Q, Z, ifst, ilst):
    """Move the block at (1-based) row ``ifst`` to ``ilst`` (LAPACK dtgexc)."""
    S, T, Q, Z, _, info = lapack.dtgexc(S, T, Q, Z, ifst, ilst)
    if info != 0:
        raise SchurBreakdown(f"generalized Schur reordering failed (dtgexc info={info})")
    return S, T, Q, Z


def _standardize(S, T, Q, Z, k):
    """Restore the canonical generalized real Schur form of the trailing 2 x 2 block."""
    Sb, Tb, Qs, Zs = sla.qz(S[k:, k:], T[k:, k:], output="real")
    S[k:, :k] = 0.0
    S[k:, k:] = 0.0
    S[:k, k:] = S[:k, k:] @ Zs
    T[:k, k:] = T[:k, k:] @ Zs
    S[k:, k:] = Sb
    T[k:, k:] = Tb
    T[k + 1, k] = 0.0
    Q[:, k:] = Q[:, k:] @ Qs
    Z[:, k:] = Z[:, k:] @ Zs
    return S, T, Q, Z


def _nearest(values, target, count=1):
    order = np.argsort(np.abs(np.asarray(values) - target))
    return [int(i) for i in order[:count]]


def schur_place(A, E, B, poles):
    """Feedback ``F`` (m x n) such that the pencil ``s E - (A - B F)`` has the given poles.

    ``E`` must be nonsingular and ``(A, E, B)`` controllable (decided before, with the rank
    threshold of the problem); ``poles`` a self-conjugate set of ``n`` complex numbers (any
    multiplicities).  Feedback preserves controllability, but intermediate gains can make
    the rows ``b`` of ``Q' B`` small, so a block counts as uncontrollable here only when
    ``||b|| <= eps ||B||``.

    Raises
    ------
    SchurBreakdown
        If a numerically uncontrollable block is met.
    """
    n, m = B.shape
    F = np.zeros((m, n))
    if n == 0:
        return F
    S, T, Q, Z = sla.qz(A, E, output="real")
    S, T, Q, Z = (np.asfortranarray(M) for M in (S, T, Q, Z))
    reals = [float(p.real) for p in poles if p.imag == 0]
    pairs = [complex(p) for p in poles if p.imag > 0]
    bnorm = max(np.linalg.norm(B), np.finfo(float).tiny)
    nlow = 0
    while nlow < n:
        ib = 2 if (n - 2 >= nlow and S[n - 1, n - 2] != 0.0) else 1
        simple = True
        if ib == 1 and not reals:
            if n - 2 < nlow:
                raise SchurBreakdown("a complex pair is left for a single real eigenvalue")
            if n - 3 >= nlow and S[n - 2, n - 3] != 0.0:
                S, T, Q, Z = _tgexc(S, T, Q, Z, n, n - 2)
            else:
                simple = False
            ib = 2
        k = n - ib
        Bt = Q.T @ B
        b = Bt[k:, :]
        if np.linalg.norm(b) <= EPS * bnorm:
            raise SchurBreakdown("an uncontrollable eigenvalue reached the last position")
        Sb, Tb = S[k:, k:], T[k:, k:]
        if ib == 1:
            open_loop = Sb[0, 0] / Tb[0, 0]
            i = _nearest(reals, open_loop)[0]
            lam = reals.pop(i)
            f = _place_1(Sb[0, 0] / Tb[0, 0], b[0] / Tb[0, 0], lam)
        else:
            w = sla.eigvals(Sb, Tb)
            centre = complex(np.mean(w))
            if simple and not pairs:
                idx = sorted(_nearest(reals, centre.real, 2), reverse=True)
                l1, l2 = reals.pop(idx[0]), reals.pop(idx[1])
                s_, p_ = l1 + l2, l1 * l2
            else:
                if not pairs:
                    raise SchurBreakdown("no complex pair left for a merged 2 x 2 block")
                i = _nearest(pairs, centre)[0]
                lam = pairs.pop(i)
                s_, p_ = 2.0 * lam.real, abs(lam) ** 2
            Ahat = np.linalg.solve(Tb, Sb)
            Bhat = np.linalg.solve(Tb, b)
            f = _place_2(Ahat, Bhat, s_, p_)
        F += f @ Z[:, k:].T
        S[:, k:] -= Bt @ f
        if ib == 2:
            S, T, Q, Z = _standardize(S, T, Q, Z, k)
        if nlow + ib < n:
            if ib == 2 and S[n - 1, n - 2] == 0.0:
                S, T, Q, Z = _tgexc(S, T, Q, Z, n - 1, nlow + 1)
                S, T, Q, Z = _tgexc(S, T, Q, Z, n, nlow + 2)
            else:
                S, T, Q, Z = _tgexc(S, T, Q, Z, k + 1, nlow + 1)
        nlow += ib
    return F
