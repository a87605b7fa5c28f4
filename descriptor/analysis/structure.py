"""Structure, index, impulse-freeness and properness of a descriptor system.

Thin wrappers: the Kronecker structure of ``sE - A`` (:func:`descriptor.pencil.pencil_structure`)
and the one decision on the polynomial part of ``G`` (:mod:`descriptor.pencil.infinity`).
Tolerances follow :mod:`descriptor.analysis` (module notes).
"""

import numpy as np

from .._coerce import as_descriptor
from ..exceptions import SingularPencilError
from ..pencil import pencil_structure
from ..pencil._scaling import check_scaling, time_scale
from ..pencil.infinity import (
    InfinitePoleStructure,
    impulse_controllable,
    infinite_poles,
    polynomial_part,
)
from ..pencil.regularity import check_regular
from ..tolerance import rank_tolerance
from ._common import matrices, system_only

__all__ = [
    "structure",
    "index",
    "is_impulse_free",
    "is_proper",
    "InfinitePoleStructure",
    "infinite_pole_structure",
]


@system_only
def structure(sys, *, atol=None, rtol=None):
    """Kronecker structure of the pencil ``sE - A`` of a descriptor system.

    Parameters
    ----------
    sys : DescriptorStateSpace
        The system (a ``control.StateSpace`` or ``TransferFunction`` is converted).
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E`` (see :mod:`descriptor.tolerance`).

    Returns
    -------
    PencilStructure
        Finite poles (``finite_eigenvalues``), orders of the Jordan blocks at infinity
        (``infinite_divisors``), ``index``, ``n_finite``, ``n_impulsive`` and
        ``n_nondynamic`` (see :func:`descriptor.pencil.pencil_structure`).

    Raises
    ------
    ArgumentError
        ``sys`` is not a system, or a tolerance is invalid.

    Notes
    -----
    Each Jordan block of order ``h`` at infinity carries one non-dynamic mode and ``h - 1``
    impulsive modes (Verghese, Lévy and Kailath 1981); the index is the largest ``h`` (0
    when ``E`` is nonsingular).  A singular pencil is described, not refused.

    References
    ----------
    G. C. Verghese, B. C. Lévy and T. Kailath, IEEE Trans. Automat. Control 26 (1981)
    811-831.
    P. Van Dooren, "The computation of Kronecker's canonical form of a singular pencil",
    Linear Algebra Appl. 27 (1979) 103-140.

    Examples
    --------
    A chain ``x1 = x2'``, ``0 = x2 - u`` (``E`` nilpotent of order 2, ``A = I``) has no
    finite pole and one Jordan block of order 2 at infinity.

    >>> import numpy as np
    >>> import descriptor as ds
    >>> G = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]])   # G(s) = s
    >>> st = ds.structure(G)
    >>> st.n_finite, st.infinite_divisors, st.index, st.n_impulsive
    (0, (2,), 2, 1)
    """
    sys = as_descriptor(sys, "structure")
    A, _, _, _, E = matrices(sys)
    return pencil_structure(A, E, atol=atol, rtol=rtol)


@system_only
def index(sys, *, atol=None, rtol=None):
    """Index of a regular descriptor system: the largest order of a Jordan block at
    infinity of ``sE - A`` (0 when ``E`` is nonsingular).

    Parameters
    ----------
    sys : DescriptorStateSpace
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E``.

    Returns
    -------
    int

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold (the index is not defined).

    Notes
    -----
    This is the (differentiation) index of the differential-algebraic equation
    ``E x' = A x + B u``: the nilpotency index of ``N`` in the Weierstrass form
    ``P E Q = diag(I, N)``, ``P A Q = diag(J, I)``.  It is read off the orthogonal
    staircase reduction of :func:`structure`.

    References
    ----------
    L. Dai, *Singular Control Systems*, Springer 1989.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> E = np.diag([1.0, 0.0]); A = np.array([[-1.0, 0.0], [0.0, 1.0]])
    >>> ds.index(ds.dss(A, [[1], [1]], [[1, 1]], 0, E))
    1
    """
    st = structure(sys, atol=atol, rtol=rtol)
    if not st.regular:
        raise SingularPencilError(
            f"the index needs a regular pencil: sE - A is singular (normal rank "
            f"{st.normal_rank} < {st.shape[0]})",
            normal_rank=st.normal_rank,
            size=st.shape[0],
        )
    return int(st.index)


