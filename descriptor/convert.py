"""Conversions between descriptor systems, StateSpace and TransferFunction.

=================================  ==========================================================
function                           result
=================================  ==========================================================
:func:`tf_to_dss`                  exact descriptor realization of any (improper, MIMO)
                                   ``control.TransferFunction`` (also ``dss(tf)``)
:func:`to_ss`                      exactly equal ``control.StateSpace`` of a system with a
                                   proper transfer matrix; :class:`ImpulsiveSystemError`
                                   otherwise
:func:`to_tf`                      exactly equal (possibly improper) ``TransferFunction`` of
                                   any regular system
=================================  ==========================================================

Proper versus impulse-free
--------------------------
A system with index <= 1 (``deg det(sE - A) = rank E``) always has a proper transfer
matrix.  An index-2 (or higher) system can still have one, when its impulsive modes are
not reachable from the input or not seen by the output.  Whether ``G`` has a polynomial
part, and of which degree in each entry, is one decision shared with
:func:`descriptor.is_proper` and :func:`descriptor.infinite_pole_structure` (so
``is_proper(sys)`` is True exactly when :func:`to_ss` succeeds): orthogonal rank decisions
on the part of the system at infinity (controllability and observability staircases at
``mu = 1/s = 0``, see the Notes of :func:`descriptor.is_proper`), checked against the
first-order sensitivity of the coefficients to perturbations within the tolerance (no
coefficient is compared with a rounding-level threshold).  It never drops a polynomial
part that the data determine (SLICOT SB10JD, through ``slycot.sb10jd``, silently returns
``0`` for ``G(s) = s``).  Where the answer is not determined by the data at the tolerance
it says so: an :class:`ImpulsiveSystemError` whose message notes a decision close to the
threshold, an :class:`~descriptor.exceptions.IllConditionedWarning` from :func:`to_tf`
(which keeps the term), or an :class:`~descriptor.exceptions.IllPosedError` when finite
eigenvalues of enormous modulus cannot be separated from the infinite ones.

Tolerances
----------
One threshold per conversion, that of :func:`descriptor.is_proper`:
``rank_tolerance(A, E, B 2^kb, C 2^kc, atol=atol, rtol=rtol)``, where ``B`` and ``C`` are
first scaled by powers of two to the norm of ``(A, E)`` (exact; ``G`` is scaled by a
constant, so no exact rank changes): the decisions do not depend on the units of the
inputs and outputs.  Decisions on the effective output matrix of the decoupled infinite
part, ``Ci + Cf R``, use ``tol (1 + ||R||_2)``, the image of a perturbation of ``C`` of
the size of the threshold.
"""

import warnings

import numpy as np
import scipy.linalg as sla
from control import StateSpace, TransferFunction, ss, tf

from ._arithmetic import blkdiag
from ._coerce import as_descriptor, converted_names
from ._elimination import balanced_state_space, index1_state_space
from .exceptions import (
    ArgumentError,
    ComplexDataError,
    DimensionError,
    IllConditionedWarning,
    ImpulsiveSystemError,
)
from .pencil.infinity import DECISION_MARGIN, SIGNIFICANCE, polynomial_part
from .system import DescriptorStateSpace
from .tolerance import EPS

__all__ = ["tf_to_dss", "to_ss", "to_tf"]


# ---------------------------------------------------------------------- TF -> descriptor
def _coefficients(poly, what):
    c = np.atleast_1d(np.asarray(poly))
    if np.iscomplexobj(c):
        if np.any(np.imag(c) != 0):
            raise ComplexDataError(f"the transfer function has complex {what} coefficients")
        c = c.real
    c = np.trim_zeros(c.astype(float), "f")
    return c if c.size else np.zeros(1)


def _split_entry(num, den):
    """``num/den = q + r/den`` with ``deg r < deg den``; q ascending, r descending."""
    q, r = np.polydiv(num, den)
    r = np.trim_zeros(np.atleast_1d(r), "f")
    return q[::-1].copy(), (r if r.size else np.zeros(1))


