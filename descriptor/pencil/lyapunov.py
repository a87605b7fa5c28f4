"""Generalized and projected Lyapunov equations of a pencil ``sE - A`` (matrices in and out).

========================================  ===============================================
function                                  solves
========================================  ===============================================
:func:`generalized_lyapunov`              ``A X E^T + E X A^T + Q = 0`` (continuous) or
                                          ``A X A^T - E X E^T + Q = 0`` (discrete), ``E``
                                          nonsingular (SLICOT SG03AD)
:func:`lyapunov_cholesky`                 the same with ``Q = B B^T`` for a stable pencil,
                                          returning a factor ``U`` with ``X = U U^T``
                                          (Hammarling's method, SLICOT SG03BD)
:func:`projected_lyapunov`                Stykel's projected equation
                                          ``A X E^T + E X A^T = -Pl Q Pl^T``,
                                          ``X = Pr X Pr^T`` for singular ``E``
========================================  ===============================================

Every solution is checked by its residual before it is returned (SLICOT included: trust no
routine unverified); a residual larger than a modest multiple of the rounding level of the
equation gives an :class:`~descriptor.exceptions.IllConditionedWarning`, one larger than
half of ``||Q||`` (no correct digit) an :class:`~descriptor.exceptions.IllPosedError`.

Singular equations
------------------
In a (complex) generalized Schur form ``A = Q S Z^H``, ``E = Q T Z^H`` with diagonals
``alpha``, ``beta`` (``lambda_i = alpha_i / beta_i``), the operator ``X -> A X E^T + E X A^T``
is triangular with the eigenvalues ``alpha_i conj(beta_j) + beta_i conj(alpha_j)``
(``lambda_i + conj(lambda_j)``, times ``beta_i beta_j``), and ``X -> A X A^T - E X E^T``
with ``alpha_i conj(alpha_j) - beta_i conj(beta_j)`` (``lambda_i conj(lambda_j) - 1``).
:func:`lyapunov_gap` computes the smallest modulus of these eigenvalues for the normalized
pencil: ``A / ||A||_F`` and ``E / ||E||_F`` in continuous time (the operator is linear in
each, so the units of ``A`` and ``E`` do not change the verdict), both divided by
``max(||A||_F, ||E||_F)`` in discrete time (``lambda`` is dimensionless there).  The
normalized operator has a norm of at most 2; :func:`generalized_lyapunov` raises
:class:`~descriptor.exceptions.IllPosedError` when the gap is at most
``default_rtol(n) = 100 n eps``, the relative rank tolerance of the package (SLICOT SG03AD
itself reports only exactly singular cases and otherwise returns huge entries).

References
----------
T. Penzl, "Numerical solution of generalized Lyapunov equations", Adv. Comput. Math. 8
(1998) 33-48.
S. J. Hammarling, "Numerical solution of the stable, non-negative definite Lyapunov
equation", IMA J. Numer. Anal. 2 (1982) 303-323.
T. Stykel, "Numerical solution and perturbation theory for generalized Lyapunov equations",
Linear Algebra Appl. 349 (2002) 155-185.
"""

import warnings

import numpy as np
import scipy.linalg as sla

from ..exceptions import ArgumentError, IllConditionedWarning, IllPosedError, SlycotError
from ..tolerance import EPS, default_rtol
from . import _slicot
from .decouple import decouple_finite_infinite

__all__ = [
    "generalized_lyapunov",
    "lyapunov_cholesky",
    "projected_lyapunov",
    "lyapunov_residual",
    "lyapunov_gap",
]

#: A solution whose relative residual exceeds ``RESIDUAL_FACTOR * n * eps`` is reported.
RESIDUAL_FACTOR = 1e3


def _SG03BD_LDWORK(n):
    # slycot 0.7.1 computes a default workspace that SLICOT rejects; give a generous one
    return max(64, 16 * n + 16)


def lyapunov_residual(A, E, X, Q, *, discrete=False):
    """Relative residual of ``A X E^T + E X A^T + Q`` (or ``A X A^T - E X E^T + Q``).

    Divided by ``2 ||A|| ||E|| ||X|| + ||Q||`` (Frobenius norms; ``||A||^2`` and ``||E||^2``
    in discrete time), the size of the rounding errors of the terms.
    """
    if discrete:
        res = A @ X @ A.T - E @ X @ E.T + Q
        scale = (np.linalg.norm(A) ** 2 + np.linalg.norm(E) ** 2) * np.linalg.norm(X)
    else:
        res = A @ X @ E.T + E @ X @ A.T + Q
        scale = 2 * np.linalg.norm(A) * np.linalg.norm(E) * np.linalg.norm(X)
    scale += np.linalg.norm(Q)
    return float(np.linalg.norm(res) / scale) if scale > 0 else 0.0


