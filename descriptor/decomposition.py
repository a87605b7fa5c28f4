"""Additive decompositions ``G = G1 + G2`` of descriptor systems.

:func:`additive_decomposition` splits the transfer matrix exactly into a part with the
finite poles and the polynomial part (``"finite-infinite"``), or into a part with the
stable finite poles and the rest (``"stable-unstable"``), by orthogonal block
triangularization and one generalized Sylvester equation (block diagonalization).
"""

from dataclasses import dataclass

import numpy as np

from ._coerce import as_descriptor
from .exceptions import ArgumentError, IllPosedError, SingularPencilError
from .pencil import finite_infinite_split
from .pencil._scaling import time_scale
from .pencil.decouple import decouple_finite_infinite
from .pencil.realization import transfer_values
from .system import DescriptorStateSpace
from .tolerance import EPS, rank_tolerance

__all__ = ["AdditiveDecomposition", "additive_decomposition"]

_KINDS = ("finite-infinite", "stable-unstable")

#: Safety factor of the verification ``G1 + G2 = G`` over its first-order bound.
CHECK_FACTOR = 1e3


@dataclass(frozen=True)
class AdditiveDecomposition:
    """How ``G = G1 + G2`` was separated, and how well (see :func:`additive_decomposition`).

    Attributes
    ----------
    kind : str
        ``"finite-infinite"`` or ``"stable-unstable"``.
    orders : tuple of int
        Orders of ``G1`` and ``G2``.
    separation : float
        LAPACK's estimate of ``Dif`` between the two diagonal pencils (scaled by the norm
        of the data): small values mean eigenvalues of the two parts close to each other
        and an ill-conditioned separation.
    transformation_norm : float
        ``max(||L||_2, ||R||_2)`` of the Sylvester solution; the block-diagonalizing
        transformations have condition numbers of about ``(1 + ||L||)^2`` and
        ``(1 + ||R||)^2``.
    sylvester_residual : float
        Relative backward error of the Sylvester solution.
    threshold : float
        The rank threshold of the finite-infinite split.
    mismatch : float
        Largest ``||G1 + G2 - G||`` at the check points relative to its bound.
    """

    kind: str
    orders: tuple
    separation: float
    transformation_norm: float
    sylvester_residual: float
    threshold: float
    mismatch: float


def _select(kind, alpha, discrete):
    if discrete:
        return lambda lam: np.abs(lam) < alpha
    return lambda lam: np.real(lam) < alpha