def _polynomial_chain(P, by_rows):
    """Descriptor realization ``(A, B, C, D=0, E)`` of ``sum_{k>=1} P[k] s^k``.

    ``P`` has shape ``(d + 1, p, m)``; ``P[0]`` is ignored.  Column chains: for input
    ``j`` with degree ``d_j`` the block ``E_j`` is the ``(d_j + 1)``-square lower shift,
    ``A_j = I``, ``B_j = -e_0``, ``C_j = [0, P_1[:, j], ..., P_{d_j}[:, j]]``, since
    ``(s N - I)^{-1} (-e_0) = [1, s, ..., s^{d_j}]^T``.  Row chains are the dual.
    """
    if by_rows:
        A, B, C, D, E = _polynomial_chain(np.transpose(P, (0, 2, 1)), by_rows=False)
        return A.T, C.T, B.T, D.T, E.T
    _, p, m = P.shape
    blocks = []
    for j in range(m):
        nz = [k for k in range(1, P.shape[0]) if np.any(P[k, :, j] != 0)]
        if not nz:
            continue
        d = max(nz)
        N = np.eye(d + 1, k=-1)
        Bj = np.zeros((d + 1, m))
        Bj[0, j] = -1.0
        Cj = np.zeros((p, d + 1))
        Cj[:, 1:] = P[1 : d + 1, :, j].T
        blocks.append((np.eye(d + 1), Bj, Cj, N))
    nx = sum(b[0].shape[0] for b in blocks)
    A, E = np.zeros((nx, nx)), np.zeros((nx, nx))
    B, C = np.zeros((nx, m)), np.zeros((p, nx))
    k = 0
    for Aj, Bj, Cj, Nj in blocks:
        d = Aj.shape[0]
        A[k : k + d, k : k + d] = Aj
        E[k : k + d, k : k + d] = Nj
        B[k : k + d] = Bj
        C[:, k : k + d] = Cj
        k += d
    return A, B, C, np.zeros((p, m)), E


def _chain_size(P, axis):
    """Number of chain states when realizing by columns (axis=2) or rows (axis=1)."""
    size = 0
    for j in range(P.shape[axis]):
        block = np.take(P, j, axis=axis)
        nz = [k for k in range(1, P.shape[0]) if np.any(block[k] != 0)]
        size += (max(nz) + 1) if nz else 0
    return size


def tf_to_dss(sys):
    """Exact descriptor realization of a (possibly improper, MIMO) transfer function.

    Parameters
    ----------
    sys : control.TransferFunction

    Returns
    -------
    DescriptorStateSpace
        Same timebase and signal names as ``sys``; a non-generic name gets python-control's
        ``$converted`` suffix.

    Raises
    ------
    ComplexDataError
        Complex coefficients.
    ArgumentError
        ``sys`` is not a ``control.TransferFunction``.

    Notes
    -----
    Each entry is split as ``n_ij / d_ij = q_ij(s) + r_ij(s) / d_ij(s)``
    (``numpy.polydiv``).  The strictly proper part ``[r_ij / d_ij]`` is realized by
    python-control's ``ss`` (SLICOT TD04AD, a minimal realization of the common-row
    denominator form) with ``E = I``; the polynomial part
    ``P(s) = P_0 + P_1 s + ... + P_d s^d`` by ``P_0`` in ``D`` and nilpotent chains: one
    chain of length ``d_j + 1`` per input column (``d_j`` its degree), or per output row
    when that needs fewer states.  For a SISO ``s^d`` the chain has the minimal ``d + 1``
    states; for MIMO polynomial parts the realization is not always minimal (no
    irreducible-realization step), but it is exact.

    References
    ----------
    G. C. Verghese, P. Van Dooren, T. Kailath, "Properties of the system matrix of a
    generalized state-space system", Int. J. Control 30 (1979) 235-243.

    Examples
    --------
    >>> import control as ct
    >>> import descriptor as ds
    >>> s = ct.tf('s')
    >>> G = ds.tf_to_dss(s**2 + 1)
    >>> G.nstates, complex(G(2.0))
    (3, (5+0j))
    """
    if not isinstance(sys, TransferFunction):
        raise ArgumentError(f"tf_to_dss needs a control.TransferFunction, got {type(sys)}")
    p, m = sys.noutputs, sys.ninputs
    quotients = np.empty((p, m), dtype=object)
    rnum = [[None] * m for _ in range(p)]
    rden = [[None] * m for _ in range(p)]
    for i in range(p):
        for j in range(m):
            num = _coefficients(sys.num_array[i, j], "numerator")
            den = _coefficients(sys.den_array[i, j], "denominator")
            quotients[i, j], rnum[i][j] = _split_entry(num, den)
            rden[i][j] = den
    deg = max(q.size for q in quotients.flat) - 1
    P = np.zeros((deg + 1, p, m))
    for i in range(p):
        for j in range(m):
            q = quotients[i, j]
            P[: q.size, i, j] = q
    parts = []
    if any(np.any(rnum[i][j] != 0) for i in range(p) for j in range(m)):
        proper = ss(TransferFunction(rnum, rden, sys.dt))
        n = proper.nstates
        parts.append((proper.A, proper.B, proper.C, np.asarray(proper.D), np.eye(n)))
    if deg >= 1:
        by_rows = _chain_size(P, axis=1) < _chain_size(P, axis=2)
        parts.append(_polynomial_chain(P, by_rows))
    A = blkdiag(*(part[0] for part in parts))
    B = np.vstack([part[1] for part in parts]) if parts else np.zeros((0, m))
    C = np.hstack([part[2] for part in parts]) if parts else np.zeros((p, 0))
    D = P[0] + sum(part[3] for part in parts)
    E = blkdiag(*(part[4] for part in parts))
    names = converted_names(sys)
    names["states"] = None
    return DescriptorStateSpace._from_arrays(
        A, B, C, D, E, sys.dt, check_regular=False, names=names
    )