#: A solution whose residual exceeds ``NO_DIGIT_FRACTION * ||Q||_F`` has no correct digit.
NO_DIGIT_FRACTION = 0.5


def _operator_eigenvalues(alpha, beta, norm_a, norm_e, discrete):
    """The ``n x n`` eigenvalues ``mu_ij`` of the normalized operator (None when the
    normalization is undefined: the operator vanishes)."""
    alpha = np.asarray(alpha, dtype=complex).ravel()
    beta = np.asarray(beta, dtype=complex).ravel()
    if discrete:
        s = max(norm_a, norm_e)
        if s == 0:
            return None
        a, b = alpha / s, beta / s
        return np.outer(a, a.conj()) - np.outer(b, b.conj())
    if norm_a == 0 or norm_e == 0:
        return None
    a, b = alpha / norm_a, beta / norm_e
    return np.outer(a, b.conj()) + np.outer(b, a.conj())


def lyapunov_gap(alpha, beta, norm_a, norm_e, *, discrete=False):
    """Smallest modulus of an eigenvalue of the normalized Lyapunov operator.

    Parameters
    ----------
    alpha : (n,) array_like
        Complex ``alpha`` of the generalized Schur form of ``(A, E)`` (LAPACK ``dgges``:
        ``alphar + 1j * alphai``, the diagonal of the complex Schur form).
    beta : (n,) array_like
        The ``beta`` of the same form (real, ``>= 0``).
    norm_a, norm_e : float
        ``||A||_F`` and ``||E||_F``.
    discrete : bool, optional

    Returns
    -------
    float
        ``min |a_i conj(b_j) + b_i conj(a_j)|`` with ``a = alpha / ||A||``,
        ``b = beta / ||E||`` (continuous time), or ``min |a_i conj(a_j) - b_i conj(b_j)|``
        with ``a, b = alpha, beta / max(||A||, ||E||)`` (discrete time): 0 for a singular
        equation, at most 2 (the bound on the normalized operator); ``2.0`` for ``n = 0``,
        ``0.0`` when ``A`` or ``E`` (continuous) or both (discrete) vanish.

    Examples
    --------
    >>> lyapunov_gap([0.0, -1.0], [1.0, 1.0], 1.0, 2 ** 0.5)   # 0 + 0 = 0: singular
    0.0
    >>> round(lyapunov_gap([-1.0], [1.0], 1.0, 1.0), 12)        # -1 - 1 = -2
    2.0
    """
    if np.size(alpha) == 0:
        return 2.0
    mu = _operator_eigenvalues(alpha, beta, norm_a, norm_e, discrete)
    return 0.0 if mu is None else float(np.abs(mu).min())


def _check_gap(alpha, beta, A, E, discrete, what):
    """:class:`IllPosedError` when the Lyapunov operator is singular to the rank tolerance."""
    n = A.shape[0]
    norm_a, norm_e = float(np.linalg.norm(A)), float(np.linalg.norm(E))
    gap = lyapunov_gap(alpha, beta, norm_a, norm_e, discrete=discrete)
    tol = default_rtol(n)
    if gap > tol:
        return gap
    mu = _operator_eigenvalues(alpha, beta, norm_a, norm_e, discrete)
    if mu is None:
        raise IllPosedError(f"{what}: the Lyapunov operator vanishes (A or E is zero)")
    i, j = np.unravel_index(np.argmin(np.abs(mu)), mu.shape)
    alpha = np.asarray(alpha, dtype=complex).ravel()
    beta = np.asarray(beta, dtype=float).ravel()
    lam = [alpha[k] / beta[k] if beta[k] else complex(np.inf) for k in (i, j)]
    cond = "lambda_i conj(lambda_j) = 1" if discrete else "lambda_i + conj(lambda_j) = 0"
    raise IllPosedError(
        f"{what}: the Lyapunov equation is singular ({cond} for the eigenvalues "
        f"{_fmt(lam[0])} and {_fmt(lam[1])} of the pencil: the normalized operator has the "
        f"eigenvalue {abs(mu[i, j]):.3g} <= {tol:.3g} = 100 n eps); it has no solution or "
        "infinitely many"
    )


