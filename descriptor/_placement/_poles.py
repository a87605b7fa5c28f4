"""Requested pole sets: validation, conjugate pairing, multiplicities and matching."""

import numpy as np
from scipy.optimize import linear_sum_assignment

from .._results import format_values
from .._validation import as_matrix
from ..exceptions import DimensionError, InfeasiblePlacementError
from ..tolerance import EPS, default_rtol

__all__ = [
    "CONJ_TOL",
    "KEEP_TOL",
    "pole_floor",
    "blocks_to_poles",
    "fmt_poles",
    "match",
    "max_multiplicity",
    "pole_blocks",
    "split_kept",
    "validate_poles",
]

#: Relative tolerance of the self-conjugacy test and of pole multiplicities: a pole ``p``
#: with ``|Im p| <= CONJ_TOL * |p| + floor`` is real, and ``p``, ``q`` form a conjugate pair
#: (or are equal) when ``|p - conj(q)| <= CONJ_TOL * max(|p|, |q|) + floor``, with ``floor``
#: the problem's own resolution :func:`pole_floor` (never an absolute ``max(1, |p|)``: the
#: decisions do not depend on the time unit).
CONJ_TOL = float(np.sqrt(EPS))

#: Relative distance within which a requested pole is taken to be an uncontrollable
#: eigenvalue (kept, not placed): ``|p - lambda_u| <= KEEP_TOL * max(|p|, |lambda_u|) + floor``.
KEEP_TOL = 1e-6


def pole_floor(A, E):
    """The resolution of eigenvalues of the pencil ``sE - A`` at its own scale,
    ``RTOL_FACTOR n eps ||A||_1 / ||E||_1`` (0 for empty data or ``E = 0``).

    Pole-set decisions (equal, real, kept) are relative to the poles and never finer than
    this floor: it scales with the time unit (``A -> a A`` multiplies it by ``a``), so the
    decisions are invariant under time scaling, and it is about the accuracy of a computed
    eigenvalue of the problem.
    """
    A, E = np.asarray(A), np.asarray(E)
    if A.size == 0 or E.size == 0:
        return 0.0
    nE = float(np.linalg.norm(E, 1))
    if nE == 0.0:
        return 0.0
    return default_rtol(A.shape[0]) * float(np.linalg.norm(A, 1)) / nE


def fmt_poles(w, limit=8):
    """Short readable list of complex numbers for messages and reprs (the format of the
    analysis reports)."""
    return format_values(np.ravel(w), limit=limit)


def validate_poles(poles, floor=0.0):
    """Requested poles as a 1-D complex array, conjugate pairs made exact.

    ``floor`` is the problem's eigenvalue resolution (:func:`pole_floor`): a pole is real
    when ``|Im p| <= CONJ_TOL |p| + floor``, and a pair is conjugate within
    ``CONJ_TOL max(|p|, |q|) + floor``.

    Raises
    ------
    ArgumentError, NonFiniteError, DimensionError
        For data that are not a finite numeric vector.
    InfeasiblePlacementError
        ``reason="not_self_conjugate"`` if the set is not closed under conjugation within
        :data:`CONJ_TOL` (real gains are impossible then).
    """
    arr = as_matrix(poles, "poles", allow_complex=True)
    if arr.ndim == 2 and min(arr.shape) > 1:
        raise DimensionError(f"poles must be a vector, got an array of shape {arr.shape}")
    p = arr.astype(complex).ravel().copy()
    real = np.abs(p.imag) <= CONJ_TOL * np.abs(p) + floor
    p[real] = p[real].real
    pos = [i for i in range(p.size) if p[i].imag > 0]
    neg = [i for i in range(p.size) if p[i].imag < 0]
    if len(pos) != len(neg):
        raise InfeasiblePlacementError(
            f"the requested poles {fmt_poles(p)} are not a self-conjugate set "
            f"({len(pos)} with positive and {len(neg)} with negative imaginary part): real "
            "gains cannot assign them",
            reason="not_self_conjugate",
        )
    if pos:
        cost = np.abs(p[pos][:, None] - np.conj(p[neg])[None, :])
        rows, cols = linear_sum_assignment(cost)
        for i, j in zip(rows, cols, strict=True):
            a, b = pos[i], neg[j]
            if cost[i, j] > CONJ_TOL * max(abs(p[a]), abs(p[b])) + floor:
                raise InfeasiblePlacementError(
                    f"the requested poles {fmt_poles(p)} are not a self-conjugate set: "
                    f"{fmt_poles([p[a]])} has no conjugate partner (nearest "
                    f"{fmt_poles([p[b]])}); real gains cannot assign them",
                    reason="not_self_conjugate",
                )
            p[b] = np.conj(p[a])
    return p