# ---------------------------------------------------------------------- descriptor -> SS / TF
def _laurent_coefficients(split, B, C, D):
    """Finite part, ``D0`` and polynomial coefficients from the finite-first split.

    With ``x = [xf; xi]`` in split coordinates (``B = [Bf; Bi]``, ``C = [Cf, Ci]``) and
    ``nu`` the nilpotency index of ``N = Ai^{-1} Ei`` (the largest Jordan block at infinity;
    ``N`` is exactly nilpotent, block strictly upper triangular): ``(sEi - Ai) xi = Bi u``
    gives ``xi = sum_{k<nu} xi_k s^k u``, ``xi_k = -N^k Ai^{-1} Bi`` (triangular solves with
    ``Ai``).  Then ``(sEf - Af) xf = r(s) u`` with ``r(s) = Bf - (sE12 - A12) xi(s)``, and
    the division ``r = (sEf - Af) p + q`` by the regular pencil (``p`` of degree
    ``nu - 1``: ``Ef p_{nu-1} = r_nu``, ``Ef p_{k-1} = r_k + Af p_k``; ``q = r_0 + Af p_0``)
    gives ``G = Cf (sEf - Af)^{-1} q + D_0 + sum_{k>=1} M_k s^k`` with
    ``D_0 = D + Cf p_0 + Ci xi_0`` and ``M_k = Cf p_k + Ci xi_k``.

    Returns ``(Af, Ef, q, Cf, D0, (M_1, ..., M_{nu-1}))``.
    """
    nf, n = split.n_finite, split.n
    nu = max(split.infinite_divisors, default=0)
    f, i = slice(0, nf), slice(nf, n)
    Af, Ef, A12, E12, Ai, Ei = split.Af, split.Ef, split.A12, split.E12, split.Ai, split.Ei
    Bf, Bi, Cf, Ci = B[f], B[i], C[:, f], C[:, i]
    if nu == 0:
        return Af, Ef, Bf, Cf, D.copy(), ()
    xi = [-sla.solve_triangular(Ai, Bi, check_finite=False)]
    for _ in range(1, nu):
        xi.append(sla.solve_triangular(Ai, Ei @ xi[-1], check_finite=False))
    r = [Bf + A12 @ xi[0]]
    r += [A12 @ xi[k] - E12 @ xi[k - 1] for k in range(1, nu)]
    r.append(-E12 @ xi[nu - 1])
    p = [None] * nu
    rhs = r[nu]
    for k in range(nu, 0, -1):
        p[k - 1] = sla.solve_triangular(Ef, rhs, check_finite=False)
        rhs = r[k - 1] + Af @ p[k - 1]
    D0 = D + Cf @ p[0] + Ci @ xi[0]
    coeffs = tuple(Cf @ p[k] + Ci @ xi[k] for k in range(1, nu))
    return Af, Ef, rhs, Cf, D0, coeffs  # rhs = q = r_0 + Af p_0


