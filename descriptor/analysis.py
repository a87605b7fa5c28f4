"""Controllability, observability, zeros and structure reports of descriptor systems.

For a regular descriptor system ``E x' = A x + B u, y = C x + D u`` (``E, A`` of order
``n``, ``E`` possibly singular) this module decides the classical notions of Yip and
Sincovec (1981), Cobb (1984) and Dai (1989):

R-controllable (:func:`is_r_controllable`)
    the pencil ``[sE - A, B]`` has no finite eigenvalue (its finite eigenvalues are the
    uncontrollable modes);
impulse controllable (:func:`is_impulse_controllable`)
    ``rank [[E, 0, 0], [A, E, B]] = n + rank E``, decided as ``rank [A22, B2] = n - rank E``
    in the SVD coordinates of ``E``;
controllable at infinity (a field of :func:`controllability_report`)
    ``rank [E, B] = n``;
C-controllable (:func:`is_c_controllable`)
    R-controllable and ``rank [E, B] = n``;
stabilizable (:func:`is_stabilizable`)
    impulse controllable and every uncontrollable finite mode stable;
R-, impulse, C-observable, detectable (``is_*_observable``, :func:`is_detectable`)
    the duals, on ``(A^T, E^T, C^T)``;

and computes the zeros (:func:`system_zeros`), the infinite pole structure and properness
of the transfer matrix (:func:`infinite_pole_structure`, :func:`is_proper`) and combined
reports (:func:`controllability_report`, :func:`observability_report`,
:func:`structure_report`).

Terminology at infinity differs between authors: "controllable at infinity" is used here
(as in Yip and Sincovec's C-controllability and in Varga's "infinite controllability") for
``rank [E, B] = n``; Verghese, Lévy and Kailath (1981) call *controllability at infinity*
what Cobb and Dai call *impulse controllability*.

Tolerances
----------
Every rank decision follows :mod:`descriptor.tolerance`: one threshold per problem,
``tol = max(atol, rtol * max_k ||M_k||_1)`` over the data ``M_k`` the decided quantity
depends on, reused by every sub-step:

* structure, index, impulse-freeness: ``A, E``;
* controllability notions, uncontrollable modes, input-decoupling zeros: ``A, E, B``;
* observability notions, unobservable modes, output-decoupling zeros: ``A, E, C``;
* invariant zeros, infinite zeros: ``A, E, B, C, D``;
* properness and the infinite poles of ``G`` (the one decision that :func:`is_proper`,
  :func:`infinite_pole_structure`, :func:`descriptor.to_ss` and :func:`descriptor.to_tf`
  share): ``A, E`` and ``B, C`` scaled by powers of two to the norm of ``(A, E)``, so the
  verdict depends neither on the units of the inputs and outputs nor on ``D``, which does
  not enter the polynomial part.

So a quantity never depends on data it does not involve (scaling ``C`` does not change a
controllability verdict), and every function that reports the same quantity reports the
same value.  With an explicit ``atol`` (``rtol`` then defaults to 0) all problems use the
same absolute threshold.  Each problem first checks that ``sE - A`` is regular at its
threshold and raises :class:`~descriptor.exceptions.SingularPencilError` (with the normal
rank) otherwise.

For discrete-time systems (``dt`` True or positive) the same rank tests apply; the modes at
infinity are then the non-causal ones, and stability means ``|z| < 1``.  A system with an
unspecified timebase (``dt=None``) is treated as continuous, as python-control does.

References
----------
E. L. Yip and R. F. Sincovec, "Solvability, controllability, and observability of
continuous descriptor systems", IEEE Trans. Automat. Control 26 (1981) 702-707.
G. C. Verghese, B. C. Lévy and T. Kailath, "A generalized state-space for singular
systems", IEEE Trans. Automat. Control 26 (1981) 811-831.
D. Cobb, "Controllability, observability, and duality in singular systems", IEEE Trans.
Automat. Control 29 (1984) 1076-1082.
L. Dai, *Singular Control Systems*, Lecture Notes in Control and Information Sciences 118,
Springer 1989.
J. Y. Ishihara and M. H. Terra, "Impulse controllability and observability of rectangular
descriptor systems", IEEE Trans. Automat. Control 46 (2001) 991-994.
"""

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ._elimination import eliminate_index1
from ._validation import nonnegative_number
from .exceptions import IllPosedError, SingularPencilError
from .pencil import (
    PencilStructure,
    finite_infinite_split,
    is_regular,
    kronecker_like_form,
    normal_rank,
    pencil_structure,
    sort_eigenvalues,
)
from .pencil._scaling import check_scaling
from .pencil._staircase import count_above, svd_full
from .pencil.weierstrass import _real_qz
from .system import _as_descriptor
from .tolerance import EPS, left_null_space, null_space, numerical_rank, rank_tolerance, svd

__all__ = [
    "structure",
    "index",
    "is_impulse_free",
    "is_proper",
    "InfinitePoleStructure",
    "infinite_pole_structure",
    "is_r_controllable",
    "is_impulse_controllable",
    "is_c_controllable",
    "is_stabilizable",
    "is_r_observable",
    "is_impulse_observable",
    "is_c_observable",
    "is_detectable",
    "ControllabilityReport",
    "controllability_report",
    "ObservabilityReport",
    "observability_report",
    "SystemZeros",
    "system_zeros",
    "StructureReport",
    "structure_report",
]

#: Default stability-boundary offset: a finite mode ``lambda`` is stable when
#: ``Re lambda < -offset`` (continuous time) or ``|lambda| < 1 - offset`` (discrete time).
#: The value ``sqrt(eps)`` is that of DescriptorSystems.jl (``isstable``, ``gpoleinfo``).
DEFAULT_OFFSET = math.sqrt(EPS)


# --------------------------------------------------------------------------------------------
# small helpers
# --------------------------------------------------------------------------------------------


def _data(sys):
    A, B, C, D, E = sys.A, sys.B, sys.C, sys.D, sys.E
    return (np.asarray(M, dtype=float) for M in (A, B, C, D, E))


def _is_discrete(sys):
    return bool(sys.isdtime(strict=True))


def _frozen(values, dtype=complex):
    a = np.array(values, dtype=dtype).ravel()
    a.setflags(write=False)
    return a


def _check_regular(A, E, tol, what):
    """Raise SingularPencilError unless ``sE - A`` is regular at the threshold ``tol``."""
    n = A.shape[0]
    if n == 0 or is_regular(A, E, atol=tol, rtol=0.0):
        return
    nrank = int(normal_rank(A, E, atol=tol, rtol=0.0))
    raise SingularPencilError(
        f"{what} needs a regular system: the pencil sE - A is singular at the rank "
        f"tolerance {tol:.3g} (normal rank {nrank} < {n}), so det(sE - A) vanishes "
        "identically",
        normal_rank=nrank,
        size=n,
    )


def _kw(tol):
    """Keywords that make a pencil-layer function use the absolute threshold ``tol``."""
    return {"atol": tol, "rtol": 0.0}


def _singular_error(exc, tol, what):
    n = exc.size
    return SingularPencilError(
        f"{what} needs a regular system: the pencil sE - A is singular at the rank "
        f"tolerance {tol:.3g} (normal rank {exc.normal_rank} < {n}), so det(sE - A) "
        "vanishes identically",
        normal_rank=exc.normal_rank,
        size=n,
    )


@dataclass(frozen=True, eq=False)
class _Separation:
    """The R-controllable part of ``(A, E, B)`` after an orthogonal separation (result of
    :func:`_separate_uncontrollable`).

    ``Q' A Z = [[A1, *], [0, Au]]``, ``Q' E Z = [[E1, *], [0, Eu]]``, ``Q' B = [B1; 0]`` with
    ``Z = [Z1, Zu]`` orthogonal and ``Eu`` nonsingular; the eigenvalues of ``(Au, Eu)`` are
    the uncontrollable finite modes, ``uncontrollable`` (sorted).  A state feedback ``K1`` of
    the part ``(A1, E1, B1)`` is ``K1 @ Z1.T`` for the whole system.
    """

    A: np.ndarray
    E: np.ndarray
    B: np.ndarray
    Z1: np.ndarray
    uncontrollable: np.ndarray


def _separate_uncontrollable(A, E, B, tol, what=None):
    """The one computation of the uncontrollable finite modes (the finite eigenvalues of
    ``[sE - A, B]``) and of the controllable part, used by every controllability and
    observability function here and by :mod:`descriptor.design`.

    Notes
    -----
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
    :class:`_Separation` (Van Dooren 1979; Varga 1990).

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
    """
    n, m = B.shape
    if n == 0:
        return _Separation(A, E, B, np.eye(0), np.zeros(0, dtype=complex))
    try:
        sp = finite_infinite_split(A, E, order="infinite_first", **_kw(tol))
        Q, Z, ni = sp.Q, sp.Z, sp.n_infinite
    except SingularPencilError as exc:
        if what is not None:
            raise _singular_error(exc, tol, what) from None
        sp, Q, Z, ni = None, np.eye(n), np.eye(n), 0
    At, Et, Bt = Q.T @ A @ Z, Q.T @ E @ Z, Q.T @ B
    f = slice(ni, n)
    nf = n - ni
    pencil = (np.hstack([At[f, f], Bt[f]]), np.hstack([Et[f, f], np.zeros((nf, m))]))
    # the structure first (no transformations accumulated: the generic case has no
    # uncontrollable mode), then the same reduction with its transformations if needed
    unc = np.asarray(pencil_structure(*pencil, **_kw(tol)).finite_eigenvalues, dtype=complex)
    nu = unc.size
    if nu:
        klf = kronecker_like_form(*pencil, **_kw(tol))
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
    return _Separation(At, Et, Bt, Z, _frozen(sort_eigenvalues(unc)))


def _scale(*matrices):
    return max((float(np.linalg.norm(M, 1)) for M in matrices if M.size), default=0.0)


