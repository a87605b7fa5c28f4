"""Optimal state feedback and estimation: LQR, Kalman filter, LQG and Riccati equations.

The functions have python-control's names, call forms, signs and return values and accept
a singular ``E``:

=====================  ==================================================================
function               computes
=====================  ==================================================================
:func:`lqr`            ``(K, S, E)``: gain ``u = -K x``, Riccati solution, closed-loop
                       finite poles, over the impulse-free stabilizing state feedbacks
:func:`dlqr`           the same in discrete time (causal closed loop)
:func:`lqe`            ``(L, P, E)``: Kalman filter gain ``E x_e' = A x_e + B u +
                       L (y - C x_e - D u)`` by duality
:func:`dlqe`           the same in discrete time (one-step predictor form)
:func:`lqg`            the observer-based LQG controller as a ``DescriptorStateSpace``
                       (MATLAB's positive-feedback sign)
:func:`care`,          generalized Riccati equations ``(X, L, G)`` with ``E`` possibly
:func:`dare`           singular
=====================  ==================================================================

The matrix kernels are :func:`descriptor.pencil.riccati.generalized_care` and
:func:`~descriptor.pencil.riccati.generalized_dare`; their module notes describe the
reduction of a singular ``E`` (a preliminary feedback that makes the pencil impulse-free,
the dynamic part with the cross term created by the algebraic equations, a Riccati
equation with cross term, the gain mapped back) and its verification.

What the cost means when ``E`` is singular
------------------------------------------
The minimization is over the feedbacks ``u = -K x`` whose closed loop is regular,
impulse-free and stable, and the cost is the integral over the (smooth) closed-loop
trajectory from a consistent initial state.  Its value depends on ``x0`` only through
``E x0`` (the part of the state that the dynamics carry; the algebraic part follows from it
and from the feedback), and it is ``(E x0)' S (E x0)``.

* Index <= 1: every trajectory is determined by ``x1 = V1' x`` and ``u``; the algebraic
  equations make the algebraic part of ``x`` a static function of ``x1`` and ``u``, so the
  weight ``Q`` on that part becomes a weight on ``x1``, on ``u`` (added to ``R``) and a
  cross term, and the problem is an ordinary LQR of the dynamic part (Cobb 1983).
* Index >= 2: some components of ``x`` are no longer determined by ``x1`` and ``u`` but by
  derivatives of ``u`` (in ``x1' = x2, 0 = x1 - u`` the component ``x2 = u'``).  Along the
  impulse-free closed-loop trajectories they act as additional inputs of the dynamic part,
  and their weight in ``Q`` is their cost: the input weight of the reduced problem must be
  positive definite (else the infimum is not attained, ``reason=
  "reduced_R_not_positive_definite"``).  The optimum is the infimum over all smooth,
  impulse-free input trajectories, attained by an impulse-free state feedback (Bender and
  Laub 1987).  In the example, ``J = int q1 x1^2 + q2 x2^2 + r u^2 dt`` gives the pole
  ``-sqrt((q1 + r) / q2)`` and the cost ``sqrt(q2 (q1 + r)) x1(0)^2``.

Sign conventions
----------------
``u = -K x`` (python-control, MATLAB).  MatrixPencils.jl and DSTOOLS write ``A + B F``,
so ``F = -K``.  :func:`lqg` returns the controller of MATLAB's ``lqg``: close the loop with
``feedback(sys, controller, sign=+1)``.

References
----------
D. J. Cobb, IEEE Trans. Automat. Control 28 (1983) 601-611.
D. J. Bender and A. J. Laub, IEEE Trans. Automat. Control 32 (1987) 672-688.
L. Dai, *Singular Control Systems*, LNCIS 118, Springer 1989.
"""

import numpy as np
from control import LTI

from ._coerce import as_descriptor
from ._validation import as_matrix
from .exceptions import ArgumentError, DimensionError, RiccatiError, TimebaseError
from .pencil.riccati import generalized_care, generalized_dare
from .system import DescriptorStateSpace

__all__ = ["lqr", "dlqr", "lqe", "dlqe", "lqg", "care", "dare"]


# ------------------------------------------------------------------------------------------
# argument handling
# ------------------------------------------------------------------------------------------