def _names_for(sys, **extra):
    names = converted_names(sys)
    names.pop("states", None)
    names.update(extra)
    return names


def to_ss(sys, *, atol=None, rtol=None):
    """Exactly equal ``control.StateSpace`` of a descriptor system with a proper ``G``.

    Parameters
    ----------
    sys : DescriptorStateSpace
    atol, rtol : float, optional
        Rank tolerances (see :mod:`descriptor.tolerance`): one threshold
        ``max(atol, rtol * max ||M||_1)`` over ``A, E`` and ``B, C`` scaled by powers of two
        to the norm of ``(A, E)``, for every rank decision.

    Returns
    -------
    control.StateSpace
        ``rank E`` states (index <= 1) or ``n_finite`` states (higher index with a proper
        transfer matrix); same timebase and signal names, a non-generic name gets the
        ``$converted`` suffix.  A system without inputs or without outputs has an empty
        transfer matrix and gives a ``StateSpace`` without states (python-control 0.10
        cannot store states without inputs or outputs).

    Raises
    ------
    ImpulsiveSystemError
        The transfer matrix has a nonzero polynomial part (``G`` improper): no
        state-space system has the same transfer matrix.  The message gives the degree
        and says when the decision is close to the threshold.
    SingularPencilError
        ``sE - A`` is singular at the threshold.
    IllPosedError
        (Higher index only.)  The finite and the infinite eigenvalues are not separated at
        the threshold (LAPACK's estimate of ``Dif[(Af, Ef), (Ai, Ei)]`` is at most ``tol``):
        properness cannot be decided.
    ArgumentError
        ``sys`` is not a ``DescriptorStateSpace``, ``StateSpace`` or ``TransferFunction``,
        or a bad ``atol``/``rtol``.

    Notes
    -----
    *Index <= 1* (``A22`` nonsingular in the SVD coordinates of ``E``): orthogonal
    elimination of the algebraic part, no inverse of a badly conditioned block beyond the
    one that defines the system.

    *Higher index.*  Whether ``G`` has a polynomial part is the decision of
    :func:`descriptor.is_proper` (see its Notes; this function raises exactly when that one
    returns False): on the orthogonal finite-first split
    ``Q^T (sE - A) Z = [[sEf - Af, sE12 - A12], [0, sEi - Ai]]``, decoupled by the
    generalized Sylvester equation (``R``), the controllability and observability
    staircases at ``mu = 1/s = 0`` of every entry of the infinite subsystem
    ``(Ai, Ei, Bi, Ci + Cf R)`` (Varga 1990; Verghese, Van Dooren and Kailath 1979), and a
    test of each Markov parameter at infinity against its first-order change under all
    perturbations of the data within the threshold (see ``SIGNIFICANCE``), so that a
    coefficient that no such perturbation can remove is never dropped.  The state-space
    data come from the split alone (all finite eigenvalues are kept) by triangular solves
    with ``Ai`` and ``Ef`` (see :func:`to_tf`), not from a Weierstrass form, so their
    accuracy does not depend on the condition of its transformations.

    References
    ----------
    A. Varga, "Computation of irreducible generalized state-space realizations",
    Kybernetika 26 (1990) 89-106.
    G. Verghese, P. Van Dooren and T. Kailath, "Properties of the system matrix of a
    generalized state-space system", Int. J. Control 30 (1979) 235-243.
    B. Kågström and P. Van Dooren, "A generalized state-space approach for the additive
    decomposition of a transfer matrix", Int. J. Numer. Linear Algebra Appl. 1 (1992)
    165-181.
    L. Dai, *Singular Control Systems*, LNCIS 118 (1989), Sec. 1.2 and 2.3.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> G = ds.dss([[-1, 1], [1, -2]], [[1], [0]], [[1, 0]], 0, [[1, 0], [0, 0]])
    >>> P = ds.to_ss(G)                     # index 1: 1 state
    >>> P.nstates, round(float(P.dcgain()), 12), round(float(G.dcgain()), 12)
    (1, 2.0, 2.0)
    >>> H = ds.dss(np.eye(2), [[1], [0]], [[1, 1]], 0, [[0, 1], [0, 0]])   # G(s) = -1
    >>> Q = ds.to_ss(H)                     # index 2, the impulsive mode is not excited
    >>> Q.nstates, round(float(Q.D[0, 0]), 12)
    (0, -1.0)
    """
    sys = as_descriptor(sys, "to_ss")
    names = _names_for(sys)
    if sys.nstates == 0 or sys.ninputs == 0 or sys.noutputs == 0:
        return StateSpace(
            np.zeros((0, 0)),
            np.zeros((0, sys.ninputs)),
            np.zeros((sys.noutputs, 0)),
            sys.D.copy(),
            sys.dt,
            **names,
        )
    A, B, C, D, E = sys._data()
    part = polynomial_part(A, B, C, E, atol=atol, rtol=rtol, what="to_ss")
    if part.degree:
        note = (
            part.closeness_text()
            if part.structural.max() > 0
            else (
                "; the rank decisions of the staircases judge it negligible at the "
                f"threshold, but its coefficients are at least {part.ratio:.3g} times larger "
                "than their change under any perturbation within the tolerance (small Markov "
                "parameters of a long chain at infinity), so it is not dropped"
            )
        )
        raise ImpulsiveSystemError(
            "the system is impulsive: its transfer matrix has a polynomial part of "
            f"degree {part.degree} (G is improper), so no StateSpace has the same "
            "transfer matrix; use to_tf() for an exact (improper) TransferFunction" + note
        )
    if part.elimination is not None:
        data = index1_state_space(part.elimination, A, B, C, D, E)
    else:
        Af, Ef, q, Cf, D0, _ = _laurent_coefficients(part.inf.user_split, part.inf.B, part.inf.C, D)
        data = balanced_state_space(Af, Ef, q, Cf, D0)
    return StateSpace(*data, sys.dt, remove_useless_states=False, **names)


