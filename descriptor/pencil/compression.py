"""Orthogonal rank-revealing row and column compressions with a given threshold.

These are the elementary steps of every staircase algorithm (controllability and
observability staircases, null-space bases of ``E``, the reductions of this subpackage).
They take the absolute threshold ``tol`` of the *whole* problem, computed once by
:func:`descriptor.tolerance.rank_tolerance`; they never derive a threshold from the block
they are given.
"""

import numpy as np

from .._validation import as_matrix, nonnegative_number
from ._staircase import count_above, svd_full

__all__ = ["row_compression", "column_compression"]


def _compression(M, tol, side):
    """The orthogonal factor of the SVD of ``M`` on ``side`` (``"left"``/``"right"``), rank."""
    tol = nonnegative_number(tol, "tol")
    M = as_matrix(M, "M")
    size = M.shape[0] if side == "left" else M.shape[1]
    if M.size == 0:
        return np.eye(size), 0
    U, s, Vt = svd_full(M)
    return (U if side == "left" else Vt.T), count_above(s, tol)


def row_compression(M, *, tol):
    """Orthogonal ``U`` such that ``U.T @ M = [[M1], [0]]`` with ``M1`` of full row rank.

    Parameters
    ----------
    M : (p, q) array_like
        The matrix to compress.
    tol : float
        Absolute threshold: singular values ``> tol`` count (use the threshold of the whole
        problem, from :func:`descriptor.tolerance.rank_tolerance`).

    Returns
    -------
    U : (p, p) ndarray
        Orthogonal; ``U[:, :r]`` spans the numerical range of ``M`` and ``U[:, r:]`` its
        numerical left null space.
    r : int
        Numerical rank of ``M``.

    Raises
    ------
    ArgumentError
        ``tol`` is not a finite number ``>= 0``, or ``M`` is not numeric.
    DimensionError, NonFiniteError, ComplexDataError
        ``M`` is not a matrix (more than two dimensions), has NaN/Inf or complex entries.

    Notes
    -----
    SVD ``M = U S V'``; the rows ``r:`` of ``U' M`` have norm at most the largest discarded
    singular value (``<= tol``), and are zero for the rank-``r`` matrix nearest to ``M``.

    References
    ----------
    G. H. Golub and C. F. Van Loan, *Matrix Computations*, 4th ed., Sec. 5.4.

    Examples
    --------
    >>> import numpy as np
    >>> from descriptor.pencil import row_compression
    >>> M = np.array([[1.0, 2.0], [2.0, 4.0], [0.0, 0.0]])
    >>> U, r = row_compression(M, tol=1e-12)
    >>> r, bool(np.allclose((U.T @ M)[r:], 0))
    (1, True)
    """
    return _compression(M, tol, "left")


def column_compression(M, *, tol):
    """Orthogonal ``V`` such that ``M @ V = [M1, 0]`` with ``M1`` of full column rank.

    Parameters
    ----------
    M : (p, q) array_like
        The matrix to compress.
    tol : float
        Absolute threshold (see :func:`row_compression`).

    Returns
    -------
    V : (q, q) ndarray
        Orthogonal; ``V[:, r:]`` is an orthonormal basis of the numerical null space of
        ``M`` and ``V[:, :r]`` of its orthogonal complement (the row space).
    r : int
        Numerical rank of ``M``.

    Raises
    ------
    ArgumentError
        ``tol`` is not a finite number ``>= 0``, or ``M`` is not numeric.
    DimensionError, NonFiniteError, ComplexDataError
        ``M`` is not a matrix (more than two dimensions), has NaN/Inf or complex entries.

    References
    ----------
    G. H. Golub and C. F. Van Loan, *Matrix Computations*, 4th ed., Sec. 5.4.

    Examples
    --------
    >>> import numpy as np
    >>> from descriptor.pencil import column_compression
    >>> M = np.array([[1.0, 1.0, 0.0]])
    >>> V, r = column_compression(M, tol=1e-12)
    >>> r, bool(np.allclose(M @ V[:, r:], 0))
    (1, True)
    """
    return _compression(M, tol, "right")
