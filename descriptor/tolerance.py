"""The tolerance policy used by every rank decision of :mod:`descriptor`.

Tolerance policy
----------------
Every function that decides a rank (regularity, index, Kronecker structure,
controllability, zeros, conversions, pole placement) takes the keywords ``atol`` and
``rtol`` and derives **one** threshold per problem,

.. math::

    \\mathrm{tol} = \\max(\\mathrm{atol},\\; \\mathrm{rtol}\\cdot s),
    \\qquad s = \\max_k \\lVert M_k \\rVert_1 ,

where the :math:`M_k` are the data matrices of the problem (``A`` and ``E`` for a pencil;
``A, E, B, C`` and ``D`` for a system-level test).  A singular value (or the diagonal of a
rank-revealing factorization) counts as nonzero when it is larger than ``tol``.  The rank
of ``E`` in the pencil layer is decided from its QR factorization with column pivoting when
the factor certifies the decision (a lower bound of the smallest kept and an upper bound of
the largest dropped singular value, both far from ``tol``: the rank the singular values
would give, recorded with the bounds); otherwise on the singular values
(``descriptor/pencil/_rank_e.py``).

Defaults follow the convention of MatrixPencils.jl: ``atol = 0`` and
``rtol = RTOL_FACTOR * n * eps`` with ``n`` the largest dimension of the problem and
``eps`` the machine epsilon; when a positive ``atol`` is given and ``rtol`` is not, then
``rtol = 0`` so that the absolute tolerance is used as given.

Units of time, inputs and outputs
---------------------------------
``A -> a A`` (a change of the unit of time) changes no exact rank, but one threshold
``rtol * max(||A||_1, ||E||_1)`` would judge the singular values of a tiny ``E`` against a
large ``A``.  With the default tolerance (``atol`` and ``rtol`` both None) every rank
decision on a pencil is therefore made on the *time-normalized* data ``(c A, E)``,
``c = ||E||_1 / ||A||_1`` rounded to a power of two (the rule lives in
``descriptor/pencil/_scaling.py``: ``time_normalization``, ``time_scale``), and ``B``,
``C`` are brought to that scale by powers of two; so the default threshold is relative to
each matrix and no verdict depends on the units of time, inputs or outputs.  Every factor is
exact: eigenvalues, poles and zeros are divided by ``c`` again and returned matrices are in
the units of the data.  The ``tol`` reported by a result is the threshold of the normalized
data.  An explicit ``atol`` or ``rtol`` keeps its exact meaning: the formula above on the
data as given (and an :class:`~descriptor.exceptions.IllConditionedWarning` when that
makes a decision depend on the relative scale of ``A`` and ``E``).

A tolerance relative to a small sub-block of the data would turn rounding noise into rank;
so sub-problems (steps of a staircase reduction, blocks of a transformed pencil) reuse the
threshold of the whole problem.

Recorded decisions and the default threshold
--------------------------------------------
Each rank decision is recorded (:class:`descriptor.pencil.decisions.RankDecision`: step,
threshold, smallest singular value kept, largest dropped).  A staircase depends on its
threshold only through these decisions, so it gives one result on a whole interval of
thresholds, its *plateau* (the largest dropped to the smallest kept value).  With the
default tolerance (neither ``atol`` nor ``rtol`` given) :func:`descriptor.pencil_structure`
does not stop at a threshold that sits at the edge of a plateau: when a kept singular
value is within ``FLIP_FACTOR = 1e3`` of the default threshold, it tries the thresholds just
above each plateau, up to ``RAISE_MAX = 1e6`` times the default, and returns the structure
of the widest plateau (in decades, above the rounding level ``eps max ||M_k||_1``) at the
centre of that plateau, recording the default in ``PencilStructure.default_tol``.  An
explicit ``atol`` or ``rtol`` is used exactly as given.  A decision that would flip for a
threshold ``FLIP_FACTOR`` times larger or ``DROP_MARGIN = 2`` times smaller is reported by
an :class:`~descriptor.exceptions.IllConditionedWarning` naming the step.

References
----------
A. Varga, MatrixPencils.jl documentation, "Tolerances".
G. H. Golub and C. F. Van Loan, *Matrix Computations*, 4th ed., Sec. 5.4 (numerical rank).
"""

