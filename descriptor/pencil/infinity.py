"""Rank tests at infinity and the one decision on the polynomial part of a transfer matrix
(shared kernels on matrices).

* :func:`infinite_structure` -- the rank decisions at infinity of ``(A, E, B)`` with one
  threshold: ``rank E``, ``rank [E, B]``, impulse controllability
  (:func:`impulse_controllable`) and the condition of an impulse-free PD design; used by the
  reports of :mod:`descriptor.analysis` and by :mod:`descriptor.design`.
* :func:`polynomial_part` -- the one decision on the polynomial part of
  ``G = C (sE - A)^{-1} B + D`` (:class:`PolynomialPart`, with the decoupled infinite part
  :class:`AtInfinity`), shared by :func:`descriptor.is_proper`,
  :func:`descriptor.infinite_pole_structure`, :func:`descriptor.to_ss` and
  :func:`descriptor.to_tf`, with its constants :data:`DECISION_MARGIN` and
  :data:`SIGNIFICANCE`; :func:`infinite_poles` gives the
  :class:`InfinitePoleStructure` of that decision.

These functions take matrices and thresholds (see :mod:`descriptor.tolerance`); they are
shared with the system layer (listed in ``__all__``) but are not part of the public API of
:mod:`descriptor.pencil`.

References
----------
G. Verghese, P. Van Dooren and T. Kailath, "Properties of the system matrix of a
generalized state-space system", Int. J. Control 30 (1979) 235-243.
A. Varga, "Computation of irreducible generalized state-space realizations", Kybernetika
26 (1990) 89-106.
B. Kågström and P. Poromaa, "LAPACK-style algorithms and software for solving the
generalized Sylvester equation and estimating the separation between regular matrix
pairs", ACM Trans. Math. Software 22 (1996) 78-103.
"""

from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg as sla

from .._elimination import eliminate_index1
from ..exceptions import IllPosedError, SingularPencilError
from ..tolerance import (
    left_null_space,
    null_space,
    numerical_rank,
    rank_tolerance,
    svd,
    svd_values,
)
from ._scaling import check_scaling, time_scale
from ._staircase import count_above, svd_full
from .controllability import DECISION_MARGIN, Decisions, controllable_part
from .decisions import decide
from .decouple import sylvester_decouple
from .regularity import needs_regular_error
from .split import finite_infinite_split
from .weierstrass import real_qz

__all__ = [
    "InfiniteStructure",
    "infinite_structure",
    "impulse_controllable",
    "rank_EB",
    "DECISION_MARGIN",
    "SIGNIFICANCE",
    "AtInfinity",
    "PolynomialPart",
    "polynomial_part",
    "InfinitePoleStructure",
    "infinite_poles",
]


def _e_null_bases(E, tol, log=None):
    """``(r, U2, V2)``: the rank of ``E`` and orthonormal bases of its left and right null
    spaces (the trailing singular vectors); the decision is appended to ``log``."""
    U, s, Vt = svd_full(E)
    r = _rank(s, tol, log, "rank E")
    return r, U[:, r:], Vt[r:].T


def _rank(s, tol, log, stage):
    """Number of the singular values ``s`` above ``tol``, recorded in ``log`` (a list)."""
    if log is None:
        return count_above(s, tol)
    r, dec = decide(s, tol, stage, 0)
    log.append(dec)
    return r


def _matrix_rank(M, tol, log, stage):
    return _rank(svd_values(M), tol, log, stage) if M.size else 0


def impulse_controllable(A, E, B, tol, log=None):
    """``rank [U2' A V2, U2' B] == n - rank E`` (U2, V2 null bases of E' and E)."""
    n = A.shape[0]
    if n == 0:
        return True
    r, U2, V2 = _e_null_bases(E, tol, log)
    if r == n:
        return True
    M = np.hstack([U2.T @ A @ V2, U2.T @ B])
    return _matrix_rank(M, tol, log, "impulse controllability [U2' A V2, U2' B]") == n - r


