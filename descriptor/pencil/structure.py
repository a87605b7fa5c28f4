"""Kronecker structure of a matrix pencil ``sE - A``: regularity, normal rank, indices.

The Kronecker canonical form of an ``m x n`` pencil ``sE - A`` (Gantmacher 1959, ch. XII) is
the block diagonal sum of

* a regular finite part ``sI - J`` (``J`` in Jordan form: the finite eigenvalues),
* Jordan blocks at infinity ``sN_h - I`` (``N_h`` the nilpotent ``h x h`` Jordan block): the
  infinite elementary divisors of orders ``h``,
* right blocks ``L_k`` (``k x (k+1)``) and left blocks ``L_k^T`` (``(k+1) x k``), with ``k``
  the right (column) and left (row) minimal or Kronecker indices.  ``L_0`` is a zero column,
  ``L_0^T`` a zero row.

These numbers are invariant under strict equivalence ``(A, E) -> (U A V, U E V)``; they are
computed here from an orthogonal staircase reduction in which every rank decision compares
singular values with one threshold for the whole problem
(:func:`descriptor.tolerance.rank_tolerance`).  QZ is used only on the regular finite part,
so infinite eigenvalues are never counted by thresholding ``beta``.
"""

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
from numpy.linalg import LinAlgError

from .._validation import as_pencil
from ..exceptions import ArgumentError, NonFiniteError
from ..tolerance import EPS, rank_tolerance
from ._qz import qz_eigenvalues
from ._rank_e import decide_rank_E, rank_of_E, triangular_pencil
from ._scaling import check_scaling, time_normalization, time_scale
from ._slicot import ag08bd
from ._staircase import (
    count_above,
    infinite_divisors_from,
    reduce_pencil,
    right_indices_from,
    svd_values,
)
from .decisions import gap_text, narrowest, plateau, warn_fragile, widest_plateau

__all__ = [
    "PencilStructure",
    "KroneckerLikeForm",
    "pencil_structure",
    "kronecker_like_form",
    "is_regular",
    "normal_rank",
    "sort_eigenvalues",
    "pencil_matrices",
    "structure_at",
]


def pencil_matrices(A, E, what):
    """The validated matrices ``(A, E)`` of a pencil given as two matrices or as a system.

    With ``E=None``, ``A`` may be any object with matrix attributes ``A`` and ``E`` (a
    :class:`~descriptor.DescriptorStateSpace`; the pencil layer does not import the system
    layer, so this is duck typing) or with ``A`` only (a ``control.StateSpace``: ``E = I``).
    ``what`` names the caller in the :class:`~descriptor.exceptions.ArgumentError` raised
    for anything else (a single matrix, a transfer function, a system and a second matrix).
    """
    is_system = not isinstance(A, (np.ndarray, list, tuple)) and hasattr(A, "A")
    if E is None:
        if not is_system:
            raise ArgumentError(
                f"{what}: give the pencil sE - A as two matrices {what}(A, E) or a descriptor "
                f"system {what}(sys) (an object with matrices A and E), got "
                f"{type(A).__name__} alone"
            )
        sysA = np.asarray(A.A, dtype=float)
        sysE = getattr(A, "E", None)
        return as_pencil(sysA, np.eye(*sysA.shape) if sysE is None else sysE)
    if is_system:
        raise ArgumentError(
            f"{what}: give either a system {what}(sys) or the two matrices {what}(A, E), "
            f"not a system and a matrix"
        )
    return as_pencil(A, E)


# --------------------------------------------------------------------------------------------
# results
# --------------------------------------------------------------------------------------------


def _frozen_array(x, dtype):
    a = np.array(x, dtype=dtype)
    a.setflags(write=False)
    return a


def _fmt_eigs(w, limit=8):
    if w.size == 0:
        return "[]"

    def one(z):
        if z.imag == 0:
            return f"{z.real:.4g}"
        sign = "+" if z.imag > 0 else "-"
        return f"{z.real:.4g}{sign}{abs(z.imag):.4g}j"

    items = [one(z) for z in w[:limit]]
    if w.size > limit:
        items.append(f"... ({w.size} in all)")
    return "[" + ", ".join(items) + "]"


