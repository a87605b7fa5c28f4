"""Controllability and observability notions of a descriptor system (R-, impulse, C-
controllability, stabilizability and their duals).

Thin wrappers of :mod:`descriptor.pencil.controllability` (the uncontrollable finite modes)
and :mod:`descriptor.pencil.infinity` (the rank tests at infinity); observability is decided
on the dual ``(A^T, E^T, C^T)`` with the threshold of the original data ``A, E, C``.
With the default tolerance every decision is made in the time-normalized unit (``A``
multiplied by the power of two ``c = ||E||_1 / ||A||_1``) with ``B`` (``C``) brought to
the same scale by a power of two, so that no verdict depends on the units of time, inputs
or outputs (see :func:`descriptor.analysis._common.prepare_ctrb`).
"""

import numpy as np

from ..pencil.infinity import impulse_controllable, rank_EB
from ._common import check_offset, is_discrete, mode_floor, prepare_ctrb, unstable_mask

__all__ = [
    "is_r_controllable",
    "is_impulse_controllable",
    "is_c_controllable",
    "is_stabilizable",
    "is_r_observable",
    "is_impulse_observable",
    "is_c_observable",
    "is_detectable",
]


def is_r_controllable(sys, *, atol=None, rtol=None):
    """True when every finite mode is controllable: ``rank [sE - A, B] = n`` for all
    finite ``s`` (R-controllability, controllability within the reachable set).

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, B``.

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold (the message gives the normal rank).

    Notes
    -----
    R-controllability (Yip and Sincovec 1981; Dai 1989) is the controllability of the slow
    subsystem ``(J, B1)`` of the Weierstrass form.  For regular ``sE - A`` the
    ``n x (n + m)`` pencil ``[sE - A, B]`` has full normal rank ``n``, and its finite
    eigenvalues, with their multiplicities, are the points where its rank drops: the
    input-decoupling zeros (Rosenbrock 1970; Van Dooren 1981), i.e. the uncontrollable
    finite modes.  They are computed by the orthogonal staircase reduction of
    :func:`descriptor.pencil.kronecker_like_form` after the infinite part of ``sE - A`` has
    been deflated by the orthogonal finite/infinite split (``sEi - Ai`` is unimodular, so
    the finite zeros of ``[sE - A, B]`` are those of ``[sEf - Af, Bf]``).  R-controllable
    means there is none.

    The rounding noise of a staircase grows along the controllability chain (like
    ``(||A|| / sigma)^k`` over ``k`` steps with pivots ``sigma``), so a genuine small pivot
    early in the chain can hide an uncontrollable mode from the later rank decisions.  The
    definition is therefore also applied directly: an eigenvalue ``lambda`` of the part
    that the staircase found controllable, with left eigenvector ``y``, is marked
    uncontrollable when ``||y^H [A1 - lambda E1, B1]|| <= tol ||y||`` (``tol`` scaled by
    ``max(1, (||A1||_1 + |lambda| ||E1||_1) / s)``, ``s`` the data scale of ``tol``), which implies
    ``sigma_min [A1 - lambda E1, B1] <= tol``; the marked modes are split off by an ordered
    generalized Schur form.  Each test errs only towards "controllable" (the direct test misses
    defective, ill-conditioned modes that the staircase finds), so their union is
    reported.  The same computation gives the modes that :func:`descriptor.place` and
    :func:`descriptor.place_pd` keep, so the design functions and the reports never
    disagree.  For long single-input chains (6 to 10 states) ending in a defective
    uncontrollable mode, random tests needed up to 10 times the default threshold, while
    the nonzero ranks stayed more than ``1e6`` times above it; if a verdict matters, check
    that it does not change with a larger ``rtol``.

    References
    ----------
    E. L. Yip and R. F. Sincovec, IEEE Trans. Automat. Control 26 (1981) 702-707.
    H. H. Rosenbrock, *State-space and Multivariable Theory*, Nelson 1970.
    P. Van Dooren, "The generalized eigenstructure problem in linear system theory",
    IEEE Trans. Automat. Control 26 (1981) 111-129.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> A = np.diag([-1.0, -2.0, 1.0]); E = np.diag([1.0, 1.0, 0.0])
    >>> B = np.array([[1.0], [0.0], [1.0]])          # the mode -2 is not reached
    >>> sys = ds.dss(A, B, np.ones((1, 3)), 0, E)
    >>> ds.is_r_controllable(sys), ds.is_impulse_controllable(sys)
    (False, True)
    """
    return prepare_ctrb(sys, atol, rtol, "is_r_controllable").modes("is_r_controllable").size == 0