def _is_system(obj):
    return isinstance(obj, LTI)


def _discrete(sys):
    return bool(sys.isdtime(strict=True))


def _optional(positional, keyword, name, what):
    if positional is not None and keyword is not None:
        raise ArgumentError(f"{what}: {name} given both as a positional and a keyword argument")
    return keyword if positional is None else positional


def _split_args(args, count, what, forms):
    """``args`` padded with None to ``count`` entries (TypeError for too few or many)."""
    if not count - 1 <= len(args) <= count:
        raise TypeError(
            f"{what} takes {count - 1} or {count} positional arguments ({forms}), got {len(args)}"
        )
    return list(args) + [None] * (count - len(args))


def _from_system(args, E, what, discrete, forms):
    """``(sys, [W1, W2, W12])`` for the arguments ``(sys, W1, W2[, W12])`` (``W12`` None
    when not given), None when ``args[0]`` is not a system."""
    if not _is_system(args[0]):
        return None
    sys = as_descriptor(args[0], what)
    if E is not None:
        raise ArgumentError(f"{what}: E is taken from the system; do not pass E=")
    _check_timebase(sys, what, discrete)
    return sys, _split_args(args, 4, what, forms)[1:]


def _regulator_data(args, N, E, what, discrete):
    """``(A, B, E, Q, R, N)`` from ``(sys, Q, R[, N])`` or ``(A, B, Q, R[, N])``."""
    if not args:
        raise TypeError(f"{what} needs a system or the matrices A and B")
    forms = f"{what}(sys, Q, R[, N]) or {what}(A, B, Q, R[, N], E=...)"
    given = _from_system(args, E, what, discrete, forms)
    if given is not None:
        sys, (Q, R, Np) = given
        A, B, E = sys.A, sys.B, sys.E
    else:
        A, B, Q, R, Np = _split_args(args, 5, what, forms)
    if R is None:
        raise TypeError(f"{what}: the weights Q and R are required ({forms})")
    return A, B, E, Q, R, _optional(Np, N, "N", what)


def _check_timebase(sys, what, discrete):
    if discrete and not _discrete(sys):
        raise TimebaseError(f"{what} needs a discrete-time system (dt != 0); use lqr/lqe")
    if not discrete and _discrete(sys):  # pragma: no cover - dispatched before
        raise TimebaseError(f"{what} needs a continuous-time system")


def _estimator_data(args, NN, E, what, discrete):
    """``(A, G, C, E, QN, RN, NN)`` from ``(sys, QN, RN[, NN])`` or ``(A, G, C, QN, RN[, NN])``."""
    if not args:
        raise TypeError(f"{what} needs a system or the matrices A, G and C")
    forms = f"{what}(sys, QN, RN[, NN]) or {what}(A, G, C, QN, RN[, NN], E=...)"
    given = _from_system(args, E, what, discrete, forms)
    if given is not None:
        sys, (QN, RN, NNp) = given
        A, G, C, E = sys.A, sys.B, sys.C, sys.E
    else:
        if len(args) < 5:
            raise TypeError(f"{what} takes the arguments {forms}, got {len(args)}")
        A, G, C, QN, RN, NNp = _split_args(args, 6, what, forms)
    return A, G, C, E, QN, RN, _optional(NNp, NN, "NN", what)


_DUAL_REASONS = {
    "R_not_positive_definite": "RN_not_positive_definite",
    "not_impulse_controllable": "not_impulse_observable",
    "not_stabilizable": "not_detectable",
}


def _dual_error(exc, what):
    """The RiccatiError of the dual (regulator) problem, in the words of estimation."""
    reason = _DUAL_REASONS.get(exc.reason, exc.reason)
    text = {
        "RN_not_positive_definite": "the measurement noise covariance RN must be positive definite",
        "not_impulse_observable": "the system is not impulse observable: "
        "rank [U2' A V2; C V2] < n - rank E (U2, V2 null bases of E' and E), so no output "
        "injection makes the estimator impulse-free",
        "not_detectable": "the system is not detectable: the unobservable finite modes "
        f"{_fmt(exc.uncontrollable)} are unstable (finite eigenvalues of [sE - A; C])",
    }.get(reason)
    message = f"{what}: {text} ({exc})" if text else f"{what} (dual problem): {exc}"
    return RiccatiError(message, reason=reason, uncontrollable=exc.uncontrollable)