@dataclass(frozen=True, eq=False, repr=False)
class PencilStructure:
    """Kronecker structure of a pencil ``sE - A`` (result of :func:`pencil_structure`).

    Attributes
    ----------
    finite_eigenvalues : ndarray of complex, read-only
        The finite eigenvalues (with algebraic multiplicity), sorted by
        :func:`sort_eigenvalues`: by increasing real part, then increasing absolute imaginary
        part; a complex conjugate pair is adjacent, the member with positive imaginary part
        first.
    infinite_divisors : tuple of int
        Sorted orders ``h_i`` of the infinite elementary divisors, i.e. the sizes of the
        Jordan blocks at infinity of the Kronecker form.  A non-dynamic mode is ``h = 1``.
    right_indices, left_indices : tuple of int
        Sorted right (column) and left (row) Kronecker indices, zeros included: each
        ``L_0`` block (a zero column) contributes a right index 0, each ``L_0^T`` (a zero
        row) a left index 0.
    normal_rank : int
        Rank of ``sE - A`` for almost every ``s``: ``n - len(right_indices)`` =
        ``m - len(left_indices)``.
    shape : tuple of int
        ``(m, n)``.
    tol : float
        The absolute rank threshold that was used.
    decisions : tuple of RankDecision
        Every rank decision of the reduction (:class:`descriptor.pencil.decisions.RankDecision`:
        the step, the threshold, the smallest singular value kept and the largest
        dropped), in the order they were made.
    default_tol : float or None
        The default threshold when the default tolerance took a safer one (the centre of
        the widest plateau next to it, see :mod:`descriptor.tolerance`); None otherwise.
    """

    finite_eigenvalues: np.ndarray
    infinite_divisors: tuple
    right_indices: tuple
    left_indices: tuple
    normal_rank: int
    shape: tuple
    tol: float = 0.0
    decisions: tuple = ()
    default_tol: object = None

    @property
    def plateau(self):
        """``(lo, hi)``: every threshold in this interval gives the same structure (the
        largest dropped and the smallest kept singular value of all the decisions, or their
        certified bounds, see :attr:`~descriptor.pencil.decisions.RankDecision.bounds`:
        then the interval is a part of the plateau)."""
        return plateau(self.decisions)

    @property
    def narrowest_decision(self):
        """The decision whose threshold is closest to a singular value (or None)."""
        return narrowest(self.decisions)

    def tolerance_text(self):
        """Readable lines on the threshold and the narrowest decision."""
        lines = []
        if self.default_tol is not None:
            lo, hi = self.plateau
            lines.append(
                f"threshold {self.tol:.3g} instead of the default {self.default_tol:.3g}: "
                f"the structure is the same for every threshold in ({lo:.3g}, {hi:.3g}), the "
                "widest plateau next to the default"
            )
        text = gap_text(self.decisions)
        if text:
            lines.append(text)
        return lines

    @property
    def regular(self):
        """True when the pencil is square and ``det(sE - A)`` is not identically zero."""
        return self.shape[0] == self.shape[1] and self.normal_rank == self.shape[1]

    @property
    def index(self):
        """Largest order of an infinite elementary divisor (0 if none); None if not regular."""
        if not self.regular:
            return None
        return max(self.infinite_divisors, default=0)

    @property
    def n_finite(self):
        """Number of finite eigenvalues (counted with multiplicity)."""
        return int(self.finite_eigenvalues.size)

    @property
    def n_infinite(self):
        """Number of infinite eigenvalues with multiplicity, ``sum(h_i)``."""
        return int(sum(self.infinite_divisors))

    @property
    def n_impulsive(self):
        """Number of impulsive (dynamic infinite) modes, ``sum(h_i - 1)``."""
        return int(sum(h - 1 for h in self.infinite_divisors))

    @property
    def n_nondynamic(self):
        """Number of non-dynamic modes = number of Jordan blocks at infinity."""
        return len(self.infinite_divisors)

    def same_structure(self, other):
        """True when ``other`` has the same shape, normal rank, indices and divisors and
        the same number of finite eigenvalues (the eigenvalues themselves are not compared).
        """
        return (
            self.shape == other.shape
            and self.normal_rank == other.normal_rank
            and self.infinite_divisors == other.infinite_divisors
            and self.right_indices == other.right_indices
            and self.left_indices == other.left_indices
            and self.n_finite == other.n_finite
        )

    def __repr__(self):
        m, n = self.shape
        idx = "" if self.index is None else f", index={self.index}"
        return (
            f"PencilStructure(shape=({m}, {n}), normal_rank={self.normal_rank}, "
            f"regular={self.regular}{idx},\n"
            f"    finite_eigenvalues={_fmt_eigs(self.finite_eigenvalues)},\n"
            f"    infinite_divisors={self.infinite_divisors}, "
            f"right_indices={self.right_indices}, left_indices={self.left_indices})"
        )