import numpy as np
import scipy.linalg as sla
from scipy.linalg import lapack

from .exceptions import ArgumentError

__all__ = [
    "EPS",
    "RTOL_FACTOR",
    "default_rtol",
    "rank_tolerance",
    "svd",
    "svd_values",
    "numerical_rank",
    "null_space",
    "range_space",
    "left_null_space",
]

EPS = float(np.finfo(float).eps)

#: Multiple of ``n * eps`` used as the default relative tolerance.
#:
#: Calibrated on the staircase reductions of the pencil layer (property tests on pencils of
#: known Kronecker structure, sizes up to 40, hidden by random transformations): the
#: rounding noise that a rank decision must ignore reaches about ``20-200 n eps ||.||_1``
#: when right or left Kronecker blocks coexist with finite eigenvalues (the noise is
#: amplified like ``(||A_f|| / sigma)^k`` along a chain of ``k`` staircase steps, as in a
#: controllability staircase), so a factor 10 misjudged a few percent of such cases;
#: the smallest nonzero singular values of those problems stay above ``1e10 n eps ||.||_1``.
RTOL_FACTOR = 100.0


def default_rtol(n):
    """Default relative tolerance ``RTOL_FACTOR * max(n, 1) * eps``."""
    return RTOL_FACTOR * max(int(n), 1) * EPS