def additive_decomposition(
    sys, kind="finite-infinite", alpha=None, *, atol=None, rtol=None, report=False
):
    """Exact additive decomposition ``G = G1 + G2`` of a descriptor system.

    Parameters
    ----------
    sys : DescriptorStateSpace
        The system (a ``control.StateSpace`` or ``TransferFunction`` is converted).
    kind : {"finite-infinite", "stable-unstable"}, optional
        ``"finite-infinite"`` (default): ``G1`` strictly proper with all the finite poles,
        ``G2`` the polynomial part (no finite pole, ``D`` included).
        ``"stable-unstable"``: ``G1`` with the finite poles ``lambda`` with
        ``Re lambda < alpha`` (continuous time) or ``|lambda| < alpha`` (discrete time),
        and ``D``; ``G2`` the other finite poles and the infinite ones.
    alpha : float, optional
        Stability boundary for ``"stable-unstable"`` (default 0 in continuous time, 1 in
        discrete time).
    atol, rtol : float, optional
        Rank tolerances of the finite-infinite split (:mod:`descriptor.tolerance`).
    report : bool, optional
        Also return the :class:`AdditiveDecomposition` (default False).

    Returns
    -------
    G1, G2 : DescriptorStateSpace
        With ``G1 + G2 = G`` (same timebase and signal names).
    report : AdditiveDecomposition
        Only with ``report=True``.

    Raises
    ------
    ArgumentError
        Unknown ``kind`` or a bad ``alpha``.
    SingularPencilError
        The pencil is singular at the rank threshold.
    IllPosedError
        The two parts are not separated (``Dif`` at most the threshold: a finite
        eigenvalue of enormous modulus, or an eigenvalue on ``alpha``), or the check
        ``G1 + G2 = G`` failed.

    Notes
    -----
    The orthogonal finite-infinite split :func:`descriptor.pencil.finite_infinite_split`
    gives ``Q^T (sE - A) Z = [[sEf - Af, *], [0, sEi - Ai]]``; the finite part is reduced
    by the QZ algorithm, for ``"stable-unstable"`` reordered (LAPACK ``tgsen`` through
    ``scipy.linalg.ordqz``) with the selected eigenvalues first.  The block triangular
    pencil is then block diagonalized by the generalized Sylvester equation of
    :func:`descriptor.pencil.decouple.decouple_finite_infinite` (LAPACK ``tgsyl``,
    Kågström and Westin 1989), whose separation estimate ``Dif`` is reported.  ``G1`` and
    ``G2`` are the two diagonal blocks with ``B`` and ``C`` transformed accordingly; the
    result is verified at three points (``G1 + G2 - G`` against the first-order effect of
    the threshold and of rounding) before it is returned.

    References
    ----------
    B. Kågström and L. Westin, IEEE Trans. Automat. Control 34 (1989) 745-751.
    A. Varga, *Descriptor System Techniques and Software Tools*, 2017 (DescriptorSystems.jl
    ``gsdec``); P. Van Dooren, Linear Algebra Appl. 27 (1979) 103-140 (the split).

    Examples
    --------
    >>> import control as ct
    >>> import descriptor as ds
    >>> s = ct.tf('s')
    >>> G = ds.dss(1 / (s + 1) + 1 / (s - 2) + s)
    >>> G1, G2 = ds.additive_decomposition(G)                  # proper + polynomial
    >>> G1.poles().size, G2.poles().size, G2.is_proper()
    (2, 0, False)
    >>> Gs, Gu = ds.additive_decomposition(G, "stable-unstable")
    >>> Gs.poles().real.round(12).tolist(), Gu.poles().real.round(12).tolist()
    ([-1.0], [2.0])
    >>> bool(abs(Gs(1j) + Gu(1j) - G(1j)) < 1e-12)
    True
    """
    if kind not in _KINDS:
        raise ArgumentError(f"kind must be one of {_KINDS}, got {kind!r}")
    sys = as_descriptor(sys, "additive_decomposition")
    discrete = bool(sys.isdtime(strict=True))
    if alpha is None:
        alpha = 1.0 if discrete else 0.0
    try:
        alpha = float(alpha)
    except (TypeError, ValueError):
        raise ArgumentError(f"alpha must be a real number, got {alpha!r}") from None
    if not np.isfinite(alpha) or (discrete and alpha <= 0):
        raise ArgumentError(
            f"alpha must be finite{' and > 0 (a radius)' if discrete else ''}, got {alpha!r}"
        )
    A, B, C, D, E = (np.array(M, dtype=float) for M in sys._data())
    n = A.shape[0]
    # the rule of the pencil layer: with the default tolerance every decision (the split,
    # the separation test, the check) is made on the time-normalized pencil (c A, E)
    c = time_scale(A, E, atol, rtol)
    tol = rank_tolerance(c * A, E, atol=atol, rtol=rtol)
    if n == 0:
        Z0 = np.zeros((0, 0))
        D1, D2 = (0 * D, D) if kind == "finite-infinite" else (D, 0 * D)
        G1 = _new(sys, Z0, B, C, D1, Z0)
        G2 = _new(sys, Z0, B, C, D2, Z0)
        rep = AdditiveDecomposition(kind, (0, 0), float("inf"), 0.0, 0.0, float(tol), 0.0)
        return (G1, G2, rep) if report else (G1, G2)
    try:
        sp = finite_infinite_split(A, E, atol=atol, rtol=rtol, order="finite_first")
    except SingularPencilError as exc:
        raise SingularPencilError(
            f"additive_decomposition: the pencil sE - A is singular at the rank threshold "
            f"{tol:.3g} (normal rank {exc.normal_rank} < {n})",
            normal_rank=exc.normal_rank,
            size=n,
        ) from None
    select = None if kind == "finite-infinite" else _select(kind, alpha, discrete)
    d = decouple_finite_infinite(A, E, B, C, split=sp, select=select, check=False)
    # d.dif is measured on (c A, E) (decouple_finite_infinite follows sp.time_scale)
    k, dif, L, R = d.n1, d.dif, d.L, d.R
    scale = max(np.linalg.norm(c * A, 1), np.linalg.norm(E, 1))
    separation = dif / scale if scale > 0 else float(dif)
    if 0 < k < n and not dif > tol:
        raise IllPosedError(
            f"additive_decomposition({kind!r}): the two parts are not separated at the rank "
            f"threshold {tol:.3g}: LAPACK tgsyl estimates their separation Dif = {dif:.3g} "
            "(eigenvalues of the two parts too close to each other"
            + (
                ", or a finite eigenvalue of enormous modulus"
                if kind == "finite-infinite"
                else f", or on the boundary alpha = {alpha:g}"
            )
            + "), so a perturbation below the threshold changes the decomposition"
        )
    D1, D2 = (np.zeros_like(D), D) if kind == "finite-infinite" else (D, np.zeros_like(D))
    G1 = _new(sys, d.A1, d.B1, d.C1, D1, d.E1)
    G2 = _new(sys, d.A2, d.B2, d.C2, D2, d.E2)
    mismatch = _verify(A, E, B, C, D, G1, G2, tol, L, R, c)
    tnorm = max(np.linalg.norm(L, 2) if L.size else 0.0, np.linalg.norm(R, 2) if R.size else 0.0)
    rep = AdditiveDecomposition(
        kind, (k, n - k), float(separation), float(tnorm), d.residual, float(tol), mismatch
    )
    return (G1, G2, rep) if report else (G1, G2)