@dataclass(frozen=True, eq=False, repr=False)
class KroneckerLikeForm:
    """Orthogonal Kronecker-like form of ``sE - A`` (result of :func:`kronecker_like_form`).

    ``Q.T @ A @ Z`` and ``Q.T @ E @ Z`` (attributes ``A``, ``E``) are block upper triangular::

        [[A_ri, *,   *  ],      [[E_ri, *,   *  ],
         [0,    A_f, *  ],       [0,    E_f, *  ],
         [0,    0,   A_l]]       [0,    0,   E_l]]

    with row sizes ``rows = (m_ri, n_f, m_l)`` and column sizes ``cols = (n_ri, n_f, n_l)``.

    * ``A_ri - s E_ri`` carries the right Kronecker blocks and the infinite elementary
      divisors; it has full row rank for every ``s`` and is in staircase form: its ``i``-th
      diagonal block is ``nu_i x mu_i`` (``right_staircase[i-1] = (nu_i, mu_i)``), the
      corresponding block of ``A`` has full row rank and that of ``E`` is zero, and ``E_ri``
      is zero below the block diagonal.  ``mu_i - nu_i`` blocks ``L_{i-1}`` and
      ``nu_i - mu_{i+1}`` Jordan blocks of order ``i`` at infinity.
    * ``A_f - s E_f`` is square and regular with ``E_f`` upper triangular and nonsingular:
      its eigenvalues are the finite eigenvalues.
    * ``A_l - s E_l`` carries the left Kronecker blocks and has full column rank for every
      ``s``; ``left_staircase`` gives the dimensions of the staircase of its pertranspose
      ``J (A_l - s E_l)^T J`` (``mu_i - nu_i`` blocks ``L_{i-1}^T``).

    Attributes
    ----------
    A, E : (m, n) ndarray
        The transformed pencil ``Q.T @ A @ Z`` and ``Q.T @ E @ Z`` (block upper triangular
        as above; every block that a rank decision declared negligible is exactly zero).
    Q : (m, m) ndarray
        Orthogonal left transformation.
    Z : (n, n) ndarray
        Orthogonal right transformation.
    rows : tuple of int
        Row sizes ``(m_ri, n_f, m_l)`` of the right/infinite, finite and left parts.
    cols : tuple of int
        Column sizes ``(n_ri, n_f, n_l)`` of the same parts.
    right_staircase : tuple of (int, int)
        The pairs ``(nu_i, mu_i)`` of the right staircase, in the order of the reduction.
    left_staircase : tuple of (int, int)
        The pairs ``(nu_i, mu_i)`` of the staircase of the pertransposed left part.
    tol : float
        The absolute rank threshold used for every decision, on the time-normalized
        pencil ``(c A, E)`` when the tolerance is the default (``c`` of
        the time normalization of the theory page, a power of two; ``c = 1``
        for an explicit ``atol``/``rtol``).
    decisions : tuple of RankDecision
        The rank decisions of the reduction (see :attr:`PencilStructure.decisions`).
    """

    A: np.ndarray
    E: np.ndarray
    Q: np.ndarray
    Z: np.ndarray
    rows: tuple
    cols: tuple
    right_staircase: tuple
    left_staircase: tuple
    tol: float
    decisions: tuple = ()

    @property
    def finite_part(self):
        """``(A_f, E_f)``."""
        r, c = self.rows[0], self.cols[0]
        n_f = self.rows[1]
        return self.A[r : r + n_f, c : c + n_f], self.E[r : r + n_f, c : c + n_f]

    def structure(self):
        """The :class:`PencilStructure` read off this form (QZ on the finite part)."""
        fA, fE = self.finite_part
        return _make_structure(
            _finite_eigenvalues(fA, fE),
            infinite_divisors_from(self.right_staircase),
            right_indices_from(self.right_staircase),
            right_indices_from(self.left_staircase),
            self.A.shape,
            self.tol,
            self.decisions,
        )

    def __repr__(self):
        return (
            f"KroneckerLikeForm(shape={self.A.shape}, rows={self.rows}, cols={self.cols}, "
            f"right_staircase={self.right_staircase}, left_staircase={self.left_staircase})"
        )


# --------------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------------


def sort_eigenvalues(w):
    """Sort finite eigenvalues by real part, then ``|imag|``, each conjugate pair adjacent.

    Parameters
    ----------
    w : array_like of complex
        Finite eigenvalues (any shape; flattened).  Real input is accepted.

    Returns
    -------
    ndarray of complex, shape (w.size,)
        The same values (a permutation of the flattened ``w``) in the order: increasing
        real part, then increasing absolute imaginary part; within a complex conjugate
        pair the member with positive imaginary part comes first.  When the numbers of
        values with positive and with negative imaginary part differ (so the array is not
        closed under conjugation), the values are simply sorted by
        ``(real, |imag|, -imag)``.

    Raises
    ------
    ArgumentError
        ``w`` is not numeric.
    NonFiniteError
        ``w`` contains NaN or Inf: infinite eigenvalues are not sorted, they are counted
        by the rank decisions of :func:`pencil_structure` (never from QZ's ``beta``).

    Notes
    -----
    This is the order of :attr:`PencilStructure.finite_eigenvalues`, so that two
    computations of one spectrum can be compared entry by entry.  Conjugate pairs are kept
    adjacent with the positive imaginary part first, as LAPACK returns them (``dggev``,
    ``dgges``: ``alphai(j) > 0`` and ``alphai(j+1) < 0`` for a pair).

    References
    ----------
    E. Anderson et al., *LAPACK Users' Guide*, 3rd ed., SIAM (1999): the generalized
    nonsymmetric eigenproblem (``dggev``, ``dgges``) and its storage of complex conjugate
    pairs.

    Examples
    --------
    >>> import numpy as np
    >>> sort_eigenvalues(np.array([1 - 2j, -3, 1 + 2j, 0.5])).tolist()
    [(-3+0j), (0.5+0j), (1+2j), (1-2j)]
    """
    try:
        arr = np.asarray(w)
    except ValueError:  # ragged sequences
        arr = np.asarray(w, dtype=object)
    if arr.dtype.kind not in "biufc":
        raise ArgumentError(f"the eigenvalues must be numbers, got {w!r}")
    w = arr.astype(complex).ravel()
    if not np.all(np.isfinite(w)):
        raise NonFiniteError(
            "the eigenvalues contain NaN or Inf; sort only finite eigenvalues (infinite ones "
            "are counted by the structure of the pencil, see pencil_structure)"
        )
    return _sort_finite(w)


