"""Time normalization and scaling diagnosis of the rank threshold of a pencil ``sE - A``
(private; the names of ``__all__`` are shared by the pencil, analysis and conversion layers).

Time normalization
------------------
``A -> a A`` is a change of the unit of time (``s -> a s``): it changes no rank decision of
exact arithmetic and multiplies the finite eigenvalues by ``a``.  One threshold
``rtol * max(||A||_1, ||E||_1)`` is not invariant under it: with ``A`` large, the singular
values of ``E`` are judged against ``||A||``.  With the default tolerance (``atol`` and
``rtol`` both None) every rank decision on a pencil is therefore made on the
*time-normalized* pencil ``(c A, E)``, ``c = ||E||_1 / ||A||_1`` rounded to a power of two
(:func:`time_normalization`; :func:`time_scale` applies the rule), in which ``A`` and ``E``
have equal norms: a decision on ``E`` is then relative to ``E``, one on ``A`` relative to
``A``, and the decisions are the same in every unit of time.  The factor is exact, so
finite eigenvalues are divided by ``c`` and transformed ``A`` blocks multiplied back by
``1 / c`` without rounding.  Inputs and outputs are brought to the same scale by powers of
two afterwards (``B 2^kb``, ``C 2^kc``), so that ``[sE - A, B]`` and ``[sE - A; C]`` are
decided on data of one scale.  An explicit ``atol`` or ``rtol`` is used exactly as given,
on the data as given.

The tolerance policy (:mod:`descriptor.tolerance`) uses one threshold for a problem,
``tol = max(atol, rtol * max_k ||M_k||_1)``.  When ``E`` is tiny compared with ``A`` (units of
the states or equations far apart, e.g. henries and farads), this threshold can exceed
singular values of ``E`` that are far above the rounding level of ``E`` itself: the pencil
layer then declares them zero and silently loses finite poles (a wrong index, a wrong
transfer function).  Symmetrically, when ``A`` is tiny compared with ``E``, the threshold can
exceed singular values of ``A`` on the null spaces of ``E``, the block whose rank decides
the first step of the infinite structure (regularity and index); elsewhere the small
entries of ``A`` only carry small finite eigenvalues, which QZ computes without any rank
decision, so nothing there depends on the relative scale.

:func:`check_scaling` compares the threshold of the pencil with the threshold that the same
``atol``/``rtol`` give to ``E`` alone (and to ``A`` alone) and warns
(:class:`~descriptor.exceptions.IllConditionedWarning`) when a decision falls in between, so
that it depends on the relative scale of ``A`` and ``E``.  With an absolute tolerance alone
(``atol > 0``, ``rtol`` unset, as in the internal calls of the package, which pass the
threshold of the whole problem) both thresholds coincide and nothing is checked: each
problem is diagnosed once, where the user's tolerance becomes a threshold.
"""

import math
import os
import sys
import warnings

import numpy as np
import scipy.linalg as sla

from ..exceptions import IllConditionedWarning
from ..tolerance import default_rtol, svd, svd_values

__all__ = [
    "log_balance",
    "check_scaling",
    "time_constant",
    "time_normalization",
    "time_scale",
    "normalizes_time",
]

_PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _user_stacklevel():
    """Stack level of the first frame outside the :mod:`descriptor` package."""
    frame = sys._getframe(1)
    level = 1
    while frame is not None and os.path.abspath(frame.f_code.co_filename).startswith(
        _PACKAGE_DIR + os.sep
    ):
        frame = frame.f_back
        level += 1
    return level


def time_constant(A, E):
    """``tau = ||E||_1 / ||A||_1`` (1 when either is zero or not finite): the time unit of
    the pencil, in which ``(tau A, E)`` have equal norms.

    ``A -> a A`` (a change of the unit of time) gives ``tau / a`` exactly (up to the rounding
    of one division), so a quantity expressed in the unit ``tau`` does not depend on the
    unit of time.  :func:`time_normalization` is this factor rounded to a power of two,
    for the rank decisions (an exact scaling of the data); values that are not rank
    decisions on transformed data (the improper Hankel singular values) use it unrounded.
    """
    a = float(np.linalg.norm(A, 1)) if np.size(A) else 0.0
    e = float(np.linalg.norm(E, 1)) if np.size(E) else 0.0
    if not (a > 0 and e > 0 and np.isfinite(a) and np.isfinite(e)):
        return 1.0
    return e / a