def _fmt(w):
    return "[" + ", ".join(f"{complex(z).real:.4g}{complex(z).imag:+.4g}j" for z in w) + "]"


def _noise_weights(A, G, C, E, QN, RN, NN):
    A = as_matrix(A, "A")
    n = A.shape[0]
    G = as_matrix(G, "G", shape=(n, None))
    C = as_matrix(C, "C", shape=(None, n))
    g, p = G.shape[1], C.shape[0]
    QN = as_matrix(QN, "QN", shape=(g, g))
    RN = as_matrix(RN, "RN", shape=(p, p))
    NN = np.zeros((g, p)) if NN is None else as_matrix(NN, "NN", shape=(g, p))
    Et = None if E is None else as_matrix(E, "E", shape=(n, n)).T
    return A.T, Et, C.T, G @ QN @ G.T, RN, G @ NN


def _estimate(kernel, what, A, G, C, E, QN, RN, NN, method, atol, rtol):
    At, Et, Ct, Qd, Rd, Nd = _noise_weights(A, G, C, E, QN, RN, NN)
    try:
        sol = kernel(At, Et, Ct, Qd, Rd, Nd, atol=atol, rtol=rtol, method=method)
    except RiccatiError as exc:
        raise _dual_error(exc, what) from None
    return sol.K.T, sol.X, sol.poles


# ------------------------------------------------------------------------------------------
# regulators
# ------------------------------------------------------------------------------------------


def lqr(*args, N=None, E=None, method=None, atol=None, rtol=None):
    """lqr(sys, Q, R[, N]) or lqr(A, B, Q, R[, N], E=None)

    Linear quadratic regulator of ``E x' = A x + B u`` with ``E`` possibly singular.

    Computes the state feedback ``u = -K x`` that minimizes

    .. math::

        J = \\int_0^\\infty (x^T Q x + u^T R u + 2 x^T N u)\\, dt

    over the feedbacks whose closed loop ``(E, A - B K)`` is regular, impulse-free and has
    stable finite poles.  For ``E = I`` this is ``control.lqr`` (the same solver, equal to
    rounding).

    Parameters
    ----------
    sys : DescriptorStateSpace, control.StateSpace or TransferFunction
        The plant; a discrete-time system is passed to :func:`dlqr`, as python-control does.
    A, B : array_like
        Alternatively the matrices, with ``E`` as a keyword (default identity).
    Q : (n, n) array_like
        Symmetric weight on the descriptor state ``x``.
    R : (m, m) array_like
        Symmetric positive definite input weight.
    N : (n, m) array_like, optional
        Cross weight (positional or keyword; default 0).
    method : {None, "slycot", "scipy"}, optional
        Solver of the nonsingular (reduced) Riccati equation: SLICOT SG02AD / SB02MD or
        scipy's ``solve_continuous_are``.  Default (None): SLICOT, then scipy if SLICOT's
        solution fails the verification (stable closed loop, residual); python-control's
        ``lqr`` returns SLICOT's solution unchecked.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, B`` (:mod:`descriptor.tolerance`).

    Returns
    -------
    K : (m, n) ndarray
        The gain, ``u = -K x``.
    S : (n, n) ndarray
        Symmetric.  The optimal cost from a consistent initial state ``x0`` is
        ``J = (E x0)' S (E x0)``.  For nonsingular ``E``, ``S`` is the stabilizing
        solution of ``A'SE + E'SA - (E'SB + N) R^{-1} (B'SE + N') + Q = 0`` and
        ``K = R^{-1}(B'SE + N')`` (MATLAB's ``lqr`` with ``E``); for ``E = I`` the usual
        ``J = x0' S x0``.  For singular ``E`` only ``E'SE`` is determined (the cost form); the
        returned ``S`` is ``U1 Xr U1'`` with ``Xr`` the solution of the reduced problem
        (see :mod:`descriptor.pencil.riccati`), zero on the orthogonal complement of the
        range of ``E``.
    E : ndarray
        The closed-loop finite poles (``rank E`` of them), sorted.

    Raises
    ------
    RiccatiError
        With ``reason``: ``"R_not_positive_definite"``, ``"not_impulse_controllable"`` (no
        feedback makes the loop impulse-free), ``"not_stabilizable"`` (an unstable
        uncontrollable finite mode, listed in ``uncontrollable``),
        ``"reduced_R_not_positive_definite"`` (index >= 2: the cost does not weigh the
        components that act as derivatives of the input), ``"no_stabilizing_solution"``,
        ``"inaccurate"``.
    DimensionError, NonFiniteError, ArgumentError, TimebaseError

    Notes
    -----
    When ``E`` is singular the optimal gain is unique only on the consistent subspace of
    the closed loop: adding to ``K`` anything that vanishes there changes no trajectory.
    The returned ``K`` vanishes on ``ker E`` for index <= 1 (so it transforms with the
    units of ``x`` and ``u`` like the data); for index >= 2 it equals the impulse-eliminating
    preliminary feedback there.  What the cost means for index >= 2 is explained in
    :mod:`descriptor.optimal`.

    References
    ----------
    D. J. Cobb, "Descriptor variable systems and optimal state regulation", IEEE Trans.
    Automat. Control 28 (1983) 601-611.
    D. J. Bender and A. J. Laub, "The linear-quadratic optimal regulator for descriptor
    systems", IEEE Trans. Automat. Control 32 (1987) 672-688.

    Examples
    --------
    The index-two chain ``x1' = x2``, ``0 = x1 - u``: along the trajectories ``u = x1`` and
    ``x2 = u'``; with ``Q = diag(q1, q2)`` and ``R = r`` the optimal pole is
    ``-sqrt((q1 + r) / q2)`` and the cost ``sqrt(q2 (q1 + r)) x1(0)^2``.

    >>> import numpy as np
    >>> import descriptor as ds
    >>> sys = ds.dss([[0, 1], [1, 0]], [[0], [-1]], np.eye(2), 0, np.diag([1.0, 0.0]))
    >>> K, S, E = ds.lqr(sys, np.diag([5.0, 4.0]), [[4.0]])
    >>> E.round(12), S.round(12)
    (array([-1.5+0.j]), array([[6., 0.],
           [0., 0.]]))
    """
    if args and _is_system(args[0]) and _discrete(as_descriptor(args[0], "lqr")):
        return dlqr(*args, N=N, E=E, method=method, atol=atol, rtol=rtol)
    A, B, E, Q, R, N = _regulator_data(args, N, E, "lqr", False)
    sol = generalized_care(A, E, B, Q, R, N, atol=atol, rtol=rtol, method=method)
    return sol.K, sol.X, sol.poles