def _fmt(z):
    z = complex(z)
    return f"{z.real:.6g}{z.imag:+.6g}j" if z.imag else f"{z.real:.6g}"


def _check(A, E, X, Q, discrete, what):
    n = A.shape[0]
    with np.errstate(over="ignore", invalid="ignore"):  # huge X: an infinite scale
        r = lyapunov_residual(A, E, X, Q, discrete=discrete)
        res = (A @ X @ A.T - E @ X @ E.T) if discrete else (A @ X @ E.T + E @ X @ A.T)
        res_norm, q_norm = float(np.linalg.norm(res + Q)), float(np.linalg.norm(Q))
    if not np.isfinite(r):
        raise IllPosedError(f"{what}: the Lyapunov equation has no finite solution")
    if res_norm > NO_DIGIT_FRACTION * q_norm:
        raise IllPosedError(
            f"{what}: the computed solution leaves a residual {res_norm:.3g} for "
            f"||Q||_F = {q_norm:.3g}: the Lyapunov equation is (numerically) singular"
        )
    if r > RESIDUAL_FACTOR * max(n, 1) * EPS:
        warnings.warn(
            f"{what}: the relative residual of the Lyapunov equation is {r:.3g} "
            f"(> {RESIDUAL_FACTOR:g} n eps): the equation is ill-conditioned (eigenvalues "
            "of the pencil close to the stability boundary or to each other's mirror image)",
            IllConditionedWarning,
            stacklevel=3,
        )
    return r


def _square(A, E, name="A"):
    A = np.asarray(A, dtype=float)
    n = A.shape[0]
    if A.ndim != 2 or A.shape != (n, n):
        raise ArgumentError(f"{name} must be a square matrix, got shape {A.shape}")
    E = np.eye(n) if E is None else np.asarray(E, dtype=float)
    if E.shape != (n, n):
        raise ArgumentError(f"E must have the shape {(n, n)} of A, got {E.shape}")
    if not (np.isfinite(A).all() and np.isfinite(E).all()):
        raise ArgumentError("A and E must be finite")
    return A, E


def generalized_lyapunov(A, Q, E=None, *, discrete=False):
    """Solve ``A X E^T + E X A^T + Q = 0`` (or ``A X A^T - E X E^T + Q = 0``), ``E`` nonsingular.

    Parameters
    ----------
    A : (n, n) array_like
    Q : (n, n) array_like
        Symmetric.
    E : (n, n) array_like, optional
        Nonsingular (default the identity).
    discrete : bool, optional
        The discrete-time (Stein) equation.

    Returns
    -------
    X : (n, n) ndarray
        The symmetric solution.

    Raises
    ------
    IllPosedError
        The equation is singular or nearly so (eigenvalues ``lambda_i + lambda_j = 0``,
        resp. ``lambda_i lambda_j = 1``, to the relative tolerance ``100 n eps`` of
        :func:`lyapunov_gap`), ``E`` is singular, or the residual of the solution exceeds
        half of ``||Q||_F``.
    ArgumentError
        Bad shapes, a non-symmetric ``Q`` or non-finite entries.

    Notes
    -----
    SLICOT SG03AD (Bartels-Stewart method on the real generalized Schur form, Penzl 1998),
    through ``slycot.sg03ad``; the eigenvalues of its Schur form decide singularity
    (:func:`lyapunov_gap`, see the module documentation) and its residual is checked.

    Examples
    --------
    >>> import numpy as np
    >>> X = generalized_lyapunov([[-1.0]], [[2.0]], [[2.0]])   # -4 X + 2 = 0
    >>> float(X[0, 0])
    0.5
    """
    A, E = _square(A, E)
    n = A.shape[0]
    Q = np.asarray(Q, dtype=float)
    if Q.shape != (n, n):
        raise ArgumentError(f"Q must have the shape {(n, n)} of A, got {Q.shape}")
    if not np.allclose(Q, Q.T, rtol=1e-12, atol=1e-14 * np.abs(Q).max(initial=0.0)):
        raise ArgumentError("Q must be symmetric")
    if n == 0:
        return np.zeros((0, 0))
    Qs = (Q + Q.T) / 2
    try:
        out = _slicot.sg03ad(
            "D" if discrete else "C", "X", "N", "T", "U", n,
            A.copy(), E.copy(), np.zeros((n, n)), np.zeros((n, n)), -Qs,
            max(1, 2 * n * n, 8 * n + 16),
        )  # fmt: skip
    except _slicot.SlicotFailure as exc:
        raise IllPosedError(
            f"generalized_lyapunov: the equation is singular or E is singular (SLICOT SG03AD: "
            f"{exc})"
        ) from None
    X, scale = out[4], out[5]
    _check_gap(out[8] + 1j * out[9], out[10], A, E, discrete, "generalized_lyapunov")
    X = X / scale
    X = (X + X.T) / 2
    _check(A, E, X, Qs, discrete, "generalized_lyapunov")
    return X