def time_normalization(A, E):
    """``c = ||E||_1 / ||A||_1`` rounded to a power of two (1 when either is zero): the factor
    of the time unit in which ``(c A, E)`` have equal norms (up to a factor sqrt(2)).

    ``s E - A`` and ``s' E - c A`` with ``s' = c s`` have the same Kronecker structure and
    finite eigenvalues in the ratio ``c``.  A power of two makes the scaling exact.
    """
    tau = time_constant(A, E)
    if tau == 1.0:
        return 1.0
    return float(2.0 ** round(math.log2(tau)))


def normalizes_time(atol, rtol):
    """True when the rank decisions are made on the time-normalized pencil: with the
    default tolerance only (``atol`` and ``rtol`` both None); an explicit tolerance is
    used exactly as given, on the data as given."""
    return atol is None and rtol is None


def time_scale(A, E, atol=None, rtol=None):
    """The factor ``c`` by which the rank decisions of the tolerance ``(atol, rtol)``
    multiply ``A``: :func:`time_normalization` with the default tolerance, 1 otherwise
    (:func:`normalizes_time`)."""
    return time_normalization(A, E) if normalizes_time(atol, rtol) else 1.0


def own_thresholds(A, E, atol, rtol, n=None):
    """The thresholds ``(tol_A, tol_E)`` that ``atol``/``rtol`` give to ``A`` and ``E`` alone.

    ``n`` is the largest dimension of the data of the problem (default that of ``A``), so
    that the default ``rtol`` is the one of the problem's threshold.
    """
    atol = 0.0 if atol is None else float(atol)
    n = max(A.shape + E.shape) if n is None else int(n)
    if rtol is None:
        rtol = 0.0 if atol > 0 else default_rtol(n)
    rtol = float(rtol)

    def one(M):
        return max(atol, rtol * (np.linalg.norm(M, 1) if M.size else 0.0))

    return one(A), one(E)