def _flush_rounding(den, rho, rtol):
    """The denominator ``den`` (highest power first) with the coefficients that rounding
    alone can produce set to exact zeros.

    The polynomial is the characteristic polynomial of a state matrix of norm
    ``rho = ||A||_1``, whose eigenvalues are computed to about ``eps rho`` absolutely.  A
    perturbation of each root ``lambda_i`` by ``delta`` changes the coefficient of
    ``s^(d - k)`` by at most ``delta (d - k + 1) e_{k-1}(|lambda|)`` to first order
    (``e_{k-1}`` the elementary symmetric function of the moduli of the computed roots;
    the sum over ``i`` of ``e_{k-1}`` of the other roots), so
    ``|p_k| <= rtol rho (d - k + 1) e_{k-1}(|lambda|)`` is rounding: the coefficient is set to
    zero (an integrator computed as the pole ``5.6e-17`` of a polynomial of scale 1, which
    made a gain margin ``3e-17``).  The leading coefficient is never flushed.  ``A -> a A``
    (another unit of time) multiplies ``p_k``, ``rho`` and ``e_{k-1}`` by ``a^k``, ``a`` and
    ``a^(k-1)``: the decision is the same in every unit.  A genuine coefficient is flushed
    only if it is below what the eigenvalue errors of the matrix could make: a pole of
    modulus below about ``rtol rho`` (not resolved by any eigenvalue computation).
    """
    den = np.array(den, dtype=float)
    d = den.size - 1
    if not (rho > 0 and np.isfinite(rho) and rtol > 0) or d < 1 or den[0] == 0:
        return den
    roots = np.abs(np.roots(den))
    if not np.all(np.isfinite(roots)):
        return den
    # e_j(|lambda|), j = 0..d, from prod (s + |lambda_i|)
    sym = np.poly(-roots).real * abs(den[0])
    k = np.arange(1, d + 1)
    bound = rtol * rho * (d - k + 1) * sym[:-1]
    small = np.abs(den[1:]) <= bound
    den[1:][small] = 0.0
    return den


