"""Slow/fast decoupling of a regular descriptor system, the numerical kernel of
:mod:`descriptor.timeresp` (private).

:func:`decouple` separates a regular descriptor system into its slow part (an ODE) and its
fast part (a finite sum of input derivatives), in the coordinates ``x = Q1 z1 + Q2 z2`` of
the Weierstrass form, or of a cheaper orthogonal elimination when the index is <= 1.
With ``P E Q = diag(I, N)``, ``P A Q = diag(J, I)``, ``P B = [B1; B2]``, ``x = Q [z1; z2]``:
``z1' = J z1 + B1 u`` and ``N z2' = z2 + B2 u``, so that away from the jumps
``z2 = -sum_j N^j B2 u^(j)``.
"""

from dataclasses import dataclass

import numpy as np

from .._parts import normalized_elimination
from ..pencil._scaling import normalizes_time
from ..tolerance import default_rtol, svd

__all__ = ["Decoupled", "decouple"]


# ------------------------------------------------------------------------------ decoupling
@dataclass(frozen=True, eq=False)
class Decoupled:
    """Slow/fast decoupling ``x = Q1 z1 + Q2 z2`` of a regular system (internal).

    ``z1' = J z1 + B1 u`` (slow), ``N z2' = z2 + B2 u`` (fast, ``N`` nilpotent),
    ``z1 = L x``, ``z2 = R x``.  ``F[j] = -Q2 N^j B2`` (``F[j]`` with ``j >= 1`` set to
    zero when negligible; trailing zeros dropped) gives the fast part
    ``x_f = sum_j F[j] u^(j)``; ``G[j] = C F[j]`` likewise for the output.
    """

    n: int
    nf: int
    J: np.ndarray
    B1: np.ndarray
    Q1: np.ndarray
    L: np.ndarray
    Q2: np.ndarray
    R: np.ndarray
    N: np.ndarray
    B2: np.ndarray
    C: np.ndarray
    D: np.ndarray
    F: tuple
    G: tuple
    index: int
    cond: float
    method: str
    finite_basis: object  # callable returning an orthonormal basis of range(Q1)
    rtol: float

    @property
    def ni(self):
        return self.n - self.nf

    @property
    def input_order(self):
        """Number of input derivatives (order 0 included) the fast part depends on."""
        return len(self.F)


def _trim(F, G):
    F, G = list(F), list(G)
    while len(F) > 1 and not np.any(F[-1]) and not np.any(G[-1]):
        F.pop()
        G.pop()
    return tuple(F), tuple(G)


