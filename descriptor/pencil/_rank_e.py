"""The rank decision on ``E``, certified by its QR factorization with column pivoting (private).

The tolerance policy decides the rank of ``E`` on its singular values.  A staircase needs the
QR factorization with column pivoting ``E P = Q R`` anyway (its standard form), and with
``R = [[R11, R12], [0, R22]]`` (``R11`` of order ``r``, ``r`` the number of diagonal entries
of ``R`` above the threshold ``t``) the factor brackets the two singular values that the
decision is about:

.. math::

    \\sigma_r(E) \\ge \\sigma_{\\min}(R_{11}) \\ge 1 / \\min(\\lVert R_{11}^{-1} \\rVert_F,
    \\sqrt{\\lVert R_{11}^{-1} \\rVert_1 \\lVert R_{11}^{-1} \\rVert_\\infty}),
    \\qquad
    \\sigma_{r+1}(E) \\le \\lVert R_{22} \\rVert_2 \\le \\lVert R_{22} \\rVert_F

(the singular values of a submatrix interlace with those of the matrix; ``R`` minus its
block ``R22`` has rank ``r``), up to the rounding errors of the factorization (``R`` is the
exact factor of ``E + dE`` with ``||dE||`` of the order of ``n eps ||E||``, which the
margins below absorb as long as ``t`` is well above that level: the certificate is used
only for ``t >= ROUNDING_FACTOR max(m, n) eps |r_11|``, which the default threshold
``100 n eps max(||c A||_1, ||E||_1)`` always is).  The norms are computed scaled, so that
no square underflows or overflows.  When the lower
bound exceeds ``FLIP_FACTOR t`` and the upper bound is at most ``t / DROP_MARGIN``, every
threshold between the two bounds, ``t`` included, gives the rank ``r``, and no threshold in
the fragile window around ``t`` changes it: the decision is the one the singular values
would make, and it is recorded with the two bounds
(:attr:`~descriptor.pencil.decisions.RankDecision.bounds`) instead of the values.
Otherwise (a singular value near the threshold, or a factor that does not reveal the rank)
the singular values of ``E`` are computed and the decision is made on them, as without
the certificate.  The bound costs one triangular inverse
(``r^3 / 3`` flops), the SVD about ``8 n^3 / 3`` (values only); measured with one BLAS
thread on a random ``E``: 0.1 ms against 0.6 ms at order 100, 11 ms against 84 ms at order
800.

An ``E`` with at most one nonzero entry in every row and column (a scaled partial
permutation, such as the ``[I, 0]`` of a controllability pencil) has its singular values
read off its entries, exactly and in ``O(mn)``; it needs no factorization.

References
----------
G. H. Golub and C. F. Van Loan, *Matrix Computations*, 4th ed., Sec. 5.4 (rank-revealing
QR factorizations) and Sec. 8.6 (interlacing of singular values).
N. J. Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., Sec. 15.6
(norms of triangular inverses).
"""

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg.lapack import dgeqp3, dormqr, dtrtri

from ..tolerance import EPS, svd_values
from .decisions import DROP_MARGIN, FLIP_FACTOR, RankDecision, decide

__all__ = ["RankOfE", "rank_of_E", "decide_rank_E", "triangular_pencil", "is_partial_permutation"]


def is_partial_permutation(E):
    """True when ``E`` has at most one nonzero entry in every row and column."""
    nz = E != 0
    return bool(nz.sum(axis=0).max(initial=0) <= 1 and nz.sum(axis=1).max(initial=0) <= 1)


@dataclass
class RankOfE:
    """What the rank decisions on ``E`` are made from (mutable cache, private).

    ``E`` is the matrix; ``svals`` are its singular values when known (exact for a
    partial permutation; otherwise computed on the first decision that needs them);
    ``qr``, ``tau``, ``perm`` are LAPACK ``geqp3``'s factorization ``E[:, perm] = Q R``
    (None for a partial permutation).  ``_kept`` caches the lower bound of ``sigma_r`` for
    each ``r`` tried.
    """

    E: np.ndarray
    svals: np.ndarray | None = None
    qr: np.ndarray | None = None
    tau: np.ndarray | None = None
    perm: np.ndarray | None = None
    _kept: dict = field(default_factory=dict)
    _R: np.ndarray | None = None

    @property
    def shape(self):
        return self.E.shape

    @property
    def R(self):
        """The triangular factor ``R`` (``min(m, n) x n``; computed once, do not modify)."""
        if self._R is None:
            self._R = np.triu(self.qr[: min(self.shape)])
        return self._R

    def values(self):
        """The singular values of ``E`` (computed once)."""
        if self.svals is None:
            self.svals = svd_values(self.E)
        return self.svals

    def qt_times(self, A):
        """``Q' A P`` (Fortran-ordered): ``A`` transformed as ``E`` is to ``R``."""
        k = min(self.shape)
        m, n = A.shape
        lwork = max(1, 64 * max(m, n))
        A = np.asfortranarray(A[:, self.perm])
        return dormqr("L", "T", self.qr[:, :k], self.tau, A, lwork)[0]