def lyapunov_cholesky(A, E, B, *, discrete=False, trans=False, fact=None):
    """Factor ``U`` of the solution ``X = U U^T`` of a stable generalized Lyapunov equation.

    ``trans=False``: ``A X E^T + E X A^T + B B^T = 0`` (controllability type, ``B`` is
    ``n x m``); ``trans=True``: ``A^T X E + E^T X A + B^T B = 0`` (observability type,
    ``B`` is ``p x n``).  Discrete time: ``A X A^T - E X E^T + B B^T = 0`` and its transpose.

    Parameters
    ----------
    A, E : (n, n) array_like
        A stable pencil (all eigenvalues in the open left half plane, resp. unit disc).
        ``E=None`` is the identity (SLICOT SB03OD, one real Schur form of ``A``).
    B : array_like
    discrete, trans : bool, optional
    fact : tuple, optional
        ``(S, T, Q, Z)``, the real generalized Schur form ``A = Q S Z^T``, ``E = Q T Z^T``,
        when already computed.

    Returns
    -------
    U : (n, n) ndarray
        ``X = U U^T`` (so ``U`` is a lower triangular factor for ``trans=False`` up to the
        transformation of the Schur form; it is not triangular in general).

    Raises
    ------
    IllPosedError
        The pencil is not stable, or ``E`` is singular.

    Notes
    -----
    Hammarling's method for the generalized equation (Penzl 1998), SLICOT SG03BD, through
    ``slycot.sg03bd``; the residual of ``U U^T`` is checked.

    Examples
    --------
    >>> import numpy as np
    >>> U = lyapunov_cholesky([[-1.0]], [[1.0]], [[2.0]])     # -2 X + 4 = 0
    >>> float((U @ U.T)[0, 0])
    2.0
    """
    identity = E is None
    A, E = _square(A, E)
    n = A.shape[0]
    B = np.atleast_2d(np.asarray(B, dtype=float))
    if n == 0:
        return np.zeros((0, 0))
    # slycot's op(.) convention: trans='N' solves A^T X E + E^T X A = -B^T B (X = U^T U);
    # trans='T' solves A X E^T + E X A^T = -B B^T (X = U U^T)
    if trans:
        if B.shape[1] != n:
            raise ArgumentError(f"B must have {n} columns, got shape {B.shape}")
        m = B.shape[0]
        flag = "N"
        F0 = B  # the equation needs F0^T F0 = B^T B only
    else:
        if B.shape[0] != n:
            raise ArgumentError(f"B must have {n} rows, got shape {B.shape}")
        m = B.shape[1]
        flag = "T"
        F0 = B.T
    # an n x n factor with the same F0^T F0 (slycot's wrappers need an n x n array): the
    # R of a QR factorization when m > n, zero padding otherwise
    Bwork = np.zeros((n, n))
    if m > n:
        Bwork[:] = sla.qr(F0, mode="r", check_finite=False)[0][:n]
    else:
        Bwork[:m] = F0
    if not trans:
        Bwork = Bwork.T.copy()
    if m == 0:
        return np.zeros((n, n))
    if identity and fact is None:
        args = None
    elif fact is None:
        args = (A.copy(), E.copy(), np.zeros((n, n)), np.zeros((n, n)), "N")
    else:
        S, T, Q, Z = fact
        args = (np.array(S), np.array(T), np.array(Q), np.array(Z), "F")
    try:
        if args is None:  # E = I: SLICOT SB03OD (one real Schur form)
            U, scale, _ = _slicot.sb03od(
                n, n, A.copy(), np.zeros((n, n)), Bwork, "D" if discrete else "C", "N",
                flag, _SG03BD_LDWORK(n),
            )  # fmt: skip
        else:
            U, scale, _ = _slicot.sg03bd(
                n, n, args[0], args[1], args[2], args[3], Bwork, "D" if discrete else "C",
                args[4], flag, _SG03BD_LDWORK(n),
            )  # fmt: skip
    except _slicot.SlicotFailure as exc:
        if exc.warning:
            raise IllPosedError(
                f"lyapunov_cholesky: the pencil is not stable or (nearly) singular (SLICOT: {exc})"
            ) from None
        info = exc.info
        if info in (5, 6) or (args is None and info in (2, 3)):
            raise IllPosedError(
                "lyapunov_cholesky: the pencil is not stable, so the Lyapunov equation has "
                "no positive semidefinite solution"
            ) from None
        raise SlycotError(f"lyapunov_cholesky: SLICOT SG03BD failed: {exc}") from None
    U = np.triu(U[:n, :n]) / scale
    # X = U^T U for 'N', X = U U^T for 'T': return the factor F with X = F F^T
    F = U.T if flag == "N" else U
    if trans:
        _check(A.T, E.T, F @ F.T, B.T @ B, discrete, "lyapunov_cholesky")
    else:
        _check(A, E, F @ F.T, B @ B.T, discrete, "lyapunov_cholesky")
    return F


