"""Small numerical helpers shared by :mod:`sliding` (not public).

The rank threshold is the tolerance policy of the toolbox, :mod:`descriptor.tolerance`
(public): one threshold ``max(atol, rtol * ||M||_1)`` per problem, ``atol = 0`` and
``rtol = descriptor.tolerance.default_rtol(n)`` (``100 n eps``) by default, ``rtol = 0`` when
only ``atol`` is given.
"""

import math

import numpy as np
from scipy.linalg import lapack as sla_lapack

from descriptor.tolerance import rank_tolerance

from .exceptions import ArgumentError, DimensionError, NonFiniteError

__all__ = [
    "rank_threshold",
    "as_vector",
    "as_real",
    "as_positive",
    "as_square_or_scalar",
    "solve_small",
    "solve_lists",
]


def rank_threshold(matrix, atol=None, rtol=None):
    """Threshold below which a singular value of ``matrix`` counts as zero.

    :func:`descriptor.tolerance.rank_tolerance` of ``matrix`` (the toolbox default
    ``rtol = descriptor.tolerance.default_rtol(n)``, ``n`` the largest dimension of
    ``matrix``), with :mod:`sliding`'s error type.

    Raises
    ------
    ArgumentError
        ``atol`` or ``rtol`` is negative.
    """
    matrix = np.atleast_2d(np.asarray(matrix, dtype=float))
    if atol is not None and atol < 0 or rtol is not None and rtol < 0:
        raise ArgumentError(f"tolerances must be nonnegative, got atol={atol}, rtol={rtol}")
    return rank_tolerance(matrix, atol=atol, rtol=rtol)


def as_vector(value, length, name):
    """Return ``value`` as a finite 1-D float array of the given length."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ArgumentError(f"{name} must be a real vector, got {value!r}") from None
    if arr.ndim == 0 and length == 1:
        arr = arr.reshape(1)
    if arr.ndim != 1 or arr.shape[0] != length:
        raise DimensionError(
            f"{name} must be a vector of length {length}, got an array of shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise NonFiniteError(f"{name} contains NaN or Inf entries")
    return arr


def as_real(value, name, *, finite=True):
    """Return ``value`` as a float, finite unless ``finite=False`` (NaN and Inf then pass,
    for the checks of a caller that expects them, e.g. a simulator's divergence test).

    Raises
    ------
    ArgumentError
        ``value`` is not a real number (strings included), or is NaN or infinite.
    """
    if type(value) is float and (not finite or math.isfinite(value)):  # the common case
        return value
    try:
        if isinstance(value, str | bytes):
            raise TypeError
        v = float(value)
    except (TypeError, ValueError):
        raise ArgumentError(f"{name} must be a real number, got {value!r}") from None
    if finite and not math.isfinite(v):
        raise ArgumentError(f"{name} must be finite, got {value!r}")
    return v


def as_positive(value, name, *, allow_zero=False):
    """Return ``value`` as a finite float, positive (or nonnegative with ``allow_zero``).

    Raises
    ------
    ArgumentError
        ``value`` is not a finite real number, or is negative, or zero (unless allowed).
    """
    v = as_real(value, name)
    if v < 0 or (v == 0 and not allow_zero):
        bound = "nonnegative" if allow_zero else "positive"
        raise ArgumentError(f"{name} must be {bound}, got {value!r}")
    return v


def as_square_or_scalar(value, size, name, *, cols=None, positive_definite=False):
    """Return a gain as a ``size x cols`` matrix; a scalar ``c`` becomes ``c * I`` (square).

    For a non-square shape (``cols`` given and different from ``size``) a scalar is not
    accepted unless ``size == cols``.
    """
    cols = size if cols is None else cols
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ArgumentError(f"{name} must be a real matrix, got {value!r}") from None
    if arr.ndim == 0:
        if size != cols:
            raise DimensionError(
                f"{name} must be a {size}x{cols} matrix; a scalar is ambiguous for this shape"
            )
        arr = float(arr) * np.eye(size)
    elif arr.ndim == 1 and size == 1 and arr.shape[0] == cols:
        arr = arr.reshape(1, cols)
    if arr.shape != (size, cols):
        raise DimensionError(f"{name} must have shape ({size}, {cols}), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise NonFiniteError(f"{name} contains NaN or Inf entries")
    if positive_definite:
        sym = 0.5 * (arr + arr.T)
        if np.min(np.linalg.eigvalsh(sym)) <= 0:
            raise ArgumentError(f"{name} must be positive definite")
    return arr


_dgesv = sla_lapack.dgesv


def solve_small(A, b):
    """Solve ``A x = b`` for a small dense ``A`` (LAPACK ``dgesv`` without numpy's overhead).

    Raises
    ------
    numpy.linalg.LinAlgError
        ``A`` is exactly singular (``info > 0``).
    """
    if A.shape[0] == 1:
        a = float(A[0, 0])
        if a == 0.0:
            raise np.linalg.LinAlgError("singular matrix")
        return np.asarray(b, dtype=float) / a
    _, _, x, info = _dgesv(A, b)
    if info != 0:
        raise np.linalg.LinAlgError("singular matrix")
    return x


def _solve3(a, b, c, d, e, f, g, h, i, r0, r1, r2):
    """``[[a, b, c], [d, e, f], [g, h, i]] x = [r0, r1, r2]`` by Gaussian elimination with
    partial pivoting on Python floats (unrolled: the constrained two-link arm's KKT system)."""
    # column 1: bring the largest |entry| to the top
    if abs(d) > abs(a) and abs(d) >= abs(g):
        a, b, c, r0, d, e, f, r1 = d, e, f, r1, a, b, c, r0
    elif abs(g) > abs(a):
        a, b, c, r0, g, h, i, r2 = g, h, i, r2, a, b, c, r0
    if a == 0.0:
        raise np.linalg.LinAlgError("singular matrix")
    m1, m2 = d / a, g / a
    e, f, r1 = e - m1 * b, f - m1 * c, r1 - m1 * r0
    h, i, r2 = h - m2 * b, i - m2 * c, r2 - m2 * r0
    # column 2
    if abs(h) > abs(e):
        e, f, r1, h, i, r2 = h, i, r2, e, f, r1
    if e == 0.0:
        raise np.linalg.LinAlgError("singular matrix")
    m2 = h / e
    i, r2 = i - m2 * f, r2 - m2 * r1
    if i == 0.0:
        raise np.linalg.LinAlgError("singular matrix")
    x2 = r2 / i
    x1 = (r1 - f * x2) / e
    return [(r0 - b * x1 - c * x2) / a, x1, x2]


def solve_lists(flat, N):
    """Solve ``A x = b`` given as one flat list ``[A row-major..., b...]``; ``x`` as a list.

    The simulator's kernels produce ``A`` and ``b`` as Python floats.  A 3x3 system (the
    KKT system of a two-joint arm with one constraint) is solved on them directly by the
    unrolled elimination :func:`_solve3` (the algorithm of ``dgesv``, a third of its cost
    once the numpy arrays are counted); other sizes go to ``dgesv``.

    Raises
    ------
    numpy.linalg.LinAlgError
        ``A`` is exactly singular (a zero pivot, as ``dgesv``'s ``info > 0``).
    """
    if N == 3:
        return _solve3(*flat)
    arr = np.array(flat)
    N2 = N * N
    return solve_small(arr[:N2].reshape(N, N), arr[N2:]).tolist()