def dlqr(*args, N=None, E=None, method=None, atol=None, rtol=None):
    """dlqr(sys, Q, R[, N]) or dlqr(A, B, Q, R[, N], E=None)

    Discrete-time linear quadratic regulator of ``E x[k+1] = A x[k] + B u[k]``.

    Minimizes ``J = sum_k (x'Qx + u'Ru + 2 x'Nu)`` over the feedbacks ``u = -K x`` with a
    regular, causal (impulse-free) closed loop whose finite poles lie in ``|z| < 1``.  For
    ``E = I`` this is ``control.dlqr``.

    Parameters
    ----------
    sys : DescriptorStateSpace or control.StateSpace
        A discrete-time plant (``dt`` True or positive).
    A, B, Q, R, N, E, method, atol, rtol
        As for :func:`lqr` (the scipy solver is ``solve_discrete_are``).

    Returns
    -------
    K : (m, n) ndarray
        The gain, ``u[k] = -K x[k]``.
    S : (n, n) ndarray
        The optimal cost is ``(E x0)' S (E x0)``; for nonsingular ``E`` the stabilizing
        solution of ``A'SA - E'SE - (A'SB + N)(R + B'SB)^{-1}(B'SA + N') + Q = 0``, with
        ``K = (R + B'SB)^{-1}(B'SA + N')``.
    E : ndarray
        The closed-loop finite poles.

    Raises
    ------
    RiccatiError, TimebaseError, DimensionError, NonFiniteError, ArgumentError
        As for :func:`lqr`; TimebaseError for a continuous-time system.

    References
    ----------
    D. J. Bender and A. J. Laub, "The linear-quadratic optimal regulator for descriptor
    systems", IEEE Trans. Automat. Control 32 (1987) 672-688.
    D. J. Bender and A. J. Laub, "The linear-quadratic optimal regulator for descriptor
    systems: discrete-time case", Automatica 23 (1987) 71-85.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> sys = ds.dss([[1.1, 1.0], [0.0, -1.0]], [[0.0], [1.0]], np.eye(2), 0,
    ...              np.diag([1.0, 0.0]), dt=0.1)
    >>> K, S, E = ds.dlqr(sys, np.eye(2), [[1.0]])
    >>> bool(abs(E[0]) < 1), K.shape
    (True, (1, 2))
    """
    A, B, E, Q, R, N = _regulator_data(args, N, E, "dlqr", True)
    sol = generalized_dare(A, E, B, Q, R, N, atol=atol, rtol=rtol, method=method)
    return sol.K, sol.X, sol.poles