def rank_EB(E, B, tol, log=None):
    return _matrix_rank(np.hstack([E, B]), tol, log, "rank [E, B]") if E.shape[0] else 0


@dataclass(frozen=True)
class InfiniteStructure:
    """Rank decisions at infinity of ``(A, E, B)`` with one threshold (result of
    :func:`infinite_structure`).

    ``impulse_controllable``: ``rank [U2' A V2, U2' B] = n - rank E``.  ``pd_index_one``:
    ``rank [E, B, A S_EB] = n`` with ``S_EB`` a basis of ``{x : E x in Im B}``, the condition
    for a PD feedback with an impulse-free closed loop and ``rank [E, B]`` finite poles
    (:func:`descriptor.place_pd`).  ``decisions``: the rank decisions
    (:class:`~descriptor.pencil.decisions.RankDecision`).
    """

    rank_E: int
    rank_EB: int
    impulse_controllable: bool
    pd_index_one: bool
    decisions: tuple = ()


def infinite_structure(A, E, B, tol):
    """The :class:`InfiniteStructure` of ``(A, E, B)`` (used by the reports and design)."""
    n = A.shape[0]
    log = []
    r_EB = rank_EB(E, B, tol, log)
    if r_EB == n:
        pd1 = True  # S_EB adds nothing: [E, B] alone has rank n
    else:
        S_EB = null_space(left_null_space(B, tol).T @ E, tol)
        M = np.hstack([E, B, A @ S_EB])
        pd1 = _matrix_rank(M, tol, log, "impulse-free PD [E, B, A S_EB]") == n
    impulse = impulse_controllable(A, E, B, tol, log)  # records rank E first
    return InfiniteStructure(
        rank_E=_rank_E(E, tol),
        rank_EB=r_EB,
        impulse_controllable=bool(impulse),
        pd_index_one=bool(pd1),
        decisions=tuple(log),
    )


def _rank_E(E, tol):
    return numerical_rank(E, tol) if E.size else 0


# --------------------------------------------------------------------------------------------
# the polynomial part of G: the one properness decision (is_proper, infinite_pole_structure,
# to_ss, to_tf)
# --------------------------------------------------------------------------------------------

#: A Markov parameter at infinity more than ``SIGNIFICANCE`` times larger than its
#: first-order change under perturbations within the tolerance is kept even when a rank
#: decision of the staircases judged its part negligible (see
#: ``AtInfinity.significant_degrees``): a polynomial term is never dropped on such
#: evidence.
SIGNIFICANCE = 10.0


def _io_scaling(A, E, B, C):
    """Exponents ``kb, kc`` with ``||B 2^kb||_1`` and ``||C 2^kc||_1`` in ``(s/2, s]``.

    ``s = max(||A||_1, ||E||_1)``.  Scaling ``B`` and ``C`` by powers of two is exact and
    scales ``G`` by a constant, so it changes no rank decision of exact arithmetic; it
    makes the decisions independent of the units of the inputs and outputs.
    """
    scale = max(np.linalg.norm(A, 1), np.linalg.norm(E, 1))

    def exponent(M):
        norm = np.linalg.norm(M, 1) if M.size else 0.0
        if norm == 0.0 or scale == 0.0:
            return 0
        return int(np.floor(np.log2(scale / norm)))

    return exponent(B), exponent(C)


