"""The proper and polynomial parts of a descriptor system, for norms and reduction (private).

:func:`proper_reduction` gives the exact state-space realization ``(A, B, C, D0)`` of the
proper part of ``G`` together with the coefficients of its polynomial part, from the one
decision on the polynomial part shared with :func:`descriptor.is_proper` and
:func:`descriptor.to_ss`; :func:`minimal_part` removes the uncontrollable and unobservable
modes of a state-space system by the orthogonal staircases of :mod:`descriptor.analysis`;
:func:`normalized_elimination` is the index <= 1 elimination of :func:`descriptor.to_ss`
decided on the time-normalized pencil (the reduction, the discretization and the time
responses).
"""

from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg as sla

from ._elimination import balanced_state_space, eliminate_index1, index1_state_space
from .pencil._scaling import check_scaling, time_scale
from .pencil.controllability import separate_uncontrollable
from .pencil.decouple import decouple_finite_infinite
from .pencil.infinity import polynomial_part
from .tolerance import EPS, default_rtol, rank_tolerance

__all__ = [
    "ProperReduction",
    "proper_reduction",
    "minimal_part",
    "minimal_descriptor_part",
    "normalized_elimination",
    "on_boundary",
    "unstable",
]

#: Relative half-width of the cone around the stability boundary in which a pole counts as
#: on it: ``|Re p| <= AXIS_RTOL |p| + rtol ||A||_1`` (continuous time) or
#: ``||p| - 1| <= AXIS_RTOL + rtol ||A||_1`` (discrete time, ``A`` of the state-space
#: realization), with ``rtol`` the default of the tolerance policy.  ``sqrt(eps)``, the
#: stability offset of DescriptorSystems.jl, made relative to the pole.
AXIS_RTOL = float(np.sqrt(EPS))