# ------------------------------------------------------------------------------------------
# estimators
# ------------------------------------------------------------------------------------------


def lqe(*args, NN=None, E=None, method=None, atol=None, rtol=None):
    """lqe(sys, QN, RN[, NN]) or lqe(A, G, C, QN, RN[, NN], E=None)

    Kalman filter (linear quadratic estimator) of a descriptor system, by duality.

    For ``E x' = A x + B u + G w``, ``y = C x + D u + v`` with white noises of covariances
    ``E{ww'} = QN``, ``E{vv'} = RN``, ``E{wv'} = NN``, computes the gain ``L`` of the
    stationary estimator

    .. math::

        E \\dot x_e = A x_e + B u + L (y - C x_e - D u)

    whose error dynamics ``(E, A - L C)`` are regular, impulse-free and stable, as the
    transpose of the LQR gain of the dual problem ``(A', C', E')`` with the weights
    ``G QN G'``, ``RN`` and ``G NN``.  With a system argument the process noise enters
    through the system's input (``G = B``), as in python-control's ``lqe(sys, ...)``.
    For ``E = I`` this is ``control.lqe`` (which does not implement ``NN``).

    Parameters
    ----------
    sys : DescriptorStateSpace or control.StateSpace
        The plant (a discrete-time one is passed to :func:`dlqe`).
    A, G, C : array_like
        Alternatively the matrices, with ``E`` as a keyword (default identity).
    QN, RN : array_like
        Process and measurement noise covariances; ``RN`` positive definite.
    NN : array_like, optional
        Cross covariance (positional or keyword; default 0).
    method, atol, rtol
        As for :func:`lqr` (the tolerances act on ``A, E, C``).

    Returns
    -------
    L : (n, p) ndarray
        The estimator gain.
    P : (n, n) ndarray
        The dual Riccati solution: for nonsingular ``E`` the stabilizing solution of
        ``A P E' + E P A' - (E P C' + G NN) RN^{-1} (C P E' + NN' G') + G QN G' = 0``,
        ``L = (E P C' + G NN) RN^{-1}``, and the steady-state covariance of the estimation
        error ``x - x_e``.  For singular ``E`` the error has components in ``ker E`` driven
        directly by the noises (of unbounded variance); ``P = Pi cov(x - x_e) Pi`` is the
        steady-state covariance of its orthogonal projection onto ``(ker E)^perp``
        (``Pi = V1 V1'``, ``E = U1 Sigma V1'``), zero on ``ker E`` (the dual of :func:`lqr`'s
        ``S``).
    E : ndarray
        The finite poles of the estimator error dynamics ``(E, A - L C)``.

    Raises
    ------
    RiccatiError
        Dual reasons: ``"RN_not_positive_definite"``, ``"not_impulse_observable"``,
        ``"not_detectable"`` (unstable unobservable modes in ``uncontrollable``),
        ``"no_stabilizing_solution"``, ``"reduced_R_not_positive_definite"``,
        ``"inaccurate"``.

    References
    ----------
    D. J. Cobb, "Descriptor variable systems and optimal state regulation", IEEE Trans.
    Automat. Control 28 (1983) 601-611 (the regulator whose dual this is).
    R. Nikoukhah, A. S. Willsky and B. C. Levy, "Kalman filtering and Riccati equations for
    descriptor systems", IEEE Trans. Automat. Control 37 (1992) 1325-1342.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> sys = ds.dss([[1.0, 1.0], [0.0, -1.0]], [[1.0], [1.0]], [[1.0, 0.0]], 0,
    ...              np.diag([1.0, 0.0]))
    >>> L, P, E = ds.lqe(sys, [[1.0]], [[0.1]])
    >>> bool(E[0].real < 0), L.shape
    (True, (2, 1))
    """
    if args and _is_system(args[0]) and _discrete(as_descriptor(args[0], "lqe")):
        return dlqe(*args, NN=NN, E=E, method=method, atol=atol, rtol=rtol)
    data = _estimator_data(args, NN, E, "lqe", False)
    return _estimate(generalized_care, "lqe", *data, method, atol, rtol)


