"""Gramians, Hankel singular values and balanced reduction of descriptor systems.

======================================  ===================================================
function                                computes
======================================  ===================================================
:func:`lyap`                            ``A X E^T + E X A^T + Q = 0`` (python-control's
                                        ``lyap``), the projected form for singular ``E``
:func:`gram`                            proper and improper controllability and
                                        observability Gramians (Stykel 2004)
:func:`hsvd`                            proper and improper Hankel singular values
:func:`balanced_reduction`              balanced truncation / singular perturbation of the
                                        proper stable part; unstable and polynomial parts
                                        kept exactly
======================================  ===================================================

Definitions (Stykel 2004)
-------------------------
With the finite/infinite decoupling ``W^T (sE - A) T = diag(sEf - Af, sEi - Ai)``
(:func:`descriptor.pencil.decouple.decouple_finite_infinite`; ``T = [T1, T2]``,
``W = [W1, W2]``), ``Bf = W1^T B``, ``Cf = C T1``, ``Bi = W2^T B``, ``Ci = C T2`` and the
nilpotent ``N = Ai^{-1} Ei``:

* proper Gramians ``Gpc = T1 Pf T1^T``, ``Gpo = W1 Qf W1^T`` with
  ``Af Pf Ef^T + Ef Pf Af^T + Bf Bf^T = 0`` and ``Af^T Qf Ef + Ef^T Qf Af + Cf^T Cf = 0``
  (the projected generalized Lyapunov equations; discrete-time equations for ``dt != 0``);
  proper Hankel singular values ``sqrt(eig(Gpc E^T Gpo E))``, those of the proper part of
  ``G`` (``control.hsvd`` for ``E = I``);
* improper Gramians ``Gic = T2 Pi T2^T``, ``Gio = W2 Qi W2^T`` with
  ``Pi = sum_k N^k X X^T (N^k)^T`` (``X = Ai^{-1} Bi``) and
  ``Ai^T Qi Ai = sum_k (Ci N^k)^T (Ci N^k)``; improper Hankel singular values: the
  singular values of the block Hankel matrix ``[M_{i+j}]`` of the Markov parameters at
  infinity ``M_k = Ci N^k X / tau^k`` in the time unit ``tau = ||E||_1 / ||A||_1`` of the
  pencil (Stykel's ``sqrt(eig(Gic A^T Gio A))`` with ``N`` replaced by ``N / tau``).
  Their number of nonzero values is the order of a minimal realization of the infinite
  part (2 for ``G = s``).

Units of the improper Hankel singular values
--------------------------------------------
The Markov parameter ``M_k`` of ``s^k`` carries the unit ``time^k``: in Stykel's
definition (``tau = 1``) the block Hankel matrix mixes parameters of different time
scales, so that its singular values, and the number of them above a relative threshold
(the order that :func:`balanced_reduction` keeps), change with the unit of time (for
``G = (1e-9 s)^2 + 1e-9 s`` in seconds, ``1e-18`` next to ``1e-9``).  In the time unit
``tau`` of the pencil (the unrounded factor of the rule of the pencil layer,
``descriptor/pencil/_scaling.py``: ``time_constant``), ``A -> a A, B -> a B`` (a change of
the unit of time) gives ``tau / a`` and ``N / a``, so the values are invariant (up to
rounding), as the proper ones are; ``B -> b B`` and ``C -> c C`` multiply them by
``b c``.  DescriptorSystems.jl has no improper Hankel singular values (``ghanorm`` and
``gbalmr`` take proper systems and remove the polynomial part's non-minimal states by
rank decisions on the pencil); the improper Gramians of :func:`gram` keep Stykel's
definition in the units of the data.

References
----------
T. Stykel, "Gramian-based model reduction for descriptor systems", Math. Control Signals
Systems 16 (2004) 297-319.
T. Penzl, "Numerical solution of generalized Lyapunov equations", Adv. Comput. Math. 8
(1998) 33-48.
A. J. Laub, M. T. Heath, C. C. Paige and R. C. Ward, "Computation of system balancing
transformations and other applications of simultaneous diagonalization algorithms", IEEE
Trans. Automat. Control 32 (1987) 115-122 (square-root method).
Y. Liu and B. D. O. Anderson, "Singular perturbation approximation of balanced systems",
Int. J. Control 50 (1989) 1379-1405.
"""

