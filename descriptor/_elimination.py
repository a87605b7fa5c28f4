"""Orthogonal elimination of the algebraic part of an index <= 1 system (private).

One kernel for :func:`descriptor.to_ss` (the equal ``StateSpace`` of an impulse-free system)
and for the time responses (the slow/fast decoupling of :mod:`descriptor.timeresp._decoupling`).

With the SVD ``E = U diag(S, 0) V^T`` (rank ``r`` decided with the threshold of the problem)
and the coordinates ``U^T A V = [[A11, A12], [A21, A22]]``, ``U^T B = [B1; B2]``,
``x = V1 x1 + V2 x2``, the system ``E x' = A x + B u`` reads

.. math::

    S x_1' = A_{11} x_1 + A_{12} x_2 + B_1 u, \\qquad 0 = A_{21} x_1 + A_{22} x_2 + B_2 u .

It has index <= 1 exactly when ``A22`` is nonsingular (rank decided with the same
threshold; ``r = n`` included).  Then ``x2 = -(XA x1 + XB u)`` with
``[XA, XB] = A22^{-1} [A21, B2]`` and

.. math::

    S x_1' = (A_{11} - A_{12} X_A) x_1 + (B_1 - A_{12} X_B) u, \\qquad
    x = (V_1 - V_2 X_A) x_1 - V_2 X_B u .

Only orthogonal transformations and one solve with the algebraic block ``A22`` are used.
The coordinates are the SVD coordinate form of SLICOT TG01ED; the elimination of the
algebraic variables of an impulse-free system is classical (L. Dai, *Singular Control
Systems*, LNCIS 118, Springer, 1989).
"""

from dataclasses import dataclass

import numpy as np

from .tolerance import svd, svd_values

__all__ = ["Index1Elimination", "eliminate_index1", "index1_state_space", "balanced_state_space"]


@dataclass(frozen=True, eq=False)
class Index1Elimination:
    """The index <= 1 elimination ``x = Q1 x1 + F0 u``, ``S x1' = Ar x1 + Br u`` (internal).

    ``r`` is the rank of ``E`` and ``s`` its ``r`` nonzero singular values; ``V1``, ``V2``
    the right singular vectors of the nonzero and zero singular values; ``XA``, ``XB`` the
    solution of ``A22 [XA, XB] = [A21, B2]``; ``Ar = A11 - A12 XA`` and
    ``Br = B1 - A12 XB`` (not yet scaled by ``S``); ``Q1 = V1 - V2 XA`` and
    ``F0 = -V2 XB``.
    """

    r: int
    s: np.ndarray
    V1: np.ndarray
    V2: np.ndarray
    XA: np.ndarray
    XB: np.ndarray
    Ar: np.ndarray
    Br: np.ndarray

    @property
    def Q1(self):
        """``V1 - V2 XA``: the state as a function of ``x1`` (for ``u = 0``)."""
        return self.V1 - self.V2 @ self.XA

    @property
    def F0(self):
        """``-V2 XB``: the direct contribution of ``u`` to the state."""
        return -self.V2 @ self.XB

    def balanced(self):
        """``(Aw, Bw, P)``: the eliminated system in the coordinates ``w = S^{1/2} x1``,
        ``w' = Aw w + Bw u`` with ``Aw = S^{-1/2} Ar S^{-1/2}``, ``Bw = S^{-1/2} Br``, and
        ``x = P w + F0 u`` with ``P = Q1 S^{-1/2}``."""
        h = 1.0 / np.sqrt(self.s)
        return h[:, None] * self.Ar * h[None, :], h[:, None] * self.Br, self.Q1 * h[None, :]


def eliminate_index1(A, B, E, tol, svd_E=None):
    """The elimination of :class:`Index1Elimination`, or None when the index is >= 2.

    ``A``, ``E`` (n x n, n >= 1) and ``B`` (n x m) are validated float arrays; ``tol`` is
    the absolute rank threshold of the whole problem (``rank E`` and ``rank A22`` are
    singular-value counts against it).  None means that ``A22`` is singular at ``tol``: the
    pencil has index >= 2 or is singular.  ``svd_E`` is the full SVD ``(U, s, Vt)`` of
    ``E`` when the caller has computed it.
    """
    n, m = B.shape
    U, s, Vt = svd(E) if svd_E is None else svd_E
    r = int(np.count_nonzero(s > tol))
    V = Vt.T
    At, Bt = U.T @ A @ V, U.T @ B
    if r < n:
        A22 = At[r:, r:]
        if int(np.count_nonzero(svd_values(A22) > tol)) < n - r:
            return None
        X = np.linalg.solve(A22, np.hstack([At[r:, :r], Bt[r:]]))
        XA, XB = X[:, :r], X[:, r:]
    else:
        XA, XB = np.zeros((0, r)), np.zeros((0, m))
    A12 = At[:r, r:]
    return Index1Elimination(
        r=r,
        s=s[:r],
        V1=V[:, :r],
        V2=V[:, r:],
        XA=XA,
        XB=XB,
        Ar=At[:r, :r] - A12 @ XA,
        Br=Bt[:r] - A12 @ XB,
    )


def index1_state_space(el, A, B, C, D, E):
    """``(A, B, C, D)`` of the state-space system equal to an index <= 1 system.

    ``el`` is the orthogonal elimination of :func:`eliminate_index1`
    (``x = Q1 x1 + F0 u``, ``S x1' = Ar x1 + Br u``), balanced by ``w = S^{1/2} x1``
    (:meth:`Index1Elimination.balanced`):
    ``w' = S^{-1/2} Ar S^{-1/2} w + S^{-1/2} Br u``,
    ``y = C Q1 S^{-1/2} w + (D + C F0) u``.  For nonsingular ``E`` the result is
    ``(E^{-1} A, E^{-1} B, C, D)``.
    """
    n = A.shape[0]
    if el.r == n:
        EiAB = np.linalg.solve(E, np.hstack([A, B]))
        return EiAB[:, :n], EiAB[:, n:], C.copy(), D.copy()
    Aw, Bw, P = el.balanced()
    return Aw, Bw, C @ P, D + C @ el.F0


def balanced_state_space(A, E, B, C, D):
    """``(A, B, C, D)`` of ``C (sE - A)^{-1} B + D`` with ``E`` removed by its SVD."""
    if A.shape[0] == 0:
        return A, B, C, D
    U, s, Vt = svd(E)
    h = 1.0 / np.sqrt(s)
    Ab = h[:, None] * (U.T @ A @ Vt.T) * h[None, :]
    return Ab, h[:, None] * (U.T @ B), (C @ Vt.T) * h[None, :], D