def pole_blocks(p):
    """Blocks of a self-conjugate set: a list of ``(lambda, size)``.

    Real poles give ``(lambda, 1)``; a conjugate pair gives one ``(lambda, 2)`` with
    ``Im lambda > 0``.  Poles are kept in input order (the pair at its first member).
    """
    p = np.asarray(p, dtype=complex)
    used = np.zeros(p.size, dtype=bool)
    blocks = []
    for i in range(p.size):
        if used[i]:
            continue
        used[i] = True
        if p[i].imag == 0:
            blocks.append((complex(p[i].real), 1))
            continue
        # the exact conjugate exists (validate_poles)
        j = next(k for k in range(p.size) if not used[k] and p[k] == np.conj(p[i]))
        used[j] = True
        lam = p[i] if p[i].imag > 0 else p[j]
        blocks.append((complex(lam), 2))
    return blocks


def blocks_to_poles(blocks):
    """The complex poles of a block list, pairs as ``lambda, conj(lambda)``."""
    out = []
    for lam, size in blocks:
        out.append(lam)
        if size == 2:
            out.append(np.conj(lam))
    return np.array(out, dtype=complex)


def max_multiplicity(p, floor=0.0):
    """Largest number of requested poles equal within :data:`CONJ_TOL` (relative, with the
    problem's resolution ``floor``, see :func:`pole_floor`)."""
    p = np.asarray(p, dtype=complex)
    best = 0
    for z in p:
        close = np.abs(p - z) <= CONJ_TOL * np.maximum(np.abs(p), abs(z)) + floor
        best = max(best, int(np.count_nonzero(close)))
    return best


def match(achieved, requested):
    """Permutation ``perm`` with ``achieved[perm]`` closest to ``requested`` (assignment)."""
    achieved = np.asarray(achieved, dtype=complex)
    requested = np.asarray(requested, dtype=complex)
    if requested.size == 0:
        return np.zeros(0, dtype=int)
    cost = np.abs(requested[:, None] - achieved[None, :])
    rows, cols = linear_sum_assignment(cost)
    perm = np.empty(requested.size, dtype=int)
    perm[rows] = cols
    return perm


def split_kept(requested, uncontrollable, floor=0.0):
    """Match the uncontrollable eigenvalues against the requested poles.

    Returns ``(to_place, missing)``: the requested poles that remain after removing one
    match per uncontrollable eigenvalue (within :data:`KEEP_TOL`, relative, with the
    problem's resolution ``floor``), and the uncontrollable
    eigenvalues that have no match.
    """
    requested = np.asarray(requested, dtype=complex)
    unc = np.asarray(uncontrollable, dtype=complex)
    if unc.size == 0:
        return requested, unc
    if requested.size == 0:
        return requested, unc
    cost = np.abs(unc[:, None] - requested[None, :])
    rows, cols = linear_sum_assignment(cost)
    size = np.maximum(np.abs(unc[rows]), np.abs(requested[cols]))
    ok = cost[rows, cols] <= KEEP_TOL * size + floor
    taken = np.zeros(requested.size, dtype=bool)
    taken[cols[ok]] = True
    missing = np.ones(unc.size, dtype=bool)
    missing[rows[ok]] = False
    return requested[~taken], unc[missing]