import numbers
import warnings

import numpy as np
import scipy.linalg as sla

from ._coerce import as_descriptor
from ._elimination import index1_state_space
from ._parts import normalized_elimination, on_boundary
from .exceptions import ArgumentError, DimensionError, IllConditionedWarning, IllPosedError
from .pencil._scaling import time_constant, time_scale
from .pencil.decouple import (
    decouple_finite_infinite,
    decouple_stable_unstable,
    schur_eigenvalues,
)
from .pencil.lyapunov import generalized_lyapunov, lyapunov_cholesky, projected_lyapunov
from .system import DescriptorStateSpace
from .tolerance import default_rtol, numerical_rank, rank_tolerance, svd_values

__all__ = ["lyap", "gram", "hsvd", "balanced_reduction"]

_PARTS = ("proper", "improper")


def lyap(A, Q, C=None, E=None, *, atol=None, rtol=None):
    """Solve ``A X + X A^T + Q = 0`` or ``A X E^T + E X A^T + Q = 0`` (python-control's ``lyap``).

    For singular ``E`` (rank decided by :mod:`descriptor.tolerance` on ``(A, E)``) the
    projected equation of Stykel, ``A X E^T + E X A^T = -Pl Q Pl^T`` with
    ``X = Pr X Pr^T`` (``Pl``, ``Pr`` the spectral projectors onto the finite deflating
    subspaces), is solved instead (:func:`descriptor.pencil.lyapunov.projected_lyapunov`).

    Parameters
    ----------
    A : (n, n) array_like
    Q : (n, n) array_like
        Symmetric.
    C : (n, n) array_like, optional
        Sylvester form ``A X + X Q + C = 0`` (only with ``E`` None), as python-control.
    E : (n, n) array_like, optional
    atol, rtol : float, optional
        Tolerances of the rank decision on ``E`` and of the finite/infinite split.

    Returns
    -------
    X : (n, n) ndarray

    Raises
    ------
    IllPosedError
        The equation is singular or nearly so: finite eigenvalues of ``(A, E)`` with
        ``lambda_i + conj(lambda_j) = 0`` (Sylvester form: ``lambda_i(A) + lambda_j(Q) = 0``)
        to the relative tolerance ``100 n eps`` of the normalized operator
        (:func:`descriptor.pencil.lyapunov.lyapunov_gap`; the units of ``A`` and ``E`` do
        not change the verdict), or the residual of the computed solution exceeds half of
        ``||Q||_F`` (``||C||_F``), so that it has no correct digit.
    ArgumentError
        Bad shapes or a Sylvester form with ``E``.

    References
    ----------
    T. Penzl, "Numerical solution of generalized Lyapunov equations", Adv. Comput. Math. 8
    (1998) 33-48.
    T. Stykel, Linear Algebra Appl. 349 (2002) 155-185.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> ds.lyap([[-1.0]], [[2.0]]).tolist()
    [[1.0]]
    >>> X = ds.lyap(np.diag([-1.0, 1.0]), np.eye(2), E=np.diag([1.0, 0.0]))  # projected
    >>> X.round(12).tolist()
    [[0.5, 0.0], [0.0, 0.0]]
    """
    A = np.atleast_2d(np.asarray(A, dtype=float))
    n = A.shape[0]
    if A.shape != (n, n):
        raise DimensionError(f"lyap: A must be square, got shape {A.shape}")
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    if C is not None:
        if E is not None:
            raise ArgumentError("lyap: the Sylvester form (C given) takes no E")
        return _sylvester(A, Q, np.atleast_2d(np.asarray(C, dtype=float)))
    if Q.shape != (n, n):
        raise DimensionError(f"lyap: Q must have the shape {(n, n)} of A, got {Q.shape}")
    if E is None:
        return _named(generalized_lyapunov, A, Q, np.eye(n))
    E = np.atleast_2d(np.asarray(E, dtype=float))
    if E.shape != (n, n):
        raise DimensionError(f"lyap: E must have the shape {(n, n)} of A, got {E.shape}")
    # the rank of E is decided on the time-normalized pencil (c A, E) with the default
    # tolerance, as every rank decision on a pencil (the split below does the same)
    c = time_scale(A, E, atol, rtol)
    tol = rank_tolerance(c * A, E, atol=atol, rtol=rtol)
    if numerical_rank(E, tol) == n:
        return _named(generalized_lyapunov, A, Q, E)
    return _named(projected_lyapunov, A, E, Q, atol=atol, rtol=rtol)


