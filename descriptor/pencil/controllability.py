"""Controllability staircase and separation of the uncontrollable finite modes (shared
kernels on matrices).

:func:`separate_uncontrollable` is the one computation of the uncontrollable finite modes
of ``(A, E, B)`` (the finite eigenvalues of ``[sE - A, B]``) and of the controllable part,
used by every controllability and observability function of :mod:`descriptor.analysis`
(observability on the dual ``(A^T, E^T, C^T)``) and by the pole placement of
:mod:`descriptor.design`.  :func:`controllable_part` is the generalized controllability
staircase of Varga (1990) with its rank decisions recorded by :class:`Decisions`, used at
infinity by :mod:`descriptor.pencil.infinity`.

These functions take matrices and an absolute threshold ``tol`` (see
:mod:`descriptor.tolerance`); they are shared with the system layer (listed in
``__all__``) but are not part of the public API of :mod:`descriptor.pencil`.

References
----------
P. Van Dooren, "The computation of Kronecker's canonical form of a singular pencil",
Linear Algebra Appl. 27 (1979) 103-140.
A. Varga, "Computation of irreducible generalized state-space realizations", Kybernetika
26 (1990) 89-106.
"""

from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg as sla

from .._results import frozen
from ..exceptions import SingularPencilError
from ..tolerance import EPS, svd
from .decisions import warn_fragile
from .regularity import needs_regular_error
from .split import finite_infinite_split
from .structure import kronecker_like_form, sort_eigenvalues, structure_at

__all__ = [
    "Separation",
    "separate_uncontrollable",
    "uncontrollable_modes",
    "Decisions",
    "controllable_part",
    "DECISION_MARGIN",
]


@dataclass(frozen=True, eq=False)
class Separation:
    """The R-controllable part of ``(A, E, B)`` after an orthogonal separation (result of
    :func:`separate_uncontrollable`).

    ``Q' A Z = [[A1, *], [0, Au]]``, ``Q' E Z = [[E1, *], [0, Eu]]``, ``Q' B = [B1; 0]`` with
    ``Z = [Z1, Zu]`` orthogonal and ``Eu`` nonsingular; the eigenvalues of ``(Au, Eu)`` are
    the uncontrollable finite modes, ``uncontrollable`` (sorted).  A state feedback ``K1`` of
    the part ``(A1, E1, B1)`` is ``K1 @ Z1.T`` for the whole system.  ``decisions`` are
    the rank decisions of the finite/infinite split of ``sE - A`` and of the staircase of
    ``[sE_f - A_f, B_f]`` (:class:`~descriptor.pencil.decisions.RankDecision`).
    """

    A: np.ndarray
    E: np.ndarray
    B: np.ndarray
    Z1: np.ndarray
    uncontrollable: np.ndarray
    decisions: tuple = ()