def rank_of_E(E):
    """The :class:`RankOfE` of a validated float matrix ``E`` (its QR factorization with
    column pivoting, or its exact singular values for a partial permutation)."""
    if E.size == 0:
        return RankOfE(E, svals=np.zeros(0))
    if is_partial_permutation(E):
        s = np.zeros(min(E.shape))
        vals = np.sort(np.abs(E[E != 0]))[::-1]
        s[: vals.size] = vals
        return RankOfE(E, svals=s)
    qr, jpvt, tau, _, _ = dgeqp3(E)
    return RankOfE(E, qr=qr, tau=tau, perm=jpvt - 1)


#: The certificate is used only for thresholds at least this many times ``max(m, n) eps
#: |r_11|`` (``|r_11|``, the largest column norm of ``E``, is within ``sqrt(n)`` of
#: ``||E||_2``): below, the rounding of the factor itself (``R`` is the exact factor of
#: ``E + dE``, ``||dE||`` about ``n eps ||E||``) could decide, e.g. an exactly zero
#: computed ``R22`` next to a diagonal of rounding noise at ``atol = rtol = 0``.  The
#: default threshold, ``100 n eps max(||c A||_1, ||E||_1)``, is always above it.
ROUNDING_FACTOR = 10.0


def _frobenius(M):
    """``||M||_F`` without underflow or overflow of the squares (scaled by ``max |m_ij|``)."""
    if M.size == 0:
        return 0.0
    big = float(np.max(np.abs(M)))
    if big == 0.0 or not math.isfinite(big):
        return big
    return big * float(np.linalg.norm(M / big))


def _kept_bound(info, r):
    """A lower bound of ``sigma_min(R11)`` (0 when ``R11`` is numerically singular)."""
    if r not in info._kept:
        # the inverse of the triangular R11 (zero below its diagonal, as its input)
        X, status = dtrtri(info.R[:r, :r], lower=0)
        bound = 0.0
        if status == 0 and np.all(np.isfinite(X)):
            a = np.abs(X)
            one, inf = float(a.sum(axis=0).max()), float(a.sum(axis=1).max())
            inv_norm = min(_frobenius(X), math.sqrt(one) * math.sqrt(inf))
            bound = 1.0 / inv_norm if 0 < inv_norm < math.inf else 0.0
        info._kept[r] = bound
    return info._kept[r]


def _certificate(info, t):
    """``(r, kept, dropped)`` when the factor certifies the rank at ``t``, else None."""
    if info.svals is not None or info.qr is None:
        return None
    m, n = info.shape
    k = min(m, n)
    d = np.abs(np.diagonal(info.qr[:k]))
    if t < ROUNDING_FACTOR * max(m, n) * EPS * float(d[0]):
        return None
    r = int(np.count_nonzero(d > t))
    dropped = _frobenius(info.R[r:, r:]) if r < k else 0.0
    if dropped > t / DROP_MARGIN:
        return None
    kept = _kept_bound(info, r) if r else math.inf
    return (r, kept, dropped) if kept > FLIP_FACTOR * t else None


def decide_rank_E(info, t, stage="rank E", step=0):
    """``(r, RankDecision)``: the rank of ``E`` at the threshold ``t``, certified by the
    factor when it can be (a decision with ``bounds=True``), otherwise decided on the
    singular values (see the module notes)."""
    found = _certificate(info, t)
    if found is None:
        return decide(info.values(), t, stage, step)
    r, kept, dropped = found
    k = min(info.shape)
    return r, RankDecision(stage, int(step), float(t), r, k, kept, dropped, 0, True)


def triangular_pencil(info, A):
    """``(Q' A P, R)``: the square pencil ``(A, E)`` with ``E P = Q R``, orthogonally
    equivalent and with ``R`` upper triangular (None for a partial permutation)."""
    if info.qr is None:
        return None
    return info.qt_times(A), info.R