def _named(solver, *args, **kwargs):
    """``solver(*args, **kwargs)`` with its :class:`IllPosedError` prefixed by ``lyap``."""
    try:
        return solver(*args, **kwargs)
    except IllPosedError as exc:
        raise IllPosedError(f"lyap: {exc}") from None


def _sylvester(A, Q, C):
    """``X`` with ``A X + X Q + C = 0``, or :class:`IllPosedError` when the operator
    ``X -> A X + X Q`` (eigenvalues ``lambda_i(A) + lambda_j(Q)``) is singular relative to
    its norm bound ``||A||_F + ||Q||_F`` (tolerance ``100 max(n, m) eps``: ``(A, Q, C) ->
    a (A, Q, C)`` gives the same verdict), or when the residual of the solution exceeds half
    of ``||C||_F`` (no correct digit)."""
    n, m = A.shape[0], Q.shape[0]
    if Q.shape != (m, m) or C.shape != (n, m):
        raise DimensionError(
            f"lyap: the Sylvester form needs a square Q and C of shape (n, m) = {(n, m)}, "
            f"got Q {Q.shape} and C {C.shape}"
        )
    if n == 0 or m == 0:
        return np.zeros((n, m))
    scale = float(np.linalg.norm(A) + np.linalg.norm(Q))
    lam_a, lam_q = sla.eigvals(A), sla.eigvals(Q)
    mu = np.add.outer(lam_a, lam_q)
    gap = float(np.abs(mu).min()) / scale if scale > 0 else 0.0
    tol = default_rtol(max(n, m))
    if gap <= tol:
        i, j = np.unravel_index(np.argmin(np.abs(mu)), mu.shape)
        raise IllPosedError(
            "lyap: the Sylvester equation A X + X Q + C = 0 is singular (eigenvalues "
            f"{complex(lam_a[i]):.6g} of A and {complex(lam_q[j]):.6g} of Q "
            f"add up to {abs(mu[i, j]):.3g} <= {tol:.3g} (||A||_F + ||Q||_F))"
        )
    X = sla.solve_sylvester(A, Q, -C)
    res = float(np.linalg.norm(A @ X + X @ Q + C))
    if not (np.isfinite(X).all() and res <= 0.5 * np.linalg.norm(C)):
        raise IllPosedError(
            f"lyap: the solution of the Sylvester equation leaves a residual {res:.3g} for "
            f"||C||_F = {np.linalg.norm(C):.3g}: the equation is (numerically) singular"
        )
    return X


def _decoupled(sys, atol, rtol, what):
    sys = as_descriptor(sys, what)
    A, B, C, _, E = (np.asarray(M, dtype=float) for M in sys._data())
    # the split decides on the time-normalized pencil with the default tolerance
    d = decouple_finite_infinite(A, E, B, C, atol=atol, rtol=rtol)
    return sys, d, bool(sys.isdtime(strict=True))