def _sort_finite(w):
    """:func:`sort_eigenvalues` of a finite 1-D complex array (no checks)."""
    w = np.asarray(w, dtype=complex).ravel()
    pos = w[w.imag > 0]
    neg = w[w.imag < 0]
    if pos.size != neg.size:
        return w[np.lexsort((-w.imag, np.abs(w.imag), w.real))]
    real = w[w.imag == 0]
    pos = pos[np.lexsort((pos.imag, pos.real))]
    negc = np.conj(neg)
    negc = negc[np.lexsort((negc.imag, negc.real))]
    # units: the real eigenvalues and the pairs (represented by their positive member)
    units = np.concatenate([real, pos])
    order = np.lexsort((np.abs(units.imag), units.real))
    pair = order >= real.size
    counts = np.where(pair, 2, 1)
    start = np.cumsum(counts) - counts
    out = np.empty(w.size, dtype=complex)
    out[start] = units[order]
    out[start[pair] + 1] = np.conj(negc[order[pair] - real.size])
    return out


def _finite_eigenvalues(fA, fE):
    """Eigenvalues of the regular pencil ``s fE - fA`` with ``fE`` nonsingular (QZ)."""
    n = fA.shape[0]
    if n == 0:
        return np.zeros(0, dtype=complex)
    # QZ without a QR step on a triangular fE (the staircase leaves it so), the blocked
    # reduction and the multishift iteration for a large pencil (descriptor.pencil._qz);
    # dggev if that route does not apply or fails
    out = qz_eigenvalues(fA, fE)
    if out is not None:
        ar, ai, beta = out
        info = 0
    else:
        lwork = max(8 * n, 1) + 64 * n
        ar, ai, beta, _, _, _, info = sla.lapack.dggev(
            fA, fE, compute_vl=0, compute_vr=0, lwork=lwork
        )
    if info != 0:
        # the QZ iteration can (rarely) fail to converge on highly structured input, e.g.
        # exact Jordan blocks; an orthogonal equivalence (same eigenvalues) breaks the
        # stagnation.  The random matrices are seeded: the result stays reproducible.
        rng = np.random.default_rng(n)
        for _ in range(3):
            U = np.linalg.qr(rng.standard_normal((n, n)))[0]
            V = np.linalg.qr(rng.standard_normal((n, n)))[0]
            ar, ai, beta, _, _, _, info = sla.lapack.dggev(
                U @ fA @ V, U @ fE @ V, compute_vl=0, compute_vr=0, lwork=lwork
            )
            if info == 0:
                break
        else:
            raise LinAlgError(
                f"the QZ iteration (LAPACK dggev) failed on the {n} x {n} finite part (info={info})"
            )
    # fE is nonsingular by the rank decisions, so beta != 0.  LAPACK returns a complex pair
    # with possibly different beta; make the pair exact conjugates.
    w = (ar + 1j * ai) / beta
    i = 0
    while i < n:
        if ai[i] > 0 and i + 1 < n:
            w[i + 1] = np.conj(w[i])
            i += 2
        else:
            i += 1
    return _sort_finite(w)


def _make_structure(eigs, inf_div, right, left, shape, tol, decisions=(), default_tol=None):
    m, n = shape
    nrank = n - len(right)
    return PencilStructure(
        finite_eigenvalues=_frozen_array(eigs, complex),
        infinite_divisors=tuple(int(h) for h in sorted(inf_div)),
        right_indices=tuple(int(k) for k in sorted(right)),
        left_indices=tuple(int(k) for k in sorted(left)),
        normal_rank=int(nrank),
        shape=(int(m), int(n)),
        tol=float(tol),
        decisions=tuple(decisions),
        default_tol=None if default_tol is None else float(default_tol),
    )


def _prepare(A, E, atol, rtol, balance):
    A, E = as_pencil(A, E)
    if balance:
        from .balance import balance_pencil

        (A, E), _, _ = balance_pencil(A, E)
    tol = rank_tolerance(A, E, atol=atol, rtol=rtol)
    return A, E, tol


# --------------------------------------------------------------------------------------------
# public functions
# --------------------------------------------------------------------------------------------