def separate_uncontrollable(A, E, B, tol, what=None, pencil_tol=None):
    """The one computation of the uncontrollable finite modes (the finite eigenvalues of
    ``[sE - A, B]``) and of the controllable part, used by every controllability and
    observability function of :mod:`descriptor.analysis` and by :mod:`descriptor.design`.

    Notes
    -----
    *Thresholds.*  ``tol`` decides the ranks of ``[sE - A, B]``; ``pencil_tol`` (default
    ``tol``) the finite/infinite split and the regularity of ``sE - A`` alone, with the
    threshold of the pencil's own data (``rank_tolerance(A, E)``): a threshold that
    includes ``B`` would judge a regular pencil singular when ``B`` is large.

    *Deflation of the infinite part.*  The orthogonal split
    ``Q' (sE - A) Z = [[sEi - Ai, *], [0, sEf - Af]]`` (infinite part first) makes
    ``[sE - A, B]`` equivalent to ``[[sEi - Ai, *, Bi], [0, sEf - Af, Bf]]``; ``sEi - Ai`` is
    unimodular (``Ai`` nonsingular, ``Ai^{-1} Ei`` nilpotent), so the finite elementary
    divisors are those of ``[sEf - Af, Bf]``, and the finite eigenvalues stay out of the
    chain of the staircase that follows.  A singular ``sE - A`` raises
    SingularPencilError naming ``what`` (the analysis functions), or, with ``what=None``
    (design data such as ``(A, E + B Kd)``), is not deflated and gets no eigenvalue check.

    *Staircase.*  The orthogonal Kronecker-like form ``Qf' [sEf - Af, -Bf] W`` of the
    rectangular pencil (:func:`descriptor.pencil.kronecker_like_form`) has its regular
    finite part in the rows ``Q2`` and columns ``W2``.  The first step of the staircase takes
    the whole null space of ``[Ef, 0]``, which holds the input columns ``[0; u]`` (all of
    it when ``Ef`` is nonsingular); the finite part is orthogonal to it, so the input
    components of ``W2`` vanish, ``Q2' Bf = 0`` and ``Q2' (sEf - Af) = (s Eu - Au) Z2'`` with
    ``Z2`` the state components of ``W2``.  Completing ``Q2`` and ``Z2`` to orthogonal
    matrices and putting the infinite block first gives the separation of
    :class:`Separation` (Van Dooren 1979; Varga 1990).

    *Eigenvalue check.*  A staircase amplifies rounding noise like ``(||A|| / sigma)^k``
    along its steps, so with a small (genuine) ``sigma`` in an early step a later rank
    decision can see noise above ``tol`` and miss an uncontrollable mode.  The definition
    itself is then applied to what the staircase left: ``lambda``, an eigenvalue of the
    controllable finite part with computed left eigenvector ``y``, is marked
    uncontrollable when ``||y^H [A1 - lambda E1, B1]|| <= t ||y||`` with ``t = tol``
    scaled by ``max(1, (||A1||_1 + |lambda| ||E1||_1) / s)`` (``s`` the data scale of
    ``tol``):
    then a perturbation of ``[A1 - lambda E1, B1]`` of norm at most ``t`` (the rank-one
    ``-y y^H M / ||y||^2``) makes its rank drop at ``lambda``, so
    ``sigma_min [A1 - lambda E1, B1] <= t`` (Hautus-Popov-Belevitch test at the computed
    eigenpair; for a well-conditioned eigenvalue the two quantities agree to within its
    separation from the others, and the eigenvector form costs one QZ with left
    eigenvectors, ``O(n^3)``, instead of one SVD per eigenvalue).  The marked eigenvalues
    are moved to the trailing block of an ordered generalized Schur form of that part (QZ
    and reordering, orthogonal) and deflated when the rows of ``B`` there are negligible.
    This check misses ill-conditioned (e.g. defective) uncontrollable eigenvalues, which
    the staircase finds: each test only errs towards "controllable", so their union is
    used.

    *Decisions.*  The rank decisions of the split and of the staircase are returned in
    ``decisions``; with ``what`` given, fragile ones (within ``FLIP_FACTOR`` of the
    threshold, :mod:`descriptor.pencil.decisions`) are warned about naming ``what``.
    """
    n, m = B.shape
    if n == 0:
        return Separation(A, E, B, np.eye(0), np.zeros(0, dtype=complex))
    ptol = tol if pencil_tol is None else float(pencil_tol)
    try:
        sp = finite_infinite_split(A, E, order="infinite_first", atol=ptol, rtol=0.0)
        Q, Z, ni = sp.Q, sp.Z, sp.n_infinite
        decisions = [_named(d, "split of sE - A") for d in sp.decisions]
    except SingularPencilError as exc:
        if what is not None:
            raise needs_regular_error(exc, ptol, what) from None
        sp, Q, Z, ni = None, np.eye(n), np.eye(n), 0
        decisions = []
    At, Et, Bt = Q.T @ A @ Z, Q.T @ E @ Z, Q.T @ B
    f = slice(ni, n)
    nf = n - ni
    pencil = (np.hstack([At[f, f], Bt[f]]), np.hstack([Et[f, f], np.zeros((nf, m))]))
    # the structure first (no transformations accumulated: the generic case has no
    # uncontrollable mode), then the same reduction with its transformations if needed
    st = structure_at(*pencil, tol)
    decisions += [_named(d, "[sE - A, B]") for d in st.decisions]
    unc = np.asarray(st.finite_eigenvalues, dtype=complex)
    nu = unc.size
    if nu:
        klf = kronecker_like_form(*pencil, atol=tol, rtol=0.0)
        r0, c0 = klf.rows[0], klf.cols[0]
        if klf.rows[1] != nu:  # pragma: no cover - both run the same rank decisions
            raise RuntimeError("inconsistent staircase reductions of [sE - A, B]")
        # orthogonal completions of the uncontrollable rows and columns of the finite part
        Zc = sla.qr(klf.Z[:nf, c0 : c0 + nu])[0][:, nu:]
        Qc = sla.qr(klf.Q[:, r0 : r0 + nu])[0][:, nu:]
        Q = np.hstack([Q[:, :ni], Q[:, f] @ Qc])
        Z = np.hstack([Z[:, :ni], Z[:, f] @ Zc])
        At, Et, Bt = Q.T @ A @ Z, Q.T @ E @ Z, Q.T @ B
    more = None if sp is None else _eigenvalue_check(At, Et, Bt, ni, tol, _scale(A, E, B))
    if more is not None:
        At, Et, Bt, Z2, extra = more
        Z = Z @ Z2
        unc = np.concatenate([unc, extra])
    if what is not None:
        warn_fragile(decisions, what)
    return Separation(At, Et, Bt, Z, frozen(sort_eigenvalues(unc)), tuple(decisions))