def projected_lyapunov(A, E, Q, *, atol=None, rtol=None, trans=False):
    """Stykel's projected generalized Lyapunov equation of a regular pencil.

    ``trans=False``:

    .. math::

        A X E^T + E X A^T = -P_l Q P_l^T, \\qquad X = P_r X P_r^T,

    ``trans=True``: ``A^T X E + E^T X A = -P_r^T Q P_r``, ``X = P_l^T X P_l``, where
    ``Pl`` and ``Pr`` are the spectral projectors onto the left and right deflating
    subspaces of ``sE - A`` of its finite eigenvalues.  For nonsingular ``E`` it is
    :func:`generalized_lyapunov`.

    Parameters
    ----------
    A, E : (n, n) array_like
        A regular pencil whose finite eigenvalues satisfy ``lambda_i + lambda_j != 0``.
    Q : (n, n) array_like
        Symmetric.
    atol, rtol : float, optional
        Tolerances of the finite/infinite split (:mod:`descriptor.tolerance`).
    trans : bool, optional

    Returns
    -------
    X : (n, n) ndarray

    Notes
    -----
    The orthogonal finite-first split and the generalized Sylvester equation that removes
    its coupling (:func:`~descriptor.pencil.decouple.decouple_finite_infinite`) give bases
    ``T1``, ``W1`` of the finite right and left deflating subspaces with
    ``W1^T (A, E) T1 = (Af, Ef)``; the projectors are ``Pl = E T1 Ef^{-1} W1^T`` and
    ``Pr = T1 Ef^{-1} W1^T E``, and the solution is ``X = T1 Xf T1^T`` with
    ``Af Xf Ef^T + Ef Xf Af^T = -W1^T Q W1``.

    References
    ----------
    T. Stykel, "Numerical solution and perturbation theory for generalized Lyapunov
    equations", Linear Algebra Appl. 349 (2002) 155-185.

    Examples
    --------
    >>> import numpy as np
    >>> A = np.diag([-1.0, 1.0]); E = np.diag([1.0, 0.0])
    >>> projected_lyapunov(A, E, np.eye(2)).round(12).tolist()
    [[0.5, 0.0], [0.0, 0.0]]
    """
    A, E = _square(A, E)
    n = A.shape[0]
    Q = np.asarray(Q, dtype=float)
    if Q.shape != (n, n):
        raise ArgumentError(f"Q must have the shape {(n, n)} of A, got {Q.shape}")
    if trans:
        A, E = A.T, E.T
    d = decouple_finite_infinite(A, E, np.zeros((n, 0)), np.zeros((0, n)), atol=atol, rtol=rtol)
    if d.n1 == 0:
        return np.zeros((n, n))
    Qf = d.W1.T @ Q @ d.W1
    Xf = generalized_lyapunov(d.A1, (Qf + Qf.T) / 2, d.E1)
    return d.T1 @ Xf @ d.T1.T