def pencil_structure(A, E=None, *, atol=None, rtol=None, balance=False, method="staircase"):
    """Kronecker structure of the pencil ``sE - A`` of any shape.

    Parameters
    ----------
    A, E : (m, n) array_like
        Real matrices of the pencil ``sE - A``; any shape, empty ones included.  A
        descriptor system may be given alone as ``A`` (its pencil ``sE - A``; a
        ``control.StateSpace`` gives ``sI - A``).
    atol, rtol : float, optional
        Absolute and relative tolerance of the rank decisions; one threshold
        ``tol = max(atol, rtol * max(||A||_1, ||E||_1))`` is used for every decision (see
        :mod:`descriptor.tolerance`).
    balance : bool, optional
        Scale the pencil first by SLICOT TG01AD (:func:`balance_pencil`); the structure is
        invariant under the diagonal scaling, and the tolerance is computed on the scaled
        pencil.  Default False.
    method : {"staircase", "ag08bd"}, optional
        ``"staircase"`` (default): the orthogonal staircase reduction of this package, whose
        rank decisions are SVD-based (the rank of ``E`` possibly certified by QR bounds
        instead) and follow the tolerance policy exactly, and which is
        the same reduction that :func:`is_regular` and :func:`finite_infinite_split` use.
        ``"ag08bd"``: SLICOT AG08BD (rank decisions by QR with column pivoting and
        incremental condition estimation; the threshold is passed as the relative tolerance
        ``tol / max(||A||_F, ||E||_F)``, so decisions close to the threshold can differ).

    Returns
    -------
    PencilStructure
        Finite eigenvalues, infinite elementary divisors, right and left Kronecker indices,
        normal rank and shape, with the derived ``regular``, ``index``, ``n_finite``,
        ``n_impulsive`` and ``n_nondynamic``.

    Raises
    ------
    DimensionError, NonFiniteError, ComplexDataError
        For matrices of different shapes, with NaN/Inf, or complex.
    ArgumentError
        For a bad tolerance or method.
    SlycotError
        If SLICOT fails (``balance=True`` or ``method="ag08bd"``).

    Notes
    -----
    With ``r = rank E`` (certified by bounds from the QR factorization with column pivoting
    of ``E`` when they decide it far from the threshold, otherwise decided on its singular
    values; :attr:`~descriptor.pencil.decisions.RankDecision.bounds`), that factorization
    and an RZ factorization bring the pencil to the form
    ``[[B, At - s Et], [D, C]]`` with ``Et`` upper triangular and nonsingular.  The right
    staircase (Van Dooren 1979, the "reversed-pencil" algorithm for the eigenvalue at
    infinity of ``E - mu A``, in the structure-preserving form of Beelen and Van Dooren
    1988) then compresses, step after
    step, the ``E``-null columns: step ``i`` finds a block of ``nu_i`` rows and ``mu_i``
    columns, and

    .. math::

        \\#\\{L_{i-1}\\} = \\mu_i - \\nu_i, \\qquad
        \\#\\{\\text{Jordan blocks of order } i \\text{ at } \\infty\\} = \\nu_i - \\mu_{i+1}.

    The left staircase is the same algorithm on the pertransposed remainder ``J M^T J``, and
    what is left is a square pencil with triangular nonsingular ``E`` whose QZ eigenvalues
    are the finite eigenvalues.  When there are left blocks and one of the decisions of the
    left staircase is fragile (a singular value near the threshold, where the rounding
    errors of the right staircase may have moved it), its ranks are taken from the right
    staircase of the pertransposed pencil itself instead (decided on the data, before any
    other reduction, exactly as the right chains are), provided both staircases agree on
    the infinite structure; a chain of left blocks is then as reliable as a chain of right
    blocks (observability pencils ``[sE - A; -C]`` are as well treated as controllability
    pencils ``[sE - A, -B]``).  The QZ iteration runs on the finite part only, whose ``E``
    is triangular already (LAPACK ``dgghrd`` and ``dhgeqz``; the blocked ``dgghd3`` and the
    multishift ``dlaqz0`` of ``dggev3`` for a large part where scipy's OpenBLAS provides
    them; ``dggev`` for data outside its safe range).

    A narrow step (few columns, many rows) is done by Givens rotations of adjacent rows
    that keep ``Et`` triangular up to a few subdiagonals, followed by one RZ factorization
    of an upper trapezoidal block (LAPACK ``tzrzf``), so that a long chain of steps (a
    single-input controllability pencil, say) costs ``O(n^3)`` in all; a wide step uses
    dense QR and RQ factorizations.  A pencil with nonsingular ``E`` costs one QR
    factorization of ``E`` (with a triangular inverse for the certificate, or an SVD when
    the bounds do not decide) plus one QZ (eigenvalues only).

    For a regular pencil the number of finite eigenvalues is ``deg det(sE - A)`` and
    ``n_impulsive = rank E - n_finite``, ``n_nondynamic = n - rank E``.

    The reduction is backward stable: the structure returned is the exact structure of a
    pencil within about ``tol`` of the data (every discarded block is below ``tol``).  It
    is a staircase method, though, and inherits their known limitation: when right (or
    left) Kronecker blocks of large index ``k`` coexist with finite eigenvalues, the
    rounding noise seen by the last rank decisions of the chain grows like
    ``(|lambda| / sigma)^k`` (``sigma`` the scale of the chain), as in the controllability
    staircase of a single-input system with a long chain.  With ``|lambda|^k`` beyond about
    ``1 / (n eps)`` the finite eigenvalue is absorbed into the Kronecker block (SLICOT
    AG08BD behaves the same); scale the problem, or pass a larger ``rtol``.

    References
    ----------
    P. Van Dooren, "The computation of Kronecker's canonical form of a singular pencil",
    Linear Algebra Appl. 27 (1979) 103-140.
    T. Beelen and P. Van Dooren, "An improved algorithm for the computation of Kronecker's
    canonical form of a singular pencil", Linear Algebra Appl. 105 (1988) 9-65.
    J. Demmel and B. Kågström, "The generalized Schur decomposition of an arbitrary pencil
    A - lambda B" (GUPTRI), ACM Trans. Math. Software 19 (1993) 160-174 and 175-201.
    P. Misra, P. Van Dooren and A. Varga, "Computation of structural invariants of
    generalized state-space systems", Automatica 30 (1994) 1921-1936 (SLICOT AG08BD).

    Examples
    --------
    ``E = diag(1, N_2)`` with ``N_2`` the 2 x 2 nilpotent Jordan block and ``A = I``: one
    finite eigenvalue 1 and one Jordan block of order 2 at infinity (index 2).

    >>> import numpy as np
    >>> from descriptor.pencil import pencil_structure
    >>> E = np.array([[1.0, 0, 0], [0, 0, 1], [0, 0, 0]])
    >>> st = pencil_structure(np.eye(3), E)
    >>> st.finite_eigenvalues.real.round(12).tolist(), st.infinite_divisors, st.index
    ([1.0], (2,), 2)
    >>> st.n_impulsive, st.n_nondynamic
    (1, 1)

    The rectangular pencil ``[sE - A, -B]`` of an uncontrollable system: its finite
    eigenvalues are the uncontrollable modes (here -2).

    >>> A = np.diag([-1.0, -2.0]); B = np.array([[1.0], [0.0]])
    >>> st = pencil_structure(np.hstack([A, B]), np.hstack([np.eye(2), np.zeros((2, 1))]))
    >>> st.finite_eigenvalues.real.round(12).tolist(), st.right_indices, st.normal_rank
    ([-2.0], (1,), 2)
    """
    A, E = pencil_matrices(A, E, "pencil_structure")
    A, E, tol = _prepare(A, E, atol, rtol, balance)
    m, n = A.shape
    if method not in ("staircase", "ag08bd"):
        raise ArgumentError(f"method must be 'staircase' or 'ag08bd', got {method!r}")
    c = 1.0
    if atol is None and rtol is None and method == "staircase":
        # the default threshold decides on the time-normalized pencil (c A, E), c = |E|/|A|:
        # rank decisions on E are then relative to E, those on A relative to A, and the
        # structure is the same in any time unit (A -> a A scales c by 1/a)
        c = time_normalization(A, E)
        if c != 1.0:
            A = c * A
            tol = rank_tolerance(A, E, rtol=rtol)
    if method == "ag08bd":
        check_scaling(A, E, tol, atol=atol, rtol=rtol, what="pencil_structure")
        return _structure_ag08bd(A, E, tol)
    info = rank_of_E(E)
    run = _staircase_run(A, E, info)
    tol0 = tol
    red, decisions, tol, default_tol = decide_threshold(
        run, A, E, tol, atol, rtol, "pencil_structure"
    )
    # the scaling diagnosis at the threshold of the data, with the decision on E and the
    # singular values of A on the null spaces of E that the first reduction made (no SVD of
    # E with vectors)
    dec_E, null_values = run.seen.get(tol0, (None, None))
    check_scaling(
        A,
        E,
        tol0,
        atol=atol,
        rtol=rtol,
        svd_E=info.svals,
        rank_E=None if dec_E is None else (dec_E.rank, dec_E.largest_dropped),
        null_values=null_values,
        what="pencil_structure",
    )
    if red is None:
        # generic case: E nonsingular, the whole pencil is the regular finite part
        return _make_structure(
            _generic_eigenvalues(A, E, info) / c, (), (), (), (m, n), tol, decisions, default_tol
        )
    return _make_structure(
        _finite_eigenvalues(red.finite_A, red.finite_E) / c,
        infinite_divisors_from(red.right_blocks),
        right_indices_from(red.right_blocks),
        right_indices_from(red.left_blocks),
        (m, n),
        tol,
        decisions,
        default_tol,
    )