def dlqe(*args, NN=None, E=None, method=None, atol=None, rtol=None):
    """dlqe(sys, QN, RN[, NN]) or dlqe(A, G, C, QN, RN[, NN], E=None)

    Discrete-time Kalman filter (one-step predictor) of a descriptor system, by duality.

    For ``E x[k+1] = A x[k] + B u[k] + G w[k]``, ``y[k] = C x[k] + D u[k] + v[k]`` the gain
    ``L`` of ``E x_e[k+1] = A x_e[k] + B u[k] + L (y[k] - C x_e[k] - D u[k])`` with a causal,
    stable error system ``(E, A - L C)``: the transposed :func:`dlqr` gain of the dual
    problem, as ``control.dlqe`` for ``E = I`` (``L = (A P C' + G NN)(C P C' + RN)^{-1}``,
    ``P`` the a priori error covariance).

    Parameters
    ----------
    sys : DescriptorStateSpace or control.StateSpace
        The discrete-time plant.
    A, G, C : array_like
        Alternatively the matrices, with ``E`` as a keyword (default identity).
    QN, RN : array_like
        Process and measurement noise covariances; ``RN`` positive definite.
    NN : array_like, optional
        Cross covariance (default 0).
    method, atol, rtol
        As for :func:`lqr`.

    Returns
    -------
    L : (n, p) ndarray
        The estimator gain.
    P : (n, n) ndarray
        The dual Riccati solution (see :func:`lqe`).
    E : ndarray
        The finite poles of the error dynamics ``(E, A - L C)``, inside the unit circle.

    Raises
    ------
    RiccatiError
        The reasons of :func:`lqe`.
    DimensionError, NonFiniteError, ArgumentError, TimebaseError

    References
    ----------
    D. J. Cobb, "Descriptor variable systems and optimal state regulation", IEEE Trans.
    Automat. Control 28 (1983) 601-611 (the regulator whose dual this is).
    R. Nikoukhah, A. S. Willsky and B. C. Levy, "Kalman filtering and Riccati equations for
    descriptor systems", IEEE Trans. Automat. Control 37 (1992) 1325-1342.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> sys = ds.dss([[1.1, 1.0], [0.0, -1.0]], [[1.0], [1.0]], [[1.0, 0.0]], 0,
    ...              np.diag([1.0, 0.0]), dt=True)
    >>> L, P, E = ds.dlqe(sys, [[1.0]], [[0.1]])
    >>> bool(abs(E[0]) < 1)
    True
    """
    data = _estimator_data(args, NN, E, "dlqe", True)
    return _estimate(generalized_dare, "dlqe", *data, method, atol, rtol)


# ------------------------------------------------------------------------------------------
# LQG
# ------------------------------------------------------------------------------------------