def _finite_part(sys, atol, rtol, what):
    """``(Af, Ef, Bf, Cf, D, d)``: the finite part of ``G`` and the decoupling ``d`` (None
    for index <= 1, where the orthogonal elimination of :func:`descriptor.to_ss` gives the
    finite part directly, with ``Ef = I`` and the constant of the algebraic part in ``D``)."""
    sys = as_descriptor(sys, what)
    A, B, C, D, E = (np.asarray(M, dtype=float) for M in sys._data())
    n = A.shape[0]
    # decisions on the time-normalized pencil (c A, E), results in the units of the data
    el = normalized_elimination(A, B, E, atol=atol, rtol=rtol)[0] if n else None
    if el is not None:
        Ar, Br, Cr, D0 = index1_state_space(el, A, B, C, D, E)
        return sys, (Ar, np.eye(el.r), Br, Cr, D0, None)
    d = decouple_finite_infinite(A, E, B, C, atol=atol, rtol=rtol)
    return sys, (d.A1, d.E1, d.B1, d.C1, D, d)


def _pencil_time_constant(sys):
    """``tau = ||E||_1 / ||A||_1`` of the system's pencil
    (:func:`~descriptor.pencil._scaling.time_constant`): the time unit of the improper
    Hankel singular values."""
    A, _, _, _, E = sys._data()
    return time_constant(np.asarray(A, dtype=float), np.asarray(E, dtype=float))


def _stable_check(d, discrete, what):
    ev = schur_eigenvalues(d.A1, d.E1)
    if discrete:
        bad = np.abs(ev) >= 1.0
    else:
        bad = ev.real >= 0
    bad |= on_boundary(ev, d.A1, discrete=discrete)
    if bad.any():
        raise ArgumentError(
            f"{what}: the proper Gramians need a stable system; unstable finite poles: "
            + ", ".join(f"{complex(z):.6g}" for z in ev[bad][:10])
        )


def _improper_factors(d, tau=1.0):
    """``K = [X, N X, ...]`` and ``O = [Ci; Ci N; ...]`` of the infinite part, with ``N``
    divided by ``tau`` (the Markov parameters at infinity in the time unit ``tau``:
    ``O K`` is the block Hankel matrix of ``Ci N^k X / tau^k``)."""
    ni = d.n2
    m, p = d.B2.shape[1], d.C2.shape[0]
    if ni == 0:
        return np.zeros((0, 0)), np.zeros((0, 0))
    Ai, Ei = d.A2, d.E2 / tau
    X = sla.solve_triangular(Ai, d.B2, check_finite=False)
    Ks, Os = [X], [d.C2]
    for _ in range(ni - 1):
        X = sla.solve_triangular(Ai, Ei @ X, check_finite=False)
        Oc = sla.solve_triangular(Ai, (Os[-1] @ Ei).T, trans="T", check_finite=False).T
        if not (X.any() or Oc.any()):
            break  # N is block strictly triangular in the staircase: its powers vanish exactly
        Ks.append(X)
        Os.append(Oc)
    K = np.hstack(Ks) if m else np.zeros((ni, 0))
    O = np.vstack(Os) if p else np.zeros((0, ni))
    return K, O