def check_scaling(
    A, E, tol, *, atol=None, rtol=None, n=None, svd_E=None, rank_E=None, null_values=None,
    what=None,
):  # fmt: skip
    """Warn when the threshold ``tol`` of ``(A, E)`` makes a scale-dependent decision.

    Parameters
    ----------
    A, E : (m, n) ndarray
        The validated pencil.
    tol : float
        The threshold of the problem (``rank_tolerance(A, E, ..., atol=atol, rtol=rtol)``).
    atol, rtol : float or None
        The user's tolerances, from which ``tol`` was computed.
    n : int, optional
        Largest dimension of the data of the problem (default that of ``A`` and ``E``).
    svd_E : ndarray or tuple, optional
        The singular values of ``E``, or its SVD ``(U, s, Vt)``, when the caller has them.
    rank_E : tuple, optional
        ``(r, dropped)``: the rank of ``E`` at ``tol`` and its largest dropped singular value
        or an upper bound of it, when the caller has decided it (a decision certified by
        the QR factor of ``E``, :mod:`descriptor.pencil._rank_e`); no SVD of ``E`` is then
        computed unless ``dropped`` exceeds the threshold of ``E`` alone.
    null_values : ndarray, optional
        The singular values of ``A`` on the null spaces of ``E`` (``U2^T A V2`` below), when
        the caller has them: the staircase has them from its standard form, whose trailing
        rows and leading columns span the numerical null spaces of ``E`` (their singular
        values are those of any orthonormal bases of the same spaces); no SVD of ``E`` with
        vectors is then computed.
    what : str, optional
        Name of the calling function, put at the head of the message.

    Returns
    -------
    bool
        True when a warning was issued.

    Notes
    -----
    ``E``: a singular value ``sigma_i(E)`` with ``tol_E < sigma_i(E) <= tol`` (``tol_E`` the
    threshold of ``E`` alone) is rounding noise for the pencil but not for ``E``.  ``A``:
    with ``U2``, ``V2`` the left and right singular vectors of ``E`` for its singular values
    ``<= tol``, a singular value of ``U2^T A V2`` in ``(tol_A, tol]``.  The first costs
    one SVD of ``E`` (values only, and none when the caller passes them); the second is
    computed only when ``A`` is the smaller matrix and ``E`` is numerically singular.
    """
    if A.size == 0 and E.size == 0:
        return False
    tol_A, tol_E = own_thresholds(A, E, atol, rtol, n)
    messages = []
    certified = rank_E is not None and (tol_E >= tol or rank_E[1] <= tol_E)
    if svd_E is None and E.size and (tol_E < tol or tol_A < tol) and not certified:
        svd_E = svd_values(E)  # once, for both checks
    if tol_E < tol and E.size and svd_E is not None:
        s = np.asarray(svd_E[1] if isinstance(svd_E, tuple) else svd_E)
        lost = s[(s > tol_E) & (s <= tol)]
        if lost.size:
            messages.append(
                f"the rank threshold {tol:.3g} of the pencil treats as zero {lost.size} "
                f"singular value(s) of E (the largest {lost.max():.3g}) that are significant "
                f"for E alone (||E||_1 = {np.linalg.norm(E, 1):.3g}, threshold {tol_E:.3g}): E "
                f"is tiny compared with A (||A||_1 = {np.linalg.norm(A, 1):.3g}), and finite "
                "poles may be lost (a too high index, a wrong transfer function)"
            )
    if tol_A < tol and A.size and min(A.shape) > 0:
        if isinstance(svd_E, tuple):
            U, s, Vt = svd_E
        else:
            # the rank first (from the values, when given): the vectors only when needed
            s = np.zeros(0) if svd_E is None else np.asarray(svd_E)
            U = Vt = None
        if svd_E is None and rank_E is not None:
            r = int(rank_E[0])
        else:
            r = int(np.count_nonzero(s > tol))
        if r < min(A.shape) and null_values is not None:
            sa = np.asarray(null_values, dtype=float)
            lost = sa[(sa > tol_A) & (sa <= tol)]
            if lost.size:
                messages.append(_lost_in_A(lost, A, E, tol, tol_A))
        elif r < min(A.shape):
            if U is None:
                U, s, Vt = (
                    svd(E) if E.size else (np.eye(E.shape[0]), np.zeros(0), np.eye(E.shape[1]))
                )
            A22 = U[:, r:].T @ A @ Vt[r:].T
            sa = svd_values(A22)
            lost = sa[(sa > tol_A) & (sa <= tol)]
            if lost.size:
                messages.append(_lost_in_A(lost, A, E, tol, tol_A))
    if not messages:
        return False
    head = f"{what}: badly scaled data: " if what else "badly scaled data: "
    warnings.warn(
        head + "; ".join(messages) + ". Balance first (descriptor.balance(sys) for a system, "
        "descriptor.balance_pencil(A, E, B, C) for the matrices, balance=True of "
        "pencil_structure and weierstrass), or rescale the units of the states and equations",
        IllConditionedWarning,
        stacklevel=_user_stacklevel(),
    )
    return True


def _lost_in_A(lost, A, E, tol, tol_A):
    return (
        f"the rank threshold {tol:.3g} of the pencil treats as zero {lost.size} "
        f"singular value(s) of A on the null spaces of E (the largest "
        f"{lost.max():.3g}) that are significant for A alone (||A||_1 = "
        f"{np.linalg.norm(A, 1):.3g}, threshold {tol_A:.3g}): A is tiny compared "
        f"with E (||E||_1 = {np.linalg.norm(E, 1):.3g}), and the pencil may be "
        "judged singular or of a too high index"
    )


