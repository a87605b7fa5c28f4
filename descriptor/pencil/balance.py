"""Diagonal balancing of a pencil or a descriptor triple by SLICOT TG01AD (checked)."""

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

    TG01AD's scaling is checked before it is used: every nonzero entry must stay a normal
    floating-point number, and Ward's objective (the sum of the squared ``log10``
    magnitudes of the nonzero entries of ``A, E, B, C``) must not grow.  It failed on
    ``A = 0``, ``E = -d``, ``B = -2 d_l``, ``C = 2 d_r`` (``1 x 1``, scaled over five
    decades: factors near ``1e-303``, ``E`` flushed to zero), and on 3 of 2,000 random
    pencils scaled over ``1e+-6`` the objective grew (once from 18 to 6.5e4 per entry).
    Then the rows and columns are equilibrated by powers of two instead (Ruiz's iteration,
    ``_equilibrate``: each row of ``[A, E, B]`` and column of ``[A; E; C]`` divided by the
    square root of its largest entry, until every such norm is within a factor 2 of 1),
    or, if that does not lower the objective either, not scaled.

    References
    ----------
    R. C. Ward, "Balancing the generalized eigenvalue problem", SIAM J. Sci. Stat. Comput.
    2 (1981) 141-152.  SLICOT Library, routine TG01AD.  D. Ruiz, "A scaling algorithm to
    equilibrate both rows and columns norms in matrices", Rutherford Appleton Laboratory
    report RAL-TR-2001-034 (2001).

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
    data = (A, E, Bm, Cm)
    if not _acceptable(data, (Ab, Eb, Bb, Cb), lscale, rscale):
        # Ruiz's equilibration when it improves on the data as given, else no scaling
        lscale, rscale = _equilibrate(*data)
        if _log_objective(_scaled(data, lscale, rscale)) >= _log_objective(data):
            lscale, rscale = np.ones(l), np.ones(n)
        Ab, Eb, Bb, Cb = _scaled(data, lscale, rscale)
    if B is None and C is None:
        return (Ab, Eb), lscale, rscale
    return (Ab, Eb, None if B is None else Bb, None if C is None else Cb), lscale, rscale


def _scaled(data, dl, dr):
    """``(Dl A Dr, Dl E Dr, Dl B, C Dr)`` of ``data = (A, E, B, C)`` (new arrays)."""
    A, E, B, C = data
    return dl[:, None] * A * dr, dl[:, None] * E * dr, dl[:, None] * B, C * dr


def _log_objective(mats):
    """Ward's objective: the sum of the squared ``log10`` magnitudes of the nonzero
    entries of ``mats`` (the quantity the balancing is meant to reduce)."""
    parts = [np.log10(np.abs(M[M != 0])) for M in mats if M.size]
    vals = np.concatenate(parts) if parts else np.zeros(0)
    return float(np.sum(vals * vals))


def _acceptable(data, scaled, lscale, rscale):
    """The checks of TG01AD's balancing (see :func:`balance_pencil`): finite positive
    factors, no nonzero entry flushed below the normal range, and Ward's objective not
    larger than that of the data as given."""
    factors = np.concatenate([lscale, rscale])
    if not (np.all(np.isfinite(factors)) and np.all(factors > 0)):
        return False
    tiny = np.finfo(float).tiny
    for M, S in zip(data, scaled, strict=True):
        nz = M != 0
        if not np.all(np.isfinite(S)) or np.any(np.abs(S[nz]) < tiny):
            return False
    before = _log_objective(data)
    return _log_objective(scaled) <= before + 1e-12 * max(before, 1.0)


def _equilibrate(A, E, B, C, sweeps=60):
    """Ruiz's equilibration by powers of two: ``(lscale, rscale)`` such that every nonzero
    row of ``[A, E, B]`` and column of ``[A; E; C]`` of the scaled data has a largest entry
    within a factor 2 of 1 (or ``sweeps`` sweeps were done)."""
    l, n = A.shape
    dl, dr = np.ones(l), np.ones(n)
    absA, absE, absB, absC = (np.abs(M) for M in (A, E, B, C))
    for _ in range(sweeps):
        S = np.maximum(absA, absE) * dl[:, None] * dr
        rows = S.max(axis=1, initial=0.0)
        if B.size:
            rows = np.maximum(rows, (absB * dl[:, None]).max(axis=1, initial=0.0))
        cols = S.max(axis=0, initial=0.0)
        if C.size:
            cols = np.maximum(cols, (absC * dr).max(axis=0, initial=0.0))
        fr, fc = _inverse_sqrt_power_of_two(rows), _inverse_sqrt_power_of_two(cols)
        if np.all(fr == 1.0) and np.all(fc == 1.0):
            break
        dl *= fr
        dr *= fc
    return dl, dr


def _inverse_sqrt_power_of_two(x):
    """``2^-round(log2(x) / 2)`` for the positive entries of ``x``, 1 for the zeros."""
    positive = x > 0
    return np.where(positive, np.exp2(-np.round(0.5 * np.log2(np.where(positive, x, 1.0)))), 1.0)