def gram(sys, type="c", *, part="proper", atol=None, rtol=None):  # noqa: A002
    """Proper or improper controllability / observability Gramian of a descriptor system.

    Parameters
    ----------
    sys : DescriptorStateSpace
    type : {"c", "o"}
        Controllability or observability Gramian (python-control's ``gram`` keyword).
    part : {"proper", "improper"}, optional
        Stykel's proper Gramians (default; for ``E = I`` those of ``control.gram``) or the
        improper ones (see the module documentation).
    atol, rtol : float, optional
        Tolerances of the finite/infinite split.

    Returns
    -------
    (n, n) ndarray
        In the coordinates of ``sys``: ``Gpc`` satisfies
        ``A Gpc E^T + E Gpc A^T = -Pl B B^T Pl^T``, ``Gpc = Pr Gpc Pr^T``;
        ``Gpo`` satisfies ``A^T Gpo E + E^T Gpo A = -Pr^T C^T C Pr``, ``Gpo = Pl^T Gpo Pl``.

    Raises
    ------
    ArgumentError
        An unknown ``type`` or ``part``, or (proper Gramians) an unstable finite part.

    Notes
    -----
    Units.  With the default tolerance the finite/infinite split is decided on the
    time-normalized pencil (as every rank decision on a pencil) and the Gramians are
    computed on the data as given.  In the time unit ``t = a t'`` (``A -> a A``,
    ``B -> a B``, ``E`` unchanged) the proper Gramians become ``a Gpc`` and ``Gpo / a``
    (``int x x^T dt`` with ``dt = a dt'``), and the Hankel singular values do not change.

    References
    ----------
    T. Stykel, "Gramian-based model reduction for descriptor systems", Math. Control
    Signals Systems 16 (2004) 297-319.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> G = ds.dss([[-1.0, 0], [0, 1]], [[1], [1]], [[1, 1]], 0, np.diag([1.0, 0]))
    >>> ds.gram(G, "c").round(12).tolist()
    [[0.5, 0.0], [0.0, 0.0]]
    >>> ds.gram(G, "c", part="improper").round(12).tolist()
    [[0.0, 0.0], [0.0, 1.0]]
    """
    if type not in ("c", "o"):
        raise ArgumentError(f"gram: type must be 'c' or 'o', got {type!r}")
    if part not in _PARTS:
        raise ArgumentError(f"gram: part must be one of {_PARTS}, got {part!r}")
    sys, d, discrete = _decoupled(sys, atol, rtol, "gram")
    n = sys.nstates
    if part == "proper":
        if d.n1 == 0:
            return np.zeros((n, n))
        _stable_check(d, discrete, "gram")
        f = _schur_fact(d.A1, d.E1)
        if type == "c":
            U = lyapunov_cholesky(d.A1, d.E1, d.B1, discrete=discrete, fact=f)
            F = d.T1 @ U
        else:
            L = lyapunov_cholesky(d.A1, d.E1, d.C1, discrete=discrete, trans=True, fact=f)
            F = d.W1 @ L
        return F @ F.T
    if d.n2 == 0:
        return np.zeros((n, n))
    K, O = _improper_factors(d)
    if type == "c":
        F = d.T2 @ K
    else:
        F = d.W2 @ sla.solve_triangular(d.A2, O.T, trans="T", check_finite=False)
    return F @ F.T


def _schur_fact(A, E):
    """``(A, E)`` in real generalized Schur form as SLICOT's factorization (Q = Z = I)."""
    n = A.shape[0]
    return (A, E, np.eye(n), np.eye(n))


def _proper_factors(A, E, B, C, discrete):
    """Cholesky factors of the proper Gramians of ``(A, E)`` in real generalized Schur form
    and the SVD ``L^T E U = Z diag(s) Y^T``."""
    f = _schur_fact(A, E)
    U = lyapunov_cholesky(A, E, B, discrete=discrete, fact=f)
    L = lyapunov_cholesky(A, E, C, discrete=discrete, trans=True, fact=f)
    Z, s, Yt = sla.svd(L.T @ E @ U, lapack_driver="gesvd")
    return U, L, Z, s, Yt.T