def _entry_orders(Ei, Ai, Bi, Ci, tol, b_tol, c_tol):
    """Orders ``h_ij`` of the parts of ``(Ai, Ei)`` reached by ``Bi[:, j]`` and seen by
    ``Ci[i]``, and the ``Decisions`` of each entry (``decisions[i][j]``).

    For each input column, the controllability staircase of ``[b_j, Ei - mu Ai]`` (first
    step at ``b_tol``), then the same staircase on the dual of the reached part with all
    the outputs (first step at ``c_tol``): what is left, of order ``h_j``, is reached by
    ``b_j`` and seen by ``Ci``.  On it, for each output row, the dual staircase with
    ``c_i`` alone leaves the order ``h_ij <= h_j``.  No split or rank decision on a reduced
    pencil follows, so rounding in the reduced ``E11`` cannot turn an infinite eigenvalue
    into a finite one; and an entry is decided within the part its column reaches and
    all outputs see, so no entry's order exceeds that of its column.
    """
    p, m = Ci.shape[0], Bi.shape[1]
    orders = np.zeros((p, m), dtype=int)
    decisions = [[None] * m for _ in range(p)]
    for j in range(m):
        dc = Decisions(tol)
        Ec, Ac, _, Cc = controllable_part(Ei, Ai, Bi[:, [j]], Ci, dc, b_tol)
        Eo, Ao, Co, _ = controllable_part(Ec.T, Ac.T, Cc.T, np.zeros((0, len(Ec))), dc, c_tol)
        for i in range(p):
            do = Decisions(tol, parent=dc)
            Er, _, _, _ = controllable_part(Eo, Ao, Co[:, [i]], np.zeros((0, len(Eo))), do, c_tol)
            orders[i, j] = Er.shape[0]
            decisions[i][j] = do
    return orders, decisions


def _decoupling(split):
    """``R`` of the generalized Sylvester equation that decouples the split, and ``Dif``.

    ``Ef R - L Ei = -E12``, ``Af R - L Ai = -A12`` (LAPACK ``tgsyl`` on the real
    generalized Schur form of the finite part; ``(Ai, Ei)`` is triangular already), so that
    ``[[I, -L], [0, I]] Q^T (sE - A) Z [[I, R], [0, I]] = diag(sEf - Af, sEi - Ai)``.
    The second value is LAPACK's estimate of the separation ``Dif[(Af, Ef), (Ai, Ei)]``
    (Kågström and Poromaa 1996), ``inf`` when one part is empty and 0 when ``tgsyl``
    had to perturb the problem.
    """
    nf, ni = split.n_finite, split.n - split.n_finite
    if nf == 0 or ni == 0:
        return np.zeros((nf, ni)), np.inf
    S, T, Qf, Zf = real_qz(split.Af, split.Ef)
    R, _, dif = sylvester_decouple(
        S, T, Qf.T @ split.A12, Qf.T @ split.E12, split.Ai, split.Ei, warn=False
    )
    return Zf @ R, dif


