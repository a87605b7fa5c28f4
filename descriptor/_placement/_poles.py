"""Requested pole sets: validation, conjugate pairing, multiplicities and matching."""

import numpy as np
from scipy.optimize import linear_sum_assignment

from .._results import format_values
from .._validation import as_matrix
from ..exceptions import DimensionError, InfeasiblePlacementError
from ..tolerance import EPS

__all__ = [
    "CONJ_TOL",
    "blocks_to_poles",
    "fmt_poles",
    "match",
    "max_multiplicity",
    "pole_blocks",
    "split_kept",
    "validate_poles",
]

#: Relative tolerance of the self-conjugacy test and of pole multiplicities: a pole ``p``
#: with ``|Im p| <= CONJ_TOL * max(1, |p|)`` is real, and ``p``, ``q`` form a conjugate pair
#: (or are equal) when ``|p - conj(q)| <= CONJ_TOL * max(1, |p|)``.
CONJ_TOL = float(np.sqrt(EPS))

#: Relative distance within which a requested pole is taken to be an uncontrollable
#: eigenvalue (kept, not placed): ``|p - lambda_u| <= KEEP_TOL * max(1, |lambda_u|)``.
KEEP_TOL = 1e-6


def fmt_poles(w, limit=8):
    """Short readable list of complex numbers for messages and reprs (the format of the
    analysis reports)."""
    return format_values(np.ravel(w), limit=limit)


def validate_poles(poles):
    """Requested poles as a 1-D complex array, conjugate pairs made exact.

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
    scale = np.maximum(1.0, np.abs(p))
    p[np.abs(p.imag) <= CONJ_TOL * scale] = p[np.abs(p.imag) <= CONJ_TOL * scale].real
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
            if cost[i, j] > CONJ_TOL * max(1.0, abs(p[a])):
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


def max_multiplicity(p):
    """Largest number of requested poles equal within :data:`CONJ_TOL`."""
    p = np.asarray(p, dtype=complex)
    best = 0
    for z in p:
        close = np.abs(p - z) <= CONJ_TOL * max(1.0, abs(z))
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


def split_kept(requested, uncontrollable):
    """Match the uncontrollable eigenvalues against the requested poles.

    Returns ``(to_place, missing)``: the requested poles that remain after removing one
    match per uncontrollable eigenvalue (within :data:`KEEP_TOL`), and the uncontrollable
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
    ok = cost[rows, cols] <= KEEP_TOL * np.maximum(1.0, np.abs(unc[rows]))
    taken = np.zeros(requested.size, dtype=bool)
    taken[cols[ok]] = True
    missing = np.ones(unc.size, dtype=bool)
    missing[rows[ok]] = False
    return requested[~taken], unc[missing]