def hsvd(sys, *, part="proper", atol=None, rtol=None):
    """Hankel singular values of a descriptor system (descending).

    Parameters
    ----------
    sys : DescriptorStateSpace
    part : {"proper", "improper"}, optional
        ``"proper"`` (default): those of the proper part of ``G`` (``control.hsvd`` for
        ``E = I``); an unstable finite part contributes ``inf`` for each unstable pole (as
        MATLAB's ``hsvd``), followed by the values of the stable part.  ``"improper"``:
        the singular values of the block Hankel matrix of the Markov parameters at
        infinity in the time unit ``||E||_1 / ||A||_1`` of the pencil (see the module
        notes: invariant under the unit of time), whose number of nonzero values is the
        order of a minimal realization of the infinite part.
    atol, rtol : float, optional
        Tolerances of the finite/infinite split.

    Returns
    -------
    ndarray

    Raises
    ------
    ArgumentError
        An unknown ``part``, or poles on the stability boundary (``part="proper"``).

    References
    ----------
    T. Stykel, "Gramian-based model reduction for descriptor systems", Math. Control
    Signals Systems 16 (2004) 297-319.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> Gs = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]])   # G = s
    >>> ds.hsvd(Gs, part="improper").round(12).tolist()
    [1.0, 1.0]
    >>> G = ds.dss([[-1.0]], [[1.0]], [[1.0]], 0, [[1.0]])
    >>> ds.hsvd(G).round(12).tolist()
    [0.5]
    """
    if part not in _PARTS:
        raise ArgumentError(f"hsvd: part must be one of {_PARTS}, got {part!r}")
    sys = as_descriptor(sys, "hsvd")
    discrete = bool(sys.isdtime(strict=True))
    if part == "improper":
        sys, d, discrete = _decoupled(sys, atol, rtol, "hsvd")
        if d.n2 == 0:
            return np.zeros(0)
        K, O = _improper_factors(d, _pencil_time_constant(sys))
        if K.size == 0 or O.size == 0:
            return np.zeros(d.n2)
        s = svd_values(O @ K)
        return np.concatenate([s, np.zeros(max(d.n2 - s.size, 0))])[: d.n2]
    _, (Af, Ef, Bf, Cf, _, _) = _finite_part(sys, atol, rtol, "hsvd")
    if Af.shape[0] == 0:
        return np.zeros(0)
    su = decouple_stable_unstable(Af, Ef, Bf, Cf, discrete=discrete)
    _check_boundary(su, discrete, "hsvd")
    s = np.zeros(0)
    if su.n1:
        s = _proper_factors(su.A1, su.E1, su.B1, su.C1, discrete)[3]
    return np.concatenate([np.full(su.n2, np.inf), s])


def _check_boundary(su, discrete, what):
    ev = schur_eigenvalues(su.A2, su.E2)
    on = on_boundary(ev, su.A2, discrete=discrete)
    if on.any():
        raise ArgumentError(
            f"{what}: poles on the stability boundary ("
            + ", ".join(f"{complex(z):.6g}" for z in ev[on][:10])
            + "): the stable/unstable decomposition is not defined"
        )


def _spa(A, B, C, r, discrete):
    """Singular perturbation approximation of a balanced ``(A, B, C)`` at order ``r``."""
    A11, A12, A21, A22 = A[:r, :r], A[:r, r:], A[r:, :r], A[r:, r:]
    B1, B2, C1, C2 = B[:r], B[r:], C[:, :r], C[:, r:]
    M = (np.eye(A22.shape[0]) - A22) if discrete else -A22
    # continuous: x2 = -A22^{-1}(A21 x1 + B2 u); discrete: x2 = (I - A22)^{-1}(A21 x1 + B2 u)
    lu = sla.lu_factor(M, check_finite=False)
    Y = sla.lu_solve(lu, np.hstack([A21, B2]), check_finite=False)
    Ya, Yb = Y[:, :r], Y[:, r:]
    return A11 + A12 @ Ya, B1 + A12 @ Yb, C1 + C2 @ Ya, C2 @ Yb