def _staircase_run(A, E, rank_E=None, *, left=True, accumulate=False):
    """``run(t) -> (reduction, decisions)`` of the staircase at the threshold ``t``.

    ``rank_E`` (:func:`~descriptor.pencil._rank_e.rank_of_E` of ``E``) decides the rank of
    ``E`` at every threshold tried; a square nonsingular ``E`` gives ``(None, [the decision
    on rank E])`` (the whole pencil is finite).  ``run.seen`` maps each threshold run to the
    decision on the rank of ``E`` and the singular values of ``A`` on the null spaces of
    ``E`` (:attr:`Reduction.null_values`), for :func:`check_scaling`.
    """
    m, n = A.shape
    if rank_E is None:
        rank_E = rank_of_E(E)
    seen = {}

    def run(t):
        if m == n and n:
            r, dec = decide_rank_E(rank_E, t)
            if r == n:
                seen[t] = (dec, np.zeros(0))
                return None, [dec]
        red = reduce_pencil(A, E, t, accumulate=accumulate, left=left, rank_E=rank_E)
        dec = next((d for d in red.decisions if d.stage == "rank E"), None)
        seen[t] = (dec, red.null_values)
        return red, red.decisions

    run.seen = seen
    return run


def _generic_eigenvalues(A, E, rank_E):
    """Eigenvalues of ``sE - A`` with ``E`` square and nonsingular: the QZ of the pencil
    with ``E`` triangularized by the factor that decided its rank."""
    tri = triangular_pencil(rank_E, A)
    return _finite_eigenvalues(*tri) if tri is not None else _finite_eigenvalues(A, E)