@dataclass(frozen=True, eq=False)
class AtInfinity:
    """The orthogonal split of a problem and its decoupled infinite part.

    ``split`` is the finite-first split of ``sE - A`` at ``tol``; ``B``, ``C`` are ``Q^T B``
    and ``C Z``; ``Bi``, ``Ci`` the input and the effective output matrices of the infinite
    subsystem ``(Ai, Ei)`` (``Ci + Cf R``), scaled by the powers of two of the problem;
    ``c_tol = tol (1 + ||R||_2)`` is the threshold of decisions on ``Ci``.  ``split`` is
    that of the time-normalized pencil ``(c A, E)``, ``c = time_scale`` (the decisions
    are made there); :attr:`user_split` is the same split in the units of the data.
    """

    split: object
    B: np.ndarray
    C: np.ndarray
    Bi: np.ndarray
    Ci: np.ndarray
    tol: float
    c_tol: float
    time_scale: float = 1.0

    @property
    def user_split(self):
        """The split of ``sE - A`` in the units of the data (``A`` blocks divided by the
        power of two ``time_scale``, exactly)."""
        c = self.time_scale
        if c == 1.0:
            return self.split
        A = self.split.A / c
        A.setflags(write=False)
        return replace(self.split, A=A, time_scale=c)

    def significant_degrees(self):
        """Degrees of the entries' polynomial parts judged from their coefficients.

        The Markov parameters at infinity of the decoupled infinite subsystem,
        ``m_k = -Ci (Ai^{-1} Ei)^k Ai^{-1} Bi`` (``N = Ai^{-1} Ei`` is exactly nilpotent in
        the split), are compared with their first-order change under perturbations of the
        data within the thresholds (``tol`` for ``Ai``, ``Ei``, ``Bi``; ``c_tol`` for
        ``Ci``): with ``x_l = N^l Ai^{-1} Bi`` and ``z_l = Ci N^l Ai^{-1}``,
        ``|dm_k| <= c_tol |x_k| + tol (|z_k| (1 + |x_0|) + sum_{l<k} |z_{k-1-l}|
        (|x_l| + |x_{l+1}|))``.  A coefficient more than ``SIGNIFICANCE`` times larger
        than this bound cannot be removed by a perturbation within the tolerance.  Returns
        the ``(p, m)`` array of the largest such ``k`` (0 if none) and the smallest ratio
        ``|m_k| / bound`` among them.
        """
        sp = self.split
        nu = max(sp.infinite_divisors, default=0)
        p, m = self.Ci.shape[0], self.Bi.shape[1]
        degrees = np.zeros((p, m), dtype=int)
        if nu < 2 or p == 0 or m == 0:
            return degrees, np.inf
        Ai, Ei = sp.Ai, sp.Ei
        X = [sla.solve_triangular(Ai, self.Bi, check_finite=False)]
        Z = [sla.solve_triangular(Ai, self.Ci.T, trans="T", check_finite=False).T]
        for _ in range(1, nu):
            X.append(sla.solve_triangular(Ai, Ei @ X[-1], check_finite=False))
            Z.append(sla.solve_triangular(Ai, (Z[-1] @ Ei).T, trans="T", check_finite=False).T)
        xn = [np.linalg.norm(x, axis=0) for x in X]
        zn = [np.linalg.norm(z, axis=1) for z in Z]
        ratio = np.inf
        for k in range(1, nu):
            bound = self.c_tol * xn[k][None, :] + self.tol * np.outer(zn[k], 1.0 + xn[0])
            for j in range(k):
                bound = bound + self.tol * np.outer(zn[k - 1 - j], xn[j] + xn[j + 1])
            value = np.abs(self.Ci @ X[k])
            big = value > SIGNIFICANCE * bound
            if big.any():
                degrees[big] = k
                ratio = min(ratio, float(np.min(value[big] / np.maximum(bound[big], 1e-300))))
        return degrees, ratio

    def entry_orders(self):
        """Orders ``h_ij`` and decisions of the staircases of every entry (see
        :func:`_entry_orders`); with more inputs than outputs on the dual system (fewer
        long staircases, the same orders in exact arithmetic)."""
        sp = self.split
        p, m = self.Ci.shape[0], self.Bi.shape[1]
        if m <= p:
            return _entry_orders(sp.Ei, sp.Ai, self.Bi, self.Ci, self.tol, None, self.c_tol)
        orders, decisions = _entry_orders(
            sp.Ei.T, sp.Ai.T, self.Ci.T, self.Bi.T, self.tol, self.c_tol, None
        )
        return orders.T, [list(row) for row in zip(*decisions, strict=True)]

    def shifted_orders(self):
        """``[t_1, t_2, ..., 0]``: ``t_k`` is the order of the part of ``(Ai, Ei)`` reached by
        ``(Ei Ai^{-1})^k Bi`` and seen by ``Ci`` (the controllability staircase, then the
        same on the dual), up to the first that vanishes.

        ``Ai (Ai^{-1} Ei)^k Ai^{-1} = (Ei Ai^{-1})^k``, so ``t_k`` is the rank of the block
        Hankel matrix of the Markov parameters ``m_k, m_{k+1}, ...`` at infinity, which is
        ``rank F^{k-1}`` for a minimal realization ``(F, G, H)`` of the polynomial part
        ``sum_k m_k mu^{-k}`` (``mu = 1/s``).  ``Ei Ai^{-1}`` is strictly block upper
        triangular in the split, so the sequence ends after at most ``max(h_i)`` steps.
        """
        sp = self.split
        Bk, t = self.Bi, []
        for _ in range(max(sp.infinite_divisors, default=0)):
            Bk = sp.Ei @ sla.solve_triangular(sp.Ai, Bk, check_finite=False)
            Ec, Ac, _, Cc = controllable_part(sp.Ei, sp.Ai, Bk, self.Ci, Decisions(self.tol))
            Eo, _, _, _ = controllable_part(
                Ec.T, Ac.T, Cc.T, np.zeros((0, Ec.shape[0])), Decisions(self.tol), self.c_tol
            )
            t.append(Eo.shape[0])
            if t[-1] == 0:
                break
        return t + [0]