def lqg(sys, Q, R, QN, RN, *, N=None, NN=None, method=None, atol=None, rtol=None):
    """Observer-based LQG controller of a descriptor system (MATLAB's sign convention).

    Combines the regulator :func:`lqr` (``Q``, ``R``, ``N``) with the estimator :func:`lqe`
    (process noise through the system's input, ``QN``, ``RN``, ``NN``): the controller

    .. math::

        E \\dot x_e = (A - B K - L C + L D K)\\, x_e + L y, \\qquad u = -K x_e

    maps the measurement ``y`` to the input ``u``.  Close the loop with *positive*
    feedback, ``descriptor.feedback(sys, controller, sign=+1)``, as for MATLAB's ``lqg``;
    its finite poles are the LQR poles and the estimator poles (separation: in the
    coordinates ``(x, x - x_e)`` the closed-loop pencil is block triangular with the blocks
    ``(E, A - B K)`` and ``(E, A - L C)``), and it is regular and impulse-free.  In
    discrete time the estimator is the one-step predictor of :func:`dlqe`.

    Parameters
    ----------
    sys : DescriptorStateSpace or control.StateSpace
        The plant ``E x' = A x + B u``, ``y = C x + D u``.
    Q, R : array_like
        Regulator weights on the descriptor state and the input (``R > 0``).
    QN, RN : array_like
        Covariances of the process noise (at the input) and of the measurement noise
        (``RN > 0``).
    N, NN : array_like, optional
        Cross weight and cross covariance.
    method, atol, rtol
        As for :func:`lqr`.

    Returns
    -------
    DescriptorStateSpace
        The controller, with the plant's ``E`` and timebase, inputs named like the plant's
        outputs and outputs like its inputs.

    Raises
    ------
    RiccatiError
        From :func:`lqr` or :func:`lqe`.

    References
    ----------
    D. J. Cobb, "Descriptor variable systems and optimal state regulation", IEEE Trans.
    Automat. Control 28 (1983) 601-611.
    R. Nikoukhah, A. S. Willsky and B. C. Levy, "Kalman filtering and Riccati equations for
    descriptor systems", IEEE Trans. Automat. Control 37 (1992) 1325-1342.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> P = ds.dss([[1.0, 1.0], [0.0, -1.0]], [[0.0], [1.0]], [[1.0, 0.0]], 0,
    ...            np.diag([1.0, 0.0]))
    >>> ctrl = ds.lqg(P, np.eye(2), [[1.0]], [[1.0]], [[0.1]])
    >>> cl = ds.feedback(P, ctrl, sign=+1)
    >>> bool(np.all(cl.poles().real < 0)), cl.poles().size
    (True, 2)
    """
    sys = as_descriptor(sys, "lqg")
    discrete = _discrete(sys)
    A, B, C, D, E = (np.asarray(M, dtype=float) for M in sys._data())
    if C.shape[0] == 0:
        raise DimensionError("lqg needs at least one measured output (C has no rows)")
    regulator = dlqr if discrete else lqr
    estimator = dlqe if discrete else lqe
    K, _, _ = regulator(A, B, Q, R, N=N, E=E, method=method, atol=atol, rtol=rtol)
    L, _, _ = estimator(A, B, C, QN, RN, NN=NN, E=E, method=method, atol=atol, rtol=rtol)
    Ac = A - B @ K - L @ C + L @ D @ K
    n = A.shape[0]
    names = {
        "inputs": list(sys.output_labels),
        "outputs": list(sys.input_labels),
        "states": [f"xhat[{i}]" for i in range(n)],
    }
    return DescriptorStateSpace._from_arrays(
        Ac, L, -K, np.zeros((K.shape[0], L.shape[1])), E, sys.dt, check_regular=True, names=names
    )


# ------------------------------------------------------------------------------------------
# Riccati equations
# ------------------------------------------------------------------------------------------


def _riccati(kernel, A, B, Q, R, S, E, stabilizing, method, atol, rtol, what):
    if not stabilizing:
        raise ArgumentError(f"{what}: only the stabilizing solution is computed")
    B = as_matrix(B, "B")
    R = np.eye(B.shape[1]) if R is None else R
    sol = kernel(A, E, B, Q, R, S, atol=atol, rtol=rtol, method=method)
    return sol.X, sol.poles, sol.K