def _tolerance_value(value, name):
    """``value`` as a float, or ArgumentError unless it is a finite real number >= 0."""
    if isinstance(value, (bool, np.bool_, str, bytes)) or np.ndim(value) != 0:
        raise ArgumentError(f"{name} must be a finite number >= 0, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ArgumentError(f"{name} must be a finite number >= 0, got {value!r}") from None
    if not np.isfinite(x) or x < 0:
        raise ArgumentError(f"{name} must be a finite number >= 0, got {value!r}")
    return x


def rank_tolerance(*matrices, atol=None, rtol=None):
    """Absolute threshold for rank decisions on a problem with the given data.

    Parameters
    ----------
    *matrices : array_like
        The data matrices of the problem (for example ``A, E`` or ``A, E, B, C``).
    atol : float, optional
        Absolute tolerance (default 0).
    rtol : float, optional
        Relative tolerance.  Default ``RTOL_FACTOR * n * eps`` with ``n`` the largest
        dimension of any matrix, or 0 when a positive ``atol`` is given.

    Returns
    -------
    float
        ``max(atol, rtol * max_k ||M_k||_1)``.

    Raises
    ------
    ArgumentError
        If ``atol`` or ``rtol`` is not a real number (a string, an array, a boolean, a
        complex number), is negative or is not finite.
    """
    atol = 0.0 if atol is None else _tolerance_value(atol, "atol")
    mats = [np.asarray(M) for M in matrices if M is not None]
    n = max((max(M.shape) for M in mats if M.ndim == 2 and M.size), default=1)
    if rtol is None:
        rtol = 0.0 if atol > 0 else default_rtol(n)
    rtol = _tolerance_value(rtol, "rtol")
    scale = max((np.linalg.norm(M, 1) for M in mats if M.ndim == 2 and M.size), default=0.0)
    return max(atol, rtol * scale)


#: Below this size the SVDs use LAPACK ``gesvd`` (for small blocks it is as fast as
#: ``gesdd`` and avoids the occasional long stalls of ``gesdd`` observed on small matrices),
#: above it ``gesdd`` (faster for large matrices).
GESVD_BELOW = 64


#: Optimal workspace of the direct LAPACK SVD calls, by (driver, shape, vectors, full).
_LWORK = {}


def _direct(driver, M, compute_uv, full_matrices):
    """``scipy.linalg.svd`` (``compute_uv`` False: ``svdvals``) of a nonempty float64 matrix
    by a direct call of LAPACK ``d<driver>`` with the same arguments and the same optimal
    workspace, cached by shape (the per-call overhead of the wrapper is most of the cost of
    the small SVDs of the staircase steps).  Returns None for any other input (the caller
    then uses scipy) and raises :class:`numpy.linalg.LinAlgError` when LAPACK does not
    converge, as scipy does."""
    if M.dtype != np.float64 or M.ndim != 2 or M.size == 0:
        return None
    m, n = M.shape
    key = (driver, m, n, compute_uv, full_matrices)
    lwork = _LWORK.get(key)
    if lwork is None:
        query = getattr(lapack, f"d{driver}_lwork")
        work, info = query(m, n, compute_uv=compute_uv, full_matrices=full_matrices)
        if info != 0:
            return None
        if len(_LWORK) > 4096:  # many distinct shapes: start the cache afresh
            _LWORK.clear()
        lwork = _LWORK[key] = max(1, int(work))
    routine = getattr(lapack, f"d{driver}")
    u, s, vt, info = routine(M, compute_uv=compute_uv, full_matrices=full_matrices, lwork=lwork)
    if info > 0:
        raise np.linalg.LinAlgError("SVD did not converge")
    if info < 0:  # pragma: no cover - arguments are checked above
        return None
    return (u, s, vt) if compute_uv else s


def svd(M, full_matrices=True):
    """SVD ``M = U diag(s) Vt`` (``gesvd`` for small, ``gesdd`` for large matrices).

    ``gesdd`` can fail to converge, and some LAPACK builds return NaN singular vectors
    without any error for matrices with tightly clustered singular values (seen with
    OpenBLAS on compressions of canonical blocks); both cases are caught and the SVD is
    recomputed by ``gesvd``.
    """
    M = np.asarray(M)
    if min(M.shape) <= GESVD_BELOW:
        out = _direct("gesvd", M, True, full_matrices)
        if out is not None:
            return out
        return sla.svd(M, full_matrices=full_matrices, lapack_driver="gesvd", check_finite=False)
    try:
        out = sla.svd(M, full_matrices=full_matrices, lapack_driver="gesdd", check_finite=False)
        if all(np.isfinite(x).all() for x in out):
            return out
    except np.linalg.LinAlgError:  # pragma: no cover - gesdd convergence failure
        pass
    return sla.svd(M, full_matrices=full_matrices, lapack_driver="gesvd", check_finite=False)


def svd_values(M):
    """Singular values of ``M`` (``gesdd`` with a ``gesvd`` fallback, see :func:`svd`)."""
    M = np.asarray(M)
    if M.size == 0:
        return np.zeros(0)
    try:
        s = _direct("gesdd", M, False, False)
        if s is None:
            s = sla.svdvals(M, check_finite=False)
        if np.isfinite(s).all():
            return s
    except np.linalg.LinAlgError:  # pragma: no cover - gesdd convergence failure
        pass
    return sla.svd(M, compute_uv=False, lapack_driver="gesvd", check_finite=False)


def numerical_rank(M, tol):
    """Number of singular values of ``M`` larger than ``tol``."""
    M = np.asarray(M)
    if M.size == 0:
        return 0
    return int(np.count_nonzero(svd_values(M) > tol))


def null_space(M, tol):
    """Orthonormal basis (columns) of the numerical right null space of ``M``."""
    M = np.atleast_2d(np.asarray(M))
    rows, cols = M.shape
    if cols == 0:
        return np.zeros((0, 0))
    if rows == 0:
        return np.eye(cols)
    _, s, vh = svd(M)
    r = int(np.count_nonzero(s > tol))
    return vh[r:].conj().T


def left_null_space(M, tol):
    """Orthonormal basis (columns) of the numerical left null space of ``M``."""
    return null_space(np.asarray(M).conj().T, tol)


def range_space(M, tol):
    """Orthonormal basis (columns) of the numerical range of ``M``."""
    M = np.atleast_2d(np.asarray(M))
    rows, cols = M.shape
    if rows == 0 or cols == 0:
        return np.zeros((rows, 0))
    u, s, _ = svd(M)
    r = int(np.count_nonzero(s > tol))
    return u[:, :r]