def balanced_reduction(sys, orders, method="truncate", *, atol=None, rtol=None):
    """Balanced reduction of a descriptor system (python-control's ``balanced_reduction``).

    The polynomial part of ``G`` is kept exactly and realized minimally (improper Hankel
    singular values above the threshold); the proper stable part is reduced by the
    square-root balanced truncation of Stykel (2004); the unstable part is kept (as
    MATLAB's ``balred``).  Then ``G - Gr`` is proper and stable, and for
    ``method="truncate"``

    .. math::

        \\sigma_{r+1} \\le \\lVert G - G_r \\rVert_\\infty \\le 2 \\sum_{i > r} \\sigma_i

    with the proper Hankel singular values ``sigma_i`` of the stable part.

    Parameters
    ----------
    sys : DescriptorStateSpace
    orders : int
        Number of states of the proper (finite) part kept, unstable ones included.
    method : {"truncate", "matchdc"}, optional
        Balanced truncation, or the singular perturbation approximation of the balanced
        realization (``G(0)``, resp. ``G(1)`` in discrete time, is kept).
    atol, rtol : float, optional
        Tolerances of the finite/infinite split (:mod:`descriptor.tolerance`); the same
        relative tolerance decides which Hankel singular values are zero.

    Returns
    -------
    DescriptorStateSpace
        ``orders`` finite states (fewer, with an :class:`IllConditionedWarning`, when the
        stable part has fewer nonzero Hankel singular values) and the minimal infinite
        part; a constant polynomial part is folded into ``D``.

    Raises
    ------
    ArgumentError
        ``orders`` is not an integer, is negative, below the number of unstable poles or
        above the order of the finite part; an unknown method; poles on the stability
        boundary.

    Notes
    -----
    Square-root method: with Cholesky factors ``Pf = U U^T`` and ``Qf = L L^T`` of the proper
    Gramians of the stable part (SLICOT SG03BD) and the SVD ``L^T Ef U = Z diag(sigma) Y^T``,
    ``Tl = S1^{-1/2} Z1^T L^T``, ``Tr = U Y1 S1^{-1/2}`` and the reduced part
    ``(Tl Af Tr, I, Tl Bf, Cf Tr)``.  The infinite part is truncated the same way with the
    factors ``K = [X, N X, ...]`` and ``O Ai^{-1}`` of its Gramians (which keeps all its
    Markov parameters).

    References
    ----------
    T. Stykel, Math. Control Signals Systems 16 (2004) 297-319.
    A. J. Laub, M. T. Heath, C. C. Paige and R. C. Ward, IEEE Trans. Automat. Control 32
    (1987) 115-122.
    Y. Liu and B. D. O. Anderson, Int. J. Control 50 (1989) 1379-1405.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> A = np.diag([-1.0, -10.0, -100.0, 1.0]); E = np.diag([1.0, 1, 1, 0])
    >>> G = ds.dss(A, np.ones((4, 1)), np.ones((1, 4)), 0, E)   # 3 poles and G(inf) = -1
    >>> Gr = ds.balanced_reduction(G, 2)
    >>> Gr.nstates, bool(abs(Gr(0) - G(0)) < 0.2)
    (2, True)
    """
    if not isinstance(orders, numbers.Integral) or isinstance(orders, bool):
        raise ArgumentError(f"balanced_reduction: orders must be an integer, got {orders!r}")
    if method not in ("truncate", "matchdc"):
        raise ArgumentError(
            f"balanced_reduction: method must be 'truncate' or 'matchdc', got {method!r}"
        )
    sys, (Af, Ef, Bf, Cf, D, d) = _finite_part(sys, atol, rtol, "balanced_reduction")
    discrete = bool(sys.isdtime(strict=True))
    D = np.array(D, dtype=float)
    nf = Af.shape[0]
    if orders < 0 or orders > nf:
        raise ArgumentError(
            f"balanced_reduction: orders must be between 0 and the order {nf} of the finite "
            f"part, got {orders}"
        )
    su = decouple_stable_unstable(Af, Ef, Bf, Cf, discrete=discrete)
    _check_boundary(su, discrete, "balanced_reduction")
    nu = su.n2
    if orders < nu:
        raise ArgumentError(
            f"balanced_reduction: the system has {nu} unstable poles, which are kept: orders "
            f"must be at least {nu}, got {orders}"
        )
    r = orders - nu
    blocks = []  # (A, E, B, C)
    rt = default_rtol(max(sys.nstates, 1)) if rtol is None else float(rtol)
    if su.n1:
        U, L, Z, s, Y = _proper_factors(su.A1, su.E1, su.B1, su.C1, discrete)
        nnz = int(np.count_nonzero(s > rt * s[0])) if s.size and s[0] > 0 else 0
        if r > nnz:
            warnings.warn(
                f"balanced_reduction: the stable part has only {nnz} nonzero Hankel singular "
                f"values at the relative threshold {rt:.3g}; {nnz} stable states are kept "
                f"instead of {r}",
                IllConditionedWarning,
                stacklevel=2,
            )
            r = nnz
        k = r if method == "truncate" else nnz
        if k:
            h = 1.0 / np.sqrt(s[:k])
            Tl = h[:, None] * (Z[:, :k].T @ L.T)
            Tr = (U @ Y[:, :k]) * h[None, :]
            Ab, Bb, Cb = Tl @ su.A1 @ Tr, Tl @ su.B1, su.C1 @ Tr
            if method == "matchdc" and r < k:
                Ab, Bb, Cb, Dadd = _spa(Ab, Bb, Cb, r, discrete)
                D = D + Dadd
            if r:
                blocks.append((Ab, np.eye(r), Bb, Cb))
    if nu:
        blocks.append((su.A2, su.E2, su.B2, su.C2))
    if d is not None and d.n2:
        # the Hankel matrix of the Markov parameters in the time unit of the pencil (the
        # definition of hsvd(part="improper")): the order kept does not depend on the unit
        # of time; K and O span the same spaces as for tau = 1, so the projection is exact
        tau = _pencil_time_constant(sys)
        K, O = _improper_factors(d, tau)
        Oa = sla.solve_triangular(d.A2, O.T, trans="T", check_finite=False).T  # O Ai^{-1}
        if K.size and O.size:
            Zi, si, Yit = sla.svd(O @ K, lapack_driver="gesvd")
            thr = rt * max(np.linalg.norm(O, 2) * np.linalg.norm(K, 2), 0.0)
            ki = int(np.count_nonzero(si > thr))
        else:
            ki = 0
        if ki:
            h = 1.0 / np.sqrt(si[:ki])
            Tl = h[:, None] * (Zi[:, :ki].T @ Oa)
            Tr = (K @ Yit[:ki].T) * h[None, :]
            Ai, Ei, Bi, Ci = np.eye(ki), Tl @ d.E2 @ Tr, Tl @ d.B2, d.C2 @ Tr
            # Ai = I: Ei is negligible when it is so in the time unit tau of the pencil
            if np.linalg.norm(Ei, 1) <= rt * tau * ki:
                D = D - Ci @ Bi  # only a constant: fold it into D
            else:
                blocks.append((Ai, Ei, Bi, Ci))
    m, p = D.shape[1], D.shape[0]
    if blocks:
        Ar = sla.block_diag(*[b[0] for b in blocks])
        Er = sla.block_diag(*[b[1] for b in blocks])
        Br = np.vstack([b[2] for b in blocks])
        Cr = np.hstack([b[3] for b in blocks])
    else:
        Ar = Er = np.zeros((0, 0))
        Br, Cr = np.zeros((0, m)), np.zeros((p, 0))
    return DescriptorStateSpace._from_arrays(
        Ar, Br, Cr, D, Er, sys.dt, check_regular=False,
        names={"inputs": sys.input_labels, "outputs": sys.output_labels},
    )  # fmt: skip