def _new(sys, A, B, C, D, E):
    return DescriptorStateSpace._from_arrays(
        A,
        B,
        C,
        D,
        E,
        sys.dt,
        check_regular=False,
        names={"inputs": sys.input_labels, "outputs": sys.output_labels},
    )


def _verify(A, E, B, C, D, G1, G2, tol, L, R, c=1.0):
    """``G1 + G2 = G`` at two points, against the first-order effect of ``tol``.

    Evaluated on the time-normalized data (``c A`` and the parts' ``c A_k``, ``c`` the
    power of two of the decisions, exact), where ``tol`` is the threshold, at points of
    modulus about 1: ``G(s) = G_c(c s)`` with ``G_c`` the system of ``(c A, E, B, C)``
    scaled by ``c`` (``C (sE - A)^{-1} B = c C (c s E - c A)^{-1} B``), so the ratio does
    not depend on the unit of time.
    """
    A = c * A
    nA = max(np.linalg.norm(A, 1), np.linalg.norm(E, 1), EPS)
    nE = np.linalg.norm(E, 1)
    unit = np.linalg.norm(A, 1) / nE if nE > 0 and np.linalg.norm(A, 1) > 0 else 1.0
    pts = unit * np.array([0.83 * np.exp(0.31j * np.pi), 1.7j + 0.2])
    g, xn, yn = transfer_values(A, E, B, C, D, pts)
    g1, x1, y1 = transfer_values(
        *(np.asarray(M) for M in (c * np.asarray(G1.A), G1.E, G1.B, G1.C, G1.D)), pts
    )
    g2, x2, y2 = transfer_values(
        *(np.asarray(M) for M in (c * np.asarray(G2.A), G2.E, G2.B, G2.C, G2.D)), pts
    )
    growth = (1.0 + (np.linalg.norm(L) if L.size else 0.0)) * (
        1.0 + (np.linalg.norm(R) if R.size else 0.0)
    )
    n = A.shape[0]
    scaleBC = max(np.linalg.norm(B, 1), np.linalg.norm(C, 1), EPS)
    delta = n * EPS * (nA + scaleBC) * growth + tol
    kappa = (x1 * y1 + x2 * y2 + xn * yn) * (np.abs(pts) + 1.0) + x1 + y1 + x2 + y2 + xn + yn
    bound = delta * kappa + n * EPS * np.linalg.norm(g, axis=(1, 2))
    err = np.linalg.norm(g1 + g2 - g, axis=(1, 2))
    ratio = float(np.max(err / np.maximum(bound, np.finfo(float).tiny)))
    if not ratio <= CHECK_FACTOR:
        raise IllPosedError(
            f"additive_decomposition: G1 + G2 differs from G by {float(np.max(err)):.3g} at a "
            f"check point, {ratio:.3g} times its first-order bound: the separation is too "
            "ill-conditioned for these data"
        )
    return ratio