def care(A, B, Q, R=None, S=None, E=None, *, stabilizing=True, method=None, atol=None, rtol=None):
    """Generalized continuous-time algebraic Riccati equation, ``E`` possibly singular.

    python-control's ``care`` with the same arguments and results; a singular ``E`` is
    handled by the reduction of :mod:`descriptor.pencil.riccati`.  For nonsingular ``E``
    the stabilizing solution ``X`` of

    .. math::

        A^T X E + E^T X A - (E^T X B + S) R^{-1} (B^T X E + S^T) + Q = 0 .

    Parameters
    ----------
    A, B, Q : array_like
        ``n x n``, ``n x m``, ``n x n`` (``Q`` symmetric).
    R : array_like, optional
        ``m x m`` symmetric positive definite (default identity).
    S : array_like, optional
        ``n x m`` cross term (default 0).
    E : array_like, optional
        ``n x n``, possibly singular (default identity).
    stabilizing : bool, optional
        Only True (the stabilizing solution) is supported.
    method, atol, rtol
        As for :func:`lqr`.

    Returns
    -------
    X : (n, n) ndarray
        The solution; for singular ``E``, ``U1 Xr U1'`` from the reduced problem, so that
        the optimal cost of the associated LQ problem is ``(E x0)' X (E x0)``.
    L : ndarray
        The closed-loop finite eigenvalues (of ``(E, A - B G)``).
    G : (m, n) ndarray
        The gain (``R^{-1} (B' X E + S')`` for nonsingular ``E``).

    Raises
    ------
    RiccatiError
        No stabilizing solution (see :func:`lqr` for the reasons); ArgumentError for
        ``stabilizing=False``.

    References
    ----------
    W. F. Arnold and A. J. Laub, "Generalized eigenproblem algorithms and software for
    algebraic Riccati equations", Proc. IEEE 72 (1984) 1746-1754 (SLICOT SG02AD).
    D. J. Bender and A. J. Laub, IEEE Trans. Automat. Control 32 (1987) 672-688 (the
    reduction for singular ``E``).

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> X, L, G = ds.care([[0.0, 1.0], [1.0, 0.0]], [[0.0], [-1.0]], np.eye(2),
    ...                   E=np.diag([1.0, 0.0]))
    >>> X.round(12), L.round(12)
    (array([[1.41421356, 0.        ],
           [0.        , 0.        ]]), array([-1.41421356+0.j]))
    """
    return _riccati(generalized_care, A, B, Q, R, S, E, stabilizing, method, atol, rtol, "care")


def dare(A, B, Q, R, S=None, E=None, *, stabilizing=True, method=None, atol=None, rtol=None):
    """Generalized discrete-time algebraic Riccati equation, ``E`` possibly singular.

    python-control's ``dare``: for nonsingular ``E`` the stabilizing solution of

    .. math::

        A^T X A - E^T X E - (A^T X B + S)(R + B^T X B)^{-1}(B^T X A + S^T) + Q = 0,

    ``G = (R + B^T X B)^{-1}(B^T X A + S^T)``, ``L`` the eigenvalues of ``(E, A - B G)``;
    a singular ``E`` is handled by the reduction of :mod:`descriptor.pencil.riccati`.

    Parameters
    ----------
    A, B, Q, R : array_like
        ``n x n``, ``n x m``, ``n x n`` (``Q`` symmetric), ``m x m`` (symmetric positive
        definite).
    S : array_like, optional
        ``n x m`` cross term (default 0).
    E : array_like, optional
        ``n x n``, possibly singular (default identity).
    stabilizing : bool, optional
        Only True (the stabilizing solution) is supported.
    method, atol, rtol
        As for :func:`lqr`.

    Returns
    -------
    X : (n, n) ndarray
        The solution (for singular ``E`` as in :func:`care`).
    L : ndarray
        The closed-loop finite eigenvalues, inside the unit circle.
    G : (m, n) ndarray
        The gain.

    Raises
    ------
    RiccatiError
        No stabilizing solution (see :func:`lqr` for the reasons); ArgumentError for
        ``stabilizing=False``.

    References
    ----------
    W. F. Arnold and A. J. Laub, "Generalized eigenproblem algorithms and software for
    algebraic Riccati equations", Proc. IEEE 72 (1984) 1746-1754 (SLICOT SG02AD).
    D. J. Bender and A. J. Laub, IEEE Trans. Automat. Control 32 (1987) 672-688 (the
    reduction for singular ``E``).

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> X, L, G = ds.dare([[2.0]], [[1.0]], [[1.0]], [[1.0]])
    >>> bool(np.isclose(X[0, 0], 2 + np.sqrt(5)))
    True
    """
    return _riccati(generalized_dare, A, B, Q, R, S, E, stabilizing, method, atol, rtol, "dare")