def _at_infinity(split, B, C, tol, kb, kc, what, c=1.0):
    """The :class:`AtInfinity` of a problem (IllPosedError when ``Dif <= tol``)."""
    nf = split.n_finite
    Bt, Ct = split.Q.T @ B, C @ split.Z
    R, dif = _decoupling(split)
    if not dif > tol:
        raise IllPosedError(
            f"{what}: the finite and the infinite eigenvalues of sE - A are not separated at "
            f"the rank threshold {tol:.3g}: LAPACK tgsyl estimates their separation "
            f"Dif = {dif:.3g}, so a perturbation of the data smaller than the threshold "
            "moves a finite eigenvalue of enormous modulus to infinity and changes the "
            "split of the transfer matrix into its proper and polynomial parts arbitrarily; "
            "pass an atol below Dif to trust the split as computed, or one above the small "
            "singular values of E to treat such eigenvalues as infinite"
        )
    Ci = np.ldexp(Ct[:, nf:] + Ct[:, :nf] @ R, kc)
    c_tol = tol * (1.0 + (np.linalg.norm(R, 2) if R.size else 0.0))
    return AtInfinity(split, Bt, Ct, np.ldexp(Bt[nf:], kb), Ci, tol, c_tol, c)


@dataclass(frozen=True, eq=False)
class PolynomialPart:
    """The decision on the polynomial part of ``G`` (result of :func:`polynomial_part`).

    ``degrees[i, j]`` is the degree decided for entry ``(i, j)``: the staircase order
    ``h_ij - 1`` (``structural``), raised to the last coefficient that no perturbation
    within the tolerance can remove (``significant``, smallest margin ``ratio``).  For
    index <= 1, ``elimination`` is the orthogonal elimination of the algebraic part and
    ``inf`` is None; otherwise ``inf`` is the decoupled split.  ``infinite_divisors`` are
    those of ``sE - A`` at ``tol``.  The decisions are made on the time-normalized data
    (``c A``, ``c = time_scale``, see :func:`polynomial_part`); ``elimination`` and
    ``inf.user_split`` are in the units of the data.
    """

    tol: float
    infinite_divisors: tuple
    elimination: object
    inf: object
    degrees: np.ndarray
    structural: np.ndarray
    significant: np.ndarray
    ratio: float
    decisions: tuple
    time_scale: float = 1.0

    @property
    def degree(self):
        """Degree of the polynomial part of ``G`` (0: ``G`` is proper)."""
        return int(self.degrees.max(initial=0))

    def closeness_text(self):
        """Text for a polynomial part whose staircase decision is close to the threshold
        (empty when none is)."""
        p, m = self.structural.shape
        close = [
            self.decisions[i][j].closest
            for i in range(p)
            for j in range(m)
            if self.structural[i, j] > 0 and self.decisions[i][j].close
        ]
        if not close:
            return ""
        _, value, threshold = min(close)
        return (
            f"; the decision rests on a singular value {value:.3g} within a factor "
            f"{DECISION_MARGIN:g} of its rank threshold {threshold:.3g} (a larger atol may "
            "judge it negligible)"
        )

    @property
    def kept_by_coefficients(self):
        """Terms the staircases judged negligible but the coefficient test kept."""
        return bool(np.any(self.significant > self.structural))

    def transfer_pole_orders(self):
        """Orders of the poles at infinity of ``G`` (sorted), the largest equal to ``degree``.

        A vector ``G`` (one input or one output) has a single pole at infinity, of order
        ``degree``.  Otherwise, with ``t_k`` of :meth:`AtInfinity.shifted_orders` (the
        ranks of the powers of the state matrix of a minimal realization of the polynomial
        part in ``mu = 1/s``), ``t_k - t_{k+1}`` poles have order ``>= k``.  The largest
        order is the per-entry decision (the degree of the polynomial part); where the
        rank decisions of the two computations fall on either side of the threshold, the
        orders are capped at ``degree`` and the largest is set to it, so that every
        function reports the one decision.
        """
        d = self.degree
        if d == 0:
            return ()
        if min(self.degrees.shape) == 1:
            return (d,)
        t = self.inf.shifted_orders()
        at_least = [max(t[k] - t[k + 1], 0) for k in range(len(t) - 1)] + [0]
        orders = []
        for k in range(len(at_least) - 1):  # order k + 1
            orders += [min(k + 1, d)] * max(at_least[k] - at_least[k + 1], 0)
        orders = sorted(orders) or [d]
        orders[-1] = d
        return tuple(orders)