@dataclass(frozen=True, eq=False)
class ProperReduction:
    """The proper part ``C (sI - A)^{-1} B + D0`` and the polynomial part of ``G``.

    ``markov[k - 1]`` is the coefficient of ``s^k`` (``k >= 1``) of the polynomial part
    (only computed on request); ``degree`` is the decided degree (0: ``G`` is proper).
    ``d_scale`` is the size of the terms whose sum is ``D0`` (for the decision ``D0 = 0``),
    ``tol`` the rank threshold of the decision.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D0: np.ndarray
    degree: int
    markov: tuple
    d_scale: float
    tol: float


def proper_reduction(A, B, C, D, E, *, atol=None, rtol=None, what, markov=False):
    """The :class:`ProperReduction` of ``C (sE - A)^{-1} B + D`` (validated float arrays).

    Index <= 1: the orthogonal elimination of the algebraic part (:func:`descriptor.to_ss`).
    Otherwise the finite-first split decoupled by a generalized Sylvester equation: the
    finite part ``Cf (sEf - Af)^{-1} Bf`` (``Ef`` removed by its SVD, as :func:`to_ss`), and
    the infinite part ``Ci (sEi - Ai)^{-1} Bi = -sum_k Ci N^k Ai^{-1} Bi s^k``
    (``N = Ai^{-1} Ei`` nilpotent), whose constant term goes into ``D0``.
    """
    n, m = B.shape
    p = C.shape[0]
    part = polynomial_part(A, B, C, E, atol=atol, rtol=rtol, what=what)
    dn = float(np.linalg.norm(D, 1)) if D.size else 0.0
    if n == 0 or m == 0 or p == 0:
        return ProperReduction(
            np.zeros((0, 0)), np.zeros((0, m)), np.zeros((p, 0)), D.copy(), 0, (), dn, part.tol
        )
    if part.elimination is not None:
        el = part.elimination
        Ar, Br, Cr, D0 = index1_state_space(el, A, B, C, D, E)
        # D0 = D - (C V2) XB; rounding in C V2 is of the order eps ||C|| (V2 orthonormal)
        d_scale = dn + float(np.linalg.norm(C, 1) * np.linalg.norm(el.XB, 1))
        return ProperReduction(Ar, Br, Cr, D0, 0, (), d_scale, part.tol)
    split = part.inf.user_split if part.inf is not None else None
    d = decouple_finite_infinite(A, E, B, C, split=split, atol=part.tol, rtol=0.0)
    X = sla.solve_triangular(d.A2, d.B2, check_finite=False) if d.n2 else np.zeros((0, m))
    M0 = -d.C2 @ X
    # D0 = D - (C T2) X; rounding in C T2 is of the order eps ||C|| ||T2||
    scale_c2 = float(np.linalg.norm(C, 1) * np.linalg.norm(d.T2, 1)) if d.n2 else 0.0
    d_scale = dn + scale_c2 * (float(np.linalg.norm(X, 1)) if d.n2 else 0.0)
    coeffs = []
    if markov and part.degree:
        Xk = X
        for _ in range(1, part.degree + 1):
            Xk = sla.solve_triangular(d.A2, d.E2 @ Xk, check_finite=False)
            coeffs.append(-d.C2 @ Xk)
    Ar, Br, Cr, D0 = balanced_state_space(d.A1, d.E1, d.B1, d.C1, D + M0)
    return ProperReduction(Ar, Br, Cr, D0, part.degree, tuple(coeffs), d_scale, part.tol)


def normalized_elimination(A, B, E, *, atol=None, rtol=None, svd_E=None, what=None):
    """``(el, tol, c)``: the index <= 1 elimination of ``(A, B, E)`` (n >= 1), its
    decisions made with the rule of the pencil layer.

    With the default tolerance the ranks of ``E`` and of the algebraic block ``A22`` are
    decided on the time-normalized pencil ``(c A, E)``
    (:func:`~descriptor.pencil._scaling.time_scale`, ``c`` a power of two; 1 for an
    explicit ``atol``/``rtol``), at ``tol = rank_tolerance(c A, E, atol=atol, rtol=rtol)``,
    so that they do not depend on the unit of time.  The elimination is returned in the
    units of the data, exactly: with ``c A``, ``Ar`` is ``c`` times that of ``A`` and
    ``XB = A22^{-1} B2`` is ``1 / c`` times; ``XA``, ``Br``, ``s`` and the singular vectors
    are unchanged.  ``el`` is None when the index is >= 2 (or the pencil singular) at
    ``tol``.  With ``what`` the decision is diagnosed by
    :func:`~descriptor.pencil._scaling.check_scaling` (warning naming ``what``).
    """
    c = time_scale(A, E, atol, rtol)
    An = c * A if c != 1.0 else A  # exact: c is a power of two
    tol = rank_tolerance(An, E, atol=atol, rtol=rtol)
    if what is not None:
        check_scaling(An, E, tol, atol=atol, rtol=rtol, svd_E=svd_E, what=what)
    el = eliminate_index1(An, B, E, tol, svd_E=svd_E)
    if el is not None and c != 1.0:
        el = replace(el, Ar=el.Ar / c, XB=el.XB * c)
    return el, tol, c


def minimal_part(A, B, C, tol):
    """Controllable and observable part of ``(A, B, C)`` (``E = I``), as ``(A, B, C)``.

    The R-controllable part by the orthogonal staircase of
    :func:`descriptor.analysis._separate_uncontrollable`, then the same on the dual; the
    result has a nonsingular ``E`` block, removed by its SVD.
    """
    n = A.shape[0]
    if n == 0:
        return A, B, C
    sc = separate_uncontrollable(A, np.eye(n), B, tol)
    A1, E1, B1, C1 = sc.A, sc.E, sc.B, C @ sc.Z1
    so = separate_uncontrollable(A1.T, E1.T, C1.T, tol)
    A2, E2, C2, B2 = so.A.T, so.E.T, so.B.T, so.Z1.T @ B1
    Ab, Bb, Cb, _ = balanced_state_space(A2, E2, B2, C2, np.zeros((C.shape[0], B.shape[1])))
    return Ab, Bb, Cb


def minimal_descriptor_part(A, E, B, C, tol, what):
    """R-controllable and R-observable part ``(A, E, B, C)`` of a descriptor system.

    The infinite part is kept; the staircases of ``analysis._separate_uncontrollable``.
    """
    sc = separate_uncontrollable(A, E, B, tol, what)
    A1, E1, B1, C1 = sc.A, sc.E, sc.B, C @ sc.Z1
    so = separate_uncontrollable(A1.T, E1.T, C1.T, tol, what)
    return so.A.T, so.E.T, so.Z1.T @ B1, so.B.T


def on_boundary(poles, A, *, discrete):
    """Mask of the poles on the stability boundary (see ``AXIS_RTOL``)."""
    poles = np.asarray(poles, dtype=complex)
    n = A.shape[0]
    abs_tol = default_rtol(n) * (float(np.linalg.norm(A, 1)) if n else 0.0)
    if discrete:
        return np.abs(np.abs(poles) - 1.0) <= AXIS_RTOL + abs_tol
    return np.abs(poles.real) <= AXIS_RTOL * np.abs(poles) + abs_tol


def unstable(poles, A, *, discrete):
    """Mask of the poles on or outside the stability boundary."""
    poles = np.asarray(poles, dtype=complex)
    if discrete:
        out = np.abs(poles) > 1.0
    else:
        out = poles.real > 0
    return out | on_boundary(poles, A, discrete=discrete)