def is_impulse_controllable(sys, *, atol=None, rtol=None):
    """True when the system is impulse controllable.

    Impulse controllable: from every initial state an admissible input makes the state
    response free of impulses (Cobb 1984; Dai 1989).

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, B``.

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.

    Notes
    -----
    The rank test is ``rank [[E, 0, 0], [A, E, B]] = n + rank E``, equivalently
    ``rank [E, A S_inf, B] = n`` with ``S_inf`` a basis of ``ker E`` (Dai 1989; Ishihara and
    Terra 2001).  With the SVD ``E = U diag(S, 0) V^T`` and ``U2``, ``V2`` the trailing
    singular vectors, the big matrix is orthogonally equivalent to
    ``diag(S, S, [U2^T A V2, U2^T B])`` up to eliminations, so the test used is
    ``rank [U2^T A V2, U2^T B] = n - rank E``: one SVD of ``E`` and one of an
    ``(n - r) x (n - r + m)`` matrix.  In Weierstrass coordinates it reads
    ``ker N + Im [B2, N B2, ...] = R^{n2}``.  Equivalently, every Jordan block at infinity
    of the pencil ``[sE - A, B]`` has order 1.  For regular square systems it is also
    equivalent to the existence of a state feedback ``u = -K x + v`` with an impulse-free
    closed loop (Ishihara and Terra 2001).

    References
    ----------
    D. Cobb, IEEE Trans. Automat. Control 29 (1984) 1076-1082.
    L. Dai, *Singular Control Systems*, Springer 1989.
    J. Y. Ishihara and M. H. Terra, IEEE Trans. Automat. Control 46 (2001) 991-994.

    Examples
    --------
    The chain ``E = [[0, 1], [0, 0]]``, ``A = I``: an input on the second equation reaches
    the impulsive mode, one on the first does not.

    >>> import numpy as np
    >>> import descriptor as ds
    >>> E = np.eye(2, k=1); C = np.ones((1, 2))
    >>> ds.is_impulse_controllable(ds.dss(np.eye(2), [[0], [1]], C, 0, E))
    True
    >>> ds.is_impulse_controllable(ds.dss(np.eye(2), [[1], [0]], C, 0, E))
    False
    """
    p = prepare_ctrb(sys, atol, rtol, "is_impulse_controllable", check=True)
    return impulse_controllable(p.A, p.E, p.B, p.tol)


def is_c_controllable(sys, *, atol=None, rtol=None):
    """True when the system is completely (C-) controllable.

    C-controllable: R-controllable and ``rank [E, B] = n`` (Yip and Sincovec 1981), i.e.
    every state can be reached from every consistent initial state; equivalently both the
    slow subsystem ``(J, B1)`` and the fast subsystem ``(N, B2)`` of the Weierstrass form
    are controllable.

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, B``.

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.

    Notes
    -----
    ``rank [E, B] = n`` implies impulse controllability.  It is necessary and sufficient
    for a derivative feedback ``Kd`` with ``E + B Kd`` nonsingular, so C-controllability is
    the condition for placing all ``n`` closed-loop poles by PD feedback.

    References
    ----------
    E. L. Yip and R. F. Sincovec, IEEE Trans. Automat. Control 26 (1981) 702-707.
    L. Dai, *Singular Control Systems*, Springer 1989.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> E = np.eye(2, k=1); C = np.ones((1, 2))
    >>> ds.is_c_controllable(ds.dss(np.eye(2), [[0], [1]], C, 0, E))   # rank [E, B] = 2
    True
    """
    p = prepare_ctrb(sys, atol, rtol, "is_c_controllable")
    if p.modes("is_c_controllable").size:
        return False
    return rank_EB(p.E, p.B, p.tol) == p.A.shape[0]