#: Default relative threshold of :func:`_flush_rounding`, in units of ``eps``: the
#: eigenvalue errors of a backward stable computation, ``eps ||A||`` with a small factor
#: (2: the slow pole of ``1/((s + 1e6)(s + 1e-9))``, at ``1e-15`` of the scale and computed
#: to 7 digits, is kept with a margin of 2; the integrator computed as ``5.6e-17`` of the
#: scale is flushed with a margin of 16).
FLUSH_EPS = 2.0


def _flush_rtol(atol, rtol):
    """The relative threshold of :func:`_flush_rounding`: the user's ``rtol`` when given
    (0 when only a positive ``atol`` is given), otherwise ``FLUSH_EPS * eps``."""
    if rtol is not None:
        return float(rtol)
    if atol is not None and float(atol) > 0:
        return 0.0
    return FLUSH_EPS * EPS


def _flushed_tf(T, rho, rtol):
    """``(num, den)`` lists of the entries of ``T``, the denominators after
    :func:`_flush_rounding` (the numerators as computed)."""
    p, m = T.noutputs, T.ninputs
    num = [[np.asarray(T.num_array[i, j], dtype=float) for j in range(m)] for i in range(p)]
    den = [[_flush_rounding(T.den_array[i, j], rho, rtol) for j in range(m)] for i in range(p)]
    return num, den


def _entry_tf(A, E, b, c, d, coeffs, dt, rtol=0.0):
    """Numerator and denominator (highest power first) of one entry; the denominator's
    coefficients that rounding alone can produce are exact zeros (:func:`_flush_rounding`)."""
    Ab, Bb, Cb, Db = balanced_state_space(A, E, b, c, d)
    if Ab.shape[0]:
        T = tf(StateSpace(Ab, Bb, Cb, Db, dt, remove_useless_states=False))
        ((num,),), ((den,),) = _flushed_tf(T, float(np.linalg.norm(Ab, 1)), rtol)
    else:
        num, den = np.array([float(Db[0, 0])]), np.ones(1)
    if coeffs:
        poly = np.array([float(c) for c in reversed(coeffs)] + [0.0])
        num = np.polyadd(num, np.polymul(den, poly))
    return num, den