def decide_threshold(run, A, E, tol, atol, rtol, what):
    """``(result, decisions, tol, default_tol)`` of ``run`` at the user's threshold or, with
    the default tolerance, at the widest plateau next to it
    (:func:`descriptor.pencil.decisions.widest_plateau`); fragile decisions are warned
    about (:func:`descriptor.pencil.decisions.warn_fragile`) naming ``what``.
    """
    if atol is None and rtol is None:
        scale = max((np.linalg.norm(M, 1) for M in (A, E) if M.size), default=0.0)
        choice = widest_plateau(run, tol, EPS * scale)
        result, decisions = choice.result, choice.decisions
        default_tol = choice.default_tol if choice.raised else None
        tol = choice.tol
    else:
        result, decisions = run(tol)
        decisions, default_tol = tuple(decisions), None
    warn_fragile(decisions, what)
    return result, decisions, tol, default_tol


def structure_at(A, E, tol):
    """The :class:`PencilStructure` of validated ``(A, E)`` at the absolute threshold
    ``tol``, with its decisions and without warnings (kernel of the analysis functions,
    which report the decisions themselves)."""
    m, n = A.shape
    info = rank_of_E(E)
    red, decisions = _staircase_run(A, E, info)(tol)
    if red is None:
        return _make_structure(_generic_eigenvalues(A, E, info), (), (), (), (m, n), tol, decisions)
    return _make_structure(
        _finite_eigenvalues(red.finite_A, red.finite_E),
        infinite_divisors_from(red.right_blocks),
        right_indices_from(red.right_blocks),
        right_indices_from(red.left_blocks),
        (m, n),
        tol,
        decisions,
    )


def _structure_ag08bd(A, E, tol):
    scale = max(np.linalg.norm(A, "fro"), np.linalg.norm(E, "fro"))
    rel = 0.0 if scale == 0 else tol / scale
    if rel >= 1.0:
        rel = 1.0 - 1e-12
    if rel == 0.0 and scale > 0:
        rel = np.finfo(float).tiny  # AG08BD would replace 0 by its own default
    out = ag08bd(A, E, tol=rel)
    return _make_structure(
        _finite_eigenvalues(out["Af"], out["Ef"]),
        out["infe"],
        out["kronr"],
        out["kronl"],
        A.shape,
        tol,
    )


def kronecker_like_form(A, E, *, atol=None, rtol=None):
    """Orthogonal Kronecker-like form ``Q^T (sE - A) Z`` of a pencil of any shape.

    The form is block upper triangular and separates the right Kronecker blocks and the
    infinite elementary divisors, the finite eigenvalues, and the left Kronecker blocks.

    Parameters
    ----------
    A, E : (m, n) array_like
        The pencil ``sE - A`` (any shape).
    atol, rtol : float, optional
        Tolerances of the rank decisions (see :func:`pencil_structure`).

    Returns
    -------
    KroneckerLikeForm
        ``Q``, ``Z`` orthogonal, the transformed ``A = Q' A Z`` and ``E = Q' E Z`` in block
        upper triangular form, the block sizes and the staircase dimensions.

    Raises
    ------
    DimensionError, NonFiniteError, ComplexDataError
        For matrices of different shapes, with NaN/Inf, or complex.
    ArgumentError
        For non-numeric data or a negative or non-finite ``atol``/``rtol``.

    Notes
    -----
    The same reduction as :func:`pencil_structure` with the transformations accumulated.
    Since only orthogonal transformations are used and every negligible block is set to
    zero, ``Q (A_out, E_out) Z'`` differs from ``(A, E)`` by at most about ``tol`` per rank
    decision.

    References
    ----------
    P. Van Dooren, "The computation of Kronecker's canonical form of a singular pencil",
    Linear Algebra Appl. 27 (1979) 103-140.
    T. Beelen and P. Van Dooren, "An improved algorithm for the computation of Kronecker's
    canonical form of a singular pencil", Linear Algebra Appl. 105 (1988) 9-65.
    J. Demmel and B. Kågström, "The generalized Schur decomposition of an arbitrary pencil
    A - lambda B" (GUPTRI, a form of the same kind), ACM Trans. Math. Software 19 (1993)
    160-174 and 175-201.

    Examples
    --------
    >>> import numpy as np
    >>> from descriptor.pencil import kronecker_like_form
    >>> A = np.array([[0.0, 1.0]]); E = np.array([[1.0, 0.0]])   # the block L_1: [s, -1]
    >>> klf = kronecker_like_form(A, E)
    >>> klf.rows, klf.cols, klf.right_staircase
    ((1, 0, 0), (2, 0, 0), ((1, 1), (0, 1)))
    >>> bool(np.allclose(klf.Q.T @ A @ klf.Z, klf.A))
    True
    """
    A, E = as_pencil(A, E)
    c = time_scale(A, E, atol, rtol)
    An = c * A if c != 1.0 else A
    tol = rank_tolerance(An, E, atol=atol, rtol=rtol)
    check_scaling(An, E, tol, atol=atol, rtol=rtol, what="kronecker_like_form")
    red = reduce_pencil(An, E, tol, accumulate=True)
    return KroneckerLikeForm(
        A=red.A / c if c != 1.0 else red.A,
        E=red.E,
        Q=red.Q,
        Z=red.Z,
        rows=tuple(int(k) for k in red.rows),
        cols=tuple(int(k) for k in red.cols),
        right_staircase=tuple((int(a), int(b)) for a, b in red.right_blocks),
        left_staircase=tuple((int(a), int(b)) for a, b in red.left_blocks),
        tol=float(tol),
        decisions=tuple(red.decisions),
    )