def is_stabilizable(sys, *, atol=None, rtol=None, offset=None):
    """True when a state feedback can make the system stable and impulse-free.

    Descriptor stabilizability (Dai 1989): every uncontrollable finite mode is stable and
    the system is impulse controllable; then a proportional feedback ``u = -K x + v`` makes
    the closed loop regular, impulse-free and stable.

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system, continuous or discrete time.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, B``.
    offset : float, optional
        Stability-boundary offset ``beta``, absolute when given: a mode is stable when
        ``Re lambda < -beta`` (continuous time) or ``|lambda| < 1 - beta`` (discrete
        time), as DescriptorSystems.jl.  The default is relative in continuous time, so
        that the verdict does not depend on the time unit: stable when
        ``Re lambda < -(sqrt(eps) |lambda| + f)``, ``f = 100 n eps ||A|| / ||E||`` the
        eigenvalue resolution of the problem (both terms scale with ``A -> a A``); in
        discrete time ``beta = sqrt(eps)``.  Modes on the boundary (``Re lambda = 0``,
        ``|lambda| = 1``) are unstable, and so are those within the offset of it, whose
        computed location cannot decide the side.

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.
    ArgumentError
        ``offset`` negative or not a number.

    Notes
    -----
    The uncontrollable finite modes are the finite eigenvalues of ``[sE - A, B]`` (see
    :func:`is_r_controllable`); the condition is ``rank [sE - A, B] = n`` on the closed
    unstable region together with impulse controllability.  For a discrete-time system
    the impulse condition is the same rank test on the non-causal modes.

    References
    ----------
    L. Dai, *Singular Control Systems*, Springer 1989.
    A. Varga, DescriptorSystems.jl, ``isstable`` (the boundary offset).

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> A = np.diag([1.0, -2.0]); B = np.array([[1.0], [0.0]]); C = np.ones((1, 2))
    >>> ds.is_stabilizable(ds.dss(A, B, C, 0, np.eye(2)))     # the mode -2 is stable
    True
    >>> A = np.diag([-1.0, 0.0])                               # an uncontrollable integrator
    >>> ds.is_stabilizable(ds.dss(A, B, C, 0, np.eye(2)))
    False
    """
    offset = check_offset(offset)
    p = prepare_ctrb(sys, atol, rtol, "is_stabilizable")
    modes = p.modes("is_stabilizable")
    if np.any(unstable_mask(modes, is_discrete(p.sys), offset, mode_floor(p.user_A, p.E))):
        return False
    return impulse_controllable(p.A, p.E, p.B, p.tol)


def is_r_observable(sys, *, atol=None, rtol=None):
    """True when every finite mode is observable: ``rank [sE - A; C] = n`` for all finite
    ``s`` (the dual of :func:`is_r_controllable`).

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, C``.

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.

    Notes
    -----
    The unobservable finite modes are the finite eigenvalues of the ``(n + p) x n`` pencil
    ``[sE - A; C]``, the output-decoupling zeros; they are computed on the transposed
    pencil ``[sE^T - A^T, C^T]`` with the threshold of the data ``A, E, C``.

    References
    ----------
    E. L. Yip and R. F. Sincovec, IEEE Trans. Automat. Control 26 (1981) 702-707.
    D. Cobb, IEEE Trans. Automat. Control 29 (1984) 1076-1082 (duality).

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> A = np.diag([-1.0, -2.0]); C = np.array([[1.0, 0.0]])   # -2 is not seen
    >>> ds.is_r_observable(ds.dss(A, np.ones((2, 1)), C, 0, np.eye(2)))
    False
    """
    p = prepare_ctrb(sys, atol, rtol, "is_r_observable", dual=True)
    return p.modes("is_r_observable").size == 0