def log_balance(n_rows, n_cols, terms, n_free=0, fallback=None, noise=0.0):
    """Ward's balancing by least squares on the logarithms of the magnitudes, with free
    factors: the base-2 exponents ``(r, c, f)`` of row, column and free scalings.

    It minimises

    .. math::

        \\sum_{(M, i_0, j_0, k)} \\sum_{m_{ij} \\ne 0}
        (\\log_2|m_{ij}| + r_{i_0 + i} + c_{j_0 + j} + f_k)^2

    over the ``terms`` ``(M, i0, j0, k)``: the nonzero entries of the block ``M`` sitting
    at rows ``i0..`` and columns ``j0..`` (``j0`` None: columns without a scaling of their
    own, the term ``c`` left out), scaled by the free factor ``2^f_k`` (``k`` None: no free
    factor), as the time factor of ``A`` or the input factor of ``B``.  Entries at
    most ``noise`` times the largest of their block are left out (rounding noise that the
    balancing would magnify; 0 keeps every nonzero).  The minimum-norm solution of the
    normal equations is returned: a change of units (row and column scalings, a scalar
    factor of a block that a free factor carries) adds to every logarithm a term the
    unknowns absorb exactly, and the null space of the normal equations (a uniform
    scaling of the rows against the columns, disconnected blocks) leaves every scaled
    entry unchanged.  A free factor whose value matters beyond the scaled data (the time
    factor, by which the eigenvalues scale) is given a ``fallback[k]``: when a null vector
    moves it, the data do not determine it, and it is set to that value and the others
    solved with it fixed (``fallback[k]`` None, or no ``fallback``: the minimum-norm value).

    References
    ----------
    R. C. Ward, "Balancing the generalized eigenvalue problem", SIAM J. Sci. Stat.
    Comput. 2 (1981) 141-152.
    """
    size = n_rows + n_cols + n_free
    N = np.zeros((size, size))
    rhs = np.zeros(size)
    for M, i0, j0, k in terms:
        a = np.abs(np.asarray(M, dtype=float))
        if a.size == 0:
            continue
        big = float(a.max())
        nz = a > noise * big if big > 0 else np.zeros(a.shape, dtype=bool)
        z = nz.astype(float)
        logs = np.zeros(a.shape)
        logs[nz] = np.log2(a[nz])
        rows = slice(i0, i0 + a.shape[0])
        zr, zc = z.sum(axis=1), z.sum(axis=0)
        N[rows, rows] += np.diag(zr)
        rhs[rows] -= logs.sum(axis=1)
        if j0 is not None:
            cols = slice(n_rows + j0, n_rows + j0 + a.shape[1])
            N[cols, cols] += np.diag(zc)
            N[rows, cols] += z
            N[cols, rows] += z.T
            rhs[cols] -= logs.sum(axis=0)
        if k is not None:
            f = n_rows + n_cols + k
            N[rows, f] += zr
            N[f, rows] += zr
            if j0 is not None:
                N[cols, f] += zc
                N[f, cols] += zc
            N[f, f] += z.sum()
            rhs[f] -= logs.sum()
    free = n_rows + n_cols + np.arange(n_free)
    w, V = np.linalg.eigh(N)
    null = V[:, w <= 1e-10 * max(float(w[-1]) if w.size else 0.0, 1.0)]
    fallback = (None,) * n_free if fallback is None else tuple(fallback)
    fixed = [
        f
        for f, value in zip(free, fallback, strict=True)
        if value is not None and null.size and np.any(np.abs(null[f]) > 1e-6)
    ]
    x = np.zeros(size)
    for f in fixed:
        x[f] = float(fallback[f - n_rows - n_cols])
    keep = np.setdiff1d(np.arange(size), fixed)
    x[keep] = sla.lstsq(
        N[np.ix_(keep, keep)], rhs[keep] - N[np.ix_(keep, fixed)] @ x[fixed],
        lapack_driver="gelsd", check_finite=False,
    )[0]  # fmt: skip
    if not np.all(np.isfinite(x)):  # pragma: no cover - the normal equations are finite
        x = np.zeros(size)
    return x[:n_rows], x[n_rows : n_rows + n_cols], x[n_rows + n_cols :]
