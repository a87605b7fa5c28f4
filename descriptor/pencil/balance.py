"""Diagonal balancing of a pencil or a descriptor triple by SLICOT TG01AD."""

import numpy as np

from .._validation import as_matrix, as_pencil, nonnegative_number
from ..exceptions import DimensionError
from ._slicot import tg01ad

__all__ = ["balance_pencil"]


def balance_pencil(A, E, B=None, C=None, *, thresh=0.0):
    """Balance ``sE - A`` (and optionally ``B``, ``C``) by diagonal scaling (SLICOT TG01AD).

    Parameters
    ----------
    A, E : (l, n) array_like
        The pencil ``sE - A`` (rectangular allowed).
    B : (l, m) array_like, optional
        Input matrix; included in the balancing when given.
    C : (p, n) array_like, optional
        Output matrix; included in the balancing when given.
    thresh : float, optional
        Entries of magnitude at most ``thresh`` are ignored by the balancing (default 0).

    Returns
    -------
    matrices : tuple of ndarray
        ``(Dl A Dr, Dl E Dr)`` when neither ``B`` nor ``C`` is given, otherwise
        ``(Dl A Dr, Dl E Dr, Dl B, C Dr)`` with ``None`` in place of a matrix not given.
    lscale : (l,) ndarray
        The diagonal of the left scaling ``Dl``.
    rscale : (n,) ndarray
        The diagonal of the right scaling ``Dr``.

    Raises
    ------
    DimensionError, NonFiniteError, ComplexDataError
        For inconsistent shapes or bad entries.
    ArgumentError
        For a ``thresh`` that is not a finite number ``>= 0``.
    SlycotError
        If TG01AD fails.

    Notes
    -----
    TG01AD chooses ``Dl`` and ``Dr`` so that the rows and columns of the system pencil
    ``diag(Dl, I) [[A - s E, B], [C, 0]] diag(Dr, I)`` are as close in norm as possible (a
    generalization of Ward's pencil balancing).  A diagonal scaling is a strict equivalence:
    the Kronecker structure and the finite eigenvalues are unchanged, and the transfer
    function ``C (sE - A)^{-1} B`` as well.

    References
    ----------
    R. C. Ward, "Balancing the generalized eigenvalue problem", SIAM J. Sci. Stat. Comput.
    2 (1981) 141-152.  SLICOT Library, routine TG01AD.

    Examples
    --------
    >>> import numpy as np
    >>> from descriptor.pencil import balance_pencil
    >>> A = np.array([[1.0, 1e4], [1e-4, 1.0]]); E = np.eye(2)
    >>> (Ab, Eb), dl, dr = balance_pencil(A, E)
    >>> bool(np.allclose(Ab, dl[:, None] * A * dr)), float(abs(Ab).max()) < 1e3
    (True, True)
    """
    A, E = as_pencil(A, E)
    l, n = A.shape
    thresh = nonnegative_number(thresh, "thresh")
    Bm = np.zeros((l, 0)) if B is None else as_matrix(B, "B")
    Cm = np.zeros((0, n)) if C is None else as_matrix(C, "C")
    if B is not None and Bm.shape[0] != l:
        raise DimensionError(f"B must have {l} rows (as A), got shape {Bm.shape}")
    if C is not None and Cm.shape[1] != n:
        raise DimensionError(f"C must have {n} columns (as A), got shape {Cm.shape}")
    Ab, Eb, Bb, Cb, lscale, rscale = tg01ad(A, E, Bm, Cm, thresh=thresh)
    if B is None and C is None:
        return (Ab, Eb), lscale, rscale
    return (Ab, Eb, None if B is None else Bb, None if C is None else Cb), lscale, rscale