def _named(d, what):
    """The decision ``d`` with its stage prefixed by ``what``."""
    return replace(d, stage=f"{what}: {d.stage}")


def _scale(*matrices):
    return max((float(np.linalg.norm(M, 1)) for M in matrices if M.size), default=0.0)


def _eigenvalue_check(A, E, B, ni, tol, scale):
    """Uncontrollable finite modes missed by the staircase (see
    :func:`separate_uncontrollable`): ``(A, E)`` is block upper triangular with an infinite
    leading block of order ``ni`` and a finite trailing block (nonsingular ``E`` block).

    Returns None, or ``(A1, E1, B1, Z1, eigenvalues)`` for the remaining controllable part
    (``Z1`` with orthonormal columns in the coordinates of ``A``).
    """
    n = A.shape[0]
    f = slice(ni, n)
    Af, Ef = A[f, f], E[f, f]
    if n == ni:
        return None
    # the left eigenvector y of lambda in these coordinates is [0; y_f]: the test needs the
    # finite block only, one QZ with left eigenvectors for all eigenvalues (O(n^3))
    w, Yl = sla.eig(Af, Ef, left=True, right=False)
    Mf = np.hstack([Af, B[f]])
    flagged = []
    nA, nE = _scale(A), _scale(E)
    for lam, y in zip(w, Yl.T, strict=True):
        t = tol * max(1.0, (nA + abs(lam) * nE) / scale) if scale > 0 else tol
        r = (y.conj() @ Mf).astype(complex)
        r[: n - ni] -= lam * (y.conj() @ Ef)
        if np.linalg.norm(r) <= t * np.linalg.norm(y):
            flagged.append(lam)
    if not flagged:
        return None
    flagged = np.array(flagged)
    # equal to a flagged eigenvalue: relative, never finer than the resolution of the
    # finite part (no absolute max(1, |lambda|): the decision follows the time unit)
    res = EPS * _scale(Af) / max(_scale(Ef), np.finfo(float).tiny)

    def keep(alpha, beta):
        lam = np.asarray(alpha) / np.asarray(beta)
        d = np.min(np.abs(lam[:, None] - flagged[None, :]), axis=1)
        return d > 1e-8 * np.maximum(np.abs(lam), res)

    AA, EE, _, _, Qs, Zs = sla.ordqz(Af, Ef, sort=keep, output="real")
    k = int(np.count_nonzero(~keep(*_schur_alpha_beta(AA, EE))))
    nc = n - ni - k
    if k == 0 or np.linalg.norm(Qs[:, nc:].T @ B[f]) > tol:
        return None
    Q1 = sla.block_diag(np.eye(ni), Qs[:, :nc])
    Z1 = sla.block_diag(np.eye(ni), Zs[:, :nc])
    extra = sla.eigvals(AA[nc:, nc:], EE[nc:, nc:]).astype(complex)
    return Q1.T @ A @ Z1, Q1.T @ E @ Z1, Q1.T @ B, Z1, extra


def _schur_alpha_beta(AA, EE):
    """Generalized eigenvalues of a real generalized Schur form, in diagonal order."""
    n = AA.shape[0]
    alpha = np.zeros(n, dtype=complex)
    beta = np.ones(n)
    i = 0
    while i < n:
        if i + 1 < n and AA[i + 1, i] != 0.0:
            alpha[i : i + 2] = sla.eigvals(AA[i : i + 2, i : i + 2], EE[i : i + 2, i : i + 2])
            i += 2
        else:
            alpha[i] = AA[i, i] / EE[i, i]
            i += 1
    return alpha, beta


def uncontrollable_modes(A, E, B, tol, what, pencil_tol=None):
    """The uncontrollable finite modes of a regular system (SingularPencilError otherwise)."""
    return separate_uncontrollable(A, E, B, tol, what, pencil_tol).uncontrollable