def is_impulse_free(sys, *, atol=None, rtol=None):
    """True when the system has no impulsive mode (index at most 1).

    Parameters
    ----------
    sys : DescriptorStateSpace
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E``.

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.

    Notes
    -----
    Impulse-free means ``deg det(sE - A) = rank E``, equivalently
    ``rank [[E, 0], [A, E]] = n + rank E``, equivalently (with the SVD
    ``E = U diag(S, 0) V^T`` and ``U2``, ``V2`` the trailing singular vectors)
    ``U2^T A V2`` nonsingular, which is the test used (Dai 1989; Verghese, Lévy and
    Kailath 1981).  It is a property of the pencil: the transfer matrix of a system that is
    not impulse-free may still be proper (see :func:`is_proper`).

    References
    ----------
    L. Dai, *Singular Control Systems*, Springer 1989.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> E = np.diag([1.0, 0.0]); A = np.array([[-1.0, 0.0], [0.0, 1.0]])
    >>> ds.is_impulse_free(ds.dss(A, [[1], [1]], [[1, 1]], 0, E))
    True
    >>> ds.is_impulse_free(ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]]))
    False
    """
    sys = as_descriptor(sys, "is_impulse_free")
    A, _, _, _, E = matrices(sys)
    # with the default tolerance in the time-normalized unit (A -> c A, exact), as every
    # rank decision on a pencil (see descriptor.tolerance)
    A = time_scale(A, E, atol, rtol) * A
    tol = rank_tolerance(A, E, atol=atol, rtol=rtol)
    check_scaling(A, E, tol, atol=atol, rtol=rtol, what="is_impulse_free")
    check_regular(A, E, tol, "is_impulse_free")
    return impulse_controllable(A, E, np.zeros((A.shape[0], 0)), tol)


def infinite_pole_structure(sys, *, atol=None, rtol=None):
    """Infinite poles of the realization and of the transfer matrix.

    Parameters
    ----------
    sys : DescriptorStateSpace
    atol, rtol : float, optional
        Tolerances of the rank decisions: one threshold over ``A, E`` and ``B, C`` scaled
        by powers of two to the norm of ``(A, E)`` (see :func:`is_proper`).

    Returns
    -------
    InfinitePoleStructure
        ``infinite_divisors`` of ``sE - A``, the ``pole_orders`` of the realization, the
        ``transfer_pole_orders`` of ``G`` and the derived ``proper`` and
        ``polynomial_degree``.

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.
    IllPosedError
        The finite and the infinite eigenvalues are not separated at the threshold, so the
        polynomial part of ``G`` is not determined by the data (see :func:`is_proper`).

    Notes
    -----
    A Jordan block of order ``h`` at infinity is an infinite pole of order ``h - 1`` of the
    realization (SLICOT AG08BD, Verghese, Van Dooren and Kailath 1979).  Whether ``G`` has
    poles at infinity, and the largest order (the degree of its polynomial part), is the
    decision of :func:`is_proper`, which :func:`descriptor.to_ss` and
    :func:`descriptor.to_tf` share.  The orders of the poles at infinity of ``G`` (its
    Smith-McMillan structure at infinity) are those of a realization that is controllable
    and observable at infinity: on the decoupled infinite subsystem ``(Ai, Ei, Bi,
    Ci + Cf R)`` of that decision, the generalized controllability staircase (Varga 1990) of
    ``[Bi, Ei - mu Ai]`` (``mu = 1/s``, ``Ai^{-1} Ei`` nilpotent) removes the infinite
    eigenvalues that ``B`` does not reach, and the same on the dual those that ``C`` does
    not see; the removed parts do not enter ``G``.  On such a realization, in Weierstrass
    coordinates with fast subsystem ``(N, B2, C2)``, ``(N, B2)`` is controllable and
    ``(N, C2)`` observable, so the polynomial part ``-sum_{k>=1} s^k C2 N^k B2`` of ``G``
    has the pole structure of ``mu C2 (mu I - N)^{-1} B2`` at ``mu = 0``: the Jordan
    structure of ``N`` lowered by one (Verghese, Van Dooren and Kailath 1979).  The
    largest order is the degree decided by :func:`is_proper`; where the Jordan structure
    of the reduced pencil (a further rank decision) differs from it at the threshold, the
    orders are capped at that degree and the largest is set to it.

    References
    ----------
    G. Verghese, P. Van Dooren and T. Kailath, "Properties of the system matrix of a
    generalized state-space system", Int. J. Control 30 (1979) 235-243.
    A. Varga, "Computation of irreducible generalized state-space realizations",
    Kybernetika 26 (1990) 89-106.
    A. Varga, DescriptorSystems.jl, ``isproper`` and ``gpoleinfo``.

    Examples
    --------
    ``G(s) = s`` (a chain of length 2) has one infinite pole of order 1; adding an
    impulsive mode that the input cannot reach does not change ``G``:

    >>> import numpy as np
    >>> import descriptor as ds
    >>> G = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]])
    >>> ds.infinite_pole_structure(G).transfer_pole_orders
    (1,)
    >>> E = np.eye(2, k=1); B = np.array([[1.0], [0.0]]); C = np.array([[1.0, 1.0]])
    >>> ips = ds.infinite_pole_structure(ds.dss(np.eye(2), B, C, 0, E))  # G(s) = -1
    >>> ips.pole_orders, ips.transfer_pole_orders, ips.proper
    ((1,), (), True)
    """
    sys = as_descriptor(sys, "infinite_pole_structure")
    A, B, C, _, E = matrices(sys)
    return infinite_poles(A, B, C, E, atol, rtol, "infinite_pole_structure")