def to_tf(sys, *, atol=None, rtol=None):
    """Exactly equal (possibly improper) ``control.TransferFunction`` of a regular system.

    Parameters
    ----------
    sys : DescriptorStateSpace
    atol, rtol : float, optional
        Rank tolerances (see :func:`to_ss`).

    Returns
    -------
    control.TransferFunction
        Same timebase and signal names; a non-generic name gets ``$converted``.

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.
    IllPosedError
        The finite and the infinite eigenvalues are not separated at the threshold (see
        :func:`to_ss`).
    DimensionError
        The system has no inputs or no outputs (python-control has no empty
        ``TransferFunction``).
    ArgumentError
        ``sys`` is not a ``DescriptorStateSpace``, ``StateSpace`` or ``TransferFunction``,
        or a bad ``atol``/``rtol``.

    Warns
    -----
    IllConditionedWarning
        A polynomial term rests on a rank decision within ``DECISION_MARGIN`` of the
        threshold (it may be rounding noise; it is kept, never dropped), or the staircase
        judged negligible a term whose coefficient is only moderately (at most
        ``DECISION_MARGIN * SIGNIFICANCE`` times) above its sensitivity (it is kept).

    Notes
    -----
    ``G = Cf (sEf - Af)^{-1} q + D_0 + sum_{k>=1} M_k s^k``.  For index <= 1 ``G`` is
    ``tf(to_ss(sys))``.  Otherwise, in the coordinates of the orthogonal finite-first
    split ``[[sEf - Af, sE12 - A12], [0, sEi - Ai]]`` with ``N = Ai^{-1} Ei`` nilpotent of
    index ``nu``: the infinite state is ``xi = -sum_{k<nu} N^k Ai^{-1} Bi s^k u``; the exact
    division of ``r(s) = Bf - (sE12 - A12) xi(s)`` by ``sEf - Af`` (triangular solves
    with ``Ef``), ``r = (sEf - Af) p + q``, gives ``M_k = Cf p_k + Ci xi_k`` and
    ``D_0 = D + Cf p_0 + Ci xi_0``.  Entry ``(i, j)`` keeps its coefficients up to the
    degree decided for it (the staircase order ``h_ij - 1``, raised to the last
    coefficient that no perturbation within the tolerance can remove; see
    :func:`descriptor.is_proper`);
    the higher ones are rounding errors of coefficients that vanish at the tolerance.
    The strictly proper parts are converted by python-control (SLICOT TB04AD), on the
    balanced state matrix of norm ``rho``; a coefficient ``p_k`` of a denominator (of
    ``s^(d - k)``) that eigenvalue errors of size ``2 eps rho`` could produce,
    ``|p_k| <= 2 eps rho (d - k + 1) e_{k-1}(|lambda|)`` with the moduli of its computed
    roots, is set to an exact zero (an integrator computed as a pole at ``5.6e-17`` would
    make a gain margin ``3e-17``; the test is the same in every time unit).  A genuine pole
    of modulus below about ``2 eps rho``, which a normwise backward stable eigenvalue
    computation does not resolve, is lost with it; an explicit ``rtol`` replaces ``2 eps``
    (``atol`` alone: no flush).

    References
    ----------
    A. Varga, Kybernetika 26 (1990) 89-106; G. Verghese, P. Van Dooren and T. Kailath,
    Int. J. Control 30 (1979) 235-243.

    Examples
    --------
    >>> import descriptor as ds
    >>> G = ds.dss([[1, 0], [0, 1]], [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]])
    >>> T = ds.to_tf(G)                     # G(s) = s
    >>> [float(c) for c in T.num_array[0, 0]], [float(c) for c in T.den_array[0, 0]]
    ([1.0, 0.0], [1.0])
    """
    sys = as_descriptor(sys, "to_tf")
    names = _names_for(sys)
    p, m = sys.shape
    if p == 0 or m == 0:
        raise DimensionError(
            f"to_tf: the system has {m} inputs and {p} outputs, so its transfer matrix is "
            "empty, and control.TransferFunction cannot hold an empty matrix"
        )
    if sys.nstates == 0:
        data = (np.zeros((0, 0)), np.zeros((0, m)), np.zeros((p, 0)), sys.D.copy())
        return TransferFunction(tf(StateSpace(*data, sys.dt)), **names)
    A, B, C, D, E = sys._data()
    part = polynomial_part(A, B, C, E, atol=atol, rtol=rtol, what="to_tf")
    flush = _flush_rtol(atol, rtol)
    if part.elimination is not None:
        data = index1_state_space(part.elimination, A, B, C, D, E)
        result = tf(StateSpace(*data, sys.dt, remove_useless_states=False))
        rho = float(np.linalg.norm(data[0], 1)) if data[0].size else 0.0
        num, den = _flushed_tf(result, rho, flush)
        return TransferFunction(num, den, sys.dt, **names)
    Af, Ef, q, Cf, D0, coeffs = _laurent_coefficients(
        part.inf.user_split, part.inf.B, part.inf.C, D
    )
    if part.closeness_text():
        warnings.warn(
            f"to_tf: the polynomial part (degree {int(part.structural.max())}) is close to "
            f"the rank threshold{part.closeness_text()}",
            IllConditionedWarning,
            stacklevel=2,
        )
    if part.kept_by_coefficients and part.ratio <= DECISION_MARGIN * SIGNIFICANCE:
        warnings.warn(
            "to_tf: the rank decisions of the staircases judge polynomial terms of degree "
            f"up to {int(part.significant.max())} negligible at the threshold, but their "
            f"coefficients are at least {part.ratio:.3g} times larger than their change "
            "under any perturbation within the tolerance; they are kept (an ill-conditioned "
            "rank decision, e.g. small Markov parameters of a long chain at infinity)",
            IllConditionedWarning,
            stacklevel=2,
        )
    num = [[None] * m for _ in range(p)]
    den = [[None] * m for _ in range(p)]
    for i in range(p):
        for j in range(m):
            degree = int(part.degrees[i, j])
            entry = [float(M[i, j]) for M in coeffs[:degree]]
            num[i][j], den[i][j] = _entry_tf(
                Af, Ef, q[:, [j]], Cf[[i]], D0[[i]][:, [j]], entry, sys.dt, flush
            )
    return TransferFunction(num, den, sys.dt, **names)