#: A polynomial part of ``G`` that rests on a rank decision whose smallest kept singular
#: value is at most ``DECISION_MARGIN * tol`` is reported as close to the threshold (in the
#: message of :class:`~descriptor.exceptions.ImpulsiveSystemError` of
#: :func:`descriptor.to_ss`, or by an :class:`~descriptor.exceptions.IllConditionedWarning`
#: of :func:`descriptor.to_tf`).
DECISION_MARGIN = 10.0


class Decisions:
    """The rank decisions of a reduction at infinity: threshold and closest kept value.

    ``parent`` (another ``Decisions``) carries over the closest decision of an earlier
    reduction of the same problem.
    """

    def __init__(self, tol, parent=None):
        self.tol = float(tol)
        # (ratio, singular value, threshold)
        self.closest = (np.inf, np.inf, self.tol) if parent is None else parent.closest

    def rank(self, s, tol=None):
        """Number of singular values above the threshold (``tol``, default the problem's)."""
        tol = self.tol if tol is None else float(tol)
        r = int(np.count_nonzero(s > tol))
        if r and s[r - 1] / tol < self.closest[0]:
            self.closest = (float(s[r - 1] / tol), float(s[r - 1]), tol)
        return r

    @property
    def close(self):
        """A kept singular value is within ``DECISION_MARGIN`` of its threshold."""
        return self.closest[0] <= DECISION_MARGIN


def controllable_part(F, G, B, X, decisions, first_tol=None):
    """Leading part of the orthogonal controllability staircase of ``[B, F - lambda G]``.

    Computes orthogonal ``U``, ``W`` with

    .. code-block:: text

        U' [B, F - lambda G] diag(I, W') = [[B1, F11 - lambda G11, F12 - lambda G12],
                                            [0,  0,                F22 - lambda G22]]

    ``G11``, ``G22`` upper triangular and ``[B1, F11 - lambda G11]`` of full row rank ``nc``
    for every finite ``lambda`` (staircase form with full-row-rank pivots that do not
    depend on ``lambda``).  Returns ``(F11, G11, B1, X1)`` with ``X1`` the first ``nc``
    columns of ``X W'``; ``X`` carries any rows the column transformations must act on
    (output rows, coupling blocks).

    This is the generalized controllability staircase of Varga (1990) (SLICOT TG01HD,
    MatrixPencils.jl ``sklf_rightfin!``): after one QR of ``G``, each step compresses the
    current block (``B``, then the sub-diagonal block of ``F``) by an SVD applied to the
    rows and restores the triangular ``G`` by an RQ factorization applied to the columns.
    Rank decisions: singular values compared with the threshold of ``decisions`` (the
    first step, on ``B``, with ``first_tol`` when given); the negligible rows are set to
    zero, so the result is an exact reduction of a perturbation of the data of norm about
    the threshold per decision.  Called with an infinite block ``(F, G) = (Ei, Ai)``
    (``Ai`` nonsingular, ``Ai^{-1} Ei`` nilpotent) it separates the part that is
    controllable at ``lambda = mu = 1/s = 0``, with ``rank [E11, B1] = nc``, from the part
    the input does not reach.
    """
    n, m = B.shape
    if n == 0 or m == 0:
        return F[:0, :0], G[:0, :0], B[:0], X[:, :0]
    Q0, R0 = sla.qr(G, check_finite=False)
    F, G, B = Q0.T @ F, np.triu(R0), Q0.T @ B
    X = np.array(X, dtype=float)
    r0, prev = 0, None  # prev: the columns of the previous staircase block
    while r0 < n:
        M = B[r0:] if prev is None else F[r0:, prev]
        U, s, _ = svd(M)
        rho = decisions.rank(s, first_tol if prev is None else None)
        if rho == 0:
            break
        F[r0:], G[r0:], B[r0:] = U.T @ F[r0:], U.T @ G[r0:], U.T @ B[r0:]
        if prev is None:
            B[r0 + rho :] = 0.0
        else:
            F[r0 + rho :, prev] = 0.0
        # restore the upper triangular form of G[r0:, r0:] (its rows vanish left of r0)
        R, W = sla.rq(G[r0:, r0:], check_finite=False)
        F[:, r0:] = F[:, r0:] @ W.T
        G[:r0, r0:] = G[:r0, r0:] @ W.T
        G[r0:, r0:] = np.triu(R)
        X[:, r0:] = X[:, r0:] @ W.T
        prev = slice(r0, r0 + rho)
        r0 += rho
    return F[:r0, :r0], G[:r0, :r0], B[:r0], X[:, :r0]