def is_proper(sys, *, atol=None, rtol=None):
    """True when the transfer matrix ``G(s) = C (sE - A)^{-1} B + D`` is proper.

    Proper means bounded as ``s -> infinity`` (no polynomial part).  This is not the same
    as impulse-free (:func:`is_impulse_free`): impulsive modes that the input does not
    excite or the output does not see leave ``G`` proper.  It is the decision of
    :func:`descriptor.to_ss` (which succeeds exactly when this is True) and of the
    polynomial part kept by :func:`descriptor.to_tf`.

    Parameters
    ----------
    sys : DescriptorStateSpace
    atol, rtol : float, optional
        Tolerances: one threshold ``max(atol, rtol * max ||M||_1)`` over ``A, E`` and
        ``B, C`` scaled by powers of two to the norm of ``(A, E)`` (``D`` does not enter
        the polynomial part).

    Returns
    -------
    bool

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.
    IllPosedError
        (Higher index only.)  The finite and the infinite eigenvalues are not separated at
        the threshold (LAPACK's estimate of ``Dif[(Af, Ef), (Ai, Ei)]`` is at most
        ``tol``): a perturbation within the tolerance moves a finite eigenvalue of enormous
        modulus to infinity, so properness is not determined by the data.

    Notes
    -----
    *Threshold.*  ``B`` and ``C`` are first scaled by powers of two so that their norms
    are within a factor 2 of that of ``(A, E)``: exact, and ``G`` is only scaled by a
    constant, so the verdict does not depend on the units of the inputs and outputs.

    *Index <= 1* (``A22`` nonsingular in the SVD coordinates of ``E``): proper.

    *Higher index.*  ``G`` has a polynomial part exactly when an impulsive mode is both
    reachable and seen at infinity.  The orthogonal finite-first split
    ``Q^T (sE - A) Z = [[sEf - Af, sE12 - A12], [0, sEi - Ai]]`` (``Ai^{-1} Ei`` nilpotent)
    and the generalized Sylvester equation that removes the coupling (``R``, LAPACK
    ``tgsyl``) give the infinite subsystem ``(Ai, Ei, Bi, Ci + Cf R)``, whose polynomial
    part is that of ``G``; decisions on its output matrix use ``tol (1 + ||R||_2)``, the
    image of a perturbation of ``C`` of the size of the threshold.  For each entry
    ``(i, j)`` a controllability staircase of ``[b_j, Ei - mu Ai]`` (``mu = 1/s``) and one
    of the dual of its reachable part with ``c_i`` keep the part that is controllable and
    observable at infinity (Varga 1990).  Reached from one vector it is cyclic: a single
    Jordan block at infinity whose order ``h`` is its size, with ``c N^{h-1} b != 0`` on
    it, so the entry has a polynomial part of degree exactly ``h - 1`` (Verghese, Van
    Dooren and Kailath 1979).  No pencil made by the reductions is split again, so
    rounding cannot turn an infinite eigenvalue into a finite one.  Rank decisions on such
    Krylov-type staircases are ill-conditioned for small Markov parameters of long chains
    (a chain of order 3 whose coefficient of ``s^2`` is ``d`` has a last pivot of order
    ``d^3``), so each Markov parameter ``m_k = -Ci' N^k Ai^{-1} Bi`` of the decoupled
    infinite part is also compared with its first-order change under all perturbations
    of the data within the threshold: a coefficient that no such perturbation can remove
    is never dropped, whatever the staircase decided.  ``G`` is proper iff every entry has
    degree 0.

    References
    ----------
    A. Varga, "Computation of irreducible generalized state-space realizations",
    Kybernetika 26 (1990) 89-106; DescriptorSystems.jl ``isproper``.
    G. Verghese, P. Van Dooren and T. Kailath, Int. J. Control 30 (1979) 235-243.
    B. Kågström and P. Poromaa, "LAPACK-style algorithms and software for solving the
    generalized Sylvester equation and estimating the separation between regular matrix
    pairs", ACM Trans. Math. Software 22 (1996) 78-103.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> ds.is_proper(ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]]))  # s
    False
    >>> E = np.eye(2, k=1)
    >>> ds.is_proper(ds.dss(np.eye(2), [[1], [0]], [[1, 1]], 0, E))   # G(s) = -1
    True
    """
    sys = as_descriptor(sys, "is_proper")
    A, B, C, _, E = matrices(sys)
    return polynomial_part(A, B, C, E, atol=atol, rtol=rtol, what="is_proper").degree == 0