def _right_blocks_only(A, E, tol):
    """Right staircase only (no left staircase, no QZ)."""
    m, n = A.shape
    if m == n and n > 0 and count_above(svd_values(E), tol) == n:
        return []
    return reduce_pencil(A, E, tol, accumulate=False, left=False).right_blocks


def normal_rank(A, E, *, atol=None, rtol=None):
    """Normal rank of the pencil ``sE - A``: its rank for almost every ``s``.

    Parameters
    ----------
    A, E : (m, n) array_like
        The pencil (any shape).
    atol, rtol : float, optional
        Tolerances of the rank decisions (see :func:`pencil_structure`).

    Returns
    -------
    int
        ``n`` minus the number of right Kronecker blocks.

    Raises
    ------
    DimensionError, NonFiniteError, ComplexDataError
        For matrices of different shapes, with NaN/Inf, or complex.
    ArgumentError
        For non-numeric data or a negative or non-finite ``atol``/``rtol``.

    Notes
    -----
    Only the right staircase of :func:`pencil_structure` is computed (no QZ): the normal
    rank is ``n - #{right blocks}``.

    References
    ----------
    P. Van Dooren, Linear Algebra Appl. 27 (1979) 103-140.

    Examples
    --------
    >>> import numpy as np
    >>> from descriptor.pencil import normal_rank
    >>> normal_rank([[1.0, 0], [0, 0]], [[0.0, 1], [0, 0]])   # [[-1, s], [0, 0]]
    1
    """
    A, E = as_pencil(A, E)
    A = time_scale(A, E, atol, rtol) * A
    tol = rank_tolerance(A, E, atol=atol, rtol=rtol)
    check_scaling(A, E, tol, atol=atol, rtol=rtol, what="normal_rank")
    return int(A.shape[1] - len(right_indices_from(_right_blocks_only(A, E, tol))))


def is_regular(A, E=None, *, atol=None, rtol=None):
    """True when ``sE - A`` is square and ``det(sE - A)`` is not identically zero.

    Parameters
    ----------
    A, E : (m, n) array_like
        The pencil; a non-square pencil is never regular.  A descriptor system may be
        given alone as ``A`` (its pencil ``sE - A``).
    atol, rtol : float, optional
        Tolerances of the rank decisions (see :func:`pencil_structure`).

    Returns
    -------
    bool
        The decision at the threshold ``tol = max(atol, rtol * max(||A||_1, ||E||_1))``; a
        non-square pencil gives False (no error).

    Raises
    ------
    DimensionError, NonFiniteError, ComplexDataError
        For matrices of different shapes, with NaN/Inf, or complex.
    ArgumentError
        For non-numeric data or a negative or non-finite ``atol``/``rtol``.

    Notes
    -----
    A square pencil is regular exactly when it has no right Kronecker block (square pencils
    have as many right as left blocks), so only the right staircase is computed; when ``E``
    is numerically nonsingular this costs one singular value decomposition of ``E``.  The
    decision is the one :func:`pencil_structure` makes.

    References
    ----------
    P. Van Dooren, Linear Algebra Appl. 27 (1979) 103-140.

    Examples
    --------
    >>> import numpy as np
    >>> from descriptor.pencil import is_regular
    >>> is_regular(np.eye(2), [[0.0, 1], [0, 0]])
    True
    >>> is_regular([[1.0, 0], [0, 0]], [[1.0, 0], [0, 0]])   # det(sE - A) = 0
    False
    """
    A, E = pencil_matrices(A, E, "is_regular")
    if A.shape[0] != A.shape[1]:
        return False
    A = time_scale(A, E, atol, rtol) * A
    tol = rank_tolerance(A, E, atol=atol, rtol=rtol)
    check_scaling(A, E, tol, atol=atol, rtol=rtol, what="is_regular")
    return all(nu == mu for nu, mu in _right_blocks_only(A, E, tol))