def polynomial_part(A, B, C, E, *, atol, rtol, what):
    """The one decision on the polynomial part of ``G = C (sE - A)^{-1} B + D``.

    Used by :func:`is_proper`, :func:`infinite_pole_structure`, :func:`descriptor.to_ss`
    and :func:`descriptor.to_tf`.  The threshold is ``rank_tolerance(A, E, B 2^kb,
    C 2^kc)`` with ``B`` and ``C`` scaled by powers of two to the norm of ``(A, E)`` (see
    :func:`_io_scaling`; ``D`` does not enter the polynomial part).  Index <= 1 (the
    orthogonal elimination succeeds): proper.  Otherwise the finite-first split, the
    decoupling ``R`` (IllPosedError when ``Dif <= tol``), the staircase orders of every
    entry and the coefficient test.  A singular pencil raises SingularPencilError naming
    ``what``.

    With the default tolerance the decisions are made on the time-normalized pencil
    ``(c A, E)`` (``c = ||E||_1 / ||A||_1`` a power of two, the unit of time
    ``s' = c s``; ``B`` and ``C`` are then brought to its scale by powers of two), so that
    they do not depend on the unit of time; the elimination and ``inf.user_split`` are
    returned in the units of the data (``inf.B``, ``inf.C`` are ``Q^T B`` and ``C Z``).
    """
    n, m = B.shape
    p = C.shape[0]
    c = time_scale(A, E, atol, rtol)
    if c != 1.0:
        A = c * A  # exact: c is a power of two
    kb, kc = _io_scaling(A, E, B, C)
    tol = rank_tolerance(A, E, np.ldexp(B, kb), np.ldexp(C, kc), atol=atol, rtol=rtol)
    zeros = np.zeros((p, m), dtype=int)
    nothing = dict(degrees=zeros, structural=zeros, significant=zeros, ratio=np.inf)
    nothing["time_scale"] = float(c)
    if n == 0:
        return PolynomialPart(tol, (), None, None, decisions=(), **nothing)
    svd_E = svd(E)
    check_scaling(A, E, tol, atol=atol, rtol=rtol, n=max(n, m, p), svd_E=svd_E, what=what)
    el = eliminate_index1(A, B, E, tol, svd_E=svd_E)
    if el is not None and c != 1.0:
        # with c A: Ar is c times that of A, XB = A22^{-1} B2 is 1/c times; XA, Br unchanged
        el = replace(el, Ar=el.Ar / c, XB=el.XB * c)
    if el is not None:
        return PolynomialPart(tol, (1,) * (n - el.r), el, None, decisions=(), **nothing)
    try:
        split = finite_infinite_split(A, E, order="finite_first", atol=tol, rtol=0.0)
    except SingularPencilError as exc:
        raise needs_regular_error(exc, tol, what) from None
    divisors = tuple(int(h) for h in split.infinite_divisors)
    if m == 0 or p == 0:
        return PolynomialPart(tol, divisors, None, None, decisions=(), **nothing)
    inf = _at_infinity(split, B, C, tol, kb, kc, what, c)
    orders, decisions = inf.entry_orders()
    structural = np.maximum(orders - 1, 0)
    significant, ratio = inf.significant_degrees()
    return PolynomialPart(
        tol,
        divisors,
        None,
        inf,
        degrees=np.maximum(structural, significant),
        structural=structural,
        significant=significant,
        ratio=ratio,
        decisions=tuple(tuple(row) for row in decisions),
        time_scale=float(c),
    )