def decouple(A, B, C, D, E, *, atol=None, rtol=None):
    """Slow/fast decoupling of ``(A, B, C, D, E)`` (see :class:`Decoupled`).

    Three methods, chosen by rank decisions with one threshold
    ``tol = rank_tolerance(c A, E, atol, rtol)`` on the time-normalized pencil (``c`` of
    :func:`~descriptor.pencil._scaling.time_scale`, 1 for an explicit tolerance):

    * ``"identity"``: ``E`` is exactly the identity (``J = A``, no transformation);
    * ``"svd"``: index <= 1.  ``E = U diag(s, 0) V^T``; with ``U^T A V = [[A11, A12],
      [A21, A22]]`` and ``A22`` nonsingular (``rank E = n`` included): ``z1 = V1^T x``,
      ``x2 = V2^T x = -A22^{-1} (A21 z1 + B2 u)``, ``J = S^{-1} (A11 - A12 A22^{-1} A21)``.
      Orthogonal, one solve with ``A22``, no QZ (the elimination of
      :func:`descriptor._elimination.eliminate_index1`, shared with :func:`descriptor.to_ss`);
    * ``"weierstrass"``: otherwise, :func:`descriptor.pencil.weierstrass` (which raises
      :class:`~descriptor.exceptions.SingularPencilError` for a singular pencil).
    """
    n, m, p = A.shape[0], B.shape[1], C.shape[0]
    rtol_d = default_rtol(n) if rtol is None else float(rtol)
    atol_d = 0.0 if atol is None else float(atol)
    empty = np.zeros((n, 0))
    if n == 0 or np.array_equal(E, np.eye(n)):

        def basis():
            return np.eye(n)

        return Decoupled(
            n=n,
            nf=n,
            J=A.copy(),
            B1=B.copy(),
            Q1=np.eye(n),
            L=np.eye(n),
            Q2=empty,
            R=np.zeros((0, n)),
            N=np.zeros((0, 0)),
            B2=np.zeros((0, m)),
            C=C,
            D=D,
            F=(np.zeros((n, m)),),
            G=(np.zeros((p, m)),),
            index=0,
            cond=1.0,
            method="identity",
            finite_basis=basis,
            rtol=rtol_d,
        )
    svd_E = svd(E)
    # decided on the time-normalized pencil (c A, E) with the default tolerance, as every
    # rank decision on a pencil; the elimination comes back in the units of the data
    el, tol, _ = normalized_elimination(
        A, B, E, atol=atol, rtol=rtol, svd_E=svd_E, what="time response"
    )
    if el is not None:
        r = el.r
        Q1 = el.Q1
        F0 = el.F0
        normX = float(np.linalg.norm(el.XA)) if el.XA.size else 0.0  # Frobenius: a bound

        def basis():
            return np.linalg.qr(Q1)[0] if r else np.zeros((n, 0))

        return Decoupled(
            n=n,
            nf=r,
            J=el.Ar / el.s[:, None],
            B1=el.Br / el.s[:, None],
            Q1=Q1,
            L=el.V1.T.copy(),
            Q2=el.V2,
            R=el.V2.T + el.XA @ el.V1.T,
            N=np.zeros((n - r, n - r)),
            B2=el.XB,
            C=C,
            D=D,
            F=(F0,),
            G=(C @ F0,),
            index=0 if r == n else 1,
            cond=(1.0 + normX) ** 2,
            method="svd",
            finite_basis=basis,
            rtol=rtol_d,
        )

    from ..pencil import weierstrass

    if normalizes_time(atol, rtol):
        W = weierstrass(A, E)  # the default: decided on the time-normalized pencil
    else:
        W = weierstrass(A, E, atol=tol, rtol=0.0)  # the threshold above (diagnosed once)
    nf = int(W.n_finite)
    P, Q = np.asarray(W.P), np.asarray(W.Q)
    Qinv = np.linalg.inv(Q)
    PB = P @ B
    N = np.asarray(W.N).reshape(n - nf, n - nf)
    Q2 = Q[:, nf:]
    B2 = PB[nf:]
    scale = W.condition.norm_P * W.condition.norm_Q
    normB, normC = np.linalg.norm(B, 1), np.linalg.norm(C, 1)
    F, G = [], []
    V = B2
    for j in range(max(W.infinite_blocks, default=0)):
        if j:
            V = N @ V
        Fj = -Q2 @ V
        Gj = C @ Fj
        if j:
            if np.linalg.norm(Fj, 1) <= max(atol_d, rtol_d * normB * scale):
                Fj = np.zeros_like(Fj)
            if np.linalg.norm(Gj, 1) <= max(atol_d, rtol_d * normC * normB * scale):
                Gj = np.zeros_like(Gj)
        F.append(Fj)
        G.append(Gj)
    if not F:
        F, G = [np.zeros((n, m))], [np.zeros((p, m))]
    F, G = _trim(F, G)
    split_Z = np.asarray(W.split.Z)

    def basis():
        return split_Z[:, :nf].copy()

    return Decoupled(
        n=n,
        nf=nf,
        J=np.asarray(W.J).reshape(nf, nf),
        B1=PB[:nf],
        Q1=Q[:, :nf],
        L=Qinv[:nf],
        Q2=Q2,
        R=Qinv[nf:],
        N=N,
        B2=B2,
        C=C,
        D=D,
        F=F,
        G=G,
        index=int(W.index),
        cond=float(W.condition.cond_Q),
        method="weierstrass",
        finite_basis=basis,
        rtol=rtol_d,
    )