def is_impulse_observable(sys, *, atol=None, rtol=None):
    """True when the system is impulse observable (the dual of
    :func:`is_impulse_controllable`): every impulsive behaviour of the state shows in the
    output.

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, C``.

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.

    Notes
    -----
    The rank test is ``rank [[E, A], [0, E], [0, C]] = n + rank E``, equivalently
    ``rank [E; T_inf^T A; C] = n`` with ``T_inf`` a basis of ``ker E^T``; it is decided as
    ``rank [U2^T A V2; C V2] = n - rank E`` in the SVD coordinates of ``E`` (Dai 1989;
    Ishihara and Terra 2001).

    References
    ----------
    D. Cobb, IEEE Trans. Automat. Control 29 (1984) 1076-1082.
    J. Y. Ishihara and M. H. Terra, IEEE Trans. Automat. Control 46 (2001) 991-994.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> E = np.eye(2, k=1); B = np.ones((2, 1))
    >>> ds.is_impulse_observable(ds.dss(np.eye(2), B, [[1, 0]], 0, E))
    True
    >>> ds.is_impulse_observable(ds.dss(np.eye(2), B, [[0, 1]], 0, E))
    False
    """
    p = prepare_ctrb(sys, atol, rtol, "is_impulse_observable", dual=True, check=True)
    return impulse_controllable(p.A, p.E, p.B, p.tol)


def is_c_observable(sys, *, atol=None, rtol=None):
    """True when the system is completely (C-) observable: R-observable and
    ``rank [E; C] = n`` (the dual of :func:`is_c_controllable`).

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, C``.

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.

    Notes
    -----
    Equivalently both ``(J, C1)`` and ``(N, C2)`` of the Weierstrass form are observable;
    ``rank [E; C] = n`` implies impulse observability.

    References
    ----------
    E. L. Yip and R. F. Sincovec, IEEE Trans. Automat. Control 26 (1981) 702-707.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> E = np.eye(2, k=1); B = np.ones((2, 1))
    >>> ds.is_c_observable(ds.dss(np.eye(2), B, [[1, 0]], 0, E))
    True
    """
    p = prepare_ctrb(sys, atol, rtol, "is_c_observable", dual=True)
    if p.modes("is_c_observable").size:
        return False
    return rank_EB(p.E, p.B, p.tol) == p.A.shape[0]


def is_detectable(sys, *, atol=None, rtol=None, offset=None):
    """True when every unobservable finite mode is stable and the system is impulse
    observable (the dual of :func:`is_stabilizable`): an observer with an impulse-free,
    stable error dynamics exists.

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system, continuous or discrete time.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, C``.
    offset : float, optional
        Stability-boundary offset (see :func:`is_stabilizable`: absolute when given, the
        relative default otherwise).

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.
    ArgumentError
        ``offset`` negative or not a number.

    Notes
    -----
    The unobservable finite modes are the finite eigenvalues of ``[sE - A; C]``.

    References
    ----------
    L. Dai, *Singular Control Systems*, Springer 1989.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> A = np.diag([-1.0, 2.0]); C = np.array([[1.0, 0.0]])   # 2 is unstable, unseen
    >>> ds.is_detectable(ds.dss(A, np.ones((2, 1)), C, 0, np.eye(2)))
    False
    """
    offset = check_offset(offset)
    p = prepare_ctrb(sys, atol, rtol, "is_detectable", dual=True)
    modes = p.modes("is_detectable")
    if np.any(unstable_mask(modes, is_discrete(p.sys), offset, mode_floor(p.user_A, p.E))):
        return False
    return impulse_controllable(p.A, p.E, p.B, p.tol)