@dataclass(frozen=True, eq=False, repr=False)
class InfinitePoleStructure:
    """Infinite poles of a descriptor system (result of :func:`infinite_pole_structure`).

    Attributes
    ----------
    infinite_divisors : tuple of int
        Orders ``h_i`` of the Jordan blocks at infinity of ``sE - A`` (sorted).
    pole_orders : tuple of int
        Orders of the infinite poles of the realization: ``h_i - 1`` for every block with
        ``h_i >= 2``; their sum is the number of impulsive modes.
    transfer_pole_orders : tuple of int
        Orders of the poles at infinity of the transfer matrix ``G(s)`` (its
        Smith-McMillan structure at infinity), from a realization without uncontrollable
        or unobservable infinite eigenvalues.  Empty exactly when ``G`` is proper.
    tol : float
        Rank threshold of the problem (data ``A, E`` and ``B, C`` scaled by powers of two
        to the norm of ``(A, E)``, see :func:`is_proper`).
    """

    infinite_divisors: tuple
    pole_orders: tuple
    transfer_pole_orders: tuple
    tol: float

    @property
    def n_impulsive(self):
        """Number of impulsive modes, ``sum(h_i - 1)``."""
        return int(sum(self.pole_orders))

    @property
    def proper(self):
        """True when ``G(s)`` is proper (bounded as ``s -> infinity``)."""
        return not self.transfer_pole_orders

    @property
    def polynomial_degree(self):
        """Degree of the polynomial part of ``G`` (0 for a proper ``G``)."""
        return int(max(self.transfer_pole_orders, default=0))

    def to_dict(self):
        """JSON-serializable dictionary."""
        return {
            "infinite_divisors": list(self.infinite_divisors),
            "pole_orders": list(self.pole_orders),
            "transfer_pole_orders": list(self.transfer_pole_orders),
            "n_impulsive": self.n_impulsive,
            "proper": self.proper,
            "polynomial_degree": self.polynomial_degree,
            "tol": float(self.tol),
        }

    def __repr__(self):
        return (
            f"InfinitePoleStructure(infinite_divisors={self.infinite_divisors}, "
            f"pole_orders={self.pole_orders}, transfer_pole_orders={self.transfer_pole_orders}, "
            f"proper={self.proper})"
        )


def infinite_poles(A, B, C, E, atol, rtol, what):
    """The :class:`InfinitePoleStructure` from the one decision of :func:`polynomial_part`."""
    part = polynomial_part(A, B, C, E, atol=atol, rtol=rtol, what=what)
    div = part.infinite_divisors
    return InfinitePoleStructure(
        infinite_divisors=tuple(sorted(int(h) for h in div)),
        pole_orders=tuple(sorted(int(h) - 1 for h in div if h >= 2)),
        transfer_pole_orders=part.transfer_pole_orders(),
        tol=float(part.tol),
    )