def _eigenvalue_check(A, E, B, ni, tol, scale):
    """Uncontrollable finite modes missed by the staircase (see
    :func:`_separate_uncontrollable`): ``(A, E)`` is block upper triangular with an infinite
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

    def keep(alpha, beta):
        lam = np.asarray(alpha) / np.asarray(beta)
        d = np.min(np.abs(lam[:, None] - flagged[None, :]), axis=1)
        return d > 1e-8 * np.maximum(1.0, np.abs(lam))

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


def _uncontrollable_modes(A, E, B, tol, what):
    """The uncontrollable finite modes of a regular system (SingularPencilError otherwise)."""
    return _separate_uncontrollable(A, E, B, tol, what).uncontrollable


def _e_null_bases(E, tol):
    """``(r, U2, V2)``: the rank of ``E`` and orthonormal bases of its left and right null
    spaces (the trailing singular vectors)."""
    U, s, Vt = svd_full(E)
    r = count_above(s, tol)
    return r, U[:, r:], Vt[r:].T


def _impulse_controllable(A, E, B, tol):
    """``rank [U2' A V2, U2' B] == n - rank E`` (U2, V2 null bases of E' and E)."""
    n = A.shape[0]
    if n == 0:
        return True
    r, U2, V2 = _e_null_bases(E, tol)
    if r == n:
        return True
    M = np.hstack([U2.T @ A @ V2, U2.T @ B])
    return numerical_rank(M, tol) == n - r


def _rank_EB(E, B, tol):
    return int(numerical_rank(np.hstack([E, B]), tol)) if E.shape[0] else 0


@dataclass(frozen=True)
class _InfiniteStructure:
    """Rank decisions at infinity of ``(A, E, B)`` with one threshold (result of
    :func:`_infinite_structure`).

    ``impulse_controllable``: ``rank [U2' A V2, U2' B] = n - rank E``.  ``pd_index_one``:
    ``rank [E, B, A S_EB] = n`` with ``S_EB`` a basis of ``{x : E x in Im B}``, the condition
    for a PD feedback with an impulse-free closed loop and ``rank [E, B]`` finite poles
    (:func:`descriptor.place_pd`).
    """

    rank_E: int
    rank_EB: int
    impulse_controllable: bool
    pd_index_one: bool


def _infinite_structure(A, E, B, tol):
    """The :class:`_InfiniteStructure` of ``(A, E, B)`` (used by the reports and design)."""
    n = A.shape[0]
    rank_EB = _rank_EB(E, B, tol)
    if rank_EB == n:
        pd1 = True  # S_EB adds nothing: [E, B] alone has rank n
    else:
        S_EB = null_space(left_null_space(B, tol).T @ E, tol)
        pd1 = numerical_rank(np.hstack([E, B, A @ S_EB]), tol) == n
    return _InfiniteStructure(
        rank_E=_rank_E(E, tol),
        rank_EB=rank_EB,
        impulse_controllable=bool(_impulse_controllable(A, E, B, tol)),
        pd_index_one=bool(pd1),
    )


def _rank_E(E, tol):
    return numerical_rank(E, tol) if E.size else 0


def _unstable(eigs, discrete, offset):
    """Boolean mask of the modes that are not strictly inside the stability region."""
    eigs = np.asarray(eigs, dtype=complex)
    if discrete:
        return np.abs(eigs) >= 1.0 - offset
    return eigs.real >= -offset


def _check_offset(offset):
    return DEFAULT_OFFSET if offset is None else nonnegative_number(offset, "offset")


def _fmt_complex(z, digits=6):
    z = complex(z)
    re = round(z.real, digits) + 0.0
    im = round(z.imag, digits) + 0.0
    if im == 0:
        return f"{re:.{digits}g}"
    sign = "+" if im > 0 else "-"
    return f"{re:.{digits}g}{sign}{abs(im):.{digits}g}j"


def _fmt_values(w, limit=10):
    w = np.asarray(w, dtype=complex)
    if w.size == 0:
        return "[]"
    items = [_fmt_complex(z) for z in w[:limit]]
    if w.size > limit:
        items.append(f"... ({w.size} in all)")
    return "[" + ", ".join(items) + "]"


def _complex_list(w):
    """JSON form of a complex vector: a list of ``{"re": x, "im": y}``."""
    return [{"re": float(z.real), "im": float(z.imag)} for z in np.asarray(w, dtype=complex)]


def _structure_dict(st):
    out = {
        "shape": list(st.shape),
        "normal_rank": int(st.normal_rank),
        "regular": bool(st.regular),
        "index": None if st.index is None else int(st.index),
        "finite_eigenvalues": _complex_list(st.finite_eigenvalues),
        "infinite_divisors": [int(h) for h in st.infinite_divisors],
        "right_indices": [int(k) for k in st.right_indices],
        "left_indices": [int(k) for k in st.left_indices],
        "tol": float(st.tol),
    }
    if st.regular:
        out["n_finite"] = int(st.n_finite)
        out["n_impulsive"] = int(st.n_impulsive)
        out["n_nondynamic"] = int(st.n_nondynamic)
    return out


# --------------------------------------------------------------------------------------------
# the polynomial part of G: the one properness decision (is_proper, infinite_pole_structure,
# to_ss, to_tf)
# --------------------------------------------------------------------------------------------

#: A polynomial part of ``G`` that rests on a rank decision whose smallest kept singular
#: value is at most ``DECISION_MARGIN * tol`` is reported as close to the threshold (in the
#: message of :class:`~descriptor.exceptions.ImpulsiveSystemError` of
#: :func:`descriptor.to_ss`, or by an :class:`~descriptor.exceptions.IllConditionedWarning`
#: of :func:`descriptor.to_tf`).
DECISION_MARGIN = 10.0

#: A Markov parameter at infinity more than ``SIGNIFICANCE`` times larger than its
#: first-order change under perturbations within the tolerance is kept even when a rank
#: decision of the staircases judged its part negligible (see
#: ``_AtInfinity.significant_degrees``): a polynomial term is never dropped on such
#: evidence.
SIGNIFICANCE = 10.0


def _io_scaling(A, E, B, C):
    """Exponents ``kb, kc`` with ``||B 2^kb||_1`` and ``||C 2^kc||_1`` in ``(s/2, s]``.

    ``s = max(||A||_1, ||E||_1)``.  Scaling ``B`` and ``C`` by powers of two is exact and
    scales ``G`` by a constant, so it changes no rank decision of exact arithmetic; it
    makes the decisions independent of the units of the inputs and outputs.
    """
    scale = max(np.linalg.norm(A, 1), np.linalg.norm(E, 1))

    def exponent(M):
        norm = np.linalg.norm(M, 1) if M.size else 0.0
        if norm == 0.0 or scale == 0.0:
            return 0
        return int(np.floor(np.log2(scale / norm)))

    return exponent(B), exponent(C)


class _Decisions:
    """The rank decisions of a reduction at infinity: threshold and closest kept value.

    ``parent`` (another ``_Decisions``) carries over the closest decision of an earlier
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


def _controllable_part(F, G, B, X, decisions, first_tol=None):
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


def _entry_orders(Ei, Ai, Bi, Ci, tol, b_tol, c_tol):
    """Orders ``h_ij`` of the parts of ``(Ai, Ei)`` reached by ``Bi[:, j]`` and seen by
    ``Ci[i]``, and the ``_Decisions`` of each entry (``decisions[i][j]``).

    For each input column, the controllability staircase of ``[b_j, Ei - mu Ai]`` (first
    step at ``b_tol``), then the same staircase on the dual of the reached part with all
    the outputs (first step at ``c_tol``): what is left, of order ``h_j``, is reached by
    ``b_j`` and seen by ``Ci``.  On it, for each output row, the dual staircase with
    ``c_i`` alone leaves the order ``h_ij <= h_j``.  No split or rank decision on a reduced
    pencil follows, so rounding in the reduced ``E11`` cannot turn an infinite eigenvalue
    into a finite one; and an entry is decided within the part its column reaches and
    all outputs see, so no entry's order exceeds that of its column.
    """
    p, m = Ci.shape[0], Bi.shape[1]
    orders = np.zeros((p, m), dtype=int)
    decisions = [[None] * m for _ in range(p)]
    for j in range(m):
        dc = _Decisions(tol)
        Ec, Ac, _, Cc = _controllable_part(Ei, Ai, Bi[:, [j]], Ci, dc, b_tol)
        Eo, Ao, Co, _ = _controllable_part(Ec.T, Ac.T, Cc.T, np.zeros((0, len(Ec))), dc, c_tol)
        for i in range(p):
            do = _Decisions(tol, parent=dc)
            Er, _, _, _ = _controllable_part(Eo, Ao, Co[:, [i]], np.zeros((0, len(Eo))), do, c_tol)
            orders[i, j] = Er.shape[0]
            decisions[i][j] = do
    return orders, decisions


def _decoupling(split):
    """``R`` of the generalized Sylvester equation that decouples the split, and ``Dif``.

    ``Ef R - L Ei = -E12``, ``Af R - L Ai = -A12`` (LAPACK ``tgsyl`` on the real
    generalized Schur form of the finite part; ``(Ai, Ei)`` is triangular already), so that
    ``[[I, -L], [0, I]] Q^T (sE - A) Z [[I, R], [0, I]] = diag(sEf - Af, sEi - Ai)``.
    The second value is LAPACK's estimate of the separation ``Dif[(Af, Ef), (Ai, Ei)]``
    (Kågström and Poromaa 1996), ``inf`` when one part is empty and 0 when ``tgsyl``
    had to perturb the problem.
    """
    nf, ni = split.n_finite, split.n - split.n_finite
    if nf == 0 or ni == 0:
        return np.zeros((nf, ni)), np.inf
    S, T, Qf, Zf = _real_qz(split.Af, split.Ef)
    R, _, scale, dif, info = sla.lapack.dtgsyl(
        S,
        np.ascontiguousarray(split.Ai),
        -(Qf.T @ split.A12),
        T,
        np.ascontiguousarray(split.Ei),
        -(Qf.T @ split.E12),
        trans="N",
        ijob=1,
    )
    if info < 0:  # pragma: no cover - an argument error would be a bug here
        raise np.linalg.LinAlgError(f"LAPACK dtgsyl: argument {-info} had an illegal value")
    return Zf @ (R / scale), (float(dif) if info == 0 else 0.0)


@dataclass(frozen=True, eq=False)
class _AtInfinity:
    """The orthogonal split of a problem and its decoupled infinite part.

    ``split`` is the finite-first split of ``sE - A`` at ``tol``; ``B``, ``C`` are ``Q^T B``
    and ``C Z``; ``Bi``, ``Ci`` the input and the effective output matrices of the infinite
    subsystem ``(Ai, Ei)`` (``Ci + Cf R``), scaled by the powers of two of the problem;
    ``c_tol = tol (1 + ||R||_2)`` is the threshold of decisions on ``Ci``.
    """

    split: object
    B: np.ndarray
    C: np.ndarray
    Bi: np.ndarray
    Ci: np.ndarray
    tol: float
    c_tol: float

    def significant_degrees(self):
        """Degrees of the entries' polynomial parts judged from their coefficients.

        The Markov parameters at infinity of the decoupled infinite subsystem,
        ``m_k = -Ci (Ai^{-1} Ei)^k Ai^{-1} Bi`` (``N = Ai^{-1} Ei`` is exactly nilpotent in
        the split), are compared with their first-order change under perturbations of the
        data within the thresholds (``tol`` for ``Ai``, ``Ei``, ``Bi``; ``c_tol`` for
        ``Ci``): with ``x_l = N^l Ai^{-1} Bi`` and ``z_l = Ci N^l Ai^{-1}``,
        ``|dm_k| <= c_tol |x_k| + tol (|z_k| (1 + |x_0|) + sum_{l<k} |z_{k-1-l}|
        (|x_l| + |x_{l+1}|))``.  A coefficient more than ``SIGNIFICANCE`` times larger
        than this bound cannot be removed by a perturbation within the tolerance.  Returns
        the ``(p, m)`` array of the largest such ``k`` (0 if none) and the smallest ratio
        ``|m_k| / bound`` among them.
        """
        sp = self.split
        nu = max(sp.infinite_divisors, default=0)
        p, m = self.Ci.shape[0], self.Bi.shape[1]
        degrees = np.zeros((p, m), dtype=int)
        if nu < 2 or p == 0 or m == 0:
            return degrees, np.inf
        Ai, Ei = sp.Ai, sp.Ei
        X = [sla.solve_triangular(Ai, self.Bi, check_finite=False)]
        Z = [sla.solve_triangular(Ai, self.Ci.T, trans="T", check_finite=False).T]
        for _ in range(1, nu):
            X.append(sla.solve_triangular(Ai, Ei @ X[-1], check_finite=False))
            Z.append(sla.solve_triangular(Ai, (Z[-1] @ Ei).T, trans="T", check_finite=False).T)
        xn = [np.linalg.norm(x, axis=0) for x in X]
        zn = [np.linalg.norm(z, axis=1) for z in Z]
        ratio = np.inf
        for k in range(1, nu):
            bound = self.c_tol * xn[k][None, :] + self.tol * np.outer(zn[k], 1.0 + xn[0])
            for j in range(k):
                bound = bound + self.tol * np.outer(zn[k - 1 - j], xn[j] + xn[j + 1])
            value = np.abs(self.Ci @ X[k])
            big = value > SIGNIFICANCE * bound
            if big.any():
                degrees[big] = k
                ratio = min(ratio, float(np.min(value[big] / np.maximum(bound[big], 1e-300))))
        return degrees, ratio

    def entry_orders(self):
        """Orders ``h_ij`` and decisions of the staircases of every entry (see
        :func:`_entry_orders`); with more inputs than outputs on the dual system (fewer
        long staircases, the same orders in exact arithmetic)."""
        sp = self.split
        p, m = self.Ci.shape[0], self.Bi.shape[1]
        if m <= p:
            return _entry_orders(sp.Ei, sp.Ai, self.Bi, self.Ci, self.tol, None, self.c_tol)
        orders, decisions = _entry_orders(
            sp.Ei.T, sp.Ai.T, self.Ci.T, self.Bi.T, self.tol, self.c_tol, None
        )
        return orders.T, [list(row) for row in zip(*decisions, strict=True)]

    def shifted_orders(self):
        """``[t_1, t_2, ..., 0]``: ``t_k`` is the order of the part of ``(Ai, Ei)`` reached by
        ``(Ei Ai^{-1})^k Bi`` and seen by ``Ci`` (the controllability staircase, then the
        same on the dual), up to the first that vanishes.

        ``Ai (Ai^{-1} Ei)^k Ai^{-1} = (Ei Ai^{-1})^k``, so ``t_k`` is the rank of the block
        Hankel matrix of the Markov parameters ``m_k, m_{k+1}, ...`` at infinity, which is
        ``rank F^{k-1}`` for a minimal realization ``(F, G, H)`` of the polynomial part
        ``sum_k m_k mu^{-k}`` (``mu = 1/s``).  ``Ei Ai^{-1}`` is strictly block upper
        triangular in the split, so the sequence ends after at most ``max(h_i)`` steps.
        """
        sp = self.split
        Bk, t = self.Bi, []
        for _ in range(max(sp.infinite_divisors, default=0)):
            Bk = sp.Ei @ sla.solve_triangular(sp.Ai, Bk, check_finite=False)
            Ec, Ac, _, Cc = _controllable_part(sp.Ei, sp.Ai, Bk, self.Ci, _Decisions(self.tol))
            Eo, _, _, _ = _controllable_part(
                Ec.T, Ac.T, Cc.T, np.zeros((0, Ec.shape[0])), _Decisions(self.tol), self.c_tol
            )
            t.append(Eo.shape[0])
            if t[-1] == 0:
                break
        return t + [0]


def _at_infinity(split, B, C, tol, kb, kc, what):
    """The :class:`_AtInfinity` of a problem (IllPosedError when ``Dif <= tol``)."""
    nf = split.n_finite
    Bt, Ct = split.Q.T @ B, C @ split.Z
    R, dif = _decoupling(split)
    if not dif > tol:
        raise IllPosedError(
            f"{what}: the finite and the infinite eigenvalues of sE - A are not separated at "
            f"the rank threshold {tol:.3g}: LAPACK tgsyl estimates their separation "
            f"Dif = {dif:.3g}, so a perturbation of the data smaller than the threshold "
            "moves a finite eigenvalue of enormous modulus to infinity and changes the "
            "split of the transfer matrix into its proper and polynomial parts arbitrarily; "
            "pass an atol below Dif to trust the split as computed, or one above the small "
            "singular values of E to treat such eigenvalues as infinite"
        )
    Ci = np.ldexp(Ct[:, nf:] + Ct[:, :nf] @ R, kc)
    c_tol = tol * (1.0 + (np.linalg.norm(R, 2) if R.size else 0.0))
    return _AtInfinity(split, Bt, Ct, np.ldexp(Bt[nf:], kb), Ci, tol, c_tol)


@dataclass(frozen=True, eq=False)
class _PolynomialPart:
    """The decision on the polynomial part of ``G`` (result of :func:`_polynomial_part`).

    ``degrees[i, j]`` is the degree decided for entry ``(i, j)``: the staircase order
    ``h_ij - 1`` (``structural``), raised to the last coefficient that no perturbation
    within the tolerance can remove (``significant``, smallest margin ``ratio``).  For
    index <= 1, ``elimination`` is the orthogonal elimination of the algebraic part and
    ``inf`` is None; otherwise ``inf`` is the decoupled split.  ``infinite_divisors`` are
    those of ``sE - A`` at ``tol``.
    """

    tol: float
    infinite_divisors: tuple
    elimination: object
    inf: object
    degrees: np.ndarray
    structural: np.ndarray
    significant: np.ndarray
    ratio: float
    decisions: tuple

    @property
    def degree(self):
        """Degree of the polynomial part of ``G`` (0: ``G`` is proper)."""
        return int(self.degrees.max(initial=0))

    def closeness_text(self):
        """Text for a polynomial part whose staircase decision is close to the threshold
        (empty when none is)."""
        p, m = self.structural.shape
        close = [
            self.decisions[i][j].closest
            for i in range(p)
            for j in range(m)
            if self.structural[i, j] > 0 and self.decisions[i][j].close
        ]
        if not close:
            return ""
        _, value, threshold = min(close)
        return (
            f"; the decision rests on a singular value {value:.3g} within a factor "
            f"{DECISION_MARGIN:g} of its rank threshold {threshold:.3g} (a larger atol may "
            "judge it negligible)"
        )

    @property
    def kept_by_coefficients(self):
        """Terms the staircases judged negligible but the coefficient test kept."""
        return bool(np.any(self.significant > self.structural))

    def transfer_pole_orders(self):
        """Orders of the poles at infinity of ``G`` (sorted), the largest equal to ``degree``.

        A vector ``G`` (one input or one output) has a single pole at infinity, of order
        ``degree``.  Otherwise, with ``t_k`` of :meth:`_AtInfinity.shifted_orders` (the
        ranks of the powers of the state matrix of a minimal realization of the polynomial
        part in ``mu = 1/s``), ``t_k - t_{k+1}`` poles have order ``>= k``.  The largest
        order is the per-entry decision (the degree of the polynomial part); where the
        rank decisions of the two computations fall on either side of the threshold, the
        orders are capped at ``degree`` and the largest is set to it, so that every
        function reports the one decision.
        """
        d = self.degree
        if d == 0:
            return ()
        if min(self.degrees.shape) == 1:
            return (d,)
        t = self.inf.shifted_orders()
        at_least = [max(t[k] - t[k + 1], 0) for k in range(len(t) - 1)] + [0]
        orders = []
        for k in range(len(at_least) - 1):  # order k + 1
            orders += [min(k + 1, d)] * max(at_least[k] - at_least[k + 1], 0)
        orders = sorted(orders) or [d]
        orders[-1] = d
        return tuple(orders)


def _polynomial_part(A, B, C, E, *, atol, rtol, what):
    """The one decision on the polynomial part of ``G = C (sE - A)^{-1} B + D``.

    Used by :func:`is_proper`, :func:`infinite_pole_structure`, :func:`descriptor.to_ss`
    and :func:`descriptor.to_tf`.  The threshold is ``rank_tolerance(A, E, B 2^kb,
    C 2^kc)`` with ``B`` and ``C`` scaled by powers of two to the norm of ``(A, E)`` (see
    :func:`_io_scaling`; ``D`` does not enter the polynomial part).  Index <= 1 (the
    orthogonal elimination succeeds): proper.  Otherwise the finite-first split, the
    decoupling ``R`` (IllPosedError when ``Dif <= tol``), the staircase orders of every
    entry and the coefficient test.  A singular pencil raises SingularPencilError naming
    ``what``.
    """
    n, m = B.shape
    p = C.shape[0]
    kb, kc = _io_scaling(A, E, B, C)
    tol = rank_tolerance(A, E, np.ldexp(B, kb), np.ldexp(C, kc), atol=atol, rtol=rtol)
    zeros = np.zeros((p, m), dtype=int)
    nothing = dict(degrees=zeros, structural=zeros, significant=zeros, ratio=np.inf)
    if n == 0:
        return _PolynomialPart(tol, (), None, None, decisions=(), **nothing)
    svd_E = svd(E)
    check_scaling(A, E, tol, atol=atol, rtol=rtol, n=max(n, m, p), svd_E=svd_E, what=what)
    el = eliminate_index1(A, B, E, tol, svd_E=svd_E)
    if el is not None:
        return _PolynomialPart(tol, (1,) * (n - el.r), el, None, decisions=(), **nothing)
    try:
        split = finite_infinite_split(A, E, order="finite_first", **_kw(tol))
    except SingularPencilError as exc:
        raise _singular_error(exc, tol, what) from None
    divisors = tuple(int(h) for h in split.infinite_divisors)
    if m == 0 or p == 0:
        return _PolynomialPart(tol, divisors, None, None, decisions=(), **nothing)
    inf = _at_infinity(split, B, C, tol, kb, kc, what)
    orders, decisions = inf.entry_orders()
    structural = np.maximum(orders - 1, 0)
    significant, ratio = inf.significant_degrees()
    return _PolynomialPart(
        tol,
        divisors,
        None,
        inf,
        degrees=np.maximum(structural, significant),
        structural=structural,
        significant=significant,
        ratio=ratio,
        decisions=tuple(tuple(row) for row in decisions),
    )


# --------------------------------------------------------------------------------------------
# structure, index, impulse-freeness, properness
# --------------------------------------------------------------------------------------------


def structure(sys, *, atol=None, rtol=None):
    """Kronecker structure of the pencil ``sE - A`` of a descriptor system.

    Parameters
    ----------
    sys : DescriptorStateSpace
        The system (a ``control.StateSpace`` or ``TransferFunction`` is converted).
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E`` (see :mod:`descriptor.tolerance`).

    Returns
    -------
    PencilStructure
        Finite poles (``finite_eigenvalues``), orders of the Jordan blocks at infinity
        (``infinite_divisors``), ``index``, ``n_finite``, ``n_impulsive`` and
        ``n_nondynamic`` (see :func:`descriptor.pencil.pencil_structure`).

    Raises
    ------
    ArgumentError
        ``sys`` is not a system, or a tolerance is invalid.

    Notes
    -----
    Each Jordan block of order ``h`` at infinity carries one non-dynamic mode and ``h - 1``
    impulsive modes (Verghese, Lévy and Kailath 1981); the index is the largest ``h`` (0
    when ``E`` is nonsingular).  A singular pencil is described, not refused.

    References
    ----------
    G. C. Verghese, B. C. Lévy and T. Kailath, IEEE Trans. Automat. Control 26 (1981)
    811-831.
    P. Van Dooren, "The computation of Kronecker's canonical form of a singular pencil",
    Linear Algebra Appl. 27 (1979) 103-140.

    Examples
    --------
    A chain ``x1 = x2'``, ``0 = x2 - u`` (``E`` nilpotent of order 2, ``A = I``) has no
    finite pole and one Jordan block of order 2 at infinity.

    >>> import numpy as np
    >>> import descriptor as ds
    >>> G = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]])   # G(s) = s
    >>> st = ds.structure(G)
    >>> st.n_finite, st.infinite_divisors, st.index, st.n_impulsive
    (0, (2,), 2, 1)
    """
    sys = _as_descriptor(sys, "structure")
    A, _, _, _, E = _data(sys)
    return pencil_structure(A, E, atol=atol, rtol=rtol)


def index(sys, *, atol=None, rtol=None):
    """Index of a regular descriptor system: the largest order of a Jordan block at
    infinity of ``sE - A`` (0 when ``E`` is nonsingular).

    Parameters
    ----------
    sys : DescriptorStateSpace
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E``.

    Returns
    -------
    int

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold (the index is not defined).

    Notes
    -----
    This is the (differentiation) index of the differential-algebraic equation
    ``E x' = A x + B u``: the nilpotency index of ``N`` in the Weierstrass form
    ``P E Q = diag(I, N)``, ``P A Q = diag(J, I)``.  It is read off the orthogonal
    staircase reduction of :func:`structure`.

    References
    ----------
    L. Dai, *Singular Control Systems*, Springer 1989.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> E = np.diag([1.0, 0.0]); A = np.array([[-1.0, 0.0], [0.0, 1.0]])
    >>> ds.index(ds.dss(A, [[1], [1]], [[1, 1]], 0, E))
    1
    """
    st = structure(sys, atol=atol, rtol=rtol)
    if not st.regular:
        raise SingularPencilError(
            f"the index needs a regular pencil: sE - A is singular (normal rank "
            f"{st.normal_rank} < {st.shape[0]})",
            normal_rank=st.normal_rank,
            size=st.shape[0],
        )
    return int(st.index)


def is_impulse_free(sys, *, atol=None, rtol=None):
    """True when the system has no impulsive mode (index at most 1).

    Parameters
    ----------
    sys : DescriptorStateSpace
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E``.

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.

    Notes
    -----
    Impulse-free means ``deg det(sE - A) = rank E``, equivalently
    ``rank [[E, 0], [A, E]] = n + rank E``, equivalently (with the SVD
    ``E = U diag(S, 0) V^T`` and ``U2``, ``V2`` the trailing singular vectors)
    ``U2^T A V2`` nonsingular, which is the test used (Dai 1989; Verghese, Lévy and
    Kailath 1981).  It is a property of the pencil: the transfer matrix of a system that is
    not impulse-free may still be proper (see :func:`is_proper`).

    References
    ----------
    L. Dai, *Singular Control Systems*, Springer 1989.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> E = np.diag([1.0, 0.0]); A = np.array([[-1.0, 0.0], [0.0, 1.0]])
    >>> ds.is_impulse_free(ds.dss(A, [[1], [1]], [[1, 1]], 0, E))
    True
    >>> ds.is_impulse_free(ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]]))
    False
    """
    sys = _as_descriptor(sys, "is_impulse_free")
    A, _, _, _, E = _data(sys)
    tol = rank_tolerance(A, E, atol=atol, rtol=rtol)
    check_scaling(A, E, tol, atol=atol, rtol=rtol, what="is_impulse_free")
    _check_regular(A, E, tol, "is_impulse_free")
    return _impulse_controllable(A, E, np.zeros((A.shape[0], 0)), tol)


@dataclass(frozen=True, eq=False, repr=False)
class InfinitePoleStructure:
    """Infinite poles of a descriptor system (result of :func:`infinite_pole_structure`).

    Attributes
    ----------
    infinite_divisors : tuple of int
        Orders ``h_i`` of the Jordan blocks at infinity of ``sE - A`` (sorted).
    pole_orders : tuple of int
        Orders of the infinite poles of the realization: ``h_i - 1`` for every block with
        ``h_i >= 2``; their sum is the number of impulsive modes.
    transfer_pole_orders : tuple of int
        Orders of the poles at infinity of the transfer matrix ``G(s)`` (its
        Smith-McMillan structure at infinity), from a realization without uncontrollable
        or unobservable infinite eigenvalues.  Empty exactly when ``G`` is proper.
    tol : float
        Rank threshold of the problem (data ``A, E`` and ``B, C`` scaled by powers of two
        to the norm of ``(A, E)``, see :func:`is_proper`).
    """

    infinite_divisors: tuple
    pole_orders: tuple
    transfer_pole_orders: tuple
    tol: float

    @property
    def n_impulsive(self):
        """Number of impulsive modes, ``sum(h_i - 1)``."""
        return int(sum(self.pole_orders))

    @property
    def proper(self):
        """True when ``G(s)`` is proper (bounded as ``s -> infinity``)."""
        return not self.transfer_pole_orders

    @property
    def polynomial_degree(self):
        """Degree of the polynomial part of ``G`` (0 for a proper ``G``)."""
        return int(max(self.transfer_pole_orders, default=0))

    def to_dict(self):
        """JSON-serializable dictionary."""
        return {
            "infinite_divisors": list(self.infinite_divisors),
            "pole_orders": list(self.pole_orders),
            "transfer_pole_orders": list(self.transfer_pole_orders),
            "n_impulsive": self.n_impulsive,
            "proper": self.proper,
            "polynomial_degree": self.polynomial_degree,
            "tol": float(self.tol),
        }

    def __repr__(self):
        return (
            f"InfinitePoleStructure(infinite_divisors={self.infinite_divisors}, "
            f"pole_orders={self.pole_orders}, transfer_pole_orders={self.transfer_pole_orders}, "
            f"proper={self.proper})"
        )


def _infinite_poles(A, B, C, E, atol, rtol, what):
    """The :class:`InfinitePoleStructure` from the one decision of :func:`_polynomial_part`."""
    part = _polynomial_part(A, B, C, E, atol=atol, rtol=rtol, what=what)
    div = part.infinite_divisors
    return InfinitePoleStructure(
        infinite_divisors=tuple(sorted(int(h) for h in div)),
        pole_orders=tuple(sorted(int(h) - 1 for h in div if h >= 2)),
        transfer_pole_orders=part.transfer_pole_orders(),
        tol=float(part.tol),
    )


def infinite_pole_structure(sys, *, atol=None, rtol=None):
    """Infinite poles of the realization and of the transfer matrix.

    Parameters
    ----------
    sys : DescriptorStateSpace
    atol, rtol : float, optional
        Tolerances of the rank decisions: one threshold over ``A, E`` and ``B, C`` scaled
        by powers of two to the norm of ``(A, E)`` (see :func:`is_proper`).

    Returns
    -------
    InfinitePoleStructure
        ``infinite_divisors`` of ``sE - A``, the ``pole_orders`` of the realization, the
        ``transfer_pole_orders`` of ``G`` and the derived ``proper`` and
        ``polynomial_degree``.

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.
    IllPosedError
        The finite and the infinite eigenvalues are not separated at the threshold, so the
        polynomial part of ``G`` is not determined by the data (see :func:`is_proper`).

    Notes
    -----
    A Jordan block of order ``h`` at infinity is an infinite pole of order ``h - 1`` of the
    realization (SLICOT AG08BD, Verghese, Van Dooren and Kailath 1979).  Whether ``G`` has
    poles at infinity, and the largest order (the degree of its polynomial part), is the
    decision of :func:`is_proper`, which :func:`descriptor.to_ss` and
    :func:`descriptor.to_tf` share.  The orders of the poles at infinity of ``G`` (its
    Smith-McMillan structure at infinity) are those of a realization that is controllable
    and observable at infinity: on the decoupled infinite subsystem ``(Ai, Ei, Bi,
    Ci + Cf R)`` of that decision, the generalized controllability staircase (Varga 1990) of
    ``[Bi, Ei - mu Ai]`` (``mu = 1/s``, ``Ai^{-1} Ei`` nilpotent) removes the infinite
    eigenvalues that ``B`` does not reach, and the same on the dual those that ``C`` does
    not see; the removed parts do not enter ``G``.  On such a realization, in Weierstrass
    coordinates with fast subsystem ``(N, B2, C2)``, ``(N, B2)`` is controllable and
    ``(N, C2)`` observable, so the polynomial part ``-sum_{k>=1} s^k C2 N^k B2`` of ``G``
    has the pole structure of ``mu C2 (mu I - N)^{-1} B2`` at ``mu = 0``: the Jordan
    structure of ``N`` lowered by one (Verghese, Van Dooren and Kailath 1979).  The
    largest order is the degree decided by :func:`is_proper`; where the Jordan structure
    of the reduced pencil (a further rank decision) differs from it at the threshold, the
    orders are capped at that degree and the largest is set to it.

    References
    ----------
    G. Verghese, P. Van Dooren and T. Kailath, "Properties of the system matrix of a
    generalized state-space system", Int. J. Control 30 (1979) 235-243.
    A. Varga, "Computation of irreducible generalized state-space realizations",
    Kybernetika 26 (1990) 89-106.
    A. Varga, DescriptorSystems.jl, ``isproper`` and ``gpoleinfo``.

    Examples
    --------
    ``G(s) = s`` (a chain of length 2) has one infinite pole of order 1; adding an
    impulsive mode that the input cannot reach does not change ``G``:

    >>> import numpy as np
    >>> import descriptor as ds
    >>> G = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]])
    >>> ds.infinite_pole_structure(G).transfer_pole_orders
    (1,)
    >>> E = np.eye(2, k=1); B = np.array([[1.0], [0.0]]); C = np.array([[1.0, 1.0]])
    >>> ips = ds.infinite_pole_structure(ds.dss(np.eye(2), B, C, 0, E))  # G(s) = -1
    >>> ips.pole_orders, ips.transfer_pole_orders, ips.proper
    ((1,), (), True)
    """
    sys = _as_descriptor(sys, "infinite_pole_structure")
    A, B, C, _, E = _data(sys)
    return _infinite_poles(A, B, C, E, atol, rtol, "infinite_pole_structure")


def is_proper(sys, *, atol=None, rtol=None):
    """True when the transfer matrix ``G(s) = C (sE - A)^{-1} B + D`` is proper.

    Proper means bounded as ``s -> infinity`` (no polynomial part).  This is not the same
    as impulse-free (:func:`is_impulse_free`): impulsive modes that the input does not
    excite or the output does not see leave ``G`` proper.  It is the decision of
    :func:`descriptor.to_ss` (which succeeds exactly when this is True) and of the
    polynomial part kept by :func:`descriptor.to_tf`.

    Parameters
    ----------
    sys : DescriptorStateSpace
    atol, rtol : float, optional
        Tolerances: one threshold ``max(atol, rtol * max ||M||_1)`` over ``A, E`` and
        ``B, C`` scaled by powers of two to the norm of ``(A, E)`` (``D`` does not enter
        the polynomial part).

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.
    IllPosedError
        (Higher index only.)  The finite and the infinite eigenvalues are not separated at
        the threshold (LAPACK's estimate of ``Dif[(Af, Ef), (Ai, Ei)]`` is at most
        ``tol``): a perturbation within the tolerance moves a finite eigenvalue of enormous
        modulus to infinity, so properness is not determined by the data.

    Notes
    -----
    *Threshold.*  ``B`` and ``C`` are first scaled by powers of two so that their norms
    are within a factor 2 of that of ``(A, E)``: exact, and ``G`` is only scaled by a
    constant, so the verdict does not depend on the units of the inputs and outputs.

    *Index <= 1* (``A22`` nonsingular in the SVD coordinates of ``E``): proper.

    *Higher index.*  ``G`` has a polynomial part exactly when an impulsive mode is both
    reachable and seen at infinity.  The orthogonal finite-first split
    ``Q^T (sE - A) Z = [[sEf - Af, sE12 - A12], [0, sEi - Ai]]`` (``Ai^{-1} Ei`` nilpotent)
    and the generalized Sylvester equation that removes the coupling (``R``, LAPACK
    ``tgsyl``) give the infinite subsystem ``(Ai, Ei, Bi, Ci + Cf R)``, whose polynomial
    part is that of ``G``; decisions on its output matrix use ``tol (1 + ||R||_2)``, the
    image of a perturbation of ``C`` of the size of the threshold.  For each entry
    ``(i, j)`` a controllability staircase of ``[b_j, Ei - mu Ai]`` (``mu = 1/s``) and one
    of the dual of its reachable part with ``c_i`` keep the part that is controllable and
    observable at infinity (Varga 1990).  Reached from one vector it is cyclic: a single
    Jordan block at infinity whose order ``h`` is its size, with ``c N^{h-1} b != 0`` on
    it, so the entry has a polynomial part of degree exactly ``h - 1`` (Verghese, Van
    Dooren and Kailath 1979).  No pencil made by the reductions is split again, so
    rounding cannot turn an infinite eigenvalue into a finite one.  Rank decisions on such
    Krylov-type staircases are ill-conditioned for small Markov parameters of long chains
    (a chain of order 3 whose coefficient of ``s^2`` is ``d`` has a last pivot of order
    ``d^3``), so each Markov parameter ``m_k = -Ci' N^k Ai^{-1} Bi`` of the decoupled
    infinite part is also compared with its first-order change under all perturbations
    of the data within the threshold: a coefficient that no such perturbation can remove
    is never dropped, whatever the staircase decided.  ``G`` is proper iff every entry has
    degree 0.

    References
    ----------
    A. Varga, "Computation of irreducible generalized state-space realizations",
    Kybernetika 26 (1990) 89-106; DescriptorSystems.jl ``isproper``.
    G. Verghese, P. Van Dooren and T. Kailath, Int. J. Control 30 (1979) 235-243.
    B. Kågström and P. Poromaa, "LAPACK-style algorithms and software for solving the
    generalized Sylvester equation and estimating the separation between regular matrix
    pairs", ACM Trans. Math. Software 22 (1996) 78-103.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> ds.is_proper(ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]]))  # s
    False
    >>> E = np.eye(2, k=1)
    >>> ds.is_proper(ds.dss(np.eye(2), [[1], [0]], [[1, 1]], 0, E))   # G(s) = -1
    True
    """
    sys = _as_descriptor(sys, "is_proper")
    A, B, C, _, E = _data(sys)
    return _polynomial_part(A, B, C, E, atol=atol, rtol=rtol, what="is_proper").degree == 0


# --------------------------------------------------------------------------------------------
# controllability and observability
# --------------------------------------------------------------------------------------------


def _prepare_ctrb(sys, atol, rtol, what, dual=False, check=False):
    sys = _as_descriptor(sys, what)
    A, B, C, _, E = _data(sys)
    if dual:
        A, E, B = A.T, E.T, C.T
    # the tolerance is that of the original data (transposition changes the 1-norm)
    tol = rank_tolerance(sys.A, sys.E, sys.C if dual else sys.B, atol=atol, rtol=rtol)
    if check:
        _check_regular(A, E, tol, what)
    return sys, A, E, B, tol


def is_r_controllable(sys, *, atol=None, rtol=None):
    """True when every finite mode is controllable: ``rank [sE - A, B] = n`` for all
    finite ``s`` (R-controllability, controllability within the reachable set).

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, B``.

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold (the message gives the normal rank).

    Notes
    -----
    R-controllability (Yip and Sincovec 1981; Dai 1989) is the controllability of the slow
    subsystem ``(J, B1)`` of the Weierstrass form.  For regular ``sE - A`` the
    ``n x (n + m)`` pencil ``[sE - A, B]`` has full normal rank ``n``, and its finite
    eigenvalues, with their multiplicities, are the points where its rank drops: the
    input-decoupling zeros (Rosenbrock 1970; Van Dooren 1981), i.e. the uncontrollable
    finite modes.  They are computed by the orthogonal staircase reduction of
    :func:`descriptor.pencil.kronecker_like_form` after the infinite part of ``sE - A`` has
    been deflated by the orthogonal finite/infinite split (``sEi - Ai`` is unimodular, so
    the finite zeros of ``[sE - A, B]`` are those of ``[sEf - Af, Bf]``).  R-controllable
    means there is none.

    The rounding noise of a staircase grows along the controllability chain (like
    ``(||A|| / sigma)^k`` over ``k`` steps with pivots ``sigma``), so a genuine small pivot
    early in the chain can hide an uncontrollable mode from the later rank decisions.  The
    definition is therefore also applied directly: an eigenvalue ``lambda`` of the part
    that the staircase found controllable, with left eigenvector ``y``, is marked
    uncontrollable when ``||y^H [A1 - lambda E1, B1]|| <= tol ||y||`` (``tol`` scaled by
    ``max(1, (||A1||_1 + |lambda| ||E1||_1) / s)``, ``s`` the data scale of ``tol``), which implies
    ``sigma_min [A1 - lambda E1, B1] <= tol``; the marked modes are split off by an ordered
    generalized Schur form.  Each test errs only towards "controllable" (the direct test misses
    defective, ill-conditioned modes that the staircase finds), so their union is
    reported.  The same computation gives the modes that :func:`descriptor.place` and
    :func:`descriptor.place_pd` keep, so the design functions and the reports never
    disagree.  For long single-input chains (6 to 10 states) ending in a defective
    uncontrollable mode, random tests needed up to 10 times the default threshold, while
    the nonzero ranks stayed more than ``1e6`` times above it; if a verdict matters, check
    that it does not change with a larger ``rtol``.

    References
    ----------
    E. L. Yip and R. F. Sincovec, IEEE Trans. Automat. Control 26 (1981) 702-707.
    H. H. Rosenbrock, *State-space and Multivariable Theory*, Nelson 1970.
    P. Van Dooren, "The generalized eigenstructure problem in linear system theory",
    IEEE Trans. Automat. Control 26 (1981) 111-129.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> A = np.diag([-1.0, -2.0, 1.0]); E = np.diag([1.0, 1.0, 0.0])
    >>> B = np.array([[1.0], [0.0], [1.0]])          # the mode -2 is not reached
    >>> sys = ds.dss(A, B, np.ones((1, 3)), 0, E)
    >>> ds.is_r_controllable(sys), ds.is_impulse_controllable(sys)
    (False, True)
    """
    _, A, E, B, tol = _prepare_ctrb(sys, atol, rtol, "is_r_controllable")
    return _uncontrollable_modes(A, E, B, tol, "is_r_controllable").size == 0


def is_impulse_controllable(sys, *, atol=None, rtol=None):
    """True when the system is impulse controllable.

    Impulse controllable: from every initial state an admissible input makes the state
    response free of impulses (Cobb 1984; Dai 1989).

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, B``.

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.

    Notes
    -----
    The rank test is ``rank [[E, 0, 0], [A, E, B]] = n + rank E``, equivalently
    ``rank [E, A S_inf, B] = n`` with ``S_inf`` a basis of ``ker E`` (Dai 1989; Ishihara and
    Terra 2001).  With the SVD ``E = U diag(S, 0) V^T`` and ``U2``, ``V2`` the trailing
    singular vectors, the big matrix is orthogonally equivalent to
    ``diag(S, S, [U2^T A V2, U2^T B])`` up to eliminations, so the test used is
    ``rank [U2^T A V2, U2^T B] = n - rank E``: one SVD of ``E`` and one of an
    ``(n - r) x (n - r + m)`` matrix.  In Weierstrass coordinates it reads
    ``ker N + Im [B2, N B2, ...] = R^{n2}``.  Equivalently, every Jordan block at infinity
    of the pencil ``[sE - A, B]`` has order 1.  For regular square systems it is also
    equivalent to the existence of a state feedback ``u = -K x + v`` with an impulse-free
    closed loop (Ishihara and Terra 2001).

    References
    ----------
    D. Cobb, IEEE Trans. Automat. Control 29 (1984) 1076-1082.
    L. Dai, *Singular Control Systems*, Springer 1989.
    J. Y. Ishihara and M. H. Terra, IEEE Trans. Automat. Control 46 (2001) 991-994.

    Examples
    --------
    The chain ``E = [[0, 1], [0, 0]]``, ``A = I``: an input on the second equation reaches
    the impulsive mode, one on the first does not.

    >>> import numpy as np
    >>> import descriptor as ds
    >>> E = np.eye(2, k=1); C = np.ones((1, 2))
    >>> ds.is_impulse_controllable(ds.dss(np.eye(2), [[0], [1]], C, 0, E))
    True
    >>> ds.is_impulse_controllable(ds.dss(np.eye(2), [[1], [0]], C, 0, E))
    False
    """
    _, A, E, B, tol = _prepare_ctrb(sys, atol, rtol, "is_impulse_controllable", check=True)
    return _impulse_controllable(A, E, B, tol)


def is_c_controllable(sys, *, atol=None, rtol=None):
    """True when the system is completely (C-) controllable.

    C-controllable: R-controllable and ``rank [E, B] = n`` (Yip and Sincovec 1981), i.e.
    every state can be reached from every consistent initial state; equivalently both the
    slow subsystem ``(J, B1)`` and the fast subsystem ``(N, B2)`` of the Weierstrass form
    are controllable.

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, B``.

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.

    Notes
    -----
    ``rank [E, B] = n`` implies impulse controllability.  It is necessary and sufficient
    for a derivative feedback ``Kd`` with ``E + B Kd`` nonsingular, so C-controllability is
    the condition for placing all ``n`` closed-loop poles by PD feedback.

    References
    ----------
    E. L. Yip and R. F. Sincovec, IEEE Trans. Automat. Control 26 (1981) 702-707.
    L. Dai, *Singular Control Systems*, Springer 1989.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> E = np.eye(2, k=1); C = np.ones((1, 2))
    >>> ds.is_c_controllable(ds.dss(np.eye(2), [[0], [1]], C, 0, E))   # rank [E, B] = 2
    True
    """
    _, A, E, B, tol = _prepare_ctrb(sys, atol, rtol, "is_c_controllable")
    if _uncontrollable_modes(A, E, B, tol, "is_c_controllable").size:
        return False
    return _rank_EB(E, B, tol) == A.shape[0]


def is_stabilizable(sys, *, atol=None, rtol=None, offset=None):
    """True when a state feedback can make the system stable and impulse-free.

    Descriptor stabilizability (Dai 1989): every uncontrollable finite mode is stable and
    the system is impulse controllable; then a proportional feedback ``u = -K x + v`` makes
    the closed loop regular, impulse-free and stable.

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system, continuous or discrete time.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, B``.
    offset : float, optional
        Stability-boundary offset ``beta`` (default ``sqrt(eps)``, as DescriptorSystems.jl):
        a mode is stable when ``Re lambda < -beta`` (continuous time) or
        ``|lambda| < 1 - beta`` (discrete time).  Modes on the boundary (``Re lambda = 0``,
        ``|lambda| = 1``) are unstable, and so are those within ``beta`` of it, whose
        computed location cannot decide the side.

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.
    ArgumentError
        ``offset`` negative or not a number.

    Notes
    -----
    The uncontrollable finite modes are the finite eigenvalues of ``[sE - A, B]`` (see
    :func:`is_r_controllable`); the condition is ``rank [sE - A, B] = n`` on the closed
    unstable region together with impulse controllability.  For a discrete-time system
    the impulse condition is the same rank test on the non-causal modes.

    References
    ----------
    L. Dai, *Singular Control Systems*, Springer 1989.
    A. Varga, DescriptorSystems.jl, ``isstable`` (the boundary offset).

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> A = np.diag([1.0, -2.0]); B = np.array([[1.0], [0.0]]); C = np.ones((1, 2))
    >>> ds.is_stabilizable(ds.dss(A, B, C, 0, np.eye(2)))     # the mode -2 is stable
    True
    >>> A = np.diag([-1.0, 0.0])                               # an uncontrollable integrator
    >>> ds.is_stabilizable(ds.dss(A, B, C, 0, np.eye(2)))
    False
    """
    offset = _check_offset(offset)
    sys, A, E, B, tol = _prepare_ctrb(sys, atol, rtol, "is_stabilizable")
    modes = _uncontrollable_modes(A, E, B, tol, "is_stabilizable")
    if np.any(_unstable(modes, _is_discrete(sys), offset)):
        return False
    return _impulse_controllable(A, E, B, tol)


def is_r_observable(sys, *, atol=None, rtol=None):
    """True when every finite mode is observable: ``rank [sE - A; C] = n`` for all finite
    ``s`` (the dual of :func:`is_r_controllable`).

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, C``.

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.

    Notes
    -----
    The unobservable finite modes are the finite eigenvalues of the ``(n + p) x n`` pencil
    ``[sE - A; C]``, the output-decoupling zeros; they are computed on the transposed
    pencil ``[sE^T - A^T, C^T]`` with the threshold of the data ``A, E, C``.

    References
    ----------
    E. L. Yip and R. F. Sincovec, IEEE Trans. Automat. Control 26 (1981) 702-707.
    D. Cobb, IEEE Trans. Automat. Control 29 (1984) 1076-1082 (duality).

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> A = np.diag([-1.0, -2.0]); C = np.array([[1.0, 0.0]])   # -2 is not seen
    >>> ds.is_r_observable(ds.dss(A, np.ones((2, 1)), C, 0, np.eye(2)))
    False
    """
    _, A, E, B, tol = _prepare_ctrb(sys, atol, rtol, "is_r_observable", dual=True)
    return _uncontrollable_modes(A, E, B, tol, "is_r_observable").size == 0


def is_impulse_observable(sys, *, atol=None, rtol=None):
    """True when the system is impulse observable (the dual of
    :func:`is_impulse_controllable`): every impulsive behaviour of the state shows in the
    output.

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, C``.

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.

    Notes
    -----
    The rank test is ``rank [[E, A], [0, E], [0, C]] = n + rank E``, equivalently
    ``rank [E; T_inf^T A; C] = n`` with ``T_inf`` a basis of ``ker E^T``; it is decided as
    ``rank [U2^T A V2; C V2] = n - rank E`` in the SVD coordinates of ``E`` (Dai 1989;
    Ishihara and Terra 2001).

    References
    ----------
    D. Cobb, IEEE Trans. Automat. Control 29 (1984) 1076-1082.
    J. Y. Ishihara and M. H. Terra, IEEE Trans. Automat. Control 46 (2001) 991-994.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> E = np.eye(2, k=1); B = np.ones((2, 1))
    >>> ds.is_impulse_observable(ds.dss(np.eye(2), B, [[1, 0]], 0, E))
    True
    >>> ds.is_impulse_observable(ds.dss(np.eye(2), B, [[0, 1]], 0, E))
    False
    """
    _, A, E, B, tol = _prepare_ctrb(sys, atol, rtol, "is_impulse_observable", dual=True, check=True)
    return _impulse_controllable(A, E, B, tol)


def is_c_observable(sys, *, atol=None, rtol=None):
    """True when the system is completely (C-) observable: R-observable and
    ``rank [E; C] = n`` (the dual of :func:`is_c_controllable`).

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, C``.

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.

    Notes
    -----
    Equivalently both ``(J, C1)`` and ``(N, C2)`` of the Weierstrass form are observable;
    ``rank [E; C] = n`` implies impulse observability.

    References
    ----------
    E. L. Yip and R. F. Sincovec, IEEE Trans. Automat. Control 26 (1981) 702-707.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> E = np.eye(2, k=1); B = np.ones((2, 1))
    >>> ds.is_c_observable(ds.dss(np.eye(2), B, [[1, 0]], 0, E))
    True
    """
    _, A, E, B, tol = _prepare_ctrb(sys, atol, rtol, "is_c_observable", dual=True)
    if _uncontrollable_modes(A, E, B, tol, "is_c_observable").size:
        return False
    return _rank_EB(E, B, tol) == A.shape[0]


def is_detectable(sys, *, atol=None, rtol=None, offset=None):
    """True when every unobservable finite mode is stable and the system is impulse
    observable (the dual of :func:`is_stabilizable`): an observer with an impulse-free,
    stable error dynamics exists.

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system, continuous or discrete time.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, C``.
    offset : float, optional
        Stability-boundary offset (see :func:`is_stabilizable`; default ``sqrt(eps)``).

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.
    ArgumentError
        ``offset`` negative or not a number.

    Notes
    -----
    The unobservable finite modes are the finite eigenvalues of ``[sE - A; C]``.

    References
    ----------
    L. Dai, *Singular Control Systems*, Springer 1989.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> A = np.diag([-1.0, 2.0]); C = np.array([[1.0, 0.0]])   # 2 is unstable, unseen
    >>> ds.is_detectable(ds.dss(A, np.ones((2, 1)), C, 0, np.eye(2)))
    False
    """
    offset = _check_offset(offset)
    sys, A, E, B, tol = _prepare_ctrb(sys, atol, rtol, "is_detectable", dual=True)
    modes = _uncontrollable_modes(A, E, B, tol, "is_detectable")
    if np.any(_unstable(modes, _is_discrete(sys), offset)):
        return False
    return _impulse_controllable(A, E, B, tol)


# --------------------------------------------------------------------------------------------
# reports
# --------------------------------------------------------------------------------------------


def _yes(flag):
    return "yes" if flag else "no"


@dataclass(frozen=True, eq=False, repr=False)
class ControllabilityReport:
    """Controllability of a descriptor system (result of :func:`controllability_report`).

    Attributes
    ----------
    n, rank_E : int
        Order and rank of ``E``.
    rank_EB : int
        ``rank [E, B]``.
    uncontrollable_eigenvalues : ndarray of complex, read-only
        The uncontrollable finite modes (input-decoupling zeros) with multiplicity: the
        finite eigenvalues of ``[sE - A, B]``, sorted as :func:`descriptor.pencil.sort_eigenvalues`.
    r_controllable, impulse_controllable, stabilizable : bool
        The verdicts (see :func:`is_r_controllable`, :func:`is_impulse_controllable`,
        :func:`is_stabilizable`).
    discrete : bool
        True for a discrete-time system (stability region ``|z| < 1``).
    offset : float
        Stability-boundary offset used for ``stabilizable``.
    tol : float
        Rank threshold of the problem (data ``A, E, B``).
    """

    n: int
    rank_E: int
    rank_EB: int
    uncontrollable_eigenvalues: np.ndarray
    r_controllable: bool
    impulse_controllable: bool
    stabilizable: bool
    discrete: bool
    offset: float
    tol: float

    @property
    def controllable_at_infinity(self):
        """``rank [E, B] = n``."""
        return self.rank_EB == self.n

    @property
    def c_controllable(self):
        """R-controllable and controllable at infinity."""
        return self.r_controllable and self.controllable_at_infinity

    @property
    def unstable_uncontrollable_eigenvalues(self):
        """The uncontrollable finite modes that are not stable (they prevent
        stabilization)."""
        w = self.uncontrollable_eigenvalues
        return w[_unstable(w, self.discrete, self.offset)]

    def to_dict(self):
        """JSON-serializable dictionary (complex numbers as ``{"re": x, "im": y}``)."""
        return {
            "n": int(self.n),
            "rank_E": int(self.rank_E),
            "rank_EB": int(self.rank_EB),
            "r_controllable": bool(self.r_controllable),
            "impulse_controllable": bool(self.impulse_controllable),
            "controllable_at_infinity": bool(self.controllable_at_infinity),
            "c_controllable": bool(self.c_controllable),
            "stabilizable": bool(self.stabilizable),
            "uncontrollable_eigenvalues": _complex_list(self.uncontrollable_eigenvalues),
            "unstable_uncontrollable_eigenvalues": _complex_list(
                self.unstable_uncontrollable_eigenvalues
            ),
            "discrete": bool(self.discrete),
            "offset": float(self.offset),
            "tol": float(self.tol),
        }

    def _lines(self):
        return [
            f"R-controllable: {_yes(self.r_controllable)}; uncontrollable finite modes: "
            f"{_fmt_values(self.uncontrollable_eigenvalues)}",
            f"impulse controllable: {_yes(self.impulse_controllable)}",
            f"controllable at infinity (rank [E, B] = {self.rank_EB} of {self.n}): "
            f"{_yes(self.controllable_at_infinity)}",
            f"C-controllable: {_yes(self.c_controllable)}",
            f"stabilizable: {_yes(self.stabilizable)}",
        ]

    def __str__(self):
        return "\n".join(
            [f"Controllability (rank tolerance {self.tol:.3g})"]
            + ["  " + line for line in self._lines()]
        )

    def __repr__(self):
        return (
            f"ControllabilityReport(r_controllable={self.r_controllable}, "
            f"impulse_controllable={self.impulse_controllable},\n"
            f"    controllable_at_infinity={self.controllable_at_infinity}, "
            f"c_controllable={self.c_controllable}, stabilizable={self.stabilizable},\n"
            f"    uncontrollable_eigenvalues={_fmt_values(self.uncontrollable_eigenvalues)}, "
            f"n={self.n}, rank_E={self.rank_E}, rank_EB={self.rank_EB})"
        )


@dataclass(frozen=True, eq=False, repr=False)
class ObservabilityReport:
    """Observability of a descriptor system (result of :func:`observability_report`).

    Attributes
    ----------
    n, rank_E : int
        Order and rank of ``E``.
    rank_EC : int
        ``rank [E; C]``.
    unobservable_eigenvalues : ndarray of complex, read-only
        The unobservable finite modes (output-decoupling zeros) with multiplicity: the
        finite eigenvalues of ``[sE - A; C]``.
    r_observable, impulse_observable, detectable : bool
        The verdicts (see :func:`is_r_observable`, :func:`is_impulse_observable`,
        :func:`is_detectable`).
    discrete : bool
        True for a discrete-time system.
    offset : float
        Stability-boundary offset used for ``detectable``.
    tol : float
        Rank threshold of the problem (data ``A, E, C``).
    """

    n: int
    rank_E: int
    rank_EC: int
    unobservable_eigenvalues: np.ndarray
    r_observable: bool
    impulse_observable: bool
    detectable: bool
    discrete: bool
    offset: float
    tol: float

    @property
    def observable_at_infinity(self):
        """``rank [E; C] = n``."""
        return self.rank_EC == self.n

    @property
    def c_observable(self):
        """R-observable and observable at infinity."""
        return self.r_observable and self.observable_at_infinity

    @property
    def unstable_unobservable_eigenvalues(self):
        """The unobservable finite modes that are not stable (they prevent detection)."""
        w = self.unobservable_eigenvalues
        return w[_unstable(w, self.discrete, self.offset)]

    def to_dict(self):
        """JSON-serializable dictionary (complex numbers as ``{"re": x, "im": y}``)."""
        return {
            "n": int(self.n),
            "rank_E": int(self.rank_E),
            "rank_EC": int(self.rank_EC),
            "r_observable": bool(self.r_observable),
            "impulse_observable": bool(self.impulse_observable),
            "observable_at_infinity": bool(self.observable_at_infinity),
            "c_observable": bool(self.c_observable),
            "detectable": bool(self.detectable),
            "unobservable_eigenvalues": _complex_list(self.unobservable_eigenvalues),
            "unstable_unobservable_eigenvalues": _complex_list(
                self.unstable_unobservable_eigenvalues
            ),
            "discrete": bool(self.discrete),
            "offset": float(self.offset),
            "tol": float(self.tol),
        }

    def _lines(self):
        return [
            f"R-observable: {_yes(self.r_observable)}; unobservable finite modes: "
            f"{_fmt_values(self.unobservable_eigenvalues)}",
            f"impulse observable: {_yes(self.impulse_observable)}",
            f"observable at infinity (rank [E; C] = {self.rank_EC} of {self.n}): "
            f"{_yes(self.observable_at_infinity)}",
            f"C-observable: {_yes(self.c_observable)}",
            f"detectable: {_yes(self.detectable)}",
        ]

    def __str__(self):
        return "\n".join(
            [f"Observability (rank tolerance {self.tol:.3g})"]
            + ["  " + line for line in self._lines()]
        )

    def __repr__(self):
        return (
            f"ObservabilityReport(r_observable={self.r_observable}, "
            f"impulse_observable={self.impulse_observable},\n"
            f"    observable_at_infinity={self.observable_at_infinity}, "
            f"c_observable={self.c_observable}, detectable={self.detectable},\n"
            f"    unobservable_eigenvalues={_fmt_values(self.unobservable_eigenvalues)}, "
            f"n={self.n}, rank_E={self.rank_E}, rank_EC={self.rank_EC})"
        )


def _ctrb_fields(A, E, B, tol, discrete, offset, what):
    modes = _uncontrollable_modes(A, E, B, tol, what)
    inf = _infinite_structure(A, E, B, tol)
    unstable = bool(np.any(_unstable(modes, discrete, offset)))
    return {
        "n": int(A.shape[0]),
        "rank_E": inf.rank_E,
        "rank_EB": inf.rank_EB,
        "modes": _frozen(modes),
        "r": modes.size == 0,
        "impulse": inf.impulse_controllable,
        "stab": bool(inf.impulse_controllable and not unstable),
        "discrete": bool(discrete),
        "offset": float(offset),
        "tol": float(tol),
    }


def controllability_report(sys, *, atol=None, rtol=None, offset=None):
    """All controllability notions of a descriptor system, with the uncontrollable modes.

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, B``.
    offset : float, optional
        Stability-boundary offset for ``stabilizable`` (see :func:`is_stabilizable`).

    Returns
    -------
    ControllabilityReport
        Verdicts ``r_controllable``, ``impulse_controllable``, ``controllable_at_infinity``,
        ``c_controllable``, ``stabilizable``; the ``uncontrollable_eigenvalues``; ``rank_E``,
        ``rank_EB``; ``to_dict()`` for JSON.

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.

    Notes
    -----
    The verdicts are those of the ``is_*`` functions (same threshold, same computations):
    the finite eigenvalues of ``[sE - A, B]`` (orthogonal staircase and the direct rank
    test at the remaining eigenvalues, see :func:`is_r_controllable`), the compressed
    impulse test ``rank [U2^T A V2, U2^T B] = n - rank E`` and ``rank [E, B]``; the pole
    placement functions of :mod:`descriptor.design` act on the same computations.

    References
    ----------
    E. L. Yip and R. F. Sincovec, IEEE Trans. Automat. Control 26 (1981) 702-707.
    D. Cobb, IEEE Trans. Automat. Control 29 (1984) 1076-1082.
    L. Dai, *Singular Control Systems*, Springer 1989.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> A = np.diag([-1.0, -2.0, 1.0]); E = np.diag([1.0, 1.0, 0.0])
    >>> B = np.array([[1.0], [0.0], [1.0]])
    >>> rep = ds.controllability_report(ds.dss(A, B, np.ones((1, 3)), 0, E))
    >>> rep.r_controllable, rep.uncontrollable_eigenvalues.real.round(8).tolist()
    (False, [-2.0])
    >>> rep.impulse_controllable, rep.rank_EB, rep.c_controllable, rep.stabilizable
    (True, 3, False, True)
    """
    offset = _check_offset(offset)
    sys, A, E, B, tol = _prepare_ctrb(sys, atol, rtol, "controllability_report")
    f = _ctrb_fields(A, E, B, tol, _is_discrete(sys), offset, "controllability_report")
    return ControllabilityReport(
        n=f["n"],
        rank_E=f["rank_E"],
        rank_EB=f["rank_EB"],
        uncontrollable_eigenvalues=f["modes"],
        r_controllable=f["r"],
        impulse_controllable=f["impulse"],
        stabilizable=f["stab"],
        discrete=f["discrete"],
        offset=f["offset"],
        tol=f["tol"],
    )


def observability_report(sys, *, atol=None, rtol=None, offset=None):
    """All observability notions of a descriptor system, with the unobservable modes.

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, C``.
    offset : float, optional
        Stability-boundary offset for ``detectable`` (see :func:`is_stabilizable`).

    Returns
    -------
    ObservabilityReport

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.

    Notes
    -----
    Computed as the controllability report of the dual system ``(A^T, E^T, C^T)`` with the
    threshold of the original data (Cobb 1984: the notions are dual to each other).

    References
    ----------
    D. Cobb, IEEE Trans. Automat. Control 29 (1984) 1076-1082.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> E = np.eye(2, k=1); B = np.ones((2, 1))
    >>> rep = ds.observability_report(ds.dss(np.eye(2), B, [[0, 1]], 0, E))
    >>> rep.r_observable, rep.impulse_observable, rep.rank_EC, rep.detectable
    (True, False, 1, False)
    """
    offset = _check_offset(offset)
    sys, A, E, B, tol = _prepare_ctrb(sys, atol, rtol, "observability_report", dual=True)
    f = _ctrb_fields(A, E, B, tol, _is_discrete(sys), offset, "observability_report")
    return ObservabilityReport(
        n=f["n"],
        rank_E=f["rank_E"],
        rank_EC=f["rank_EB"],
        unobservable_eigenvalues=f["modes"],
        r_observable=f["r"],
        impulse_observable=f["impulse"],
        detectable=f["stab"],
        discrete=f["discrete"],
        offset=f["offset"],
        tol=f["tol"],
    )


# --------------------------------------------------------------------------------------------
# zeros
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False, repr=False)
class SystemZeros:
    """Zeros of a descriptor system (result of :func:`system_zeros`).

    Attributes
    ----------
    invariant_zeros : ndarray of complex, read-only
        Finite zeros of the system pencil ``[[A - sE, B], [C, D]]`` (the points where it
        loses normal rank), with multiplicity.  They contain the decoupling zeros of a
        non-minimal realization; for a minimal one they are the transmission zeros.
    infinite_zero_orders : tuple of int
        Orders of the infinite zeros of the system pencil, sorted: ``h - 1`` for each of
        its Jordan blocks at infinity of order ``h >= 2`` (SLICOT AG08BD: ``infz[i-1]``
        is the number of entries equal to ``i``, and ``niz`` their sum).
    input_decoupling_zeros : ndarray of complex, read-only
        Finite eigenvalues of ``[sE - A, B]`` (the uncontrollable finite modes).
    output_decoupling_zeros : ndarray of complex, read-only
        Finite eigenvalues of ``[sE - A; C]`` (the unobservable finite modes).
    normal_rank : int
        Normal rank of the transfer matrix: normal rank of the system pencil minus ``n``.
    right_indices, left_indices : tuple of int
        Right and left Kronecker indices of the system pencil (for an irreducible
        realization, the minimal indices of ``G``: non-empty for non-square or
        rank-deficient transfer matrices).
    system_pencil : PencilStructure
        The full Kronecker structure of the system pencil.
    tol : float
        Rank threshold of the system pencil (data ``A, E, B, C, D``); the decoupling zeros
        use the thresholds of ``A, E, B`` and ``A, E, C``, as the reports.
    """

    invariant_zeros: np.ndarray
    infinite_zero_orders: tuple
    input_decoupling_zeros: np.ndarray
    output_decoupling_zeros: np.ndarray
    normal_rank: int
    right_indices: tuple
    left_indices: tuple
    system_pencil: PencilStructure
    tol: float

    @property
    def n_infinite_zeros(self):
        """Number of infinite zeros counted with their orders (AG08BD's ``niz``)."""
        return int(sum(self.infinite_zero_orders))

    def to_dict(self):
        """JSON-serializable dictionary (complex numbers as ``{"re": x, "im": y}``)."""
        return {
            "invariant_zeros": _complex_list(self.invariant_zeros),
            "infinite_zero_orders": list(self.infinite_zero_orders),
            "n_infinite_zeros": self.n_infinite_zeros,
            "input_decoupling_zeros": _complex_list(self.input_decoupling_zeros),
            "output_decoupling_zeros": _complex_list(self.output_decoupling_zeros),
            "normal_rank": int(self.normal_rank),
            "right_indices": list(self.right_indices),
            "left_indices": list(self.left_indices),
            "tol": float(self.tol),
        }

    def _lines(self):
        return [
            f"invariant zeros: {_fmt_values(self.invariant_zeros)}",
            f"infinite zero orders: {list(self.infinite_zero_orders)}",
            f"input-decoupling zeros: {_fmt_values(self.input_decoupling_zeros)}",
            f"output-decoupling zeros: {_fmt_values(self.output_decoupling_zeros)}",
            f"normal rank of G: {self.normal_rank}; Kronecker indices of the system pencil: "
            f"right {list(self.right_indices)}, left {list(self.left_indices)}",
        ]

    def __str__(self):
        return "\n".join(
            [f"Zeros (rank tolerance {self.tol:.3g})"] + ["  " + line for line in self._lines()]
        )

    def __repr__(self):
        return (
            f"SystemZeros(invariant_zeros={_fmt_values(self.invariant_zeros)}, "
            f"infinite_zero_orders={self.infinite_zero_orders},\n"
            f"    input_decoupling_zeros={_fmt_values(self.input_decoupling_zeros)}, "
            f"output_decoupling_zeros={_fmt_values(self.output_decoupling_zeros)},\n"
            f"    normal_rank={self.normal_rank}, right_indices={self.right_indices}, "
            f"left_indices={self.left_indices})"
        )


def _system_pencil(A, B, C, D, E):
    n, m = B.shape
    p = C.shape[0]
    As = np.block([[A, B], [C, D]])
    Es = np.zeros((n + p, n + m))
    Es[:n, :n] = E
    return As, Es


def system_zeros(sys, *, atol=None, rtol=None):
    """Finite and infinite zeros, decoupling zeros and Kronecker structure of the system
    pencil.

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system, square or not.
    atol, rtol : float, optional
        Tolerances: the system pencil uses the data ``A, E, B, C, D``; the input- and
        output-decoupling zeros use ``A, E, B`` and ``A, E, C`` (as
        :func:`controllability_report` and :func:`observability_report`).

    Returns
    -------
    SystemZeros
        ``invariant_zeros``, ``infinite_zero_orders``, ``input_decoupling_zeros``,
        ``output_decoupling_zeros``, ``normal_rank`` (of ``G``), ``right_indices``,
        ``left_indices`` and the whole ``system_pencil`` structure.

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.

    Notes
    -----
    The system pencil ``S(s) = [[A - sE, B], [C, D]]`` has the Kronecker structure of
    ``s E_s - A_s`` with ``A_s = [[A, B], [C, D]]``, ``E_s = diag(E, 0)``; its finite
    eigenvalues are the invariant zeros, its Jordan blocks at infinity of order ``h``
    infinite zeros of order ``h - 1`` (Verghese, Van Dooren and Kailath 1979; the
    convention of SLICOT AG08BD), its normal rank is ``n + rank G``.  All are read off one
    orthogonal staircase reduction (:func:`descriptor.pencil.pencil_structure`); the finite
    zeros agree with :meth:`DescriptorStateSpace.zeros` (AG08BD) to rounding.  The
    decoupling zeros are the finite eigenvalues of ``[sE - A, B]`` and ``[sE - A; C]``
    (Rosenbrock 1970).

    References
    ----------
    H. H. Rosenbrock, *State-space and Multivariable Theory*, Nelson 1970.
    G. Verghese, P. Van Dooren and T. Kailath, Int. J. Control 30 (1979) 235-243.
    P. Misra, P. Van Dooren and A. Varga, "Computation of structural invariants of
    generalized state-space systems", Automatica 30 (1994) 1921-1936.

    Examples
    --------
    ``G(s) = (s + 2) / (s + 1)^2`` realized with an extra uncontrollable mode ``-3``:

    >>> import numpy as np
    >>> import descriptor as ds
    >>> A = np.array([[-1.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -3.0]])
    >>> B = np.array([[0.0], [1.0], [0.0]]); C = np.array([[1.0, 1.0, 1.0]])
    >>> z = ds.system_zeros(ds.dss(A, B, C, 0, np.eye(3)))
    >>> sorted(z.invariant_zeros.real.round(8).tolist())
    [-3.0, -2.0]
    >>> z.input_decoupling_zeros.real.round(8).tolist(), z.infinite_zero_orders
    ([-3.0], (1,))
    """
    sys = _as_descriptor(sys, "system_zeros")
    A, B, C, D, E = _data(sys)
    tol = rank_tolerance(A, E, B, C, D, atol=atol, rtol=rtol)
    _check_regular(A, E, tol, "system_zeros")
    return _zeros(A, B, C, D, E, tol, atol, rtol)


def _zeros(A, B, C, D, E, tol, atol, rtol, decoupling=None):
    """The :class:`SystemZeros`; ``decoupling`` = ``(idz, odz)`` when already computed
    (with the thresholds of ``A, E, B`` and ``A, E, C``, as here)."""
    n = A.shape[0]
    As, Es = _system_pencil(A, B, C, D, E)
    st = pencil_structure(As, Es, **_kw(tol))
    if decoupling is None:
        tol_c = rank_tolerance(A, E, B, atol=atol, rtol=rtol)
        tol_o = rank_tolerance(A, E, C, atol=atol, rtol=rtol)
        idz = _uncontrollable_modes(A, E, B, tol_c, "system_zeros")
        odz = _uncontrollable_modes(A.T, E.T, C.T, tol_o, "system_zeros")
    else:
        idz, odz = decoupling
    return SystemZeros(
        invariant_zeros=_frozen(st.finite_eigenvalues),
        infinite_zero_orders=tuple(int(h - 1) for h in st.infinite_divisors if h >= 2),
        input_decoupling_zeros=_frozen(idz),
        output_decoupling_zeros=_frozen(odz),
        normal_rank=int(st.normal_rank - n),
        right_indices=tuple(st.right_indices),
        left_indices=tuple(st.left_indices),
        system_pencil=st,
        tol=float(tol),
    )


# --------------------------------------------------------------------------------------------
# the combined report
# --------------------------------------------------------------------------------------------


def _timebase_text(dt):
    if dt is None:
        return "unspecified timebase"
    if dt is True:
        return "discrete time (unspecified sampling time)"
    if dt == 0:
        return "continuous time"
    return f"discrete time, dt = {dt:g}"


@dataclass(frozen=True, eq=False, repr=False)
class StructureReport:
    """Structure, controllability, observability, zeros and infinite poles of a system
    (result of :func:`structure_report`).

    Attributes
    ----------
    nstates, ninputs, noutputs : int
        Dimensions.
    dt : None, True or float
        Timebase (python-control's convention).
    structure : PencilStructure
        Kronecker structure of ``sE - A`` (:func:`structure`).
    impulse_free : bool
        Index at most 1 (:func:`is_impulse_free`).
    infinite_poles : InfinitePoleStructure
        Infinite poles of the realization and of ``G`` (:func:`infinite_pole_structure`).
    controllability : ControllabilityReport
    observability : ObservabilityReport
    zeros : SystemZeros
    """

    nstates: int
    ninputs: int
    noutputs: int
    dt: object
    structure: PencilStructure
    impulse_free: bool
    infinite_poles: InfinitePoleStructure
    controllability: ControllabilityReport
    observability: ObservabilityReport
    zeros: SystemZeros

    @property
    def index(self):
        """Index of the pencil (largest Jordan block at infinity)."""
        return int(self.structure.index)

    @property
    def proper(self):
        """True when the transfer matrix is proper (:func:`is_proper`)."""
        return self.infinite_poles.proper

    def to_dict(self):
        """JSON-serializable dictionary of the whole report."""
        st = self.structure
        return {
            "nstates": int(self.nstates),
            "ninputs": int(self.ninputs),
            "noutputs": int(self.noutputs),
            "dt": self.dt if self.dt is None or self.dt is True else float(self.dt),
            "structure": {
                **_structure_dict(st),
                "poles": _complex_list(st.finite_eigenvalues),
                "impulse_free": bool(self.impulse_free),
                "proper": bool(self.proper),
            },
            "infinite_poles": self.infinite_poles.to_dict(),
            "controllability": self.controllability.to_dict(),
            "observability": self.observability.to_dict(),
            "zeros": self.zeros.to_dict(),
        }

    def __str__(self):
        st = self.structure
        ips = self.infinite_poles

        def plural(k, word):
            return f"{k} {word}" + ("" if k == 1 else "s")

        head = (
            f"Descriptor system: {plural(self.nstates, 'state')}, "
            f"{plural(self.ninputs, 'input')}, {plural(self.noutputs, 'output')}, "
            f"{_timebase_text(self.dt)}"
        )
        pencil = [
            f"Pencil sE - A (rank tolerance {st.tol:.3g})",
            f"  regular: yes; index {self.index}; rank E = {self.controllability.rank_E}",
            f"  finite poles ({st.n_finite}): {_fmt_values(st.finite_eigenvalues)}",
            f"  Jordan blocks at infinity: {list(st.infinite_divisors)} "
            f"({st.n_nondynamic} non-dynamic, {plural(st.n_impulsive, 'impulsive mode')})",
            f"  impulse-free: {_yes(self.impulse_free)}",
            f"  transfer matrix proper: {_yes(self.proper)}"
            + (
                ""
                if self.proper
                else f" (poles at infinity of orders {list(ips.transfer_pole_orders)}, "
                f"polynomial part of degree {ips.polynomial_degree})"
            ),
        ]
        return "\n".join(
            [head, *pencil, str(self.controllability), str(self.observability), str(self.zeros)]
        )

    def __repr__(self):
        return (
            f"StructureReport(nstates={self.nstates}, ninputs={self.ninputs}, "
            f"noutputs={self.noutputs}, index={self.index}, impulse_free={self.impulse_free}, "
            f"proper={self.proper},\n    controllability={self.controllability!r},\n"
            f"    observability={self.observability!r},\n    zeros={self.zeros!r})"
        )


def structure_report(sys, *, atol=None, rtol=None, offset=None):
    """Everything :mod:`descriptor.analysis` knows about a system, in one report.

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system.
    atol, rtol : float, optional
        Tolerances; each part uses the threshold of its own data (see the module notes).
    offset : float, optional
        Stability-boundary offset for stabilizability and detectability.

    Returns
    -------
    StructureReport
        ``structure``, ``impulse_free``, ``infinite_poles`` (with ``proper``),
        ``controllability``, ``observability`` and ``zeros``; ``str(report)`` is a readable
        summary, ``report.to_dict()`` a JSON-serializable dictionary.

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at one of the thresholds.

    Notes
    -----
    The parts are exactly those of :func:`structure`, :func:`is_impulse_free`,
    :func:`infinite_pole_structure`, :func:`controllability_report`,
    :func:`observability_report` and :func:`system_zeros` with the same arguments.

    References
    ----------
    L. Dai, *Singular Control Systems*, Springer 1989.
    A. Varga, DescriptorSystems.jl, ``gpoleinfo`` and ``gzeroinfo`` (similar summaries).

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> G = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]])   # G(s) = s
    >>> rep = ds.structure_report(G)
    >>> rep.index, rep.impulse_free, rep.proper, rep.controllability.c_controllable
    (2, False, False, True)
    >>> print(str(rep).splitlines()[0])
    Descriptor system: 2 states, 1 input, 1 output, continuous time
    """
    sys = _as_descriptor(sys, "structure_report")
    offset = _check_offset(offset)
    A, B, C, D, E = _data(sys)
    tol_s = rank_tolerance(A, E, atol=atol, rtol=rtol)
    _check_regular(A, E, tol_s, "structure_report")
    st = pencil_structure(A, E, **_kw(tol_s))
    impulse_free = _impulse_controllable(A, E, np.zeros((A.shape[0], 0)), tol_s)
    tol_z = rank_tolerance(A, E, B, C, D, atol=atol, rtol=rtol)
    _check_regular(A, E, tol_z, "structure_report")
    ctrb = controllability_report(sys, atol=atol, rtol=rtol, offset=offset)
    obsv = observability_report(sys, atol=atol, rtol=rtol, offset=offset)
    return StructureReport(
        nstates=int(sys.nstates),
        ninputs=int(sys.ninputs),
        noutputs=int(sys.noutputs),
        dt=sys.dt,
        structure=st,
        impulse_free=bool(impulse_free),
        infinite_poles=_infinite_poles(A, B, C, E, atol, rtol, "structure_report"),
        controllability=ctrb,
        observability=obsv,
        zeros=_zeros(
            A,
            B,
            C,
            D,
            E,
            tol_z,
            atol,
            rtol,
            (ctrb.uncontrollable_eigenvalues, obsv.unobservable_eigenvalues),
        ),
    )
